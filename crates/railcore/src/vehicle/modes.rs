//! Linear analyses of the car alone on a given support: undamped eigenmodes with a name for
//! each (like the paper's Table 3), and the linear static deflection under a load.
//!
//! Owns [`Support`] (extra stiffness on the DOFs plus held DOFs: the linearized contact the
//! coupling supplies, or a stand-in), [`VehicleMode`], [`vehicle_modes`],
//! [`static_deflection`] and the mode naming by kinetic energy ([`name_mode`]). Relies on
//! [`super::assembly`] and on [`crate::solver::eigen::symmetric_modes`] (the one
//! eigen-solver of railcore).
//!
//! Stand-ins until the coupling supplies the linearized contact:
//! * [`Support::rigid_wheelsets`]: every wheelset DOF held (the car on rigid axles);
//! * [`Support::hertz`]: a vertical linearized Hertz spring under each wheel (Zhai's
//!   formula, physics §14.1) with the wheelsets' longitudinal, lateral, spin and yaw
//!   motions held, standing in for the creep forces that tie the wheelsets to the rails at
//!   running speed.

use super::assembly::Vehicle;
use super::elements::{Anchor, add_outer};
use super::layout::{Body, Motion};
use crate::error::{Error, Result};
use crate::solver::eigen::symmetric_modes;

/// Extra stiffness and held DOFs for a linear analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Added to `K`: row-major `n × n` (N/m, N·m/rad), or empty for none.
    pub stiffness: Vec<f64>,
    /// DOF indices held at zero (removed from the problem).
    pub held: Vec<usize>,
}

impl Support {
    /// No support: the free car.
    pub fn free() -> Self {
        Self {
            stiffness: Vec::new(),
            held: Vec::new(),
        }
    }

    /// Every DOF of the four wheelsets held.
    pub fn rigid_wheelsets(v: &Vehicle) -> Self {
        let mut s = Self::free();
        s.hold_bodies(v, &[0, 1, 2, 3].map(Body::Wheelset));
        s
    }

    /// Vertical springs of stiffness `k_wheel` (N/m) under each wheel at the nominal
    /// contact points, with the wheelsets' x, y, spin and yaw held.
    pub fn vertical_springs(v: &Vehicle, k_wheel: f64) -> Self {
        let n = v.n_dofs();
        let mut k = vec![0.0; n * n];
        let mut held = Vec::new();
        for i in 0..4 {
            for side in [1.0, -1.0] {
                let [_, _, z] =
                    v.point_rows(Anchor::Body(Body::Wheelset(i)), v.contact_point(i, side));
                add_outer(&mut k, n, &z, k_wheel);
            }
            for m in [
                Motion::Longitudinal,
                Motion::Lateral,
                Motion::Pitch,
                Motion::Yaw,
            ] {
                held.extend(v.dof(Body::Wheelset(i), m));
            }
        }
        Self { stiffness: k, held }
    }

    /// [`Self::vertical_springs`] with the linearized Hertz stiffness at the static wheel
    /// load `m g / 8` ([`hertz_stiffness`]).
    pub fn hertz(v: &Vehicle) -> Self {
        let load = v.total_mass() * super::assembly::GRAVITY / 8.0;
        Self::vertical_springs(v, hertz_stiffness(load, v.params.wheelset.radius))
    }

    /// Also holds every DOF of `bodies`.
    pub fn hold_bodies(&mut self, v: &Vehicle, bodies: &[Body]) {
        for &b in bodies {
            for m in Motion::ALL {
                if let Some(i) = v.dof(b, m)
                    && !self.held.contains(&i)
                {
                    self.held.push(i);
                }
            }
        }
    }
}

/// The named supports of [`modes_of`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SupportKind {
    /// [`Support::free`].
    Free,
    /// [`Support::rigid_wheelsets`].
    Rigid,
    /// [`Support::hertz`].
    Hertz,
}

