//! The optional rail-pad/fastener layer of the track (physics §12).
//!
//! Owns [`RailPads`] (the per-wheel settings, with their [`Params`] names),
//! [`DiscreteSupport`] (their derivation from a
//! rail on discrete fasteners) and `PadLayer`, the layer inside a coupled system: the
//! diagonal block of the rail masses, the rail state each wheel meets, and the pad forces
//! and their tangent between each rail mass and the deck. Relies on the bridge's rail rows
//! that [`super::CoupledSystem`] computes at each wheel's position, on
//! [`crate::contact::RailPair`] and on [`crate::solver::model`].
//!
//! Model (the "moving rail mass" of modal vehicle–track–bridge codes): under each wheel a
//! rail mass `m_r` with a lateral and a vertical DOF (absolute displacements, m) moves with
//! the wheel; a spring–damper `k_p`, `c_p` per direction joins it to its base, the deck at
//! the wheel's position (bridge rail rows; zero on the rigid approach track) plus the
//! irregularity. The wheel's contact force acts on the rail mass; the pad force
//! `k_p (u − b) + c_p (u̇ − ḃ)` acts on the deck through the rail rows. The rail's roll
//! stays the deck's. The convective terms of a mass that moves along the rail are left out
//! (as for the rail rows, docs/coupling.md).
//!
//! DOFs: after the train's DOFs and the bridge's modal coordinates, four per wheelset:
//! left rail y, z, right rail y, z. `k_p`, `c_p` on those DOFs are in the constant linear
//! block (exact for Newton; the rail masses stay held where the rows vanish); the coupling
//! to the base is in the force, with an exact tangent (the force is linear in `q`, `q̇`).

use crate::bridge::RailRows;
use crate::contact::{RailPair, RailState};
use crate::error::{Result, positive};
use crate::params::{Params, Slot};
use crate::solver::model::{Block, SparseRow, Tangent};

/// The per-wheel rail-pad/fastener layer: an effective rail mass on an effective pad
/// spring–damper, lateral and vertical. The names of the fields' errors are the binding's
/// keys (`rail_mass_vertical`, `rail_pad_stiffness_vertical`, …).
///
/// Default: [`DiscreteSupport::default`] through [`DiscreteSupport::effective`], i.e.
/// m_r = 64.6 kg / 49.8 kg, k_p = 1.478e8 N/m / 5.26e7 N/m, c_p = 1.279e5 N·s/m /
/// 6.57e4 N·s/m (vertical / lateral).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailPads {
    /// Rail mass moving vertically with each wheel, kg.
    pub mass_vertical: f64,
    /// Rail mass moving laterally with each wheel, kg.
    pub mass_lateral: f64,
    /// Vertical stiffness between the rail mass and the deck, N/m.
    pub stiffness_vertical: f64,
    /// Lateral stiffness between the rail mass and the deck, N/m.
    pub stiffness_lateral: f64,
    /// Vertical damping between the rail mass and the deck, N·s/m.
    pub damping_vertical: f64,
    /// Lateral damping between the rail mass and the deck, N·s/m.
    pub damping_lateral: f64,
}

impl Default for RailPads {
    fn default() -> Self {
        DiscreteSupport::default().per_wheel()
    }
}

impl RailPads {
    /// Errors (`InvalidArgument` naming the binding's key) for a mass or stiffness that is
    /// not finite and > 0, or a damping that is negative or not finite. A zero stiffness
    /// would leave the rail mass without static support.
    pub fn check(&self) -> Result<()> {
        positive("rail_mass_vertical", self.mass_vertical)?;
        positive("rail_mass_lateral", self.mass_lateral)?;
        positive("rail_pad_stiffness_vertical", self.stiffness_vertical)?;
        positive("rail_pad_stiffness_lateral", self.stiffness_lateral)?;
        crate::error::non_negative("rail_pad_damping_vertical", self.damping_vertical)?;
        crate::error::non_negative("rail_pad_damping_lateral", self.damping_lateral)?;
        Ok(())
    }
}

impl Params for RailPads {
    const KIND: &'static str = "rail-pad parameter";
    const EXPECTED: &'static str = "the names of RailPads::keys(), e.g. \"rail_mass_vertical\"";

    /// [`RailPads::default`].
    fn defaults() -> Self {
        Self::default()
    }

