"""The line field: one fixed-point wind field sampled by the moving cars and the deck (physics
§3, §5, §6.1, §8.4). Its statistics are checked against the moving-frame theory, which it
does not use: a moving point sees the running spectrum, the span average of a car the
co-spectrum J², two deck nodes Davenport's coherence.

A moving point sampled every Δt_w sees S_M folded at the sampling rate (the ground lines stop
at the Nyquist frequency, the spatial variation the point runs through does not): that folded
spectrum is the reference; the folding itself is checked too (+19 % in 2–5 Hz at 0.05 s).

Statistical checks state their record count and the scatter (standard error of the band mean
over the records) that was measured with it; each tolerance is several times that scatter.
"""

import numpy as np
import pytest
from scipy.signal import csd, welch

import railwind.wind as w
from railwind import ConfigError
from railwind.wind.coherence import running_coherence
from railwind.wind.line_field import CarSampling, max_spacing, merge_nodes, sample_line_field

FLOW = dict(U=25.0, V=60.0, z=20.0)


def band_means(f, psd, bands):
    """Mean of ``psd`` (last axis on ``f``) in each band ``[lo, hi)``."""
    return np.array([psd[..., (f >= lo) & (f < hi)].mean(axis=-1) for lo, hi in bands]).T


def folded_running_spectrum(component, f, *, dt_w, U, V, z):
    """The spectrum of a moving point sampled every ``dt_w`` in a field synthesized up to the
    Nyquist frequency: S_M of the ground lines below it, folded at the sampling rate."""
    fs = 1.0 / dt_w
    total = np.zeros_like(f)
    for k in range(-30, 31):
        total += w.running_spectrum(component, np.abs(f + k * fs), U=U, V=V, z=z, n_high=fs / 2)
    return total


def moving_point_spectra(dt_w, duration, seeds, nperseg, **flow):
    """Welch spectra of u and w at one moving point (a car's centre, without SCF), per seed."""
    out = {"u": [], "w": []}
    for seed in range(seeds):
        s = sample_line_field(dt_w=dt_w, duration=duration, seed=seed, scf=False, **flow)
        for c in out:
            f, p = welch(getattr(s, c)[0, 0], fs=1.0 / dt_w, nperseg=nperseg)
            out[c].append(p)
    return f[1:], {c: np.array(v)[:, 1:] for c, v in out.items()}


@pytest.mark.slow
@pytest.mark.parametrize(
    ("dt_w", "duration", "nperseg", "bands"),
    [
        # 8 records of 1200 s: scatter 1.5-2.5 % per band
        (0.2, 1200.0, 200, [(0.1, 0.2), (0.2, 0.5), (0.5, 1.0)]),
        # 8 records of 150 s: scatter 1-2 % per band
        (0.05, 150.0, 200, [(1.0, 2.0), (2.0, 5.0)]),
    ],
)
def test_a_moving_point_sees_the_folded_running_spectrum(dt_w, duration, nperseg, bands):
    f, spectra = moving_point_spectra(dt_w, duration, 8, nperseg, **FLOW)
    for c, psd in spectra.items():
        target = folded_running_spectrum(c, f, dt_w=dt_w, **FLOW)
        measured = band_means(f, psd.mean(axis=0), bands)
        np.testing.assert_allclose(measured / band_means(f, target, bands), 1.0, atol=0.1)


def test_point_sampling_at_dt_w_folds_the_running_spectrum():
    # the loads are point samples every Δt_w: S_M above 10 Hz folds back, +19 % at 2-5 Hz
    f, spectra = moving_point_spectra(0.05, 150.0, 8, 200, **FLOW)
    band = [(2.0, 5.0)]
    measured = band_means(f, spectra["u"].mean(axis=0), band)
    folded = band_means(f, folded_running_spectrum("u", f, dt_w=0.05, **FLOW), band)
    plain = band_means(f, w.running_spectrum("u", f, **FLOW), band)
    assert measured / plain > 1.12  # scatter 1 %: the folding is resolved
    assert measured / folded == pytest.approx(1.0, abs=0.05)


