//! The coupled car–track–bridge system (design: `docs/coupling.md`): one car of
//! [`crate::vehicle`] running at constant speed over the modal [`crate::bridge`], its four
//! wheelsets meeting the two rails through [`crate::contact`], the rails following the deck
//! with the [`crate::track`] irregularities, and wind loads on the car body and the deck held
//! between their samples (physics §9). It implements [`Model`] for the [`crate::solver`].
//!
//! Owns [`SystemParams`], [`WindLoads`], [`CoupledSystem`] and the channel layout of a run
//! ([`Channels`]); [`simulate`] chains the static equilibrium and the time integration and
//! keeps what was computed when a run stops early. It touches the other modules only
//! through their public APIs.
//!
//! State: `q = [q_vehicle ; q_bridge]`, the vehicle's DOFs then the bridge's modal
//! coordinates. Track axes: x forward, y to the left, z up; the bridge starts at x = 0.

use std::ops::ControlFlow;

use crate::bridge::{Bridge, Rail, RailRows};
use crate::contact::{RailPair, RailState, WheelsetContact, WheelsetForces, WheelsetState};
use crate::error::{Error, Result, all_finite, positive};
use crate::solver::generalized_alpha::{Options, StepState, integrate};
use crate::solver::model::{Block, LinearSystem, Matrix, Model, SparseRow, Tangent};
use crate::solver::statics::{StaticOptions, static_equilibrium};
use crate::track::{Irregularity, RailIrregularity};
use crate::vehicle::{Body, CarBodyLoad, GRAVITY, Motion, Vehicle};
use crate::wind::synthesis::Hold;

/// Number of wheelsets of a car.
const WHEELSETS: usize = 4;
/// Contact coordinates per wheelset: wheelset y, z, roll, yaw, pitch; left rail y, z, roll;
/// right rail y, z, roll.
const R: usize = 11;

/// Settings of a coupled run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SystemParams {
    /// Running speed V, m/s.
    pub speed: f64,
    /// Position of the car-body centre at t = 0, m (negative: on the approach track).
    pub x_start: f64,
    /// Wheel lift above its rail that stops a run as derailed, m.
    pub derailment_lift: f64,
    /// Span whose mid-span response is recorded.
    pub report_span: usize,
    /// Height of the car-body floor above the rail top, m [default, assumed: 1.26 m].
    pub floor_height: f64,
    /// Length over which the irregularities fade in ahead of the car's starting position, m:
    /// the static step sees perfect track and the car runs smoothly onto the irregular one
    /// [default, assumed: 20 m].
    pub irregularity_ramp: f64,
    /// Time over which the wind loads fade in from t = 0, s: the static step carries gravity
    /// only (a steady side force would be held by the flanges alone, as creep forces need
    /// motion), and the running car takes up the wind smoothly on the approach
    /// [default, assumed: 0.5 s].
    pub wind_ramp: f64,
    /// Steps between refreshes of the finite-difference contact tangent (a slightly stale
    /// tangent only slows Newton down, it does not change the converged state).
    pub tangent_refresh: usize,
}

impl Default for SystemParams {
    fn default() -> Self {
        Self {
            speed: 60.0,
            x_start: -60.0,
            derailment_lift: 0.025,
            report_span: 0,
            floor_height: 1.26,
            irregularity_ramp: 20.0,
            wind_ramp: 0.5,
            tangent_refresh: 10,
        }
    }
}

/// Wind loads sampled every `dt_w` (s) from t = 0, held in between (physics §9).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindLoads {
    pub dt_w: f64,
    pub hold: Hold,
    /// Car-body loads about its CG (track axes), one per sample.
    pub car: Vec<CarBodyLoad>,
    /// Modal forces of the deck loads, `samples × n_modes` row-major (may be empty).
    pub deck: Vec<f64>,
}

