"""The wind model: spectra and coherence relative to the running vehicle, spanwise correlation
functions (SCFs), buffeting-force spectra of the car and FFT synthesis of load time histories.

SI units; frequencies ``n`` in Hz; one-sided spectra. ``component`` is ``"u"`` (along-wind,
lateral to the car) or ``"w"`` (vertical).
"""

from railwind.wind.car_loads import car_wind_load_variance, car_wind_loads
from railwind.wind.coherence import (
    PolynomialCoherence,
    exact_coherence,
    fit_alpha0,
    fit_polynomial,
    running_coherence,
)
from railwind.wind.deck_loads import DeckAerodynamics, deck_load_gains, deck_wind_loads
from railwind.wind.forces import CarAerodynamics, buffeting_gains, car_force_spectra, static_loads
from railwind.wind.scf import scf, scf_exponential, scf_polynomial
from railwind.wind.spectra import (
    Terrain,
    friction_velocity,
    ground_spectrum,
    ground_variance,
    mean_wind,
    running_cross_spectrum,
    running_spectrum,
    terrain_parameters,
)
from railwind.wind.synthesis import (
    SynthesisGrid,
    car_load_processes,
    hold,
    synthesize,
    synthesize_field,
    synthesize_points,
)

__all__ = [
    "CarAerodynamics",
    "DeckAerodynamics",
    "PolynomialCoherence",
    "SynthesisGrid",
    "Terrain",
    "buffeting_gains",
    "car_force_spectra",
    "car_load_processes",
    "car_wind_load_variance",
    "car_wind_loads",
    "deck_load_gains",
    "deck_wind_loads",
    "exact_coherence",
    "fit_alpha0",
    "fit_polynomial",
    "friction_velocity",
    "ground_spectrum",
    "ground_variance",
    "hold",
    "mean_wind",
    "running_coherence",
    "running_cross_spectrum",
    "running_spectrum",
    "scf",
    "scf_exponential",
    "scf_polynomial",
    "static_loads",
    "synthesize",
    "synthesize_field",
    "synthesize_points",
    "terrain_parameters",
]