@pytest.mark.parametrize("flow", [FLOW, dict(U=20.0, V=40.0, z=20.0)])
def test_the_span_average_of_a_car_has_the_cospectrum_scf(flow):
    # 12 records of 60 s; J² measured as span average over centre point: scatter ≤ 0.02
    bands = [(0.2, 0.5), (0.5, 1.0), (1.0, 2.0), (2.0, 4.0)]
    ratios = {"u": [], "w": []}
    for seed in range(12):
        s = sample_line_field(dt_w=0.05, duration=60.0, seed=seed, **flow)
        centre = int(np.flatnonzero(s.sampling.offsets == 0)[0])
        for c in ratios:
            f, mean = welch(s.span_average(c)[0], fs=20.0, nperseg=256)
            _, point = welch(getattr(s, c)[0, centre], fs=20.0, nperseg=256)
            ratios[c].append(band_means(f, mean, bands) / band_means(f, point, bands))
    for c, r in ratios.items():
        measured = np.mean(r, axis=0)
        target = [w.scf(c, np.linspace(lo, hi, 9), **flow).mean() for lo, hi in bands]
        magnitude = [
            w.scf(c, np.linspace(lo, hi, 9), form="magnitude", **flow).mean() for lo, hi in bands
        ]
        np.testing.assert_allclose(measured, target, atol=0.05, err_msg=c)
        assert np.max(np.abs(measured - magnitude)) > 0.2  # the magnitude form is not the physics


def test_deck_nodes_have_the_davenport_coherence():
    # 8 records of 300 s; scatter of the band co-coherence ≤ 0.026. A slow car with
    # one load point keeps the field small: its nodes are merged with the deck's.
    deck = np.array([100.0, 103.2, 110.0])
    bands = [(0.1, 0.3), (0.3, 0.6), (0.6, 1.0), (1.0, 2.0)]
    flow = dict(FLOW, V=0.1, scf=False)
    pairs = [(0, 1), (0, 2)]
    co = {pair: [] for pair in pairs}
    for seed in range(8):
        s = sample_line_field(dt_w=0.1, duration=300.0, seed=seed, deck_x=deck, **flow)
        for i, j in pairs:
            f, sij = csd(s.deck_u[i], s.deck_u[j], fs=10.0, nperseg=256)
            _, sii = welch(s.deck_u[i], fs=10.0, nperseg=256)
            _, sjj = welch(s.deck_u[j], fs=10.0, nperseg=256)
            co[i, j].append(band_means(f, sij.real, bands) / np.sqrt(
                band_means(f, sii, bands) * band_means(f, sjj, bands)
            ))  # fmt: skip
    for (i, j), values in co.items():
        gap = deck[j] - deck[i]
        target = [np.exp(-7.0 * np.linspace(lo, hi, 9) * gap / 25.0).mean() for lo, hi in bands]
        np.testing.assert_allclose(np.mean(values, axis=0), target, atol=0.05, err_msg=str(gap))


def test_a_car_standing_almost_still_sees_the_ground_spectrum():
    # V = 0.05 m/s: the point moves 15 m in 300 s; 12 records, scatter 1-4 % per band
    flow = dict(FLOW, V=0.05)
    bands = [(0.1, 0.3), (0.3, 1.0), (1.0, 3.0)]
    f, spectra = moving_point_spectra(0.1, 300.0, 12, 300, **flow)
    for c, psd in spectra.items():
        ground = w.ground_spectrum(c, f, U=25.0, z=20.0)
        ratio = band_means(f, psd.mean(axis=0), bands) / band_means(f, ground, bands)
        np.testing.assert_allclose(ratio, 1.0, atol=0.1, err_msg=c)


