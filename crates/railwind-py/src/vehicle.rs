//! Bindings of `railcore::vehicle`: the car's matrices and its named eigenmodes (the
//! parameters' names and defaults are in `params`). Parameters arrive as a flat
//! `{"section.field": value}` dict.

use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::collections::HashMap;

use railcore::params::Params;
use railcore::vehicle::{Body, DofSet, SupportKind, Vehicle, VehicleParams, modes_of};

use crate::to_py;

/// `(M, C, K, gravity load, DOF names)` of a car.
type Matrices<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Vec<String>,
);

/// `(frequencies Hz, names, shapes n × p, energy shares p × 3, DOF names)` of the modes.
type ModeTable<'py> = (
    Bound<'py, PyArray1<f64>>,
    Vec<String>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Vec<String>,
);

pub(crate) fn params(values: HashMap<String, f64>) -> PyResult<VehicleParams> {
    let mut pairs: Vec<(String, f64)> = values.into_iter().collect();
    pairs.sort_by(|a, b| a.0.cmp(&b.0));
    VehicleParams::from_pairs(&pairs).map_err(to_py)
}

pub(crate) fn dof_set(dofs: usize) -> PyResult<DofSet> {
    DofSet::from_count(dofs).map_err(to_py)
}

fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = numpy::ndarray::Array2::from_shape_vec((rows, cols), v)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py))
}

/// `M`, `C`, `K` (n × n) and the gravity load (n) of the car, with the DOF names.
#[pyfunction]
#[pyo3(signature = (values, dofs=42))]
pub fn vehicle_matrices<'py>(
    py: Python<'py>,
    values: HashMap<String, f64>,
    dofs: usize,
) -> PyResult<Matrices<'py>> {
    let p = params(values)?;
    let set = dof_set(dofs)?;
    let v = py.detach(|| Vehicle::new(&p, set)).map_err(to_py)?;
    let n = v.n_dofs();
    Ok((
        array2(py, n, n, v.mass().to_vec())?,
        array2(py, n, n, v.damping().to_vec())?,
        array2(py, n, n, v.stiffness().to_vec())?,
        v.gravity_load().to_vec().into_pyarray(py),
        v.layout().dof_names(),
    ))
}

/// Undamped modes of the car on `support` ("free", "rigid", "hertz") with the bodies of
/// `hold` ("carbody", "bogie1", "bogie2", "wheelset1" … "wheelset4") held too.
#[pyfunction]
#[pyo3(signature = (values, dofs=42, support="rigid", hold=Vec::new()))]
pub fn vehicle_modes<'py>(
    py: Python<'py>,
    values: HashMap<String, f64>,
    dofs: usize,
    support: &str,
    hold: Vec<String>,
) -> PyResult<ModeTable<'py>> {
    let p = params(values)?;
    let set = dof_set(dofs)?;
    let kind: SupportKind = support.parse().map_err(to_py)?;
    let held = hold
        .iter()
        .map(|name| name.parse::<Body>().map_err(to_py))
        .collect::<PyResult<Vec<Body>>>()?;
    let (v, modes) = py
        .detach(|| modes_of(&p, set, kind, &held))
        .map_err(to_py)?;
    let (n, m) = (v.n_dofs(), modes.len());
    let mut shapes = vec![0.0; n * m];
    let mut energy = Vec::with_capacity(3 * m);
    for (j, mode) in modes.iter().enumerate() {
        for (i, &s) in mode.shape.iter().enumerate() {
            shapes[i * m + j] = s;
        }
        energy.extend(mode.energy.groups());
    }
    Ok((
        modes
            .iter()
            .map(|x| x.frequency)
            .collect::<Vec<_>>()
            .into_pyarray(py),
        modes.into_iter().map(|x| x.name).collect(),
        array2(py, n, m, shapes)?,
        array2(py, m, 3, energy)?,
        v.layout().dof_names(),
    ))
}
