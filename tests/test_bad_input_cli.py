"""Bad input on the command line: each gives exit code 2 and one line ``error: ...`` that names
the option, the --set key or the file, never a usage box or a traceback. None of these cases
gets as far as a computation."""

import re

import pytest
from typer.testing import CliRunner

import railwind.scenario
from railwind.cli import app
from railwind.wind.report import WindCase


def _fails(args: list[str], *names: str, code: int = 2) -> str:
    result = CliRunner().invoke(app, args)
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert result.exit_code == code, result.output
    assert len(lines) == 1, result.output
    assert lines[0].startswith("error: "), lines[0]
    assert "Traceback" not in result.output
    for name in names:
        assert name in lines[0], lines[0]
    return lines[0]


# -- railwind wind ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["--L", "0"], "--L"),
        (["--L", "-25"], "--L"),
        (["--U", "-1"], "--U"),
        (["--U", "0"], "--U"),
        (["--V", "inf"], "--V"),
        (["--V", "0"], "--V"),
        (["--z", "0"], "--z"),
        (["--z", "0.04"], "--z"),  # below z0 = 0.05 m of terrain B
        (["--z", "0.5", "--terrain", "D"], "--z"),  # below z0 = 1 m of terrain D
        (["--terrain", "X"], "--terrain"),
        (["--terrain", "b"], "--terrain"),
        (["--C", "nan"], "--C"),
        (["--C", "-7"], "--C"),
        (["--form", "cubic"], "--form"),
        (["--U", "abc"], "--U"),
        (["--V", ""], "--V"),
    ],
)
def test_wind_rejects_a_bad_case_naming_the_option(tmp_path, args, option):
    out = tmp_path / "wind"
    _fails(["wind", *args, "--out", str(out)], option)
    assert not out.exists()  # refused before the output folder is made


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"L": 0.0}, "L"), ({"U": True}, "U"), ({"V": "60"}, "V"), ({"terrain": 2}, "terrain")],
)
def test_the_wind_case_names_its_field_first(kwargs, field):
    with pytest.raises(railwind.ConfigError) as error:
        WindCase(**kwargs)
    assert str(error.value).startswith(field)


# -- railwind config: files -------------------------------------------------------------------


def test_config_names_a_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(b"[wind]\nU = 30.0 # \xe9\n")
    line = _fails(["config", str(path)], str(path), "UTF-8", "line 2")
    assert "UnicodeDecodeError" not in line


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        ("[wind]\nU = \n", ("not valid TOML", "line 2")),
        ("[run\n", ("not valid TOML", "line 1")),
        ("[solver]\ndt = inf\n", ("solver.dt = inf",)),
        ("[output]\nsample_rate = 0.01\n", ("output.sample_rate = 0.01",)),
        ("[output]\nsample_rate = inf\n", ("output.sample_rate = inf",)),
        ("[track]\napproach_before = inf\n", ("track.approach_before = inf",)),
        ("[wind]\ndt_w = 1000.0\n", ("wind.dt_w", "run.speed")),
        ("[run]\nseed = 1.9\n", ("run.seed = 1.9", "integer")),
        ("[wind]\nspeeed = 1\n", ("unknown key 'wind.speeed'",)),
        ("[track]\nrail_pads = true\nrail_pad_stiffness_lateral = 1e4\n", ("track.rail_pad",)),
    ],
)
def test_config_names_the_file_and_the_field(tmp_path, text, needles):
    path = tmp_path / "case.toml"
    path.write_text(text)
    _fails(["config", str(path)], str(path), *needles)


def test_config_names_a_missing_file_and_a_folder(tmp_path):
    _fails(["config", str(tmp_path / "missing.toml")], "missing.toml", "cannot read")
    _fails(["config", str(tmp_path)], str(tmp_path), "cannot read")


def test_config_errors_stay_on_one_line_however_long():
    # the terminal of CliRunner is 80 columns; this message is three times as long
    line = _fails(["config", "--set", "wind.dt_w=1000", "--set", "solver.dt=0.005"], "wind.dt_w")
    assert len(line) > 160


