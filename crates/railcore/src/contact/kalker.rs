//! Kalker's linear creep theory and the Shen–Hedrick–Elkins saturation (physics §14.2–§14.3).
//! Owns the C11/C22/C23 table (Kalker 1990, Table E.3, as checked in physics §14.2), its
//! interpolation (linear in a/b, quadratic in ν through ν = 0, 0.25, 0.5), the linear force
//! law and the saturation. FASTSIM is [`super::fastsim`].
//!
//! Creepages are wheel-minus-rail slip velocities over the rolling speed, in a right-handed
//! contact frame (x rolling direction, y lateral in the tangent plane, n the normal into the
//! wheel); spin φ in 1/m. Forces act on the wheel, N; spin moment about n, N·m.

use crate::error::{Error, Result};

/// a/b at the 19 nodes: 0.1 … 1.0, then 1/0.9 … 1/0.1.
const G_NODES: [f64; 19] = [
    0.1,
    0.2,
    0.3,
    0.4,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
    1.0 / 0.9,
    1.0 / 0.8,
    1.0 / 0.7,
    1.0 / 0.6,
    1.0 / 0.5,
    1.0 / 0.4,
    1.0 / 0.3,
    1.0 / 0.2,
    1.0 / 0.1,
];

/// Poisson's ratio at the table's columns.
const NU_NODES: [f64; 3] = [0.0, 0.25, 0.5];

/// `TABLE[c][k][i]`: coefficient c (C11, C22, C23), ν node k, a/b node i (physics §14.2).
// 3.14 in the C22 rows is a tabulated value, not π.
#[rustfmt::skip]
#[allow(clippy::approx_constant)]
const TABLE: [[[f64; 19]; 3]; 3] = [
    [
        [2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37, 4.84, 5.57, 6.96, 10.7],
        [3.31, 3.37, 3.44, 3.53, 3.62, 3.72, 3.81, 3.91, 4.01, 4.12, 4.22, 4.36, 4.54, 4.78, 5.10, 5.57, 6.34, 7.78, 11.7],
        [4.85, 4.81, 4.80, 4.82, 4.83, 4.91, 4.97, 5.05, 5.12, 5.20, 5.30, 5.42, 5.58, 5.80, 6.11, 6.57, 7.34, 8.82, 12.9],
    ],
    [
        [2.51, 2.59, 2.68, 2.78, 2.88, 2.98, 3.09, 3.19, 3.29, 3.40, 3.51, 3.65, 3.82, 4.06, 4.37, 4.84, 5.57, 6.96, 10.7],
        [2.52, 2.63, 2.75, 2.88, 3.01, 3.14, 3.28, 3.41, 3.54, 3.67, 3.81, 3.99, 4.21, 4.50, 4.90, 5.48, 6.40, 8.14, 12.8],
        [2.53, 2.66, 2.81, 2.98, 3.14, 3.31, 3.48, 3.65, 3.82, 3.98, 4.16, 4.39, 4.67, 5.04, 5.56, 6.31, 7.51, 9.79, 16.0],
    ],
    [
        [0.334, 0.483, 0.607, 0.720, 0.827, 0.930, 1.03, 1.13, 1.23, 1.33, 1.44, 1.58, 1.76, 2.01, 2.35, 2.88, 3.79, 5.72, 12.2],
        [0.473, 0.603, 0.715, 0.823, 0.929, 1.03, 1.14, 1.25, 1.36, 1.47, 1.59, 1.75, 1.95, 2.23, 2.62, 3.24, 4.32, 6.63, 14.6],
        [0.731, 0.809, 0.889, 0.977, 1.07, 1.18, 1.29, 1.40, 1.51, 1.63, 1.77, 1.94, 2.18, 2.50, 2.96, 3.70, 5.01, 7.89, 18.0],
    ],
];

/// Smallest and largest a/b of the table.
pub const A_OVER_B_RANGE: (f64, f64) = (0.1, 10.0);

/// Kalker's coefficients at one (a/b, ν).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
}

/// C11, C22, C23 at `a_over_b` in [0.1, 10] and `nu` in [0, 0.5]: linear in a/b between
/// nodes, quadratic in ν through the three columns (physics §14.2).
pub fn coefficients(a_over_b: f64, nu: f64) -> Result<KalkerCoefficients> {
    let (lo, hi) = A_OVER_B_RANGE;
    if !(a_over_b.is_finite() && (lo..=hi).contains(&a_over_b)) {
        return Err(Error::InvalidArgument {
            name: "a_over_b",
            value: a_over_b,
            reason: "must be within Kalker's table, 0.1 <= a/b <= 10",
        });
    }
    if !(nu.is_finite() && (0.0..=0.5).contains(&nu)) {
        return Err(Error::InvalidArgument {
            name: "nu",
            value: nu,
            reason: "must be within Kalker's table, 0 <= nu <= 0.5",
        });
    }
    Ok(coefficients_clamped(a_over_b, nu))
}

