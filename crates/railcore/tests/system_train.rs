//! Trains of several cars in the coupled system: a second car far behind on the approach
//! track leaves the first car's run unchanged (the train assembly adds nothing else); the
//! couplers carry part of a side load on the leading car to its neighbour, and the rails
//! balance the whole load (lateral momentum balance of the train in the steady state).

mod system_common;

use railcore::bridge::Bridge;
use railcore::contact::WheelsetContact;
use railcore::solver::{Options, StaticOptions};
use railcore::system::{CoupledSystem, RunOptions, Status, SystemParams, WindLoads, simulate};
use railcore::vehicle::{CarBodyLoad, GRAVITY, Vehicle};
use railcore::wind::synthesis::Hold;

fn parts() -> (Vehicle, Bridge, WheelsetContact) {
    let vehicle = system_common::car();
    let bridge = system_common::bridge(2);
    let contact = system_common::contact();
    (vehicle, bridge, contact)
}

fn options(n_steps: usize) -> RunOptions {
    RunOptions {
        integrator: Options::new(2e-4),
        statics: StaticOptions::default(),
        n_steps,
        record_every: 10,
    }
}

/// A constant side force `side` (N, +y) on the leading car, nothing on the others.
fn side_load(cars: usize, side: f64, samples: usize) -> WindLoads {
    let mut car = vec![vec![CarBodyLoad::default(); samples]; cars];
    car[0].fill(CarBodyLoad {
        side,
        ..CarBodyLoad::default()
    });
    WindLoads {
        dt_w: 0.05,
        hold: Hold::ZeroOrder,
        car,
        deck: Vec::new(),
    }
}

#[test]
fn a_second_car_far_behind_leaves_the_first_car_unchanged() {
    let (vehicle, bridge, contact) = parts();
    let single = SystemParams {
        x_start: -12.0,
        ..SystemParams::default()
    };
    let train = SystemParams {
        cars: 2,
        car_spacing: 300.0, // still on the rigid approach track at the end
        coupler_stiffness: 0.0,
        coupler_damping: 0.0,
        ..single
    };
    let mut runs = Vec::new();
    for params in [single, train] {
        let mut system =
            CoupledSystem::new(&vehicle, &bridge, &contact, None, None, params).unwrap();
        let run = simulate(&mut system, &options(1500)).unwrap();
        assert_eq!(run.status, Status::Completed, "{:?}", run.status);
        runs.push(run);
    }
    let (one, two) = (&runs[0].channels, &runs[1].channels);
    assert!(two.get("car1_P_w3_right").is_some() && one.get("car1_P_w3_right").is_none());
    for name in ["P_w0_left", "midspan_vertical_disp", "carbody_vertical_acc"] {
        let (a, b) = (one.get(name).unwrap(), two.get(name).unwrap());
        let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst <= 1e-6 * scale, "{name}: {worst} against {scale}");
    }
    // The second car stands on perfect rigid track: its wheels carry its weight.
    let wheel_load = vehicle.total_mass() * GRAVITY / 8.0;
    let p = two.get("car1_P_w2_left").unwrap();
    assert!(
        (p[p.len() - 1] / wheel_load - 1.0).abs() < 1e-3,
        "{}",
        p[p.len() - 1]
    );
}

#[test]
fn couplers_share_a_side_load_and_the_rails_balance_it() {
    let (vehicle, bridge, contact) = parts();
    const SIDE: f64 = 20.0e3; // N on the leading car, as a moderate crosswind
    let mut shares = Vec::new();
    for (stiffness, damping) in [(0.0, 0.0), (5.0e5, 2.0e4)] {
        let params = SystemParams {
            x_start: -300.0, // the whole run on rigid approach track
            cars: 2,
            coupler_stiffness: stiffness,
            coupler_damping: damping,
            wind_ramp: 0.3,
            ..SystemParams::default()
        };
        let wind = side_load(2, SIDE, 100);
        let mut system =
            CoupledSystem::new(&vehicle, &bridge, &contact, None, Some(wind), params).unwrap();
        let run = simulate(&mut system, &options(25_000)).unwrap();
        assert_eq!(run.status, Status::Completed, "{:?}", run.status);
        // Mean lateral rail force on each car's wheelsets over the last 2 s (a period of
        // the car-body sway, the slowest mode).
        let c = &run.channels;
        let last = c.time.len() - 1000;
        let car_force = |prefix: &str| -> f64 {
            (0..4)
                .map(|w| {
                    let h = c
                        .get(&format!("{prefix}wheelset_lateral_force_w{w}"))
                        .unwrap();
                    h[last..].iter().sum::<f64>() / (h.len() - last) as f64
                })
                .sum()
        };
        let (h0, h1) = (car_force(""), car_force("car1_"));
        // Steady state: the rails hold the whole side load of the train.
        assert!(
            ((h0 + h1) / -SIDE - 1.0).abs() < 0.05,
            "k = {stiffness}: rails {h0} + {h1} N against {SIDE} N"
        );
        shares.push(h1 / -SIDE);
    }
    eprintln!("second car's share of the side load (no couplers, couplers): {shares:?}");
    // Without couplers the second car carries nothing; with them, a real share.
    assert!(shares[0].abs() < 0.01, "{shares:?}");
    assert!(shares[1] > 0.05 && shares[1] < 0.5, "{shares:?}");
}
