//! Python bindings of railcore: the module `railwind._railcore`.
//!
//! A translation table and nothing more: each function borrows its arrays, releases the
//! interpreter, calls one railcore function and converts the result or the error. No physics
//! lives here; the typed, documented API is the Python package `railwind`.

use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use num_complex::Complex64;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use railcore::wind::Component;
use railcore::wind::moving::{MovingFrame, Quadrature};
use railcore::wind::spectra::{GroundSpectrum, SpectrumModel};

/// railcore's errors become `ValueError`s whose message names the argument and its value.
fn to_py(error: railcore::Error) -> PyErr {
    PyValueError::new_err(error.to_string())
}

fn ground(
    component: &str,
    model: Option<&str>,
    u_mean: f64,
    z: f64,
    z0: f64,
) -> PyResult<GroundSpectrum> {
    let component: Component = component.parse().map_err(to_py)?;
    let model = match model {
        Some(name) => name.parse().map_err(to_py)?,
        None => SpectrumModel::default_for(component),
    };
    GroundSpectrum::new(component, model, u_mean, z, z0).map_err(to_py)
}

#[pymodule]
mod _railcore {
    use super::*;

    /// Friction velocity `κU/ln(z/z0)`, m/s.
    #[pyfunction]
    fn friction_velocity(u_mean: f64, z: f64, z0: f64) -> PyResult<f64> {
        railcore::wind::terrain::friction_velocity(u_mean, z, z0).map_err(to_py)
    }

    /// Terrain parameters `(alpha, z0, kc)` of a JTG/T 3360-01 category.
    #[pyfunction]
    fn terrain(name: &str) -> PyResult<(f64, f64, f64)> {
        let t: railcore::wind::terrain::Terrain = name.parse().map_err(to_py)?;
        Ok((t.alpha(), t.z0(), t.kc()))
    }

    /// Ground spectrum at the frequencies `n` (Hz), m²/s³.
    #[pyfunction]
    #[pyo3(signature = (component, n, u_mean, z, z0, model=None))]
    fn ground_spectrum<'py>(
        py: Python<'py>,
        component: &str,
        n: PyReadonlyArray1<'py, f64>,
        u_mean: f64,
        z: f64,
        z0: f64,
        model: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let spectrum = ground(component, model, u_mean, z, z0)?;
        let n = n.as_slice()?;
        railcore::wind::spectra::check_frequencies(n).map_err(to_py)?;
        let out: Vec<f64> = py.detach(|| n.iter().map(|&f| spectrum.psd(f)).collect());
        Ok(out.into_pyarray(py))
    }

    /// Analytic variance of a ground spectrum (m²/s²), or None where it has no closed form.
    #[pyfunction]
    #[pyo3(signature = (component, u_mean, z, z0, model=None))]
    fn ground_variance(
        component: &str,
        u_mean: f64,
        z: f64,
        z0: f64,
        model: Option<&str>,
    ) -> PyResult<Option<f64>> {
        Ok(ground(component, model, u_mean, z, z0)?.variance())
    }

    /// Spectrum relative to the running vehicle at `n` (Hz), m²/s³ (physics §5).
    #[pyfunction]
    #[pyo3(signature = (component, n, u_mean, speed, z, z0, decay, model=None, n_low=1e-6, n_high=1e3, cells=20_000, threads=1))]
    #[allow(clippy::too_many_arguments)]
    fn running_spectrum<'py>(
        py: Python<'py>,
        component: &str,
        n: PyReadonlyArray1<'py, f64>,
        u_mean: f64,
        speed: f64,
        z: f64,
        z0: f64,
        decay: f64,
        model: Option<&str>,
        n_low: f64,
        n_high: f64,
        cells: usize,
        threads: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let spectrum = ground(component, model, u_mean, z, z0)?;
        let quadrature = Quadrature { n_low, n_high, cells };
        let n = n.as_slice()?;
        let out = py
            .detach(|| MovingFrame::new(&spectrum, decay, speed, quadrature)?.spectra(n, threads))
            .map_err(to_py)?;
        Ok(out.into_pyarray(py))
    }

    /// Auto-spectra `S_M(n)` (len n) and cross-spectra `S_AB(n, dx)` (len n × len dx, complex)
    /// relative to the running vehicle (physics §6.1).
    #[pyfunction]
    #[pyo3(signature = (component, n, dx, u_mean, speed, z, z0, decay, model=None, n_low=1e-6, n_high=1e3, cells=20_000, threads=1))]
    #[allow(clippy::too_many_arguments)]
    fn running_cross_spectrum<'py>(
        py: Python<'py>,
        component: &str,
        n: PyReadonlyArray1<'py, f64>,
        dx: PyReadonlyArray1<'py, f64>,
        u_mean: f64,
        speed: f64,
        z: f64,
        z0: f64,
        decay: f64,
        model: Option<&str>,
        n_low: f64,
        n_high: f64,
        cells: usize,
        threads: usize,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<Complex64>>)> {
        let spectrum = ground(component, model, u_mean, z, z0)?;
        let quadrature = Quadrature { n_low, n_high, cells };
        let (n, dx) = (n.as_slice()?, dx.as_slice()?);
        let (auto, cross) = py
            .detach(|| {
                let frame = MovingFrame::new(&spectrum, decay, speed, quadrature)?;
                Ok((frame.spectra(n, threads)?, frame.cross_spectra(n, dx, threads)?))
            })
            .map_err(to_py)?;
        let cross = numpy::ndarray::Array2::from_shape_vec((n.len(), dx.len()), cross)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((auto.into_pyarray(py), cross.into_pyarray(py)))
    }
}
