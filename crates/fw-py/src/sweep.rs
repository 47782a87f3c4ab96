//! `foldwing_rs.sweep` and `foldwing_rs.state_space` (Eqs. 19–20).

use fw_core::aeroelastic::{Method, Pencil, Scheme, Solver};
use fw_core::report::{Provenance, SweepResult, WithProvenance};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::case::PyCase;
use crate::convert::{float_vector, to_dict, to_dict_with};
use crate::errors::IntoPy;

/// Result of `sweep(case, speeds)`: per tracked branch the damping Re λ
/// [1/s] and frequency [Hz] at every speed [m/s]; flutter and divergence.
#[pyclass(name = "SweepResult", module = "foldwing_rs", frozen)]
pub struct PySweepResult {
    inner: SweepResult,
    provenance: Provenance,
}

#[pymethods]
impl PySweepResult {
    /// Speeds [m/s], shape (n_speeds,).
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.speeds.clone().into_pyarray(py)
    }

    /// Damping Re λ [1/s], shape (n_branches, n_speeds).
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.inner.branches;
        Array2::from_shape_fn((b.len(), self.inner.speeds.len()), |(i, k)| b[i].damping[k])
            .into_pyarray(py)
    }

    /// Frequency Im λ / 2π [Hz], shape (n_branches, n_speeds).
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let b = &self.inner.branches;
        Array2::from_shape_fn((b.len(), self.inner.speeds.len()), |(i, k)| {
            b[i].frequency_hz[k]
        })
        .into_pyarray(py)
    }

    /// The flutter method, "eigen" or "pk".
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method.as_str()
    }

    /// p-k only: Nastran's damping g = 2 Re p / Im p [-], shape
    /// (n_branches, n_speeds), NaN for a real root; None for an
    /// eigen-sweep.
    #[getter]
    fn g<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let b = &self.inner.branches;
        let n = self.inner.speeds.len();
        let rows: Option<Vec<&Vec<Option<f64>>>> = b.iter().map(|x| x.g.as_ref()).collect();
        rows.map(|g| {
            Array2::from_shape_fn((b.len(), n), |(i, k)| g[i][k].unwrap_or(f64::NAN))
                .into_pyarray(py)
        })
    }

    /// p-k only: the converged reduced frequency k = ω c_ref / (2U) [-],
    /// shape (n_branches, n_speeds); None for an eigen-sweep.
    #[getter]
    fn reduced_frequency<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        let b = &self.inner.branches;
        let n = self.inner.speeds.len();
        let rows: Option<Vec<&Vec<f64>>> = b.iter().map(|x| x.reduced_frequency.as_ref()).collect();
        rows.map(|k| Array2::from_shape_fn((b.len(), n), |(i, j)| k[i][j]).into_pyarray(py))
    }

    /// p-k only: the listed reduced frequencies the GAFs were computed at
    /// (the steady k = 0 is an extra node); None for an eigen-sweep.
    #[getter]
    fn reduced_frequencies<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner
            .pk
            .as_ref()
            .map(|p| p.reduced_frequencies.clone().into_pyarray(py))
    }

    /// Every damping zero crossing: list of dicts (speed [m/s],
    /// frequency_hz, branch, kind "onset"/"offset").
    #[getter]
    fn flutter<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict(py, &self.inner.flutter)
    }

    /// Divergence speed [m/s] or None.
    #[getter]
    fn divergence_speed(&self) -> Option<f64> {
        self.inner.divergence.as_ref().map(|d| d.speed)
    }

    /// The lowest instability as a dict (speed, frequency_hz, kind) or None.
    #[getter]
    fn critical<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict(py, &self.inner.critical)
    }

    /// The same document as `fw sweep --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict_with(py, &self.provenance, &self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepResult(speeds={}, branches={}, critical={:?})",
            self.inner.speeds.len(),
            self.inner.branches.len(),
            self.inner
                .critical
                .as_ref()
                .map(|c| (c.kind.as_str(), c.speed))
        )
    }
}

