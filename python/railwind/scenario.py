"""The scenario of one run: wind, vehicle, track, bridge, solver and output sections, each value
with its default, unit and provenance in its description (physics §2, §9, §12–§16).

A scenario is validated once, at the edge: unknown keys are rejected with their dotted path,
values outside their range name the field and the value. Files are TOML 1.0 (Python's
``tomllib`` reads them); :meth:`Scenario.to_toml` writes every value, so a run can be repeated
from its own ``scenario.toml``.

>>> from railwind.scenario import Scenario
>>> s = Scenario.default()
>>> s.wind.U, s.run.speed, s.wind.dt_w
(25.0, 60.0, 0.05)
>>> s.with_values({"run.speed": 40.0}).run.speed
40.0
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, Literal

import tomli_w
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from railwind.errors import ConfigError
from railwind.wind.coherence import renamed_form_message
from railwind.wind.forces import CarAerodynamics


class Section(BaseModel):
    """A scenario section: frozen, unknown keys rejected."""

    model_config = ConfigDict(frozen=True, extra="forbid")


class WindSection(Section):
    """Wind on the car (and, with ``bridge_loads``, on the deck), physics §3–§10."""

    enabled: bool = Field(True, description="apply wind loads at all")
    U: float = Field(25.0, gt=0, description="mean cross-wind at height z, m/s [paper base case]")
    z: float = Field(20.0, gt=0, description="reference height above ground, m [paper base case]")
    terrain: Literal["A", "B", "C", "D"] = Field(
        "B", description="terrain category, JTG/T 3360-01-2018 [paper]"
    )
    decay: float = Field(
        7.0, gt=0, description="Davenport decay constant C of u and w [default, assumed; §3.5]"
    )
    scf: bool = Field(
        True,
        description="spanwise correlation functions on the car loads [paper]; "
        "car_load_model 'scf' only",
    )
    car_load_model: Literal["scf", "field"] = Field(
        "scf",
        description="car loads: 'scf' = one resultant at the CG from the span-averaged "
        "turbulence, with or without SCFs (§8.2) [paper]; 'field' = one fixed-point field along "
        "the line, sampled by every car at load points field_spacing apart and by the deck "
        "nodes (§3, §8.4), reduced to each car's CG with yaw and pitch moments: the physical "
        "reference of the SCFs. With scf = false each car samples it at its centre alone",
    )
    field_spacing: float | None = Field(
        None,
        gt=0,
        allow_inf_nan=False,
        description="spacing of the load points along a car with car_load_model = 'field', m; "
        "unset: 0.5 m or the limit min(V·dt_w/2, L/16) if smaller; the one used is "
        "commensurate with V·dt_w and is reported in the summary [default, assumed: the "
        "limit keeps the co-spectrum J² within 0.003 up to 1/(2 dt_w)]",
    )
    scf_form: Literal["cospectrum", "magnitude", "exponential", "polynomial", "ground"] = Field(
        "cospectrum",
        description="running-vehicle coherence used in the SCFs (§6, §7.3): 'cospectrum' = "
        "Re S_AB/S_M, the part that reaches the total force [derived]; 'magnitude' = "
        "|S_AB|/S_M, the monotone root-coherence the paper describes, for comparison (it "
        "overstates J²); 'exponential', 'polynomial' = the paper's fitted forms (see scf_fit); "
        "'ground' = the fixed-point Davenport coherence, as if the car stood still",
    )
    scf_fit: Literal["cospectrum", "magnitude"] = Field(
        "cospectrum",
        description="what the fitted scf_form ('exponential', 'polynomial') is fitted to: "
        "'cospectrum' = its J² over the car matches the co-spectrum J² (least squares over "
        "nL/U); 'magnitude' = the magnitude coherence at Δ = L/2 (α0) or L/3 (polynomial), "
        "the paper's procedure (§6.5)",
    )

    @field_validator("scf_form", mode="before")
    @classmethod
    def _renamed_form(cls, value: Any) -> Any:
        message = renamed_form_message(value)
        if message:
            raise ValueError(message)
        return value

    dt_w: float = Field(
        0.05, gt=0, description="discrete interval of the wind-load update, s [paper base case]"
    )
    hold: Literal["zero_order", "linear"] = Field(
        "zero_order", description="how loads are carried onto the integration step (§9)"
    )
    axes: Literal["wind", "body"] = Field(
        "wind", description="axes of the force coefficients (§7.4) [default, assumed]"
    )
    car: CarAerodynamics = Field(
        default_factory=CarAerodynamics, description="car geometry and coefficients (§7, §10.3)"
    )
    moment_reference_height: float = Field(
        0.0,
        description="height of the rolling-moment reference point above rail top, m "
        "[default, assumed; §7.1]",
    )
    bridge_loads: bool = Field(True, description="buffeting and mean loads on the deck (§10)")

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data: Any) -> Any:
        if isinstance(data, dict):
            if data.get("car_load_model") == "points":
                raise ValueError(
                    "car_load_model = 'points' was replaced by 'field' (one ground field "
                    "sampled by the moving cars, convective phase included)"
                )
            if "load_points" in data:
                raise ValueError(
                    "load_points was replaced by field_spacing (m between the load points of "
                    "car_load_model = 'field')"
                )
        return data


class TrackSection(Section):
    """Rails, profiles and irregularities, physics §12–§14."""

    irregularity: str = Field(
        "german_low",
        description="'german_low', 'german_high' (§13), 'none', or a CSV file of measured "
        "deviations [default, assumed]",
    )
    wavelength_min: float = Field(1.0, gt=0, description="shortest irregularity wavelength, m")
    wavelength_max: float = Field(80.0, gt=0, description="longest irregularity wavelength, m")
    profiles: Literal["s1002_uic60", "lma_60n"] = Field(
        "s1002_uic60",
        description="wheel/rail pair: S1002 on UIC60 (stands in for S1002CN on CHN60) or LMA on "
        "60N (§11, §14)",
    )
    gauge: float = Field(1.435, gt=0, description="track gauge, m")
    inclination: float = Field(1.0 / 40.0, ge=0, description="rail inclination (tan), 1:40")
    friction: float = Field(0.3, gt=0, le=1.0, description="wheel–rail friction coefficient μ")
    creep_law: Literal["shen_hedrick_elkins", "fastsim", "linear"] = Field(
        "shen_hedrick_elkins", description="tangential contact model (§14.2–§14.3)"
    )
    approach_before: float = Field(
        60.0, ge=0, description="rigid track before the bridge, m [default, assumed]"
    )
    approach_after: float = Field(
        30.0, ge=0, description="rigid track after the bridge, m [default, assumed]"
    )
    rail_pads: bool = Field(
        False,
        description="rail-pad/fastener layer: a moving rail mass per wheel on a pad "
        "spring–damper to the deck (off: rails rigid on the deck) [default, assumed: off]",
    )
    rail_pad_stiffness_vertical: float | None = Field(
        None, gt=0, description="pad layer, vertical stiffness per wheel, N/m (unset: 1.478e8)"
    )
    rail_pad_stiffness_lateral: float | None = Field(
        None, gt=0, description="pad layer, lateral stiffness per wheel, N/m (unset: 5.26e7)"
    )
    rail_pad_damping_vertical: float | None = Field(
        None, ge=0, description="pad layer, vertical damping per wheel, N·s/m (unset: 1.279e5)"
    )
    rail_pad_damping_lateral: float | None = Field(
        None, ge=0, description="pad layer, lateral damping per wheel, N·s/m (unset: 6.57e4)"
    )
    rail_mass_vertical: float | None = Field(
        None, gt=0, description="pad layer, rail mass per wheel moving vertically, kg (64.6)"
    )
    rail_mass_lateral: float | None = Field(
        None, gt=0, description="pad layer, rail mass per wheel moving laterally, kg (49.8)"
    )

    @model_validator(mode="after")
    def _band(self) -> TrackSection:
        if self.wavelength_max <= self.wavelength_min:
            raise ValueError(
                f"wavelength_max = {self.wavelength_max} must exceed "
                f"wavelength_min = {self.wavelength_min}"
            )
        return self


class SolverSection(Section):
    """Time integration, physics §9 and the integrator of the bridge issue."""

    dt: float = Field(
        1.0e-4, gt=0, description="integration step h, s [default, assumed; §9: 1e-4–5e-4]"
    )
    rho_inf: float = Field(
        0.9, ge=0, le=1, description="spectral radius at infinity of generalized-α [default]"
    )
    tolerance: float = Field(
        1.0e-7,
        gt=0,
        lt=1,
        description="Newton tolerance: residual relative to the sum of the force norms "
        "[default, assumed: 1e-7; RMS and maxima of the default run move by < 2e-4 relative "
        "against 1e-9, at half the cost]",
    )
    max_iterations: int = Field(20, ge=1, description="Newton iterations per step")
    matrix_reuse_steps: int = Field(
        20,
        ge=1,
        description="steps a factored Newton matrix is reused while Newton contracts "
        "(1: fresh each step) [default, assumed]",
    )
    derailment_lift: float = Field(
        0.025, gt=0, description="wheel lift that stops a run as derailed, m [default, assumed]"
    )


class VehicleSection(Section):
    """The car (physics §11), or a train of identical cars (§7.5)."""

    params: str = Field(
        "crh3",
        description="parameter set: 'crh3' (Velaro/ICE3 values, §11), 'ice3_cn' (the second "
        "published set) or a TOML file of railwind.vehicle.VehicleParams",
    )
    dofs: Literal[35, 42] = Field(35, description="5 DOF per body, or 6 with longitudinal")
    cars: int = Field(
        1,
        ge=1,
        le=8,
        description="identical cars in the train, car 0 leading; each gets its own wind loads, "
        "partially coherent between cars (§7.5) [paper: one car]",
    )
    car_spacing: float = Field(
        25.0,
        gt=0,
        description="distance between neighbouring car centres, m [default, assumed: CRH3/Velaro "
        "intermediate car length 24.775 m, §11]; at least the car-body length",
    )


class BridgeSection(Section):
    """The multi-span box girder (physics §12); unset values take the defaults of
    railwind.bridge.Bridge (data/bridges/default.toml, with provenance)."""

    spans: int | None = Field(None, ge=1, description="number of simply supported spans")
    span_length: float | None = Field(None, gt=0, description="span between bearings, m")
    elements_per_span: int | None = Field(None, ge=2, description="FE elements per span")
    E: float | None = Field(None, gt=0, description="Young's modulus, Pa")
    I_vertical: float | None = Field(None, gt=0, description="vertical bending inertia, m⁴")
    I_lateral: float | None = Field(None, gt=0, description="lateral bending inertia, m⁴")
    J_torsion: float | None = Field(None, gt=0, description="torsion constant, m⁴")
    mass_per_length: float | None = Field(
        None, gt=0, description="mass per length incl. second-stage dead load, kg/m"
    )
    damping_ratio: float | None = Field(None, ge=0, lt=1, description="modal damping ratio")
    cutoff_hz: float | None = Field(None, gt=0, description="highest mode kept, Hz")
    track_offset: float | None = Field(
        None, description="lateral position of the loaded track's centre, m (+ left)"
    )


class RunSection(Section):
    """What runs: speed, record window, seed."""

    speed: float = Field(60.0, gt=0, description="running speed V, m/s [paper base case]")
    seed: int = Field(0, ge=0, lt=2**64, description="seed of every random stream of the run")


class OutputSection(Section):
    """What a run writes."""

    sample_rate: float = Field(200.0, gt=0, description="sampling rate of the written channels, Hz")
    report_span: int | None = Field(
        None, ge=0, description="span whose mid-span is reported (default: the middle one)"
    )
    sperling_segment: float = Field(
        5.0, gt=0, description="segment length of the Sperling FFT, s (GB/T 5599-2019)"
    )
    figures: bool = Field(True, description="write PNG figures")


class Scenario(Section):
    """One run of railwind: every section with its defaults (the paper's base case)."""

    wind: WindSection = Field(default_factory=WindSection)
    vehicle: VehicleSection = Field(default_factory=VehicleSection)
    bridge: BridgeSection = Field(default_factory=BridgeSection)
    track: TrackSection = Field(default_factory=TrackSection)
    solver: SolverSection = Field(default_factory=SolverSection)
    run: RunSection = Field(default_factory=RunSection)
    output: OutputSection = Field(default_factory=OutputSection)

    @model_validator(mode="after")
    def _steps_fit(self) -> Scenario:
        ratio = self.wind.dt_w / self.solver.dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise ValueError(
                f"wind.dt_w = {self.wind.dt_w} s must be an integer multiple of "
                f"solver.dt = {self.solver.dt} s"
            )
        return self

    @model_validator(mode="after")
    def _car_fits_bridge(self) -> Scenario:
        from railwind.bridge import Bridge

        set_values = {k: v for k, v in self.bridge.model_dump().items() if v is not None}
        spec = Bridge(**set_values).resolved()
        length = spec["spans"] * spec["span_length"]
        if self.wind.car.length > length:
            raise ValueError(
                f"wind.car.length = {self.wind.car.length} m is longer than the bridge, "
                f"bridge.spans × bridge.span_length = {length} m"
            )
        return self

    @model_validator(mode="after")
    def _train_fits(self) -> Scenario:
        v = self.vehicle
        if v.cars > 1 and v.car_spacing < self.wind.car.length:
            raise ValueError(
                f"vehicle.car_spacing = {v.car_spacing} m is shorter than the car, "
                f"wind.car.length = {self.wind.car.length} m: the cars would overlap"
            )
        return self

    # -- construction -------------------------------------------------------------------------

    @classmethod
    def default(cls) -> Scenario:
        """The paper's base case: U = 25 m/s at z = 20 m, terrain B, V = 60 m/s, SCFs on,
        Δt_w = 0.05 s."""
        return cls()

    @classmethod
    def from_dict(cls, data: dict[str, Any], *, source: str = "scenario") -> Scenario:
        """A scenario from nested dictionaries; errors name ``source`` and the field's path."""
        try:
            return cls.model_validate(data)
        except ValidationError as error:
            raise ConfigError(_describe(error, source)) from None

    @classmethod
    def from_toml(cls, path: str | Path) -> Scenario:
        """A scenario from a TOML file; missing keys take their defaults."""
        path = Path(path)
        try:
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except OSError as error:
            raise ConfigError(f"cannot read scenario file {path}: {error.strerror}") from None
        except tomllib.TOMLDecodeError as error:
            raise ConfigError(f"{path}: not valid TOML: {error}") from None
        return cls.from_dict(data, source=str(path))

    def with_values(self, values: dict[str, Any]) -> Scenario:
        """A copy with dotted keys replaced, e.g. ``{"wind.U": 30.0, "run.speed": 40.0}``."""
        data = self.model_dump()
        for key, value in values.items():
            node = data
            *parents, leaf = key.split(".")
            for part in parents:
                if not isinstance(node.get(part), dict):
                    raise ConfigError(f"unknown scenario key {key!r}")
                node = node[part]
            if leaf not in node:
                raise ConfigError(f"unknown scenario key {key!r}")
            node[leaf] = value
        return type(self).from_dict(data, source="--set")

    # -- output -------------------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """Every value, nested by section (``None`` values left out, as TOML has no null)."""
        return _drop_none(self.model_dump(mode="json"))

    def to_toml(self) -> str:
        """The scenario as TOML 1.0 text."""
        return tomli_w.dumps(self.to_dict())


def parse_assignment(text: str) -> tuple[str, Any]:
    """``"wind.U=30"`` → ``("wind.U", 30)``: the value is read as a TOML value, else a string."""
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"--set expects key=value, got {text!r}")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return key.strip(), value


def _describe(error: ValidationError, source: str) -> str:
    lines = []
    for item in error.errors():
        path = ".".join(str(p) for p in item["loc"]) or "(root)"
        if item["type"] == "extra_forbidden":
            lines.append(f"{source}: unknown key {path!r}")
        elif not item["loc"] or isinstance(item.get("input"), dict):
            # a check across keys names them itself; the input is a whole section
            prefix = "" if not item["loc"] else f"{path}: "
            lines.append(f"{source}: {prefix}{item['msg'].removeprefix('Value error, ')}")
        else:
            lines.append(f"{source}: {path} = {item.get('input')!r}: {item['msg']}")
    return "; ".join(lines)


def _drop_none(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _drop_none(v) for k, v in node.items() if v is not None}
    return node
