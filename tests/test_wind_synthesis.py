"""FFT synthesis of processes and fields (physics §8–§9): statistics against their targets,
reproducibility, thread independence and the shared phases of the runs with and without SCF."""

import os

import numpy as np
import pytest
from scipy import signal

import railwind
import railwind.wind as w
from railwind.wind import synthesis as syn

from conftest import BASE


def band_means(f, values, bands):
    return np.array([values[(f >= lo) & (f < hi)].mean() for lo, hi in bands])


def test_process_variance_and_psd_match_the_target():
    n = np.geomspace(1e-3, 10.0, 400)
    psd = w.running_spectrum("u", n, **BASE)
    x = w.synthesize(n, psd, dt=0.05, duration=3600.0, seed=7)
    grid = syn.SynthesisGrid.of(0.05, 3600.0)
    lines = grid.frequencies
    target_lines = np.interp(lines, n, psd, left=0.0, right=0.0)
    # Over the full period the temporal variance is Σ S(n_k) Δn exactly (§8.1)...
    assert x.var() == pytest.approx(np.sum(target_lines) * grid.df, rel=1e-10)
    # ...which is within 3 % of the integral of the target.
    assert x.var() == pytest.approx(np.trapezoid(psd, n), rel=0.03)
    f, pxx = signal.welch(x, fs=20.0, nperseg=2048)
    bands = [(0.02, 0.05), (0.1, 0.3), (0.5, 1.0), (1.0, 3.0), (3.0, 9.0)]
    expected = band_means(f, np.interp(f, n, psd), bands)
    np.testing.assert_allclose(band_means(f, pxx, bands), expected, rtol=0.10)


def test_same_seed_gives_the_same_process_and_another_seed_does_not():
    n, psd = np.array([0.01, 5.0]), np.array([1.0, 1.0])
    a = w.synthesize(n, psd, dt=0.01, duration=20.0, seed=3)
    np.testing.assert_array_equal(a, w.synthesize(n, psd, dt=0.01, duration=20.0, seed=3))
    assert not np.allclose(a, w.synthesize(n, psd, dt=0.01, duration=20.0, seed=4))


def test_field_coherence_and_variance_match_davenport():
    dx = 4.0
    field = w.synthesize_field([0.0, dx, 2 * dx], U=25.0, z=20.0, dt=0.05, duration=7200.0, seed=11)
    f, msc = signal.coherence(field[0], field[1], fs=20.0, nperseg=1024)
    bands = [(0.05, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.6)]
    root = band_means(f, np.sqrt(msc), bands)
    target = band_means(f, np.exp(-7.0 * f * dx / 25.0), bands)
    np.testing.assert_allclose(root, target, atol=0.05)
    grid = syn.SynthesisGrid.of(0.05, 7200.0)
    s = w.ground_spectrum("u", grid.frequencies, U=25.0, z=20.0)
    assert field.var(axis=1).mean() == pytest.approx(np.sum(s) * grid.df, rel=0.03)


def test_markov_recursion_is_the_cholesky_factor():
    # Same phases, two factorizations of the same coherence: the fields agree closely.
    x = np.linspace(0.0, 60.0, 13)
    kw = dict(U=25.0, z=20.0, dt=0.1, duration=200.0, seed=5)
    markov = w.synthesize_field(x, **kw, method="markov")
    dense, info = w.synthesize_field(x, **kw, method="dense", coarse_frequencies=4000, report=True)
    assert info["method"] == "dense"
    np.testing.assert_allclose(dense, markov, atol=1e-6 * markov.std())


def test_threaded_field_equals_serial(monkeypatch):
    kw = dict(U=25.0, z=20.0, dt=0.05, duration=120.0, seed=2)
    x = np.arange(40) * 3.0
    monkeypatch.setenv("RAILWIND_THREADS", "1")
    serial = w.synthesize_field(x, **kw)
    serial_dense = w.synthesize_field(x, **kw, method="dense")
    monkeypatch.setenv("RAILWIND_THREADS", "2")
    np.testing.assert_array_equal(w.synthesize_field(x, **kw), serial)
    np.testing.assert_array_equal(w.synthesize_field(x, **kw, method="dense"), serial_dense)
    assert os.environ["RAILWIND_THREADS"] == "2"


def test_dense_field_of_400_close_points_falls_back_and_reports():
    x = np.arange(400) * 0.1
    field, info = w.synthesize_field(
        x, U=25.0, z=20.0, dt=0.1, duration=60.0, seed=1, method="dense", report=True
    )
    assert field.shape == (400, 600)
    assert np.all(np.isfinite(field))
    assert info["method"] == "dense" and 0.0 <= info["max_clipped"] < 1e-6
    # Same phases as the Markov recursion: only the interpolation of the factor between its
    # 64 coarse frequencies separates the two.
    markov = w.synthesize_field(x, U=25.0, z=20.0, dt=0.1, duration=60.0, seed=1)
    assert np.max(np.abs(field - markov)) < 2e-3 * markov.std()


