//! The wheelset entry point: static approach against the Manchester benchmark, resultant
//! forces and moments consistent with the patches, signs of P and Q in flange contact,
//! creep forces against CONTACT's full solution of case, and bad input.

mod contact_common;

use contact_common::{csv, num, s1002, uic60};
use railcore::contact::{ContactParams, RailPair, WheelsetContact, WheelsetState};

fn contact() -> WheelsetContact {
    let params = ContactParams {
        e: 2.0 * 82e9 * 1.28,
        nu: 0.28,
        ..Default::default()
    };
    WheelsetContact::new(&s1002(), &uic60(), &params).unwrap()
}

/// 10 kN per wheel: CONTACT's wheelset height is 0.1981 mm below nominal (case 1); ours
/// within 3 µm.
#[test]
fn static_approach_matches_the_manchester_height() {
    let z = contact().static_approach(20e3).unwrap();
    assert!((z + 0.1981e-3).abs() < 3e-6, "{z}");
}

/// Case with CONTACT's kinematics (shift, yaw, pitch rate), height and roll solved
/// for 10 kN on each wheel as CONTACT does: total lateral force on each rail within 5 %
/// (or 100 N), longitudinal within 15 % (or 130 N), for cases 3–13 (tread and flange root;
/// Hertz + saturated Kalker against CONTACT's exact non-Hertzian solution). Case 2 (0.5 mm,
/// where the rigid contact point and CONTACT's patch centre differ by 2.5 mm): 25 % / 50 %.
#[test]
fn creep_forces_are_close_to_contacts_full_solution() {
    let c = contact();
    let rows = csv("contact_mbench/mbench_a22_results.csv");
    for case in 2..=13u32 {
        let row = |side: &str| {
            rows.iter()
                .find(|r| r["case"] == case.to_string() && r["side"] == side)
                .unwrap()
        };
        let (l, r) = (row("left"), row("right"));
        let speed = num(l, "vx_ws_mm_s") * 1e-3;
        let ws = WheelsetState {
            y: -num(l, "y_ws_mm") * 1e-3,
            z: -0.5 * (num(l, "z_ws_mm") + num(r, "z_ws_mm")) * 1e-3,
            roll: num(l, "roll_ws_rad"),
            yaw: -num(l, "yaw_ws_rad"),
            speed,
            // CONTACT's pitch rate is about its y (to the right): ours is about +y (left).
            spin_perturbation: -num(l, "vpitch_ws_rad_s") - speed / 0.46,
            ..Default::default()
        };
        // Height for 20 kN on the axle, roll for equal wheel loads: nested bisections.
        let at = |z: f64, roll: f64| {
            c.evaluate(&WheelsetState { z, roll, ..ws }, &RailPair::default())
                .unwrap()
        };
        let height = |roll: f64| {
            let (mut lo, mut hi) = (ws.z - 1e-4, ws.z + 1e-4);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                let f = at(mid, roll);
                if f.left.vertical + f.right.vertical > 20e3 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            lo
        };
        let (mut lo, mut hi) = (ws.roll - 5e-5, ws.roll + 5e-5);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let f = at(height(mid), mid);
            if f.left.vertical > f.right.vertical {
                lo = mid
            } else {
                hi = mid
            }
        }
        let f = at(height(lo), lo);
        for (wheel, row) in [(f.left, l), (f.right, r)] {
            // CONTACT's force on the rail: y to the right, z down.
            let (fx_ref, fy_ref, fz_ref) = (
                num(row, "fx_tr_N"),
                -num(row, "fy_tr_N"),
                -num(row, "fz_tr_N"),
            );
            let near = |got: f64, want: f64, rel: f64, abs: f64| {
                (got - want).abs() < abs.max(rel * want.abs())
            };
            let (fy_tol, fx_tol) = if case == 2 { (0.25, 0.5) } else { (0.05, 0.15) };
            assert!(
                near(wheel.on_rail[2], fz_ref, 0.01, 0.0),
                "case {case}: Fz {} vs {fz_ref}",
                wheel.on_rail[2]
            );
            assert!(
                near(wheel.on_rail[1], fy_ref, fy_tol, 100.0),
                "case {case}: Fy {} vs {fy_ref}",
                wheel.on_rail[1]
            );
            assert!(
                near(wheel.on_rail[0], fx_ref, fx_tol, 130.0),
                "case {case}: Fx {} vs {fx_ref}",
                wheel.on_rail[0]
            );
        }
    }
}

