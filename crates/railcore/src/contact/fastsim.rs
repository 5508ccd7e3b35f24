//! FASTSIM, Kalker's simplified theory of rolling contact (Kalker 1982; physics §14.3):
//! tangential tractions on an elliptic Hertz area from the creepages, with the parabolic
//! traction bound `μ p`, `p = (2N/(πab))(1 − x²/a² − y²/b²)`. Owns the strip march; the
//! flexibilities come from Kalker's coefficients ([`super::kalker`]).
//!
//! Same frame and signs as [`super::kalker`]: forces on the wheel; rolling in +x, so the
//! material enters the area at its leading edge x = +a. Tractions start at zero there and
//! change by `−(ξ_x − φ y)/L1 dx`, `−(ξ_y + φ x)/L2,3 dx` per step towards x = −a, and are
//! clipped to the bound (slip).

use super::kalker::{CreepForces, Creepages, KalkerCoefficients};

/// Grid of the strip march: `strips` across y, `cells` along x in each strip. The
/// defaults (40 × 40) put FASTSIM within 1 % of its fine-grid limit (our check against the
/// 220 × 220 CONTACT FASTSIM reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimGrid {
    pub strips: usize,
    pub cells: usize,
}

impl Default for FastsimGrid {
    fn default() -> Self {
        Self {
            strips: 40,
            cells: 40,
        }
    }
}

/// Kalker's flexibilities `L1 = 8a/(3 C11 G)`, `L2 = 8a/(3 C22 G)`,
/// `L3 = π a sqrt(a/b) / (4 G C23)` (m/Pa), which make FASTSIM's linear limit equal
/// Kalker's linear theory.
pub fn flexibilities(c: &KalkerCoefficients, g: f64, a: f64, b: f64) -> [f64; 3] {
    [
        8.0 * a / (3.0 * c.c11 * g),
        8.0 * a / (3.0 * c.c22 * g),
        std::f64::consts::PI * a * (a / b).sqrt() / (4.0 * g * c.c23),
    ]
}

/// Tangential forces and spin moment of one Hertz contact (semi-axes `a` along x, `b`
/// along y, m; normal force `n`, N; friction `mu`; shear modulus `g`, Pa).
#[allow(clippy::too_many_arguments)]
pub fn fastsim(
    c: &KalkerCoefficients,
    g: f64,
    a: f64,
    b: f64,
    n: f64,
    mu: f64,
    s: &Creepages,
    grid: FastsimGrid,
) -> CreepForces {
    if n <= 0.0 || a <= 0.0 || b <= 0.0 {
        return CreepForces::default();
    }
    let [l1, l2, l3] = flexibilities(c, g, a, b);
    let p_scale = 2.0 * n / (std::f64::consts::PI * a * b);
    let (ny, nx) = (grid.strips.max(1), grid.cells.max(1));
    let dy = 2.0 * b / ny as f64;
    let mut out = CreepForces::default();
    for j in 0..ny {
        let y = -b + (j as f64 + 0.5) * dy;
        let half = a * (1.0 - (y / b) * (y / b)).max(0.0).sqrt();
        let dx = 2.0 * half / nx as f64;
        let (mut px, mut py) = (0.0, 0.0);
        for i in 0..nx {
            // Tractions at cell centres: half a step from the leading edge to the first one,
            // full steps after it; the spin term uses the midpoint of each step.
            let x = half - (i as f64 + 0.5) * dx;
            let (step, x_mid) = if i == 0 {
                (0.5 * dx, half - 0.25 * dx)
            } else {
                (dx, x + 0.5 * dx)
            };
            px -= (s.xi_x / l1 - s.spin * y / l3) * step;
            py -= (s.xi_y / l2 + s.spin * x_mid / l3) * step;
            let bound = mu * p_scale * (1.0 - (x / a).powi(2) - (y / b).powi(2)).max(0.0);
            let p = px.hypot(py);
            if p > bound {
                let k = bound / p;
                px *= k;
                py *= k;
            }
            out.fx += px * dx * dy;
            out.fy += py * dx * dy;
            out.mz += (x * py - y * px) * dx * dy;
        }
    }
    out
}