def test_singular_coherence_falls_back_to_the_clipped_eigen_decomposition():
    # Three coincident points: the coherence is all ones (rank 1), Cholesky must fail.
    n = np.array([0.0, 10.0])
    ones = np.ones((2, 3, 3))
    field, info = w.synthesize_points(
        n, np.ones(2), coherence_n=n, coherence=ones, dt=0.05, duration=60.0, seed=1, report=True
    )
    assert info["eigen_fallbacks"] == info["frequencies_factored"] > 0
    assert info["max_clipped"] < 1e-12
    np.testing.assert_allclose(field[1], field[0], atol=1e-6 * field[0].std())
    np.testing.assert_allclose(field[2], field[0], atol=1e-6 * field[0].std())


def test_double_index_field_has_the_target_variance():
    x = np.arange(6) * 5.0
    field = w.synthesize_field(
        x, U=25.0, z=20.0, dt=0.1, duration=1200.0, seed=9, indexing="double"
    )
    grid = syn.SynthesisGrid.of(0.1, 1200.0)
    s = w.ground_spectrum("u", grid.frequencies, U=25.0, z=20.0)
    assert field.var(axis=1).mean() == pytest.approx(np.sum(s) * grid.df, rel=0.05)


def test_car_loads_with_and_without_scf_share_their_phases():
    kw = dict(U=25.0, V=60.0, z=20.0, dt_w=0.05, duration=300.0, seed=4)
    with_scf = syn.car_load_processes(**kw, scf=True)
    without = syn.car_load_processes(**kw, scf=False)
    ratio = np.fft.rfft(with_scf["u"])[1:-1] / np.fft.rfft(without["u"])[1:-1]
    j2 = with_scf["psd_u"] / without["psd_u"]
    np.testing.assert_allclose(np.abs(ratio), np.sqrt(j2), rtol=1e-8)
    np.testing.assert_allclose(np.angle(ratio), 0.0, atol=1e-8)
    assert with_scf["u"].std() < without["u"].std()
    # the variance is that of the target spectrum on the lines, up to the Nyquist of dt_w
    grid = syn.SynthesisGrid.of(0.05, 300.0)
    assert without["w"].var() == pytest.approx(np.sum(without["psd_w"]) * grid.df, rel=1e-10)


def test_zero_order_hold_changes_only_every_dt_w():
    samples = np.array([1.0, 3.0, -2.0, 5.0])
    held = w.synthesis.hold(samples, dt_w=0.05, dt=0.01)
    np.testing.assert_array_equal(held, np.repeat(samples, 5))
    lin = w.synthesis.hold(samples, dt_w=0.05, dt=0.01, mode="linear")
    np.testing.assert_allclose(lin[::5], samples)
    assert lin[2] == pytest.approx(1.0 + 0.4 * 2.0)


FIELD = {"U": 25.0, "z": 20.0, "dt": 0.1, "duration": 10.0, "seed": 0}


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: w.synthesis.hold([1.0, 2.0], dt_w=0.05, dt=0.003), "dt_w"),
        (lambda: w.synthesize([0.1, 1.0], [1.0, 1.0], dt=-0.05, duration=10.0, seed=0), "dt"),
        (lambda: w.synthesize([0.1, 1.0], [1.0, 1.0], dt=0.05, duration=0.0, seed=0), "duration"),
        (lambda: w.synthesize([0.1, 1.0], [1.0], dt=0.05, duration=10.0, seed=0), "same length"),
        (
            lambda: w.synthesize([1.0, 0.1], [1.0, 1.0], dt=0.05, duration=10.0, seed=0),
            "increasing",
        ),
        (
            lambda: w.synthesize_field(
                [0.0, np.nan], U=25.0, z=20.0, dt=0.1, duration=10.0, seed=0
            ),
            r"x\[1\]",
        ),
        (lambda: w.synthesize_field([0.0], U=25.0, z=20.0, dt=0.1, duration=10.0, seed=-1), "seed"),
        (
            lambda: w.synthesize_field(
                [0.0], U=25.0, z=20.0, dt=0.1, duration=10.0, seed=0, method="lu"
            ),
            "method",
        ),
    ],
)
def test_bad_synthesis_input_is_rejected_by_name(call, name):
    with pytest.raises(railwind.ConfigError, match=name):
        call()
