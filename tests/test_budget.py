"""The memory and step limits: requests above them are refused before anything is allocated or
integrated, with the inputs named; the limits are read from the environment; the Rust core's
fallible allocations stop what the estimates miss without aborting the interpreter."""

import subprocess
import sys

import pytest

import railwind
from railwind import budget, simulation
from railwind.errors import ConfigError

SMALL = {
    "bridge.spans": 1,
    "track.approach_before": 30.0,
    "track.approach_after": 5.0,
    "solver.dt": 2e-4,
    "wind.enabled": False,
    "output.figures": False,
}


@pytest.mark.parametrize(
    "text, expected",
    [("8GiB", 8 * 2**30), ("500 MB", 500_000_000), ("1e9", 10**9), ("64kib", 65536)],
)
def test_sizes_are_read_with_their_units(text, expected):
    assert budget.parse_bytes(text) == expected


@pytest.mark.parametrize("text", ["", "lots", "-1GB", "0", "inf", "8 parsecs", "nan"])
def test_a_size_that_is_not_one_is_refused_naming_the_variable(text):
    with pytest.raises(ConfigError, match="RAILWIND_MEMORY_LIMIT"):
        budget.parse_bytes(text)


def test_the_default_memory_limit_is_half_the_machine(monkeypatch):
    monkeypatch.delenv(budget.MEMORY_ENV, raising=False)
    assert budget.memory_limit() == int(0.5 * budget.physical_memory())
    assert budget.memory_limit() > 2**28  # any machine that runs the suite


@pytest.mark.parametrize("text", ["1.5", "0", "-3", "many", "inf"])
def test_a_step_limit_that_is_not_a_count_is_refused(monkeypatch, text):
    monkeypatch.setenv(budget.STEPS_ENV, text)
    with pytest.raises(ConfigError, match="RAILWIND_MAX_STEPS"):
        budget.step_limit()


def test_a_crawling_train_is_refused_before_it_starts_naming_the_speed():
    s = railwind.Scenario.default().with_values({"run.speed": 1e-3})
    with pytest.raises(ConfigError, match=r"4\.35e\+09 integration steps .*run\.speed = 0\.001"):
        railwind.simulate(s)


def test_a_train_of_cars_a_kilometre_apart_is_refused_naming_the_spacing():
    s = railwind.Scenario.default().with_values({"vehicle.cars": 2, "vehicle.car_spacing": 1e6})
    with pytest.raises(ConfigError, match=r"steps .*vehicle\.car_spacing = 1e\+06"):
        railwind.simulate(s)


def test_the_step_limit_can_be_raised_and_then_the_memory_limit_speaks(monkeypatch):
    monkeypatch.setenv(budget.STEPS_ENV, "1e10")
    monkeypatch.setenv(budget.MEMORY_ENV, "1GiB")
    s = railwind.Scenario.default().with_values({"run.speed": 1e-3})
    # 4.348e5 s × 200 Hz = 8.7e7 samples of 43 channels, held twice: 8.7e7 × 43 × 16 B = 55.7 GiB
    with pytest.raises(ConfigError, match=r"channels would need 55\.7 GiB \(86955001 samples"):
        railwind.simulate(s)


def test_a_small_memory_limit_refuses_the_record_of_the_default_run(monkeypatch):
    monkeypatch.setenv(budget.MEMORY_ENV, "100kB")
    with pytest.raises(ConfigError, match=r"recorded channels .*RAILWIND_MEMORY_LIMIT"):
        railwind.simulate(railwind.Scenario.default())


def test_the_estimated_channel_count_is_the_cores():
    result = railwind.simulate(
        railwind.Scenario.default().with_values({**SMALL, "vehicle.cars": 2})
    )
    counted = 2 * simulation.CHANNELS_PER_CAR + simulation.BRIDGE_CHANNELS + 1
    assert len(result.channels) == counted


WAVELENGTH = ["--set", "track.wavelength_min=1e-9"]


def test_an_impossible_irregularity_grid_is_an_error_not_an_abort(tmp_path):
    """Run in its own process: an abort would kill it (exit 134), an error exits 2."""
    done = subprocess.run(
        [sys.executable, "-m", "railwind", "run", "--out", str(tmp_path / "out"), *WAVELENGTH],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2, done.stdout + done.stderr
    assert "track irregularity grid" in done.stdout
    assert "Traceback" not in done.stdout + done.stderr
