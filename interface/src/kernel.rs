//! The sine–cosine kernel of every model: generated modules call [`sin_cos_batch`] once per
//! function for all its angles, the interpreter calls [`sin_cos_slice`] (the same arithmetic,
//! so the two backends agree to the bit), and the benchmarks' recursive algorithms use it
//! too, so that both sides of the speed comparison evaluate trig the same way.
//!
//! Why not `f64::sin_cos`: it is a call into libm per angle (about 7 ns each here), which the
//! compiler cannot overlap or vectorize. The kernel evaluates all angles of a function at
//! once with straight-line, branch-free arithmetic that the compiler turns into SIMD lanes
//! (SSE2 on any x86-64), at about half the cost. No maintained crate does this on stable Rust
//! for baseline x86-64 at this accuracy: `wide`'s `f64x4::sin_cos` needs SSE4.1 rounding to be
//! fast and measured slower than libm here, and `sleef` needs nightly.
//!
//! The method is fdlibm's (FreeBSD msun `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`; "Developed at
//! SunPro, a Sun Microsystems, Inc. business. Permission to use, copy, modify, and distribute
//! this software is freely granted, provided that this notice is preserved."): the angle is
//! reduced by the nearest multiple k of π/2 with π/2 split into three parts (Cody–Waite), so
//! that the remainder r ∈ [−π/4, π/4] is accurate to an ulp for |angle| ≤ 2²⁰; sin r and
//! cos r are fdlibm's minimax polynomials; k mod 4 selects and signs them. Angles beyond 2²⁰
//! rad, infinities and NaN make the whole batch fall back to `f64::sin_cos`.

// fdlibm's constants. π/2 in three parts of 33, 33 and 53 bits: k·part is exact for |k| < 2²⁰.
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_3: f64 = 2.0222662487111665e-21;
// 1.5·2⁵²: adding it rounds to an integer, which then sits in the low mantissa bits.
const ROUND: f64 = 6755399441055744.0;
/// The largest angle the reduction is accurate for.
const LIMIT: f64 = 1048576.0;
const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-6;
const S5: f64 = -2.5050760253406863e-8;
const S6: f64 = 1.58969099521155e-10;
const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-5;
const C4: f64 = -2.7557314351390663e-7;
const C5: f64 = 2.087572321298175e-9;
const C6: f64 = -1.1359647557788195e-11;

