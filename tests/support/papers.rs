//! Writing a paper's equations with the symbolic engine, in the symbols of a derived model:
//! names to symbols, and sines and cosines of integer combinations of angles.

#![allow(dead_code)]

use codegen::mechanics::{Derivation, derive};
use codegen::symbolic::{Expr, LinearForm, Rational};
use std::path::Path;

/// The derivation of `model-spec/models/<file>`.
pub fn derivation(file: &str) -> Derivation {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("model-spec/models").join(file);
    derive(&model_spec::load_file(&path).expect("the model loads")).expect("the model derives")
}

/// The symbols of a derivation, for writing expressions by hand.
pub struct Symbols<'d> {
    pub d: &'d Derivation,
}

impl Symbols<'_> {
    /// The symbol with this name, as an expression.
    pub fn s(&self, name: &str) -> Expr {
        Expr::symbol(
            self.d.symbols.symbols.by_name(name).unwrap_or_else(|| panic!("symbol {name}")),
        )
    }

    /// Σ k·angle over `terms`.
    pub fn angle(&self, terms: &[(&str, i64)]) -> LinearForm {
        let symbols = &self.d.symbols.symbols;
        terms.iter().fold(LinearForm::zero(), |sum, (name, k)| {
            let atom = LinearForm::angle(symbols.by_name(name).expect("an angle"), symbols)
                .expect("an angle atom");
            sum + atom.scaled(&Rational::from(*k))
        })
    }

    pub fn sin(&self, terms: &[(&str, i64)]) -> Expr {
        Expr::sin_of(&self.angle(terms))
    }

    pub fn cos(&self, terms: &[(&str, i64)]) -> Expr {
        Expr::cos_of(&self.angle(terms))
    }
}
