//! Bindings of `railcore::bridge` and the moving-load runs of `railcore::solver`: the mode
//! table and shapes of a bridge, and the responses to moving forces and a moving sprung
//! mass. Bridge parameters arrive as one dict (keys as in `railwind.bridge.Bridge`), every
//! key optional with railcore's default.

use std::ops::ControlFlow;

use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use railcore::bridge::{
    AxisRows, Bridge, BridgeParams, Contact, Damping, MovingForces, PierSprings, SprungMass,
    moving::Unsprung,
};
use railcore::solver::{Model, Options, Params, StaticOptions, integrate, static_equilibrium};

use crate::{dict_value, to_py};

/// railcore's errors for Python: the solver failure becomes `railwind.SolverError` with
/// `time`, `iterations` and `residual` attributes; everything else a `ValueError`.
pub(crate) fn to_py_solver(error: railcore::Error) -> PyErr {
    if let railcore::Error::Solver {
        time,
        iterations,
        residual,
        ..
    } = error
    {
        let message = error.to_string();
        return Python::attach(|py| {
            let made = (|| -> PyResult<PyErr> {
                let class = py.import("railwind.errors")?.getattr("SolverError")?;
                let exc = class.call1((message.clone(),))?;
                exc.setattr("time", time)?;
                exc.setattr("iterations", iterations)?;
                exc.setattr("residual", residual)?;
                Ok(PyErr::from_value(exc))
            })();
            made.unwrap_or_else(|e| e)
        });
    }
    to_py(error)
}

fn get<'py, T: FromPyObjectOwned<'py>>(
    d: &Bound<'py, PyDict>,
    key: &str,
    default: T,
) -> PyResult<T> {
    dict_value(d, "bridge parameter", key, default)
}

/// `BridgeParams` from the dict of `railwind.bridge.Bridge` (missing keys: defaults).
pub(crate) fn params(d: &Bound<'_, PyDict>) -> PyResult<BridgeParams> {
    let mut p = BridgeParams::default();
    p.spans = get(d, "spans", p.spans)?;
    p.span_length = get(d, "span_length", p.span_length)?;
    p.elements_per_span = get(d, "elements_per_span", p.elements_per_span)?;
    p.cutoff_hz = get(d, "cutoff_hz", p.cutoff_hz)?;
    let g = &mut p.girder;
    g.e = get(d, "E", g.e)?;
    g.g = get(d, "G", g.g)?;
    g.i_vertical = get(d, "I_vertical", g.i_vertical)?;
    g.i_lateral = get(d, "I_lateral", g.i_lateral)?;
    g.j_torsion = get(d, "J_torsion", g.j_torsion)?;
    g.mass_per_length = get(d, "mass_per_length", g.mass_per_length)?;
    g.polar_mass_per_length = get(d, "polar_mass_per_length", g.polar_mass_per_length)?;
    let ratio = get(d, "damping_ratio", 0.02)?;
    p.damping = match get::<Option<(f64, f64)>>(d, "rayleigh_frequencies", None)? {
        Some((f1, f2)) => Damping::Rayleigh { ratio, f1, f2 },
        None => Damping::Modal { ratio },
    };
    if let Some((vertical, lateral)) = get::<Option<(f64, f64)>>(d, "pier_stiffness", None)? {
        p.piers = Some(PierSprings { vertical, lateral });
    }
    let t = &mut p.track;
    t.offset = get(d, "track_offset", t.offset)?;
    t.rail_half_spacing = get(d, "rail_half_spacing", t.rail_half_spacing)?;
    t.rail_height = get(d, "rail_height", t.rail_height)?;
    Ok(p)
}