/// fdlibm's sine and cosine of eight angles within the range.
#[inline(always)]
fn sin_cos_8(angles: [f64; 8]) -> ([f64; 8], [f64; 8]) {
    let mut sines = [0.0; 8];
    let mut cosines = [0.0; 8];
    for ((angle, sine), cosine) in angles.iter().zip(&mut sines).zip(&mut cosines) {
        let shifted = angle * std::f64::consts::FRAC_2_PI + ROUND;
        let k = shifted - ROUND;
        let quadrant = shifted.to_bits();
        let r = ((angle - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
        let z = r * r;
        let sin_r = r + z * r * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
        let half = 0.5 * z;
        let w = 1.0 - half;
        let tail = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
        let cos_r = w + (((1.0 - w) - half) + tail);
        // Odd quadrants swap sine and cosine; quadrants 2, 3 negate the sine, 1, 2 the
        // cosine.
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let (sin_bits, cos_bits) = (sin_r.to_bits(), cos_r.to_bits());
        let sine_bits = (sin_bits & !swap) | (cos_bits & swap);
        let cosine_bits = (cos_bits & !swap) | (sin_bits & swap);
        *sine = f64::from_bits(sine_bits ^ ((quadrant & 2) << 62));
        *cosine = f64::from_bits(cosine_bits ^ ((quadrant.wrapping_add(1) & 2) << 62));
    }
    (sines, cosines)
}

/// The sines and the cosines of `angles`, within about an ulp of `f64::sin_cos` (a zero
/// result may differ in sign: sin(−0) is +0 here).
///
/// All angles are evaluated together by the same branch-free arithmetic, which the compiler
/// vectorizes (fdlibm's reduction and polynomials); a batch with an angle beyond 2²⁰ rad or
/// not finite is computed by `f64::sin_cos` instead.
#[inline(always)]
pub fn sin_cos_batch<const K: usize>(angles: [f64; K]) -> ([f64; K], [f64; K]) {
    let mut sines = [0.0; K];
    let mut cosines = [0.0; K];
    sin_cos_slice(&angles, &mut sines, &mut cosines);
    (sines, cosines)
}

/// [`sin_cos_batch`] for any number of angles: the sines and cosines of `angles` into the
/// first `angles.len()` places of `sines` and `cosines`.
#[inline(always)]
pub fn sin_cos_slice(angles: &[f64], sines: &mut [f64], cosines: &mut [f64]) {
    let count = angles.len().min(sines.len()).min(cosines.len());
    let (angles, sines, cosines) = (&angles[..count], &mut sines[..count], &mut cosines[..count]);
    let in_range = angles.iter().fold(true, |all, angle| all & (angle.abs() <= LIMIT));
    if !in_range {
        for ((angle, sine), cosine) in angles.iter().zip(sines.iter_mut()).zip(cosines.iter_mut()) {
            (*sine, *cosine) = angle.sin_cos();
        }
        return;
    }
    // Eight at a time, a fixed shape the compiler vectorizes and interleaves the same way for
    // every count (four measured up to 1.6 times slower for some); the lanes are read
    // straight from the angles, so that no scalar store feeds a vector load.
    let chunks = angles.chunks_exact(8).zip(sines.chunks_exact_mut(8));
    for ((angles, sines), cosines) in chunks.zip(cosines.chunks_exact_mut(8)) {
        let eight = std::array::from_fn(|lane| angles[lane]);
        let (eight_sines, eight_cosines) = sin_cos_8(eight);
        sines.copy_from_slice(&eight_sines);
        cosines.copy_from_slice(&eight_cosines);
    }
    let done = count - count % 8;
    if done == count {
        return;
    }
    // The last angles padded with zeros, copied rather than built lane by lane: code
    // compiled for AVX2 kept a generic array builder here as a call.
    let mut rest = [0.0; 8];
    rest[..count - done].copy_from_slice(&angles[done..]);
    let (rest_sines, rest_cosines) = sin_cos_8(rest);
    let rest = rest_sines.iter().zip(&rest_cosines);
    for ((sine, cosine), (s, c)) in sines[done..].iter_mut().zip(&mut cosines[done..]).zip(rest) {
        (*sine, *cosine) = (*s, *c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest difference from `f64::sin_cos`, in units of f64::EPSILON relative to the
    /// larger of the value and 2⁻²⁰ (near a zero of sin or cos the absolute error counts).
    fn worst_error<const K: usize>(angles: [f64; K]) -> f64 {
        let (sines, cosines) = sin_cos_batch(angles);
        let mut worst = 0.0f64;
        for ((angle, sine), cosine) in angles.iter().zip(sines).zip(cosines) {
            let (expected_sine, expected_cosine) = angle.sin_cos();
            for (got, expected) in [(sine, expected_sine), (cosine, expected_cosine)] {
                let scale = expected.abs().max(1.0 / 1048576.0) * f64::EPSILON;
                worst = worst.max((got - expected).abs() / scale);
            }
        }
        worst
    }

    #[test]
    fn kernel_agrees_with_libm_to_an_ulp_over_the_range() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut worst = 0.0f64;
        for scale in [1e-9, 1e-3, 0.7, 3.2, 10.0, 100.0, 1e4, 1048576.0] {
            for _ in 0..20_000 {
                let angles: [f64; 7] = std::array::from_fn(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
                });
                worst = worst.max(worst_error(angles));
            }
        }
        assert!(worst <= 2.0, "{worst} ulp");
    }

    #[test]
    fn quadrant_boundaries_and_tiny_angles_are_within_an_ulp() {
        let quarter = std::f64::consts::FRAC_PI_2;
        let angles: [f64; 9] = [
            0.0,
            -0.0,
            quarter,
            -quarter,
            2.0 * quarter,
            3.0 * quarter,
            -5.0 * quarter,
            1e-300,
            7.5,
        ];
        assert!(worst_error(angles) <= 2.0);
    }

    #[test]
    fn out_of_range_and_non_finite_angles_fall_back_to_libm() {
        let angles = [0.5, 1e7, f64::INFINITY, f64::NAN, -3e300];
        let (sines, cosines) = sin_cos_batch(angles);
        for ((angle, sine), cosine) in angles.iter().zip(sines).zip(cosines) {
            let (s, c) = angle.sin_cos();
            assert!(sine.to_bits() == s.to_bits() && cosine.to_bits() == c.to_bits(), "{angle}");
        }
    }
}
