//! Recursive-descent parser from tokens to an [`Expr`] tree (grammar in the module above).

use super::ast::{BinaryOp, Expr, ExprKind, Function};
use super::lexer::{Token, TokenKind, tokenize};
use crate::diagnostic::{Diagnostic, ErrorKind, Span};

/// Deeper nesting than this is refused rather than risking the stack on hostile input.
const MAX_DEPTH: usize = 200;

/// Longer expressions are refused: every later stage walks the tree recursively, and a
/// model's formulas are a few dozen tokens long.
const MAX_TOKENS: usize = 2_000;

/// Parses `text`, whose first byte is at `base` in the model file.
pub fn parse(text: &str, base: Span) -> Result<Expr, Diagnostic> {
    let tokens = tokenize(text, base)?;
    if tokens.len() > MAX_TOKENS {
        return Err(Diagnostic::new(
            ErrorKind::ExpressionSyntax,
            base,
            format!("the expression has more than {MAX_TOKENS} tokens"),
        )
        .with_hint("split it into derived parameters"));
    }
    let mut parser = Parser { tokens, position: 0, depth: 0 };
    if parser.peek().kind == TokenKind::End {
        return Err(Diagnostic::new(ErrorKind::ExpressionSyntax, base, "the expression is empty")
            .with_hint("write a number, a name or a formula"));
    }
    let expr = parser.expr()?;
    let next = parser.peek();
    if next.kind != TokenKind::End {
        let hint = match next.kind {
            TokenKind::Name(_) | TokenKind::Number { .. } | TokenKind::OpenParen => {
                "write multiplication explicitly, e.g. `2*l` rather than `2l` or `2 l`"
            }
            TokenKind::CloseParen => "this `)` has no matching `(`",
            _ => "an operator is missing or misplaced here",
        };
        return Err(Diagnostic::new(
            ErrorKind::ExpressionSyntax,
            next.span,
            format!(
                "expected an operator or the end of the expression, found {}",
                next.kind.describe()
            ),
        )
        .with_hint(hint));
    }
    Ok(expr)
}

struct Parser {
    tokens: Vec<Token>,
    position: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> &Token {
        &self.tokens[self.position.min(self.tokens.len() - 1)]
    }

    fn advance(&mut self) -> Token {
        let token = self.peek().clone();
        if self.position < self.tokens.len() - 1 {
            self.position += 1;
        }
        token
    }

