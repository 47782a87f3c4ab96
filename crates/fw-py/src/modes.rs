//! `foldwing_rs.modes`: natural modes of each component (structure stage)
//! and, for multi-component cases, of the coupled system.

use std::sync::Arc;

use fw_core::case::Case;
use fw_core::coupling::SystemModes;
use fw_core::pipeline;
use fw_core::report::{ModesReport, Provenance};
use fw_core::structure::PlateModes;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::case::PyCase;
use crate::convert::{float_rows, index, to_dict_with};
use crate::errors::IntoPy;

/// Natural modes of one plate component, in its own frame ζηξ (ζ streamwise
/// aft, η spanwise in the plate, ξ the normal); unit modal mass.
#[pyclass(name = "ComponentModes", module = "foldwing_rs", frozen)]
pub struct PyComponentModes {
    name: String,
    support: String,
    modes: Arc<PlateModes>,
}

#[pymethods]
impl PyComponentModes {
    /// Component name.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// Inboard-edge condition: "clamped" or "free".
    #[getter]
    fn support(&self) -> String {
        self.support.clone()
    }

    /// Natural frequencies [Hz], shape (n_modes,); rigid-body modes first (0).
    #[getter]
    fn frequencies_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.modes.frequencies_hz().into_pyarray(py)
    }

    /// True for the rigid-body modes of a free plate, shape (n_modes,).
    #[getter]
    fn rigid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        Array1::from(self.modes.rigid.clone()).into_pyarray(py)
    }

    /// What each basis vector is: "rigid", "in_plane_rigid", "elastic" or
    /// "attachment" (residual-flexibility attachment modes, Ritz frequencies).
    #[getter]
    fn kind(&self) -> Vec<String> {
        self.modes
            .kind
            .iter()
            .map(|k| match k {
                fw_core::structure::ModeKind::Rigid => "rigid",
                fw_core::structure::ModeKind::InPlaneRigid => "in_plane_rigid",
                fw_core::structure::ModeKind::Elastic => "elastic",
                _ => "attachment",
            })
            .map(str::to_string)
            .collect()
    }

    /// Mesh node coordinates (ζ, η) [m], shape (n_nodes, 2).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let n = &self.modes.mesh.nodes;
        Array2::from_shape_fn((n.len(), 2), |(i, k)| n[i][k]).into_pyarray(py)
    }

    /// Element corner node indices (counter-clockwise), shape (n_elements, 4).
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u64>> {
        let e = &self.modes.mesh.elements;
        Array2::from_shape_fn((e.len(), 4), |(i, k)| e[i][k] as u64).into_pyarray(py)
    }

    /// Nodal mode shapes, shape (n_modes, n_nodes, 3): deflection w [m/√kg],
    /// slopes ∂w/∂ζ and ∂w/∂η [1/√kg] (unit modal mass).
    #[getter]
    fn shapes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let s = &self.modes.shapes;
        let nn = self.modes.mesh.n_nodes();
        Array3::from_shape_fn((s.len(), nn, 3), |(m, i, k)| s[m][3 * i + k]).into_pyarray(py)
    }

    /// Every mode at the points `(ζ, η)` [m] of the plate (array (n, 2)):
    /// an array (n_modes, n, 3) of w, ∂w/∂ζ, ∂w/∂η from the element
    /// interpolation. ValueError for a point off the planform.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        points: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let pts: Vec<[f64; 2]> = float_rows("points", &points, 2)?
            .into_iter()
            .map(|r| [r[0], r[1]])
            .collect();
        let modes = self.modes.clone();
        let pts_len = pts.len();
        let field = py.detach(move || modes.evaluate_many(&pts)).py_err()?;
        let (nm, np) = (field.w.len(), pts_len);
        Ok(Array3::from_shape_fn((nm, np, 3), |(m, i, k)| match k {
            0 => field.w[m][i],
            1 => field.dw_dzeta[m][i],
            _ => field.dw_deta[m][i],
        })
        .into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "ComponentModes(name={:?}, support={:?}, n_modes={})",
            self.name,
            self.support,
            self.modes.n_modes()
        )
    }
}

/// System modes of the folded chain (component mode synthesis, Eqs. 3–9),
/// unit modal mass.
#[pyclass(name = "SystemModes", module = "foldwing_rs", frozen)]
pub struct PySystemModes {
    system: Arc<SystemModes>,
    components: Vec<Arc<PlateModes>>,
    case: Arc<Case>,
    retained: usize,
}

