//! Profiles built from arcs-and-lines definitions: the LMA wheel (TB/T 449 wear-type tread,
//! CRH2/CRH380A/CR400AF) and the 60N rail head (Chinese 60 kg/m high-speed head). Owns the
//! segment tables; produces [`Profile`]s sampled densely enough for the spline.
//!
//! Provenance: the radii, centres and junctions are the reconstruction recorded in
//! `../shared/data/lma_60n/` (LMA_wheel_analytic.md, 60N_rail_head_analytic.md), checked there
//! against public point files to 1e-6 mm. Numbers in mm, canonical orientation (y to the
//! field side, z down); converted to metres at the end.

use super::profile::{Profile, ProfileKind};
use crate::error::Result;

/// One piece of a profile, on `[y0, y1]` (mm).
#[derive(Debug, Clone, Copy)]
enum Piece {
    /// Arc of radius `r` centred at `(yc, zc)`; `convex` when the centre lies on the axle
    /// side (smaller z): `z = zc ± sqrt(r² − (y − yc)²)`.
    Arc {
        yc: f64,
        zc: f64,
        r: f64,
        convex: bool,
    },
    /// Straight line `z = z0 + slope (y − y0)`.
    Line { z0: f64, slope: f64 },
}

impl Piece {
    fn z(&self, y: f64, y0: f64) -> f64 {
        match *self {
            Piece::Arc { yc, zc, r, convex } => {
                let s = (r * r - (y - yc) * (y - yc)).max(0.0).sqrt();
                if convex { zc + s } else { zc - s }
            }
            Piece::Line { z0, slope } => z0 + slope * (y - y0),
        }
    }
}

/// LMA segments: (y0, y1, piece), LMA_wheel_analytic.md table.
const LMA: [(f64, f64, Piece); 10] = [
    (
        -70.0,
        -62.307692,
        Piece::Arc {
            yc: -45.0,
            zc: 6.619168,
            r: 25.0,
            convex: true,
        },
    ),
    (
        -62.307692,
        -52.557372,
        Piece::Arc {
            yc: -54.0,
            zc: 16.0,
            r: 12.0,
            convex: true,
        },
    ),
    (
        -52.557372,
        -40.265268,
        Piece::Arc {
            yc: -54.360657,
            zc: 13.021758,
            r: 15.0,
            convex: true,
        },
    ),
    (
        -40.265268,
        -38.053345,
        Piece::Line {
            z0: 18.152060,
            slope: -2.747477,
        },
    ),
    (
        -38.053345,
        -28.470900,
        Piece::Arc {
            yc: -24.897649,
            zc: 16.863135,
            r: 14.0,
            convex: false,
        },
    ),
    (
        -28.470900,
        -10.75,
        Piece::Arc {
            yc: -5.5,
            zc: 90.345998,
            r: 90.0,
            convex: false,
        },
    ),
    (
        -10.75,
        4.253514,
        Piece::Arc {
            yc: 15.5,
            zc: 449.732976,
            r: 450.0,
            convex: false,
        },
    ),
    (
        4.253514,
        30.0,
        Piece::Line {
            z0: -0.126465,
            slope: -1.0 / 40.0,
        },
    ),
    (
        30.0,
        60.0,
        Piece::Line {
            z0: -0.770127,
            slope: -1.0 / 15.0,
        },
    ),
    (
        60.0,
        65.0,
        Piece::Line {
            z0: -2.770127,
            slope: -1.0,
        },
    ),
];

/// 60N half head, y >= 0 (mirror for y < 0): 60N_rail_head_analytic.md table; the 1:20 flank
/// is continued to 30 mm below the crown, as far as the source points go.
const RAIL_60N: [(f64, f64, Piece); 5] = [
    (
        0.0,
        9.0,
        Piece::Arc {
            yc: 0.0,
            zc: 200.0,
            r: 200.0,
            convex: false,
        },
    ),
    (
        9.0,
        25.5345,
        Piece::Arc {
            yc: 6.3,
            zc: 60.141822,
            r: 60.0,
            convex: false,
        },
    ),
    (
        25.5345,
        34.4145,
        Piece::Arc {
            yc: 20.4053,
            zc: 18.464004,
            r: 16.0,
            convex: false,
        },
    ),
    (
        34.4145,
        35.399919,
        Piece::Arc {
            yc: 27.4099,
            zc: 14.599346,
            r: 8.0,
            convex: false,
        },
    ),
    (
        35.399919,
        36.189926,
        Piece::Line {
            z0: 14.199845,
            slope: 20.0,
        },
    ),
];

