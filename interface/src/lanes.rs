//! Several states at once: [`Lanes`], one `f64` per state, which generated code computes
//! with exactly as it computes with `f64`, so that the compiler vectorizes across states
//! (structure of arrays: each coordinate of [`LANES`] states side by side).
//!
//! A generated module's `*_lanes` functions take `[Lanes; N]` arrays and return the same
//! shapes as their one-state versions with `Lanes` for `f64`; [`gather`] and [`scatter`]
//! turn a batch of states laid out state after state into lanes and back, which is how
//! [`crate::Model::evaluate_batch`] runs them. Every lane is computed by the same
//! arithmetic as the one-state function, in the same order, so each state's result is the
//! same to the bit, the sine–cosine kernel's included ([`sin_cos_batch`]) while the angles
//! are within its range (2²⁰ rad; beyond it, the numbers computed in one pass with such an
//! angle take libm's, within an ulp). The generated modules compile their lanes code for
//! AVX2 and run it where [`has_wide_registers`] says the processor has it.

use crate::compiled::Values;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// How many states a [`Lanes`] holds: four `f64`, one AVX register or two SSE2 ones.
pub const LANES: usize = 4;

/// Whether this processor runs the generated modules' lanes code: on x86-64, whether it has
/// AVX2, which that code is compiled for (a [`Lanes`] in one 256-bit register); elsewhere
/// always. With baseline x86-64's 128-bit registers alone, four states at once take as many
/// instructions per state as one state does, since the compiler already pairs a one-state
/// function's operations (1.2 times the one-state call's time with the lanes in pairs of
/// registers, measured), so a processor without AVX2 evaluates a batch state by state.
/// The answer is looked up once and kept.
#[inline]
pub fn has_wide_registers() -> bool {
    #[cfg(target_arch = "x86_64")]
    let wide = std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let wide = true;
    wide
}

/// One value for each of [`LANES`] states.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    /// The same value in every lane (a parameter or a constant).
    #[inline(always)]
    pub const fn splat(value: f64) -> Lanes {
        Lanes([value; LANES])
    }

    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Lanes {
        Lanes(self.0.map(f))
    }

    #[inline(always)]
    pub fn sqrt(self) -> Lanes {
        self.map(f64::sqrt)
    }

    #[inline(always)]
    pub fn ln(self) -> Lanes {
        self.map(f64::ln)
    }

    #[inline(always)]
    pub fn powi(self, power: i32) -> Lanes {
        self.map(|value| value.powi(power))
    }

    #[inline(always)]
    pub fn powf(self, exponent: impl Into<Lanes>) -> Lanes {
        let exponent = exponent.into();
        Lanes(std::array::from_fn(|lane| self.0[lane].powf(exponent.0[lane])))
    }

    /// libm's sine of every lane, as `f64::sin` of one state (the kernel is for the angles
    /// a function reads, [`sin_cos_batch`]).
    #[inline(always)]
    pub fn sin(self) -> Lanes {
        self.map(f64::sin)
    }

    /// libm's cosine of every lane, as `f64::cos`.
    #[inline(always)]
    pub fn cos(self) -> Lanes {
        self.map(f64::cos)
    }

    /// libm's sine and cosine of every lane, as `f64::sin_cos`.
    #[inline(always)]
    pub fn sin_cos(self) -> (Lanes, Lanes) {
        (self.sin(), self.cos())
    }
}

impl From<f64> for Lanes {
    #[inline(always)]
    fn from(value: f64) -> Lanes {
        Lanes::splat(value)
    }
}

/// The four operators with `Lanes` or `f64` on either side (a generated expression mixes
/// states and parameters).
macro_rules! operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: Lanes) -> Lanes {
                Lanes(std::array::from_fn(|lane| self.0[lane] $op other.0[lane]))
            }
        }

        impl $trait<f64> for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: f64) -> Lanes {
                self.map(|value| value $op other)
            }
        }

        impl $trait<Lanes> for f64 {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: Lanes) -> Lanes {
                other.map(|value| self $op value)
            }
        }
    };
}

operator!(Add, add, +);
operator!(Sub, sub, -);
operator!(Mul, mul, *);
operator!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        self.map(|value| -value)
    }
}