/// The mode table and shapes of a bridge: a dict with `frequency_hz`, `kind`, `half_waves`,
/// `span`, `damping_ratio` (one entry per modal coordinate), `x` (node positions of one
/// span, m) and `shapes` (nodes × 3 × p: lateral, vertical, twist of each span mode).
#[pyfunction]
pub fn bridge_modes<'py>(
    py: Python<'py>,
    bridge: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params(bridge)?;
    let b = py.detach(|| Bridge::new(p)).map_err(to_py)?;
    let table = b.mode_table();
    let out = PyDict::new(py);
    let col = |f: &dyn Fn(&railcore::bridge::ModeInfo) -> f64| -> Vec<f64> {
        table.iter().map(f).collect()
    };
    out.set_item("frequency_hz", col(&|m| m.frequency_hz).into_pyarray(py))?;
    out.set_item("damping_ratio", col(&|m| m.damping_ratio).into_pyarray(py))?;
    out.set_item(
        "kind",
        table.iter().map(|m| m.kind.name()).collect::<Vec<_>>(),
    )?;
    out.set_item(
        "half_waves",
        table.iter().map(|m| m.half_waves).collect::<Vec<_>>(),
    )?;
    out.set_item("span", table.iter().map(|m| m.span).collect::<Vec<_>>())?;
    let (x, shapes) = b.span_shapes();
    let nodes = x.len();
    out.set_item("x", x.into_pyarray(py))?;
    let shapes = shapes
        .into_pyarray(py)
        .reshape([nodes, 3, b.modes_per_span()])?;
    out.set_item("shapes", shapes)?;
    out.set_item("deck_nodes", b.deck_nodes().into_pyarray(py))?;
    Ok(out)
}

/// Integrator options from Python's values.
fn options(
    dt: f64,
    rho_inf: f64,
    rel_tol: f64,
    max_iterations: usize,
) -> railcore::Result<Options> {
    Ok(Options {
        params: Params::chung_hulbert(rho_inf)?,
        rel_tol,
        max_iterations,
        ..Options::new(dt)
    })
}

/// Channels recorded at the mid-span of one span.
struct Recorder {
    rows: AxisRows,
    time: Vec<f64>,
    w: Vec<f64>,
    a: Vec<f64>,
    v: Vec<f64>,
    extra: Vec<f64>,
}

impl Recorder {
    fn new(b: &Bridge, span: usize) -> railcore::Result<Self> {
        let mut rows = AxisRows::default();
        b.midspan_rows(span, &mut rows)?;
        Ok(Self {
            rows,
            time: Vec::new(),
            w: Vec::new(),
            a: Vec::new(),
            v: Vec::new(),
            extra: Vec::new(),
        })
    }

    fn push(&mut self, t: f64, q: &[f64], a: &[f64]) {
        let dot = |r: &[f64], x: &[f64]| -> f64 {
            r.iter()
                .enumerate()
                .map(|(j, r)| r * x[self.rows.offset + j])
                .sum()
        };
        self.time.push(t);
        self.w.push(dot(&self.rows.vertical, q));
        self.a.push(dot(&self.rows.vertical, a));
        self.v.push(dot(&self.rows.lateral, q));
    }

    fn into_dict<'py>(self, py: Python<'py>, extra: Option<&str>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("time", self.time.into_pyarray(py))?;
        out.set_item("midspan_vertical_disp", self.w.into_pyarray(py))?;
        out.set_item("midspan_vertical_acc", self.a.into_pyarray(py))?;
        out.set_item("midspan_lateral_disp", self.v.into_pyarray(py))?;
        if let Some(name) = extra {
            out.set_item(name, self.extra.into_pyarray(py))?;
        }
        Ok(out)
    }
}

fn check_span(b: &Bridge, span: Option<usize>) -> usize {
    span.unwrap_or(b.params().spans / 2)
}

/// Response to axle loads `loads` (N, downward) at `offsets` (m behind the first axle)
/// moving at `speed` (m/s) from `x0` (m): dict of `time` (s) and mid-span channels of
/// `span` (default the middle one): `midspan_vertical_disp` (m, up), `_acc` (m/s²),
/// `midspan_lateral_disp` (m).
#[pyfunction]
#[pyo3(signature = (bridge, offsets, loads, speed, dt, n_steps, x0=0.0, span=None, rho_inf=0.8, rel_tol=1e-9, max_iterations=20))]
#[allow(clippy::too_many_arguments)]
pub fn moving_load_response<'py>(
    py: Python<'py>,
    bridge: &Bound<'py, PyDict>,
    offsets: PyReadonlyArray1<'py, f64>,
    loads: PyReadonlyArray1<'py, f64>,
    speed: f64,
    dt: f64,
    n_steps: usize,
    x0: f64,
    span: Option<usize>,
    rho_inf: f64,
    rel_tol: f64,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params(bridge)?;
    let (offsets, loads) = (offsets.as_slice()?, loads.as_slice()?);
    let rec = py
        .detach(|| -> railcore::Result<Recorder> {
            let b = Bridge::new(p)?;
            let opt = options(dt, rho_inf, rel_tol, max_iterations)?;
            let mut model = MovingForces::new(&b, offsets, loads, speed, x0)?;
            let mut rec = Recorder::new(&b, check_span(&b, span))?;
            let n = model.n_dof();
            integrate(
                &mut model,
                &vec![0.0; n],
                &vec![0.0; n],
                0.0,
                n_steps,
                &opt,
                |_, s| {
                    rec.push(s.t, s.q, s.a);
                    ControlFlow::Continue(())
                },
            )?;
            Ok(rec)
        })
        .map_err(to_py_solver)?;
    rec.into_dict(py, None)
}