/// As [`coefficients`], with a/b clamped into the table (the hot path, where a/b has
/// already been kept inside by the Hertz curvature clamp) and ν assumed valid.
pub fn coefficients_clamped(a_over_b: f64, nu: f64) -> KalkerCoefficients {
    let g = a_over_b.clamp(A_OVER_B_RANGE.0, A_OVER_B_RANGE.1);
    let i = G_NODES
        .partition_point(|&x| x <= g)
        .clamp(1, G_NODES.len() - 1)
        - 1;
    let t = (g - G_NODES[i]) / (G_NODES[i + 1] - G_NODES[i]);
    // Lagrange weights through ν = 0, 0.25, 0.5.
    let (n0, n1, n2) = (NU_NODES[0], NU_NODES[1], NU_NODES[2]);
    let w = [
        (nu - n1) * (nu - n2) / ((n0 - n1) * (n0 - n2)),
        (nu - n0) * (nu - n2) / ((n1 - n0) * (n1 - n2)),
        (nu - n0) * (nu - n1) / ((n2 - n0) * (n2 - n1)),
    ];
    let value = |c: usize| {
        (0..3)
            .map(|k| w[k] * ((1.0 - t) * TABLE[c][k][i] + t * TABLE[c][k][i + 1]))
            .sum()
    };
    KalkerCoefficients {
        c11: value(0),
        c22: value(1),
        c23: value(2),
    }
}

/// Creepages of one contact: longitudinal and lateral (–), spin (1/m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Creepages {
    pub xi_x: f64,
    pub xi_y: f64,
    pub spin: f64,
}

/// Tangential forces on the wheel in the contact frame, N, and spin moment, N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    pub fx: f64,
    pub fy: f64,
    pub mz: f64,
}

/// Kalker's linear law (physics §14.2): `F_x = −G a b C11 ξ_x`,
/// `F_y = −G a b C22 ξ_y − G (ab)^{3/2} C23 φ`, `M_z = G (ab)^{3/2} C23 ξ_y` (the spin term
/// `−G (ab)² C33 φ` is left out: C33 is not in the checked table, physics §14.2).
pub fn linear(c: &KalkerCoefficients, g: f64, a: f64, b: f64, s: &Creepages) -> CreepForces {
    let ab = a * b;
    let ab15 = ab * ab.sqrt();
    CreepForces {
        fx: -g * ab * c.c11 * s.xi_x,
        fy: -g * ab * c.c22 * s.xi_y - g * ab15 * c.c23 * s.spin,
        mz: g * ab15 * c.c23 * s.xi_y,
    }
}

/// Shen–Hedrick–Elkins saturation (physics §14.3) [literature, unchecked]: the resultant
/// `F` of the linear forces is reduced to `μN(β − β²/3 + β³/27)`, `β = F/(μN)`, and to `μN`
/// beyond β = 3; both components and the spin moment are scaled by the same factor.
pub fn shen_hedrick_elkins(linear: &CreepForces, mu_n: f64) -> CreepForces {
    let f = linear.fx.hypot(linear.fy);
    if f <= 0.0 || mu_n <= 0.0 {
        return if mu_n <= 0.0 {
            CreepForces::default()
        } else {
            *linear
        };
    }
    let beta = f / mu_n;
    let saturated = if beta < 3.0 {
        mu_n * (beta - beta * beta / 3.0 + beta * beta * beta / 27.0)
    } else {
        mu_n
    };
    let k = saturated / f;
    CreepForces {
        fx: k * linear.fx,
        fy: k * linear.fy,
        mz: k * linear.mz,
    }
}

/// The Coulomb limit of the linear law: a resultant `F` above `μN` is scaled down to `μN`
/// (both components and the spin moment by the same factor), since no contact transmits
/// more. Below the limit the linear forces are kept as they are.
pub fn coulomb_limit(linear: &CreepForces, mu_n: f64) -> CreepForces {
    let f = linear.fx.hypot(linear.fy);
    if f <= mu_n.max(0.0) {
        return *linear;
    }
    let k = mu_n.max(0.0) / f;
    CreepForces {
        fx: k * linear.fx,
        fy: k * linear.fy,
        mz: k * linear.mz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_coulomb_limit_caps_the_resultant_and_keeps_its_direction() {
        let f = CreepForces {
            fx: 3.0e4,
            fy: -4.0e4,
            mz: 10.0,
        };
        let capped = coulomb_limit(&f, 1.0e4);
        assert!((capped.fx.hypot(capped.fy) - 1.0e4).abs() < 1e-9);
        assert!((capped.fx / capped.fy - f.fx / f.fy).abs() < 1e-12);
        assert!((capped.mz - 2.0).abs() < 1e-12);
        assert_eq!(coulomb_limit(&f, 1.0e5), f);
        assert_eq!(coulomb_limit(&f, 0.0), CreepForces::default());
    }

    #[test]
    fn nodes_are_reproduced_exactly() {
        for (i, &g) in G_NODES.iter().enumerate() {
            for (k, &nu) in NU_NODES.iter().enumerate() {
                let c = coefficients(g, nu).unwrap();
                assert!((c.c11 - TABLE[0][k][i]).abs() < 1e-12);
                assert!((c.c22 - TABLE[1][k][i]).abs() < 1e-12);
                assert!((c.c23 - TABLE[2][k][i]).abs() < 1e-12);
            }
        }
    }
}
