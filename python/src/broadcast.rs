//! numpy broadcasting of the array arguments, and numpy arrays out.
//!
//! The shape of the result follows numpy's rules (align trailing axes; each axis of an argument is
//! the result's or 1). An argument of one element is kept as that number; the others are copied
//! once, in C order, so that the work runs without the GIL on plain slices.
//!
//! Memory: before anything is copied or computed, the result's elements (a product that may
//! overflow) times [`BYTES_PER_ELEMENT`] plus 8 bytes per copied argument is checked against
//! [`memory_limit`], half the physical memory; a larger result raises `MemoryError` naming the shape
//! (a broadcast of `(100000, 1)` against `(1, 100000)`: 1e10 elements, 5.3 TB), so the interpreter is
//! never aborted by a failed allocation.
//!
//! Every array argument arrives through [`Aligned`] (or [`F64Arg`]): numpy may hand over an array
//! whose data are not aligned to its item size (a view at an odd byte offset, a buffer received from
//! another process by dask or multiprocessing), which an ndarray view refuses (it panics); such an
//! array is copied once (`ndarray.copy()`, aligned), so any input numpy accepts is read.

use crate::errors::{janus_error, value_error};
use numpy::ndarray::{ArrayD, ArrayViewD, Dimension, IxDyn};
use numpy::{
    AllowTypeChange, Element, PyArray, PyArrayDyn, PyArrayLikeDyn, PyArrayMethods, PyReadonlyArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::Borrowed;
use std::ops::Deref;

/// A numpy array argument of item `T` and dimension `D` (the exact dtype, as `PyReadonlyArray`
/// extracts it) whose data are aligned: an unaligned one is copied.
pub struct Aligned<'py, T: Element, D: Dimension>(PyReadonlyArray<'py, T, D>);

impl<'py, T: Element, D: Dimension> Aligned<'py, T, D> {
    /// `a` itself if its data are aligned, else an aligned copy.
    fn new(a: PyReadonlyArray<'py, T, D>) -> PyResult<Self> {
        if a.is_aligned() {
            return Ok(Self(a));
        }
        let copy = a
            .as_any()
            .call_method0("copy")?
            .cast_into::<PyArray<T, D>>()?;
        let ro = copy
            .try_readonly()
            .map_err(|e| janus_error(format!("internal: aligned copy of an argument: {e}")))?;
        Ok(Self(ro))
    }
}

impl<'a, 'py, T: Element + 'a, D: Dimension + 'a> FromPyObject<'a, 'py> for Aligned<'py, T, D> {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        Self::new(obj.extract::<PyReadonlyArray<'py, T, D>>()?)
    }
}

impl<'py, T: Element, D: Dimension> Deref for Aligned<'py, T, D> {
    type Target = PyReadonlyArray<'py, T, D>;

    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// An `f64` argument converted by `numpy.asarray(x, dtype=float64)`, with aligned data.
pub struct F64Arg<'py>(Aligned<'py, f64, IxDyn>);

impl<'a, 'py> FromPyObject<'a, 'py> for F64Arg<'py> {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        let a = obj.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()?;
        Ok(Self(Aligned::new((*a).clone())?))
    }
}

impl<'py> Deref for F64Arg<'py> {
    type Target = PyReadonlyArray<'py, f64, IxDyn>;

    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// One broadcast argument: a single number or its values in C order over the broadcast shape.
#[derive(Debug, Clone)]
pub enum Column {
    /// One element, shared by every result element.
    Scalar(f64),
    /// One value per result element.
    Full(Vec<f64>),
}

impl Column {
    /// The value for result element `i`.
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Column::Scalar(v) => *v,
            Column::Full(v) => v[i],
        }
    }
}

/// The broadcast shape of `shapes` (numpy's rules), or `ValueError` naming the arguments.
pub fn broadcast_shape(names: &[&str], shapes: &[Vec<usize>]) -> PyResult<Vec<usize>> {
    let ndim = shapes.iter().map(Vec::len).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    for (k, slot) in out.iter_mut().enumerate() {
        for s in shapes {
            let Some(axis) = (k + s.len()).checked_sub(ndim) else {
                continue;
            };
            let n = s[axis];
            if n != 1 {
                if *slot != 1 && *slot != n {
                    let list: Vec<String> = names
                        .iter()
                        .zip(shapes)
                        .map(|(name, s)| format!("{name} {s:?}"))
                        .collect();
                    return Err(value_error(format!(
                        "shape mismatch: the arguments cannot be broadcast to a single shape: {}",
                        list.join(", ")
                    )));
                }
                *slot = n;
            }
        }
    }
    Ok(out)
}