impl std::str::FromStr for SupportKind {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "free" => Ok(Self::Free),
            "rigid" => Ok(Self::Rigid),
            "hertz" => Ok(Self::Hertz),
            _ => Err(crate::Error::UnknownName {
                kind: "support",
                value: s.to_string(),
                expected: "\"free\", \"rigid\", \"hertz\"",
            }),
        }
    }
}

/// The modes of the car of `params` with DOF set `set` on the support `kind`, with every
/// DOF of `hold` held in addition (e.g. the bogie frames, for the car body alone).
///
/// Errors: those of [`Vehicle::new`] and [`vehicle_modes`].
pub fn modes_of(
    params: &super::params::VehicleParams,
    set: super::layout::DofSet,
    kind: SupportKind,
    hold: &[Body],
) -> Result<(Vehicle, Vec<VehicleMode>)> {
    let v = Vehicle::new(params, set)?;
    let mut support = match kind {
        SupportKind::Free => Support::free(),
        SupportKind::Rigid => Support::rigid_wheelsets(&v),
        SupportKind::Hertz => Support::hertz(&v),
    };
    support.hold_bodies(&v, hold);
    let modes = vehicle_modes(&v, &support)?;
    Ok((v, modes))
}

/// Tangent stiffness `dN/dδ = 1.5 N^{1/3} / G` (N/m) of Zhai's simplified Hertz law
/// `N = (δ/G)^{3/2}` at the wheel load `wheel_load` (N), with the conical-tread coefficient
/// `G = 4.57·10⁻⁸ R^{−0.149}` m/N^{2/3` for wheel radius `radius` (m) [literature,
/// unchecked; physics §14.1]. About 1.3 GN/m for the CRH3 at 76 kN.
pub fn hertz_stiffness(wheel_load: f64, radius: f64) -> f64 {
    let g = 4.57e-8 * radius.powf(-0.149);
    1.5 * wheel_load.max(0.0).cbrt() / g
}

/// Kinetic-energy shares of one mode: `by_dof[b][m]` for body `b` (order of [`Body::ALL`])
/// and motion `m` (order of [`Motion::ALL`]); they sum to 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Energy {
    pub by_dof: [[f64; 6]; 7],
}

impl Energy {
    /// Share of one body.
    pub fn body(&self, b: Body) -> f64 {
        self.by_dof[b.id()].iter().sum()
    }

    /// Shares of the three body groups: car body, bogie frames, wheelsets.
    pub fn groups(&self) -> [f64; 3] {
        let s = |ids: &[usize]| {
            ids.iter()
                .map(|&i| self.by_dof[i].iter().sum::<f64>())
                .sum()
        };
        [s(&[0]), s(&[1, 2]), s(&[3, 4, 5, 6])]
    }

    /// Share of the lateral block (y, roll, yaw) over all bodies.
    pub fn lateral(&self) -> f64 {
        let lat = [1, 3, 5];
        self.by_dof
            .iter()
            .map(|b| lat.iter().map(|&m| b[m]).sum::<f64>())
            .sum()
    }
}

/// One undamped mode of the car.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleMode {
    /// Natural frequency, Hz.
    pub frequency: f64,
    /// `M`-normalized shape over all `n` DOFs (zero at held DOFs), m·kg^{-1/2}.
    pub shape: Vec<f64>,
    /// Dominant body and motion, e.g. `"car body lower sway"`, `"bogie pitch (anti-phase)"`.
    pub name: String,
    pub energy: Energy,
}

/// All undamped modes `K φ = ω² M φ` of the car on `support`, ascending in frequency.
///
/// Errors: `ShapeMismatch` if `support.stiffness` is neither empty nor `n × n`,
/// `InvalidArgument` for a held index ≥ n, and the eigen-solver's errors.
pub fn vehicle_modes(vehicle: &Vehicle, support: &Support) -> Result<Vec<VehicleMode>> {
    let (free, m, k) = reduced(vehicle, support)?;
    let r = free.len();
    let modes = symmetric_modes(r, &m, &k)?;
    let freqs = modes.freqs_hz();
    let n = vehicle.n_dofs();
    let mut out = Vec::with_capacity(r);
    for (j, &frequency) in freqs.iter().enumerate() {
        let mut shape = vec![0.0; n];
        for (a, &i) in free.iter().enumerate() {
            shape[i] = modes.shape(a, j);
        }
        let energy = energy(vehicle, &shape);
        let name = name_mode(vehicle, &shape, &energy);
        out.push(VehicleMode {
            frequency,
            shape,
            name,
            energy,
        });
    }
    Ok(out)
}

