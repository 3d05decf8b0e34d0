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

impl Call<'_> {
    /// Lets a generated `*_into` function write its output straight into the caller's
    /// buffers: `evaluate` gets an R × C matrix and a vector of B entries (a vector output is
    /// a matrix of one row and no vector, a matrix one with no vector). They are the
    /// caller's buffers wherever those are laid out as the output (one buffer with every
    /// entry, or the matrix in the first and the vector in the second); otherwise `evaluate`
    /// writes into arrays of this call's own, which are then copied as
    /// [`Call::write_slices`] copies.
    pub fn write_with<const R: usize, const C: usize, const B: usize>(
        self,
        evaluate: impl FnOnce(&mut [[f64; C]; R], &mut [f64; B]),
    ) {
        let [first, second] = self.out;
        // Arrays of the call's own, made only where the caller's buffers will not do; one call
        // of `evaluate` for both ways, so that its code is there once.
        let mut own: Option<([[f64; C]; R], [f64; B])> = None;
        let (rows, vector) = match in_place::<R, C, B>(first, second) {
            Some(arrays) => arrays,
            None => {
                let (rows, vector) = own.insert(([[0.0; C]; R], [0.0; B]));
                (rows, vector)
            }
        };
        evaluate(rows, vector);
        if let Some((rows, vector)) = &own {
            Call { function: self.function, state: self.state, out: [first, second] }
                .write_slices([rows.as_flattened(), vector]);
        }
    }
}

/// The caller's buffers as an R × C matrix and a vector of B entries, where they are laid out
/// as those ([`Call::write_with`]).
fn in_place<'b, const R: usize, const C: usize, const B: usize>(
    first: &'b mut [f64],
    second: &'b mut [f64],
) -> Option<(&'b mut [[f64; C]; R], &'b mut [f64; B])> {
    let (matrix, vector) = if second.is_empty() {
        first.split_at_mut((R * C).min(first.len()))
    } else {
        (first, second)
    };
    let vector = <&mut [f64; B]>::try_from(vector).ok()?;
    // Rows without entries cannot be cut from a buffer (and take no memory as the call's own).
    if C == 0 {
        return None;
    }
    let (rows, []) = matrix.as_chunks_mut::<C>() else { return None };
    Some((<&mut [[f64; C]; R]>::try_from(rows).ok()?, vector))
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

    /// The buffers after `write_with` of a 2 × 3 matrix and a vector of 2 (entries 1 to 8),
    /// split at `buffers_split`, and whether the function wrote into them directly.
    fn written_with(buffers_split: usize) -> (Vec<f64>, bool) {
        let mut buffers = vec![0.0; 8];
        let (first, second) = buffers.split_at_mut(buffers_split);
        let first_address = first.as_ptr() as usize;
        let mut direct = false;
        Call::new(Function::MassMatrixAndBias, [&[], &[], &[]], [first, second]).write_with(
            |rows: &mut [[f64; 3]; 2], vector: &mut [f64; 2]| {
                direct = rows.as_ptr() as usize == first_address;
                for (k, entry) in rows.as_flattened_mut().iter_mut().chain(vector).enumerate() {
                    *entry = (k + 1) as f64;
                }
            },
        );
        (buffers, direct)
    }

    #[test]
    fn write_with_lands_every_entry_in_place_however_the_buffers_are_split() {
        let entries: Vec<f64> = (1..=8).map(f64::from).collect();
        for buffers_split in 0..=entries.len() {
            let (buffers, direct) = written_with(buffers_split);
            assert_eq!(buffers, entries, "buffers split at {buffers_split}");
            // One buffer with everything, or the matrix then the vector: written in place.
            let laid_out = buffers_split == 8 || buffers_split == 6;
            assert_eq!(direct, laid_out, "buffers split at {buffers_split}");
        }
    }

    #[test]
    fn write_with_a_matrix_without_columns_writes_only_the_vector() {
        let mut buffer = [0.0; 3];
        Call::new(Function::MassMatrixAndBias, [&[], &[], &[]], [&mut buffer, &mut []]).write_with(
            |_: &mut [[f64; 0]; 4], vector: &mut [f64; 3]| {
                *vector = [1.0, 2.0, 3.0];
            },
        );
        assert_eq!(buffer, [1.0, 2.0, 3.0]);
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
