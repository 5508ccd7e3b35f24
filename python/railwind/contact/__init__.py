"""Wheel–rail contact (physics §14): profiles, rigid contact geometry and conicity, Hertz
normal contact, Kalker creep with Shen–Hedrick–Elkins saturation or FASTSIM, and the
contact of a whole wheelset (:class:`WheelsetContact`).

The numerical work is done in the Rust core (``railcore::contact``); this package reads and
holds profiles, checks arguments, and turns results into arrays, tables and figures.

>>> from railwind import contact
>>> wheel, rail = contact.Profile.s1002(), contact.Profile.uic60()
>>> g = contact.geometry(wheel, rail, [0.0, 0.002], roll=None)
>>> float(g["delta_r"][1]) > 0          # left wheel on the larger radius for y > 0
True
>>> contact.hertz(10e3, 1.1, 2.5)["a"]  # doctest: +SKIP

Units: SI throughout (m, N, rad, Pa); profile files are read in millimetres by default.
"""

from railwind.contact.conicity import equivalent_conicity
from railwind.contact.creep import creep_forces, hertz, kalker_coefficients
from railwind.contact.geometry import geometry
from railwind.contact.profiles import Profile
from railwind.contact.wheelset import WheelsetContact

__all__ = [
    "Profile",
    "WheelsetContact",
    "creep_forces",
    "equivalent_conicity",
    "geometry",
    "hertz",
    "kalker_coefficients",
]