    fn slots(&mut self) -> Vec<(&'static str, Slot<'_>)> {
        vec![
            (
                "rail_pad_stiffness_vertical",
                Slot::Real(&mut self.stiffness_vertical),
            ),
            (
                "rail_pad_stiffness_lateral",
                Slot::Real(&mut self.stiffness_lateral),
            ),
            (
                "rail_pad_damping_vertical",
                Slot::Real(&mut self.damping_vertical),
            ),
            (
                "rail_pad_damping_lateral",
                Slot::Real(&mut self.damping_lateral),
            ),
            ("rail_mass_vertical", Slot::Real(&mut self.mass_vertical)),
            ("rail_mass_lateral", Slot::Real(&mut self.mass_lateral)),
        ]
    }

    /// [`RailPads::check`].
    fn validate(&self) -> Result<()> {
        self.check()
    }
}

/// A rail on discrete fasteners, from which [`DiscreteSupport::effective`] derives the
/// per-wheel layer by the beam on an elastic (Winkler) foundation.
///
/// Smearing the fasteners (stiffness `k_f`, damping `c_f`, spacing `a`) gives the foundation
/// modulus `k_s = k_f / a` (N/m²). A point load `P` on an infinite beam `EI` on it deflects
/// as `w(x) = w₀ e^{−β|x|} (cos βx + sin β|x|)` with `β = (k_s / 4EI)^{1/4}` and
/// `w₀ = P β / (2 k_s)` (Hetényi), so the stiffness under the wheel is
///
/// `k_p = P / w₀ = 2 k_s / β = 2 (k_f / a) (4 EI / (k_f / a))^{1/4}`.
///
/// The rail mass and the damping follow from the same shape (Rayleigh: kinetic energy and
/// dissipation of the deflected rail against those of a point at `w₀`), with
/// `∫ (w / w₀)² dx = 3 / (2β)`: `m_r = 3 ρA / (2β)`, `c_p = 3 (c_f / a) / (2β)`.
///
/// Defaults: CHN60 rail, E = 2.059e11 Pa, I_y = 3.217e-5 m⁴, ρA = 60.64 kg/m [checked: Zhai,
/// Wang & Lin, JSV 270 (2004), track data in DanielCanteroNTNU/TTB-2D; physics §12];
/// I_z = 5.24e-6 m⁴ [literature, unchecked: CHN60 lateral second moment 524 cm⁴]; vertical
/// pad/fastener k_f = 6.5e7 N/m, c_f = 7.5e4 N·s/m [checked: same source; ballasted track
/// there; WJ-8 slab-track fastenings are quoted at ≈ 6e7 N/m, 5e4 N·s/m
/// [literature, unchecked]]; lateral k_f = 3.0e7 N/m, c_f = 5.0e4 N·s/m [default, assumed];
/// spacing a = 0.625 m [default, assumed: slab track 0.625–0.65 m, physics §12].
///
/// Numbers: vertical k_s = 1.04e8 N/m², 1/β = 0.7104 m, k_p = 1.478e8 N/m, m_r = 64.6 kg,
/// c_p = 1.279e5 N·s/m (rail mass on the pad at 241 Hz, ζ = 0.65); lateral k_s = 4.8e7 N/m²,
/// 1/β = 0.5476 m, k_p = 5.26e7 N/m, m_r = 49.8 kg, c_p = 6.57e4 N·s/m (164 Hz, ζ = 0.64).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteSupport {
    /// Young's modulus of the rail, Pa.
    pub rail_modulus: f64,
    /// Second moment of area of the rail for vertical bending, m⁴.
    pub rail_inertia_vertical: f64,
    /// Second moment of area of the rail for lateral bending, m⁴.
    pub rail_inertia_lateral: f64,
    /// Mass of the rail per unit length, kg/m.
    pub rail_mass_per_length: f64,
    /// Distance between fasteners, m.
    pub spacing: f64,
    /// Vertical stiffness of one fastener with its pad, N/m.
    pub fastener_stiffness_vertical: f64,
    /// Lateral stiffness of one fastener, N/m.
    pub fastener_stiffness_lateral: f64,
    /// Vertical damping of one fastener with its pad, N·s/m.
    pub fastener_damping_vertical: f64,
    /// Lateral damping of one fastener, N·s/m.
    pub fastener_damping_lateral: f64,
}

