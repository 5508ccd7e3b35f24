//! The nonlinear critical speed of the car on straight rigid track: from the
//! static equilibrium on the approach track the wheelsets are kicked laterally and the full
//! nonlinear system (contact with flange, saturated creep, yaw-damper blow-off, bump stops)
//! runs for a few seconds; the wheelsets' lateral oscillation either decays or is sustained.
//! Two criteria ([`Criterion`]): the decay of the wheelset envelope, which flags any
//! sustained oscillation (also a sub-millimetre limit cycle), and the running-safety limit
//! of EN 14363 on the RMS of the sum of guiding forces ΣY of a wheelset, which flags hunting
//! that loads the track.
//!
//! Owns [`KickOptions`], [`KickResponse`], [`kicked_run`] and [`nonlinear_critical_speed`].
//! Relies on [`super::run`] ([`equilibrium`], [`simulate_from`]) and the channel
//! `wheelset_lateral_disp_w*` of [`super::Channels`].

use crate::bridge::Bridge;
use crate::contact::WheelsetContact;
use crate::error::{Error, Result, positive};
use crate::solver::generalized_alpha::Options;
use crate::solver::statics::StaticOptions;
use crate::vehicle::{Body, Motion, Vehicle};

use super::run::{RunOptions, Status, equilibrium, simulate_from};
use super::{CoupledSystem, SystemParams, WHEELSETS};

/// Envelope ratio (last / first window) below which a kicked run counts as decaying.
pub const DECAYED: f64 = 0.5;

/// When a kicked run counts as stable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Criterion {
    /// The wheelsets' lateral envelope decays ([`KickResponse::decays`]).
    #[default]
    Decay,
    /// The RMS of ΣY stays below the EN 14363 limit ([`KickResponse::within_guiding_limit`]).
    GuidingForce,
}

/// How a kicked run is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickOptions {
    /// Which criterion [`nonlinear_critical_speed`] bisects on.
    pub criterion: Criterion,
    /// Lateral velocity given to every wheelset at t = 0, m/s.
    pub kick: f64,
    /// Simulated time, s (the envelopes compare its first and last `window`).
    pub duration: f64,
    /// Length of the first and last windows, s.
    pub window: f64,
    /// Integration step, s.
    pub dt: f64,
}

impl Default for KickOptions {
    /// 0.1 m/s kick, 4 s, 1 s windows, Δt = 2e-4 s (hunting lies below 10 Hz: 500 steps a
    /// period and more).
    fn default() -> Self {
        Self {
            criterion: Criterion::Decay,
            kick: 0.1,
            duration: 4.0,
            window: 1.0,
            dt: 2e-4,
        }
    }
}

/// What a kicked run did.
#[derive(Debug, Clone, PartialEq)]
pub struct KickResponse {
    /// Speed, m/s.
    pub speed: f64,
    /// Largest |y| of any wheelset over the first and the last window, m.
    pub first: f64,
    pub last: f64,
    /// Largest RMS over the wheelsets of ΣY (the wheelset lateral force) over the last
    /// window, N.
    pub guiding_rms: f64,
    /// The EN 14363 limit of that RMS, `½ (10 kN + 2 P0 / 3)` with `P0` the static axle load,
    /// N (EN 14363:2016 §7.6.3.2.3, instability; the sliding 100 m mean is taken here over
    /// the last window).
    pub guiding_limit: f64,
    /// False if the run stopped early (derailed or failed): then it counts as unstable.
    pub completed: bool,
}

impl KickResponse {
    /// True if the oscillation decays: the last window's envelope is below half the first's.
    /// A limit cycle keeps the ratio near 1 (0.99 was seen on sustained cycles of 1–3 mm);
    /// half over 3 s between window starts is a decay rate ζω ≳ 0.23 /s (ζ ≳ 0.01 at 4 Hz).
    pub fn decays(&self) -> bool {
        self.completed && self.last < DECAYED * self.first
    }

    /// True if the RMS of ΣY over the last window stays below the EN 14363 limit.
    pub fn within_guiding_limit(&self) -> bool {
        self.completed && self.guiding_rms < self.guiding_limit
    }

    /// Stable by `criterion`.
    pub fn stable(&self, criterion: Criterion) -> bool {
        match criterion {
            Criterion::Decay => self.decays(),
            Criterion::GuidingForce => self.within_guiding_limit(),
        }
    }

    /// `last / first`: below 1 decaying, about 1 or above sustained.
    pub fn ratio(&self) -> f64 {
        self.last / self.first.max(f64::MIN_POSITIVE)
    }
}