/// Bytes a broadcasting function holds per result element besides its copied arguments: the
/// element's `Result` (a value or the crates' error), the values gathered from it, and the output
/// arrays (up to six), with room to spare.
pub const BYTES_PER_ELEMENT: u64 = 512;

/// The limit where the physical memory is unknown (not Linux): 8 GB.
const FALLBACK_LIMIT: u64 = 8_000_000_000;

/// The most bytes a broadcast result may need: half the physical memory (`MemTotal` of
/// `/proc/meminfo`), or 8 GB where that cannot be read.
pub fn memory_limit() -> u64 {
    let total_kb = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            text.lines()
                .find_map(|l| l.strip_prefix("MemTotal:"))
                .and_then(|rest| {
                    rest.trim()
                        .trim_end_matches("kB")
                        .trim()
                        .parse::<u64>()
                        .ok()
                })
        });
    match total_kb {
        Some(kb) if kb > 0 => kb.saturating_mul(1024) / 2,
        _ => FALLBACK_LIMIT,
    }
}

/// `MemoryError` unless the result of `shape`, with `copied` arguments copied per element, fits
/// [`memory_limit`] (see the module doc).
pub fn check_result_memory(shape: &[usize], copied: usize) -> PyResult<()> {
    let elements = shape.iter().try_fold(1u64, |n, &k| n.checked_mul(k as u64));
    let per_element = BYTES_PER_ELEMENT + 8 * copied as u64;
    let bytes = elements.and_then(|n| n.checked_mul(per_element));
    let limit = memory_limit();
    match (elements, bytes) {
        (Some(_), Some(b)) if b <= limit => Ok(()),
        _ => {
            let count = elements.map_or_else(|| "more than 2^64".to_string(), |n| format!("{n}"));
            let need = bytes.map_or_else(
                || "more than 1.8e10 GB".to_string(),
                |b| format!("{:.3} GB", b as f64 / 1e9),
            );
            Err(PyMemoryError::new_err(format!(
                "the broadcast result of shape {shape:?} has {count} elements and needs an \
                 estimated {need}, above the limit of {:.3} GB (half the physical memory): \
                 compute it in smaller blocks",
                limit as f64 / 1e9
            )))
        }
    }
}

/// Broadcast the named arguments together: the shape and one [`Column`] per argument, after
/// [`check_result_memory`].
pub fn broadcast(args: &[(&str, ArrayViewD<'_, f64>)]) -> PyResult<(Vec<usize>, Vec<Column>)> {
    let names: Vec<&str> = args.iter().map(|a| a.0).collect();
    let shapes: Vec<Vec<usize>> = args.iter().map(|a| a.1.shape().to_vec()).collect();
    let shape = broadcast_shape(&names, &shapes)?;
    let copied = args.iter().filter(|a| a.1.len() != 1).count();
    check_result_memory(&shape, copied)?;
    let mut cols = Vec::with_capacity(args.len());
    for (name, view) in args {
        if view.len() == 1 {
            cols.push(Column::Scalar(
                view.iter().copied().next().unwrap_or(f64::NAN),
            ));
            continue;
        }
        let b = view.broadcast(IxDyn(&shape)).ok_or_else(|| {
            value_error(format!(
                "{name} of shape {:?} does not broadcast to {shape:?}",
                view.shape()
            ))
        })?;
        cols.push(Column::Full(b.iter().copied().collect()));
    }
    Ok((shape, cols))
}

/// A numpy array of `shape` holding `values` (C order).
pub fn to_array<'py, T: Element>(
    py: Python<'py>,
    shape: &[usize],
    values: Vec<T>,
) -> PyResult<Bound<'py, PyArrayDyn<T>>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), values)
        .map_err(|e| janus_error(format!("internal: result shape {shape:?}: {e}")))?;
    Ok(PyArray::from_owned_array(py, a))
}

/// The multi-index of flat C-order element `i` of `shape`, for error messages.
pub fn index_of(shape: &[usize], mut i: usize) -> Vec<usize> {
    let mut idx = vec![0; shape.len()];
    for (k, &n) in shape.iter().enumerate().rev() {
        if n > 0 {
            idx[k] = i % n;
            i /= n;
        }
    }
    idx
}

/// "" for a 0-d result, else " at index (i, j)".
pub fn at_index(shape: &[usize], i: usize) -> String {
    if shape.is_empty() {
        String::new()
    } else {
        let idx: Vec<String> = index_of(shape, i).iter().map(usize::to_string).collect();
        format!(" at index ({})", idx.join(", "))
    }
}