#[test]
fn resultants_are_the_sums_over_patches_and_flange_contact_has_q_over_p_positive() {
    let c = contact();
    let z = c.static_approach(20e3).unwrap();
    let ws = WheelsetState {
        y: 7e-3,
        z,
        roll: 6e-3,
        yaw: -0.017,
        speed: 30.0,
        ..Default::default()
    };
    let f = c.evaluate(&ws, &RailPair::default()).unwrap();
    let active: Vec<_> = f
        .left
        .patches
        .iter()
        .chain(&f.right.patches)
        .filter(|p| p.active)
        .collect();
    for k in 0..3 {
        let sum: f64 = active.iter().map(|p| p.force[k]).sum();
        assert!((sum - f.force[k]).abs() < 1e-9 * (1.0 + sum.abs()));
        assert!(
            (f.left.on_rail[k] + f.right.on_rail[k] + f.force[k]).abs() < 1e-9 * (1.0 + sum.abs())
        );
    }
    // Left wheel (at +y) in flange contact: it pushes its rail outwards, Q/P > 0.
    assert!(f.left.patches[1].active && f.left.patches[1].angle > 0.9);
    assert!(
        f.left.lateral > 0.0 && f.left.vertical > 0.0,
        "{:?}",
        f.left
    );
    // Lifted wheelset: no contact, no force.
    let lifted = c
        .evaluate(
            &WheelsetState {
                z: 1e-3,
                speed: 30.0,
                ..Default::default()
            },
            &RailPair::default(),
        )
        .unwrap();
    assert_eq!(lifted.force, [0.0; 3]);
}

#[test]
fn rail_motion_enters_the_creepages() {
    let c = contact();
    let z = c.static_approach(20e3).unwrap();
    let ws = WheelsetState {
        z,
        speed: 30.0,
        ..Default::default()
    };
    let mut rails = RailPair::default();
    let still = c.evaluate(&ws, &rails).unwrap();
    rails.left.vy = 0.03;
    rails.right.vy = 0.03;
    let moving = c
        .evaluate(&WheelsetState { vy: 0.03, ..ws }, &rails)
        .unwrap();
    assert!(
        (still.force[1] - moving.force[1]).abs() < 1e-6 * 20e3,
        "same relative motion, same force"
    );
}

#[test]
fn bad_states_are_rejected_by_name() {
    let c = contact();
    let err = c
        .evaluate(
            &WheelsetState {
                y: f64::NAN,
                ..Default::default()
            },
            &RailPair::default(),
        )
        .unwrap_err();
    assert!(err.to_string().contains("wheelset.y"), "{err}");
    let mut rails = RailPair::default();
    rails.right.vz = f64::INFINITY;
    let err = c.evaluate(&WheelsetState::default(), &rails).unwrap_err();
    assert!(err.to_string().contains("rails.right.vz"), "{err}");
    assert!(c.static_approach(-1.0).is_err());
}

/// Flange contact with a large lateral slip (a wheelset sliding sideways at 3 m/s while it
/// rolls at 30 m/s, about 10 % creepage), the wheelset's height set so that the rails carry
/// 120 kN: under every creep law, each patch's tangential force is within the Coulomb limit
/// μN and the wheels' vertical forces P are compressive. The linear law's creepage asks for
/// several times μN; the limit caps it.
#[test]
fn creep_forces_stay_within_coulomb_and_p_is_never_tensile() {
    use railcore::contact::CreepLaw;
    use railcore::contact::fastsim::FastsimGrid;
    for law in [
        CreepLaw::Linear,
        CreepLaw::ShenHedrickElkins,
        CreepLaw::Fastsim(FastsimGrid::default()),
    ] {
        let params = ContactParams {
            e: 2.0 * 82e9 * 1.28,
            nu: 0.28,
            creep_law: law,
            ..Default::default()
        };
        let c = WheelsetContact::new(&s1002(), &uic60(), &params).unwrap();
        let state = |z: f64| WheelsetState {
            y: 7e-3,
            z,
            roll: 6e-3,
            yaw: -0.017,
            vy: 3.0,
            speed: 30.0,
            ..Default::default()
        };
        let load = |z: f64| c.evaluate(&state(z), &RailPair::default()).unwrap().force[2];
        let (mut lo, mut hi) = (-5e-3, 5e-3); // deep in the rail, lifted off it
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if load(mid) > 120e3 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let f = c.evaluate(&state(lo), &RailPair::default()).unwrap();
        assert!((f.force[2] - 120e3).abs() < 1e3, "{law:?}: {}", f.force[2]);
        let mut asked = 0.0_f64;
        for p in f.left.patches.iter().chain(&f.right.patches) {
            assert!(p.normal >= 0.0, "{law:?}: N = {}", p.normal);
            let tangential = p.creep.fx.hypot(p.creep.fy);
            // FASTSIM bounds each cell by μ p(x, y); its cells' pressures sum to N within 0.1 %.
            let slack = if matches!(law, CreepLaw::Fastsim(_)) {
                1e-3
            } else {
                1e-12
            };
            assert!(
                tangential <= params.mu * p.normal * (1.0 + slack),
                "{law:?}: |F_t| = {tangential} > μN = {}",
                params.mu * p.normal
            );
            if p.active {
                asked = asked.max(p.creepages.xi_y.abs());
            }
        }
        assert!(
            asked > 0.05,
            "{law:?}: the case must be far into saturation, ξ_y = {asked}"
        );
        assert!(
            f.left.patches[1].active,
            "{law:?}: the left flange must touch"
        );
        assert!(
            f.left.vertical > 0.0 && f.right.vertical >= 0.0,
            "{law:?}: {f:?}"
        );
    }
}
