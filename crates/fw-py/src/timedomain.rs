//! `foldwing_rs.simulate` and `foldwing_rs.lco` (docs/timedomain.md): the
//! time march with nonlinear hinges, one run or one run per speed.

use fw_core::aeroelastic::Scheme;
use fw_core::pipeline::timedomain as td;
use fw_core::report::{LcoReport, Provenance, SimulationReport};
use fw_core::timedomain::{DisturbanceSpec, LcoParams, SensorSpec, check_duration};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::case::PyCase;
use crate::convert::{float_vector, index, to_dict, to_dict_with};
use crate::errors::IntoPy;

/// The core names the CLI's flags (`--duration`); Python names its
/// arguments.
fn python_key(e: fw_core::Error) -> fw_core::Error {
    match e {
        fw_core::Error::Input { path, reason } => {
            let key = match path.as_str() {
                "--duration" => "duration",
                "--speed" => "speed",
                "--speeds" => "speeds",
                "--disturb" => "disturb",
                "--sensor" => "sensors",
                "--every" => "every",
                "--tail-fraction" => "tail_fraction",
                _ => return fw_core::Error::Input { path, reason },
            };
            fw_core::Error::input(key, reason)
        }
        other => other,
    }
}

/// Parsed sensor and disturbance specifications (errors name the Python
/// argument).
fn specs(
    sensors: &[String],
    disturb: &[String],
) -> fw_core::Result<(Vec<SensorSpec>, Vec<DisturbanceSpec>)> {
    let s = sensors
        .iter()
        .map(|t| SensorSpec::parse("sensors", t))
        .collect::<fw_core::Result<Vec<_>>>()?;
    let d = disturb
        .iter()
        .map(|t| DisturbanceSpec::parse("disturb", t))
        .collect::<fw_core::Result<Vec<_>>>()?;
    Ok((s, d))
}

fn rows<'py>(py: Python<'py>, series: &[&Vec<f64>], n: usize) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((series.len(), n), |(i, k)| series[i][k]).into_pyarray(py)
}

/// Result of :func:`simulate`: one time series per sensor and hinge
/// attachment point.
#[pyclass(name = "SimulationResult", module = "foldwing_rs", frozen)]
pub struct PySimulationResult {
    inner: SimulationReport,
    provenance: Provenance,
}

#[pymethods]
impl PySimulationResult {
    /// Sample times [s], shape (n,).
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.time.clone().into_pyarray(py)
    }

    /// Lattice step Δt = Δx/U [s] (samples are `every` steps apart).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt
    }

    /// Airspeed [m/s].
    #[getter]
    fn speed(&self) -> f64 {
        self.inner.speed
    }

    /// Lattice steps taken.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps
    }

    /// Steps between samples.
    #[getter]
    fn every(&self) -> usize {
        self.inner.every
    }

    /// Sensor names, in row order.
    #[getter]
    fn sensor_names(&self) -> Vec<String> {
        self.inner.sensors.iter().map(|s| s.name.clone()).collect()
    }

    /// Normal deflection w [m], shape (n_sensors, n).
    #[getter]
    fn displacement<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s: Vec<&Vec<f64>> = self
            .inner
            .sensors
            .iter()
            .map(|s| &s.displacement_m)
            .collect();
        rows(py, &s, self.inner.time.len())
    }

    /// Normal velocity ẇ [m/s], shape (n_sensors, n).
    #[getter]
    fn velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s: Vec<&Vec<f64>> = self.inner.sensors.iter().map(|s| &s.velocity_m_s).collect();
        rows(py, &s, self.inner.time.len())
    }

    /// Hinge attachment names (`B.hinge.points[2]`), in row order.
    #[getter]
    fn hinge_names(&self) -> Vec<String> {
        self.inner.hinges.iter().map(|h| h.name.clone()).collect()
    }

    /// Relative hinge rotation θ [deg], shape (n_points, n).
    #[getter]
    fn hinge_rotation_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s: Vec<&Vec<f64>> = self.inner.hinges.iter().map(|h| &h.rotation_deg).collect();
        rows(py, &s, self.inner.time.len())
    }

    /// Hinge spring moment M(θ) [N m], shape (n_points, n).
    #[getter]
    fn hinge_moment<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s: Vec<&Vec<f64>> = self.inner.hinges.iter().map(|h| &h.moment_n_m).collect();
        rows(py, &s, self.inner.time.len())
    }

    /// The settling test on the first sensor's velocity over the last
    /// half: "stable", "lco", "growing" or "unsettled".
    #[getter]
    fn response(&self) -> &'static str {
        self.inner.steady.response.as_str()
    }

    /// The settling test as a dict (response, peak, rms, mean,
    /// frequency_hz, window_peaks).
    #[getter]
    fn steady<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict(py, &self.inner.steady)
    }

    /// The same document as `fw simulate --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict_with(py, &self.provenance, &self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "SimulationResult(speed={}, samples={}, response={:?})",
            self.inner.speed,
            self.inner.time.len(),
            self.inner.steady.response.as_str()
        )
    }
}

