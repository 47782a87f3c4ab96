//! fw-core errors → Python exceptions: bad input is `ValueError` (with the
//! key path in the message); each numerical failure kind has its own class
//! under `foldwing_rs.SolverError` (a `RuntimeError`).

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    foldwing_rs,
    SolverError,
    PyRuntimeError,
    "A numerical failure in fw-core (no convergence, singular system, …)."
);
pyo3::create_exception!(
    foldwing_rs,
    NoConvergenceError,
    SolverError,
    "An iterative solver stopped before meeting its tolerance."
);
pyo3::create_exception!(
    foldwing_rs,
    SingularSystemError,
    SolverError,
    "A matrix that must be non-singular (or definite) is not."
);
pyo3::create_exception!(
    foldwing_rs,
    NumericalError,
    SolverError,
    "Any other numerical failure (non-finite result, eigen-solver failure)."
);

/// Map an fw-core error to its Python exception.
pub fn to_py(e: fw_core::Error) -> PyErr {
    use fw_core::Error as E;
    let msg = e.to_string();
    match e {
        E::Input { .. } => PyValueError::new_err(msg),
        E::NoConvergence { .. } | E::CalibrationNoConvergence { .. } => {
            NoConvergenceError::new_err(msg)
        }
        E::Singular { .. } => SingularSystemError::new_err(msg),
        _ => NumericalError::new_err(msg),
    }
}

/// `Result` → `PyResult` with [`to_py`].
pub trait IntoPy<T> {
    /// Convert the error side.
    fn py_err(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for fw_core::Result<T> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}
