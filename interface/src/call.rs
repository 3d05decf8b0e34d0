//! One checked evaluation, as a backend receives it: the interface has checked the state
//! arrays and the output buffers against the model before a [`Call`] exists, and only this
//! crate can make one, so a backend never sees an array of the wrong length.

use crate::function::Function;

/// A function to evaluate at a state, and where its entries go.
pub struct Call<'a> {
    function: Function,
    state: [&'a [f64]; 3],
    out: [&'a mut [f64]; 2],
}

impl<'a> Call<'a> {
    /// Made by [`Model`](crate::Model)'s checked methods only: every array the function
    /// reads has the model's length (one it does not read may be empty), and the buffers
    /// together have the function's [`output_len`](crate::ModelInfo::output_len).
    pub(crate) fn new(function: Function, state: [&'a [f64]; 3], out: [&'a mut [f64]; 2]) -> Self {
        Call { function, state, out }
    }

    pub fn function(&self) -> Function {
        self.function
    }

    /// q, q̇ and q̈; an array the function does not read may be empty.
    pub fn state(&self) -> [&'a [f64]; 3] {
        self.state
    }

    /// Writes the function's entries in order from `entry(k)`, the k-th entry: a matrix row
    /// by row, a system its matrix and then its right-hand side (into the second buffer
    /// where the caller gave two).
    pub fn write_each(self, mut entry: impl FnMut(usize) -> f64) {
        let [first, second] = self.out;
        let split = first.len();
        for (k, slot) in first.iter_mut().enumerate() {
            *slot = entry(k);
        }
        for (k, slot) in second.iter_mut().enumerate() {
            *slot = entry(split + k);
        }
    }

    /// Writes the entries of `parts`, one after the other, as [`Call::write_each`] orders
    /// them, by copying slices: a generated function's matrix and right-hand side land in
    /// the caller's buffers in at most four copies.
    pub fn write_slices(self, parts: [&[f64]; 2]) {
        let [first, second] = self.out;
        let mut offset = 0;
        for part in parts {
            copy_at(first, second, offset, part);
            offset += part.len();
        }
    }
}

/// Copies `part` to entry `offset` onwards of `first` followed by `second`, as much as fits.
fn copy_at(first: &mut [f64], second: &mut [f64], offset: usize, part: &[f64]) {
    let split = first.len();
    let in_first = split.saturating_sub(offset).min(part.len());
    first[offset.min(split)..][..in_first].copy_from_slice(&part[..in_first]);
    let rest = &part[in_first..];
    let start = (offset + in_first).saturating_sub(split).min(second.len());
    let fits = (second.len() - start).min(rest.len());
    second[start..][..fits].copy_from_slice(&rest[..fits]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The buffers after writing `entries`, split at `parts_split` into the two parts and
    /// at `buffers_split` into the two buffers, by `write_slices` and by `write_each`.
    fn both_ways(entries: &[f64], parts_split: usize, buffers_split: usize) -> [Vec<f64>; 2] {
        let mut by_slices = vec![0.0; entries.len()];
        let (first, second) = by_slices.split_at_mut(buffers_split);
        let (head, tail) = entries.split_at(parts_split);
        Call::new(Function::MassMatrix, [&[], &[], &[]], [first, second])
            .write_slices([head, tail]);
        let mut by_entry = vec![0.0; entries.len()];
        let (first, second) = by_entry.split_at_mut(buffers_split);
        Call::new(Function::MassMatrix, [&[], &[], &[]], [first, second])
            .write_each(|k| entries[k]);
        [by_slices, by_entry]
    }

    #[test]
    fn slices_land_where_entries_do_however_parts_and_buffers_are_split() {
        let entries: Vec<f64> = (1..=6).map(f64::from).collect();
        for parts_split in 0..=entries.len() {
            for buffers_split in 0..=entries.len() {
                let [by_slices, by_entry] = both_ways(&entries, parts_split, buffers_split);
                assert_eq!(by_slices, entries, "parts {parts_split}, buffers {buffers_split}");
                assert_eq!(by_entry, entries, "parts {parts_split}, buffers {buffers_split}");
            }
        }
    }
}
