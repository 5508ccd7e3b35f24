"""The wind analysis of one case, as the CLI's ``railwind wind`` reports it: spectra, coherence
and SCFs on a frequency grid, buffeting-force spectra with and without SCFs, and a CSV file.
Computes with :mod:`railwind.wind`; plotting lives in :mod:`railwind.plotting`."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from railwind.errors import ConfigError
from railwind.output import replaced_file
from railwind.wind.coherence import check_form, fit_alpha0, fit_polynomial, running_coherence
from railwind.wind.flow import Flow
from railwind.wind.forces import CarAerodynamics, car_force_spectra
from railwind.wind.scf import SCF_FORMS, scf
from railwind.wind.spectra import (
    DEFAULT_DECAY,
    flow_value,
    friction_velocity,
    ground_spectrum,
    terrain_parameters,
)

#: Frequencies of the printed table, Hz (those of the specification's reference tables).
TABLE_FREQUENCIES = (0.01, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0)

#: The SCF forms compared in every report, beside the one of the force spectra.
COMPARED_SCFS = ("cospectrum", "magnitude", "polynomial", "ground")

#: The coherence forms drawn against x = nΔ/U.
COMPARED_COHERENCES = ("cospectrum", "magnitude", "exponential", "polynomial")


@dataclass(frozen=True)
class WindCase:
    """One wind case: mean wind ``U`` at height ``z``, vehicle speed ``V``, car length ``L``;
    ``form``: the SCF form of the force spectra (:func:`railwind.wind.scf.scf`).

    Every value is checked as the scenario checks its field (``U``: wind.U, ``V``: run.speed,
    ``z``: wind.z, above the terrain's roughness length, ``L``: wind.car.length, ``C``:
    wind.decay, ``terrain``, ``form``); a :class:`~railwind.errors.ConfigError` message begins
    with the field's name, which is also the option of ``railwind wind``."""

    U: float = 25.0
    V: float = 60.0
    z: float = 20.0
    L: float = 25.0
    terrain: str = "B"
    C: float = DEFAULT_DECAY
    form: str = "cospectrum"

    def __post_init__(self) -> None:
        for name in ("U", "V", "z", "L", "C"):
            object.__setattr__(self, name, flow_value(name, getattr(self, name)))
        try:
            z0 = terrain_parameters(self.terrain).z0
        except ConfigError as error:
            raise ConfigError(f"terrain: {error}") from None
        if self.z <= z0:
            raise ConfigError(
                f"z = {self.z:g} m must be above the roughness length z0 = {z0:g} m of terrain "
                f"{self.terrain}"
            )
        try:
            check_form(self.form, SCF_FORMS)
        except ConfigError as error:
            raise ConfigError(f"form: {error}") from None

    @property
    def flow(self) -> Flow:
        return Flow(U=self.U, V=self.V, z=self.z, terrain=self.terrain, C=self.C)


@dataclass
class WindReport:
    """Columns of the analysis on the grid ``n`` (Hz), keyed by name, and their units."""

    case: WindCase
    columns: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    scalars: dict[str, float] = field(default_factory=dict)

    def add(self, name: str, values: NDArray[np.float64], unit: str) -> None:
        self.columns[name] = np.asarray(values, dtype=np.float64)
        self.units[name] = unit

    def write_csv(self, path: Path) -> Path:
        """Writes every column, one row per frequency; the header carries the units. The file
        replaces ``path`` in one rename (:func:`railwind.output.replaced_file`)."""
        names = list(self.columns)
        path = Path(path)
        with replaced_file(path) as temporary, temporary.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow([f"{name} [{self.units[name]}]" for name in names])
            writer.writerows(np.column_stack([self.columns[k] for k in names]).tolist())
        return path


def analyse(case: WindCase, n: NDArray[np.float64] | None = None) -> WindReport:
    """Computes the spectra, coherences, SCFs and force spectra of ``case`` on ``n`` (Hz).

    ``J_u2``, ``J_w2`` are the SCFs of ``case.form``, the ones in the force spectra;
    ``J_u2_<form>`` those of every form of :data:`COMPARED_SCFS`. The fitted forms are fitted to
    the co-spectrum SCF (``alpha0_u``, ``polynomial_max_error_u``), and ``alpha0_u_magnitude``
    is the paper's fit to the magnitude coherence."""
    n = np.geomspace(0.005, 30.0, 160) if n is None else np.asarray(n, dtype=np.float64)
    report = WindReport(case)
    report.add("n", n, "Hz")
    for comp in ("u", "w"):
        ground = ground_spectrum(comp, n, U=case.U, z=case.z, terrain=case.terrain)
        report.add(f"S_{comp}", ground, "m2/s3")
    car = CarAerodynamics(length=case.L)
    with_scf = car_force_spectra(
        n, U=case.U, V=case.V, z=case.z, car=car, terrain=case.terrain, C=case.C, form=case.form
    )
    without = car_force_spectra(
        n, U=case.U, V=case.V, z=case.z, car=car, terrain=case.terrain, C=case.C, scf=False
    )
    for comp in ("u", "w"):
        report.add(f"S_{comp}M", with_scf[f"S_{comp}M"], "m2/s3")
    for comp in ("u", "w"):
        report.add(f"J_{comp}2", with_scf[f"J_{comp}2"], "1")
        for form in COMPARED_SCFS:
            j2 = scf(comp, n, L=case.L, form=form, **case.flow.keywords())
            report.add(f"J_{comp}2_{form}", j2, "1")
    for name, unit in (("side", "N2/Hz"), ("lift", "N2/Hz"), ("roll", "N2m2/Hz")):
        report.add(f"S_{name}_scf", with_scf[name], unit)
        report.add(f"S_{name}_no_scf", without[name], unit)
    report.scalars["u_star"] = friction_velocity(case.U, case.z, terrain=case.terrain)
    report.scalars["V_r"] = case.V / case.U
    for comp in ("u", "w"):
        for fit, suffix in (("cospectrum", ""), ("magnitude", "_magnitude")):
            flow = case.flow.keywords()
            a0 = fit_alpha0(comp, fit=fit, L=case.L, **flow)
            x_max = float(n.max()) * case.L / case.U
            poly = fit_polynomial(comp, x_max=x_max, fit=fit, L=case.L, **flow)
            report.scalars[f"alpha0_{comp}{suffix}"] = a0
            report.scalars[f"polynomial_max_error_{comp}{suffix}"] = poly.max_error
    return report


def coherence_curves(case: WindCase, x: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """Every form of ``Coh_uM``, ``Coh_wM`` (the fitted ones fitted to the co-spectrum SCF) and
    the ground coherence against x = nΔ/U, Δ = L/3."""
    dx = case.L / 3.0
    n = x * case.U / dx
    curves = {"ground": np.exp(-case.C * x)}
    for comp in ("u", "w"):
        for form in COMPARED_COHERENCES:
            curves[f"{comp}_{form}"] = running_coherence(
                comp, n, dx, form=form, L=case.L, x_max=float(x.max()), **case.flow.keywords()
            )
    return curves
