//! The coupled system the solver advances ([`CoupledSystem`]): the linear matrices of a
//! train of identical cars (one car by default; neighbours joined at the car-body ends by
//! lateral and vertical coupler spring–dampers) and the bridge's modal block, plus the
//! nonlinear forces — suspension nonlinearities, wheel–rail contact of every wheelset
//! against rails that follow the deck and the irregularities (rigidly, or through the
//! optional rail-pad layer of [`super::rail_pads`], whose rail masses then carry the
//! contact), and the held wind loads. The contact tangent is a forward difference in
//! each wheelset's 11 contact coordinates, computed only when the solver asks for a fresh
//! Newton matrix (it reuses its factorization for several steps).

use crate::bridge::{Bridge, Rail, RailRows};
use crate::contact::{RailPair, RailState, WheelsetContact, WheelsetForces, WheelsetState};
use crate::error::{Error, Result, all_finite, positive};
use crate::solver::model::{Block, LinearSystem, Model, SparseRow, Tangent};
use crate::track::{Irregularity, RailIrregularity};
use crate::vehicle::elements::{Anchor, add_outer};
use crate::vehicle::{Body, CarBodyLoad, Motion, Vehicle};

use super::rail_pads::PadLayer;
use super::{SystemParams, WHEELSETS, WindLoads};

/// Contact coordinates per wheelset: wheelset y, z, roll, yaw, pitch; left rail y, z, roll;
/// right rail y, z, roll.
const R: usize = 11;

/// One wheelset's DOF indices (y, z, roll, pitch, yaw; x if the set has it).
#[derive(Debug, Clone, Copy)]
pub(super) struct WheelsetDofs {
    pub(super) x: Option<usize>,
    pub(super) y: usize,
    pub(super) z: usize,
    pub(super) roll: usize,
    pub(super) pitch: usize,
    pub(super) yaw: usize,
}

/// The contact tangent of one wheelset in its contact coordinates.
#[derive(Debug, Clone)]
struct ContactTangent {
    k: [f64; R * R],
    c: [f64; R * R],
}