impl WindLoads {
    /// Weights `(j0, j1, w1)`: the held value is `(1 − w1)·s[j0] + w1·s[j1]`.
    fn weights(&self, t: f64, samples: usize) -> (usize, usize, f64) {
        let last = samples - 1;
        let u = (t / self.dt_w).max(0.0);
        let j = (u.floor() as usize).min(last);
        match self.hold {
            Hold::ZeroOrder => (j, j, 0.0),
            Hold::Linear if j < last => (j, j + 1, u - j as f64),
            Hold::Linear => (last, last, 0.0),
        }
    }

    fn check(&self, n_modes: usize) -> Result<()> {
        positive("wind.dt_w", self.dt_w)?;
        if self.car.is_empty() {
            return Err(Error::ShapeMismatch {
                name: "wind.car",
                found: 0,
                expected: 1,
            });
        }
        if !self.deck.is_empty() && self.deck.len() != self.car.len() * n_modes {
            return Err(Error::ShapeMismatch {
                name: "wind.deck",
                found: self.deck.len(),
                expected: self.car.len() * n_modes,
            });
        }
        all_finite("wind.deck", &self.deck)?;
        for l in &self.car {
            all_finite("wind.car", &[l.side, l.lift, l.roll, l.pitch, l.yaw])?;
        }
        Ok(())
    }
}

/// Modal forces (`samples × n_modes`, row-major) of deck wind loads per unit length given
/// at the bridge's deck nodes (`samples × nodes` each: drag N/m along +y, lift N/m along +z,
/// moment N·m/m about +x), for [`WindLoads::deck`].
pub fn deck_modal_forces(
    bridge: &Bridge,
    drag: &[f64],
    lift: &[f64],
    moment: &[f64],
    samples: usize,
) -> Result<Vec<f64>> {
    let nodes = bridge.deck_nodes().len();
    for (name, a) in [
        ("deck_drag", drag),
        ("deck_lift", lift),
        ("deck_moment", moment),
    ] {
        if a.len() != samples * nodes {
            return Err(Error::ShapeMismatch {
                name,
                found: a.len(),
                expected: samples * nodes,
            });
        }
    }
    let p = bridge.n_modes();
    let mut out = vec![0.0; samples * p];
    for (j, chunk) in out.chunks_exact_mut(p).enumerate() {
        let at = j * nodes..(j + 1) * nodes;
        bridge.wind_modal_forces(&drag[at.clone()], &lift[at.clone()], &moment[at], chunk)?;
    }
    Ok(out)
}

/// One wheelset's DOF indices (y, z, roll, pitch, yaw; x if the set has it).
#[derive(Debug, Clone, Copy)]
struct WheelsetDofs {
    x: Option<usize>,
    y: usize,
    z: usize,
    roll: usize,
    pitch: usize,
    yaw: usize,
}

/// The cached contact tangent of one wheelset in its contact coordinates.
#[derive(Debug, Clone)]
struct ContactTangent {
    k: [f64; R * R],
    c: [f64; R * R],
}

/// The coupled system, ready for the solver.
pub struct CoupledSystem<'a> {
    vehicle: &'a Vehicle,
    bridge: &'a Bridge,
    contact: &'a WheelsetContact,
    irregularity: Option<&'a Irregularity>,
    wind: Option<WindLoads>,
    params: SystemParams,
    linear: LinearSystem,
    nv: usize,
    wheelsets: [WheelsetDofs; WHEELSETS],
    rows: [RailRows; 2],
    tangents: Vec<Option<(f64, ContactTangent)>>,
    dt_hint: f64,
    /// In the static step, springs on the DOFs that nothing holds at rest (wheelset spin,
    /// car-body x): exact, since no force depends on them there (their solution is 0).
    static_mode: bool,
    /// The steady-rolling velocities the static step holds (wheelset spins), if known.
    static_velocity: Vec<f64>,
    /// Rows of the reported span's mid-span displacement (fixed: computed once).
    midspan: RailRows,
}

