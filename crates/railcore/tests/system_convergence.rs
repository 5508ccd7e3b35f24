//! Time-step convergence of the coupled crossing: the RMS of the car-body lateral
//! and vertical acceleration at the CG and of the mid-span vertical acceleration, over the
//! window with the car on the span, agree within 2 % at Δt = 1e-4 s and 5e-5 s on a
//! one-span crossing at 60 m/s with irregularities. Both runs sample every 1e-4 s (record
//! every 1 and every 2 steps), so the comparison sees the same instants.

mod system_common;

use railcore::solver::{Options, StaticOptions};
use railcore::system::{CoupledSystem, RunOptions, Status, SystemParams, simulate};
use railcore::track::{GenerateOptions, generate};

const CHANNELS: [&str; 3] = [
    "carbody_lateral_acc",
    "carbody_vertical_acc",
    "midspan_vertical_acc",
];

/// RMS of each channel of [`CHANNELS`] over `t ∈ [from, to]` for a run at step `dt`.
fn rms_at(dt: f64, from: f64, to: f64) -> Vec<f64> {
    let vehicle = system_common::car();
    let bridge = system_common::bridge(1);
    let contact = system_common::contact();
    let irregularity = generate(&GenerateOptions::new(-80.0, 120.0, 3)).unwrap();
    let params = SystemParams {
        x_start: -30.0,
        ..SystemParams::default()
    };
    let mut system = CoupledSystem::new(
        &vehicle,
        &bridge,
        &contact,
        Some(&irregularity),
        None,
        params,
    )
    .unwrap();
    let record_every = (1e-4 / dt).round() as usize;
    let options = RunOptions {
        integrator: Options::new(dt),
        statics: StaticOptions::default(),
        n_steps: (to / dt).round() as usize,
        record_every,
    };
    let run = simulate(&mut system, &options).unwrap();
    assert_eq!(run.status, Status::Completed, "{:?}", run.status);
    let c = &run.channels;
    CHANNELS
        .iter()
        .map(|name| {
            let x: Vec<f64> = c
                .time
                .iter()
                .zip(c.get(name).unwrap())
                .filter(|(t, _)| **t >= from - 1e-9)
                .map(|(_, x)| *x)
                .collect();
            (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
        })
        .collect()
}

#[test]
fn rms_accelerations_agree_within_two_percent_at_dt_and_dt_over_2() {
    // Car centre from −30 m at 60 m/s: the leading wheelset reaches the span at 0.17 s
    // (irregularities fully faded in: ramp of 20 m from its start), the trailing one leaves
    // the 32 m span at 1.21 s.
    let (from, to) = (0.2, 1.2);
    let coarse = rms_at(1e-4, from, to);
    let fine = rms_at(5e-5, from, to);
    for ((name, c), f) in CHANNELS.iter().zip(&coarse).zip(&fine) {
        let rel = c / f - 1.0;
        eprintln!(
            "{name}: RMS {c:.6e} at 1e-4 s, {f:.6e} at 5e-5 s ({:+.3} %)",
            100.0 * rel
        );
        assert!(*f > 1e-4, "{name} RMS {f}: the crossing excites it");
        assert!(
            rel.abs() < 0.02,
            "{name}: {c} vs {f} ({:+.2} %)",
            100.0 * rel
        );
    }
}
