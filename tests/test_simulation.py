"""One coupled run end to end, on a short case: one span, a short approach, Δt = 2e-4 s.
Static equilibrium, the summary keys, result files, the CLI, and the shared wind phases."""

import json

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

import railwind
from railwind.cli import app

SHORT = {
    "bridge.spans": 1,
    "track.approach_before": 30.0,
    "track.approach_after": 5.0,
    "solver.dt": 2e-4,
    "wind.scf_form": "exponential",
    "output.figures": False,
}


@pytest.fixture(scope="module")
def runs():
    base = railwind.Scenario.default().with_values(SHORT)
    return {
        scf: railwind.simulate(base.with_values({"wind.scf": scf}), seed=2) for scf in (True, False)
    }


def test_short_crossing_completes_from_a_tight_equilibrium(runs):
    summary = runs[True].summary
    assert summary["status"] == "completed", summary["detail"]
    assert summary["equilibrium"]["residual_acceleration"] < 0.01
    for key in (
        "carbody_lateral_acc_rms",
        "carbody_vertical_acc_rms",
        "derailment_coefficient_rms",
        "wheel_load_reduction_rms",
        "wheel_rail_vertical_force_rms",
        "wheel_rail_lateral_force_max",
    ):
        assert np.isfinite(summary["vehicle"][key]), key
    # one span at 60 m/s keeps the car on the bridge < 2 s: too short for Sperling's 0.5 Hz line
    assert summary["vehicle"]["sperling_lateral"] is None
    assert summary["bridge"]["midspan_vertical_acc_rms"] > 0.0
    # the static state (gravity only: the wind fades in from t = 0) carries the weight evenly
    mass = 47800.0 + 2 * 3500.0 + 4 * 1800.0
    ch = runs[True].channels
    for w in range(4):
        for side in ("left", "right"):
            assert ch[f"P_w{w}_{side}"][0] == pytest.approx(mass * 9.81 / 8, rel=1e-6)
    # the wind (along +y, towards the left rail) loads the leeward wheels
    assert np.mean(ch["P_w0_left"]) > np.mean(ch["P_w0_right"]) + 5e3


def test_runs_with_and_without_scf_differ_only_by_the_scf(runs):
    a = runs[True].channels["carbody_lateral_acc"]
    b = runs[False].channels["carbody_lateral_acc"]
    assert np.corrcoef(a, b)[0, 1] > 0.9  # same phases
    assert not np.array_equal(a, b)
    static = runs[True].channels["P_w0_left"][0]
    assert static == pytest.approx(runs[False].channels["P_w0_left"][0], rel=1e-9)


def test_result_files_hold_every_channel_with_units(runs, tmp_path):
    out = runs[True].save(tmp_path)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed"
    with h5py.File(out / "timeseries.h5") as h5:
        assert h5["carbody_lateral_acc"].attrs["units"] == "m/s2"
        assert h5["time"].shape == h5["P_w3_right"].shape
    assert railwind.Scenario.from_toml(out / "scenario.toml").run.seed == 2


def test_run_command_writes_its_files(tmp_path):
    args = ["run", "--out", str(tmp_path), "--seed", "1"]
    for key, value in {**SHORT, "wind.enabled": False}.items():
        args += ["--set", f"{key}={str(value).lower() if isinstance(value, bool) else value}"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "vehicle.carbody_lateral_acc_rms" in result.output
    assert (tmp_path / "summary.json").exists() and (tmp_path / "timeseries.h5").exists()


def test_bad_override_is_reported_by_name(tmp_path):
    result = CliRunner().invoke(app, ["run", "--out", str(tmp_path), "--set", "wind.UU=3"])
    assert result.exit_code == 2 and "wind.UU" in result.output
