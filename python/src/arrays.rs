//! numpy batches in and out, and the program's errors as Python exceptions.

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The program's error as a `ValueError` with its message (which names the file, key or value).
pub fn to_py(e: reachrl::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A `(rows, cols)` float32 array as a row-major slice, checking the column count.
pub fn rows<'a>(a: &'a PyReadonlyArray2<'_, f32>, what: &str, cols: usize) -> PyResult<(&'a [f32], usize)> {
    let shape = a.shape();
    if shape[1] != cols {
        return Err(PyValueError::new_err(format!("{what}: shape {shape:?}, expected (n, {cols})")));
    }
    let data =
        a.as_slice().map_err(|_| PyValueError::new_err(format!("{what}: a C-contiguous float32 array is needed")))?;
    Ok((data, shape[0]))
}

/// Checks that several batches have the same number of rows.
pub fn same_rows(counts: &[(&str, usize)]) -> PyResult<usize> {
    let n = counts[0].1;
    if let Some((what, m)) = counts.iter().find(|(_, m)| *m != n) {
        return Err(PyValueError::new_err(format!("{what}: {m} rows, but {} has {n}", counts[0].0)));
    }
    Ok(n)
}

/// A row-major `Vec` as an array of `shape`.
pub fn array<'py, T: numpy::Element>(py: Python<'py>, data: Vec<T>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, data).reshape(shape)?.into_any())
}

/// Column-major `(k, n)` struct-of-arrays data (the environments' state layout) as an `(n, k)`
/// array.
pub fn transposed<'py>(py: Python<'py>, soa: &[f32], k: usize, n: usize) -> PyResult<Bound<'py, PyAny>> {
    let mut out = vec![0.0; soa.len()];
    for j in 0..k {
        for e in 0..n {
            out[e * k + j] = soa[j * n + e];
        }
    }
    array(py, out, &[n, k])
}
