//! A function's steps bound when first read: each intermediate value (the Newton–Euler
//! sweep's accelerations and forces, the composite bodies' pivots and moments) gets its `let`
//! just before the first statement that reads it, with what it reads before it, in the
//! steps' order. So each is computed near its use, and the values one part of a function
//! reads (the bias of `mass_matrix_and_bias`) are dead before the next part (its mass matrix)
//! computes its own, rather than all being held from the start.

use std::collections::{BTreeMap, BTreeSet};

use crate::ir::{Local, Node, Operand, Program, Statement};

/// The steps not yet bound.
#[derive(Debug, Default)]
pub(crate) struct Deferred {
    /// Each step's local and value, in the steps' order; `None` once bound.
    steps: Vec<Option<(Local, Node)>>,
    /// The earlier steps each reads.
    reads: Vec<Vec<usize>>,
    index: BTreeMap<Local, usize>,
}

impl Deferred {
    /// A step after those pushed so far (its value reads only earlier steps).
    pub(crate) fn push(&mut self, local: Local, value: Node) {
        let reads = self.steps_read(&value);
        self.index.insert(local, self.steps.len());
        self.steps.push(Some((local, value)));
        self.reads.push(reads);
    }

    /// Binds the unbound steps `node` reads, and those they read, before it.
    pub(crate) fn require(&mut self, node: &Node, program: &mut Program) {
        let mut needed = BTreeSet::new();
        let mut work = self.steps_read(node);
        while let Some(step) = work.pop() {
            if self.steps[step].is_some() && needed.insert(step) {
                work.extend(self.reads[step].iter().copied());
            }
        }
        for step in needed {
            self.bind(step, program);
        }
    }

    /// Binds every step not yet bound, in order: before outputs that are read as they are.
    pub(crate) fn flush(&mut self, program: &mut Program) {
        for step in 0..self.steps.len() {
            self.bind(step, program);
        }
    }

    fn bind(&mut self, step: usize, program: &mut Program) {
        if let Some((local, value)) = self.steps[step].take() {
            program.statements.push(Statement::Let(local, value));
        }
    }

    fn steps_read(&self, node: &Node) -> Vec<usize> {
        let mut operands = Vec::new();
        node.operands(&mut operands);
        operands
            .into_iter()
            .filter_map(|operand| match operand {
                Operand::Local(local) => self.index.get(&local).copied(),
                _ => None,
            })
            .collect()
    }
}
