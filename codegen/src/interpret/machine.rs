//! The register machine that runs a lowered program: loads fill registers from the
//! parameters, the state and constants, then runs of instructions of one kind write
//! registers from others. Every register gets the value the generated Rust computes, by the
//! same operation on the same operands, so the two backends agree to the bit.
//!
//! Registers live in a per-thread scratch buffer that grows to the largest program once and
//! is reused, so a call allocates nothing (and parallel sweeps share no state).
//!
//! A register holds an `f64`, or a [`LaneArray`] of several states, which the same runs fill
//! with the same operations lane by lane ([`Code::run_lanes`]): the dispatch is paid once
//! for all the lanes.

use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use exo_interface::kernel::sin_cos_slice;
use exo_interface::lanes::{LANES, LaneArray};

/// Where a register's starting value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Source {
    /// `Params` field k: the parameters in model order, then the coefficients.
    Params(u32),
    /// The given parameter k (in the order of the given parameters).
    Given(u32),
    /// q[k], q̇[k] or q̈[k].
    State(u8, u32),
    Constant(f64),
}

/// What an instruction does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Kind {
    Add,
    Sub,
    Mul,
    Div,
    Powf,
    Neg,
    Copy,
    Sqrt,
    Ln,
    Sin,
    Cos,
    Powi,
    SinCos,
    SinCosBatch,
}

/// One step: its kind and three registers, whose meaning the kind gives: `[out, a, b]` for
/// `out = a ∘ b` (Add, Sub, Mul, Div, Powf), `[out, a, _]` for `out = f(a)` (Neg, Copy,
/// Sqrt, Ln, Sin, Cos), `[out, a, power]` for Powi (the power's bits), `[sin, cos, a]` for
/// SinCos, and `[start, count, _]` for the kernel on the `count` angles in registers
/// `start..`, whose sines go to the next `count` registers and cosines to the `count` after
/// those.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Instruction {
    pub(crate) kind: Kind,
    pub(crate) registers: [u32; 3],
}

impl Instruction {
    pub(crate) fn binary(kind: Kind, out: u32, a: u32, b: u32) -> Instruction {
        Instruction { kind, registers: [out, a, b] }
    }

    pub(crate) fn unary(kind: Kind, out: u32, a: u32) -> Instruction {
        Instruction { kind, registers: [out, a, 0] }
    }

    pub(crate) fn powi(out: u32, a: u32, power: i32) -> Instruction {
        Instruction { kind: Kind::Powi, registers: [out, a, power as u32] }
    }

    pub(crate) fn sin_cos(sin: u32, cos: u32, a: u32) -> Instruction {
        Instruction { kind: Kind::SinCos, registers: [sin, cos, a] }
    }

    pub(crate) fn sin_cos_batch(start: u32, count: u32) -> Instruction {
        Instruction { kind: Kind::SinCosBatch, registers: [start, count, 0] }
    }

    /// The registers it reads.
    pub(crate) fn reads(&self) -> Vec<u32> {
        let [first, second, third] = self.registers;
        match self.kind {
            Kind::Add | Kind::Sub | Kind::Mul | Kind::Div | Kind::Powf => vec![second, third],
            Kind::Neg | Kind::Copy | Kind::Sqrt | Kind::Ln | Kind::Sin | Kind::Cos | Kind::Powi => {
                vec![second]
            }
            Kind::SinCos => vec![third],
            Kind::SinCosBatch => (first..first + second).collect(),
        }
    }

    /// The registers it writes.
    pub(crate) fn writes(&self) -> Vec<u32> {
        let [first, second, _] = self.registers;
        match self.kind {
            Kind::SinCos => vec![first, second],
            Kind::SinCosBatch => (first + second..first + 3 * second).collect(),
            _ => vec![first],
        }
    }
}

/// Instructions of one kind, none reading what another of the run writes: the machine
/// dispatches once per run rather than once per instruction, and the processor overlaps the
/// loop's independent iterations.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Run {
    pub(crate) kind: Kind,
    pub(crate) registers: Vec<[u32; 3]>,
}

