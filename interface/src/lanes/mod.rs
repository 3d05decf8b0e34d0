//! Several states at once: [`Lanes`], one `f64` per state, which generated code computes
//! with exactly as it computes with `f64`, so that each operation is one vector instruction
//! across states (structure of arrays: each value of [`LANES`] states side by side).
//!
//! A generated module's `*_lanes` functions take a [`Wide`] and `[Lanes; N]` arrays and
//! return the same shapes as their one-state versions with `Lanes` for `f64`; [`gather`] and
//! [`scatter`] turn a batch of states laid out state after state into lanes and back, which
//! is how [`crate::Model::evaluate_batch`] runs them. Every lane is computed by the same
//! arithmetic as the one-state function, in the same order, so each state's result is the
//! same to the bit, the sine–cosine kernel's included ([`sin_cos_batch`]) while the angles
//! are within its range (2²⁰ rad; beyond it, the numbers computed in one pass with such an
//! angle take libm's, within an ulp).
//!
//! On x86-64 a `Lanes` is one AVX register (`avx.rs`), its operations AVX instructions, which
//! the generated modules' batches, compiled for AVX2, inline. So a `Lanes` can only be made
//! through a [`Wide`], which [`Wide::detect`] gives only where the processor has AVX2; there
//! a batch goes state by state. Elsewhere a `Lanes` is an array of four (`array.rs`). Code
//! that is not compiled for AVX2 and computes several states at once (the interpreter) uses
//! [`LaneArray`], the same methods on an array.

use crate::compiled::Values;

/// How many states a [`Lanes`] holds: four `f64`, one AVX register.
pub const LANES: usize = 4;

/// The operators with the type or `f64` on either side (a generated expression mixes states
/// and parameters), and the methods of `f64` that generated code calls, for a type of lanes
/// made of a `Vector` of the module `$vector` (`from_vector`, `vector`).
macro_rules! lane_type {
    ($type:ident, $vector:ident) => {
        lane_type!(@operator $type, $vector, Add, add);
        lane_type!(@operator $type, $vector, Sub, sub);
        lane_type!(@operator $type, $vector, Mul, mul);
        lane_type!(@operator $type, $vector, Div, div);

        impl std::ops::Neg for $type {
            type Output = $type;
            #[inline(always)]
            fn neg(self) -> $type {
                $type::from_vector($vector::neg(self.vector()))
            }
        }

        impl $type {
            /// The four numbers, lane by lane.
            #[inline(always)]
            pub fn to_array(self) -> [f64; $crate::lanes::LANES] {
                $vector::to_array(self.vector())
            }

            #[inline(always)]
            fn map(self, f: impl Fn(f64) -> f64) -> $type {
                $type::from_vector($vector::from_array(self.to_array().map(f)))
            }

            /// Correctly rounded in every lane, as `f64::sqrt`.
            #[inline(always)]
            pub fn sqrt(self) -> $type {
                $type::from_vector($vector::sqrt(self.vector()))
            }

            #[inline(always)]
            pub fn ln(self) -> $type {
                self.map(f64::ln)
            }

            #[inline(always)]
            pub fn powi(self, power: i32) -> $type {
                self.map(|value| value.powi(power))
            }

            #[inline(always)]
            pub fn powf(self, exponent: impl $crate::lanes::Exponent) -> $type {
                let (values, exponents) = (self.to_array(), exponent.lanes());
                let powers = std::array::from_fn(|lane| values[lane].powf(exponents[lane]));
                $type::from_vector($vector::from_array(powers))
            }

            /// libm's sine of every lane, as `f64::sin` of one state (the kernel is for the
            /// angles a function reads, [`sin_cos_batch`](crate::lanes::sin_cos_batch)).
            #[inline(always)]
            pub fn sin(self) -> $type {
                self.map(f64::sin)
            }

            /// libm's cosine of every lane, as `f64::cos`.
            #[inline(always)]
            pub fn cos(self) -> $type {
                self.map(f64::cos)
            }

            /// libm's sine and cosine of every lane, as `f64::sin_cos`.
            #[inline(always)]
            pub fn sin_cos(self) -> ($type, $type) {
                (self.sin(), self.cos())
            }
        }

        impl $crate::lanes::Exponent for $type {
            #[inline(always)]
            fn lanes(self) -> [f64; $crate::lanes::LANES] {
                self.to_array()
            }
        }
    };
    (@operator $type:ident, $vector:ident, $trait:ident, $method:ident) => {
        impl std::ops::$trait for $type {
            type Output = $type;
            #[inline(always)]
            fn $method(self, other: $type) -> $type {
                $type::from_vector($vector::$method(self.vector(), other.vector()))
            }
        }

        impl std::ops::$trait<f64> for $type {
            type Output = $type;
            #[inline(always)]
            fn $method(self, other: f64) -> $type {
                $type::from_vector($vector::$method(self.vector(), $vector::splat(other)))
            }
        }

        impl std::ops::$trait<$type> for f64 {
            type Output = $type;
            #[inline(always)]
            fn $method(self, other: $type) -> $type {
                $type::from_vector($vector::$method($vector::splat(self), other.vector()))
            }
        }
    };
}

