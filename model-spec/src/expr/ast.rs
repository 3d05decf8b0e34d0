//! The syntax tree of an expression, with a byte span (in the model file) on every node.

use crate::diagnostic::Span;

/// An expression node and where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A number as written (`0.45`, `2`, `1e-3`); the text is kept so that `codegen` can
    /// turn it into an exact rational.
    Number {
        literal: String,
        value: f64,
    },
    /// The constant π.
    Pi,
    /// A parameter, a coordinate, or a coordinate rate (`q_dot`).
    Symbol(String),
    Neg(Box<Expr>),
    Binary {
        op: BinaryOp,
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    /// An integer power is the only power the symbolic engine accepts; the parser accepts any
    /// exponent expression and later stages check it.
    Call {
        function: Function,
        argument: Box<Expr>,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Function {
    Sin,
    Cos,
    Sqrt,
}

impl Function {
    pub const ALL: [Function; 3] = [Function::Sin, Function::Cos, Function::Sqrt];

    pub fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Sqrt => "sqrt",
        }
    }

    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }
}

impl Expr {
    pub fn number(value: f64, span: Span) -> Expr {
        Expr { kind: ExprKind::Number { literal: format_number(value), value }, span }
    }

    /// Every symbol the expression names, with its span, in reading order.
    pub fn symbols(&self) -> Vec<(&str, Span)> {
        let mut found = Vec::new();
        self.collect_symbols(&mut found);
        found
    }

    fn collect_symbols<'a>(&'a self, found: &mut Vec<(&'a str, Span)>) {
        match &self.kind {
            ExprKind::Number { .. } | ExprKind::Pi => {}
            ExprKind::Symbol(name) => found.push((name, self.span)),
            ExprKind::Neg(inner) => inner.collect_symbols(found),
            ExprKind::Binary { lhs, rhs, .. } => {
                lhs.collect_symbols(found);
                rhs.collect_symbols(found);
            }
            ExprKind::Call { argument, .. } => argument.collect_symbols(found),
        }
    }
}

/// The shortest text that reads back as the same `f64`.
fn format_number(value: f64) -> String {
    format!("{value:?}")
}

impl std::fmt::Display for Expr {
    /// Fully parenthesised where precedence needs it, so the text parses back to the same tree.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        fn precedence(e: &Expr) -> u8 {
            match &e.kind {
                ExprKind::Binary { op: BinaryOp::Add | BinaryOp::Sub, .. } => 1,
                ExprKind::Binary { op: BinaryOp::Mul | BinaryOp::Div, .. } => 2,
                ExprKind::Neg(_) => 3,
                ExprKind::Binary { op: BinaryOp::Pow, .. } => 4,
                _ => 5,
            }
        }
        fn child(f: &mut std::fmt::Formatter<'_>, e: &Expr, min: u8) -> std::fmt::Result {
            if precedence(e) < min { write!(f, "({e})") } else { write!(f, "{e}") }
        }
        match &self.kind {
            ExprKind::Number { literal, .. } => f.write_str(literal),
            ExprKind::Pi => f.write_str("pi"),
            ExprKind::Symbol(name) => f.write_str(name),
            ExprKind::Neg(inner) => {
                f.write_str("-")?;
                child(f, inner, 4)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (symbol, left_min, right_min) = match op {
                    BinaryOp::Add => (" + ", 1, 2),
                    BinaryOp::Sub => (" - ", 1, 2),
                    BinaryOp::Mul => ("*", 2, 3),
                    BinaryOp::Div => ("/", 2, 3),
                    BinaryOp::Pow => ("^", 5, 3),
                };
                child(f, lhs, left_min)?;
                f.write_str(symbol)?;
                child(f, rhs, right_min)
            }
            ExprKind::Call { function, argument } => write!(f, "{}({argument})", function.name()),
        }
    }
}
