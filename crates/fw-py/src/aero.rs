//! `foldwing_rs.aero` and `foldwing_rs.lattice`: the vortex-lattice stage
//! (Eqs. 11–18) — steady lift, generalized aerodynamic forces, the lattice
//! geometry and matrices as numpy arrays.

use fw_core::aero::{AeroModel, AeroReport};
use fw_core::geometry::Vec3;
use fw_core::pipeline;
use fw_core::report::Provenance;
use numpy::Complex64;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

use crate::case::PyCase;
use crate::convert::{float_vector, to_dict_with};
use crate::errors::IntoPy;

/// Result of `aero(case, …)`: steady rigid-wing lift and the GAF matrices.
#[pyclass(name = "AeroResult", module = "foldwing_rs", frozen)]
pub struct PyAeroResult {
    inner: AeroReport,
    provenance: Provenance,
}

#[pymethods]
impl PyAeroResult {
    /// CLα [1/rad] on the reference area.
    #[getter]
    fn cl_alpha(&self) -> f64 {
        self.inner.cl_alpha
    }

    /// CL at the requested angle of attack [-].
    #[getter]
    fn cl(&self) -> f64 {
        self.inner.cl
    }

    /// Reference area [m²] and chord [m] (k = ω c_ref / 2U).
    #[getter]
    fn reference(&self) -> (f64, f64) {
        (self.inner.reference_area, self.inner.reference_chord)
    }

    /// Section lift coefficient per strip, shape (n_strips,).
    #[getter]
    fn strip_cl<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner
            .strips
            .iter()
            .map(|s| s.cl)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Spanwise station y [m] of each strip (global), shape (n_strips,).
    #[getter]
    fn strip_y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner
            .strips
            .iter()
            .map(|s| s.y)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// The reduced frequencies of the GAF matrices, shape (n_k,).
    #[getter]
    fn reduced_frequencies<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner
            .gaf
            .iter()
            .map(|g| g.k)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// GAF matrices Q/(q∞) per unit modal coordinate of the system modes,
    /// complex, shape (n_k, R, R).
    #[getter]
    fn gaf<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<Complex64>> {
        let g = &self.inner.gaf;
        let r = g.first().map_or(0, |m| m.re.len());
        Array3::from_shape_fn((g.len(), r, r), |(k, i, j)| {
            Complex64::new(g[k].re[i][j], g[k].im[i][j])
        })
        .into_pyarray(py)
    }

    /// The same document as `fw aero --json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_dict_with(py, &self.provenance, &self.inner)
    }
}

/// Steady rigid-wing solution at `alpha_deg` [deg] and the GAF matrices of
/// the system modes at `reduced_frequencies` (k = ω c_ref / 2U). GIL released.
#[pyfunction]
#[pyo3(signature = (case, alpha_deg=1.0, reduced_frequencies=None))]
pub fn aero(
    py: Python<'_>,
    case: PyCase,
    alpha_deg: f64,
    reduced_frequencies: Option<Bound<'_, PyAny>>,
) -> PyResult<PyAeroResult> {
    let ks: Vec<f64> = match reduced_frequencies {
        Some(a) => float_vector("reduced_frequencies", &a)?,
        None => Vec::new(),
    };
    let c = case.inner.clone();
    let inner = py
        .detach(move || pipeline::aero_report(&c, alpha_deg.to_radians(), &ks))
        .py_err()?;
    Ok(PyAeroResult {
        inner,
        provenance: case.provenance,
    })
}

/// The vortex lattice of a case: geometry (global frame xyz, m) and the
/// influence matrix, as numpy arrays.
#[pyclass(name = "Lattice", module = "foldwing_rs", frozen)]
pub struct PyLattice {
    model: AeroModel,
}

fn points<'py>(
    py: Python<'py>,
    p: impl ExactSizeIterator<Item = Vec3>,
) -> Bound<'py, PyArray2<f64>> {
    let v: Vec<Vec3> = p.collect();
    Array2::from_shape_fn((v.len(), 3), |(i, k)| v[i][k]).into_pyarray(py)
}

#[pymethods]
impl PyLattice {
    /// Δx, the streamwise element size [m].
    #[getter]
    fn panel_length(&self) -> f64 {
        self.model.lattice.dx
    }

    /// Wing element corners (inboard front, inboard aft, outboard aft,
    /// outboard front), shape (M, 4, 3) [m].
    #[getter]
    fn corners<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let w = &self.model.lattice.wing;
        Array3::from_shape_fn((w.len(), 4, 3), |(i, c, k)| w[i].corners[c][k]).into_pyarray(py)
    }

    /// Wake element corners, shape (n_wake, 4, 3) [m].
    #[getter]
    fn wake_corners<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let w = &self.model.lattice.wake;
        Array3::from_shape_fn((w.len(), 4, 3), |(i, c, k)| w[i].corners[c][k]).into_pyarray(py)
    }

    /// Collocation points (three-quarter chord), shape (M, 3) [m].
    #[getter]
    fn collocation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, self.model.lattice.wing.iter().map(|e| e.collocation))
    }

    /// Bound-vortex midpoints (quarter chord), shape (M, 3) [m].
    #[getter]
    fn vortex_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, self.model.lattice.wing.iter().map(|e| e.vortex_point))
    }

    /// Unit normals of the wing elements, shape (M, 3).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points(py, self.model.lattice.wing.iter().map(|e| e.normal))
    }

    /// Component index of each wing element, shape (M,).
    #[getter]
    fn component<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        Array1::from_iter(self.model.lattice.wing.iter().map(|e| e.component as u64))
            .into_pyarray(py)
    }

    /// Influence matrix K of Eq. (11), shape (M, n) [1/m]: normal velocity
    /// at each collocation point per unit strength of every wing and wake
    /// element (mirror image included).
    #[getter]
    fn influence<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let k = &self.model.influence;
        Array2::from_shape_fn((k.nrows(), k.ncols()), |(i, j)| k[(i, j)]).into_pyarray(py)
    }

    /// (wing elements M, wake elements) counts.
    #[getter]
    fn counts(&self) -> (usize, usize) {
        (self.model.lattice.n_wing(), self.model.lattice.n_wake())
    }
}

/// The vortex lattice of `case` (geometry and influence matrix).
#[pyfunction]
pub fn lattice(py: Python<'_>, case: PyCase) -> PyResult<PyLattice> {
    let c = case.inner.clone();
    let model = py.detach(move || AeroModel::from_case(&c)).py_err()?;
    Ok(PyLattice { model })
}
