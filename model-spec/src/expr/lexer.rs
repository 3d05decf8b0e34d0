//! Cuts expression text into tokens, each with its byte range in the text.

use crate::diagnostic::{Diagnostic, ErrorKind, Span};

#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    Number { literal: String, value: f64 },
    Name(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    OpenParen,
    CloseParen,
    End,
}

impl TokenKind {
    /// How the token is named in an error message.
    pub fn describe(&self) -> String {
        match self {
            TokenKind::Number { literal, .. } => format!("the number `{literal}`"),
            TokenKind::Name(name) => format!("the name `{name}`"),
            TokenKind::Plus => "`+`".into(),
            TokenKind::Minus => "`-`".into(),
            TokenKind::Star => "`*`".into(),
            TokenKind::Slash => "`/`".into(),
            TokenKind::Caret => "`^`".into(),
            TokenKind::OpenParen => "`(`".into(),
            TokenKind::CloseParen => "`)`".into(),
            TokenKind::End => "the end of the expression".into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    pub kind: TokenKind,
    /// Byte range in the model file.
    pub span: Span,
}

/// Tokens of `text`, whose first byte is at `base` in the model file. The last token is
/// always [`TokenKind::End`].
pub fn tokenize(text: &str, base: Span) -> Result<Vec<Token>, Diagnostic> {
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    while let Some(&(start, c)) = chars.peek() {
        let single = |kind: TokenKind| Token { kind, span: base.sub(start, c.len_utf8()) };
        match c {
            c if c.is_whitespace() => {
                chars.next();
            }
            '+' | '-' | '*' | '/' | '^' | '(' | ')' => {
                chars.next();
                tokens.push(single(match c {
                    '+' => TokenKind::Plus,
                    '-' => TokenKind::Minus,
                    '*' => TokenKind::Star,
                    '/' => TokenKind::Slash,
                    '^' => TokenKind::Caret,
                    '(' => TokenKind::OpenParen,
                    _ => TokenKind::CloseParen,
                }));
            }
            c if c.is_ascii_digit() || c == '.' => {
                let end = scan_number(text, start);
                let literal = &text[start..end];
                let span = base.sub(start, end - start);
                let value = literal.parse::<f64>().map_err(|_| {
                    Diagnostic::new(
                        ErrorKind::ExpressionSyntax,
                        span,
                        format!("`{literal}` is not a number"),
                    )
                    .with_hint("write numbers as 2, 0.45 or 1.5e-3")
                })?;
                tokens.push(Token {
                    kind: TokenKind::Number { literal: literal.to_string(), value },
                    span,
                });
                while chars.peek().is_some_and(|&(at, _)| at < end) {
                    chars.next();
                }
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                let mut end = start;
                while let Some(&(at, c)) = chars.peek() {
                    if c.is_ascii_alphanumeric() || c == '_' {
                        end = at + c.len_utf8();
                        chars.next();
                    } else {
                        break;
                    }
                }
                tokens.push(Token {
                    kind: TokenKind::Name(text[start..end].to_string()),
                    span: base.sub(start, end - start),
                });
            }
            other => {
                let hint = match other {
                    '×' | '·' => "multiplication is written `*`",
                    '−' | '–' => "minus is written `-` (ASCII hyphen)",
                    '[' | ']' | '{' | '}' => "group with round parentheses `( )`",
                    'π' => "π is written `pi`",
                    _ => {
                        "expressions use numbers, names, + - * / ^, parentheses and sin, cos, sqrt"
                    }
                };
                return Err(Diagnostic::new(
                    ErrorKind::ExpressionSyntax,
                    base.sub(start, other.len_utf8()),
                    format!("unexpected character `{other}` in an expression"),
                )
                .with_hint(hint));
            }
        }
    }
    tokens.push(Token { kind: TokenKind::End, span: base.sub(text.len(), 0) });
    Ok(tokens)
}

/// End of the number starting at `start`: digits, one optional fraction, one optional exponent.
fn scan_number(text: &str, start: usize) -> usize {
    let bytes = text.as_bytes();
    let mut end = start;
    let digits = |mut at: usize| {
        while at < bytes.len() && bytes[at].is_ascii_digit() {
            at += 1;
        }
        at
    };
    end = digits(end);
    if end < bytes.len() && bytes[end] == b'.' {
        end = digits(end + 1);
    }
    if end < bytes.len() && (bytes[end] == b'e' || bytes[end] == b'E') {
        let mut exponent = end + 1;
        if exponent < bytes.len() && (bytes[exponent] == b'+' || bytes[exponent] == b'-') {
            exponent += 1;
        }
        let after = digits(exponent);
        if after > exponent {
            end = after;
        }
    }
    end
}
