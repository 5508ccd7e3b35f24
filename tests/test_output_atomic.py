"""Result folders are written whole or not at all: a refused or failed save leaves the old
folder byte for byte, raises OutputError naming the temporary folder that keeps the new result,
and a rerun replaces the old folder only when told to. The CLI checks its --out before it
computes. Study tables are replaced in one rename."""

import json
import os
import shutil
import stat
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

import railwind
from railwind.cli import app
from railwind.errors import OutputError, RailwindError
from railwind.output import replaced_file, staged_folder
from railwind.simulation import Result
from railwind.study import write_table


def _result(level: float = 1.0) -> Result:
    """A small result whose channels carry ``level``, to tell a new one from an old one (the
    save does not depend on how the channels were computed)."""
    t = np.linspace(0.0, 1.0, 11)
    return Result(
        scenario=railwind.Scenario.default().with_values({"output.figures": False}),
        channels={"time": t, "carbody_lateral_acc": level * np.sin(t)},
        units={"carbody_lateral_acc": "m/s2"},
        summary={"status": "completed", "detail": "", "level": level},
        window=(0.2, 0.8),
    )


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path → bytes)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def _kept_folder(error: OutputError) -> Path:
    message = str(error)
    assert "the new result is kept in " in message, message
    return Path(message.split("the new result is kept in ")[1].split(";")[0])


def _holds(folder: Path, result: Result) -> None:
    """``folder`` holds ``result``'s channels, readable by h5py in the usual layout."""
    with h5py.File(folder / "timeseries.h5") as h5:
        assert h5["carbody_lateral_acc"].attrs["units"] == "m/s2"
        np.testing.assert_array_equal(
            h5["carbody_lateral_acc"][()], result.channels["carbody_lateral_acc"]
        )
        assert h5.attrs["status"] == "completed"


def _old_run(parent: Path) -> tuple[Path, dict[str, bytes]]:
    out = parent / "out"
    _result(level=1.0).save(out)
    (out / "stale.png").write_bytes(b"a figure of an earlier run")
    return out, _snapshot(out)


def _leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


@contextmanager
def _frozen(folder: Path):
    """``folder`` in which no entry can be made, renamed or removed: read-only for a user,
    immutable (``chattr +i``) for root, who ignores permissions."""
    if os.geteuid() != 0:
        folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
        try:
            yield
        finally:
            folder.chmod(stat.S_IRWXU)
        return
    if shutil.which("chattr") is None:
        pytest.skip("root ignores permissions and chattr is missing")
    done = subprocess.run(["chattr", "+i", str(folder)], capture_output=True, check=False)
    if done.returncode != 0:
        pytest.skip(f"root ignores permissions and chattr +i fails here: {done.stderr!r}")
    try:
        yield
    finally:
        subprocess.run(["chattr", "-i", str(folder)], check=True)


# -- a new folder, a rerun, a replacement ---------------------------------------------------------


def test_a_save_moves_one_complete_folder_into_place(tmp_path):
    result = _result()
    out = result.save(tmp_path / "out")
    assert sorted(p.name for p in out.iterdir()) == [
        "scenario.toml",
        "summary.json",
        "timeseries.h5",
    ]
    assert json.loads((out / "summary.json").read_text())["level"] == 1.0
    _holds(out, result)
    assert _leftovers(tmp_path) == []
    # the folder gets the permissions of mkdir, not the private ones of a temporary folder
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o777 & ~umask


def test_a_rerun_into_a_full_folder_is_refused_and_keeps_both(tmp_path):
    out, before = _old_run(tmp_path)
    new = _result(level=2.0)
    with pytest.raises(OutputError) as caught:
        new.save(out)
    message = str(caught.value)
    assert str(out) in message and "summary.json" in message and "overwrite=True" in message
    assert _snapshot(out) == before
    kept = _kept_folder(caught.value)
    assert kept.parent == tmp_path
    _holds(kept, new)


def test_overwrite_replaces_the_whole_folder_and_no_stale_file_survives(tmp_path):
    out, _ = _old_run(tmp_path)
    # a directory named like a file broke the in-place save
    (out / "timeseries.h5").unlink()
    (out / "timeseries.h5").mkdir()
    new = _result(level=3.0)
    new.save(out, overwrite=True)
    assert not (out / "stale.png").exists()
    _holds(out, new)
    assert json.loads((out / "summary.json").read_text())["level"] == 3.0
    assert _leftovers(tmp_path) == []


def test_a_folder_railwind_did_not_write_is_never_replaced(tmp_path):
    out = tmp_path / "notes"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(OutputError, match=r"notes\.txt.*never replaced") as caught:
        _result().save(out, overwrite=True)
    assert (out / "notes.txt").read_text() == "mine"
    _holds(_kept_folder(caught.value), _result())


def test_output_error_is_a_railwind_error_and_an_os_error():
    assert issubclass(OutputError, RailwindError) and issubclass(OutputError, OSError)


# -- failures: the old folder untouched, the new result kept and named ---------------------------


def test_a_save_onto_a_file_leaves_the_file_and_keeps_the_result(tmp_path):
    target = tmp_path / "out"
    target.write_bytes(b"not a folder")
    new = _result(level=4.0)
    with pytest.raises(OutputError, match="not a folder") as caught:
        new.save(target, overwrite=True)
    assert str(target) in str(caught.value)
    assert target.read_bytes() == b"not a folder"
    _holds(_kept_folder(caught.value), new)


def test_a_save_beside_which_nothing_can_be_written_keeps_the_result_elsewhere(tmp_path):
    out, before = _old_run(tmp_path)
    new = _result(level=5.0)
    with _frozen(tmp_path), pytest.raises(OutputError) as caught:
        new.save(out, overwrite=True)
    kept = _kept_folder(caught.value)
    try:
        assert str(out) in str(caught.value)
        assert _snapshot(out) == before
        assert kept.parent != tmp_path
        _holds(kept, new)
    finally:
        shutil.rmtree(kept)


