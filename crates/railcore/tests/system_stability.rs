//! Nonlinear stability of the CRH3 car on straight rigid track: a lateral kick of the
//! wheelsets decays at 60 m/s; the nonlinear critical speed (decaying vs sustained
//! oscillation after the kick), searched by bisection; and by the EN 14363 guiding-force
//! criterion the half-millimetre limit cycle is harmless and instability lies above the
//! study speeds.

mod system_common;

use railcore::bridge::Bridge;
use railcore::contact::WheelsetContact;
use railcore::system::SystemParams;
use railcore::system::stability::{Criterion, KickOptions, kicked_run, nonlinear_critical_speed};
use railcore::vehicle::Vehicle;

fn parts() -> (Vehicle, Bridge, WheelsetContact) {
    let vehicle = system_common::car();
    let bridge = system_common::bridge(1);
    let contact = system_common::contact();
    (vehicle, bridge, contact)
}

fn at_60(kick: f64) -> railcore::system::stability::KickResponse {
    let (vehicle, bridge, contact) = parts();
    let options = KickOptions {
        kick,
        duration: 2.0,
        window: 0.5,
        ..KickOptions::default()
    };
    let params = SystemParams {
        x_start: -200.0,
        ..SystemParams::default()
    };
    kicked_run(&vehicle, &bridge, &contact, params, &options).unwrap()
}

#[test]
fn kicked_car_at_60_m_per_s_decays_after_a_small_kick() {
    // 0.01 m/s moves the wheelsets by ~0.03 mm: inside the range where the contact is
    // linear (the rolling-radius difference is linear to |y| ≈ 0.1 mm on S1002/UIC60 1:40).
    let r = at_60(0.01);
    assert!(r.completed);
    assert!(r.first > 1e-5, "first-window envelope {} m", r.first);
    assert!(r.ratio() < 0.2, "envelope {} m -> {} m", r.first, r.last);
}

#[test]
fn a_larger_kick_at_60_m_per_s_settles_on_a_half_millimetre_limit_cycle() {
    // 0.1 m/s carries the wheelsets past |y| ≈ 0.2 mm, where the rolling-radius difference
    // of S1002 on UIC60 1:40 steepens (rigid conicity 0.11 at ±0.1 mm, 0.55 at ±0.5 mm):
    // the oscillation neither decays nor grows but stays at about ±0.5 mm (4 Hz). This pins
    // the finding reported in docs/vehicle-on-track.md; a change of the contact that
    // removes it should fail here and update the report.
    let r = at_60(0.1);
    assert!(r.completed);
    assert!(r.ratio() > 0.8, "envelope {} m -> {} m", r.first, r.last);
    assert!(
        r.last > 3e-4 && r.last < 1e-3,
        "limit-cycle envelope {} m",
        r.last
    );
}

fn search(kick: f64, speeds: (f64, f64)) -> Option<f64> {
    search_by(Criterion::Decay, kick, speeds)
}

fn search_by(criterion: Criterion, kick: f64, speeds: (f64, f64)) -> Option<f64> {
    let (vehicle, bridge, contact) = parts();
    let options = KickOptions {
        criterion,
        kick,
        ..KickOptions::default()
    };
    let (critical, runs) = nonlinear_critical_speed(
        &vehicle,
        &bridge,
        &contact,
        SystemParams::default(),
        &options,
        speeds,
        2.0,
    )
    .unwrap();
    for r in &runs {
        eprintln!(
            "kick {kick} m/s, V = {:6.2} m/s: envelope {:.5} -> {:.5} m (ratio {:.3}), \
             ΣY rms {:.0} N (limit {:.0} N), completed {}",
            r.speed,
            r.first,
            r.last,
            r.ratio(),
            r.guiding_rms,
            r.guiding_limit,
            r.completed
        );
    }
    eprintln!("kick {kick} m/s, {criterion:?}: nonlinear critical speed {critical:?} m/s");
    critical
}

#[test]
fn nonlinear_critical_speeds_for_a_small_and_a_large_kick() {
    // Inside the linear range of the contact the nonlinear search finds the linear critical
    // speed (132.2 m/s, tests/system_modes.rs) within the bisection tolerance and the bias of
    // the decay criterion (a mode with ζ ≈ 0.002 below it still counts as sustained).
    let small = search(0.01, (60.0, 200.0)).expect("unstable by 200 m/s");
    assert!((small - 132.2).abs() < 6.0, "small kick: {small} m/s");
    // A 0.1 m/s kick finds the half-millimetre limit cycle well below the study speeds.
    let large = search(0.1, (20.0, 160.0)).expect("unstable by 160 m/s");
    assert!(large > 20.0 && large < 60.0, "large kick: {large} m/s");
}

#[test]
fn the_limit_cycle_is_far_below_the_guiding_force_limit_and_hunting_starts_above_the_study_speeds()
{
    // At 60 m/s the ±0.5 mm cycle loads the track by a few per cent of the EN 14363 limit
    // (½ (10 kN + 2 P0/3) ≈ 54 kN for the CRH3's ≈ 147 kN axle load).
    let r = at_60(0.1);
    assert!(
        (r.guiding_limit - 54.0e3).abs() < 3.0e3,
        "limit {} N",
        r.guiding_limit
    );
    assert!(
        r.within_guiding_limit() && r.guiding_rms < 0.2 * r.guiding_limit,
        "{r:?}"
    );
    // By that criterion the same kick makes the car unstable only above the studies' 80 m/s.
    let critical = search_by(Criterion::GuidingForce, 0.1, (60.0, 200.0));
    assert!(critical.is_none_or(|v| v > 80.0), "{critical:?}");
}