#[pymethods]
impl PySystemModes {
    /// System natural frequencies Ω/2π [Hz], all of them, ascending.
    #[getter]
    fn frequencies_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.system.frequencies_hz().into_pyarray(py)
    }

    /// True for zero-frequency modes (mechanisms: hinges without stiffness).
    #[getter]
    fn mechanism<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        Array1::from(self.system.mechanism.clone()).into_pyarray(py)
    }

    /// R, the number of modes kept in the aeroelastic model (Eq. 10).
    #[getter]
    fn retained(&self) -> usize {
        self.retained
    }

    /// Π (N × n_system): system modes in the coordinates of the stacked
    /// component modes (rigid-body modes of free components first in each
    /// block), mass-orthonormal.
    #[getter]
    fn pi<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let p = &self.system.Pi;
        Array2::from_shape_fn((p.nrows(), p.ncols()), |(i, j)| p[(i, j)]).into_pyarray(py)
    }

    /// Mode `mode` (0-based) in the global frame xyz, per component: a list
    /// of dicts with `name`, `nodes_xyz` (n, 3) [m], `nodes_local` (n, 2)
    /// (ζ, η) [m], `elements` (m, 4), `normal` (3,), `w` (n,) normal
    /// deflection [m/√kg], `u_zeta`, `u_eta` (n,) in-plane displacement
    /// [m/√kg] (3-D hinge kinematics; zero otherwise), `displacement` (n, 3)
    /// = R(θ) (u_ζ, u_η, w) (= w·normal without in-plane motion).
    fn shape<'py>(
        &self,
        py: Python<'py>,
        mode: Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let mode = index("mode", &mode)?;
        let (sys, comps, case) = (
            self.system.clone(),
            self.components.clone(),
            self.case.clone(),
        );
        let shape = py
            .detach(move || {
                let plates: Vec<PlateModes> = comps.iter().map(|c| (**c).clone()).collect();
                pipeline::mode_shape(&case, &plates, &sys, mode)
            })
            .py_err()?;
        let mut out = Vec::new();
        for c in &shape.components {
            let d = PyDict::new(py);
            let n = c.nodes_global.len();
            d.set_item("name", &c.name)?;
            d.set_item(
                "nodes_xyz",
                Array2::from_shape_fn((n, 3), |(i, k)| c.nodes_global[i][k]).into_pyarray(py),
            )?;
            d.set_item(
                "nodes_local",
                Array2::from_shape_fn((n, 2), |(i, k)| c.nodes_local[i][k]).into_pyarray(py),
            )?;
            d.set_item(
                "elements",
                Array2::from_shape_fn((c.elements.len(), 4), |(i, k)| c.elements[i][k] as u64)
                    .into_pyarray(py),
            )?;
            d.set_item("normal", c.normal.as_slice().to_vec().into_pyarray(py))?;
            d.set_item("w", c.w.clone().into_pyarray(py))?;
            d.set_item("u_zeta", c.u_zeta.clone().into_pyarray(py))?;
            d.set_item("u_eta", c.u_eta.clone().into_pyarray(py))?;
            d.set_item(
                "displacement",
                Array2::from_shape_fn((n, 3), |(i, k)| c.displacement[i][k]).into_pyarray(py),
            )?;
            out.push(d);
        }
        Ok(out)
    }
}

/// Result of `modes(case)`: the modes of every component (and of the system).
#[pyclass(name = "ModesResult", module = "foldwing_rs", frozen)]
pub struct PyModesResult {
    report: ModesReport,
    provenance: Provenance,
    components: Vec<Py<PyComponentModes>>,
    system: Option<Py<PySystemModes>>,
}

#[pymethods]
impl PyModesResult {
    /// Case title.
    #[getter]
    fn title(&self) -> String {
        self.report.title.clone()
    }

    /// Component modes, root first.
    #[getter]
    fn components(&self, py: Python<'_>) -> Vec<Py<PyComponentModes>> {
        self.components.iter().map(|c| c.clone_ref(py)).collect()
    }

    /// System modes of the chain (a single plate's are its own modes).
    #[getter]
    fn system(&self, py: Python<'_>) -> Option<Py<PySystemModes>> {
        self.system.as_ref().map(|s| s.clone_ref(py))
    }

    /// The same document as `fw modes --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict_with(py, &self.provenance, &self.report)
    }

    fn __repr__(&self) -> String {
        format!(
            "ModesResult(title={:?}, components={})",
            self.report.title,
            self.components.len()
        )
    }
}

/// Natural modes of every component of `case` (GIL released while solving).
///
/// Raises ValueError for bad input, a SolverError subclass on numerical
/// failure.
#[pyfunction]
pub fn modes(py: Python<'_>, case: PyCase) -> PyResult<PyModesResult> {
    let c = case.inner.clone();
    let (comps, system, report) = py.detach(move || pipeline::modes(&c)).py_err()?;
    let comps: Vec<Arc<PlateModes>> = comps.into_iter().map(Arc::new).collect();
    let system = match system {
        Some(s) => Some(Py::new(
            py,
            PySystemModes {
                retained: report.system.as_ref().map_or(0, |r| r.retained),
                system: Arc::new(s),
                components: comps.clone(),
                case: Arc::new(case.inner.clone()),
            },
        )?),
        None => None,
    };
    let components = comps
        .into_iter()
        .zip(&report.components)
        .map(|(m, r)| {
            Py::new(
                py,
                PyComponentModes {
                    name: r.name.clone(),
                    support: r.support.to_string(),
                    modes: m,
                },
            )
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(PyModesResult {
        provenance: case.provenance.clone(),
        report,
        components,
        system,
    })
}