def test_a_move_that_fails_leaves_the_old_folder_and_keeps_the_new(tmp_path):
    out, before = _old_run(tmp_path)
    new = _result(level=6.0)
    staging = tmp_path / ".out.tmp-test"
    staging.mkdir()
    with _frozen(tmp_path), pytest.raises(OutputError, match="cannot move") as caught:
        with staged_folder(out, overwrite=True, staging=staging) as folder:
            new.write_files(folder)
    assert _snapshot(out) == before
    assert _kept_folder(caught.value) == staging
    _holds(staging, new)


def test_a_new_folder_that_cannot_be_moved_in_puts_the_old_one_back(tmp_path):
    # a staging folder on another file system: the old folder is renamed aside, the new one's
    # rename fails (EXDEV), and the old one must come back under its name
    elsewhere = Path("/dev/shm")
    if not elsewhere.is_dir() or elsewhere.stat().st_dev == tmp_path.stat().st_dev:
        pytest.skip("needs a second file system at /dev/shm")
    out, before = _old_run(tmp_path)
    new = _result(level=8.0)
    staging = Path(tempfile.mkdtemp(dir=elsewhere, prefix="railwind-test-"))
    try:
        with pytest.raises(OutputError, match="cannot move") as caught:
            with staged_folder(out, overwrite=True, staging=staging) as folder:
                new.write_files(folder)
        assert _snapshot(out) == before
        assert _leftovers(tmp_path) == []
        assert _kept_folder(caught.value) == staging
        _holds(staging, new)
    finally:
        shutil.rmtree(staging)


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_save_onto_a_full_disk_leaves_the_old_folder_and_keeps_what_was_written(tmp_path):
    out, before = _old_run(tmp_path)
    new = _result(level=7.0)
    # a staging folder whose summary.json is a full disk: the write fails on flush
    staging = tmp_path / ".out.tmp-full"
    staging.mkdir()
    (staging / "summary.json").symlink_to("/dev/full")
    with pytest.raises(OutputError) as caught:
        with staged_folder(out, overwrite=True, staging=staging) as folder:
            new.write_files(folder)
    message = str(caught.value)
    assert "summary.json: No space left on device" in message and "\n" not in message
    assert _snapshot(out) == before
    assert _kept_folder(caught.value) == staging
    # the other files are still written: the channels are not lost
    _holds(staging, new)
    assert railwind.Scenario.from_toml(staging / "scenario.toml").run.seed == new.scenario.run.seed


def test_a_failure_outside_writing_leaves_no_empty_temporary_folder(tmp_path):
    with pytest.raises(KeyError), staged_folder(tmp_path / "out"):
        raise KeyError("computing failed before anything was written")
    assert list(tmp_path.iterdir()) == []


# -- the CLI: --out checked before computing, --force replaces ----------------------------------


def test_run_into_a_full_folder_exits_2_naming_force_before_simulating(tmp_path):
    out, before = _old_run(tmp_path)
    # the unknown key would be reported by the scenario: the --out check comes first
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "run", "--out", str(out), "--set", "wind.UU=3"],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "COLUMNS": "60"},
    )
    assert done.returncode == 2
    lines = [line for line in (done.stdout + done.stderr).splitlines() if line.strip()]
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: --out:") and "--force" in lines[0] and str(out) in lines[0]
    assert "wind.UU" not in lines[0] and "Traceback" not in done.stderr
    assert _snapshot(out) == before


def test_contact_rerun_needs_force_and_then_replaces_the_folder(tmp_path):
    out = tmp_path / "contact"
    args = ["contact", "--out", str(out)]
    assert CliRunner().invoke(app, args).exit_code == 0
    (out / "stale.png").write_bytes(b"old")
    before = _snapshot(out)
    refused = CliRunner().invoke(app, args)
    assert refused.exit_code == 2 and "--force" in refused.output
    assert _snapshot(out) == before
    replaced = CliRunner().invoke(app, [*args, "--force"])
    assert replaced.exit_code == 0, replaced.output
    assert not (out / "stale.png").exists() and (out / "geometry.png").exists()
    assert _leftovers(tmp_path) == []


def test_contact_onto_a_file_is_refused_before_computing(tmp_path):
    target = tmp_path / "out"
    target.write_bytes(b"keep me")
    result = CliRunner().invoke(app, ["contact", "--out", str(target), "--force"])
    assert result.exit_code == 2 and "--out" in result.output and "not a folder" in result.output
    assert target.read_bytes() == b"keep me"
    assert list(tmp_path.iterdir()) == [target]


# -- files in a live folder: one rename -----------------------------------------------------------


class _Unprintable:
    def __str__(self) -> str:
        raise RuntimeError("a value that cannot be written")


def test_a_failed_table_write_leaves_the_old_table(tmp_path):
    path = write_table([{"case": "a", "value": 1.0}], tmp_path / "summary.csv")
    before = path.read_bytes()
    with pytest.raises(RuntimeError, match="cannot be written"):
        write_table([{"case": "b", "value": 2.0}, {"case": "c", "value": _Unprintable()}], path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.csv"]
    write_table([{"case": "b", "value": 2.0}], path)
    assert path.read_text().splitlines() == ["case,value", "b,2.0"]


def test_a_replaced_file_has_the_permissions_of_open(tmp_path):
    with replaced_file(tmp_path / "table.csv") as temporary:
        temporary.write_text("x\n")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "table.csv").stat().st_mode) == 0o666 & ~umask
