"""Bad input to the contact API: each raises ConfigError naming the file, line or argument."""

import numpy as np
import pytest

import railwind
from railwind import contact


def test_unreadable_file_is_named(tmp_path):
    with pytest.raises(railwind.ConfigError, match=r"nowhere\.prw"):
        contact.Profile.from_file(tmp_path / "nowhere.prw")


def test_non_monotone_profile_names_its_line(tmp_path):
    path = tmp_path / "wiggle.txt"
    rows = [f"{y} 0" for y in range(12)]
    rows[6] = "2.5 0"
    path.write_text("\n".join(rows))
    with pytest.raises(railwind.ConfigError, match=r"wiggle.txt, line 7: .*not monotone"):
        contact.Profile.from_file(path, kind="rail")


def test_too_short_and_garbled_profiles(tmp_path):
    short = tmp_path / "short.csv"
    short.write_text("y,z\n0,0\n1,0\n2,0\n")
    with pytest.raises(railwind.ConfigError, match=r"short\.csv.*too short"):
        contact.Profile.from_file(short, kind="wheel")
    bad = tmp_path / "bad.txt"
    bad.write_text("0 0\n1 zero\n")
    with pytest.raises(railwind.ConfigError, match=r"bad\.txt, line 2"):
        contact.Profile.from_file(bad, kind="wheel")
    with pytest.raises(railwind.ConfigError, match="kind"):
        contact.Profile.from_file(bad)


def test_wheel_and_rail_that_never_meet(tmp_path):
    far = contact.Profile.s1002()
    with pytest.raises(railwind.ConfigError, match=r"never meet|do not meet"):
        contact.geometry(far, contact.Profile.uic60(), [0.0], gauge=2.0)


def test_swapped_profiles_are_rejected():
    with pytest.raises(railwind.ConfigError, match="wheel profile"):
        contact.geometry(contact.Profile.uic60(), contact.Profile.s1002(), [0.0])


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: contact.kalker_coefficients(12.0, 0.3), "a_over_b"),
        (lambda: contact.kalker_coefficients(1.0, 0.6), "nu"),
        (lambda: contact.hertz(1e3, -1.0, 1.0), "A"),
        (lambda: contact.hertz(float("nan"), 1.0, 1.0), "N"),
        (lambda: contact.creep_forces(1e-3, 1e-3, 1e3, law="polach"), "law"),
        (lambda: contact.creep_forces(1e-3, 1e-3, 1e3, xi_x=float("nan")), "creepages"),
        (
            lambda: contact.geometry(contact.Profile.s1002(), contact.Profile.uic60(), [np.nan]),
            r"y\[0\]",
        ),
        (
            lambda: contact.geometry(contact.Profile.s1002(), contact.Profile.uic60(), [0], r0=0),
            "r0",
        ),
        (lambda: contact.equivalent_conicity([0, 1, 2], [0, 1, 2], [5.0]), "amplitudes"),
    ],
)
def test_out_of_range_arguments_are_rejected_by_name(call, name):
    with pytest.raises(railwind.ConfigError, match=name):
        call()
