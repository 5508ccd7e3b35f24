//! Nonlinear suspension elements: the lateral bump stop with clearance and the yaw damper
//! with blow-off.
//!
//! Owns the two force laws ([`BumpStopLaw`], [`BlowOffDamperLaw`]) and
//! [`NonlinearElement`], which evaluates a law on one kinematic row `B` (the element's
//! extension `δ = B q`) and adds `−Bᵀ s(δ, δ̇)` to the force vector, with the tangent
//! `∂f/∂q = −Bᵀ (∂s/∂δ) B`, `∂f/∂q̇ = −Bᵀ (∂s/∂δ̇) B`. Relies on
//! [`crate::solver::model`] for the sparse row and the tangent. `s` is the element's
//! tension (positive when it resists a positive extension), N.

use crate::solver::model::{SparseRow, Tangent};

/// Lateral bump stop: free within `±clearance`, then a linear spring.
///
/// `s(δ) = k (|δ| − g) sign δ` for `|δ| > g`, else 0 (N, δ in m). A piecewise-linear stop
/// is the usual first model of a rubber stop [default, assumed]; the kink is at `|δ| = g`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumpStopLaw {
    /// Clearance g, m.
    pub clearance: f64,
    /// Contact stiffness k, N/m.
    pub stiffness: f64,
}

impl BumpStopLaw {
    /// Tension (N) and its derivative `ds/dδ` (N/m) at extension `d` (m).
    pub fn force(&self, d: f64) -> (f64, f64) {
        let over = d.abs() - self.clearance;
        if over > 0.0 {
            (self.stiffness * over * d.signum(), self.stiffness)
        } else {
            (0.0, 0.0)
        }
    }
}

/// Hydraulic damper with a relief valve: linear up to the blow-off force, then a much
/// flatter slope (the usual bilinear characteristic of yaw dampers [default, assumed]).
///
/// With `v_b = F_b / c`: `s(v) = c v` for `|v| ≤ v_b`, else `sign v · (F_b + c₂ (|v| − v_b))`
/// (N, v in m/s). Continuous at the blow-off; a damper with `c = 0` exerts no force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowOffDamperLaw {
    /// Damping below blow-off c, N·s/m.
    pub damping: f64,
    /// Blow-off force F_b, N.
    pub blow_off_force: f64,
    /// Damping above blow-off c₂, N·s/m.
    pub post_blow_off_damping: f64,
}

impl BlowOffDamperLaw {
    /// Tension (N) and its derivative `ds/dv` (N·s/m) at extension rate `v` (m/s).
    pub fn force(&self, v: f64) -> (f64, f64) {
        let c = self.damping;
        if c <= 0.0 {
            return (0.0, 0.0);
        }
        let v_b = self.blow_off_force / c;
        if v.abs() <= v_b {
            (c * v, c)
        } else {
            let s = self.blow_off_force + self.post_blow_off_damping * (v.abs() - v_b);
            (s * v.signum(), self.post_blow_off_damping)
        }
    }
}

/// Which law an element follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// Depends on the extension δ.
    BumpStop(BumpStopLaw),
    /// Depends on the extension rate δ̇.
    Damper(BlowOffDamperLaw),
}

/// One nonlinear element on one kinematic row.
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearElement {
    /// What the element is (e.g. `"yaw damper 1 left"`).
    pub name: String,
    /// The extension row `δ = row · q` (m per unit of the DOFs).
    pub row: SparseRow,
    pub law: Law,
}

impl NonlinearElement {
    /// Tension (N) and its derivatives `(∂s/∂δ, ∂s/∂δ̇)` at the state `(q, v)`.
    pub fn tension(&self, q: &[f64], v: &[f64]) -> (f64, f64, f64) {
        match self.law {
            Law::BumpStop(law) => {
                let (s, k) = law.force(self.row.dot(q));
                (s, k, 0.0)
            }
            Law::Damper(law) => {
                let (s, c) = law.force(self.row.dot(v));
                (s, 0.0, c)
            }
        }
    }

    /// Adds `−rowᵀ s` to `f` and, if asked and nonzero, the element's rank-1 block to the
    /// tangent. Allocates only when it pushes a tangent block (the row is copied into it).
    pub fn add_force(&self, q: &[f64], v: &[f64], f: &mut [f64], tangent: Option<&mut Tangent>) {
        let (s, k, c) = self.tension(q, v);
        self.row.add_scaled_to(-s, f);
        if let Some(t) = tangent
            && (k != 0.0 || c != 0.0)
        {
            t.push_block(vec![self.row.clone()], &[k], &[c]);
        }
    }
}
