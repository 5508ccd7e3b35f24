//! Contact geometry of S1002 on UIC60 1:40 against the Manchester benchmark (CONTACT's
//! solution of case, tests/data/contact_mbench), and the properties the tables must
//! have: agreement with the direct search, continuity, symmetry, no NaN.

mod contact_common;

use contact_common::{csv, num, s1002, uic60};
use proptest::prelude::*;
use railcore::contact::geometry::rigid;
use railcore::contact::search::SidePair;
use railcore::contact::{ContactParams, RailPair, WheelsetContact, WheelsetState};

fn pair() -> SidePair {
    SidePair::new(&s1002(), &uic60(), &ContactParams::default().placement()).unwrap()
}

fn contact() -> &'static WheelsetContact {
    static CONTACT: std::sync::OnceLock<WheelsetContact> = std::sync::OnceLock::new();
    CONTACT.get_or_init(|| {
        WheelsetContact::new(&s1002(), &uic60(), &ContactParams::default()).unwrap()
    })
}

/// Rigid contact points at CONTACT's prescribed shift and roll, against its patch centres:
/// position on the wheel within 0.6 mm, contact angle within 0.012 rad + 1.5 %, rolling
/// radius within 0.2 mm. Cases 1–2 (centred and 0.5 mm) lie on the nearly conformal
/// S1002/UIC60 tread where the patch centre and the rigid point separate by up to 2.5 mm.
#[test]
fn contact_points_match_the_manchester_benchmark() {
    let pair = pair();
    for row in csv("contact_mbench/mbench_a22_results.csv") {
        // CONTACT: y to the right, shift towards the right rail; ours: y to the left.
        let c = rigid(
            &pair,
            &pair,
            -num(&row, "y_ws_mm") * 1e-3,
            Some(num(&row, "roll_ws_rad")),
        )
        .unwrap();
        let (p, sign) = if row["side"] == "left" {
            (c.left, 1.0)
        } else {
            (c.right, -1.0)
        };
        let case: u32 = row["case"].parse().unwrap();
        let s_ref = -sign * num(&row, "ycp_w_mm");
        let angle_ref = sign * num(&row, "deltcp_tr_rad");
        let s_tol = if case <= 2 { 3.0 } else { 0.6 };
        assert!(
            (p.s_wheel * 1e3 - s_ref).abs() < s_tol,
            "case {case} {}: s_w {} vs {s_ref}",
            row["side"],
            p.s_wheel * 1e3
        );
        assert!(
            (p.angle - angle_ref).abs() < 0.012 + 0.015 * angle_ref.abs(),
            "case {case}: angle {} vs {angle_ref}",
            p.angle
        );
        assert!(
            (p.radius * 1e3 - num(&row, "r_w_approx_mm")).abs() < 0.2,
            "case {case}: r {}",
            p.radius * 1e3
        );
    }
}

/// Flange contact (contact angle above 1 rad) starts between 6.0 and 6.5 mm, as in CONTACT.
#[test]
fn flange_contact_starts_where_the_benchmark_says() {
    let pair = pair();
    let at = |y_mm: f64| rigid(&pair, &pair, -y_mm * 1e-3, None).unwrap().right.angle;
    assert!(at(6.0) < 0.5 && at(6.5) > 1.0, "{} {}", at(6.0), at(6.5));
}

/// Δr and roll with the wheelset rolled until both wheels touch, against the independent
/// rigid computation recorded in tests/data/lma_60n/README.md (same profiles): Δr within
/// 0.015 mm, roll within 3 %.
#[test]
fn rolling_radius_difference_matches_the_independent_rigid_calculation() {
    let pair = pair();
    for (y, dr, roll) in [
        (1.0, 0.633, -5.4e-5),
        (2.0, 0.797, -1.16e-4),
        (3.0, 1.006, -1.84e-4),
        (4.0, 1.234, -2.60e-4),
    ] {
        let c = rigid(&pair, &pair, -y * 1e-3, None).unwrap();
        assert!(
            (-c.delta_r() * 1e3 - dr).abs() < 0.015,
            "y {y}: {}",
            -c.delta_r() * 1e3
        );
        assert!((c.roll / roll - 1.0).abs() < 0.03, "y {y}: roll {}", c.roll);
    }
}

/// Table and direct search agree: the gap (which sets the normal force) within 2 µm at
/// 98 % of the probes between nodes and within 15 µm at all of them, the contact angle within
/// 0.005 rad at 96 %. The worst probes straddle a jump of the rigid contact point (flange-root
/// to flange at 6.5 mm), which the table spreads over one cell.
#[test]
fn tables_agree_with_the_direct_search() {
    use railcore::contact::tables::{Patch, direct};
    let c = contact();
    let gap = |p: &[Option<Patch>; 2]| {
        p.iter()
            .flatten()
            .map(|q| q.point.gap)
            .fold(f64::INFINITY, f64::min)
    };
    let (mut probes, mut gap_close, mut angle_close) = (0, 0, 0);
    for i in 0..400 {
        let d_eta = -12e-3 + 20e-3 * (i as f64 + 0.37) / 400.0;
        for d_phi in [-0.0123, 0.0, 0.0071] {
            let table = c.patches(d_eta, d_phi).unwrap();
            let exact = direct(c.pair(), d_eta, d_phi, 1.13e11, 0.3).unwrap();
            let error = (gap(&table) - gap(&exact)).abs();
            assert!(error < 15e-6, "gap error {error} at {d_eta} {d_phi}");
            let (t, d) = (
                table[0].or(table[1]).unwrap(),
                exact[0].or(exact[1]).unwrap(),
            );
            probes += 1;
            gap_close += usize::from(error < 2e-6);
            angle_close += usize::from((t.point.angle - d.point.angle).abs() < 5e-3);
        }
    }
    assert!(
        gap_close as f64 >= 0.98 * probes as f64,
        "gap: {gap_close} of {probes}"
    );
    assert!(
        angle_close as f64 >= 0.96 * probes as f64,
        "angle: {angle_close} of {probes}"
    );
}