/// Eigen-sweep of `case` over `speeds` [m/s] (default: the case's
/// `flow.speeds` grid) with `solver` "fast" (Newton continuation on the
/// full-order lattice with its wake eliminated) or "full" (dense
/// eigenproblem per speed), structural step `scheme`
/// "exact" or "trapezoidal"; with `method="pk"` the p-k sweep instead
/// (Nastran's PK method on the lattice GAFs, settings in the case's `pk`
/// section; `solver` and `scheme` do not apply). GIL released. ValueError
/// for bad input, a SolverError subclass on numerical failure.
#[pyfunction]
#[pyo3(signature = (case, speeds=None, solver="fast", scheme="exact", method="eigen"))]
pub fn sweep(
    py: Python<'_>,
    case: PyCase,
    speeds: Option<Bound<'_, PyAny>>,
    solver: &str,
    scheme: &str,
    method: &str,
) -> PyResult<PySweepResult> {
    let scheme: Scheme = scheme.parse().py_err()?;
    let solver: Solver = solver.parse().py_err()?;
    let method: Method = method.parse().py_err()?;
    let c = case.inner.clone();
    let u: Vec<f64> = match speeds {
        Some(a) => float_vector("speeds", &a)?,
        None => c.speeds(),
    };
    let inner = py
        .detach(move || match method {
            Method::Eigen => fw_core::pipeline::sweep(&c, &u, solver, scheme, &|_| {}),
            Method::Pk => fw_core::pipeline::sweep_pk(&c, &u, &|_| {}),
        })
        .py_err()?;
    Ok(PySweepResult {
        inner,
        provenance: case.provenance,
    })
}

/// The Eq. (20) pencil at one airspeed: eigenvalues z solve
/// `(z·lhs + rhs) y = 0`, `y = (Γ, ν̇, ν)`; `dt` = Δx/U [s].
#[pyclass(name = "StateSpace", module = "foldwing_rs", frozen)]
pub struct PyStateSpace {
    pencil: Pencil,
    speed: f64,
}

fn mat_to_np<'py>(py: Python<'py>, m: &faer::Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

#[pymethods]
impl PyStateSpace {
    /// The matrix multiplying y at t + 1, shape (n, n).
    #[getter]
    fn lhs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat_to_np(py, &self.pencil.lhs)
    }

    /// The matrix multiplying y at t, shape (n, n).
    #[getter]
    fn rhs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        mat_to_np(py, &self.pencil.rhs)
    }

    /// Time step Δt = Δx/U [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.pencil.dt
    }

    /// Airspeed [m/s].
    #[getter]
    fn speed(&self) -> f64 {
        self.speed
    }

    /// {"lhs": ndarray, "rhs": ndarray, "dt": float, "speed": float}.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("lhs", self.lhs(py))?;
        d.set_item("rhs", self.rhs(py))?;
        d.set_item("dt", self.pencil.dt)?;
        d.set_item("speed", self.speed)?;
        Ok(d)
    }
}

/// The Eq. (20) pencil of `case` at `speed` [m/s] as numpy arrays.
#[pyfunction]
#[pyo3(signature = (case, speed, scheme="exact"))]
pub fn state_space(
    py: Python<'_>,
    case: PyCase,
    speed: f64,
    scheme: &str,
) -> PyResult<PyStateSpace> {
    let scheme: Scheme = scheme.parse().py_err()?;
    let c = case.inner.clone();
    let pencil = py
        .detach(move || fw_core::pipeline::state_space(&c, speed, scheme))
        .py_err()?;
    Ok(PyStateSpace { pencil, speed })
}

/// Result of `study(case, path, values)`: the critical point per value.
#[pyclass(name = "StudyResult", module = "foldwing_rs", frozen)]
pub struct PyStudyResult {
    report: serde_json::Value,
    values: Vec<f64>,
    speed: Vec<f64>,
    frequency: Vec<f64>,
    divergence: Vec<f64>,
    frequencies_hz: Option<Vec<Vec<f64>>>,
}

#[pymethods]
impl PyStudyResult {
    /// The varied key path.
    #[getter]
    fn parameter(&self) -> String {
        self.report["parameter"]
            .as_str()
            .unwrap_or_default()
            .to_string()
    }