/// Points every ≤ `step` mm along the pieces, both ends of each piece included once.
fn sample(pieces: &[(f64, f64, Piece)], step: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut y, mut z) = (Vec::new(), Vec::new());
    for (k, &(y0, y1, piece)) in pieces.iter().enumerate() {
        let n = ((y1 - y0) / step).ceil().max(1.0) as usize;
        let first = if k == 0 { 0 } else { 1 };
        for i in first..=n {
            let yy = y0 + (y1 - y0) * i as f64 / n as f64;
            y.push(yy);
            z.push(piece.z(yy, y0));
        }
    }
    (y, z)
}

impl Profile {
    /// A built-in analytic profile by name: `"lma"` ([`Profile::lma`]) or `"rail_60n"`
    /// ([`Profile::rail_60n`]).
    ///
    /// Errors: `UnknownName` for another name.
    pub fn builtin(name: &str) -> Result<Self> {
        match name {
            "lma" => Profile::lma(),
            "rail_60n" => Profile::rail_60n(),
            _ => Err(crate::Error::UnknownName {
                kind: "built-in profile",
                value: name.to_string(),
                expected: "\"lma\", \"rail_60n\"",
            }),
        }
    }

    /// The LMA wheel (flange back at y = −70 mm, flange height 28 mm), sampled every 0.1 mm.
    pub fn lma() -> Result<Self> {
        let (y, z) = sample(&LMA, 0.1);
        let to_m = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-3).collect();
        Profile::new(
            ProfileKind::Wheel,
            to_m(y),
            to_m(z),
            0.0,
            "LMA (arcs and lines)",
            None,
        )
    }

    /// The 60N rail head, upright (no inclination built in), origin on the crown top.
    pub fn rail_60n() -> Result<Self> {
        let (half_y, half_z) = sample(&RAIL_60N, 0.1);
        let mut y: Vec<f64> = half_y.iter().rev().map(|v| -v).collect();
        let mut z: Vec<f64> = half_z.iter().rev().copied().collect();
        y.extend_from_slice(&half_y[1..]);
        z.extend_from_slice(&half_z[1..]);
        let to_m = |v: Vec<f64>| v.into_iter().map(|x| x * 1e-3).collect();
        Profile::new(
            ProfileKind::Rail,
            to_m(y),
            to_m(z),
            0.0,
            "60N (arcs and lines)",
            None,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lma_junctions_and_flange_height_match_the_definition() {
        let p = Profile::lma().unwrap();
        let at = |y_mm: f64| {
            let i =
                p.y.iter()
                    .position(|&y| (y * 1e3 - y_mm).abs() < 1e-9)
                    .unwrap();
            p.z[i] * 1e3
        };
        let tip = p.z.iter().copied().fold(f64::MIN, f64::max) * 1e3;
        assert!((tip - 28.0).abs() < 2e-4, "{tip}");
        assert!((at(-62.307692) - 24.659229).abs() < 1e-5);
        assert!((at(-38.053345) - 12.074853).abs() < 1e-4);
        assert!((at(-10.75) - 0.499254).abs() < 1e-5);
        assert!((at(30.0) + 0.770127).abs() < 1e-6);
    }

    #[test]
    fn rail_60n_junctions_match_the_definition() {
        let p = Profile::rail_60n().unwrap();
        let at = |y_mm: f64| {
            let i =
                p.y.iter()
                    .position(|&y| (y * 1e3 - y_mm).abs() < 1e-9)
                    .unwrap();
            p.z[i] * 1e3
        };
        assert!((at(9.0) - 0.202603).abs() < 1e-5);
        assert!((at(-25.5345) - 3.308434).abs() < 1e-4);
        assert!((at(34.4145) - 10.734688).abs() < 1e-4);
        assert!((at(35.399919) - 14.199845).abs() < 1e-4);
    }
}