impl<'a> CoupledSystem<'a> {
    /// Joins the parts. Errors name the bad setting (`speed`, `derailment_lift`,
    /// `report_span`, `wind.*`) or come from the linear system's assembly.
    pub fn new(
        vehicle: &'a Vehicle,
        bridge: &'a Bridge,
        contact: &'a WheelsetContact,
        irregularity: Option<&'a Irregularity>,
        wind: Option<WindLoads>,
        params: SystemParams,
    ) -> Result<Self> {
        positive("speed", params.speed)?;
        positive("derailment_lift", params.derailment_lift)?;
        all_finite("x_start", &[params.x_start, params.floor_height])?;
        crate::error::non_negative("irregularity_ramp", params.irregularity_ramp)?;
        crate::error::non_negative("wind_ramp", params.wind_ramp)?;
        if params.report_span >= bridge.params().spans {
            return Err(Error::InvalidArgument {
                name: "report_span",
                value: params.report_span as f64,
                reason: "must be < the number of spans",
            });
        }
        if let Some(w) = &wind {
            w.check(bridge.n_modes())?;
        }
        let nv = vehicle.n_dofs();
        let vehicle_block = Block::dense(
            nv,
            vehicle.mass().to_vec(),
            vehicle.damping().to_vec(),
            vehicle.stiffness().to_vec(),
        )?;
        let linear = LinearSystem::from_blocks(vec![vehicle_block, bridge.modal_block()])?;
        let wheelsets = std::array::from_fn(|i| wheelset_dofs(vehicle, i));
        let mut midspan = RailRows::default();
        bridge.midspan_rows(params.report_span, &mut midspan)?;
        Ok(Self {
            vehicle,
            bridge,
            contact,
            irregularity,
            wind,
            params,
            linear,
            nv,
            wheelsets,
            rows: Default::default(),
            tangents: vec![None; WHEELSETS],
            dt_hint: 0.0,
            static_mode: false,
            static_velocity: Vec::new(),
            midspan,
        })
    }

    /// Number of vehicle DOFs (the bridge's modal coordinates follow them).
    pub fn vehicle_dofs(&self) -> usize {
        self.nv
    }

    /// Position of wheelset `i` along the line at time `t`, m.
    pub fn wheelset_position(&self, i: usize, t: f64) -> f64 {
        self.params.x_start + self.params.speed * t + self.vehicle.wheelset_offset(i)
    }

    /// The wheelset's state relative to its nominal centred position (from `q`, `v`).
    fn wheelset_state(&self, i: usize, q: &[f64], v: &[f64]) -> WheelsetState {
        let d = self.wheelsets[i];
        WheelsetState {
            y: q[d.y],
            z: q[d.z],
            roll: q[d.roll],
            yaw: q[d.yaw],
            vy: v[d.y],
            vz: v[d.z],
            roll_rate: v[d.roll],
            yaw_rate: v[d.yaw],
            spin_perturbation: v[d.pitch],
            speed: self.params.speed,
        }
    }

    /// Rail states under wheelset `i` at time `t`; fills `self.rows` with the bridge rows.
    fn rails(&mut self, i: usize, t: f64, q: &[f64], v: &[f64]) -> RailPair {
        let mut rows = std::mem::take(&mut self.rows);
        let pair = self.rail_pair(i, t, q, v, &mut rows);
        self.rows = rows;
        pair
    }

    /// The irregularity of one rail at `x`, faded in by a cosine ramp that starts at the
    /// leading wheelset's position at t = 0 (so the static state is on perfect track).
    fn irregularity_at(&self, x: f64, left: bool) -> Option<RailIrregularity> {
        let irr = self.irregularity?;
        let start = self.wheelset_position(0, 0.0);
        let ramp = self.params.irregularity_ramp;
        let u = if ramp > 0.0 { (x - start) / ramp } else { 1.0 };
        if u <= 0.0 {
            return Some(RailIrregularity::default());
        }
        let r = irr.at(x, left);
        if u >= 1.0 {
            return Some(r);
        }
        let pi = std::f64::consts::PI;
        let (w, dw) = (0.5 - 0.5 * (pi * u).cos(), 0.5 * pi * (pi * u).sin() / ramp);
        Some(RailIrregularity {
            vertical: w * r.vertical,
            lateral: w * r.lateral,
            d_vertical: w * r.d_vertical + dw * r.vertical,
            d_lateral: w * r.d_lateral + dw * r.lateral,
        })
    }