/// The sines and cosines of `angles`, every lane of every angle in one pass of the kernel
/// ([`crate::kernel::sin_cos_slice`]): the same values as the one-state functions get. (The
/// angles are flattened into one array on the stack, which their count being known allows;
/// going through [`sin_cos_slice`]'s runs of two made the whole batch 10–20 % slower.)
#[inline(always)]
pub fn sin_cos_batch<const K: usize>(angles: [Lanes; K]) -> ([Lanes; K], [Lanes; K]) {
    let flat: [[f64; LANES]; K] = angles.map(|angle| angle.0);
    let mut sines = [[0.0; LANES]; K];
    let mut cosines = [[0.0; LANES]; K];
    crate::kernel::sin_cos_slice(
        flat.as_flattened(),
        sines.as_flattened_mut(),
        cosines.as_flattened_mut(),
    );
    (sines.map(Lanes), cosines.map(Lanes))
}

/// The kernel's sines and cosines of `angles` into the first `angles.len()` places of
/// `sines` and `cosines` (as [`crate::kernel::sin_cos_slice`] for one state), two angles'
/// lanes (the kernel's eight numbers) at a time.
#[inline(always)]
pub fn sin_cos_slice(angles: &[Lanes], sines: &mut [Lanes], cosines: &mut [Lanes]) {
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

/// A batch of `count` states of `n` values each, cut into runs of at most [`LANES`]: each
/// run's number of states, its part of each state array (an empty array stays empty) and
/// its part of `out`, which holds each state's output in turn. How every backend with code
/// for several states at once walks a batch.
pub fn runs<'a>(
    count: usize,
    n: usize,
    states: [&'a [f64]; 3],
    out: &'a mut [f64],
) -> impl Iterator<Item = (usize, [&'a [f64]; 3], &'a mut [f64])> {
    let size = out.len() / count.max(1);
    out.chunks_mut((LANES * size).max(1)).enumerate().map(move |(run, out)| {
        let first = run * LANES;
        let in_run = (count - first).min(LANES);
        (in_run, crate::model::states_in(states, first * n, (first + in_run) * n), out)
    })
}

/// `N` values of [`LANES`] states, from `states`: the states one after another, `N` values
/// each (the first `LANES · N` entries are read; lanes past the end of a shorter slice are
/// zeros).
#[inline]
pub fn gather<const N: usize>(states: &[f64]) -> [Lanes; N] {
    // A whole batch: each value's four lanes read at fixed strides, which the compiler turns
    // into a few shuffles (state by state, a loop over the lane, it could not).
    if let Some(states) = states.get(..LANES * N) {
        return std::array::from_fn(|index| {
            Lanes(std::array::from_fn(|lane| states[lane * N + index]))
        });
    }
    let mut lanes = [Lanes::splat(0.0); N];
    for (lane, state) in states.chunks_exact(N).take(LANES).enumerate() {
        for (value, entry) in lanes.iter_mut().zip(state) {
            value.0[lane] = *entry;
        }
    }
    lanes
}

/// Writes the first `states` lanes of `values` into `out`, state after state, each state's
/// whole output (its first part, then its second) together: the layout of
/// [`crate::Model::evaluate_batch`].
#[inline]
pub fn scatter(values: &impl Values<Lanes>, states: usize, out: &mut [f64]) {
    // The values stay in memory as the function that computed them stored them, four
    // numbers side by side each, rather than being taken apart into single numbers, which
    // the compiler did without this once that function was inlined here: paper B's batch
    // took 0.74–0.78 of the one-state call with it against 0.89 without (BENCHMARKS.md).
    let values = std::hint::black_box(values);
    let [first, second] = values.slices();
    let size = first.len() + second.len();
    // A whole batch: each value's four lanes written at fixed strides (see `gather`).
    if states >= LANES
        && let Some(out) = out.get_mut(..LANES * size)
    {
        let (lane_0, rest) = out.split_at_mut(size);
        let (lane_1, rest) = rest.split_at_mut(size);
        let (lane_2, lane_3) = rest.split_at_mut(size);
        let mut offset = 0;
        for part in [first, second] {
            let end = offset + part.len();
            let outs = lane_0[offset..end].iter_mut().zip(&mut lane_1[offset..end]);
            let outs = outs.zip(&mut lane_2[offset..end]).zip(&mut lane_3[offset..end]);
            for (value, (((a, b), c), d)) in part.iter().zip(outs) {
                [*a, *b, *c, *d] = value.0;
            }
            offset = end;
        }
        return;
    }
    for (lane, state) in out.chunks_exact_mut(size.max(1)).take(states.min(LANES)).enumerate() {
        let (head, tail) = state.split_at_mut(first.len().min(state.len()));
        for (slot, value) in head.iter_mut().zip(first) {
            *slot = value.0[lane];
        }
        for (slot, value) in tail.iter_mut().zip(second) {
            *slot = value.0[lane];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_lane_is_computed_as_one_f64_would_be() {
        let x = Lanes([0.3, -1.2, 7.5, 1e-3]);
        let y = Lanes([2.0, 0.25, -3.0, 5.0]);
        let mixed = (2.0 * x - y / 3.0) * x.powi(3) + (-x).sqrt().ln() + x.powf(y)
            - x.sin() * y.cos()
            + x.sin_cos().1 / y.sin_cos().0;
        for lane in 0..LANES {
            let (x, y) = (x.0[lane], y.0[lane]);
            let expected = (2.0 * x - y / 3.0) * x.powi(3) + (-x).sqrt().ln() + x.powf(y)
                - x.sin() * y.cos()
                + x.sin_cos().1 / y.sin_cos().0;
            let got = mixed.0[lane];
            assert!(got.to_bits() == expected.to_bits() || got.is_nan() && expected.is_nan());
        }
    }

    #[test]
    fn a_lanes_sin_and_cos_are_libms_as_an_f64s_are() {
        // cos 40 is one of the angles where the kernel and libm differ by an ulp; a generated
        // `.cos()` must give libm's in lanes as it does for one state.
        let angles = Lanes([40.0, 0.3, -2.0, 1e5]);
        let (_, [kernel_cosine]) = crate::kernel::sin_cos_batch([40.0]);
        assert_ne!(kernel_cosine.to_bits(), 40.0f64.cos().to_bits(), "the case still differs");
        let (sines, cosines) = angles.sin_cos();
        for lane in 0..LANES {
            let angle = angles.0[lane];
            assert_eq!(angles.sin().0[lane].to_bits(), angle.sin().to_bits());
            assert_eq!(angles.cos().0[lane].to_bits(), angle.cos().to_bits());
            assert_eq!(sines.0[lane].to_bits(), angle.sin_cos().0.to_bits());
            assert_eq!(cosines.0[lane].to_bits(), angle.sin_cos().1.to_bits());
        }
    }

    #[test]
    fn the_lanes_kernel_gives_the_one_state_kernels_bits() {
        let angles = [Lanes([0.1, 2.0, -3.5, 40.0]), Lanes([1e5, -0.0, 1.25, 6.0])];
        let (sines, cosines) = sin_cos_batch(angles);
        for (angle, (sine, cosine)) in angles.iter().zip(sines.iter().zip(&cosines)) {
            for lane in 0..LANES {
                let ([s], [c]) = crate::kernel::sin_cos_batch([angle.0[lane]]);
                assert_eq!(
                    (sine.0[lane].to_bits(), cosine.0[lane].to_bits()),
                    (s.to_bits(), c.to_bits()),
                    "angle {}",
                    angle.0[lane]
                );
            }
        }
    }

    #[test]
    fn gather_and_scatter_are_inverse() {
        // Three states of two values each: the fourth lane is padding.
        let states = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let lanes: [Lanes; 2] = gather(&states);
        assert_eq!(lanes[0], Lanes([1.0, 3.0, 5.0, 0.0]));
        assert_eq!(lanes[1], Lanes([2.0, 4.0, 6.0, 0.0]));
        let mut out = [0.0; 6];
        scatter(&lanes, 3, &mut out);
        assert_eq!(out, states);
        // A system: each state's matrix, then its right-hand side.
        let system = ([[Lanes([1.0, 2.0, 0.0, 0.0])]], [Lanes([10.0, 20.0, 0.0, 0.0])]);
        let mut out = [0.0; 4];
        scatter(&system, 2, &mut out);
        assert_eq!(out, [1.0, 10.0, 2.0, 20.0]);
    }
}
