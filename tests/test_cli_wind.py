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
    # the co-spectrum quadrature takes its node count from the highest frequency of the call,
    # so the grids agree to its convergence (1e-6), not to round-off
    np.testing.assert_allclose(
        data[::40, column], w.scf("u", n, U=25.0, V=60.0, z=20.0, L=25.0), rtol=0, atol=1e-6
    )
    for form in ("cospectrum", "magnitude", "polynomial", "ground"):
        column = header.index(f"J_u2_{form} [1]")
        np.testing.assert_allclose(
            data[::40, column],
            w.scf("u", n, U=25.0, V=60.0, z=20.0, L=25.0, form=form, x_max=30.0),
            rtol=0,
            atol=1e-6,
        )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["case"]["form"] == "cospectrum"
    assert summary["alpha0_u"] == pytest.approx(3.609, abs=0.005)  # fitted to the J² (§6.2)
    assert summary["alpha0_u_magnitude"] == pytest.approx(0.306, abs=0.01)


@pytest.mark.parametrize(
    ("form", "message"),
    [
        ("exact", "--form: form 'exact' was renamed: use 'magnitude'"),
        ("cubic", "--form: unknown form 'cubic'"),
    ],
)
def test_wind_command_rejects_an_old_or_unknown_form_naming_the_option(tmp_path, form, message):
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "wind", "--form", form, "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    lines = [line for line in (done.stdout + done.stderr).splitlines() if line.strip()]
    assert len(lines) == 1 and message in lines[0]


def test_wind_command_rejects_a_bad_case_with_the_argument_named(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "wind", "--V", "-3", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "error: --V must be finite and > 0, got -3.0" in done.stdout + done.stderr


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