mod array;
#[cfg(target_arch = "x86_64")]
mod avx;

#[cfg(not(target_arch = "x86_64"))]
use array as vector;
pub use array::{LaneArray, sin_cos_slice};
#[cfg(target_arch = "x86_64")]
use avx as vector;

/// What `powf` takes for an exponent: a number, the same in every lane, or lanes.
pub trait Exponent: Copy {
    /// The exponent of every lane.
    fn lanes(self) -> [f64; LANES];
}

impl Exponent for f64 {
    #[inline(always)]
    fn lanes(self) -> [f64; LANES] {
        [self; LANES]
    }
}

/// Proof that this processor runs [`Lanes`] arithmetic: on x86-64, that it has AVX2 (the
/// generated modules' batches are compiled for it); elsewhere always. The only way to make a
/// `Lanes`, so that no AVX instruction runs on a processor without AVX.
///
/// Without AVX2, baseline x86-64's 128-bit registers give four states at once no gain: the
/// one-state functions already pair their own operations in them (1.2 times the one-state
/// call's time with lanes in pairs of registers, measured), so such a processor evaluates a
/// batch state by state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wide {
    thirty_two_registers: bool,
}

impl Wide {
    /// `Some` where the processor runs `Lanes`, with what else it has (a batch asks once).
    #[inline]
    pub fn detect() -> Option<Wide> {
        #[cfg(target_arch = "x86_64")]
        let (wide, thirty_two_registers) = (
            std::is_x86_feature_detected!("avx2"),
            std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx512vl"),
        );
        #[cfg(not(target_arch = "x86_64"))]
        let (wide, thirty_two_registers) = (true, false);
        wide.then_some(Wide { thirty_two_registers })
    }

    /// Whether the processor also has AVX-512 (F and VL), which gives code compiled for it
    /// 32 vector registers instead of 16 for the same instructions on `Lanes`: the
    /// generated batches have a second copy compiled so, which spills less (elsewhere than on
    /// x86-64, `false`).
    #[inline(always)]
    pub fn has_thirty_two_registers(self) -> bool {
        self.thirty_two_registers
    }

    /// The same value in every lane (a parameter or a constant).
    #[inline(always)]
    pub fn splat(self, value: f64) -> Lanes {
        Lanes(vector::splat(value))
    }

    /// Lanes of the given numbers, lane by lane.
    #[inline(always)]
    pub fn lanes(self, values: [f64; LANES]) -> Lanes {
        Lanes(vector::from_array(values))
    }
}

/// One value for each of [`LANES`] states: on x86-64 an AVX register, made through a [`Wide`].
#[derive(Clone, Copy)]
#[repr(transparent)]
pub struct Lanes(vector::Vector);

impl Lanes {
    // Only in this module, from a `Wide` or from the vectors of other `Lanes` (whose `Wide` is
    // the proof that the processor runs them).
    #[inline(always)]
    fn from_vector(vector: vector::Vector) -> Lanes {
        Lanes(vector)
    }

    #[inline(always)]
    fn vector(self) -> vector::Vector {
        self.0
    }
}

lane_type!(Lanes, vector);

impl std::fmt::Debug for Lanes {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.debug_tuple("Lanes").field(&self.to_array()).finish()
    }
}