/// A lowered program.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Code {
    pub(crate) registers: usize,
    pub(crate) loads: Vec<(u32, Source)>,
    pub(crate) runs: Vec<Run>,
    /// The register of each output entry, row by row.
    pub(crate) outputs: Vec<u32>,
}

/// What a program reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<'a> {
    pub(crate) params: &'a [f64],
    pub(crate) given: &'a [f64],
    /// q, q̇, q̈ (an array the program does not read may be empty).
    pub(crate) state: [&'a [f64]; 3],
}

/// A program's output entries, read from its registers after a run.
#[derive(Clone, Copy)]
pub(crate) struct Outputs<'a> {
    registers: &'a [f64],
    outputs: &'a [u32],
}

impl Outputs<'_> {
    /// Entry k.
    pub(crate) fn entry(&self, k: usize) -> f64 {
        self.outputs.get(k).map_or(0.0, |&register| self.registers[register as usize])
    }

    pub(crate) fn to_vec(self) -> Vec<f64> {
        self.outputs.iter().map(|&register| self.registers[register as usize]).collect()
    }
}

/// What a register holds: a number, or one for each of several states.
pub(crate) trait Register:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn sqrt(self) -> Self;
    fn ln(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sin_cos(self) -> (Self, Self);
    fn powi(self, power: i32) -> Self;
    fn powf(self, exponent: Self) -> Self;
    /// The kernel's sines and cosines of `angles` (libm's beyond its range, as for `f64`).
    fn sin_cos_slice(angles: &[Self], sines: &mut [Self], cosines: &mut [Self]);
}

impl Register for f64 {
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    fn powi(self, power: i32) -> f64 {
        f64::powi(self, power)
    }
    fn powf(self, exponent: f64) -> f64 {
        f64::powf(self, exponent)
    }
    fn sin_cos_slice(angles: &[f64], sines: &mut [f64], cosines: &mut [f64]) {
        sin_cos_slice(angles, sines, cosines);
    }
}

/// Lane by lane what `f64` does (`LaneArray` mirrors its methods, libm's sine and cosine
/// included).
impl Register for LaneArray {
    fn sqrt(self) -> LaneArray {
        LaneArray::sqrt(self)
    }
    fn ln(self) -> LaneArray {
        LaneArray::ln(self)
    }
    fn sin(self) -> LaneArray {
        LaneArray::sin(self)
    }
    fn cos(self) -> LaneArray {
        LaneArray::cos(self)
    }
    fn sin_cos(self) -> (LaneArray, LaneArray) {
        LaneArray::sin_cos(self)
    }
    fn powi(self, power: i32) -> LaneArray {
        LaneArray::powi(self, power)
    }
    fn powf(self, exponent: LaneArray) -> LaneArray {
        LaneArray::powf(self, exponent)
    }
    fn sin_cos_slice(angles: &[LaneArray], sines: &mut [LaneArray], cosines: &mut [LaneArray]) {
        exo_interface::lanes::sin_cos_slice(angles, sines, cosines);
    }
}

thread_local! {
    static REGISTERS: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
    static LANE_REGISTERS: RefCell<Vec<LaneArray>> = const { RefCell::new(Vec::new()) };
}