fn state(y: f64, z: f64) -> WheelsetState {
    WheelsetState {
        y,
        z,
        speed: 50.0,
        ..Default::default()
    }
}

/// The vertical force is continuous in y through tread and flange contact (wheelset at
/// the static height, no roll): where it changes fastest relative to its size over 1 µm
/// steps, 0.1 µm steps change it ten times less (a jump would not shrink), and no 1 µm step
/// changes it by more than 15 % of max(P, static wheel load). The steepest place is where two
/// deeply penetrated minima merge (y ≈ 5.1 mm without roll, P ≈ 1.6 MN, far beyond service).
#[test]
fn vertical_force_has_no_jumps_along_y() {
    let c = contact();
    let z = c.static_approach(2.0 * 70e3).unwrap();
    let p = |y: f64| {
        c.evaluate(&state(y, z), &RailPair::default())
            .unwrap()
            .left
            .vertical
    };
    let (mut worst, mut at) = (0.0, 0.0);
    for i in 0..14_000 {
        let y = -7e-3 + i as f64 * 1e-6;
        let (p0, p1) = (p(y), p(y + 1e-6));
        let step = (p1 - p0).abs() / p0.max(70e3);
        if step > worst {
            (worst, at) = (step, y);
        }
    }
    assert!(worst < 0.15, "relative step of {worst} at y = {at}");
    let coarse = (p(at + 1e-6) - p(at)).abs();
    let fine = (0..10)
        .map(|k| (p(at + (k + 1) as f64 * 1e-7) - p(at + k as f64 * 1e-7)).abs())
        .fold(0.0, f64::max);
    assert!(
        fine < 0.2 * coarse,
        "{fine} vs {coarse} at y = {at}: a jump"
    );
}

/// Mirroring the state (y, roll, yaw, lateral speeds → their negatives) swaps the wheels.
#[test]
fn mirrored_states_swap_the_wheels() {
    let c = contact();
    let z = c.static_approach(140e3).unwrap();
    for y in [-6.3e-3, -2e-3, 0.7e-3, 5.5e-3] {
        let a = WheelsetState {
            y,
            z,
            roll: 1e-3,
            yaw: 2e-3,
            vy: 0.01,
            yaw_rate: 0.02,
            speed: 40.0,
            ..Default::default()
        };
        let b = WheelsetState {
            y: -y,
            roll: -1e-3,
            yaw: -2e-3,
            vy: -0.01,
            yaw_rate: -0.02,
            ..a
        };
        let (fa, fb) = (
            c.evaluate(&a, &RailPair::default()).unwrap(),
            c.evaluate(&b, &RailPair::default()).unwrap(),
        );
        let close = |p: f64, q: f64| (p - q).abs() <= 1e-8 * (1.0 + p.abs());
        assert!(
            close(fa.left.vertical, fb.right.vertical) && close(fa.left.lateral, fb.right.lateral)
        );
        assert!(close(fa.left.longitudinal, fb.right.longitudinal));
        assert!(close(fa.force[1], -fb.force[1]) && close(fa.force[2], fb.force[2]));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// Anywhere a wheelset can get to (and beyond): an error or finite forces, never NaN.
    #[test]
    fn no_nan_anywhere_a_wheelset_can_reach(
        y in -30e-3..30e-3f64, z in -3e-3..2e-3f64, roll in -0.05..0.05f64, yaw in -0.03..0.03f64,
        vy in -1.0..1.0f64, spin in -5.0..5.0f64, speed in 0.0..120.0f64,
        ry in -3e-3..3e-3f64, rz in -3e-3..3e-3f64, rroll in -0.01..0.01f64,
    ) {
        let ws = WheelsetState { y, z, roll, yaw, vy, spin_perturbation: spin, speed, ..Default::default() };
        let mut rails = RailPair::default();
        rails.left.y = ry; rails.right.z = rz; rails.left.roll = rroll;
        if let Ok(f) = contact().evaluate(&ws, &rails) {
            let all = [f.force, f.moment, f.left.on_rail, f.right.on_rail].concat();
            prop_assert!(all.iter().all(|v| v.is_finite()));
            prop_assert!(f.left.vertical >= -1e-9 * (1.0 + f.left.vertical.abs()) || f.left.patches.iter().any(|p| p.angle.abs() > 1.0));
        }
    }
}