impl PartialEq for Lanes {
    fn eq(&self, other: &Lanes) -> bool {
        self.to_array() == other.to_array()
    }
}

/// The sines and cosines of `angles`, every lane of every angle in one pass of the kernel
/// ([`crate::kernel::sin_cos_slice`]): the same values as the one-state functions get. (The
/// angles are flattened into one array on the stack, which their count being known allows;
/// going through the kernel in runs of two angles made the whole batch 10–20 % slower.)
#[inline(always)]
pub fn sin_cos_batch<const K: usize>(angles: [Lanes; K]) -> ([Lanes; K], [Lanes; K]) {
    // Loops rather than `map`, which the compiler kept as calls for the larger arrays: code
    // outside the batch's, not compiled for AVX2.
    let mut flat = [[0.0; LANES]; K];
    for (numbers, angle) in flat.iter_mut().zip(&angles) {
        *numbers = angle.to_array();
    }
    let mut sines = [[0.0; LANES]; K];
    let mut cosines = [[0.0; LANES]; K];
    crate::kernel::sin_cos_slice(
        flat.as_flattened(),
        sines.as_flattened_mut(),
        cosines.as_flattened_mut(),
    );
    // The angles' places take the results (no `Wide` is needed for them).
    let mut lanes = (angles, angles);
    let results = sines.iter().zip(&cosines);
    for ((sine, cosine), (s, c)) in lanes.0.iter_mut().zip(&mut lanes.1).zip(results) {
        *sine = Lanes::from_vector(vector::from_array(*s));
        *cosine = Lanes::from_vector(vector::from_array(*c));
    }
    lanes
}

