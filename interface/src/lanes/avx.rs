//! A [`Lanes`](super::Lanes)'s four numbers as one AVX register (`__m256d`) on x86-64, and
//! the operations on it: the intrinsics, which the compiler turns into one instruction each
//! where they are inlined into code compiled for AVX2 (the generated modules' batches).
//!
//! Why intrinsics rather than arrays of four: LLVM's SLP vectorizer, which had to rebuild a
//! vector out of each array, gave up on the larger models, whose batches then ran in single
//! numbers at up to 2.5 times one call per state (BENCHMARKS.md, "Many states per call").
//!
//! Every function here is safe to call only where the processor has AVX2. They are private
//! to [`super`], which calls them on the values of a `Lanes` alone, and a `Lanes` is made only
//! through a [`Wide`](super::Wide), which exists only once AVX2 was detected.

use super::LANES;
use core::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_castpd_si256, _mm256_castsi256_pd, _mm256_div_pd,
    _mm256_loadu_pd, _mm256_mul_pd, _mm256_permute2f128_pd, _mm256_set1_epi64x, _mm256_set1_pd,
    _mm256_sqrt_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd,
    _mm256_xor_si256,
};

pub(super) type Vector = __m256d;

// SAFETY (every `unsafe` below): AVX2 is there, by the module's contract; the loads and stores
// read and write arrays of four.

#[inline(always)]
pub(super) fn splat(value: f64) -> Vector {
    unsafe { _mm256_set1_pd(value) }
}

#[inline(always)]
pub(super) fn from_array(values: [f64; LANES]) -> Vector {
    load(&values)
}

#[inline(always)]
pub(super) fn to_array(vector: Vector) -> [f64; LANES] {
    // The same 32 bytes.
    unsafe { std::mem::transmute::<Vector, [f64; LANES]>(vector) }
}

/// Four neighbouring numbers.
#[inline(always)]
pub(super) fn load(values: &[f64; LANES]) -> Vector {
    unsafe { _mm256_loadu_pd(values.as_ptr()) }
}

/// Into four neighbouring numbers.
#[inline(always)]
pub(super) fn store(out: &mut [f64; LANES], vector: Vector) {
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), vector) }
}

#[inline(always)]
pub(super) fn add(a: Vector, b: Vector) -> Vector {
    unsafe { _mm256_add_pd(a, b) }
}

#[inline(always)]
pub(super) fn sub(a: Vector, b: Vector) -> Vector {
    unsafe { _mm256_sub_pd(a, b) }
}

#[inline(always)]
pub(super) fn mul(a: Vector, b: Vector) -> Vector {
    unsafe { _mm256_mul_pd(a, b) }
}

#[inline(always)]
pub(super) fn div(a: Vector, b: Vector) -> Vector {
    unsafe { _mm256_div_pd(a, b) }
}

/// The sign bit flipped, as `-x` does for one `f64` (zeros and NaN included).
#[inline(always)]
pub(super) fn neg(a: Vector) -> Vector {
    unsafe {
        let sign = _mm256_set1_epi64x(i64::MIN);
        _mm256_castsi256_pd(_mm256_xor_si256(_mm256_castpd_si256(a), sign))
    }
}

/// Correctly rounded, as `f64::sqrt`.
#[inline(always)]
pub(super) fn sqrt(a: Vector) -> Vector {
    unsafe { _mm256_sqrt_pd(a) }
}

/// Rows to columns: entry `lane` of row `k` becomes entry `k` of row `lane`. Four states'
/// four neighbouring values become four values' lanes, and back; two shuffles within halves
/// and two across them.
#[inline(always)]
pub(super) fn transpose(rows: [Vector; LANES]) -> [Vector; LANES] {
    unsafe {
        let low_01 = _mm256_unpacklo_pd(rows[0], rows[1]);
        let high_01 = _mm256_unpackhi_pd(rows[0], rows[1]);
        let low_23 = _mm256_unpacklo_pd(rows[2], rows[3]);
        let high_23 = _mm256_unpackhi_pd(rows[2], rows[3]);
        [
            _mm256_permute2f128_pd::<0x20>(low_01, low_23),
            _mm256_permute2f128_pd::<0x20>(high_01, high_23),
            _mm256_permute2f128_pd::<0x31>(low_01, low_23),
            _mm256_permute2f128_pd::<0x31>(high_01, high_23),
        ]
    }
}
