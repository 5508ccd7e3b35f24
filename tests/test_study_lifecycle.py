"""A study's lifecycle: Ctrl-C stops it after the running cases, stored, with exit code 130;
a second Ctrl-C aborts; SIGKILL of its leader leaves no process behind; an interrupted and
resumed study writes the same tables as one run at one go (timing apart). The leaders run
``railwind study`` in a subprocess on cases that only sleep (no physics)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import study_cases
from typer.testing import CliRunner

import railwind.study
from railwind.cli import app
from railwind.study import StudyInterrupted, case_matrix, physics_of, run_cases

TESTS = Path(__file__).parent

#: A ``railwind study`` whose cases sleep (:func:`study_cases.sleeping_case`).
LEADER = (
    "import railwind.study, study_cases; "
    "railwind.study.simulate_case = study_cases.sleeping_case; "
    "from railwind.cli import main; main()"
)

needs_proc = pytest.mark.skipif(
    not Path("/proc/self/stat").exists(), reason="finds the processes in /proc"
)


def _processes() -> dict[int, tuple[int, str, int]]:
    """Every process: pid → (parent pid, state, start time in clock ticks)."""
    table = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue  # ended meanwhile
            fields = stat.rsplit(")", 1)[1].split()
            table[int(entry.name)] = (int(fields[1]), fields[0], int(fields[19]))
    return table


def _descendants(root: int) -> dict[int, int]:
    """The processes below ``root`` (children, recursively): pid → start time."""
    table = _processes()
    found = {root}
    while True:
        more = {pid for pid, (parent, *_) in table.items() if parent in found} - found
        if not more:
            break
        found |= more
    return {pid: table[pid][2] for pid in found - {root}}


def _alive(processes: dict[int, int]) -> list[int]:
    """Those of ``processes`` still running: same pid, same start time, not a zombie."""
    table = _processes()
    return [
        pid
        for pid, started in processes.items()
        if pid in table and table[pid][2] == started and table[pid][1] != "Z"
    ]


def _alive_after(processes: dict[int, int], seconds: float) -> list[int]:
    """Those of ``processes`` still running ``seconds`` from now (or none sooner)."""
    deadline = time.monotonic() + seconds
    while (alive := _alive(processes)) and time.monotonic() < deadline:
        time.sleep(0.05)
    return alive


def _start(tmp_path: Path, *args: str, sleep: float) -> tuple[subprocess.Popen, Path]:
    """A study leader in a session of its own (its own process group, as a terminal's
    foreground job), and the folder where its cases note that they started."""
    started = tmp_path / "started"
    started.mkdir()
    env = os.environ | {
        "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")]),
        "RAILWIND_TEST_STARTED": str(started),
        "RAILWIND_TEST_SLEEP": str(sleep),
        "RAILWIND_THREADS": "1",
        "COLUMNS": "200",
    }
    command = [sys.executable, "-c", LEADER, "study", "vehicle-speed", "--out", str(tmp_path)]
    leader = subprocess.Popen(
        [*command, *args],
        env=env,
        start_new_session=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    return leader, started


def _wait_until_started(leader: subprocess.Popen, started: Path, count: int) -> None:
    deadline = time.monotonic() + 60.0
    while len(list(started.iterdir())) < count:
        assert leader.poll() is None, leader.communicate()[0]
        assert time.monotonic() < deadline, "the cases did not start"
        time.sleep(0.05)


def _stored(tmp_path: Path) -> list[str]:
    return sorted(p.stem for p in (tmp_path / "cases").glob("*.json"))


def _kill(processes) -> None:
    for pid in processes:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


@needs_proc
def test_sigkill_of_the_leader_leaves_no_process_behind(tmp_path):
    leader, started = _start(tmp_path, "--workers", "2", sleep=60.0)
    family = {}
    try:
        _wait_until_started(leader, started, 2)
        family = _descendants(leader.pid)
        assert len(family) >= 3  # two workers and the resource tracker
        leader.kill()
        leader.wait()
        assert _alive_after(family, 5.0) == []
    finally:
        _kill(_alive(family) if family else [])
        leader.kill()
        leader.communicate()


@needs_proc
@pytest.mark.parametrize("workers", [2, 1])
def test_ctrl_c_stores_the_running_cases_and_exits_130(tmp_path, workers):
    leader, started = _start(tmp_path, "--workers", str(workers), sleep=3.0)
    family = {}
    try:
        _wait_until_started(leader, started, workers)
        family = _descendants(leader.pid)
        os.killpg(leader.pid, signal.SIGINT)  # as the terminal does: the whole group
        output, _ = leader.communicate(timeout=60)
    finally:
        leader.kill()
    assert leader.returncode == 130, output
    running = sorted(p.name for p in started.iterdir())
    assert _stored(tmp_path) == running  # the running cases, stored, and no other
    lines = [line for line in output.splitlines() if "run the same command again" in line]
    assert lines == [
        f"interrupted: {workers} of 10 runs stored in {tmp_path / 'cases'}, {10 - workers} "
        "left; run the same command again to resume"
    ]
    assert not (tmp_path / "cases.csv").exists()
    assert "Traceback" not in output
    assert _alive_after(family, 5.0) == []


@needs_proc
def test_a_second_ctrl_c_aborts_the_running_cases(tmp_path):
    leader, started = _start(tmp_path, "--workers", "2", sleep=60.0)
    family = {}
    try:
        _wait_until_started(leader, started, 2)
        family = _descendants(leader.pid)
        os.killpg(leader.pid, signal.SIGINT)
        time.sleep(0.5)
        os.killpg(leader.pid, signal.SIGINT)
        output, _ = leader.communicate(timeout=20)  # not the 60 s the cases would take
    finally:
        leader.kill()
        _kill(_alive(family) if family else [])
    assert leader.returncode == 130, output
    assert "aborted" in output and "0 of 10 runs stored" in output
    assert _stored(tmp_path) == []
    assert not list((tmp_path / "cases").glob(".tmp-*"))
    assert "Traceback" not in output
    assert _alive_after(family, 5.0) == []


@needs_proc
def test_the_workers_watchdog_ends_a_worker_whose_parent_died(tmp_path):
    # the fallback where the kernel cannot kill the worker: a child that only runs the
    # watchdog, under a parent that is then killed
    child = (
        "import sys, threading, time; from railwind._pool import _watch_parent; "
        "threading.Thread(target=_watch_parent, args=(int(sys.argv[1]), 0.05)).start(); "
        "time.sleep(60)"
    )
    parent = (
        "import os, subprocess, sys, time; "
        f"p = subprocess.Popen([sys.executable, '-c', {child!r}, str(os.getpid())]); "
        "print(p.pid, flush=True); time.sleep(60)"
    )
    middle = subprocess.Popen([sys.executable, "-c", parent], stdout=subprocess.PIPE, text=True)
    pid = int(middle.stdout.readline())
    family = {pid: _processes()[pid][2]}
    middle.kill()
    middle.communicate()
    alive = _alive_after(family, 5.0)
    _kill(alive)
    assert alive == []


# -- the tables of an interrupted and resumed study equal those of one run at one go ---------


def _study(out: Path, *args: str) -> tuple[int, str]:
    result = CliRunner().invoke(app, ["study", "vehicle-speed", "--out", str(out), *args])
    return result.exit_code, result.output


def test_interrupted_and_resumed_study_writes_the_same_tables(tmp_path, monkeypatch):
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.timed_case)
    assert _study(tmp_path / "straight")[0] == 0
    # Ctrl-C while a case runs on the pool; resumed serially
    monkeypatch.setenv("RAILWIND_TEST_LEADER", str(os.getpid()))
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.interrupting_case)
    code, output = _study(tmp_path / "resumed", "--workers", "2")
    assert code == 130, output
    stored = _stored(tmp_path / "resumed")
    assert study_cases.INTERRUPT_AT in stored and len(stored) < 10
    monkeypatch.setattr(railwind.study, "simulate_case", study_cases.timed_case)
    assert _study(tmp_path / "resumed")[0] == 0
    for table in ("cases.csv", "summary.csv"):
        straight = (tmp_path / "straight" / table).read_bytes()
        assert (tmp_path / "resumed" / table).read_bytes() == straight, table
        assert b"timing." not in straight and b"vehicle.sperling_lateral" in straight
    # the timing is in its own table, and differs from run to run
    straight, resumed = (
        (tmp_path / folder / "timing.csv").read_text().splitlines()
        for folder in ("straight", "resumed")
    )
    assert straight[0] == resumed[0] == "case,timing.wall_s,timing.steps"
    assert len(straight) == len(resumed) == 11 and straight != resumed


def test_ctrl_c_on_a_dask_cluster_keeps_what_arrives(tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    cases = case_matrix("vehicle-speed")
    monkeypatch.setenv("RAILWIND_TEST_LEADER", str(os.getpid()))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        with pytest.raises(StudyInterrupted) as stop:
            run_cases(
                cases, study_cases.interrupting, tmp_path, scheduler=cluster.scheduler_address
            )
    stored = _stored(tmp_path)
    assert study_cases.INTERRUPT_AT in stored
    assert stop.value.stored == len(stored) < 10 and not stop.value.aborted
    # resumed serially: the same results as a study run at one go
    resumed = run_cases(cases, study_cases.timed_summary, tmp_path)
    straight = run_cases(cases, study_cases.timed_summary, tmp_path / "straight")
    assert [(r.case, r.status, physics_of(r.summary)) for r in resumed] == [
        (r.case, r.status, physics_of(r.summary)) for r in straight
    ]
