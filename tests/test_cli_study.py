"""``railwind study`` end to end on made-up results (the evaluator replaced, no simulation):
the tables with intervals over seeds, the deviation table and the figures."""

import csv

import pytest
import study_cases
from typer.testing import CliRunner

import railwind.study
from railwind.cli import app


def _read(path):
    with path.open() as handle:
        return list(csv.DictReader(handle))


@pytest.fixture
def synthetic(monkeypatch):
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.synthetic_case)


def test_discretization_study_writes_deviations_and_figures(tmp_path, synthetic):
    args = ["study", "discretization", "--seeds", "2", "--out", str(tmp_path)]
    result = CliRunner().invoke(app, [*args, "--set", "bridge.spans=1"])
    assert result.exit_code == 0, result.output
    assert "100 of 100 runs ok" in result.output
    summary = _read(tmp_path / "summary.csv")
    assert len(summary) == 25 * 2
    row = next(r for r in summary if r["run.speed"] == "40.0" and r["wind.dt_w"] == "0.05")
    # two seeds with factors 1 and 1.05: half-width t(0.975, 1)·s/√2 = 12.706·|x1 − x0|/2
    x0 = study_cases.synthetic_summary(railwind.study.Case("a", {"run.speed": 40.0}))
    x0 = x0["vehicle.carbody_vertical_acc_rms"]
    half = 12.7062047 * 0.05 * x0 / 2
    assert float(row["vehicle.carbody_vertical_acc_rms.ci95"]) == pytest.approx(half, rel=1e-6)
    table = _read(tmp_path / "deviations.csv")
    at = next(r for r in table if r["run.speed"] == "80.0" and r["wind.dt_w"] == "0.05")
    assert float(at["ds"]) == pytest.approx(4.0)
    assert float(at["vehicle.carbody_vertical_acc_rms.deviation_pct"]) == pytest.approx(
        (1.08 / 1.4 - 1) * 100.0
    )
    for name in ("fig07_carbody_vertical_acc", "fig08_bridge_vertical_acc"):
        assert (tmp_path / f"{name}.png").stat().st_size > 20_000


def test_vehicle_speed_study_writes_the_papers_figures(tmp_path, synthetic):
    result = CliRunner().invoke(app, ["study", "vehicle-speed", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for name in ("fig10_vehicle", "fig11_bridge", "relative_error"):
        assert (tmp_path / f"{name}.png").stat().st_size > 20_000
    noscf = [r for r in _read(tmp_path / "summary.csv") if r["scf"] == "False"]
    errors = [float(r["bridge.midspan_lateral_acc_rms.error_pct"]) for r in noscf]
    assert errors == pytest.approx([20.0] * 5)
    assert not (tmp_path / "deviations.csv").exists()


def test_a_study_with_a_derailed_run_exits_non_zero_and_keeps_it(tmp_path, monkeypatch):
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.derailing_case)
    result = CliRunner().invoke(app, ["study", "vehicle-speed", "--out", str(tmp_path)])
    assert result.exit_code == 1, result.output
    assert "9 of 10 runs ok" in result.output
    assert "speed=80-noscf-s0" in result.output and "derailed" in result.output
    cases = {r["case"]: r for r in _read(tmp_path / "cases.csv")}
    assert cases["speed=80-noscf-s0"]["status"] == "derailed"
    assert "lifted" in cases["speed=80-noscf-s0"]["error"]
    summary = _read(tmp_path / "summary.csv")
    assert len(summary) == 9  # the derailed run is left out of the tables
