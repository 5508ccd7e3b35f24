"""railwind contact: writes its table, summary and figure; bad profiles give exit code 2."""

import json

from typer.testing import CliRunner

from railwind.cli import app


def test_contact_writes_geometry_and_conicity(tmp_path):
    args = ["contact", "--wheel", "lma", "--rail", "60n", "--flange-back", "1.353"]
    result = CliRunner().invoke(app, [*args, "--r0", "0.43", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    # LMA on 60N, 1:40, 1353 mm, gauge at 14 mm, rolled: tan γe(3 mm) = 0.0298 (reference).
    assert abs(summary["equivalent_conicity"]["3 mm"] - 0.0298) < 5e-4
    assert (tmp_path / "geometry.png").stat().st_size > 10_000
    assert (tmp_path / "geometry.csv").read_text().startswith("y_m,")


def test_contact_reports_a_bad_profile(tmp_path):
    bad = tmp_path / "bad.prw"
    bad.write_text("header.begin\n type = 1\nheader.end\n")
    out = tmp_path / "out"  # not the profile's folder, which holds another file
    result = CliRunner().invoke(app, ["contact", "--wheel", str(bad), "--out", str(out)])
    assert result.exit_code == 2 and "bad.prw" in result.output and "--out" not in result.output
    assert not out.exists()
