//! Rigid bodies of the car: mass properties and the small-rotation kinematics of a point
//! fixed to a body.
//!
//! Owns [`RigidBody`] and [`point_map`]. Relies on nothing else. A body's motion is the
//! displacement `t` of its CG and a small rotation vector `θ = (roll, pitch, yaw)` about the
//! track axes; a point at nominal position `r` moves by `u = t + θ × (r − r_cg)` (first order
//! in θ, which is all a linear suspension model needs). Positions are global: x from the
//! car-body centre (forward), y to the left of the track centre line, z up from the top of
//! the rail, m.

/// Mass properties and nominal position of one rigid body with principal axes along the
/// track axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass: f64,
    /// Moments of inertia about the CG `(I_xx, I_yy, I_zz)`, kg·m².
    pub inertia: [f64; 3],
    /// Nominal CG position `(x, y, z)`, m.
    pub cg: [f64; 3],
}

impl RigidBody {
    /// The diagonal of the 6×6 mass matrix in local order x, y, z, roll, pitch, yaw.
    pub fn mass_diagonal(&self) -> [f64; 6] {
        let [ix, iy, iz] = self.inertia;
        [self.mass, self.mass, self.mass, ix, iy, iz]
    }
}

/// The 3×6 map from a body's local motion `(t, θ)` to the displacement of the point at
/// `point` (global nominal position, m): rows x, y, z of `t + θ × d` with `d = point − cg`.
///
/// With `spin = false` the pitch column is zeroed: a wheelset's axle box does not turn with
/// the wheelset's spin about its axle.
pub fn point_map(body: &RigidBody, point: [f64; 3], spin: bool) -> [[f64; 6]; 3] {
    let d = [
        point[0] - body.cg[0],
        point[1] - body.cg[1],
        point[2] - body.cg[2],
    ];
    let p = if spin { 1.0 } else { 0.0 };
    // θ × d = (θy dz − θz dy, θz dx − θx dz, θx dy − θy dx).
    [
        [1.0, 0.0, 0.0, 0.0, p * d[2], -d[1]],
        [0.0, 1.0, 0.0, -d[2], 0.0, d[0]],
        [0.0, 0.0, 1.0, d[1], -p * d[0], 0.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact rotation of `d` by the rotation vector `θ` (Rodrigues), minus `d`.
    fn exact_displacement(theta: [f64; 3], d: [f64; 3]) -> [f64; 3] {
        let a = (theta[0].powi(2) + theta[1].powi(2) + theta[2].powi(2)).sqrt();
        let k = [theta[0] / a, theta[1] / a, theta[2] / a];
        let kxd = [
            k[1] * d[2] - k[2] * d[1],
            k[2] * d[0] - k[0] * d[2],
            k[0] * d[1] - k[1] * d[0],
        ];
        let kd = k[0] * d[0] + k[1] * d[1] + k[2] * d[2];
        let (s, c) = a.sin_cos();
        [0, 1, 2].map(|i| d[i] * c + kxd[i] * s + k[i] * kd * (1.0 - c) - d[i])
    }

    #[test]
    fn point_map_is_the_first_order_rotation() {
        let body = RigidBody {
            mass: 1.0,
            inertia: [1.0; 3],
            cg: [0.5, -0.2, 1.7],
        };
        let point = [8.7, 1.2, 0.9];
        let d = [8.2, 1.4, -0.8];
        let theta = [1e-5, -2e-5, 3e-5];
        let map = point_map(&body, point, true);
        let exact = exact_displacement(theta, d);
        for row in 0..3 {
            let lin: f64 = (0..3).map(|j| map[row][3 + j] * theta[j]).sum();
            // Second-order remainder |θ|²|d| ≈ 1e-8 m.
            assert!(
                (lin - exact[row]).abs() < 2e-8,
                "{row}: {lin} {}",
                exact[row]
            );
        }
    }
}
