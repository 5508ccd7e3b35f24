//! Yaw in the contact search: the first-order 3-D correction of
//! [`railcore::contact::wheelset::yaw_correction`] (contact point lead r tan γ tan ψ,
//! lowering r (tan γ tan ψ)²/2) against an exact silhouette of
//! the yawed S1002 wheel, against CONTACT's patch positions of Manchester case A-2.2 (yaw
//! 2.4 mrad per mm of shift), and its size at 5 and 20 mrad.

mod contact_common;

use contact_common::{csv, num, s1002, uic60};
use railcore::contact::Profile;
use railcore::contact::profile::ProfileKind;
use railcore::contact::search::SidePair;
use railcore::contact::spline::Spline;
use railcore::contact::wheelset::yaw_correction;
use railcore::contact::{ContactParams, RailPair, WheelsetContact, WheelsetState};

fn contact() -> WheelsetContact {
    let params = ContactParams {
        e: 2.0 * 82e9 * 1.28,
        nu: 0.28,
        ..Default::default()
    };
    WheelsetContact::new(&s1002(), &uic60(), &params).unwrap()
}

/// The yawed wheel seen along the rail (exact, by brute force): for each lateral position η
/// of the side frame, the deepest point of the wheel surface over all wheel angles θ, the
/// axial coordinate solved by fixed-point iteration. Axle lever e, nominal radius r0.
fn silhouette(wheel: &Profile, e: f64, r0: f64, psi: f64) -> Profile {
    let spline = Spline::new(&wheel.y, &wheel.z).unwrap();
    let (lo, hi) = spline.range();
    let (c, s) = (psi.cos(), psi.sin());
    let mut y = Vec::new();
    let mut z = Vec::new();
    let n = ((hi - lo - 0.01) / 5e-5) as usize;
    for i in 0..n {
        let eta = lo + 0.005 + i as f64 * 5e-5;
        let mut deepest = f64::NEG_INFINITY;
        for k in -1000..=1000 {
            let theta = k as f64 * 1e-4;
            // (e + u) cos ψ + r(u) sin θ sin ψ = e + η
            let mut u = eta;
            for _ in 0..8 {
                let r = r0 + spline.eval(u.clamp(lo, hi)).z;
                u = (e + eta - r * theta.sin() * s) / c - e;
            }
            if !(lo..=hi).contains(&u) {
                continue;
            }
            let depth = (r0 + spline.eval(u).z) * theta.cos() - r0;
            deepest = deepest.max(depth);
        }
        if deepest.is_finite() {
            y.push(eta);
            z.push(deepest);
        }
    }
    Profile::new(ProfileKind::Wheel, y, z, 0.0, "S1002 yawed", None).unwrap()
}

/// The silhouette's gap (exact for a rail that is a prism along x) against the cross-section's
/// patches at the foreshortened lever (e (1 − cos ψ) inwards, which evaluate() leaves out),
/// each lowered by r (tan γ tan ψ)²/2: at 5 mrad within
/// 1.5 µm everywhere (flange lowering 45 µm); at 20 mrad within 6 % of the lowering (flange:
/// 0.71 mm, off by 23–35 µm), except where the yaw alone creates the flange contact
/// (d_eta = 6.6 mm: the first-order correction misses it by 0.36 mm).
#[test]
fn correction_matches_the_exact_silhouette_of_the_yawed_wheel() {
    let placement = ContactParams::default().placement();
    let (wheel, rail) = (s1002(), uic60());
    let plain = SidePair::new(&wheel, &rail, &placement).unwrap();
    for (psi, flange_lowering) in [(5e-3, 45e-6), (20e-3, 0.71e-3)] {
        let yawed = silhouette(&wheel, plain.e, plain.r0, psi);
        let pair = SidePair::new(&yawed, &rail, &placement).unwrap();
        let inward = plain.e * (1.0 - psi.cos());
        for d_eta in [0.0, 3e-3, 6.6e-3, 7e-3, 8e-3] {
            let exact = pair.search(d_eta, 0.0).first().unwrap();
            // Each patch of the cross-section lowered by its own amount; the deepest wins.
            let cut = plain.search(d_eta - inward, 0.0);
            let (gap, low) = [cut.tread, cut.flange]
                .into_iter()
                .flatten()
                .map(|p| {
                    let low = yaw_correction(-1.0, p.radius, p.angle, psi).lowering;
                    (p.gap - low, low)
                })
                .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
            let err = exact.gap - gap;
            if psi > 0.01 && d_eta == 6.6e-3 {
                // The limit: here the cross-section has no flange minimum yet, so the
                // 0.7 mm lowering of the flange cannot show; the yawed wheel touches with
                // its flange 0.36 mm deeper than the tread patch we correct.
                assert!((-0.4e-3..-0.3e-3).contains(&err), "{err}");
                assert!(exact.angle > 1.2 && low < 3e-5, "{} {low}", exact.angle);
                continue;
            }
            assert!(
                err.abs() < 1.5e-6 + 0.06 * low,
                "psi {psi} d_eta {d_eta}: exact {} corrected {gap} lowering {low}",
                exact.gap
            );
            if d_eta > 6.8e-3 {
                assert!((low / flange_lowering - 1.0).abs() < 0.05, "{low}");
            }
        }
    }
}