/// One kicked run at `params.speed` (`params.x_start` must keep the car on the approach
/// track for the whole run, so that the track is rigid and straight).
///
/// Errors: `InvalidArgument` for bad options or a start that reaches the bridge; those of
/// the equilibrium. A derailment or a solver failure is a result (`completed = false`).
pub fn kicked_run(
    vehicle: &Vehicle,
    bridge: &Bridge,
    contact: &WheelsetContact,
    params: SystemParams,
    options: &KickOptions,
) -> Result<KickResponse> {
    for (name, x) in [
        ("duration", options.duration),
        ("window", options.window),
        ("dt", options.dt),
    ] {
        positive(name, x)?;
    }
    let front = params.x_start + params.speed * options.duration + vehicle.wheelset_offset(0);
    if front >= 0.0 {
        return Err(Error::InvalidArgument {
            name: "x_start",
            value: params.x_start,
            reason: "the car reaches the bridge during the kicked run; start further back",
        });
    }
    let mut system = CoupledSystem::new(vehicle, bridge, contact, None, None, params)?;
    let mut start = equilibrium(&mut system, &StaticOptions::default())?;
    for i in 0..WHEELSETS {
        if let Some(j) = vehicle.dof(Body::Wheelset(i), Motion::Lateral) {
            start.v[j] += options.kick;
        }
    }
    let n_steps = (options.duration / options.dt).round() as usize;
    let run = RunOptions {
        integrator: Options::new(options.dt),
        statics: StaticOptions::default(),
        n_steps,
        record_every: 5,
    };
    let result = simulate_from(&mut system, &start, &run)?;
    let c = &result.channels;
    let envelope = |from: f64, to: f64| {
        let mut worst = 0.0f64;
        for i in 0..WHEELSETS {
            let y = c.get(&format!("wheelset_lateral_disp_w{i}")).unwrap_or(&[]);
            for (t, y) in c.time.iter().zip(y) {
                if *t >= from && *t <= to {
                    worst = worst.max(y.abs());
                }
            }
        }
        worst
    };
    let guiding_rms = (0..WHEELSETS)
        .map(|i| {
            let h = c
                .get(&format!("wheelset_lateral_force_w{i}"))
                .unwrap_or(&[]);
            let from = options.duration - options.window;
            let tail: Vec<f64> = c
                .time
                .iter()
                .zip(h)
                .filter(|(t, _)| **t >= from)
                .map(|(_, h)| *h)
                .collect();
            let n = tail.len().max(1) as f64;
            let mean = tail.iter().sum::<f64>() / n;
            (tail.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n).sqrt()
        })
        .fold(0.0, f64::max);
    let axle_load = vehicle.total_mass() * crate::vehicle::GRAVITY / WHEELSETS as f64;
    let end = c.time.last().copied().unwrap_or(0.0);
    Ok(KickResponse {
        speed: params.speed,
        first: envelope(0.0, options.window),
        last: envelope(options.duration - options.window, options.duration),
        guiding_rms,
        guiding_limit: 0.5 * (10.0e3 + 2.0 * axle_load / 3.0),
        completed: result.status == Status::Completed && end >= options.duration - 2.0 * options.dt,
    })
}

/// The nonlinear critical speed in `speeds = (from, to)` (m/s): bisection to `tol` (m/s) on
/// whether a kicked run is stable by `options.criterion`. Returns `(None, runs)` if the run
/// at `to` is still stable, and every run made, in order. `params.x_start` is moved back so
/// that each run stays on the approach track.
///
/// Errors: `InvalidArgument` if the run at `from` does not decay or the range is empty;
/// those of [`kicked_run`].
pub fn nonlinear_critical_speed(
    vehicle: &Vehicle,
    bridge: &Bridge,
    contact: &WheelsetContact,
    params: SystemParams,
    options: &KickOptions,
    speeds: (f64, f64),
    tol: f64,
) -> Result<(Option<f64>, Vec<KickResponse>)> {
    positive("tol", tol)?;
    if !(speeds.0 > 0.0 && speeds.1 > speeds.0) {
        return Err(Error::InvalidArgument {
            name: "speeds",
            value: speeds.1,
            reason: "need 0 < from < to",
        });
    }
    let mut runs = Vec::new();
    let mut run = |speed: f64| -> Result<bool> {
        let p = SystemParams {
            speed,
            x_start: -(speed * options.duration + 50.0),
            ..params
        };
        let r = kicked_run(vehicle, bridge, contact, p, options)?;
        let stable = r.stable(options.criterion);
        runs.push(r);
        Ok(stable)
    };
    if run(speeds.1)? {
        return Ok((None, runs));
    }
    if !run(speeds.0)? {
        return Err(Error::InvalidArgument {
            name: "speeds.0",
            value: speeds.0,
            reason: "a kicked run is not stable even at the lowest speed of the range",
        });
    }
    let (mut lo, mut hi) = speeds;
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if run(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((Some(0.5 * (lo + hi)), runs))
}