impl Code {
    /// Runs the program and hands its output entries to `read`.
    pub(crate) fn run<R>(&self, inputs: Inputs<'_>, read: impl FnOnce(Outputs<'_>) -> R) -> R {
        REGISTERS.with_borrow_mut(|registers| {
            if registers.len() < self.registers {
                registers.resize(self.registers, 0.0);
            }
            let value = |values: &[f64], k: u32| values.get(k as usize).copied().unwrap_or(0.0);
            self.execute(registers, |source| match source {
                Source::Params(k) => value(inputs.params, k),
                Source::Given(k) => value(inputs.given, k),
                Source::State(array, k) => value(inputs.state[array as usize], k),
                Source::Constant(constant) => constant,
            });
            read(Outputs { registers, outputs: &self.outputs })
        })
    }

    /// Runs the program on up to [`LANES`] states at once (`inputs.state`: each array's
    /// `count` states one after another) and writes each state's outputs, one state after
    /// another, into `out`.
    pub(crate) fn run_lanes(&self, inputs: Inputs<'_>, count: usize, out: &mut [f64]) {
        LANE_REGISTERS.with_borrow_mut(|registers| {
            if registers.len() < self.registers {
                registers.resize(self.registers, LaneArray::splat(0.0));
            }
            let value = |values: &[f64], k: u32| values.get(k as usize).copied().unwrap_or(0.0);
            let state = |array: u8, k: u32| {
                let values = inputs.state[array as usize];
                let n = values.len() / count.max(1);
                LaneArray(std::array::from_fn(|lane| {
                    if lane < count { value(values, lane as u32 * n as u32 + k) } else { 0.0 }
                }))
            };
            self.execute(registers, |source| match source {
                Source::Params(k) => LaneArray::splat(value(inputs.params, k)),
                Source::Given(k) => LaneArray::splat(value(inputs.given, k)),
                Source::State(array, k) => state(array, k),
                Source::Constant(constant) => LaneArray::splat(constant),
            });
            let size = self.outputs.len();
            for (lane, state) in
                out.chunks_exact_mut(size.max(1)).take(count.min(LANES)).enumerate()
            {
                for (slot, &register) in state.iter_mut().zip(&self.outputs) {
                    *slot = registers[register as usize].0[lane];
                }
            }
        })
    }

    fn execute<R: Register>(&self, r: &mut [R], load: impl Fn(Source) -> R) {
        for &(register, source) in &self.loads {
            r[register as usize] = load(source);
        }
        for run in &self.runs {
            run.execute(r);
        }
    }
}

impl Run {
    pub(crate) fn execute<R: Register>(&self, r: &mut [R]) {
        let ops = &self.registers;
        match self.kind {
            Kind::Add => binary(ops, r, |a, b| a + b),
            Kind::Sub => binary(ops, r, |a, b| a - b),
            Kind::Mul => binary(ops, r, |a, b| a * b),
            Kind::Div => binary(ops, r, |a, b| a / b),
            Kind::Powf => binary(ops, r, R::powf),
            Kind::Neg => unary(ops, r, |a| -a),
            Kind::Copy => unary(ops, r, |a| a),
            Kind::Sqrt => unary(ops, r, R::sqrt),
            Kind::Ln => unary(ops, r, R::ln),
            Kind::Sin => unary(ops, r, R::sin),
            Kind::Cos => unary(ops, r, R::cos),
            Kind::Powi => {
                for &[out, a, power] in ops {
                    r[out as usize] = r[a as usize].powi(power as i32);
                }
            }
            Kind::SinCos => {
                for &[sin, cos, a] in ops {
                    (r[sin as usize], r[cos as usize]) = r[a as usize].sin_cos();
                }
            }
            Kind::SinCosBatch => {
                for &[start, count, _] in ops {
                    let (start, count) = (start as usize, count as usize);
                    let (angles, rest) = r[start..].split_at_mut(count);
                    let (sines, rest) = rest.split_at_mut(count);
                    R::sin_cos_slice(angles, sines, &mut rest[..count]);
                }
            }
        }
    }
}

fn binary<R: Register>(ops: &[[u32; 3]], r: &mut [R], f: impl Fn(R, R) -> R) {
    for &[out, a, b] in ops {
        r[out as usize] = f(r[a as usize], r[b as usize]);
    }
}

fn unary<R: Register>(ops: &[[u32; 3]], r: &mut [R], f: impl Fn(R) -> R) {
    for &[out, a, _] in ops {
        r[out as usize] = f(r[a as usize]);
    }
}
