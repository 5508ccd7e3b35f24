"""Study runner: case matrices, results independent of the workers, atomic per-case files,
resume after an interruption, a failing case recorded, and a Dask cluster as the executor."""

import json

import pytest
import study_cases

from railwind import ConfigError
from railwind.study import STUDIES, Case, case_matrix, run_cases


def _summaries(results):
    return [(r.case.name, r.status, r.summary) for r in results]


def test_case_matrices_have_every_value_with_and_without_scf():
    assert len(case_matrix("vehicle-speed")) == 10
    assert len(case_matrix("wind-speed", seeds=3)) == 30
    assert len(case_matrix("discretization")) == 2 * len(STUDIES["discretization"])
    names = [c.name for c in case_matrix("vehicle-speed")]
    assert names[:2] == ["speed=40-scf-s0", "speed=40-noscf-s0"]
    with pytest.raises(ConfigError, match="unknown study"):
        case_matrix("bridge-length")


def test_pool_results_equal_serial_results(tmp_path):
    cases = case_matrix("vehicle-speed")[:6]
    serial = run_cases(cases, study_cases.car_load_stats, tmp_path / "serial")
    pooled = run_cases(cases, study_cases.car_load_stats, tmp_path / "pool", workers=2)
    assert _summaries(serial) == _summaries(pooled)
    # with SCF the buffeting is weaker than without, case by case (same phases)
    assert serial[0].summary["side_std"] < serial[1].summary["side_std"]


def test_rerun_resumes_and_reruns_only_what_is_missing(tmp_path):
    cases = case_matrix("wind-speed")[:4]
    first = run_cases(cases, study_cases.car_load_stats, tmp_path)
    (tmp_path / "cases" / f"{cases[1].name}.json").unlink()
    (tmp_path / "cases" / f"{cases[2].name}.json").write_text("{ truncated")
    seen = []
    again = run_cases(cases, study_cases.car_load_stats, tmp_path, progress=seen.append)
    assert _summaries(again) == _summaries(first)
    assert len(seen) == 4
    assert not list((tmp_path / "cases").glob(".tmp-*"))


def test_a_failing_case_is_recorded_and_the_study_goes_on(tmp_path):
    cases = case_matrix("vehicle-speed")
    results = run_cases(cases, study_cases.fails_at_70, tmp_path)
    failed = [r for r in results if r.status == "failed"]
    assert [r.case.values["run.speed"] for r in failed] == [70.0, 70.0]
    assert "diverged" in failed[0].error
    stored = json.loads((tmp_path / "cases" / f"{failed[0].case.name}.json").read_text())
    assert stored["status"] == "failed"
    assert sum(r.status == "ok" for r in results) == 8


def test_changed_overrides_are_not_taken_from_disk(tmp_path):
    case = Case("only", {"run.speed": 40.0})
    run_cases([case], study_cases.car_load_stats, tmp_path)
    moved = Case("only", {"run.speed": 80.0})
    (result,) = run_cases([moved], study_cases.car_load_stats, tmp_path)
    assert result.case == moved


def test_dask_cluster_gives_the_same_results(tmp_path):
    distributed = pytest.importorskip("distributed")
    cases = case_matrix("vehicle-speed")[:4]
    serial = run_cases(cases, study_cases.car_load_stats, tmp_path / "serial")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        on_dask = run_cases(
            cases,
            study_cases.car_load_stats,
            tmp_path / "dask",
            scheduler=cluster.scheduler_address,
        )
    assert _summaries(on_dask) == _summaries(serial)
