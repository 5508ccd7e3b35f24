"""The ``railwind wind`` command: table, CSV, summary and figures of the base case."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import railwind.wind as w


@pytest.fixture(scope="module")
def wind_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("wind")
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "wind", "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return out, done.stdout


def test_wind_command_prints_the_table_and_writes_its_files(wind_out):
    out, stdout = wind_out
    assert "J_u²" in stdout and "Vr = 2.4" in stdout
    for name in ("wind.csv", "summary.json", "scf.png", "spectra.png", "coherence.png"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "scf.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_wind_csv_holds_the_scfs_of_the_api(wind_out):
    out, _ = wind_out
    with (out / "wind.csv").open() as handle:
        rows = list(csv.reader(handle))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    assert header[0] == "n [Hz]"
    column = header.index("J_u2 [1]")
    n = data[::40, 0]
    np.testing.assert_allclose(
        data[::40, column], w.scf("u", n, U=25.0, V=60.0, z=20.0, L=25.0), rtol=1e-10
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["alpha0_u"] == pytest.approx(0.306, abs=0.01)


def test_wind_command_rejects_a_bad_case_with_the_argument_named(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "wind", "--V", "-3", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode != 0
    assert "V must be finite and > 0, got -3.0" in done.stdout + done.stderr


def test_wind_command_fails_before_computing_when_out_is_not_writable(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "wind", "--out", str(blocker / "sub")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode != 0
    assert "cannot write" in done.stdout + done.stderr