    /// Contact forces of wheelset `i` at `(t, q, v)`.
    pub fn wheelset_contact(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<WheelsetForces> {
        let ws = self.wheelset_state(i, q, v);
        let rails = self.rails(i, t, q, v);
        self.contact.evaluate(&ws, &rails)
    }

    /// Generalized forces `g` on the contact coordinates of one wheelset.
    fn contact_coordinates_force(&self, ws: &WheelsetState, rails: &RailPair) -> Result<[f64; R]> {
        let w = self.contact.evaluate(ws, rails)?;
        let (l, r) = (w.left.on_rail, w.right.on_rail);
        Ok([
            w.force[1],
            w.force[2],
            w.moment[0],
            w.moment[2],
            w.moment[1],
            l[1],
            l[2],
            0.0,
            r[1],
            r[2],
            0.0,
        ])
    }

    /// `K_t = −∂g/∂s`, `C_t = −∂g/∂ṡ` by central differences in the contact coordinates.
    fn contact_tangent(&self, ws: &WheelsetState, rails: &RailPair) -> Result<ContactTangent> {
        let mut out = ContactTangent {
            k: [0.0; R * R],
            c: [0.0; R * R],
        };
        const DX: f64 = 1e-7; // m or rad: well inside the smooth range of the tables
        const DV: f64 = 1e-5; // m/s or rad/s
        for col in 0..R {
            for (rate, step) in [(false, DX), (true, DV)] {
                let (mut wp, mut rp) = (*ws, *rails);
                let (mut wm, mut rm) = (*ws, *rails);
                if !perturb(&mut wp, &mut rp, col, rate, step)
                    || !perturb(&mut wm, &mut rm, col, rate, -step)
                {
                    continue;
                }
                let gp = self.contact_coordinates_force(&wp, &rp)?;
                let gm = self.contact_coordinates_force(&wm, &rm)?;
                let target = if rate { &mut out.c } else { &mut out.k };
                for row in 0..R {
                    target[row * R + col] = -(gp[row] - gm[row]) / (2.0 * step);
                }
            }
        }
        Ok(out)
    }

    /// The sparse rows of the contact coordinates of wheelset `i` (after [`Self::rails`]).
    fn contact_rows(&self, i: usize) -> Vec<SparseRow> {
        let d = self.wheelsets[i];
        let unit = |j: usize| SparseRow::new(vec![j], vec![1.0]);
        let bridge_row = |values: &[f64], offset: usize| {
            let index = (0..values.len()).map(|j| self.nv + offset + j).collect();
            SparseRow::new(index, values.to_vec())
        };
        let mut rows = vec![
            unit(d.y),
            unit(d.z),
            unit(d.roll),
            unit(d.yaw),
            unit(d.pitch),
        ];
        for rail in &self.rows {
            rows.push(bridge_row(&rail.lateral, rail.offset));
            rows.push(bridge_row(&rail.vertical, rail.offset));
            rows.push(bridge_row(&rail.roll, rail.offset));
        }
        rows
    }

    /// Adds wheelset `i`'s contact forces to `f` (and its tangent block).
    fn add_contact(
        &mut self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        tangent: Option<&mut Tangent>,
    ) -> Result<()> {
        let ws = self.wheelset_state(i, q, v);
        let rails = self.rails(i, t, q, v);
        let w = self.contact.evaluate(&ws, &rails)?;
        let d = self.wheelsets[i];
        f[d.y] += w.force[1];
        f[d.z] += w.force[2];
        f[d.roll] += w.moment[0];
        f[d.pitch] += w.moment[1];
        f[d.yaw] += w.moment[2];
        if let Some(x) = d.x {
            f[x] += w.force[0];
        }
        for (rows, on_rail) in self.rows.iter().zip([w.left.on_rail, w.right.on_rail]) {
            for (j, (&ly, &lz)) in rows.lateral.iter().zip(&rows.vertical).enumerate() {
                f[self.nv + rows.offset + j] += ly * on_rail[1] + lz * on_rail[2];
            }
        }
        if let Some(tangent) = tangent {
            let refresh = self.params.tangent_refresh.max(1) as f64 * self.dt_hint;
            let stale = match &self.tangents[i] {
                Some((t_made, _)) => (t - t_made).abs() > refresh,
                None => true,
            };
            if stale {
                let fresh = self.contact_tangent(&ws, &rails)?;
                self.tangents[i] = Some((t, fresh));
            }
            if let Some((_, ct)) = &self.tangents[i] {
                let (k, c) = (ct.k, ct.c);
                tangent.push_block(self.contact_rows(i), &k, &c);
            }
        }
        Ok(())
    }

    /// The car-body wind load and the deck modal forces at `t`, added to `f`.
    fn add_wind(&self, t: f64, f: &mut [f64]) {
        let Some(w) = &self.wind else { return };
        let (j0, j1, a) = w.weights(t, w.car.len());
        let (l0, l1) = (w.car[j0], w.car[j1]);
        let ramp = self.params.wind_ramp;
        let fade = if t >= ramp {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * t / ramp).cos()
        };
        let mix = |x0: f64, x1: f64| fade * ((1.0 - a) * x0 + a * x1);
        let load = CarBodyLoad {
            side: mix(l0.side, l1.side),
            lift: mix(l0.lift, l1.lift),
            roll: mix(l0.roll, l1.roll),
            pitch: mix(l0.pitch, l1.pitch),
            yaw: mix(l0.yaw, l1.yaw),
        };
        self.vehicle.add_carbody_load(load, f);
        if !w.deck.is_empty() {
            let p = self.bridge.n_modes();
            for j in 0..p {
                f[self.nv + j] += mix(w.deck[j0 * p + j], w.deck[j1 * p + j]);
            }
        }
    }