/// The coupled system, ready for the solver.
pub struct CoupledSystem<'a> {
    pub(super) vehicle: &'a Vehicle,
    pub(super) bridge: &'a Bridge,
    pub(super) contact: &'a WheelsetContact,
    irregularity: Option<&'a Irregularity>,
    wind: Option<WindLoads>,
    pub(super) params: SystemParams,
    pub(super) linear: LinearSystem,
    /// DOFs of one car; car `k` owns `k·nv..(k+1)·nv`.
    pub(super) nv: usize,
    /// DOFs of the whole train: the bridge's modal coordinates start here.
    pub(super) nt: usize,
    /// Every wheelset of the train, car by car (global DOF indices).
    pub(super) wheelsets: Vec<WheelsetDofs>,
    rows: [RailRows; 2],
    /// The rail-pad layer, if on (its rail masses follow the bridge's coordinates).
    pads: Option<PadLayer>,
    /// In the static step, springs on the DOFs that nothing holds at rest (wheelset spin,
    /// car-body x): exact, since no force depends on them there (their solution is 0).
    pub(super) static_mode: bool,
    /// The steady-rolling velocities the static step holds (wheelset spins), if known.
    pub(super) static_velocity: Vec<f64>,
    /// Rows of the reported span's mid-span displacement (fixed: computed once).
    pub(super) midspan: RailRows,
    /// Scratch for one car's tangent blocks.
    car_tangent: Tangent,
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
        check_train(&params)?;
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
            w.check(bridge.n_modes(), params.cars)?;
        }
        let nv = vehicle.n_dofs();
        let nt = params.cars * nv;
        let train = train_block(vehicle, &params)?;
        let mut blocks = vec![train, bridge.modal_block()];
        let wheelsets: Vec<_> = (0..params.cars * WHEELSETS)
            .map(|i| wheelset_dofs(vehicle, i % WHEELSETS, (i / WHEELSETS) * nv))
            .collect();
        let pads = match params.rail_pads {
            Some(p) => {
                let layer = PadLayer::new(p, nt + bridge.n_modes())?;
                blocks.push(layer.block(wheelsets.len())?);
                Some(layer)
            }
            None => None,
        };
        let linear = LinearSystem::from_blocks(blocks)?;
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
            nt,
            wheelsets,
            rows: Default::default(),
            pads,
            static_mode: false,
            static_velocity: Vec::new(),
            midspan,
            car_tangent: Tangent::new(),
        })
    }

    /// Number of DOFs of the train (the bridge's modal coordinates follow them).
    pub fn vehicle_dofs(&self) -> usize {
        self.nt
    }

    /// Number of DOFs of one car (car `k` owns `k·n..(k+1)·n`).
    pub fn car_dofs(&self) -> usize {
        self.nv
    }

    /// The first rail-mass DOF, if the rail-pad layer is on (wheelset `i` of the train
    /// owns `first + 4i ..first + 4i + 4`: left rail y, z, right rail y, z).
    pub fn rail_mass_dofs(&self) -> Option<usize> {
        self.pads.as_ref().map(|p| p.dofs(0)[0])
    }

    /// Number of cars of the train.
    pub fn cars(&self) -> usize {
        self.params.cars
    }

    /// Position along the line of the train's wheelset `i` (car `i / 4`, counted from the
    /// front) at time `t`, m.
    pub fn wheelset_position(&self, i: usize, t: f64) -> f64 {
        let car = (i / WHEELSETS) as f64;
        self.params.x_start + self.params.speed * t - car * self.params.car_spacing
            + self.vehicle.wheelset_offset(i % WHEELSETS)
    }

    /// The wheelset's state relative to its nominal centred position (from `q`, `v`).
    pub(super) fn wheelset_state(&self, i: usize, q: &[f64], v: &[f64]) -> WheelsetState {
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

    /// The rails wheelset `i` meets at time `t`; fills `self.rows` with the bridge rows.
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

    /// `K_t = −∂g/∂s`, `C_t = −∂g/∂ṡ` by forward differences in the contact coordinates:
    /// the tangent only steers Newton, so first-order accuracy is enough, at half the cost
    /// of central differences.
    fn contact_tangent(&self, ws: &WheelsetState, rails: &RailPair) -> Result<ContactTangent> {
        let mut out = ContactTangent {
            k: [0.0; R * R],
            c: [0.0; R * R],
        };
        const DX: f64 = 1e-7; // m or rad: well inside the smooth range of the tables
        const DV: f64 = 1e-5; // m/s or rad/s
        let g0 = self.contact_coordinates_force(ws, rails)?;
        for col in 0..R {
            for (rate, step) in [(false, DX), (true, DV)] {
                let (mut wp, mut rp) = (*ws, *rails);
                if !perturb(&mut wp, &mut rp, col, rate, step) {
                    continue;
                }
                let gp = self.contact_coordinates_force(&wp, &rp)?;
                let target = if rate { &mut out.c } else { &mut out.k };
                for row in 0..R {
                    target[row * R + col] = -(gp[row] - g0[row]) / step;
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
            let index = (0..values.len()).map(|j| self.nt + offset + j).collect();
            SparseRow::new(index, values.to_vec())
        };
        let mut rows = vec![
            unit(d.y),
            unit(d.z),
            unit(d.roll),
            unit(d.yaw),
            unit(d.pitch),
        ];
        let on_masses = self.pads.as_ref().map(|p| p.contact_rows(i));
        for (k, rail) in self.rows.iter().enumerate() {
            match &on_masses {
                Some(masses) => rows.extend_from_slice(&masses[2 * k..2 * k + 2]),
                None => {
                    rows.push(bridge_row(&rail.lateral, rail.offset));
                    rows.push(bridge_row(&rail.vertical, rail.offset));
                }
            }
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
        let mut rows = std::mem::take(&mut self.rows);
        let base = self.track_pair(i, t, q, v, &mut rows);
        self.rows = rows;
        let rails = match &self.pads {
            Some(p) => p.rails(i, &base, q, v),
            None => base,
        };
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
        let on_rail = [w.left.on_rail, w.right.on_rail];
        match &self.pads {
            Some(p) => {
                p.add_wheel_forces(i, on_rail, f);
                p.add_pad_forces(i, &base, &self.rows, self.nt, q, v, f);
            }
            None => self.add_rail_forces(on_rail, f),
        }
        if let Some(tangent) = tangent {
            let ct = self.contact_tangent(&ws, &rails)?;
            tangent.push_block(self.contact_rows(i), &ct.k, &ct.c);
            if let Some(p) = &self.pads {
                p.push_tangent(i, &self.rows, self.nt, tangent);
            }
        }
        Ok(())
    }

    /// Adds the wheels' forces on rigid rails to the deck (through `self.rows`).
    fn add_rail_forces(&self, on_rail: [[f64; 3]; 2], f: &mut [f64]) {
        for (rows, on_rail) in self.rows.iter().zip(on_rail) {
            for (j, (&ly, &lz)) in rows.lateral.iter().zip(&rows.vertical).enumerate() {
                f[self.nt + rows.offset + j] += ly * on_rail[1] + lz * on_rail[2];
            }
        }
    }

    /// The car-body wind loads and the deck modal forces at `t`, added to `f`.
    fn add_wind(&self, t: f64, f: &mut [f64]) {
        let Some(w) = &self.wind else { return };
        let (j0, j1, a) = w.weights(t);
        let ramp = self.params.wind_ramp;
        let fade = if t >= ramp {
            1.0
        } else if t <= 0.0 {
            0.0
        } else {
            0.5 - 0.5 * (std::f64::consts::PI * t / ramp).cos()
        };
        let mix = |x0: f64, x1: f64| fade * ((1.0 - a) * x0 + a * x1);
        for (car, series) in w.car.iter().enumerate() {
            let (l0, l1) = (series[j0], series[j1]);
            let load = CarBodyLoad {
                side: mix(l0.side, l1.side),
                lift: mix(l0.lift, l1.lift),
                roll: mix(l0.roll, l1.roll),
                pitch: mix(l0.pitch, l1.pitch),
                yaw: mix(l0.yaw, l1.yaw),
            };
            self.vehicle.add_carbody_load(load, self.car_mut(car, f));
        }
        if !w.deck.is_empty() {
            let p = self.bridge.n_modes();
            for j in 0..p {
                f[self.nt + j] += mix(w.deck[j0 * p + j], w.deck[j1 * p + j]);
            }
        }
    }

    /// Car `car`'s part of a train vector.
    pub(super) fn car_of<'v>(&self, car: usize, x: &'v [f64]) -> &'v [f64] {
        &x[car * self.nv..(car + 1) * self.nv]
    }

    fn car_mut<'v>(&self, car: usize, x: &'v mut [f64]) -> &'v mut [f64] {
        &mut x[car * self.nv..(car + 1) * self.nv]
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
        for car in 0..self.params.cars {
            let fc = self.car_mut(car, f);
            for (fi, g) in fc.iter_mut().zip(self.vehicle.gravity_load()) {
                *fi += g;
            }
            let (qc, vc) = (self.car_of(car, q), self.car_of(car, v));
            match tangent.as_deref_mut() {
                None => self.vehicle.nonlinear_force(qc, vc, fc, None),
                Some(tangent) => {
                    // The car's elements push rows over its own DOFs: shift them.
                    let mut own = std::mem::take(&mut self.car_tangent);
                    own.clear();
                    self.vehicle.nonlinear_force(qc, vc, fc, Some(&mut own));
                    tangent.append_shifted(&own, car * self.nv);
                    self.car_tangent = own;
                }
            }
        }
        self.add_wind(t, f);
        for i in 0..self.wheelsets.len() {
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
    pub(super) fn steady_rolling(&mut self, q: &[f64]) -> Result<Vec<f64>> {
        let mut v = vec![0.0; q.len()];
        for i in 0..self.wheelsets.len() {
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
        if let Some(x) = self.vehicle.dof(Body::CarBody, Motion::Longitudinal) {
            held.extend((0..self.params.cars).map(|car| car * self.nv + x));
        }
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

/// Wheelset `i` of the car whose DOFs start at `offset`.
fn wheelset_dofs(vehicle: &Vehicle, i: usize, offset: usize) -> WheelsetDofs {
    let dof = |m| vehicle.dof(Body::Wheelset(i), m).map(|j| j + offset);
    // Every DOF set has y, z, roll, pitch and yaw for the wheelsets.
    let must = |m| dof(m).unwrap_or(offset);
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

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl CoupledSystem<'_> {
    /// The rail states wheelset `i` meets at time `t`: the track under it (see
    /// [`Self::track_pair`]), or with the rail-pad layer its rail masses; the bridge rows of
    /// the two rails are left in `rows` (empty off the bridge).
    pub(super) fn rail_pair(
        &self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        rows: &mut [RailRows; 2],
    ) -> RailPair {
        let base = self.track_pair(i, t, q, v, rows);
        match &self.pads {
            Some(p) => p.rails(i, &base, q, v),
            None => base,
        }
    }

    /// The track under wheelset `i` at time `t`: bridge motion plus irregularity (the rails
    /// themselves without the rail-pad layer, the pads' base with it), with the bridge rows
    /// of the two rails left in `rows` (empty off the bridge).
    fn track_pair(
        &self,
        i: usize,
        t: f64,
        q: &[f64],
        v: &[f64],
        rows: &mut [RailRows; 2],
    ) -> RailPair {
        let x = self.wheelset_position(i, t);
        let (qb, vb) = (&q[self.nt..], &v[self.nt..]);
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

/// Checks the train settings: at least one car, cars spaced apart, couplers not negative.
fn check_train(params: &SystemParams) -> Result<()> {
    if params.cars == 0 {
        return Err(Error::InvalidArgument {
            name: "cars",
            value: 0.0,
            reason: "must be >= 1",
        });
    }
    positive("car_spacing", params.car_spacing)?;
    crate::error::non_negative("coupler_stiffness", params.coupler_stiffness)?;
    crate::error::non_negative("coupler_damping", params.coupler_damping)?;
    all_finite("coupler_height", &[params.coupler_height])
}

/// The train's linear block: the cars' matrices on the diagonal, and between neighbours
/// a lateral and a vertical spring–damper joining the rear end of one car body to the
/// front end of the next (at `car_spacing / 2` from each CG, at the coupler height).
fn train_block(vehicle: &Vehicle, params: &SystemParams) -> Result<Block> {
    let (nv, cars) = (vehicle.n_dofs(), params.cars);
    let n = nv * cars;
    let mut mats = [vehicle.mass(), vehicle.damping(), vehicle.stiffness()].map(|car| {
        let mut m = vec![0.0; n * n];
        for k in 0..cars {
            for i in 0..nv {
                let row = (k * nv + i) * n + k * nv;
                m[row..row + nv].copy_from_slice(&car[i * nv..(i + 1) * nv]);
            }
        }
        m
    });
    let height = params.coupler_height - vehicle.params.carbody.cg_height;
    let half = 0.5 * params.car_spacing;
    let end =
        |sign: f64| vehicle.point_rows(Anchor::Body(Body::CarBody), [sign * half, 0.0, height]);
    let (rear, front) = (end(-1.0), end(1.0));
    for k in 0..cars.saturating_sub(1) {
        for axis in [1, 2] {
            let mut gap = SparseRow::default();
            gap.extend_shifted(&rear[axis], 1.0, k * nv);
            gap.extend_shifted(&front[axis], -1.0, (k + 1) * nv);
            add_outer(&mut mats[1], n, &gap, params.coupler_damping);
            add_outer(&mut mats[2], n, &gap, params.coupler_stiffness);
        }
    }
    let [m, c, k] = mats;
    Block::dense(n, m, c, k)
}
