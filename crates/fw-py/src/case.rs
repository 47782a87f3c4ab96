//! `foldwing_rs.Case`: a validated case (docs/python.md).

use std::path::PathBuf;

use fw_core::case::Case;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::py_to_toml;
use crate::errors::IntoPy;

/// One configuration plus its analysis settings, validated.
///
/// Build with `Case.duke()`, `Case.from_toml(path)` or
/// `Case.from_toml_str(text)`; derive variants with
/// `case.with_overrides({"B.fold_angle": 70})`. Lengths in m, angles in deg.
#[pyclass(name = "Case", module = "foldwing_rs", frozen, from_py_object)]
#[derive(Clone)]
pub struct PyCase {
    pub inner: Case,
}

#[pymethods]
impl PyCase {
    /// The embedded duke reference case.
    #[staticmethod]
    fn duke() -> Self {
        PyCase {
            inner: Case::duke(),
        }
    }

    /// Read and validate a TOML case file.
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        Ok(PyCase {
            inner: Case::from_path(&path).py_err()?,
        })
    }

    /// Parse and validate TOML text.
    #[staticmethod]
    fn from_toml_str(text: &str) -> PyResult<Self> {
        Ok(PyCase {
            inner: Case::from_toml_str(text).py_err()?,
        })
    }

    /// A validated copy with `{path: value}` overrides; a component by name
    /// (`"B.fold_angle"`), lists for arrays.
    fn with_overrides(&self, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut vals = Vec::with_capacity(overrides.len());
        for (k, v) in overrides.iter() {
            let path: String = k.extract()?;
            let value = py_to_toml(&path, &v)?;
            vals.push((path, value));
        }
        Ok(PyCase {
            inner: self.inner.with_values(&vals).py_err()?,
        })
    }

    /// The case as TOML text.
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// Case title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }

    /// Component names, root first.
    #[getter]
    fn component_names(&self) -> Vec<String> {
        self.inner
            .components
            .iter()
            .map(|c| c.name.clone())
            .collect()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!(
            "Case(title={:?}, components={:?})",
            self.inner.title,
            self.component_names()
        )
    }
}
