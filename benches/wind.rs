//! Criterion benches of the wind synthesis (`railcore::wind::synthesis`): one long process,
//! the Markov field at the PyConTurb comparison size and its scaling, the dense path at 100
//! and 400 points, and the double-index option. Owns nothing else; touches only the public
//! API of railcore. Inputs are seeded and fixed, built outside the timed closures.
//!
//! Quick run: `cargo bench -p railcore --bench wind -- --quick` (or `--measurement-time 2`).

use criterion::{Criterion, criterion_group, criterion_main};
use railcore::rng::Stream;
use railcore::wind::synthesis::{
    Factorization, FieldCoherence, FieldOptions, Hold, Indexing, Sampling, TabulatedPsd, hold,
    synthesize, synthesize_field,
};
use std::hint::black_box;
use std::time::Duration;

/// Von Kármán-type u spectrum (σ = 2.5 m/s, L/U = 4 s), tabulated up to `f_max` (Hz).
fn psd(f_max: f64) -> TabulatedPsd {
    let (sigma2, l_over_u) = (2.5f64.powi(2), 4.0);
    let freqs: Vec<f64> = (0..=400).map(|i| f_max * i as f64 / 400.0).collect();
    let values = freqs
        .iter()
        .map(|&n| 4.0 * sigma2 * l_over_u / (1.0 + 70.8 * (n * l_over_u).powi(2)).powf(5.0 / 6.0))
        .collect();
    TabulatedPsd::new(freqs, values).expect("valid bench spectrum")
}

fn line(points: usize, spacing: f64) -> Vec<f64> {
    (0..points).map(|i| i as f64 * spacing).collect()
}

const DAVENPORT: FieldCoherence = FieldCoherence::Davenport { decay: 7.0 / 25.0 };

fn options(factorization: Factorization, indexing: Indexing, threads: usize) -> FieldOptions {
    FieldOptions {
        factorization,
        indexing,
        threads,
        ..FieldOptions::default()
    }
}

fn bench_process(c: &mut Criterion) {
    let sampling = Sampling::from_steps(0.01, 1 << 20).expect("valid sampling");
    let s = psd(50.0);
    c.bench_function("process_2^20", |b| {
        b.iter(|| synthesize(black_box(&s), sampling, Stream::new(1, 0)))
    });
    let samples = synthesize(
        &s,
        Sampling::new(0.05, 600.0).expect("sampling"),
        Stream::new(1, 0),
    )
    .expect("process");
    c.bench_function("hold_zero_order_12000_to_1e-4", |b| {
        b.iter(|| hold(black_box(&samples), 0.05, 1e-4, 6_000_000, Hold::ZeroOrder))
    });
}

fn bench_markov(c: &mut Criterion) {
    let sampling = Sampling::new(0.05, 600.0).expect("valid sampling");
    let s = [psd(10.0)];
    let x = line(100, 2.0);
    let mut group = c.benchmark_group("field_markov_100x12000");
    for threads in [1, 2] {
        let opts = options(Factorization::Markov, Indexing::Single, threads);
        group.bench_function(format!("threads{threads}"), |b| {
            b.iter(|| synthesize_field(black_box(&x), &s, &DAVENPORT, sampling, 7, &opts))
        });
    }
    group.finish();
}

fn bench_scaling(c: &mut Criterion) {
    let s = [psd(10.0)];
    let opts = options(Factorization::Markov, Indexing::Single, 2);
    let mut group = c.benchmark_group("field_markov_scaling_threads2");
    for points in [50, 100, 200] {
        let sampling = Sampling::new(0.05, 600.0).expect("valid sampling");
        let x = line(points, 2.0);
        group.bench_function(format!("{points}x12000"), |b| {
            b.iter(|| synthesize_field(black_box(&x), &s, &DAVENPORT, sampling, 7, &opts))
        });
    }
    for duration in [300.0, 1200.0] {
        let sampling = Sampling::new(0.05, duration).expect("valid sampling");
        let x = line(100, 2.0);
        group.bench_function(format!("100x{}", sampling.n_steps), |b| {
            b.iter(|| synthesize_field(black_box(&x), &s, &DAVENPORT, sampling, 7, &opts))
        });
    }
    group.finish();
}

fn bench_dense(c: &mut Criterion) {
    let s = [psd(10.0)];
    let mut group = c.benchmark_group("field_dense");
    group.sample_size(10);
    for (points, spacing, duration) in [(100, 2.0, 600.0), (400, 0.1, 600.0)] {
        let sampling = Sampling::new(0.05, duration).expect("valid sampling");
        let x = line(points, spacing);
        for threads in [1, 2] {
            let opts = options(Factorization::Dense, Indexing::Single, threads);
            group.bench_function(
                format!("{points}x{}_threads{threads}", sampling.n_steps),
                |b| b.iter(|| synthesize_field(black_box(&x), &s, &DAVENPORT, sampling, 7, &opts)),
            );
        }
    }
    group.finish();
}

fn bench_double(c: &mut Criterion) {
    let s = [psd(10.0)];
    let sampling = Sampling::new(0.05, 600.0).expect("valid sampling");
    let x = line(100, 2.0);
    let mut group = c.benchmark_group("field_double_index_100x12000");
    group.sample_size(10);
    for factorization in [Factorization::Markov, Factorization::Dense] {
        let opts = options(factorization, Indexing::Double, 2);
        group.bench_function(format!("{factorization:?}_threads2"), |b| {
            b.iter(|| synthesize_field(black_box(&x), &s, &DAVENPORT, sampling, 7, &opts))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    targets = bench_process, bench_markov, bench_scaling, bench_dense, bench_double
}
criterion_main!(benches);