/// Response to a sprung mass `mass` (kg) on `stiffness` (N/m) and `damping` (N·s/m),
/// optionally over an unsprung mass on a linear contact spring, moving at `speed` from
/// `x0`; starts from the static equilibrium. Channels as `moving_load_response`, plus
/// `vehicle_disp` (m, of the sprung mass, from the unloaded spring) and
/// `vehicle_acc` (m/s²).
#[pyfunction]
#[pyo3(signature = (bridge, mass, stiffness, speed, dt, n_steps, damping=0.0, unsprung_mass=None, contact_stiffness=None, x0=0.0, span=None, rho_inf=0.8, rel_tol=1e-9, max_iterations=20))]
#[allow(clippy::too_many_arguments)]
pub fn sprung_mass_response<'py>(
    py: Python<'py>,
    bridge: &Bound<'py, PyDict>,
    mass: f64,
    stiffness: f64,
    speed: f64,
    dt: f64,
    n_steps: usize,
    damping: f64,
    unsprung_mass: Option<f64>,
    contact_stiffness: Option<f64>,
    x0: f64,
    span: Option<usize>,
    rho_inf: f64,
    rel_tol: f64,
    max_iterations: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params(bridge)?;
    let unsprung = unsprung_mass.map(|m| Unsprung {
        mass: m,
        contact: Contact::Linear {
            stiffness: contact_stiffness.unwrap_or(f64::NAN),
        },
    });
    let (rec, acc) = py
        .detach(|| -> railcore::Result<(Recorder, Vec<f64>)> {
            let b = Bridge::new(p)?;
            let opt = options(dt, rho_inf, rel_tol, max_iterations)?;
            let mut model = SprungMass::new(&b, mass, stiffness, damping, unsprung, speed, x0)?;
            let mut rec = Recorder::new(&b, check_span(&b, span))?;
            let n = model.n_dof();
            let zv = model.vehicle_dof();
            let q0 =
                static_equilibrium(&mut model, &vec![0.0; n], 0.0, &StaticOptions::default())?.q;
            let mut acc = Vec::new();
            integrate(
                &mut model,
                &q0,
                &vec![0.0; n],
                0.0,
                n_steps,
                &opt,
                |_, s| {
                    rec.push(s.t, s.q, s.a);
                    rec.extra.push(s.q[zv]);
                    acc.push(s.a[zv]);
                    ControlFlow::Continue(())
                },
            )?;
            Ok((rec, acc))
        })
        .map_err(to_py_solver)?;
    let out = rec.into_dict(py, Some("vehicle_disp"))?;
    out.set_item("vehicle_acc", acc.into_pyarray(py))?;
    Ok(out)
}

/// The modal forces of nodal wind loads per unit length (N/m, N/m, N·m/m at the deck
/// nodes; see `bridge_modes()["deck_nodes"]`).
#[pyfunction]
pub fn bridge_wind_modal_forces<'py>(
    py: Python<'py>,
    bridge: &Bound<'py, PyDict>,
    drag: PyReadonlyArray1<'py, f64>,
    lift: PyReadonlyArray1<'py, f64>,
    moment: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = params(bridge)?;
    let (drag, lift, moment) = (drag.as_slice()?, lift.as_slice()?, moment.as_slice()?);
    let out = py
        .detach(|| -> railcore::Result<Vec<f64>> {
            let b = Bridge::new(p)?;
            let mut out = vec![0.0; b.n_modes()];
            b.wind_modal_forces(drag, lift, moment, &mut out)?;
            Ok(out)
        })
        .map_err(to_py)?;
    Ok(out.into_pyarray(py))
}
