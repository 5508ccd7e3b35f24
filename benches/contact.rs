//! Criterion benches of the wheel–rail contact (railcore::contact): one wheelset's
//! evaluation from the tables (the integrator's innermost loop; aim ≤ 2 µs per wheelset,
//! ≤ 1 µs per wheel), one wheel's direct search (aim ≤ 20 µs), FASTSIM on its default grid,
//! and the table build. S1002 on UIC60 1:40 from tests/data (the Manchester benchmark pair).

use criterion::{Criterion, criterion_group, criterion_main};
use railcore::contact::fastsim::{FastsimGrid, fastsim};
use railcore::contact::kalker::{Creepages, coefficients};
use railcore::contact::profile::parse_simpack;
use railcore::contact::{ContactParams, Profile, RailPair, WheelsetContact, WheelsetState};
use std::hint::black_box;

fn profiles() -> (Profile, Profile) {
    let read = |p: &str| {
        std::fs::read_to_string(format!(
            "{}/../../tests/data/contact_mbench/profiles/{p}",
            env!("CARGO_MANIFEST_DIR")
        ))
        .expect("tests/data present")
    };
    (
        parse_simpack(&read("MBench_S1002_v3.prw"), "S1002", 0.0).expect("wheel"),
        parse_simpack(&read("MBench_UIC60_v3.prr"), "UIC60", 1.0 / 40.0).expect("rail"),
    )
}

fn bench(c: &mut Criterion) {
    let (wheel, rail) = profiles();
    let contact = WheelsetContact::new(&wheel, &rail, &ContactParams::default()).expect("contact");
    let z = contact.static_approach(140e3).expect("static");
    let state = WheelsetState {
        y: 2.3e-3,
        z,
        roll: -2e-4,
        yaw: 1e-3,
        vy: 0.01,
        speed: 80.0,
        ..Default::default()
    };
    let rails = RailPair::default();
    c.bench_function("contact/wheelset_evaluate_tables", |b| {
        b.iter(|| contact.evaluate(black_box(&state), black_box(&rails)))
    });
    c.bench_function("contact/wheel_table_lookup", |b| {
        b.iter(|| contact.patches(black_box(2.3e-3), black_box(-2e-4)))
    });
    let direct = WheelsetContact::new(
        &wheel,
        &rail,
        &ContactParams {
            table: None,
            ..Default::default()
        },
    )
    .expect("direct");
    c.bench_function("contact/wheelset_evaluate_direct", |b| {
        b.iter(|| direct.evaluate(black_box(&state), black_box(&rails)))
    });
    c.bench_function("contact/wheel_direct_search", |b| {
        b.iter(|| direct.pair().search(black_box(2.3e-3), black_box(-2e-4)))
    });
    let k = coefficients(0.5, 0.3).expect("table");
    let s = Creepages {
        xi_x: 1e-3,
        xi_y: -5e-4,
        spin: 0.3,
    };
    c.bench_function("contact/fastsim_40x40", |b| {
        b.iter(|| {
            fastsim(
                &k,
                8e10,
                black_box(6e-3),
                12e-3,
                70e3,
                0.3,
                &s,
                FastsimGrid::default(),
            )
        })
    });
    let mut group = c.benchmark_group("contact/build");
    group.sample_size(10);
    group.bench_function("table_default_grid", |b| {
        b.iter(|| WheelsetContact::new(&wheel, &rail, &ContactParams::default()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
