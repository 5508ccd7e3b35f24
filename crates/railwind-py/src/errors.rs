//! The one map from railcore's errors to the exceptions of `railwind.errors`: bad input
//! (and a request too large to allocate) is a `ConfigError`, a singular matrix or a failed
//! factorization a `NumericalError`, a solve that did not converge a `SolverError`. Each
//! exception carries the variant's data as attributes; the classes are imported once.

use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyModule;

use railcore::Error;

/// `railwind.errors`, imported on the first error.
static ERRORS: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// A value for an exception attribute.
type Attr<'py> = (&'static str, Bound<'py, PyAny>);

/// railcore's error as the exception of `railwind.errors` for its variant.
pub(crate) fn to_py(error: Error) -> PyErr {
    Python::attach(|py| build(py, &error).unwrap_or_else(|failed| failed))
}

/// A `ConfigError` with `message` only: a binding-side input error (a dict value of the
/// wrong type, arrays of the wrong shape, an unknown name in a table).
pub(crate) fn config_error(message: impl Into<String>) -> PyErr {
    let message = message.into();
    Python::attach(|py| raise(py, "ConfigError", &message, Vec::new()).unwrap_or_else(|e| e))
}

fn build(py: Python<'_>, error: &Error) -> PyResult<PyErr> {
    let (class, attrs) = class_and_data(py, error)?;
    raise(py, class, &error.to_string(), attrs)
}

/// The class name and the attributes of each variant (see `railwind.errors`).
fn class_and_data<'py>(py: Python<'py>, error: &Error) -> PyResult<(&'static str, Vec<Attr<'py>>)> {
    macro_rules! data {
        ($class:literal, $($key:literal => $value:expr),+) => {
            ($class, vec![$(($key, $value.into_bound_py_any(py)?)),+])
        };
    }
    Ok(match error.clone() {
        Error::InvalidArgument {
            name,
            value,
            reason,
        } => data!("ConfigError", "name" => name, "value" => value, "reason" => reason),
        Error::UnknownName {
            kind,
            value,
            expected,
        } => data!("ConfigError", "name" => kind, "value" => value, "expected" => expected),
        Error::ShapeMismatch {
            name,
            found,
            expected,
        } => data!("ConfigError", "name" => name, "value" => found, "expected" => expected),
        Error::NonFinite { name, index, value } => {
            data!("ConfigError", "name" => name, "value" => value, "index" => index)
        }
        Error::Profile { file, line, reason } => {
            data!("ConfigError", "name" => file, "index" => line, "reason" => reason)
        }
        Error::Allocation { what, bytes } => {
            data!("ConfigError", "name" => what, "value" => bytes)
        }
        Error::Singular { what } => data!("NumericalError", "what" => what),
        Error::Factorization { what, frequency } => {
            data!("NumericalError", "what" => what, "frequency" => frequency)
        }
        Error::Solver {
            what,
            time,
            iterations,
            residual,
        } => data!(
            "SolverError",
            "what" => what,
            "time" => time,
            "iterations" => iterations,
            "residual" => residual
        ),
    })
}

/// `railwind.errors.<class>(message)` with `attrs` set, as a `PyErr`.
fn raise(py: Python<'_>, class: &str, message: &str, attrs: Vec<Attr<'_>>) -> PyResult<PyErr> {
    let module = ERRORS.get_or_try_init(py, || py.import("railwind.errors").map(Bound::unbind))?;
    let exc = module.bind(py).getattr(class)?.call1((message,))?;
    for (key, value) in attrs {
        exc.setattr(key, value)?;
    }
    Ok(PyErr::from_value(exc))
}
