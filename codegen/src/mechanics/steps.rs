//! Named intermediate values for the generated code: new symbols, each defined by an
//! expression of the coordinates, rates and earlier values, which the emitter writes as
//! `let`s before the outputs that read them (the Newton–Euler sweep's accelerations and
//! forces, the composite bodies' moments and inertias).

use std::collections::BTreeSet;

use super::kinematics::{Point2, at};
use super::lower::ModelSymbols;
use crate::symbolic::{Expr, SymbolId};
use exo_model_spec::{Diagnostic, Span};

/// Makes the steps: each value gets an input symbol of its own, named as asked (with
/// underscores appended until the name is new).
#[derive(Debug, Clone)]
pub(crate) struct Steps {
    pub(crate) symbols: ModelSymbols,
    /// `(symbol, value)` in evaluation order.
    pub(crate) steps: Vec<(SymbolId, Expr)>,
}

impl Steps {
    pub(crate) fn new(symbols: ModelSymbols) -> Self {
        Steps { symbols, steps: Vec::new() }
    }

    /// A step per non-zero component, named `<name>_x`, `<name>_y`; zero stays zero.
    pub(crate) fn point(
        &mut self,
        name: &str,
        value: Point2,
        span: Span,
    ) -> Result<Point2, Diagnostic> {
        let [x, y] = value;
        Ok([
            self.scalar(&format!("{name}_x"), x, span)?,
            self.scalar(&format!("{name}_y"), y, span)?,
        ])
    }

    /// A step named `name`; zero stays zero.
    pub(crate) fn scalar(
        &mut self,
        name: &str,
        value: Expr,
        span: Span,
    ) -> Result<Expr, Diagnostic> {
        if value.is_zero() {
            return Ok(value);
        }
        let mut unused = name.to_string();
        while self.symbols.symbols.by_name(&unused).is_some() {
            unused.push('_');
        }
        let id = self.symbols.symbols.add_input(&unused).map_err(|e| at(e, span))?;
        self.steps.push((id, value));
        Ok(Expr::symbol(id))
    }

    /// The symbols, and the steps `outputs` read, directly or through later steps (a cart
    /// that only slides sideways needs no vertical joint force).
    pub(crate) fn live(self, outputs: &[&Expr]) -> (ModelSymbols, Vec<(SymbolId, Expr)>) {
        let mut read: BTreeSet<SymbolId> =
            outputs.iter().flat_map(|output| output.symbols()).collect();
        let mut live = Vec::with_capacity(self.steps.len());
        for (symbol, value) in self.steps.into_iter().rev() {
            if read.contains(&symbol) {
                read.extend(value.symbols());
                live.push((symbol, value));
            }
        }
        live.reverse();
        (self.symbols, live)
    }
}
