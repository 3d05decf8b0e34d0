//! The parameter-only coefficients of the whole model, hash-consed: every distinct
//! coefficient polynomial (up to sign) becomes one field `k_<n>` of `Params`, computed once
//! from the parameters; the equations then multiply precomputed numbers by trig factors and
//! rates. A coefficient that is ±1 needs no field, and one that is a parameter itself uses
//! that parameter's field.

use std::collections::BTreeMap;

use super::program::Operand;
use crate::symbolic::{Expr, SymbolId, Trig};

/// How an output term refers to its coefficient.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Coefficient {
    /// The coefficient is ±1: nothing to multiply by.
    One,
    /// `p.<field>`: a parameter ([`Operand::Parameter`]) or a precomputed `k_<n>`
    /// ([`Operand::Coefficient`]).
    Field(Operand),
}

/// The coefficient table, in order of first use (so numbering is deterministic).
#[derive(Debug, Clone)]
pub(crate) struct Coefficients {
    /// The prefix of the field names: `k`, unless a parameter is called `k_<digits>`.
    prefix: String,
    index: BTreeMap<Expr, usize>,
    entries: Vec<Expr>,
    /// Parameter symbols and their places in the model file.
    parameters: BTreeMap<SymbolId, usize>,
}

impl Coefficients {
    /// A table for a model whose parameters have these symbols and names (in model order).
    pub(crate) fn new(symbols: &[SymbolId], names: &[String]) -> Self {
        let parameters =
            symbols.iter().enumerate().map(|(index, &symbol)| (symbol, index)).collect();
        let prefix = field_prefix(names);
        Coefficients { prefix, index: BTreeMap::new(), entries: Vec::new(), parameters }
    }

    /// The field for `coefficient` (non-zero) and whether it enters negated.
    pub(crate) fn intern(&mut self, coefficient: &Expr) -> (bool, Coefficient) {
        let negative = coefficient.terms().first().is_some_and(|t| t.coefficient().is_negative());
        let canonical = if negative { -coefficient } else { coefficient.clone() };
        if canonical.as_rational().is_some_and(|value| value.is_one()) {
            return (negative, Coefficient::One);
        }
        if let Some(index) = self.parameter_field(&canonical) {
            return (negative, Coefficient::Field(Operand::Parameter(index)));
        }
        let next = self.entries.len();
        let number = *self.index.entry(canonical.clone()).or_insert(next);
        if number == next {
            self.entries.push(canonical);
        }
        (negative, Coefficient::Field(Operand::Coefficient(number)))
    }

    /// The precomputed coefficients, in field order (`k_0`, `k_1`, …).
    pub(crate) fn entries(&self) -> &[Expr] {
        &self.entries
    }

    /// The prefix of the field names (`k` for `k_0`).
    pub(crate) fn prefix(&self) -> &str {
        &self.prefix
    }

    /// The parameter a coefficient is exactly.
    fn parameter_field(&self, coefficient: &Expr) -> Option<usize> {
        let [term] = coefficient.terms() else { return None };
        let [(atom, 1)] = term.monomial().factors() else { return None };
        if !term.coefficient().is_one() || term.trig() != &Trig::One {
            return None;
        }
        self.parameters.get(atom).cloned()
    }
}

/// `k`, or `k1`, `k2`, … if a parameter name has the form `<prefix>_<digits>` (a spring
/// stiffness `k_1` is a plausible name), so that coefficient fields never clash with
/// parameter fields.
fn field_prefix(parameter_names: &[String]) -> String {
    let clashes = |prefix: &str| {
        parameter_names.iter().any(|name| {
            name.strip_prefix(prefix).and_then(|rest| rest.strip_prefix('_')).is_some_and(
                |digits| !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()),
            )
        })
    };
    let mut prefix = "k".to_string();
    let mut attempt = 1;
    while clashes(&prefix) {
        prefix = format!("k{attempt}");
        attempt += 1;
    }
    prefix
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficient_fields_avoid_parameter_names() {
        assert_eq!(field_prefix(&["m".into(), "k".into(), "k_a".into()]), "k");
        assert_eq!(field_prefix(&["k_1".into()]), "k1");
        assert_eq!(field_prefix(&["k_1".into(), "k1_0".into()]), "k2");
    }
}