/// The static deflection `q` (length n, m and rad; zero at held DOFs) of the linear car on
/// `support` under the load `load` (length n, N and N·m), by the modal expansion
/// `q = Σ φ_j φ_jᵀ f / ω_j²` (exact when every retained mode has ω > 0).
///
/// Errors: `Singular` if the supported car still has a zero-frequency mode (it would move
/// off without bound), plus those of [`vehicle_modes`].
pub fn static_deflection(vehicle: &Vehicle, support: &Support, load: &[f64]) -> Result<Vec<f64>> {
    let n = vehicle.n_dofs();
    if load.len() != n {
        return Err(Error::ShapeMismatch {
            name: "load",
            found: load.len(),
            expected: n,
        });
    }
    crate::error::all_finite("load", load)?;
    let (free, m, k) = reduced(vehicle, support)?;
    let modes = symmetric_modes(free.len(), &m, &k)?;
    let largest = modes.omega2.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let mut q = vec![0.0; n];
    for (j, &w2) in modes.omega2.iter().enumerate() {
        if w2 <= 1e-12 * largest {
            return Err(Error::Singular {
                what: "supported vehicle stiffness (a rigid-body mode is left)",
            });
        }
        let fj: f64 = free
            .iter()
            .enumerate()
            .map(|(a, &i)| modes.shape(a, j) * load[i])
            .sum();
        for (a, &i) in free.iter().enumerate() {
            q[i] += modes.shape(a, j) * fj / w2;
        }
    }
    Ok(q)
}

/// The free DOFs and the reduced `M`, `K + K_support` over them.
fn reduced(vehicle: &Vehicle, support: &Support) -> Result<(Vec<usize>, Vec<f64>, Vec<f64>)> {
    let n = vehicle.n_dofs();
    if !support.stiffness.is_empty() && support.stiffness.len() != n * n {
        return Err(Error::ShapeMismatch {
            name: "support.stiffness",
            found: support.stiffness.len(),
            expected: n * n,
        });
    }
    crate::error::all_finite("support.stiffness", &support.stiffness)?;
    if let Some(&i) = support.held.iter().find(|&&i| i >= n) {
        return Err(Error::InvalidArgument {
            name: "support.held",
            value: i as f64,
            reason: "DOF index beyond the vehicle's DOFs",
        });
    }
    let free: Vec<usize> = (0..n).filter(|i| !support.held.contains(i)).collect();
    let r = free.len();
    let (mut m, mut k) = (vec![0.0; r * r], vec![0.0; r * r]);
    for (a, &i) in free.iter().enumerate() {
        for (b, &j) in free.iter().enumerate() {
            m[a * r + b] = vehicle.mass()[i * n + j];
            let extra = support.stiffness.get(i * n + j).copied().unwrap_or(0.0);
            k[a * r + b] = vehicle.stiffness()[i * n + j] + extra;
        }
    }
    Ok((free, m, k))
}

/// Kinetic-energy shares `M_ii φ_i² / φᵀMφ` (M is diagonal).
fn energy(vehicle: &Vehicle, shape: &[f64]) -> Energy {
    let n = vehicle.n_dofs();
    let layout = vehicle.layout();
    let mut by_dof = [[0.0; 6]; 7];
    let mut total = 0.0;
    for (i, &phi) in shape.iter().enumerate() {
        let e = vehicle.mass()[i * n + i] * phi * phi;
        if let Some((b, m)) = layout.dof(i) {
            by_dof[b.id()][m.local()] += e;
        }
        total += e;
    }
    if total > 0.0 {
        for row in &mut by_dof {
            for e in row.iter_mut() {
                *e /= total;
            }
        }
    }
    Energy { by_dof }
}

