"""Bad study options: ``railwind study`` answers each with one line naming the option and exit
code 2, before it computes anything; the API (:func:`run_cases`, :func:`case_matrix`) raises
:class:`ConfigError` naming the argument."""

import numpy as np
import pytest
import study_cases
from typer.testing import CliRunner

import railwind.study
from railwind import ConfigError
from railwind.cli import app
from railwind.study import Case, case_matrix, run_cases


@pytest.fixture
def synthetic(monkeypatch):
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.synthetic_case)


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["vehicle-speed", "--workers", "0"], "--workers"),
        (["vehicle-speed", "--workers", "-3"], "--workers"),
        (["vehicle-speed", "--seeds", "0"], "--seeds"),
        (["wind-speed", "--seeds", "-1"], "--seeds"),
        (["vehicle-speed", "--set", "run.speed=30"], "run.speed"),
        (["wind-speed", "--set", "wind.U=30"], "wind.U"),
        (["discretization", "--set", "wind.dt_w=0.02"], "wind.dt_w"),
        (["vehicle-speed", "--set", "run.seed=4"], "run.seed"),
        (["vehicle-speed", "--set", "wind.scf=false"], "wind.scf"),
        (["vehicle-speed", "--set", "speed"], "--set"),
        (["vehicle-speed", "--scheduler", "not a url"], "--scheduler"),
        (["vehicle-speed", "--scheduler", "tcp://host:port"], "--scheduler"),
        (["vehicle-speed", "--scheduler", "foo://host:8786"], "--scheduler"),
        (["vehicle-speed", "--scheduler", ""], "--scheduler"),
        (["bridge-length"], "bridge-length"),
    ],
)
def test_a_bad_option_is_one_line_naming_it(tmp_path, synthetic, args, named):
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["study", *args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    assert named in lines[0]
    assert not (out / "cases").exists()  # refused before any case ran


def test_a_set_of_another_key_is_taken(tmp_path, synthetic):
    args = ["study", "vehicle-speed", "--set", "wind.U=30", "--out", str(tmp_path)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("workers", [0, -3, 2.0, 1.5, "2", True, None, np.float64(2.0)])
def test_run_cases_rejects_a_bad_worker_count(tmp_path, workers):
    with pytest.raises(ConfigError, match="workers"):
        run_cases([Case("a")], study_cases.synthetic_summary, tmp_path, workers=workers)
    assert not (tmp_path / "cases").exists()


@pytest.mark.parametrize("workers", [np.int64(1), np.int32(2)])
def test_run_cases_takes_numpy_integers(tmp_path, workers):
    cases = case_matrix("vehicle-speed")[:2]
    results = run_cases(cases, study_cases.synthetic_summary, tmp_path, workers=workers)
    assert [r.status for r in results] == ["ok", "ok"]


@pytest.mark.parametrize("scheduler", ["not a url", "tcp://host:port", "foo://host:1", ""])
def test_run_cases_rejects_a_bad_scheduler_address(tmp_path, scheduler):
    pytest.importorskip("distributed")
    with pytest.raises(ConfigError, match="scheduler"):
        run_cases([Case("a")], study_cases.synthetic_summary, tmp_path, scheduler=scheduler)


@pytest.mark.parametrize("seeds", [0, -1, 1.5, 2.0, "2", True])
def test_case_matrix_rejects_a_bad_seed_count(seeds):
    with pytest.raises(ConfigError, match="seeds"):
        case_matrix("wind-speed", seeds=seeds)


def test_case_matrix_takes_a_numpy_seed_count():
    assert len(case_matrix("wind-speed", seeds=np.int64(2))) == 20


@pytest.mark.parametrize("study", ["bridge-length", "", "Vehicle-Speed"])
def test_case_matrix_rejects_an_unknown_study(study):
    with pytest.raises(ConfigError, match="unknown study"):
        case_matrix(study)
