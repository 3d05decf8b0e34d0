//! The sine–cosine kernel of the generated code, as Rust source: the emitter copies the
//! function below into every generated module that needs it (`emit/kernel.rs`), and the
//! benchmarks' recursive algorithms include this file, so that both sides of the speed
//! comparison evaluate trig the same way.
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

/// The sines and the cosines of `angles`, within about an ulp of `f64::sin_cos` (a zero
/// result may differ in sign: sin(−0) is +0 here).
///
/// All angles are evaluated together by the same branch-free arithmetic, which the compiler
/// vectorizes (fdlibm's reduction and polynomials); a batch with an angle beyond 2²⁰ rad or
/// not finite is computed by `f64::sin_cos` instead.
#[inline(always)]
pub fn sin_cos_batch<const K: usize>(angles: [f64; K]) -> ([f64; K], [f64; K]) {
    // π/2 in three parts of 33, 33 and 53 bits: k·part is exact for |k| < 2²⁰.
    const PIO2_1: f64 = 1.5707963267341256;
    const PIO2_2: f64 = 6.077100506303966e-11;
    const PIO2_3: f64 = 2.0222662487111665e-21;
    // 1.5·2⁵²: adding it rounds to an integer, which then sits in the low mantissa bits.
    const ROUND: f64 = 6755399441055744.0;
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
    let mut sines = [0.0; K];
    let mut cosines = [0.0; K];
    let in_range = angles.iter().fold(true, |all, angle| all & (angle.abs() <= LIMIT));
    if !in_range {
        for ((angle, sine), cosine) in angles.iter().zip(&mut sines).zip(&mut cosines) {
            (*sine, *cosine) = angle.sin_cos();
        }
        return (sines, cosines);
    }
    // Eight at a time, a fixed shape the compiler vectorizes and interleaves the same way for
    // every K (four measured up to 1.6 times slower for some K); the lanes are read straight
    // from the angles, so that no scalar store feeds a vector load.
    let chunks = angles.chunks_exact(8).zip(sines.chunks_exact_mut(8));
    for ((angles, sines), cosines) in chunks.zip(cosines.chunks_exact_mut(8)) {
        let eight = std::array::from_fn(|lane| angles[lane]);
        let (eight_sines, eight_cosines) = sin_cos_8(eight);
        sines.copy_from_slice(&eight_sines);
        cosines.copy_from_slice(&eight_cosines);
    }
    let done = K - K % 8;
    let rest = std::array::from_fn(|lane| angles.get(done + lane).map_or(0.0, |angle| *angle));
    let (rest_sines, rest_cosines) = sin_cos_8(rest);
    let rest = rest_sines.iter().zip(&rest_cosines);
    for ((sine, cosine), (s, c)) in sines[done..].iter_mut().zip(&mut cosines[done..]).zip(rest) {
        (*sine, *cosine) = (*s, *c);
    }
    (sines, cosines)
}
