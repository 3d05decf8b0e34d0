//! One function of a model over many states, written into the caller's arrays: the states
//! split into chunks evaluated in parallel (rayon), each chunk one batched call
//! (`Model::evaluate_batch`, which runs the generated lanes code where the model has it), and
//! every value checked to be finite. A function with several outputs (M and h) is evaluated
//! into one chunk-sized scratch per thread and copied apart; a batch of one chunk or less runs
//! on the calling thread, so that a single state pays no hand-over.

use crate::errors;
use exo_interface::{Function, Model};
use rayon::prelude::*;
use std::ops::Range;

/// States per parallel chunk: large enough that a chunk's work outweighs handing it to a
/// thread, a multiple of the widest lanes.
pub const CHUNK: usize = 1024;

thread_local! {
    /// A chunk's whole results, before they are copied apart: kept by each thread from call to
    /// call, so that a call allocates only its results (a fresh scratch of a chunk's size is
    /// memory the system maps and faults in anew every time).
    static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// One output of a batch: the values `range` of each state's result, state after state.
pub struct Part<'a> {
    pub range: Range<usize>,
    pub out: &'a mut [f64],
}

/// `function` at `count` states (`states` as `evaluate_batch` reads them: q, q̇, q̈, each n per
/// state or empty), `size` values per state, into `parts`. `what` names the result in the
/// error for a value that is not finite.
pub fn evaluate(
    model: &dyn Model,
    function: Function,
    states: [&[f64]; 3],
    (count, size): (usize, usize),
    parts: Vec<Part<'_>>,
    what: &str,
) -> Result<(), BatchError> {
    let parts: Vec<Part<'_>> = parts.into_iter().filter(|part| !part.range.is_empty()).collect();
    if count == 0 || parts.is_empty() {
        return Ok(());
    }
    let ranges: Vec<Range<usize>> = parts.iter().map(|part| part.range.clone()).collect();
    let chunks = count.div_ceil(CHUNK);
    let mut per_chunk: Vec<Vec<&mut [f64]>> = (0..chunks).map(|_| Vec::new()).collect();
    for part in parts {
        let width = part.range.len();
        for (chunk, slice) in part.out.chunks_mut(CHUNK * width).enumerate() {
            per_chunk[chunk].push(slice);
        }
    }
    let whole = ranges.len() == 1 && ranges[0] == (0..size);
    let n = model.info().coordinates.len();
    let run = |chunk: usize, mut outs: Vec<&mut [f64]>| {
        let first = chunk * CHUNK;
        let last = count.min(first + CHUNK);
        let states = states.map(|s| if s.is_empty() { s } else { &s[first * n..last * n] });
        if whole {
            model.evaluate_batch(function, states, outs[0]).map_err(BatchError::Model)?;
        } else {
            SCRATCH.with_borrow_mut(|scratch| {
                scratch.resize((last - first) * size, 0.0);
                model.evaluate_batch(function, states, scratch).map_err(BatchError::Model)?;
                for (out, range) in outs.iter_mut().zip(&ranges) {
                    let values = scratch.chunks_exact(size).map(|state| &state[range.clone()]);
                    for (to, from) in out.chunks_exact_mut(range.len()).zip(values) {
                        to.copy_from_slice(from);
                    }
                }
                Ok(())
            })?;
        }
        for (out, range) in outs.iter().zip(&ranges) {
            if !all_finite(out) {
                let place = out.iter().position(|v| !v.is_finite()).unwrap_or_default();
                let state = first + place / range.len();
                return Err(BatchError::NotFinite { what: what.to_string(), state });
            }
        }
        Ok(())
    };
    if chunks == 1 {
        return run(0, per_chunk.pop().unwrap_or_default());
    }
    crate::threads::in_pool(|| {
        per_chunk.into_par_iter().enumerate().try_for_each(|(chunk, outs)| run(chunk, outs))
    })
}

/// Whether every value is finite, at a fraction of the cost of testing them one by one: 0·v
/// is 0 for a finite v and NaN for an infinite or NaN one, and eight independent sums of it
/// vectorize (one running sum, or a test per value with its early exit, do not).
pub fn all_finite(values: &[f64]) -> bool {
    let mut sums = [0.0_f64; 8];
    let blocks = values.chunks_exact(8);
    let rest: f64 = blocks.remainder().iter().map(|v| v * 0.0).sum();
    for block in blocks {
        for (sum, v) in sums.iter_mut().zip(block) {
            *sum += v * 0.0;
        }
    }
    sums.iter().sum::<f64>() + rest == 0.0
}

/// Why a batch was not evaluated.
pub enum BatchError {
    Model(exo_interface::ModelError),
    /// The result at the `state`-th state (in C order over the leading axes) is not finite.
    NotFinite {
        what: String,
        state: usize,
    },
}

impl From<BatchError> for pyo3::PyErr {
    fn from(error: BatchError) -> pyo3::PyErr {
        match error {
            BatchError::Model(error) => errors::model(error),
            BatchError::NotFinite { what, state } => errors::model(format!(
                "{what} is not finite at state {state} (counting the leading axes in C order): a singular pose, or values too large for the model"
            )),
        }
    }
}