/// Names a mode by the body group holding most of its kinetic energy and the motion
/// holding most of that group's energy. The car body's lateral and roll, when both carry
/// at least 10 % of its energy, make a sway: "lower sway" if the roll centre lies above the
/// CG (the lower part swings most), "upper sway" if below. Two bogie frames (or wheelsets)
/// with comparable energy are "in phase" or "anti-phase" by the signs of their motion.
pub fn name_mode(vehicle: &Vehicle, shape: &[f64], energy: &Energy) -> String {
    let groups = energy.groups();
    let g = (0..3).fold(0, |a, i| if groups[i] > groups[a] { i } else { a });
    let members: &[usize] = match g {
        0 => &[0],
        1 => &[1, 2],
        _ => &[3, 4, 5, 6],
    };
    let mut motion_share = [0.0; 6];
    for &b in members {
        for (m, e) in energy.by_dof[b].iter().enumerate() {
            motion_share[m] += e / groups[g].max(f64::MIN_POSITIVE);
        }
    }
    let m = (0..6).fold(0, |a, i| {
        if motion_share[i] > motion_share[a] {
            i
        } else {
            a
        }
    });
    let motion = Motion::ALL[m];
    match g {
        0 => carbody_name(vehicle, shape, &motion_share, motion),
        1 => group_name(
            vehicle,
            shape,
            energy,
            "bogie",
            &[Body::Bogie(0), Body::Bogie(1)],
            motion,
        ),
        _ => group_name(
            vehicle,
            shape,
            energy,
            "wheelset",
            &[0, 1, 2, 3].map(Body::Wheelset),
            motion,
        ),
    }
}

fn carbody_name(vehicle: &Vehicle, shape: &[f64], share: &[f64; 6], motion: Motion) -> String {
    let (lat, roll) = (share[1], share[3]);
    if matches!(motion, Motion::Lateral | Motion::Roll) && lat >= 0.1 && roll >= 0.1 {
        let at = |m| vehicle.dof(Body::CarBody, m).map_or(0.0, |i| shape[i]);
        // y(h) = y_cg − φ h vanishes at h = y_cg / φ above the CG.
        let centre = at(Motion::Lateral) / at(Motion::Roll);
        let kind = if centre > 0.0 { "lower" } else { "upper" };
        return format!("car body {kind} sway");
    }
    format!("car body {}", motion_word(motion))
}

fn group_name(
    vehicle: &Vehicle,
    shape: &[f64],
    energy: &Energy,
    word: &str,
    bodies: &[Body],
    motion: Motion,
) -> String {
    let what = motion_word_for(word, motion);
    let e: Vec<f64> = bodies
        .iter()
        .map(|&b| energy.by_dof[b.id()][motion.local()])
        .collect();
    let total: f64 = e.iter().sum();
    let top = (0..e.len()).fold(0, |a, i| if e[i] > e[a] { i } else { a });
    if e[top] > 0.75 * total {
        return format!("{} {what}", bodies[top].name());
    }
    let sign = |b: Body| vehicle.dof(b, motion).map_or(0.0, |i| shape[i]).signum();
    if bodies.len() == 2 {
        let phase = if sign(bodies[0]) == sign(bodies[1]) {
            "in phase"
        } else {
            "anti-phase"
        };
        return format!("{word} {what} ({phase})");
    }
    format!("{word}s {what}")
}

fn motion_word(motion: Motion) -> &'static str {
    match motion {
        Motion::Longitudinal => "longitudinal",
        Motion::Lateral => "lateral",
        Motion::Vertical => "bounce",
        Motion::Roll => "roll",
        Motion::Pitch => "pitch",
        Motion::Yaw => "yaw",
    }
}

fn motion_word_for(word: &str, motion: Motion) -> &'static str {
    if word == "wheelset" && motion == Motion::Pitch {
        "spin"
    } else {
        motion_word(motion)
    }
}
