"""The paper's studies on coupled runs, small but real: one short span, Δt = 5e-4 s."""

import csv

import pytest
from typer.testing import CliRunner

from railwind.cli import app

SMALL = {
    "bridge.spans": 1,
    "track.approach_before": 30.0,
    "track.approach_after": 5.0,
    "solver.dt": 5e-4,
    "wind.scf_form": "exponential",
    "wind.bridge_loads": False,
}


@pytest.mark.slow
def test_vehicle_speed_study_writes_tables_and_resumes(tmp_path):
    args = ["study", "vehicle-speed", "--out", str(tmp_path), "--workers", "2"]
    for key, value in SMALL.items():
        args += ["--set", f"{key}={str(value).lower() if isinstance(value, bool) else value}"]
    first = CliRunner().invoke(app, args)
    assert first.exit_code == 0, first.output
    assert "10 of 10 runs ok" in first.output
    with (tmp_path / "summary.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 10
    noscf = [r for r in rows if r["scf"] == "False"]
    assert all(r["vehicle.carbody_lateral_acc_rms.error_pct"] for r in noscf)
    # a rerun finds every case on disk and computes nothing
    again = CliRunner().invoke(app, args)
    assert again.exit_code == 0 and "10 of 10 runs ok" in again.output


@pytest.mark.slow
def test_discretization_study_on_two_workers_writes_deviations_and_figures(tmp_path):
    args = ["study", "discretization", "--out", str(tmp_path), "--workers", "2"]
    for key, value in SMALL.items():
        args += ["--set", f"{key}={str(value).lower() if isinstance(value, bool) else value}"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "50 of 50 runs ok" in result.output
    with (tmp_path / "summary.csv").open() as handle:
        means = {
            (r["wind.U"], r["run.speed"], r["scf"], r["wind.dt_w"]): float(
                r["vehicle.carbody_vertical_acc_rms.mean"]
            )
            for r in csv.DictReader(handle)
        }
    with (tmp_path / "deviations.csv").open() as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 50
    name = "vehicle.carbody_vertical_acc_rms.deviation_pct"
    for row in table:
        flow = (row["wind.U"], row["run.speed"], row["scf"])
        finest = means[(*flow, "0.01")]
        expected = (means[(*flow, row["wind.dt_w"])] - finest) / finest * 100.0
        assert float(row[name]) == pytest.approx(expected, rel=1e-9, abs=1e-12)
        assert float(row["ds"]) == pytest.approx(float(row["run.speed"]) * float(row["wind.dt_w"]))
    for figure in ("fig07_carbody_vertical_acc", "fig08_bridge_vertical_acc"):
        assert (tmp_path / f"{figure}.png").stat().st_size > 20_000