    fn enter(&mut self, span: Span) -> Result<(), Diagnostic> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Diagnostic::new(
                ErrorKind::ExpressionSyntax,
                span,
                format!("the expression is nested more than {MAX_DEPTH} levels deep"),
            ));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<Expr, Diagnostic> {
        let mut lhs = self.term()?;
        loop {
            let op = match self.peek().kind {
                TokenKind::Plus => BinaryOp::Add,
                TokenKind::Minus => BinaryOp::Sub,
                _ => return Ok(lhs),
            };
            self.advance();
            let rhs = self.term()?;
            lhs = binary(op, lhs, rhs);
        }
    }

    fn term(&mut self) -> Result<Expr, Diagnostic> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek().kind {
                TokenKind::Star => BinaryOp::Mul,
                TokenKind::Slash => BinaryOp::Div,
                _ => return Ok(lhs),
            };
            self.advance();
            let rhs = self.unary()?;
            lhs = binary(op, lhs, rhs);
        }
    }

    fn unary(&mut self) -> Result<Expr, Diagnostic> {
        if self.peek().kind == TokenKind::Minus {
            let minus = self.advance();
            self.enter(minus.span)?;
            let operand = self.unary()?;
            self.depth -= 1;
            let span = join(minus.span, operand.span);
            return Ok(Expr { kind: ExprKind::Neg(Box::new(operand)), span });
        }
        self.power()
    }

    fn power(&mut self) -> Result<Expr, Diagnostic> {
        let base = self.atom()?;
        if self.peek().kind != TokenKind::Caret {
            return Ok(base);
        }
        let caret = self.advance();
        self.enter(caret.span)?;
        let exponent = self.unary()?;
        self.depth -= 1;
        Ok(binary(BinaryOp::Pow, base, exponent))
    }

    fn atom(&mut self) -> Result<Expr, Diagnostic> {
        let token = self.advance();
        match token.kind {
            TokenKind::Number { literal, value } => {
                Ok(Expr { kind: ExprKind::Number { literal, value }, span: token.span })
            }
            TokenKind::Name(name) => {
                if self.peek().kind == TokenKind::OpenParen {
                    return self.call(name, token.span);
                }
                let kind = if name == "pi" { ExprKind::Pi } else { ExprKind::Symbol(name) };
                Ok(Expr { kind, span: token.span })
            }
            TokenKind::OpenParen => {
                self.enter(token.span)?;
                let inner = self.expr()?;
                self.depth -= 1;
                let close = self.expect_close(token.span)?;
                Ok(Expr { kind: inner.kind, span: join(token.span, close) })
            }
            other => Err(Diagnostic::new(
                ErrorKind::ExpressionSyntax,
                token.span,
                format!("expected a number, a name or `(`, found {}", other.describe()),
            )
            .with_hint(match other {
                TokenKind::End => "the expression ends too early: an operand is missing",
                _ => "an operand is missing before this",
            })),
        }
    }

    fn call(&mut self, name: String, name_span: Span) -> Result<Expr, Diagnostic> {
        let Some(function) = Function::from_name(&name) else {
            let known: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
            return Err(Diagnostic::new(
                ErrorKind::UnknownFunction,
                name_span,
                format!("unknown function `{name}`"),
            )
            .with_hint(format!("the functions are {}", known.join(", "))));
        };
        let open = self.advance();
        self.enter(open.span)?;
        let argument = self.expr()?;
        self.depth -= 1;
        let close = self.expect_close(open.span)?;
        Ok(Expr {
            kind: ExprKind::Call { function, argument: Box::new(argument) },
            span: join(name_span, close),
        })
    }

    fn expect_close(&mut self, open: Span) -> Result<Span, Diagnostic> {
        let token = self.advance();
        if token.kind == TokenKind::CloseParen {
            return Ok(token.span);
        }
        Err(Diagnostic::new(
            ErrorKind::ExpressionSyntax,
            token.span,
            format!("expected `)`, found {}", token.kind.describe()),
        )
        .with_hint(format!("the `(` at byte {} is not closed", open.offset)))
    }
}

fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = join(lhs.span, rhs.span);
    Expr { kind: ExprKind::Binary { op, lhs: Box::new(lhs), rhs: Box::new(rhs) }, span }
}

fn join(first: Span, last: Span) -> Span {
    let end = (last.offset + last.len).max(first.offset + first.len);
    Span::new(first.offset, end - first.offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(source: &str) -> String {
        parse(source, Span::default()).map(|e| e.to_string()).unwrap_or_else(|d| d.message)
    }

    #[test]
    fn precedence_follows_mathematical_convention() {
        assert_eq!(text("a + b*c"), "a + b*c");
        assert_eq!(text("(a + b)*c"), "(a + b)*c");
        assert_eq!(text("-x^2"), "-x^2");
        assert_eq!(text("a^b^c"), "a^b^c");
        assert_eq!(text("(a^b)^c"), "(a^b)^c");
        assert_eq!(text("a - (b - c)"), "a - (b - c)");
        assert_eq!(text("pi/2 - psi"), "pi/2 - psi");
        assert_eq!(text("c*(beta1 - beta1_0)"), "c*(beta1 - beta1_0)");
    }

    #[test]
    fn unknown_symbol_spans_point_at_the_name() {
        let e = parse("2*abc + 1", Span::new(100, 9)).unwrap();
        assert_eq!(e.symbols(), vec![("abc", Span::new(102, 3))]);
    }

    #[test]
    fn syntax_errors_point_at_the_offending_token() {
        let d = parse("2 l", Span::new(10, 3)).unwrap_err();
        assert_eq!(d.span, Span::new(12, 1));
        assert!(d.hint.unwrap().contains("2*l"));
        let d = parse("(a + b", Span::new(0, 6)).unwrap_err();
        assert_eq!(d.span, Span::new(6, 0));
        let d = parse("a $ b", Span::new(0, 5)).unwrap_err();
        assert_eq!(d.span, Span::new(2, 1));
        let d = parse("tan(x)", Span::new(0, 6)).unwrap_err();
        assert_eq!(d.kind, ErrorKind::UnknownFunction);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
        assert!(parse(&deep, Span::default()).is_err());
        let minus = format!("{}x", "-".repeat(10_000));
        assert!(parse(&minus, Span::default()).is_err());
    }
}