impl Default for DiscreteSupport {
    fn default() -> Self {
        Self {
            rail_modulus: 2.059e11,
            rail_inertia_vertical: 3.217e-5,
            rail_inertia_lateral: 5.24e-6,
            rail_mass_per_length: 60.64,
            spacing: 0.625,
            fastener_stiffness_vertical: 6.5e7,
            fastener_stiffness_lateral: 3.0e7,
            fastener_damping_vertical: 7.5e4,
            fastener_damping_lateral: 5.0e4,
        }
    }
}

impl DiscreteSupport {
    /// The per-wheel layer of this support (formulas in the type's docs). Errors
    /// (`InvalidArgument` naming the field) for a value that is not finite and > 0.
    pub fn effective(&self) -> Result<RailPads> {
        positive("rail_modulus", self.rail_modulus)?;
        positive("rail_inertia_vertical", self.rail_inertia_vertical)?;
        positive("rail_inertia_lateral", self.rail_inertia_lateral)?;
        positive("rail_mass_per_length", self.rail_mass_per_length)?;
        positive("spacing", self.spacing)?;
        positive(
            "fastener_stiffness_vertical",
            self.fastener_stiffness_vertical,
        )?;
        positive(
            "fastener_stiffness_lateral",
            self.fastener_stiffness_lateral,
        )?;
        crate::error::non_negative("fastener_damping_vertical", self.fastener_damping_vertical)?;
        crate::error::non_negative("fastener_damping_lateral", self.fastener_damping_lateral)?;
        Ok(self.per_wheel())
    }

    fn per_wheel(&self) -> RailPads {
        let (vm, vk, vc) = self.winkler(
            self.rail_inertia_vertical,
            self.fastener_stiffness_vertical,
            self.fastener_damping_vertical,
        );
        let (lm, lk, lc) = self.winkler(
            self.rail_inertia_lateral,
            self.fastener_stiffness_lateral,
            self.fastener_damping_lateral,
        );
        RailPads {
            mass_vertical: vm,
            mass_lateral: lm,
            stiffness_vertical: vk,
            stiffness_lateral: lk,
            damping_vertical: vc,
            damping_lateral: lc,
        }
    }

    /// `(m_r, k_p, c_p)` of one bending direction of the rail on the smeared fasteners.
    fn winkler(&self, inertia: f64, k_f: f64, c_f: f64) -> (f64, f64, f64) {
        let k_s = k_f / self.spacing;
        let inv_beta = (4.0 * self.rail_modulus * inertia / k_s).powf(0.25);
        (
            1.5 * self.rail_mass_per_length * inv_beta,
            2.0 * k_s * inv_beta,
            1.5 * c_f / self.spacing * inv_beta,
        )
    }
}

/// Rail-mass DOFs per wheelset: left y, z, right y, z.
const PER_WHEELSET: usize = 4;

/// The layer inside a coupled system: its settings and its first DOF.
#[derive(Debug, Clone)]
pub(super) struct PadLayer {
    pads: RailPads,
    offset: usize,
}

impl PadLayer {
    /// The layer with its DOFs from `offset` on (after the bridge's modal coordinates).
    pub(super) fn new(pads: RailPads, offset: usize) -> Result<Self> {
        pads.check()?;
        Ok(Self { pads, offset })
    }

    /// The rail masses' diagonal block for `wheelsets` wheelsets: `m_r`, `c_p`, `k_p`.
    pub(super) fn block(&self, wheelsets: usize) -> Result<Block> {
        let p = self.pads;
        let per =
            |lateral: f64, vertical: f64| [lateral, vertical, lateral, vertical].repeat(wheelsets);
        Block::diagonal(
            per(p.mass_lateral, p.mass_vertical),
            per(p.damping_lateral, p.damping_vertical),
            per(p.stiffness_lateral, p.stiffness_vertical),
        )
    }

    /// Wheelset `i`'s rail-mass DOFs `[left y, left z, right y, right z]`.
    pub(super) fn dofs(&self, i: usize) -> [usize; PER_WHEELSET] {
        let o = self.offset + PER_WHEELSET * i;
        [o, o + 1, o + 2, o + 3]
    }