    /// The integration step, used to time the refresh of the contact tangent.
    pub fn set_step(&mut self, dt: f64) {
        self.dt_hint = dt;
    }
}

impl Model for CoupledSystem<'_> {
    fn n_dof(&self) -> usize {
        self.linear.n()
    }

    fn linear(&self) -> &LinearSystem {
        &self.linear
    }

    fn force(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        tangent: Option<&mut Tangent>,
    ) -> Result<()> {
        // The static step sees the steady-rolling spins, not zero velocity.
        let held = std::mem::take(&mut self.static_velocity);
        let v = if self.static_mode && held.len() == v.len() {
            &held[..]
        } else {
            v
        };
        let result = self.force_at(t, q, v, f, tangent);
        self.static_velocity = held;
        result
    }
}

impl CoupledSystem<'_> {
    fn force_at(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        mut tangent: Option<&mut Tangent>,
    ) -> Result<()> {
        f.fill(0.0);
        for (fi, g) in f.iter_mut().zip(self.vehicle.gravity_load()) {
            *fi += g;
        }
        self.vehicle
            .nonlinear_force(q, v, f, tangent.as_deref_mut());
        self.add_wind(t, f);
        for i in 0..WHEELSETS {
            self.add_contact(i, t, q, v, f, tangent.as_deref_mut())?;
        }
        if self.static_mode {
            self.add_static_holds(q, f, tangent);
        }
        Ok(())
    }
}

impl CoupledSystem<'_> {
    /// Initial velocities of steady rolling at the static state `q`: each wheelset spins at
    /// the rate at which its longitudinal creep forces have no moment about the axle (its
    /// rolling radius at the static contact differs from r0 by the approach and the profile).
    fn steady_rolling(&mut self, q: &[f64]) -> Result<Vec<f64>> {
        let mut v = vec![0.0; q.len()];
        for i in 0..WHEELSETS {
            let pitch = self.wheelsets[i].pitch;
            let moment = |this: &mut Self, v: &[f64]| -> Result<f64> {
                Ok(this.wheelset_contact(i, 0.0, q, v)?.moment[1])
            };
            // The moment is linear in the spin at small creepage: two secant steps suffice.
            for _ in 0..3 {
                let m0 = moment(self, &v)?;
                v[pitch] += 1e-4;
                let m1 = moment(self, &v)?;
                let slope = (m1 - m0) / 1e-4;
                v[pitch] -= 1e-4;
                if slope == 0.0 || !slope.is_finite() {
                    break;
                }
                v[pitch] -= m0 / slope;
            }
        }
        Ok(v)
    }

    /// The springs of the static step (see `static_mode`).
    fn add_static_holds(&self, q: &[f64], f: &mut [f64], tangent: Option<&mut Tangent>) {
        const K_HOLD: f64 = 1.0e8; // N/m or N·m/rad: stiff against the car, harmless at q = 0
        let mut held: Vec<usize> = self.wheelsets.iter().map(|d| d.pitch).collect();
        held.extend(self.vehicle.dof(Body::CarBody, Motion::Longitudinal));
        for &j in &held {
            f[j] -= K_HOLD * q[j];
        }
        if let Some(tangent) = tangent {
            for &j in &held {
                tangent.push_block(vec![SparseRow::new(vec![j], vec![1.0])], &[K_HOLD], &[0.0]);
            }
        }
    }
}