# -- --set ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("assignment", "needles"),
    [
        ("wind.U", ("--set expects key=value", "wind.U")),
        ("=3", ("--set expects key=value",)),
        ("wind.U=", ("--set wind.U", "no value")),
        ("wind.speed=3", ("wind.speed", "did you mean 'run.speed'")),
        ("nosuch.key=1", ("nosuch.key",)),
        ("wind=3", ("'wind' is a section",)),
        ("wind.car=3", ("'wind.car' is a section",)),
        ("track={gauge=1.435}", ("'track' is a section",)),
        ("wind.U=abc", ("wind.U = 'abc'", "number")),
        ("wind.U='30'", ("wind.U = '30'", "number")),
        ("wind.U=true", ("wind.U = True", "number")),
        ("wind.U=nan", ("wind.U = nan",)),
        ("wind.U=-inf", ("wind.U = -inf",)),
        ("run.seed=1.5", ("run.seed = 1.5", "integer")),
        ("run.seed=2.0", ("run.seed = 2.0", "integer")),
        ("run.seed=-1", ("run.seed = -1",)),
        ("vehicle.cars=2.0", ("vehicle.cars = 2.0", "integer")),
        ("vehicle.dofs=36", ("vehicle.dofs = 36",)),
        ("wind.enabled=1", ("wind.enabled = 1",)),
        ("wind.enabled=yes", ("wind.enabled = 'yes'",)),
        ("wind.terrain=E", ("wind.terrain = 'E'",)),
        ("solver.dt=inf", ("solver.dt = inf",)),
        ("output.sample_rate=0.01", ("output.sample_rate = 0.01",)),
        ("output.sample_rate=300", ("output.sample_rate", "solver.dt")),
        ("bridge.track_offset=1e3", ("bridge.track_offset = 1000.0",)),
    ],
)
def test_set_names_the_key(assignment, needles):
    _fails(["config", "--set", assignment], *needles)


def test_set_refuses_a_key_given_twice():
    _fails(["config", "--set", "wind.U=30", "--set", "wind.U=40"], "wind.U", "twice")


def test_config_takes_valid_set_values_and_prints_them():
    result = CliRunner().invoke(app, ["config", "--set", "run.seed=7", "--set", "wind.U=30"])
    assert result.exit_code == 0, result.output
    assert "seed = 7" in result.output and "U = 30.0" in result.output


# -- railwind run and study: refused before any computation ------------------------------------


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["--seed", "1.5"], ("--seed",)),
        (["--seed", "x"], ("--seed",)),
        (["--seed", "-1"], ("run.seed",)),
        (["--set", "wind=3"], ("'wind' is a section",)),
        (["--set", "wind.dt_w=1000", "--set", "solver.dt=0.005"], ("wind.dt_w",)),
        (["--set", "solver.dt=inf"], ("solver.dt = inf",)),
        (["--set", "track.approach_before=inf"], ("track.approach_before = inf",)),
        (["--set", "output.sample_rate=inf"], ("output.sample_rate = inf",)),
        (["--set", "output.sample_rate=0.01"], ("output.sample_rate = 0.01",)),
        (["--set", "run.seed=1.9"], ("run.seed = 1.9",)),
        (
            ["--set", "track.rail_pads=true", "--set", "track.rail_pad_stiffness_lateral=1e4"],
            ("track.rail_pad_stiffness_lateral", "at least"),
        ),
        (["--bogus"], ("--bogus",)),
    ],
)
def test_run_names_the_option_or_key(tmp_path, args, needles):
    _fails(["run", *args, "--out", str(tmp_path / "run")], *needles)


def test_run_names_a_scenario_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "case.toml"
    path.write_bytes(b"\xff\xfe[wind]\n")
    _fails(["run", str(path), "--out", str(tmp_path / "run")], str(path), "UTF-8")


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["vehicle-speed", "--seeds", "1.5"], ("--seeds",)),
        (["vehicle-speed", "--set", "wind.U"], ("--set expects key=value",)),
        (["vehicle-speed", "--set", "wind.U=abc"], ("wind.U = 'abc'",)),
    ],
)
def test_study_names_the_option_or_key(tmp_path, args, needles):
    _fails(["study", *args, "--out", str(tmp_path / "study")], *needles)


# -- what no command catches -------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (["nonsense"], ("No such command 'nonsense'",)),
        (["study"], ("Missing argument",)),
        (["wind", "--forn", "x"], ("--forn",)),
        (["config", "a.toml", "b.toml"], ("b.toml",)),
    ],
)
def test_usage_errors_are_one_line_with_exit_code_2(args, needles):
    _fails(args, *needles)


def test_an_unexpected_exception_is_one_line_unless_the_traceback_is_asked_for(monkeypatch):
    def broken(path):
        raise TypeError("a bug")

    monkeypatch.setattr(railwind.scenario.Scenario, "from_toml", staticmethod(broken))
    _fails(["config", "x.toml"], "unexpected TypeError: a bug", "RAILWIND_TRACEBACK", code=1)
    monkeypatch.setenv("RAILWIND_TRACEBACK", "1")
    result = CliRunner().invoke(app, ["config", "x.toml"])
    assert isinstance(result.exception, TypeError)


def test_a_railwind_error_no_command_catches_is_one_line_with_exit_code_2(monkeypatch):
    def refuses(self):
        raise railwind.ConfigError("scenario: refused [by] a check")

    # config prints the scenario outside its own error handling
    monkeypatch.setattr(railwind.scenario.Scenario, "to_toml", refuses)
    line = _fails(["config"], "refused")
    # the message's brackets are text, not markup
    assert re.fullmatch(r"error: scenario: refused \[by\] a check", line)
