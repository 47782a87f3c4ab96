//! Python ↔ plain data conversions (TOML values for overrides, JSON values
//! for `to_dict()`, numpy arrays).

use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A Python override value → TOML value (bool, int, float, str, list/tuple,
/// dict → table, e.g. a hinge law).
pub fn py_to_toml(path: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
            PyValueError::new_err(format!(
                "{path}: integer {} is beyond the 64-bit range of a case value",
                v.str().map(|s| s.to_string()).unwrap_or_default()
            ))
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
        let vals = items
            .iter()
            .enumerate()
            .map(|(i, x)| py_to_toml(&format!("{path}[{i}]"), x))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(vals));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::map::Map::new();
        for (k, x) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                PyValueError::new_err(format!("{path}: table keys must be strings"))
            })?;
            let value = py_to_toml(&format!("{path}.{key}"), &x)?;
            table.insert(key, value);
        }
        return Ok(toml::Value::Table(table));
    }
    // numpy scalars and other numbers: go through float.
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyValueError::new_err(format!(
        "{path}: cannot use a value of type {} in a case",
        v.get_type().name()?
    )))
}

/// A JSON value → Python object (dict/list/float/int/str/bool/None).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value as J;
    Ok(match v {
        J::Null => py.None().into_bound(py),
        J::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        J::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        J::String(s) => PyString::new(py, s).into_any(),
        J::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        J::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Serialise any report to a Python dict via its JSON form (so `to_dict()`
/// equals the CLI's `--json` by construction).
pub fn to_dict<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value).map_err(|e| PyValueError::new_err(e.to_string()))?;
    json_to_py(py, &v)
}

/// `value` with its provenance first, as a dict: the document the CLI's
/// `--json` prints for the same result.
pub fn to_dict_with<'py, T: serde::Serialize>(
    py: Python<'py>,
    provenance: &fw_core::report::Provenance,
    result: &T,
) -> PyResult<Bound<'py, PyAny>> {
    to_dict(py, &fw_core::report::WithProvenance { provenance, result })
}

/// A 1-D array of floats from any array-like (list, tuple, numpy array of
/// ints, float32 or float64); a ValueError naming the argument `name`
/// otherwise.
pub fn float_vector(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let a = v
        .extract::<PyArrayLike1<'_, f64, AllowTypeChange>>()
        .map_err(|_| not_an_array(name, v, "a 1-D array of numbers"))?;
    Ok(a.as_array().to_vec())
}

/// Rows of a 2-D array of floats with `cols` columns from any array-like;
/// a ValueError naming the argument `name` otherwise.
pub fn float_rows(name: &str, v: &Bound<'_, PyAny>, cols: usize) -> PyResult<Vec<Vec<f64>>> {
    let a = v
        .extract::<PyArrayLike2<'_, f64, AllowTypeChange>>()
        .map_err(|_| not_an_array(name, v, &format!("an array of shape (n, {cols})")))?;
    let a = a.as_array();
    if a.ncols() != cols {
        return Err(PyValueError::new_err(format!(
            "{name}: expected an array of shape (n, {cols}), got {:?}",
            a.shape()
        )));
    }
    Ok(a.rows().into_iter().map(|r| r.to_vec()).collect())
}

/// A non-negative index from a Python int; ValueError (not OverflowError)
/// naming the argument `name` for a negative or huge one.
pub fn index(name: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    v.extract::<usize>().map_err(|_| {
        PyValueError::new_err(format!(
            "{name}: expected a non-negative integer index, got {}",
            v.repr().map(|s| s.to_string()).unwrap_or_default()
        ))
    })
}

fn not_an_array(name: &str, v: &Bound<'_, PyAny>, what: &str) -> PyErr {
    let ty = v
        .get_type()
        .name()
        .map(|s| s.to_string())
        .unwrap_or_default();
    PyValueError::new_err(format!("{name}: expected {what}, got {ty}"))
}
