//! Instructions grouped into runs of one kind, in an order that keeps every dependency.
//!
//! A machine that dispatches on each instruction pays for an indirect jump the processor
//! mispredicts whenever the kind changes, and a program's kinds alternate (a product's
//! multiplications, then the sum they enter). Grouping the instructions that are ready
//! together by kind lets one loop run each group. The order changes, the values do not:
//! every instruction still reads registers holding what they held in the lowered order,
//! because it comes after the last write of each register it reads (read after write),
//! after the last write of each register it writes (write after write), and after every
//! read of a register's previous value that it overwrites (write after read); the
//! change to absolute angles writes registers in place, so the last two matter.

use std::collections::{BTreeMap, BTreeSet};

use super::machine::{Instruction, Kind, Run};

/// `instructions` as runs: repeatedly, the kind with the most instructions ready (the
/// earliest kind on a tie) runs all of them, in their lowered order.
pub(crate) fn schedule(instructions: &[Instruction]) -> Vec<Run> {
    let successors = successors(instructions);
    let mut waiting = vec![0_usize; instructions.len()];
    for successor in successors.iter().flatten() {
        waiting[*successor] += 1;
    }
    let mut ready: BTreeMap<Kind, BTreeSet<usize>> = BTreeMap::new();
    for (index, instruction) in instructions.iter().enumerate() {
        if waiting[index] == 0 {
            ready.entry(instruction.kind).or_default().insert(index);
        }
    }
    let mut runs = Vec::new();
    while let Some(kind) = fullest(&ready) {
        let group = ready.remove(&kind).unwrap_or_default();
        for &index in &group {
            for &successor in &successors[index] {
                waiting[successor] -= 1;
                if waiting[successor] == 0 {
                    ready.entry(instructions[successor].kind).or_default().insert(successor);
                }
            }
        }
        runs.push(Run {
            kind,
            registers: group.iter().map(|&index| instructions[index].registers).collect(),
        });
    }
    runs
}

/// The kind with the most ready instructions (the earliest on a tie), `None` when none is
/// ready.
fn fullest(ready: &BTreeMap<Kind, BTreeSet<usize>>) -> Option<Kind> {
    let mut best: Option<(Kind, usize)> = None;
    for (&kind, group) in ready {
        if group.len() > best.map_or(0, |(_, most)| most) {
            best = Some((kind, group.len()));
        }
    }
    best.map(|(kind, _)| kind)
}

/// For each instruction, those that must come after it (each once).
fn successors(instructions: &[Instruction]) -> Vec<BTreeSet<usize>> {
    let registers = instructions
        .iter()
        .flat_map(|instruction| instruction.reads().into_iter().chain(instruction.writes()))
        .max()
        .map_or(0, |highest| highest as usize + 1);
    let mut last_write: Vec<Option<usize>> = vec![None; registers];
    let mut reads_since_write: Vec<Vec<usize>> = vec![Vec::new(); registers];
    let mut successors = vec![BTreeSet::new(); instructions.len()];
    for (index, instruction) in instructions.iter().enumerate() {
        let (reads, writes) = (instruction.reads(), instruction.writes());
        for &register in reads.iter().chain(&writes) {
            if let Some(writer) = last_write[register as usize] {
                successors[writer].insert(index);
            }
        }
        for &register in &writes {
            for &reader in &reads_since_write[register as usize] {
                if reader != index {
                    successors[reader].insert(index);
                }
            }
        }
        for &register in &reads {
            reads_since_write[register as usize].push(index);
        }
        for &register in &writes {
            last_write[register as usize] = Some(index);
            reads_since_write[register as usize].clear();
        }
    }
    successors
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const REGISTERS: u32 = 12;

    /// Any instruction on twelve registers, in place or not (a SinCos writes two distinct
    /// registers, as lowering's always are).
    fn instruction() -> impl Strategy<Value = Instruction> {
        let register = 0..REGISTERS;
        let binary =
            prop::sample::select(&[Kind::Add, Kind::Sub, Kind::Mul, Kind::Div, Kind::Powf]);
        let unary = prop::sample::select(&[
            Kind::Neg,
            Kind::Copy,
            Kind::Sqrt,
            Kind::Ln,
            Kind::Sin,
            Kind::Cos,
        ]);
        prop_oneof![
            (binary, register.clone(), register.clone(), register.clone())
                .prop_map(|(kind, out, a, b)| Instruction::binary(kind, out, a, b)),
            (unary, register.clone(), register.clone())
                .prop_map(|(kind, out, a)| Instruction::unary(kind, out, a)),
            (register.clone(), register.clone(), -3..4)
                .prop_map(|(out, a, power)| Instruction::powi(out, a, power)),
            (register.clone(), 1..REGISTERS, register.clone()).prop_map(|(sin, offset, a)| {
                Instruction::sin_cos(sin, (sin + offset) % REGISTERS, a)
            }),
            (1..=REGISTERS / 3).prop_flat_map(|count| {
                (0..=REGISTERS - 3 * count)
                    .prop_map(move |start| Instruction::sin_cos_batch(start, count))
            }),
        ]
    }

    /// The registers after running `runs` from `start`.
    fn after(runs: &[Run], start: &[f64]) -> Vec<u64> {
        let mut registers = start.to_vec();
        for run in runs {
            run.execute(&mut registers);
        }
        registers.iter().map(|value| value.to_bits()).collect()
    }

    proptest! {
        #[test]
        fn scheduled_runs_compute_what_the_lowered_order_computes(
            instructions in prop::collection::vec(instruction(), 0..40),
            start in prop::collection::vec(-2.0..2.0_f64, REGISTERS as usize),
        ) {
            let one_by_one: Vec<Run> = instructions
                .iter()
                .map(|instruction| Run { kind: instruction.kind, registers: vec![instruction.registers] })
                .collect();
            let runs = schedule(&instructions);
            let scheduled: usize = runs.iter().map(|run| run.registers.len()).sum();
            prop_assert_eq!(scheduled, instructions.len());
            prop_assert_eq!(after(&runs, &start), after(&one_by_one, &start));
        }
    }
}