/// CONTACT's patch centres: with CONTACT's own contact angle and radius the lead formula
/// gives its x position within 1 % at the flange (cases 14–21, leads 12–17 mm at 15–24 mrad)
/// where the plain rotation −ψ·y alone is 12–17 mm off; our evaluate() at CONTACT's state
/// puts the flange patch within 1.2 mm of it (our contact angle is up to 0.02 rad steeper:
/// 6 % in tan γ at case 14) and the tread patches within 0.01 mm.
#[test]
fn contact_point_lead_matches_contacts_patch_positions() {
    let c = contact();
    let rows = csv("contact_mbench/mbench_a22_results.csv");
    for case in 2..=21u32 {
        let row = |side: &str| {
            rows.iter()
                .find(|r| r["case"] == case.to_string() && r["side"] == side)
                .unwrap()
        };
        let (l, r) = (row("left"), row("right"));
        let ws = WheelsetState {
            y: -num(l, "y_ws_mm") * 1e-3,
            z: -num(l, "z_ws_mm") * 1e-3,
            roll: num(l, "roll_ws_rad"),
            yaw: -num(l, "yaw_ws_rad"),
            speed: 2.0,
            ..Default::default()
        };
        let f = c.evaluate(&ws, &RailPair::default()).unwrap();
        // CONTACT's axes: y to the right (their right wheel at +y is ours at −y).
        let x_ref = num(r, "xcp_tr_mm") * 1e-3;
        if case >= 14 {
            let (gamma, radius) = (-num(r, "deltcp_tr_rad"), num(r, "r_w_approx_mm") * 1e-3);
            let rotation = -ws.yaw * (-num(r, "ycp_tr_mm") * 1e-3);
            let lead = yaw_correction(-1.0, radius, gamma, ws.yaw).lead;
            assert!(
                (rotation + lead - x_ref).abs() < 0.01 * lead.abs(),
                "case {case}"
            );
            assert!((rotation - x_ref).abs() > 0.011, "case {case}");
            let flange = f.right.patches.iter().find(|p| p.active && p.angle > 0.7);
            let x = flange.expect("flange patch").position[0];
            assert!((x - x_ref).abs() < 1.2e-3, "case {case}: {x} vs {x_ref}");
        }
        let tread = f.left.patches.iter().find(|p| p.active).unwrap();
        let x_left = num(l, "xcp_tr_mm") * 1e-3;
        assert!((tread.position[0] - x_left).abs() < 1e-5, "case {case}");
    }
}

/// The size of the effect at the yaw a straight-track run reaches (5 mrad) and in curves or
/// hunting (20 mrad), for the tread (γ = 0.03, r = 0.46 m) and the flange (γ = 1.16, r =
/// 0.477 m): the tread's is negligible, the flange's is not.
#[test]
fn size_of_the_yaw_effect_at_5_and_20_mrad() {
    let cases = [
        (5e-3, 0.03, 0.46, 0.0690e-3, 5.18e-9),
        (20e-3, 0.03, 0.46, 0.276e-3, 82.9e-9),
        (5e-3, 1.16, 0.477, 5.48e-3, 31.4e-6),
        (20e-3, 1.16, 0.477, 21.90e-3, 0.503e-3),
    ];
    for (psi, gamma, r, lead, lowering) in cases {
        let y = yaw_correction(1.0, r, gamma, psi);
        assert!(
            (y.lead / lead - 1.0).abs() < 0.01,
            "{psi} {gamma}: {}",
            y.lead
        );
        assert!(
            (y.lowering / lowering - 1.0).abs() < 0.02,
            "{psi} {gamma}: {}",
            y.lowering
        );
    }
}
