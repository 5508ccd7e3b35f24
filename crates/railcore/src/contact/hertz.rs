//! Hertz normal contact of two elastic bodies with an elliptic contact area (physics §14.1;
//! Johnson, *Contact Mechanics*, 1985, §4.2): complete elliptic integrals, the eccentricity
//! from the curvature ratio, the semi-axes, the normal approach and the peak pressure, and
//! the inverse (force from approach). Also the simplified Zhai vertical spring as an option.
//! Owns nothing but these formulas; curvatures come from [`super::search`].
//!
//! Gap near the initial contact point: `h = A x² + B y²` (x rolling, y lateral), A, B in 1/m.
//! For identical materials `E* = E / (2 (1 − ν²))`.

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// Steel, physics §14.1 [literature, unchecked]: E = 2.06e11 Pa, ν = 0.3.
pub const STEEL_E: f64 = 2.06e11;
/// Poisson's ratio of steel, physics §14.1.
pub const STEEL_NU: f64 = 0.3;

/// Complete elliptic integrals `K(m)`, `E(m)` of parameter `m = e²` and the sum
/// `S = (K − E)/K`, by the arithmetic–geometric mean (Abramowitz & Stegun 17.6); `S` is
/// returned because `K − E` itself cancels catastrophically for small `m`.
pub fn elliptic_ke(m: f64) -> (f64, f64, f64) {
    let (mut a, mut b) = (1.0, (1.0 - m).sqrt());
    let mut c = m.sqrt();
    let mut sum = 0.5 * c * c; // 2^{n-1} c_n², n = 0
    let mut pow = 0.5;
    for _ in 0..40 {
        if c.abs() < 1e-17 {
            break;
        }
        let an = 0.5 * (a + b);
        c = 0.5 * (a - b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        sum += pow * c * c;
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum), sum)
}

/// `(K − E)/m` and `K`, finite as m → 0 (limit π/4 and π/2).
fn k_minus_e_over_m(m: f64) -> (f64, f64) {
    if m < 1e-14 {
        return (PI / 4.0, PI / 2.0);
    }
    let (k, _, s) = elliptic_ke(m);
    (k * s / m, k)
}

/// Curvature ratio `B/A` (≥ 1) that belongs to the parameter `m = 1 − (b/a)²`:
/// `[(a²/b²) E − K] / (K − E)` written as `(m − S) / ((1 − m) S)`.
fn curvature_ratio(m: f64) -> f64 {
    if m < 1e-14 {
        return 1.0;
    }
    let (_, _, s) = elliptic_ke(m);
    (m - s) / ((1.0 - m) * s)
}

/// Solves [`curvature_ratio`]`(m) = ratio` for `m` in [0, 1): regula falsi (Illinois) on
/// `u = −ln(1 − m)`, in which the ratio grows smoothly and without bound.
fn parameter_for_ratio(ratio: f64) -> f64 {
    if ratio <= 1.0 + 1e-15 {
        return 0.0;
    }
    let f = |u: f64| curvature_ratio(-(-u).exp_m1()).ln() - ratio.ln();
    let (mut lo, mut hi) = (0.0, 1.0);
    while f(hi) < 0.0 && hi < 60.0 {
        lo = hi;
        hi *= 2.0;
    }
    let (mut flo, mut fhi) = (f(lo), f(hi));
    let mut side = 0;
    for _ in 0..100 {
        let u = (lo * fhi - hi * flo) / (fhi - flo);
        let fu = f(u);
        if fu.abs() < 1e-14 || (hi - lo) < 1e-14 {
            return -(-u).exp_m1();
        }
        if fu.signum() == fhi.signum() {
            hi = u;
            fhi = fu;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        } else {
            lo = u;
            flo = fu;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        }
    }
    -(-0.5 * (lo + hi)).exp_m1()
}

/// The load-independent Hertz constants of one pair of curvatures: `a = ca N^{1/3}`,
/// `b = cb N^{1/3}`, `δ = cd N^{2/3}` (a along x, the direction of A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzShape {
    pub ca: f64,
    pub cb: f64,
    pub cd: f64,
}

/// Result of one Hertz contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Semi-axis along x (direction of A), m.
    pub a: f64,
    /// Semi-axis along y (direction of B), m.
    pub b: f64,
    /// Peak pressure `3N / (2π a b)`, Pa.
    pub p0: f64,
    /// Normal approach δ, m.
    pub approach: f64,
    /// Normal force, N.
    pub force: f64,
}