/// `[f(0), f(1), f(2), f(3)]`, written out: `std::array::from_fn` and `map` can stay calls,
/// compiled outside the batch's code for AVX2.
#[inline(always)]
fn four<T>(f: impl Fn(usize) -> T) -> [T; LANES] {
    [f(0), f(1), f(2), f(3)]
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
#[inline(always)]
pub fn gather<const N: usize>(wide: Wide, states: &[f64]) -> [Lanes; N] {
    let mut lanes = [wide.splat(0.0); N];
    // A whole batch: each block of four neighbouring values of the four states read as four
    // vectors and transposed in registers; the values after the last block one at a time.
    if let Some(states) = states.get(..LANES * N) {
        let state = |lane: usize| &states[lane * N..(lane + 1) * N];
        let blocks: [&[[f64; LANES]]; LANES] = four(|lane| state(lane).as_chunks().0);
        let (value_blocks, rest) = lanes.as_chunks_mut::<LANES>();
        for (block, values) in value_blocks.iter_mut().enumerate() {
            let columns = vector::transpose(four(|lane| vector::load(&blocks[lane][block])));
            *values = four(|value| Lanes::from_vector(columns[value]));
        }
        let done = N - rest.len();
        for (index, value) in rest.iter_mut().enumerate() {
            *value = wide.lanes(four(|lane| state(lane)[done + index]));
        }
        return lanes;
    }
    let mut values = [[0.0; LANES]; N];
    for (lane, state) in states.chunks_exact(N).take(LANES).enumerate() {
        for (value, entry) in values.iter_mut().zip(state) {
            value[lane] = *entry;
        }
    }
    for (value, numbers) in lanes.iter_mut().zip(values) {
        *value = wide.lanes(numbers);
    }
    lanes
}

/// Writes the first `states` lanes of `values` into `out`, state after state, each state's
/// whole output (its first part, then its second) together: the layout of
/// [`crate::Model::evaluate_batch`].
#[inline(always)]
pub fn scatter(values: &impl Values<Lanes>, states: usize, out: &mut [f64]) {
    // The values stay in memory as the function that computed them stored them, a vector
    // each, rather than being taken apart, which the compiler did without this once that
    // function was inlined here: paper B's batch took 0.74–0.78 of the one-state call with it
    // against 0.89 without (lanes as arrays then, BENCHMARKS.md).
    let values = std::hint::black_box(values);
    let [first, second] = values.slices();
    let size = first.len() + second.len();
    // A whole batch: each block of four neighbouring values transposed in registers and
    // written as four vectors, one a state; the values after a part's last block one at a
    // time.
    if states >= LANES
        && let Some(out) = out.get_mut(..LANES * size)
    {
        let mut offset = 0;
        for part in [first, second] {
            let (blocks, rest) = part.as_chunks::<LANES>();
            for (block, values) in blocks.iter().enumerate() {
                let columns = vector::transpose(four(|value| values[value].vector()));
                for (lane, column) in columns.into_iter().enumerate() {
                    let start = lane * size + offset + block * LANES;
                    if let Some(slots) = out[start..].first_chunk_mut::<LANES>() {
                        vector::store(slots, column);
                    }
                }
            }
            let done = offset + part.len() - rest.len();
            for (index, value) in rest.iter().enumerate() {
                for (lane, number) in value.to_array().into_iter().enumerate() {
                    out[lane * size + done + index] = number;
                }
            }
            offset += part.len();
        }
        return;
    }
    for (lane, state) in out.chunks_exact_mut(size.max(1)).take(states.min(LANES)).enumerate() {
        let (head, tail) = state.split_at_mut(first.len().min(state.len()));
        for (slot, value) in head.iter_mut().zip(first) {
            *slot = value.to_array()[lane];
        }
        for (slot, value) in tail.iter_mut().zip(second) {
            *slot = value.to_array()[lane];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes of this processor, if it runs them (every x86-64 processor since 2013 and
    /// every other architecture does).
    fn wide() -> Option<Wide> {
        let wide = Wide::detect();
        if wide.is_none() {
            eprintln!("this processor has no AVX2: lanes are not made here");
        }
        wide
    }

    fn bits(values: [f64; LANES]) -> [u64; LANES] {
        values.map(f64::to_bits)
    }

    #[test]
    fn each_lane_is_computed_as_one_f64_would_be() {
        let Some(wide) = wide() else { return };
        let numbers = ([0.3, -1.2, 7.5, -0.0], [2.0, 0.25, -3.0, 0.0]);
        // One expression, written once, for `f64`, `Lanes` and `LaneArray` alike.
        macro_rules! formula {
            ($x:expr, $y:expr) => {{
                let (x, y) = ($x, $y);
                (2.0 * x - y / 3.0) * x.powi(3) + (-x).sqrt().ln() + x.powf(y) - x.powf(0.5)
                    + x.sin() * y.cos()
                    - x.sin_cos().1 / y.sin_cos().0
                    + -(x * y)
            }};
        }
        let lanes = formula!(wide.lanes(numbers.0), wide.lanes(numbers.1));
        let arrays = formula!(LaneArray(numbers.0), LaneArray(numbers.1));
        for lane in 0..LANES {
            let expected: f64 = formula!(numbers.0[lane], numbers.1[lane]);
            for got in [lanes.to_array()[lane], arrays.0[lane]] {
                assert!(got.to_bits() == expected.to_bits() || got.is_nan() && expected.is_nan());
            }
        }
        // Negation flips the sign of a zero, as `-x` does.
        let zeros = -wide.lanes([0.0, -0.0, 1.0, -1.0]);
        assert_eq!(bits(zeros.to_array()), bits([-0.0, 0.0, -1.0, 1.0]));
    }

    #[test]
    fn a_lanes_sin_and_cos_are_libms_as_an_f64s_are() {
        let Some(wide) = wide() else { return };
        // cos 40 is one of the angles where the kernel and libm differ by an ulp; a generated
        // `.cos()` must give libm's in lanes as it does for one state.
        let angles = wide.lanes([40.0, 0.3, -2.0, 1e5]);
        let (_, [kernel_cosine]) = crate::kernel::sin_cos_batch([40.0]);
        assert_ne!(kernel_cosine.to_bits(), 40.0f64.cos().to_bits(), "the case still differs");
        let (sines, cosines) = angles.sin_cos();
        for lane in 0..LANES {
            let angle = angles.to_array()[lane];
            assert_eq!(angles.sin().to_array()[lane].to_bits(), angle.sin().to_bits());
            assert_eq!(angles.cos().to_array()[lane].to_bits(), angle.cos().to_bits());
            assert_eq!(sines.to_array()[lane].to_bits(), angle.sin_cos().0.to_bits());
            assert_eq!(cosines.to_array()[lane].to_bits(), angle.sin_cos().1.to_bits());
        }
    }

    #[test]
    fn the_lanes_kernel_gives_the_one_state_kernels_bits() {
        let Some(wide) = wide() else { return };
        let numbers = [[0.1, 2.0, -3.5, 40.0], [1e5, -0.0, 1.25, 6.0], [0.7, -0.7, 3.0, 1e-9]];
        let (sines, cosines) = sin_cos_batch(numbers.map(|values| wide.lanes(values)));
        let arrays = numbers.map(LaneArray);
        let (mut array_sines, mut array_cosines) =
            ([LaneArray::splat(0.0); 3], [LaneArray::splat(0.0); 3]);
        sin_cos_slice(&arrays, &mut array_sines, &mut array_cosines);
        for (k, angles) in numbers.iter().enumerate() {
            for (lane, angle) in angles.iter().enumerate() {
                let ([s], [c]) = crate::kernel::sin_cos_batch([*angle]);
                let expected = (s.to_bits(), c.to_bits());
                let lanes = (sines[k].to_array()[lane], cosines[k].to_array()[lane]);
                let array = (array_sines[k].0[lane], array_cosines[k].0[lane]);
                assert_eq!((lanes.0.to_bits(), lanes.1.to_bits()), expected, "angle {angle}");
                assert_eq!((array.0.to_bits(), array.1.to_bits()), expected, "angle {angle}");
            }
        }
    }

    #[test]
    fn gather_and_scatter_are_inverse() {
        let Some(wide) = wide() else { return };
        // Three states of two values each: the fourth lane is padding.
        let states = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let lanes: [Lanes; 2] = gather(wide, &states);
        assert_eq!(lanes[0].to_array(), [1.0, 3.0, 5.0, 0.0]);
        assert_eq!(lanes[1].to_array(), [2.0, 4.0, 6.0, 0.0]);
        let mut out = [0.0; 6];
        scatter(&lanes, 3, &mut out);
        assert_eq!(out, states);
        // A system: each state's matrix, then its right-hand side.
        let system = ([[wide.lanes([1.0, 2.0, 0.0, 0.0])]], [wide.lanes([10.0, 20.0, 0.0, 0.0])]);
        let mut out = [0.0; 4];
        scatter(&system, 2, &mut out);
        assert_eq!(out, [1.0, 10.0, 2.0, 20.0]);
    }

    #[test]
    fn a_whole_batch_is_transposed_in_blocks_and_the_values_after_them_one_by_one() {
        let Some(wide) = wide() else { return };
        // Four states of 7 values: a block of four and three single values, value k of state
        // s being 10·s + k.
        let states: Vec<f64> =
            (0..4).flat_map(|s| (0..7).map(move |k| (10 * s + k) as f64)).collect();
        let lanes: [Lanes; 7] = gather(wide, &states);
        for (k, value) in lanes.iter().enumerate() {
            let expected: [f64; LANES] = std::array::from_fn(|s| (10 * s + k) as f64);
            assert_eq!(value.to_array(), expected, "value {k}");
        }
        // A system of a 3 × 3 matrix (a block of four, five values after it) and a vector of 3
        // (no whole block): each state's 12 values in turn, with one slot more at the end.
        let entry = |s: usize, k: usize| {
            wide.lanes(std::array::from_fn(|lane| (100 * lane + 10 * s + k) as f64))
        };
        let matrix: [[Lanes; 3]; 3] =
            std::array::from_fn(|row| std::array::from_fn(|column| entry(0, 3 * row + column)));
        let vector: [Lanes; 3] = std::array::from_fn(|row| entry(1, row));
        let mut out = vec![-1.0; 4 * 12 + 1];
        scatter(&(matrix, vector), 4, &mut out);
        for lane in 0..LANES {
            let state = &out[12 * lane..12 * (lane + 1)];
            let expected: Vec<f64> = (0..9)
                .map(|k| (100 * lane + k) as f64)
                .chain((0..3).map(|k| (100 * lane + 10 + k) as f64))
                .collect();
            assert_eq!(state, expected.as_slice(), "state {lane}");
        }
        assert_eq!(out[48], -1.0, "nothing written past the batch");
    }
}
