//! The expression language of model files: orientations (`pi/2 - psi`), positions
//! (`[l/2, 0]`), spring laws (`c*(beta1 - beta1_0)`) and derived parameters
//! (`m0 + 2*m1 + m`).
//!
//! A small pipeline: [`lexer`] cuts the text into tokens, [`parser`] builds an [`ast::Expr`]
//! whose every node carries its byte span in the model file (so an unknown symbol points at
//! its first character), and [`eval`] computes a value numerically. The symbolic meaning
//! (exact rationals, trigonometric polynomials) is given by `codegen`, which lowers this tree.
//!
//! Grammar, loosest binding first:
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := '-' unary | power
//! power   := atom ('^' unary)?            (right-associative: a^b^c = a^(b^c); -x^2 = -(x^2))
//! atom    := number | name | name '(' expr ')' | '(' expr ')'
//! ```
//! Names are parameters, coordinates, `pi`, and (in torque laws) coordinate rates written
//! `q_dot`. Functions: `sin`, `cos`, `sqrt`.

pub mod ast;
pub mod eval;
pub mod lexer;
pub mod parser;

pub use ast::{BinaryOp, Expr, ExprKind, Function};
pub use parser::parse;
