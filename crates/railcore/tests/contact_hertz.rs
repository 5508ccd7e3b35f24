//! Hertz normal contact against closed forms and independent calculations: the sphere limit
//! (Johnson 1985, §4.2, eq. 4.22–4.23) exactly, CONTACT's Hertz solutions of its Eurosprinter
//! and FASTSIM examples (tests/data/contact_hertz_fastsim) within 0.5 %, and the elliptic
//! formulas evaluated with elliptic integrals by independent quadrature.

use railcore::contact::hertz::{HertzShape, contact_modulus, elliptic_ke, hertz};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn sphere_limit_is_exact() {
    let (n, r, e, nu) = (10e3, 0.46, 2.06e11, 0.3);
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let c = hertz(n, 0.5 / r, 0.5 / r, e, nu).unwrap();
    let a = (3.0 * n * r / (4.0 * e_star)).cbrt();
    assert!(rel(c.a, a) < 1e-12 && rel(c.b, a) < 1e-12);
    assert!(rel(c.approach, a * a / r) < 1e-12);
    assert!(rel(c.p0, 3.0 * n / (2.0 * PI * a * a)) < 1e-12);
    // Nearly spherical: continuous into the limit.
    let d = hertz(n, 0.5 / r, 0.5 / r * (1.0 + 1e-9), e, nu).unwrap();
    assert!(rel(d.a, a) < 1e-8 && rel(d.approach, a * a / r) < 1e-8);
}

/// CONTACT, G = 82 000 N/mm², ν = 0.28 (E = 2G(1+ν)): Eurosprinter A = 0.8, B = 0.2814 1/m,
/// N = 106.7 kN → a = 6.304, b = 12.61 mm, δ = 0.07651 mm, p_max = 640.7 MPa; FASTSIM example
/// A = 0.8464, B = 2.406 1/m, N = 82 kN → a = 8, b = 4 mm, δ = 0.09266 mm, p_max = 1223 MPa.
#[test]
fn elliptic_cases_match_contacts_hertz_solutions() {
    let e = 2.0 * 82e9 * 1.28;
    for (a_curv, b_curv, n, a, b, d, p0) in [
        (
            0.8, 0.2814, 106.7e3, 6.304e-3, 12.61e-3, 0.07651e-3, 640.7e6,
        ),
        (0.8464, 2.406, 82e3, 8e-3, 4e-3, 0.09266e-3, 1223e6),
    ] {
        let c = hertz(n, a_curv, b_curv, e, 0.28).unwrap();
        for (got, want, what) in [
            (c.a, a, "a"),
            (c.b, b, "b"),
            (c.approach, d, "δ"),
            (c.p0, p0, "p0"),
        ] {
            assert!(rel(got, want) < 5e-3, "{what}: {got} vs {want}");
        }
    }
}

/// Complete elliptic integrals by Gauss–Legendre-free midpoint quadrature (20 000 points),
/// independent of the AGM.
fn quadrature_ke(m: f64) -> (f64, f64) {
    let n = 20_000;
    let h = 0.5 * PI / n as f64;
    (0..n).fold((0.0, 0.0), |(k, e), i| {
        let s = ((i as f64 + 0.5) * h).sin();
        let w = (1.0 - m * s * s).sqrt();
        (k + h / w, e + h * w)
    })
}

#[test]
fn elliptic_formulas_agree_with_quadrature() {
    for m in [0.1, 0.5, 0.9, 0.99] {
        let (k, e, _) = elliptic_ke(m);
        let (kq, eq) = quadrature_ke(m);
        assert!(rel(k, kq) < 1e-6 && rel(e, eq) < 1e-6, "m = {m}");
        // Johnson eq. 4.39: the curvature ratio of an ellipse with this eccentricity.
        let ratio = (eq / (1.0 - m) - kq) / (kq - eq);
        let e_star = contact_modulus(2.06e11, 0.3).unwrap();
        let shape = HertzShape::new(1.0, ratio, e_star).unwrap();
        let a3 = 3.0 * (kq - eq) / (2.0 * PI * e_star * m * 1.0);
        assert!(rel(shape.ca, a3.cbrt()) < 1e-5, "m = {m}");
        assert!(rel(shape.cb / shape.ca, (1.0 - m).sqrt()) < 1e-5);
        assert!(rel(shape.cd, 3.0 * kq / (2.0 * PI * a3.cbrt() * e_star)) < 1e-5);
    }
}

#[test]
fn approach_and_force_invert_each_other_and_separation_gives_zero() {
    let shape = HertzShape::new(1.1, 4.0, 1.13e11).unwrap();
    let c = shape.with_force(75e3);
    assert!(rel(shape.with_approach(c.approach).force, 75e3) < 1e-12);
    assert_eq!(shape.with_approach(-1e-6).force, 0.0);
    assert_eq!(shape.with_approach(0.0).p0, 0.0);
}

#[test]
fn bad_curvatures_and_materials_are_rejected_by_name() {
    let err = hertz(1e3, -1.0, 1.0, 2.06e11, 0.3).unwrap_err().to_string();
    assert!(err.contains("A"), "{err}");
    let err = hertz(1e3, 1.0, 1.0, 2.06e11, 0.7).unwrap_err().to_string();
    assert!(err.contains("nu"), "{err}");
    let err = hertz(f64::NAN, 1.0, 1.0, 2.06e11, 0.3)
        .unwrap_err()
        .to_string();
    assert!(err.contains("N"), "{err}");
}