def test_the_cars_of_a_train_sample_one_field():
    # car 1 runs 24 m behind car 0: 0.4 s later it is where car 0 was and sees the same
    # nodes, whose wind has evolved for 0.4 s since
    s = sample_line_field(dt_w=0.05, duration=30.0, seed=4, cars=2, car_spacing=24.0, **FLOW)
    lag = round(24.0 / (FLOW["V"] * 0.05))  # 8 steps of 3 m
    lead, follow = s.u[0, :, :-lag], s.u[1, :, lag:]
    r = np.corrcoef(lead.ravel(), follow.ravel())[0, 1]
    assert 0.6 < r < 0.999
    # a car 400 m behind is nearly independent of the first at the same instant
    far = sample_line_field(dt_w=0.05, duration=30.0, seed=4, cars=2, car_spacing=400.0, **FLOW)
    assert abs(np.corrcoef(far.span_average("u")[0], far.span_average("u")[1])[0, 1]) < 0.3


def test_same_seed_same_field_and_another_seed_another():
    a = sample_line_field(dt_w=0.05, duration=20.0, seed=7, **FLOW)
    b = sample_line_field(dt_w=0.05, duration=20.0, seed=7, **FLOW)
    c = sample_line_field(dt_w=0.05, duration=20.0, seed=8, **FLOW)
    np.testing.assert_array_equal(a.u, b.u)
    assert not np.allclose(a.u, c.u)


# -- the sampling plan ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("V", "dt_w"), [(10.0, 0.05), (40.0, 0.01), (40.0, 0.05), (60.0, 0.2), (80.0, 0.1)]
)
def test_load_points_at_the_spacing_limit_realise_the_cospectrum_scf(V, dt_w):
    plan = CarSampling.plan(V=V, dt_w=dt_w, L=25.0, spacing=max_spacing(V, dt_w, 25.0))
    n = np.linspace(0.1, 0.5 / dt_w, 40)
    gaps = np.abs(plan.x[:, None] - plan.x[None, :])
    flow = dict(U=25.0, V=V, z=20.0)
    coh = running_coherence("u", n[:, None, None], gaps[None], **flow)
    discrete = np.einsum("nij,i,j->n", coh, plan.weights, plan.weights)
    np.testing.assert_allclose(discrete, w.scf("u", n, L=25.0, **flow), atol=2e-3)


def test_the_plan_puts_every_sample_on_one_grid():
    plan = CarSampling.plan(V=55.0, dt_w=0.05, L=25.0)
    assert plan.spacing == pytest.approx(2.75 / 6)  # the largest h ≤ 0.5 m dividing VΔt_w
    assert plan.advance * plan.unit == pytest.approx(2.75)
    assert plan.weights.sum() == pytest.approx(1.0)
    # the cells cover exactly the car: the end cells reach ±L/2 and are clipped there
    assert plan.x.min() - plan.spacing / 2 <= -12.5 < plan.x.min() + plan.spacing / 2
    assert plan.x.max() - plan.spacing / 2 < 12.5 <= plan.x.max() + plan.spacing / 2
    slow = CarSampling.plan(V=2.0, dt_w=0.05, L=25.0, spacing=0.05)
    assert (slow.unit, slow.spacing, slow.advance) == pytest.approx((0.05, 0.05, 2))
    single = CarSampling.plan(V=60.0, dt_w=0.05, L=25.0, scf=False)
    assert single.offsets.tolist() == [0] and single.weights.tolist() == [1.0]


def test_merge_nodes_joins_coincident_positions():
    nodes, (a, b) = merge_nodes(np.array([0.0, 0.5, 1.0]), np.array([0.5 + 1e-12, 0.7]))
    np.testing.assert_allclose(nodes, [0.0, 0.5, 0.7, 1.0])
    assert a.tolist() == [0, 1, 3] and b.tolist() == [1, 2]


def test_a_spacing_too_coarse_for_the_speed_is_rejected_with_its_limit():
    with pytest.raises(ConfigError, match=r"field_spacing = 2 m .* at most .* = 0\.5 m"):
        CarSampling.plan(V=20.0, dt_w=0.05, L=25.0, spacing=2.0)


def test_a_field_too_large_for_memory_is_refused_before_it_is_made():
    with pytest.raises(ConfigError, match=r"line field \(u and w\) would need .* GiB .*dt_w"):
        sample_line_field(dt_w=0.01, duration=3600.0, seed=0, **FLOW)