impl HertzShape {
    /// Constants for curvatures `A`, `B` (1/m, > 0) and contact modulus `e_star` (Pa).
    pub fn new(a_curv: f64, b_curv: f64, e_star: f64) -> Result<Self> {
        crate::error::positive("A", a_curv)?;
        crate::error::positive("B", b_curv)?;
        crate::error::positive("E*", e_star)?;
        // Work with the smaller curvature first: its direction holds the long semi-axis.
        let (small, large, swap) = if a_curv <= b_curv {
            (a_curv, b_curv, false)
        } else {
            (b_curv, a_curv, true)
        };
        let m = parameter_for_ratio(large / small);
        let (kme_m, k) = k_minus_e_over_m(m);
        // a³ = 3N (K − E) / (2π E* e² A), with A the smaller curvature (physics §14.1).
        let c_long = (3.0 * kme_m / (2.0 * PI * e_star * small)).cbrt();
        let c_short = c_long * (1.0 - m).sqrt();
        // δ = 3N K / (2π a E*), a the long semi-axis.
        let cd = 3.0 * k / (2.0 * PI * c_long * e_star);
        let (ca, cb) = if swap {
            (c_short, c_long)
        } else {
            (c_long, c_short)
        };
        Ok(Self { ca, cb, cd })
    }

    /// The contact under normal force `force` (N, ≥ 0).
    pub fn with_force(&self, force: f64) -> HertzContact {
        let f = force.max(0.0);
        let c = f.cbrt();
        let (a, b) = (self.ca * c, self.cb * c);
        let p0 = if f > 0.0 {
            3.0 * f / (2.0 * PI * a * b)
        } else {
            0.0
        };
        HertzContact {
            a,
            b,
            p0,
            approach: self.cd * c * c,
            force: f,
        }
    }

    /// The contact at normal approach `approach` (m); zero force when it is ≤ 0 (separated).
    pub fn with_approach(&self, approach: f64) -> HertzContact {
        let d = approach.max(0.0);
        self.with_force((d / self.cd).powf(1.5))
    }
}

/// Contact modulus `E* = E / (2(1 − ν²))` of two bodies of the same material, Pa.
pub fn contact_modulus(e: f64, nu: f64) -> Result<f64> {
    crate::error::positive("E", e)?;
    if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
        return Err(Error::InvalidArgument {
            name: "nu",
            value: nu,
            reason: "must be in [0, 0.5)",
        });
    }
    Ok(e / (2.0 * (1.0 - nu * nu)))
}

/// Hertz contact under force `n` (N) for curvatures `A`, `B` (1/m), Young's modulus `e` (Pa)
/// and Poisson's ratio `nu` of both bodies.
pub fn hertz(n: f64, a_curv: f64, b_curv: f64, e: f64, nu: f64) -> Result<HertzContact> {
    crate::error::non_negative("N", n)?;
    let shape = HertzShape::new(a_curv, b_curv, contact_modulus(e, nu)?)?;
    Ok(shape.with_force(n))
}

/// Curvature ratio `B/A` at which the Hertz ellipse has `a/b = ratio` (`ratio` ≥ 1):
/// the inverse of the eccentricity relation, used to keep ellipses inside Kalker's table.
pub fn ratio_for_ellipse(a_over_b: f64) -> f64 {
    let r = a_over_b.max(1.0);
    curvature_ratio(1.0 - 1.0 / (r * r))
}

/// Zhai's simplified vertical Hertz spring (physics §14.1) [literature, unchecked]:
/// `N = (δ/G)^{3/2}`, `G = 4.57 R^{−0.149} × 10⁻⁸ m/N^{2/3}` (conical tread) or
/// `3.86 R^{−0.115} × 10⁻⁸` (worn tread), R the wheel radius in m.
pub fn zhai_force(approach: f64, wheel_radius: f64, worn: bool) -> f64 {
    let g = if worn {
        3.86e-8 * wheel_radius.powf(-0.115)
    } else {
        4.57e-8 * wheel_radius.powf(-0.149)
    };
    (approach.max(0.0) / g).powf(1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_match_tabulated_values() {
        // A&S Table 17.1/17.5: K(0.5) = 1.854074677, E(0.5) = 1.350643881.
        let (k, e, _) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-12);
        assert!((e - 1.350_643_881_047_675).abs() < 1e-12);
    }

    #[test]
    fn parameter_inverts_the_curvature_ratio() {
        for ratio in [1.0001, 1.5, 3.0, 20.0, 200.0] {
            let m = parameter_for_ratio(ratio);
            assert!((curvature_ratio(m) / ratio - 1.0).abs() < 1e-10);
        }
    }
}
