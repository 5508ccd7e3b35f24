//! Rigid contact geometry of a whole wheelset: for a lateral shift, the contact point of each
//! wheel with the wheelset either at a prescribed roll or rolled until both wheels touch,
//! and the rolling-radius difference Δr. The engineers' view (Δr(y), contact angle,
//! conicity); the elastic contact the integrator uses is [`super::wheelset`]. Relies on
//! [`super::search`] only.

use super::search::{ContactPoint, SidePair};
use crate::error::{Error, Result};

/// The rigid contact of a wheelset at one lateral shift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidContact {
    /// Lateral shift, m (track y, to the left).
    pub y: f64,
    /// Wheelset roll, rad (prescribed, or solved so that both wheels touch).
    pub roll: f64,
    /// Wheelset vertical displacement at which each wheel just touches, m.
    pub z_left: f64,
    pub z_right: f64,
    pub left: ContactPoint,
    pub right: ContactPoint,
}

impl RigidContact {
    /// Rolling-radius difference `r_left − r_right`, m (positive for y > 0).
    pub fn delta_r(&self) -> f64 {
        self.left.radius - self.right.radius
    }
}

/// The first contact of one wheel (side sign `sigma`) and the wheelset z at which it touches.
fn touch(pair: &SidePair, sigma: f64, y: f64, roll: f64) -> Result<(ContactPoint, f64)> {
    let phi = sigma * roll;
    let (c, s) = (phi.cos(), phi.sin());
    let d_eta = sigma * y + pair.e * c + pair.r0 * s - pair.e;
    let offset = pair.e * s + pair.r0 * (1.0 - c);
    let point = pair
        .search(d_eta, phi)
        .first()
        .ok_or(Error::InvalidArgument {
            name: "y",
            value: y,
            reason: "wheel and rail do not meet at this shift",
        })?;
    Ok((point, -point.gap - offset))
}

/// Rigid contact at shift `y` (m); `roll` prescribed (rad), or `None`: the roll at which
/// both wheels touch at the same wheelset height (secant iteration).
pub fn rigid(left: &SidePair, right: &SidePair, y: f64, roll: Option<f64>) -> Result<RigidContact> {
    if !y.is_finite() {
        return Err(Error::InvalidArgument {
            name: "y",
            value: y,
            reason: "must be finite",
        });
    }
    let solve = |phi: f64| -> Result<RigidContact> {
        let (l, zl) = touch(left, 1.0, y, phi)?;
        let (r, zr) = touch(right, -1.0, y, phi)?;
        Ok(RigidContact {
            y,
            roll: phi,
            z_left: zl,
            z_right: zr,
            left: l,
            right: r,
        })
    };
    if let Some(phi) = roll {
        if !(phi.is_finite() && phi.abs() <= 0.2) {
            return Err(Error::InvalidArgument {
                name: "roll",
                value: phi,
                reason: "must be finite and within ±0.2 rad",
            });
        }
        return solve(phi);
    }
    // z_left − z_right changes by about 2e per radian of roll: secant from that slope.
    let mut phi = 0.0;
    let mut c = solve(phi)?;
    let slope = 2.0 * left.e;
    for _ in 0..50 {
        let residual = c.z_left - c.z_right;
        if residual.abs() < 1e-12 {
            break;
        }
        phi += residual / slope;
        c = solve(phi)?;
    }
    Ok(c)
}

/// Rigid contact at each shift of `y` (m) for a wheelset with wheels `left` and `right`
/// (profiles; their placements may differ, e.g. in r0) on two `rail`s: the whole sweep the
/// engineers' plots and the conicity are made of.
pub fn sweep(
    left: (&super::Profile, &super::search::Placement),
    right: (&super::Profile, &super::search::Placement),
    rail: &super::Profile,
    y: &[f64],
    roll: Option<f64>,
) -> Result<Vec<RigidContact>> {
    crate::error::all_finite("y", y)?;
    let left = SidePair::new(left.0, rail, left.1)?;
    let right = SidePair::new(right.0, rail, right.1)?;
    y.iter().map(|&yy| rigid(&left, &right, yy, roll)).collect()
}
