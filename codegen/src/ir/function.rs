//! One generated function (its signature and what its body computes) and the functions of
//! a module or a phase, keyed by what they are.

use super::array::Array;
use super::program::Program;
use super::shape::Shape;

/// A generated function: its doc, signature and body; its name is its key's.
#[derive(Debug, Clone)]
pub(crate) struct FunctionIr {
    pub(crate) doc: Vec<String>,
    pub(crate) arrays: &'static [Array],
    pub(crate) shape: Shape,
    pub(crate) body: Body,
}

/// How a function computes its value.
#[derive(Debug, Clone)]
pub(crate) enum Body {
    Program(Program),
    /// The absolute-angle function of the same key, called with the arrays mapped to
    /// absolute coordinates (the energies of a relative-angle model, scalars that need no
    /// map back).
    InAbsoluteAngles,
}

/// Functions keyed by what they are (`exo_interface::Function` or `PhaseFunction`), in the
/// order they were built, which is the order they are printed in.
#[derive(Debug, Clone)]
pub(crate) struct Functions<K> {
    entries: Vec<(K, FunctionIr)>,
}

impl<K> Default for Functions<K> {
    fn default() -> Self {
        Functions { entries: Vec::new() }
    }
}

impl<K: Copy + PartialEq> Functions<K> {
    /// Adds `function` under `key` (the builders add each key once).
    pub(crate) fn push(&mut self, key: K, function: FunctionIr) {
        self.entries.push((key, function));
    }

    /// Adds every function of `later` after these.
    pub(crate) fn append(&mut self, mut later: Functions<K>) {
        self.entries.append(&mut later.entries);
    }

    /// The function for `key`, if there is one.
    pub(crate) fn get(&self, key: K) -> Option<&FunctionIr> {
        self.entries.iter().find(|(k, _)| *k == key).map(|(_, function)| function)
    }

    /// Every function with its key, in order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (K, &FunctionIr)> {
        self.entries.iter().map(|(key, function)| (*key, function))
    }
}