    /// Parameter values (case units), shape (n,).
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.values.clone().into_pyarray(py)
    }

    /// Critical speed per value [m/s] (NaN: stable in the range), flutter
    /// studies; where the system is already unstable at the first grid
    /// speed this is that speed, an upper bound, with `critical_kind`
    /// "unstable_below_range".
    #[getter]
    fn critical_speed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.speed.clone().into_pyarray(py)
    }

    /// Kind of each critical point: "flutter", "divergence",
    /// "unstable_below_range" (the first grid speed is already unstable),
    /// or None (stable in the range, or a modes study).
    #[getter]
    fn critical_kind(&self) -> Vec<Option<String>> {
        match self.report["critical"].as_array() {
            Some(a) => a
                .iter()
                .map(|c| c["kind"].as_str().map(str::to_string))
                .collect(),
            None => vec![None; self.values.len()],
        }
    }

    /// Critical frequency per value [Hz] (0 for divergence, NaN: stable).
    #[getter]
    fn critical_frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.frequency.clone().into_pyarray(py)
    }

    /// Divergence speed per value [m/s] (NaN: none in the range).
    #[getter]
    fn divergence_speed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.divergence.clone().into_pyarray(py)
    }

    /// System frequencies per value [Hz], shape (n, n_modes) — modes studies
    /// only (None for flutter studies).
    #[getter]
    fn frequencies_hz<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        Ok(self.frequencies_hz.as_ref().map(|f| {
            let m = f.iter().map(Vec::len).min().unwrap_or(0);
            Array2::from_shape_fn((f.len(), m), |(i, k)| f[i][k]).into_pyarray(py)
        }))
    }

    /// The same document as `fw study --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::json_to_py(py, &self.report)
    }
}

/// A parametric study: for each value of the key `path` (as `--set`, e.g.
/// "B.hinge.stiffness" [N m/rad], "C.fold_angle" [deg]) the critical
/// flutter/divergence point over the case's speed grid (`quantity`
/// "flutter"), or the system natural frequencies (`quantity` "modes").
/// Parallel over the values, GIL released.
#[pyfunction]
#[pyo3(signature = (case, path, values, quantity="flutter", solver="fast", scheme="exact"))]
pub fn study(
    py: Python<'_>,
    case: PyCase,
    path: String,
    values: Bound<'_, PyAny>,
    quantity: &str,
    solver: &str,
    scheme: &str,
) -> PyResult<PyStudyResult> {
    let scheme: Scheme = scheme.parse().py_err()?;
    let solver: Solver = solver.parse().py_err()?;
    let vals = float_vector("values", &values)?;
    let c = case.inner.clone();
    let nan = f64::NAN;
    match quantity {
        "flutter" => {
            let v = vals.clone();
            let r = py
                .detach(move || fw_core::pipeline::study_flutter(&c, &path, &v, solver, scheme))
                .py_err()?;
            let report = serde_json::to_value(WithProvenance {
                provenance: &case.provenance,
                result: &r,
            })
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
            Ok(PyStudyResult {
                report,
                values: vals,
                speed: r
                    .critical
                    .iter()
                    .map(|x| x.as_ref().map_or(nan, |c| c.speed))
                    .collect(),
                frequency: r
                    .critical
                    .iter()
                    .map(|x| x.as_ref().map_or(nan, |c| c.frequency_hz))
                    .collect(),
                divergence: r
                    .divergence
                    .iter()
                    .map(|x| x.as_ref().map_or(nan, |d| d.speed))
                    .collect(),
                frequencies_hz: None,
            })
        }
        "modes" => {
            let v = vals.clone();
            let r = py
                .detach(move || fw_core::pipeline::study_modes(&c, &path, &v))
                .py_err()?;
            let report = serde_json::to_value(WithProvenance {
                provenance: &case.provenance,
                result: &r,
            })
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
            let n = vals.len();
            Ok(PyStudyResult {
                report,
                values: vals,
                speed: vec![nan; n],
                frequency: vec![nan; n],
                divergence: vec![nan; n],
                frequencies_hz: Some(r.frequencies_hz),
            })
        }
        other => Err(PyValueError::new_err(format!(
            "quantity: expected \"flutter\" or \"modes\", got {other:?}"
        ))),
    }
}
