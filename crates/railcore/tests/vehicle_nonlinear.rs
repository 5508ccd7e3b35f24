//! Verification of the nonlinear suspension: the bump-stop and yaw-damper force curves
//! against their defining piecewise forms, their slopes and the whole tangent of
//! `Vehicle::nonlinear_force` against central finite differences.

use railcore::solver::model::Tangent;
use railcore::vehicle::nonlinear::{BlowOffDamperLaw, BumpStopLaw};
use railcore::vehicle::{Body, DofSet, Motion, Vehicle, VehicleParams};

fn central<F: Fn(f64) -> f64>(f: F, x: f64, h: f64) -> f64 {
    (f(x + h) - f(x - h)) / (2.0 * h)
}

#[test]
fn bump_stop_is_free_inside_its_clearance_and_linear_beyond() {
    let law = BumpStopLaw {
        clearance: 0.04,
        stiffness: 1.0e6,
    };
    for d in [-0.039, -0.01, 0.0, 0.02, 0.04] {
        assert_eq!(law.force(d), (0.0, 0.0), "{d}");
    }
    assert!((law.force(0.05).0 - 1.0e4).abs() < 1e-6);
    assert!((law.force(-0.06).0 + 2.0e4).abs() < 1e-6);
    for d in [-0.07, -0.03, 0.01, 0.045, 0.1] {
        let fd = central(|x| law.force(x).0, d, 1e-6);
        assert!((law.force(d).1 - fd).abs() < 1e-6 * 1.0e6, "{d}: {fd}");
    }
}

#[test]
fn yaw_damper_blows_off_at_its_force_and_is_continuous() {
    let law = BlowOffDamperLaw {
        damping: 250e3,
        blow_off_force: 12e3,
        post_blow_off_damping: 12.5e3,
    };
    let v_b = 12e3 / 250e3;
    // Linear below blow-off, continuous at it, the flat slope above.
    assert!((law.force(0.5 * v_b).0 - 6e3).abs() < 1e-9);
    let (below, above) = (
        law.force(v_b * (1.0 - 1e-12)).0,
        law.force(v_b * (1.0 + 1e-12)).0,
    );
    assert!((below - 12e3).abs() < 1e-6 && (above - 12e3).abs() < 1e-6);
    assert!((law.force(v_b + 0.1).0 - (12e3 + 12.5e3 * 0.1)).abs() < 1e-6);
    assert!((law.force(-(v_b + 0.1)).0 + (12e3 + 12.5e3 * 0.1)).abs() < 1e-6);
    for v in [-0.2, -0.01, 0.0, 0.03, 0.3] {
        let fd = central(|x| law.force(x).0, v, 1e-7);
        assert!((law.force(v).1 - fd).abs() < 1e-6 * 250e3, "{v}: {fd}");
    }
    let off = BlowOffDamperLaw {
        damping: 0.0,
        ..law
    };
    assert_eq!(off.force(1.0), (0.0, 0.0));
}

/// The dense `−Bᵀ K_t B` (or `C_t`) of a tangent, `n × n`.
fn dense(t: &Tangent, n: usize, damping: bool) -> Vec<f64> {
    let mut w = Vec::new();
    if damping {
        t.combined(0.0, 1.0, &mut w);
    } else {
        t.combined(1.0, 0.0, &mut w);
    }
    let r = t.rank();
    let mut out = vec![0.0; n * n];
    for a in 0..r {
        for b in 0..r {
            for (&i, &wi) in t.rows[a].index.iter().zip(&t.rows[a].value) {
                for (&j, &wj) in t.rows[b].index.iter().zip(&t.rows[b].value) {
                    out[i * n + j] -= wi * w[a * r + b] * wj;
                }
            }
        }
    }
    out
}

#[test]
fn nonlinear_force_tangent_matches_finite_differences() {
    let v = Vehicle::new(&VehicleParams::crh3(), DofSet::Full42).unwrap();
    let n = v.n_dofs();
    let mut q = vec![0.0; n];
    let mut qd = vec![0.0; n];
    // Car body 55 mm to the left of bogie 1 (front stop engaged, rear one free) and yawing
    // at 0.05 rad/s against the rear bogie (its dampers blown off: 0.0675 m/s > v_b =
    // 0.048 m/s) and at 0.02 rad/s relative to the front one (linear branch).
    q[v.dof(Body::CarBody, Motion::Lateral).unwrap()] = 0.055;
    q[v.dof(Body::Bogie(1), Motion::Lateral).unwrap()] = 0.03;
    qd[v.dof(Body::CarBody, Motion::Yaw).unwrap()] = 0.05;
    qd[v.dof(Body::Bogie(0), Motion::Yaw).unwrap()] = 0.03;
    qd[v.dof(Body::Bogie(1), Motion::Lateral).unwrap()] = 0.01;
    let eval = |q: &[f64], qd: &[f64]| {
        let mut f = vec![0.0; n];
        v.nonlinear_force(q, qd, &mut f, None);
        f
    };
    let mut t = Tangent::new();
    let mut f = vec![0.0; n];
    v.nonlinear_force(&q, &qd, &mut f, Some(&mut t));
    assert_eq!(f, eval(&q, &qd));
    assert!(
        f.iter().any(|x| x.abs() > 1e3),
        "the stops and dampers must be active"
    );
    // One front stop and four yaw dampers (two on each branch).
    assert_eq!(t.rank(), 5);
    let slopes: Vec<f64> = t.c.iter().copied().filter(|&c| c > 0.0).collect();
    assert_eq!(slopes, vec![250e3, 250e3, 12.5e3, 12.5e3]);
    let (kt, ct) = (dense(&t, n, false), dense(&t, n, true));
    let h = 1e-7;
    for j in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[j] += h;
        qm[j] -= h;
        let (mut vp, mut vm) = (qd.clone(), qd.clone());
        vp[j] += h;
        vm[j] -= h;
        let (fq_p, fq_m, fv_p, fv_m) =
            (eval(&qp, &qd), eval(&qm, &qd), eval(&q, &vp), eval(&q, &vm));
        let central = |p: &[f64], m: &[f64]| -> Vec<f64> {
            p.iter().zip(m).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        };
        let (dqs, dvs) = (central(&fq_p, &fq_m), central(&fv_p, &fv_m));
        for (i, (&dq, &dv)) in dqs.iter().zip(&dvs).enumerate() {
            assert!(
                (kt[i * n + j] - dq).abs() < 1e-2,
                "∂f{i}/∂q{j}: {} vs {dq}",
                kt[i * n + j]
            );
            assert!(
                (ct[i * n + j] - dv).abs() < 1e-2,
                "∂f{i}/∂v{j}: {} vs {dv}",
                ct[i * n + j]
            );
        }
    }
}

#[test]
fn centred_car_at_rest_has_no_nonlinear_force() {
    let v = Vehicle::new(&VehicleParams::crh3(), DofSet::Reduced35).unwrap();
    let n = v.n_dofs();
    let mut f = vec![0.0; n];
    let mut t = Tangent::new();
    v.nonlinear_force(&vec![0.0; n], &vec![0.0; n], &mut f, Some(&mut t));
    assert!(f.iter().all(|&x| x == 0.0));
    // At rest the yaw dampers still have their linear slope: one block each.
    assert_eq!(t.rank(), 4);
}