/// One time simulation of `case` at `speed` [m/s] for `duration` [s]
/// (docs/timedomain.md): the case's hinge laws, disturbances `disturb`
/// (default an impulse of 1e-4 N s at the first sensor), `sensors` (default
/// the tip trailing edge of every component but the first), every
/// `every`-th step (default 1) held in memory (at most 10⁶ samples), structural step
/// `scheme` "exact" or "trapezoidal". GIL released. ValueError naming the
/// argument for bad input; NumericalError with the time when the march
/// diverges.
#[pyfunction]
#[pyo3(signature = (case, speed, duration, disturb=None, sensors=None, every=None, scheme="exact"))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    case: PyCase,
    speed: f64,
    duration: f64,
    disturb: Option<Vec<String>>,
    sensors: Option<Vec<String>>,
    every: Option<Bound<'_, PyAny>>,
    scheme: &str,
) -> PyResult<PySimulationResult> {
    let every = every.map_or(Ok(1), |e| index("every", &e))?;
    let scheme: Scheme = scheme.parse().py_err()?;
    let c = case.inner.clone();
    let (sensors, disturb) = (sensors.unwrap_or_default(), disturb.unwrap_or_default());
    let inner = py
        .detach(move || -> fw_core::Result<SimulationReport> {
            check_duration(duration)?;
            if every == 0 {
                return Err(fw_core::Error::input("--every", "must be at least 1"));
            }
            let (s, d) = specs(&sensors, &disturb)?;
            let model = td::time_model(&c, &s)?;
            let dist = td::disturbances(&model, &d)?;
            td::simulate_in_memory(
                &c,
                &model,
                speed,
                duration,
                &dist,
                scheme,
                every,
                &LcoParams::default(),
            )
        })
        .map_err(python_key)
        .py_err()?;
    Ok(PySimulationResult {
        inner,
        provenance: case.provenance,
    })
}

/// Result of :func:`lco`: the steady response at each speed (the paper's
/// Fig. 21 as numbers).
#[pyclass(name = "LcoResult", module = "foldwing_rs", frozen)]
pub struct PyLcoResult {
    inner: LcoReport,
    provenance: Provenance,
}

impl PyLcoResult {
    fn column(&self, f: impl Fn(&fw_core::report::LcoPoint) -> f64) -> Vec<f64> {
        self.inner.points.iter().map(f).collect()
    }
}

#[pymethods]
impl PyLcoResult {
    /// Speeds [m/s], shape (n,).
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.speed).into_pyarray(py)
    }

    /// Per speed "stable", "lco", "growing", "unsettled" or "diverged".
    #[getter]
    fn response(&self) -> Vec<&'static str> {
        self.inner
            .points
            .iter()
            .map(|p| p.response.as_str())
            .collect()
    }

    /// Peak |ẇ − mean| of the monitored sensor over the tail [m/s], (n,).
    #[getter]
    fn velocity_peak<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.velocity.peak).into_pyarray(py)
    }

    /// RMS of the monitored velocity over the tail [m/s], (n,).
    #[getter]
    fn velocity_rms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.velocity.rms).into_pyarray(py)
    }

    /// Dominant frequency of the monitored velocity [Hz], (n,).
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.velocity.frequency_hz).into_pyarray(py)
    }

    /// Peak |w − mean| of the monitored deflection over the tail [m], (n,).
    #[getter]
    fn displacement_peak<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.displacement_peak).into_pyarray(py)
    }

    /// Largest |θ| over every hinge attachment over the tail [deg], (n,).
    #[getter]
    fn hinge_rotation_peak_deg<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(|p| p.hinge_rotation_peak_deg).into_pyarray(py)
    }

    /// Per speed the simulated time the march diverged at [s], or None.
    #[getter]
    fn diverged_at(&self) -> Vec<Option<f64>> {
        self.inner.points.iter().map(|p| p.diverged_at).collect()
    }

    /// The lowest speed with a settled LCO [m/s], or None.
    #[getter]
    fn lco_onset(&self) -> Option<f64> {
        self.inner.lco_onset
    }

    /// The monitored sensor (the first one).
    #[getter]
    fn sensor(&self) -> String {
        self.inner.sensor.clone()
    }

    /// The same document as `fw lco --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict_with(py, &self.provenance, &self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "LcoResult(speeds={}, lco_onset={:?})",
            self.inner.points.len(),
            self.inner.lco_onset
        )
    }
}

/// The steady response of `case` at each of `speeds` [m/s] (any 1-D
/// array-like), each a run of `duration` [s] from `disturb`, monitored at
/// the first of `sensors` (defaults as :func:`simulate`); the last
/// `tail_fraction` of each run is analysed. In parallel over the speeds,
/// GIL released. ValueError naming the argument for bad input; a run that
/// diverges is a point with response "diverged" and its time.
#[pyfunction]
#[pyo3(signature = (case, speeds, duration, disturb=None, sensors=None, scheme="exact", tail_fraction=0.5))]
#[allow(clippy::too_many_arguments)]
pub fn lco(
    py: Python<'_>,
    case: PyCase,
    speeds: Bound<'_, PyAny>,
    duration: f64,
    disturb: Option<Vec<String>>,
    sensors: Option<Vec<String>>,
    scheme: &str,
    tail_fraction: f64,
) -> PyResult<PyLcoResult> {
    let speeds = float_vector("speeds", &speeds)?;
    let scheme: Scheme = scheme.parse().py_err()?;
    let c = case.inner.clone();
    let (sensors, disturb) = (sensors.unwrap_or_default(), disturb.unwrap_or_default());
    let inner = py
        .detach(move || -> fw_core::Result<LcoReport> {
            check_duration(duration)?;
            let (s, d) = specs(&sensors, &disturb)?;
            let model = td::time_model(&c, &s)?;
            let params = LcoParams {
                tail_fraction,
                ..LcoParams::default()
            };
            td::lco(
                &c,
                &model,
                &speeds,
                duration,
                &d,
                &disturb,
                scheme,
                &params,
                &|_| {},
            )
        })
        .map_err(python_key)
        .py_err()?;
    Ok(PyLcoResult {
        inner,
        provenance: case.provenance,
    })
}
