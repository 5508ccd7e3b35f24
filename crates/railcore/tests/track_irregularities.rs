//! Verification of the track irregularities (physics §13): the periodogram of a seeded
//! sample against the German spectrum in three wavelength bands (≤ 10 %), reproducibility
//! by seed, the rail combinations, the configurable band, and bad input named.

use railcore::Error;
use railcore::track::{
    Band, Component, GenerateOptions, GermanSpectrum, Irregularity, Level, generate,
};
use realfft::RealFftPlanner;

/// Power of `y` (uniform spacing `dx`) between the spatial frequencies `w_lo..w_hi`
/// (rad/m), from the periodogram: `σ²_band = Σ |Y_k|² · 2/N²` over bins in the band.
fn band_power(y: &[f64], dx: f64, w_lo: f64, w_hi: f64) -> f64 {
    let n = y.len();
    let mut fft = RealFftPlanner::<f64>::new();
    let r2c = fft.plan_fft_forward(n);
    let mut input = y.to_vec();
    let mut spectrum = r2c.make_output_vec();
    r2c.process(&mut input, &mut spectrum).unwrap();
    let dw = std::f64::consts::TAU / (n as f64 * dx);
    spectrum
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(k, _)| {
            let w = *k as f64 * dw;
            w >= w_lo && w < w_hi
        })
        .map(|(_, z)| 2.0 * z.norm_sqr() / (n as f64 * n as f64))
        .sum()
}

/// `∫ S dΩ` over the band by the midpoint rule on a fine grid.
fn target_power(s: &GermanSpectrum, c: Component, w_lo: f64, w_hi: f64) -> f64 {
    let m = 20_000;
    let dw = (w_hi - w_lo) / m as f64;
    (0..m)
        .map(|k| s.psd(c, w_lo + (k as f64 + 0.5) * dw) * dw)
        .sum()
}

fn sample(seed: u64, level: Level) -> (Irregularity, GenerateOptions) {
    // One full period: every line on a DFT bin, so the periodogram is free of leakage.
    let mut o = GenerateOptions::new(0.0, 2000.0 - 0.125, seed);
    o.spectrum = GermanSpectrum::new(level);
    o.dx = 0.125;
    o.period = 2000.0;
    (generate(&o).unwrap(), o)
}

/// The four components recovered from the rails: `v` = mean height, `c` = height
/// difference / 2b, `a` = mean lateral position, `g` = lateral difference.
fn components(irr: &Irregularity, b: f64) -> [(Component, Vec<f64>); 4] {
    let [lv, rv, ll, rl] = irr.samples();
    [
        (
            Component::Vertical,
            lv.iter().zip(rv).map(|(l, r)| 0.5 * (l + r)).collect(),
        ),
        (
            Component::CrossLevel,
            lv.iter()
                .zip(rv)
                .map(|(l, r)| (l - r) / (2.0 * b))
                .collect(),
        ),
        (
            Component::Alignment,
            ll.iter().zip(rl).map(|(l, r)| 0.5 * (l + r)).collect(),
        ),
        (
            Component::Gauge,
            ll.iter().zip(rl).map(|(l, r)| l - r).collect(),
        ),
    ]
}

#[test]
fn sample_psd_matches_the_german_spectrum_in_three_bands() {
    // Periodogram band powers of one-period (2 km) samples, for two seeds each.
    let tau = std::f64::consts::TAU;
    let bands = [(80.0, 25.0), (25.0, 5.0), (5.0, 1.0)];
    let seeds = [1u64, 2];
    for level in [Level::Low, Level::High] {
        let mut found = [[0.0; 3]; 4];
        let mut o = None;
        for &seed in &seeds {
            let (irr, opts) = sample(seed, level);
            for (ci, (_, y)) in components(&irr, opts.spectrum.b).iter().enumerate() {
                for (bi, &(lam_hi, lam_lo)) in bands.iter().enumerate() {
                    found[ci][bi] +=
                        band_power(y, opts.dx, tau / lam_hi, tau / lam_lo) / seeds.len() as f64;
                }
            }
            o = Some(opts);
        }
        let o = o.unwrap();
        let order = [
            Component::Vertical,
            Component::CrossLevel,
            Component::Alignment,
            Component::Gauge,
        ];
        for (ci, c) in order.iter().enumerate() {
            for (bi, &(lam_hi, lam_lo)) in bands.iter().enumerate() {
                let expected = target_power(&o.spectrum, *c, tau / lam_hi, tau / lam_lo);
                let ratio = found[ci][bi] / expected;
                eprintln!("{level:?} {c:?} {lam_lo}-{lam_hi} m: ratio {ratio:.4}");
                assert!(
                    (ratio - 1.0).abs() < 0.10,
                    "{level:?} {c:?} band {lam_lo}–{lam_hi} m: {ratio}"
                );
            }
        }
    }
}

#[test]
fn same_seed_same_track_other_seed_other_track() {
    let o = GenerateOptions::new(-100.0, 400.0, 3);
    let (a, b) = (generate(&o).unwrap(), generate(&o).unwrap());
    assert_eq!(a, b);
    let c = generate(&GenerateOptions { seed: 4, ..o }).unwrap();
    assert_ne!(a.samples()[0], c.samples()[0]);
}

#[test]
fn band_limits_remove_the_other_wavelengths() {
    let tau = std::f64::consts::TAU;
    let mut o = GenerateOptions::new(0.0, 2000.0 - 0.125, 11);
    o.dx = 0.125;
    o.period = 2000.0;
    o.band = Band {
        lambda_min: 5.0,
        lambda_max: 25.0,
    };
    let irr = generate(&o).unwrap();
    let v = &irr.samples()[0];
    let outside = band_power(v, o.dx, tau / 4.0, tau / 1.0);
    let inside = band_power(v, o.dx, tau / 25.0, tau / 5.0);
    assert!(outside < 1e-3 * inside, "{outside} vs {inside}");
}

#[test]
fn interpolated_derivative_matches_finite_differences_of_the_profile() {
    let irr = generate(&GenerateOptions::new(0.0, 200.0, 5)).unwrap();
    for x in [10.01, 57.3, 123.456] {
        let r = irr.at(x, true);
        let h = 1e-4;
        let fd = (irr.at(x + h, true).vertical - irr.at(x - h, true).vertical) / (2.0 * h);
        assert!(
            (r.d_vertical - fd).abs() < 1e-6 * r.d_vertical.abs().max(1e-3),
            "{x}"
        );
    }
}

#[test]
fn bad_generation_options_are_named() {
    let o = GenerateOptions::new(0.0, 100.0, 1);
    for (bad, name) in [
        (
            GenerateOptions {
                band: Band {
                    lambda_min: 0.0,
                    lambda_max: 80.0,
                },
                ..o
            },
            "lambda_min",
        ),
        (
            GenerateOptions {
                band: Band {
                    lambda_min: 10.0,
                    lambda_max: 5.0,
                },
                ..o
            },
            "lambda_max",
        ),
        (GenerateOptions { dx: -1.0, ..o }, "dx"),
        (GenerateOptions { x_end: -5.0, ..o }, "x_end - x_start"),
    ] {
        let err = generate(&bad).unwrap_err();
        assert!(
            matches!(err, Error::InvalidArgument { name: n, .. } if n == name),
            "{err}"
        );
    }
}