fn wheelset_dofs(vehicle: &Vehicle, i: usize) -> WheelsetDofs {
    let dof = |m| vehicle.dof(Body::Wheelset(i), m);
    // Every DOF set has y, z, roll, pitch and yaw for the wheelsets.
    let must = |m| dof(m).unwrap_or(0);
    WheelsetDofs {
        x: dof(Motion::Longitudinal),
        y: must(Motion::Lateral),
        z: must(Motion::Vertical),
        roll: must(Motion::Roll),
        pitch: must(Motion::Pitch),
        yaw: must(Motion::Yaw),
    }
}

/// Perturbs contact coordinate `col` (displacement, or rate if `rate`) by `step`; false if
/// that coordinate has no such component (the wheelset pitch has no displacement input,
/// rail roll no rate input).
fn perturb(
    ws: &mut WheelsetState,
    rails: &mut RailPair,
    col: usize,
    rate: bool,
    step: f64,
) -> bool {
    match (col, rate) {
        (0, false) => ws.y += step,
        (0, true) => ws.vy += step,
        (1, false) => ws.z += step,
        (1, true) => ws.vz += step,
        (2, false) => ws.roll += step,
        (2, true) => ws.roll_rate += step,
        (3, false) => ws.yaw += step,
        (3, true) => ws.yaw_rate += step,
        (4, true) => ws.spin_perturbation += step,
        (5, false) => rails.left.y += step,
        (5, true) => rails.left.vy += step,
        (6, false) => rails.left.z += step,
        (6, true) => rails.left.vz += step,
        (7, false) => rails.left.roll += step,
        (8, false) => rails.right.y += step,
        (8, true) => rails.right.vy += step,
        (9, false) => rails.right.z += step,
        (9, true) => rails.right.vz += step,
        (10, false) => rails.right.roll += step,
        _ => return false,
    }
    true
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

// ---------------------------------------------------------------------------------------
// Channels and the run
// ---------------------------------------------------------------------------------------

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    Completed,
    /// A wheel lifted more than the limit at `time` (s).
    Derailed {
        time: f64,
        wheel: usize,
        lift: f64,
    },
    /// The solver or the contact failed; what was recorded before is kept.
    Failed(Error),
}

/// The recorded time histories: `names[k]` with `values[k]`, all sampled at `time`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Channels {
    pub names: Vec<String>,
    pub units: Vec<&'static str>,
    pub time: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

impl Channels {
    fn layout() -> Self {
        let mut c = Channels::default();
        let mut add = |name: String, unit: &'static str| {
            c.names.push(name);
            c.units.push(unit);
            c.values.push(Vec::new());
        };
        for axis in ["lateral", "vertical"] {
            add(format!("carbody_{axis}_acc"), "m/s2");
            for b in 0..2 {
                add(format!("floor_{axis}_acc_bogie{b}"), "m/s2");
            }
        }
        for w in 0..WHEELSETS {
            for side in ["left", "right"] {
                add(format!("P_w{w}_{side}"), "N");
                add(format!("Q_w{w}_{side}"), "N");
                add(format!("lift_w{w}_{side}"), "m");
            }
            add(format!("wheelset_lateral_force_w{w}"), "N");
            add(format!("wheelset_lateral_disp_w{w}"), "m");
        }
        for quantity in ["disp", "acc"] {
            for axis in ["vertical", "lateral"] {
                let unit = if quantity == "disp" { "m" } else { "m/s2" };
                add(format!("midspan_{axis}_{quantity}"), unit);
            }
        }
        c
    }

    /// The values of channel `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|k| &self.values[k][..])
    }
}

