//! States from Python: array-likes whose last axis holds the model's coordinates and whose
//! leading axes, of any shape, count the states. They are checked (shape, finiteness) and laid
//! out state after state, as a batched call reads them.

use crate::errors;
use exo_interface::ModelInfo;
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// An array-like of `f64` (lists, tuples, arrays of any number type).
pub type Input<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// States of one argument: the leading shape, how many, and the values state after state.
pub struct States {
    pub leading: Vec<usize>,
    pub count: usize,
    pub values: Vec<f64>,
}

impl States {
    /// The argument `name`'s states of the model `info` describes: a last axis of its n
    /// coordinates, every value finite.
    pub fn read(name: &str, array: &Input<'_>, info: &ModelInfo) -> PyResult<States> {
        let n = info.coordinates.len();
        let shape = array.shape().to_vec();
        let Some((&last, leading)) = shape.split_last() else {
            return Err(errors::argument(
                name,
                format!(
                    "a number, not an array of the model's {n} coordinates ({}); give shape (..., {n})",
                    info.coordinate_names().join(", ")
                ),
            ));
        };
        if last != n {
            return Err(errors::argument(
                name,
                format!(
                    "shape {shape:?}: the last axis has {last} entries, the model `{}` has {n} coordinates ({})",
                    info.name,
                    info.coordinate_names().join(", ")
                ),
            ));
        }
        let values = values(array)?;
        if let Some(place) = (!crate::batch::all_finite(&values))
            .then(|| values.iter().position(|v| !v.is_finite()))
            .flatten()
        {
            let index = unravel(place, &shape);
            let coordinate = &info.coordinates[place % n.max(1)].name;
            return Err(errors::argument(
                name,
                format!(
                    "{name}{index:?} ({coordinate}) is {}: every value must be finite",
                    values[place]
                ),
            ));
        }
        Ok(States { leading: leading.to_vec(), count: values.len() / n.max(1), values })
    }

    /// These states, or `name`'s error when `other` counts them differently: arguments of one
    /// call hold the same states.
    pub fn matching(self, name: &str, other: &States) -> PyResult<States> {
        if self.leading != other.leading {
            return Err(errors::argument(
                name,
                format!(
                    "leading shape {:?} differs from q's {:?}: every argument holds the same states",
                    self.leading, other.leading
                ),
            ));
        }
        Ok(self)
    }

    /// The `k`-th state.
    pub fn state(&self, k: usize) -> &[f64] {
        let n = self.values.len() / self.count.max(1);
        &self.values[k * n..(k + 1) * n]
    }

    /// The output shape of a result with `trailing` axes per state.
    pub fn shape(&self, trailing: &[usize]) -> Vec<usize> {
        self.leading.iter().chain(trailing).copied().collect()
    }
}

/// An array-like's values in C order. An array whose data is not aligned (one a pickle's
/// out-of-band buffer left at an odd address, as Dask's transport can) is copied first: numpy's
/// copy is aligned, and a view of unaligned data cannot be read in place.
pub fn values(array: &Input<'_>) -> PyResult<Vec<f64>> {
    if !array.is_aligned() {
        let copy: numpy::PyReadonlyArrayDyn<'_, f64> = array.call_method0("copy")?.extract()?;
        return Ok(contiguous(&copy));
    }
    Ok(contiguous(array))
}

/// The values of an aligned array: one copy of its memory when it is C-contiguous (the usual
/// case, and an order of magnitude faster than walking a view of any dimension element by
/// element), else in C order through the view. (numpy's `as_slice` also takes a Fortran-
/// ordered array, whose memory is not in the order of the states.)
fn contiguous(array: &numpy::PyReadonlyArrayDyn<'_, f64>) -> Vec<f64> {
    let mut values = SPARE.with_borrow_mut(Vec::pop).unwrap_or_default();
    values.clear();
    match array.as_slice() {
        Ok(slice) if array.is_c_contiguous() => values.extend_from_slice(slice),
        _ => values.extend(array.as_array().iter().copied()),
    }
    values
}

thread_local! {
    /// Buffers of states read before, handed back when their call ends ([`States`]'s drop):
    /// a fresh buffer of a large batch is memory the system maps and faults in anew at every
    /// call. Calls read their states on the thread that holds the GIL, so a few suffice.
    static SPARE: std::cell::RefCell<Vec<Vec<f64>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// How many buffers [`SPARE`] keeps: one per argument of a call (q, q̇, q̈).
const SPARE_BUFFERS: usize = 3;

impl Drop for States {
    fn drop(&mut self) {
        let values = std::mem::take(&mut self.values);
        SPARE.with_borrow_mut(|spare| {
            if spare.len() < SPARE_BUFFERS {
                spare.push(values);
            }
        });
    }
}

/// The multi-index of the `place`-th element of an array of `shape` in C order.
fn unravel(mut place: usize, shape: &[usize]) -> Vec<usize> {
    let mut index = vec![0; shape.len()];
    for (axis, &extent) in shape.iter().enumerate().rev() {
        index[axis] = place % extent.max(1);
        place /= extent.max(1);
    }
    index
}