    /// The rails wheelset `i` meets: the rail masses' motion, with the roll of the `base`
    /// (the deck at the wheel, whose roll the rail keeps).
    pub(super) fn rails(&self, i: usize, base: &RailPair, q: &[f64], v: &[f64]) -> RailPair {
        let d = self.dofs(i);
        let on_mass = |b: &RailState, y: usize, z: usize| RailState {
            y: q[y],
            z: q[z],
            roll: b.roll,
            vy: v[y],
            vz: v[z],
        };
        RailPair {
            left: on_mass(&base.left, d[0], d[1]),
            right: on_mass(&base.right, d[2], d[3]),
        }
    }

    /// Adds the wheels' forces on their rails (`on_rail` of the left and right wheel, track
    /// axes, N) to wheelset `i`'s rail masses.
    pub(super) fn add_wheel_forces(&self, i: usize, on_rail: [[f64; 3]; 2], f: &mut [f64]) {
        let d = self.dofs(i);
        for (k, force) in on_rail.iter().enumerate() {
            f[d[2 * k]] += force[1];
            f[d[2 * k + 1]] += force[2];
        }
    }

    /// Adds the pad forces between wheelset `i`'s rail masses and their `base` (deck plus
    /// irregularity; `rows` the deck's rail rows, empty off the bridge; bridge coordinates
    /// from `nt` on): the base's pull on the masses (their own `−k_p u − c_p u̇` is in the
    /// linear block) and the pad force on the deck.
    #[allow(clippy::too_many_arguments)] // the state, the base and its rows: one call site
    pub(super) fn add_pad_forces(
        &self,
        i: usize,
        base: &RailPair,
        rows: &[RailRows; 2],
        nt: usize,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
    ) {
        let (p, d) = (self.pads, self.dofs(i));
        for (k, (b, r)) in [base.left, base.right].iter().zip(rows).enumerate() {
            let (jy, jz) = (d[2 * k], d[2 * k + 1]);
            f[jy] += p.stiffness_lateral * b.y + p.damping_lateral * b.vy;
            f[jz] += p.stiffness_vertical * b.z + p.damping_vertical * b.vz;
            let fy = p.stiffness_lateral * (q[jy] - b.y) + p.damping_lateral * (v[jy] - b.vy);
            let fz = p.stiffness_vertical * (q[jz] - b.z) + p.damping_vertical * (v[jz] - b.vz);
            for (j, (&ly, &lz)) in r.lateral.iter().zip(&r.vertical).enumerate() {
                f[nt + r.offset + j] += ly * fy + lz * fz;
            }
        }
    }

    /// Pushes the pad coupling's tangent for wheelset `i` (nothing off the bridge, where the
    /// base does not move with `q`): per rail and direction, rows `[u, row·q_b]` with
    /// `K_t = [[0, −k_p], [−k_p, k_p]]`, `C_t` alike (the `u, u` entry is in the linear block).
    pub(super) fn push_tangent(
        &self,
        i: usize,
        rows: &[RailRows; 2],
        nt: usize,
        tangent: &mut Tangent,
    ) {
        let (p, d) = (self.pads, self.dofs(i));
        let bridge_row = |values: &[f64], offset: usize| {
            let index = (0..values.len()).map(|j| nt + offset + j).collect();
            SparseRow::new(index, values.to_vec())
        };
        for (k, r) in rows.iter().enumerate() {
            if r.vertical.is_empty() {
                continue;
            }
            for (j, values, stiffness, damping) in [
                (d[2 * k], &r.lateral, p.stiffness_lateral, p.damping_lateral),
                (
                    d[2 * k + 1],
                    &r.vertical,
                    p.stiffness_vertical,
                    p.damping_vertical,
                ),
            ] {
                let pair = vec![
                    SparseRow::new(vec![j], vec![1.0]),
                    bridge_row(values, r.offset),
                ];
                let (s, c) = (stiffness, damping);
                tangent.push_block(pair, &[0.0, -s, -s, s], &[0.0, -c, -c, c]);
            }
        }
    }

    /// The contact coordinates' rows of wheelset `i`'s rails on the masses: left y, z,
    /// right y, z (the rolls stay the deck's rows).
    pub(super) fn contact_rows(&self, i: usize) -> [SparseRow; PER_WHEELSET] {
        self.dofs(i).map(|j| SparseRow::new(vec![j], vec![1.0]))
    }
}