/// Settings of [`simulate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    pub integrator: Options,
    pub statics: StaticOptions,
    /// Integration steps.
    pub n_steps: usize,
    /// Record every `record_every` steps.
    pub record_every: usize,
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    pub status: Status,
    pub channels: Channels,
    /// Max |acceleration| over the DOFs at the static equilibrium, m/s² (or rad/s²).
    pub residual_acceleration: f64,
    pub static_iterations: usize,
    pub steps: usize,
    pub newton_iterations: usize,
}

/// Static equilibrium under gravity and the loads at t = 0, then `n_steps` steps of the
/// integrator, recording the channels. A derailment or a failure stops the run and keeps
/// the channels recorded so far; only errors before the first step are returned as `Err`.
pub fn simulate(system: &mut CoupledSystem<'_>, options: &RunOptions) -> Result<RunResult> {
    system.set_step(options.integrator.dt);
    let n = system.n_dof();
    let mut q0 = vec![0.0; n];
    let axle_load = system.vehicle.total_mass() * GRAVITY / 4.0;
    let z0 = system.contact.static_approach(axle_load)?;
    for d in system.wheelsets {
        q0[d.z] = z0;
    }
    // Equilibrium and steady rolling depend on each other through the creep forces:
    // alternate them (the second pass changes the state by round-off).
    let mut statics = None;
    let mut v0 = vec![0.0; n];
    for _ in 0..3 {
        system.static_mode = true;
        system.static_velocity = v0.clone();
        let solved = static_equilibrium(system, &q0, 0.0, &options.statics);
        system.static_mode = false;
        system.static_velocity.clear();
        let solved = solved?;
        v0 = system.steady_rolling(&solved.q)?;
        q0.clone_from(&solved.q);
        statics = Some(solved);
    }
    let Some(statics) = statics else {
        unreachable!("the loop above runs three times")
    };
    let residual_acceleration = residual_acceleration(system, &statics.q, &v0)?;
    let mut channels = Channels::layout();
    let record_every = options.record_every.max(1);
    let mut status = Status::Completed;
    let limit = system.params.derailment_lift;
    let outcome = integrate(
        system,
        &statics.q,
        &v0,
        0.0,
        options.n_steps,
        &options.integrator,
        |model, state| {
            if state.step % record_every != 0 {
                return ControlFlow::Continue(());
            }
            match model.record(state, &mut channels) {
                Ok(Some((wheel, lift))) if lift > limit => {
                    status = Status::Derailed {
                        time: state.t,
                        wheel,
                        lift,
                    };
                    ControlFlow::Break(())
                }
                Ok(_) => ControlFlow::Continue(()),
                Err(error) => {
                    status = Status::Failed(error);
                    ControlFlow::Break(())
                }
            }
        },
    );
    let (steps, newton_iterations) = match outcome {
        Ok(summary) => (summary.steps, summary.total_iterations),
        Err(error) => {
            status = Status::Failed(error);
            (channels.time.len() * record_every, 0)
        }
    };
    Ok(RunResult {
        status,
        channels,
        residual_acceleration,
        static_iterations: statics.iterations,
        steps,
        newton_iterations,
    })
}

