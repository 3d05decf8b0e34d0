//! Lanes as a plain array of four `f64`: [`LaneArray`], for code that is not compiled for
//! AVX2 (the interpreter, whose instructions are dispatched one at a time, so that a vector
//! register would gain nothing), and the representation of a [`Lanes`](super::Lanes) on
//! processors other than x86-64, where the compiler vectorizes the arrays as it can.

use super::LANES;

pub(super) type Vector = [f64; LANES];

#[inline(always)]
pub(super) fn splat(value: f64) -> Vector {
    [value; LANES]
}

#[inline(always)]
pub(super) fn from_array(values: [f64; LANES]) -> Vector {
    values
}

#[inline(always)]
pub(super) fn to_array(vector: Vector) -> [f64; LANES] {
    vector
}

#[inline(always)]
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
pub(super) fn load(values: &[f64; LANES]) -> Vector {
    *values
}

#[inline(always)]
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
pub(super) fn store(out: &mut [f64; LANES], vector: Vector) {
    *out = vector;
}

#[inline(always)]
fn zip(a: Vector, b: Vector, f: impl Fn(f64, f64) -> f64) -> Vector {
    std::array::from_fn(|lane| f(a[lane], b[lane]))
}

#[inline(always)]
pub(super) fn add(a: Vector, b: Vector) -> Vector {
    zip(a, b, |a, b| a + b)
}

#[inline(always)]
pub(super) fn sub(a: Vector, b: Vector) -> Vector {
    zip(a, b, |a, b| a - b)
}

#[inline(always)]
pub(super) fn mul(a: Vector, b: Vector) -> Vector {
    zip(a, b, |a, b| a * b)
}

#[inline(always)]
pub(super) fn div(a: Vector, b: Vector) -> Vector {
    zip(a, b, |a, b| a / b)
}

#[inline(always)]
pub(super) fn neg(a: Vector) -> Vector {
    a.map(|value| -value)
}

#[inline(always)]
pub(super) fn sqrt(a: Vector) -> Vector {
    a.map(f64::sqrt)
}

/// Rows to columns: entry `lane` of row `k` becomes entry `k` of row `lane`.
#[inline(always)]
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
pub(super) fn transpose(rows: [Vector; LANES]) -> [Vector; LANES] {
    std::array::from_fn(|column| std::array::from_fn(|row| rows[row][column]))
}

/// One value for each of [`LANES`] states, as an array: what [`Lanes`](super::Lanes) is for
/// code compiled for AVX2, for any code, with the same methods and the same arithmetic lane
/// by lane as `f64`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct LaneArray(pub [f64; LANES]);

impl LaneArray {
    /// The same value in every lane.
    #[inline(always)]
    pub const fn splat(value: f64) -> LaneArray {
        LaneArray([value; LANES])
    }

    #[inline(always)]
    fn from_vector(vector: Vector) -> LaneArray {
        LaneArray(vector)
    }

    #[inline(always)]
    fn vector(self) -> Vector {
        self.0
    }
}

lane_type!(LaneArray, self);

/// The kernel's sines and cosines of `angles` into the first `angles.len()` places of
/// `sines` and `cosines` (as [`crate::kernel::sin_cos_slice`] for one state), two angles'
/// lanes (the kernel's eight numbers) at a time.
#[inline(always)]
pub fn sin_cos_slice(angles: &[LaneArray], sines: &mut [LaneArray], cosines: &mut [LaneArray]) {
    // Two lanes' worth at a time, the kernel's eight angles, on the stack.
    let chunks = angles.chunks(2).zip(sines.chunks_mut(2)).zip(cosines.chunks_mut(2));
    for ((angles, sines), cosines) in chunks {
        let mut flat = [0.0; 2 * LANES];
        for (slots, angle) in flat.chunks_exact_mut(LANES).zip(angles) {
            slots.copy_from_slice(&angle.0);
        }
        let used = angles.len() * LANES;
        let (mut flat_sines, mut flat_cosines) = ([0.0; 2 * LANES], [0.0; 2 * LANES]);
        crate::kernel::sin_cos_slice(&flat[..used], &mut flat_sines, &mut flat_cosines);
        for (sine, values) in sines.iter_mut().zip(flat_sines.chunks_exact(LANES)) {
            sine.0.copy_from_slice(values);
        }
        for (cosine, values) in cosines.iter_mut().zip(flat_cosines.chunks_exact(LANES)) {
            cosine.0.copy_from_slice(values);
        }
    }
}