/// `max |M⁻¹ (f − K q)|` at rest: how far the static state is from equilibrium.
fn residual_acceleration(system: &mut CoupledSystem<'_>, q: &[f64], v: &[f64]) -> Result<f64> {
    let n = system.n_dof();
    let (mut f, mut kq, mut cv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    system.force(0.0, q, v, &mut f, None)?;
    system.linear.apply(Matrix::Stiffness, q, &mut kq);
    system.linear.apply(Matrix::Damping, v, &mut cv);
    for (k, c) in kq.iter_mut().zip(&cv) {
        *k += c;
    }
    let mass = system.linear.to_dense(Matrix::Mass);
    // M is diagonal for both blocks of this system (principal axes, modal mass 1).
    let worst = (0..n)
        .map(|i| ((f[i] - kq[i]) / mass[i * n + i]).abs())
        .fold(0.0, f64::max);
    Ok(worst)
}

impl CoupledSystem<'_> {
    /// Appends one sample of every channel; returns the largest wheel lift (wheel index,
    /// lift in m) for the derailment check.
    fn record(
        &self,
        state: &StepState<'_>,
        channels: &mut Channels,
    ) -> Result<Option<(usize, f64)>> {
        let (t, q, v, a) = (state.t, state.q, state.v, state.a);
        let mut row: Vec<f64> = Vec::with_capacity(channels.names.len());
        let h_cg = self.vehicle.params.carbody.cg_height;
        let h_floor = self.params.floor_height;
        let cg = self.vehicle.carbody_acceleration([0.0, 0.0, h_cg], a);
        let floors = [0, 1].map(|b| {
            self.vehicle
                .carbody_acceleration([self.vehicle.bogie_offset(b), 0.0, h_floor], a)
        });
        for axis in [1, 2] {
            row.push(cg[axis]);
            row.extend(floors.iter().map(|acc| acc[axis]));
        }
        let mut worst: Option<(usize, f64)> = None;
        let mut rows = [RailRows::default(), RailRows::default()];
        for i in 0..WHEELSETS {
            let ws = self.wheelset_state(i, q, v);
            let rails = self.rail_pair(i, t, q, v, &mut rows);
            let w = self.contact.evaluate(&ws, &rails)?;
            let b0 = self.vehicle.params.wheelset.contact_semi_span;
            for (k, (wheel, rail, side)) in
                [(&w.left, rails.left, 1.0), (&w.right, rails.right, -1.0)]
                    .into_iter()
                    .enumerate()
            {
                let lift = ws.z + side * b0 * ws.roll - rail.z;
                row.extend([wheel.vertical, wheel.lateral, lift]);
                if worst.is_none_or(|(_, l)| lift > l) {
                    worst = Some((2 * i + k, lift));
                }
            }
            row.push(w.force[1]);
            row.push(ws.y);
        }
        let axis = &self.midspan;
        let o = self.nv + axis.offset;
        for x in [q, a] {
            row.push(dot(&axis.vertical, &x[o..]));
            row.push(dot(&axis.lateral, &x[o..]));
        }
        all_finite("channels", &row)?;
        channels.time.push(t);
        for (values, x) in channels.values.iter_mut().zip(row) {
            values.push(x);
        }
        Ok(worst)
    }

    /// Rail states under wheelset `i` at time `t` (bridge motion plus irregularity), with
    /// the bridge rows of the two rails left in `rows` (empty off the bridge).
    fn rail_pair(
        &self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        rows: &mut [RailRows; 2],
    ) -> RailPair {
        let x = self.wheelset_position(i, t);
        let (qb, vb) = (&q[self.nv..], &v[self.nv..]);
        let mut pair = RailPair::default();
        for (k, (rail, left)) in [(Rail::Left, true), (Rail::Right, false)]
            .into_iter()
            .enumerate()
        {
            let mut state = RailState::default();
            if self.bridge.rail_rows(x, rail, &mut rows[k]) {
                let (r, o) = (&rows[k], rows[k].offset);
                state.y = dot(&r.lateral, &qb[o..]);
                state.z = dot(&r.vertical, &qb[o..]);
                state.roll = dot(&r.roll, &qb[o..]);
                state.vy = dot(&r.lateral, &vb[o..]);
                state.vz = dot(&r.vertical, &vb[o..]);
            }
            if let Some(r) = self.irregularity_at(x, left) {
                state.y += r.lateral;
                state.z += r.vertical;
                state.vy += self.params.speed * r.d_lateral;
                state.vz += self.params.speed * r.d_vertical;
            }
            if left {
                pair.left = state;
            } else {
                pair.right = state;
            }
        }
        pair
    }
}
