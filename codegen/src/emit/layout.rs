//! Printed code laid out in lines, for the functions' bodies and the parameters'
//! precomputation: these are most of a module's text, and printing them as tokens through
//! `syn` and `prettyplease` cost three times the derivation, so they are printed here as
//! text and carried through prettyplease whole ([`placeholder`], [`splice`]).
//!
//! The layout follows prettyplease's for the few forms these bodies have: a piece on one
//! line if it fits in the width (`BUDGET`); else a sum broken before each top-level `+` or `-`,
//! its continuation lines indented four more; a bracketed list one item per line with a
//! trailing comma, or, if its items are all short, as many to a line as fit (rustfmt's
//! layout for an array of literals).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// The line width prettyplease formats to.
pub(crate) const WIDTH: usize = 100;
/// One level of indentation.
pub(crate) const INDENT: usize = 4;
/// The width text printed here is laid out to: printed blocks are spliced in at up to two
/// levels of indentation (a function of a phase module, `precompute` in an `impl`), and
/// then stay within [`WIDTH`].
const BUDGET: usize = WIDTH - 2 * INDENT;
/// The macro that stands for a printed block in the tokens given to prettyplease.
const MACRO: &str = "__exo_printed";

/// Code to be laid out.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Piece {
    /// Text that is never broken: an operand, a product, a call.
    Text(String),
    /// A sum as its top-level terms: the first, then each with its operator (`+ x`, `- y`).
    Terms(Vec<String>),
    /// `name` (with its `: `) and the value: a struct literal's field.
    Field { name: String, value: Box<Piece> },
    /// `open` items `close`, separated by commas; `padded` puts spaces inside the brackets
    /// on one line (`Precomputed { a, b }`).
    List { open: String, items: Vec<Piece>, close: &'static str, padded: bool },
}

/// The longest item that [`Lines`] packs several to a line.
const SHORT: usize = 12;

impl Piece {
    fn is_short(&self) -> bool {
        matches!(self, Piece::Text(text) if text.len() <= SHORT)
    }

    /// The length of the piece on one line.
    fn width(&self) -> usize {
        match self {
            Piece::Text(text) => text.len(),
            Piece::Terms(terms) => {
                terms.iter().map(String::len).sum::<usize>() + terms.len().saturating_sub(1)
            }
            Piece::Field { name, value } => name.len() + value.width(),
            Piece::List { open, items, close, padded } => {
                let inner = items.iter().map(Piece::width).sum::<usize>()
                    + 2 * items.len().saturating_sub(1);
                let padding = if *padded && !items.is_empty() { 2 } else { 0 };
                open.len() + inner + padding + close.len()
            }
        }
    }

    /// The piece on one line.
    pub(crate) fn flat(&self) -> String {
        let mut out = String::with_capacity(self.width());
        self.write_flat(&mut out);
        out
    }

    /// The piece on one line, appended to `out`.
    fn write_flat(&self, out: &mut String) {
        match self {
            Piece::Text(text) => out.push_str(text),
            Piece::Terms(terms) => {
                for (index, term) in terms.iter().enumerate() {
                    if index > 0 {
                        out.push(' ');
                    }
                    out.push_str(term);
                }
            }
            Piece::Field { name, value } => {
                out.push_str(name);
                value.write_flat(out);
            }
            Piece::List { open, items, close, padded } => {
                out.push_str(open);
                let padding = *padded && !items.is_empty();
                if padding {
                    out.push(' ');
                }
                for (index, item) in items.iter().enumerate() {
                    if index > 0 {
                        out.push_str(", ");
                    }
                    item.write_flat(out);
                }
                if padding {
                    out.push(' ');
                }
                out.push_str(close);
            }
        }
    }
}

/// Printed lines at a given indentation.
#[derive(Debug, Default)]
pub(crate) struct Lines {
    text: String,
}

impl Lines {
    pub(crate) fn new() -> Lines {
        Lines::default()
    }

    /// `head`, the piece and `tail` at indentation `indent`, on one line if they fit.
    pub(crate) fn put(&mut self, indent: usize, head: &str, piece: &Piece, tail: &str) {
        if self.fits(indent, head) && indent + head.len() + piece.width() + tail.len() <= BUDGET {
            self.text.extend(std::iter::repeat_n(' ', indent));
            self.text.push_str(head);
            piece.write_flat(&mut self.text);
            self.text.push_str(tail);
            self.text.push('\n');
            return;
        }
        match piece {
            Piece::Text(text) => self.line(indent, &[head, text, tail]),
            Piece::Field { name, value } => self.put(indent, &format!("{head}{name}"), value, tail),
            Piece::Terms(terms) => {
                for (index, term) in terms.iter().enumerate() {
                    let last = index + 1 == terms.len();
                    let tail = if last { tail } else { "" };
                    if index == 0 {
                        self.line(indent, &[head, term, tail]);
                    } else {
                        self.line(indent + INDENT, &[term, tail]);
                    }
                }
            }
            Piece::List { open, items, close, .. } => {
                self.line(indent, &[head, open]);
                if items.iter().all(Piece::is_short) {
                    self.pack(indent + INDENT, items);
                } else {
                    for item in items {
                        self.put(indent + INDENT, "", item, ",");
                    }
                }
                self.line(indent, &[close, tail]);
            }
        }
    }

    /// Whether `text` fits on a line at indentation `indent`.
    pub(crate) fn fits(&self, indent: usize, text: &str) -> bool {
        indent + text.len() <= BUDGET
    }

    /// Short items as many to a line as fit, as rustfmt lays out an array of literals (the
    /// zeros of a sparse Jacobian would otherwise take a line each).
    fn pack(&mut self, indent: usize, items: &[Piece]) {
        let mut line = String::new();
        for item in items {
            if !line.is_empty() && indent + line.len() + 1 + item.width() + 1 > BUDGET {
                self.line(indent, &[&line]);
                line.clear();
            }
            if !line.is_empty() {
                line.push(' ');
            }
            item.write_flat(&mut line);
            line.push(',');
        }
        if !line.is_empty() {
            self.line(indent, &[&line]);
        }
    }

    /// A line of `parts` at indentation `indent`.
    pub(crate) fn line(&mut self, indent: usize, parts: &[&str]) {
        self.text.extend(std::iter::repeat_n(' ', indent));
        for part in parts {
            self.text.push_str(part);
        }
        self.text.push('\n');
    }

    pub(crate) fn into_text(self) -> String {
        self.text
    }
}

/// The block `{ lines }` as tokens that prettyplease keeps whole: a macro call whose argument
/// is the lines as a raw string. [`splice`] puts the lines in its place.
pub(crate) fn placeholder(lines: Lines) -> TokenStream {
    let (name, literal) = macro_call(lines);
    quote!({ #name!(#literal) })
}

/// Items printed as text, as tokens that prettyplease keeps whole: an item macro whose
/// argument is the lines as a raw string, which [`splice`] replaces.
pub(crate) fn item_placeholder(lines: Lines) -> TokenStream {
    let (name, literal) = macro_call(lines);
    quote!(#name!(#literal);)
}

/// The placeholder macro's name and its argument: the text as a raw string with one `#`
/// more than any run of them after a quote in the text (names and docs may hold `"#`).
fn macro_call(lines: Lines) -> (proc_macro2::Ident, Literal) {
    // A raw string may hold anything but a bare carriage return and its closing quote and
    // hashes; the text's only carriage returns could be in docs, where they mean nothing.
    // So the literal always parses; the fallback keeps the text, and a failure would show
    // as a compile error of the generated file, never as missing code.
    let text = lines.into_text().replace('\r', "");
    let hashes = "#".repeat(longest_closing(&text) + 1);
    let literal: Literal =
        format!("r{hashes}\"{text}\"{hashes}").parse().unwrap_or_else(|_| Literal::string(&text));
    (proc_macro2::Ident::new(MACRO, proc_macro2::Span::call_site()), literal)
}

/// The longest run of `#` right after a `"` in `text`.
fn longest_closing(text: &str) -> usize {
    text.split('"')
        .skip(1)
        .map(|after| after.len() - after.trim_start_matches('#').len())
        .max()
        .unwrap_or(0)
}

/// The formatted source with every placeholder replaced by its lines, indented to the
/// column prettyplease printed the placeholder's macro at (prettyplease may put a long
/// argument on the line after the macro's name).
pub(crate) fn splice(formatted: &str) -> String {
    let opening = format!("{MACRO}!(");
    let mut out = String::with_capacity(formatted.len());
    let mut rest = formatted;
    while let Some(start) = rest.find(&opening) {
        let line_start = rest[..start].rfind('\n').map_or(0, |newline| newline + 1);
        let indent = start - line_start;
        out.push_str(&rest[..line_start]);
        let argument = rest[start + opening.len()..].trim_start();
        let argument = argument.strip_prefix('r').unwrap_or(argument);
        let hashes = argument.len() - argument.trim_start_matches('#').len();
        let text = &argument[hashes..];
        let text = text.strip_prefix('"').unwrap_or(text);
        let closing = format!("\"{}", "#".repeat(hashes));
        let end = text.find(&closing).unwrap_or(text.len());
        for line in text[..end].lines() {
            if !line.is_empty() {
                out.extend(std::iter::repeat_n(' ', indent));
                out.push_str(line);
            }
            out.push('\n');
        }
        // Past the literal's end, the macro's `)` and the rest of its line (an item's `;`).
        let after = &text[(end + closing.len()).min(text.len())..];
        let close = after.find(')').map_or(after.len(), |close| close + 1);
        let after = &after[close..];
        rest = after.find('\n').map_or("", |newline| &after[newline + 1..]);
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms(count: usize) -> Piece {
        Piece::Terms(
            (0..count)
                .map(|index| {
                    let term = format!("p.coefficient_{index} * c_phi{index}");
                    if index == 0 { term } else { format!("+ {term}") }
                })
                .collect(),
        )
    }

    #[test]
    fn a_short_statement_stays_on_one_line() {
        let mut lines = Lines::new();
        lines.put(4, "let a = ", &terms(2), ";");
        assert_eq!(
            lines.into_text(),
            "    let a = p.coefficient_0 * c_phi0 + p.coefficient_1 * c_phi1;\n"
        );
    }

    #[test]
    fn a_long_sum_breaks_before_its_operators() {
        let mut lines = Lines::new();
        lines.put(0, "let a = ", &terms(5), ";");
        let text = lines.into_text();
        let expected = "let a = p.coefficient_0 * c_phi0\n    + p.coefficient_1 * c_phi1\n    \
                        + p.coefficient_2 * c_phi2\n    + p.coefficient_3 * c_phi3\n    \
                        + p.coefficient_4 * c_phi4;\n";
        assert_eq!(text, expected);
        assert!(text.lines().all(|line| line.len() <= BUDGET));
    }

    #[test]
    fn a_long_list_puts_one_item_per_line() {
        let items = (0..3).map(|_| terms(3)).collect();
        let list = Piece::List { open: "[".into(), items, close: "]", padded: false };
        let mut lines = Lines::new();
        lines.put(0, "", &list, "");
        let text = lines.into_text();
        assert!(text.starts_with("[\n    p.coefficient_0"), "{text}");
        assert!(text.ends_with(",\n]\n"), "{text}");
        assert_eq!(text.lines().count(), 5, "{text}");
    }

    fn formatted(body: Lines) -> String {
        let block = placeholder(body);
        let file: syn::File =
            syn::parse2(quote! { mod m { fn f() -> f64 #block } }).expect("parses");
        splice(&prettyplease::unparse(&file))
    }

    #[test]
    fn short_items_share_lines() {
        let items = (0..60).map(|_| Piece::Text("0.0".into())).collect();
        let mut lines = Lines::new();
        lines.put(0, "", &Piece::List { open: "[".into(), items, close: "]", padded: false }, "");
        let text = lines.into_text();
        // 17 zeros fit in 92 columns after the indentation (4 + 17·5 − 1 = 88), 18 do not.
        let full = format!("    {}", vec!["0.0,"; 17].join(" "));
        assert_eq!(text.lines().nth(1), Some(full.as_str()), "{text}");
        // The bracket, three full lines and one of nine zeros, the bracket.
        assert_eq!(text.lines().count(), 6, "{text}");
        assert_eq!(text.matches("0.0,").count(), 60);
    }

    #[test]
    fn a_placeholder_is_replaced_by_its_lines_at_its_column() {
        let mut body = Lines::new();
        body.line(0, &["let a = 1.0;"]);
        body.line(0, &["a"]);
        let expected = "mod m {\n    fn f() -> f64 {\n        let a = 1.0;\n        a\n    }\n}\n";
        assert_eq!(formatted(body), expected);
    }

    #[test]
    fn text_with_quotes_and_hashes_survives_the_placeholder() {
        let mut body = Lines::new();
        body.line(0, &["let name = B(\"#1 \\\"##\");"]);
        body.line(0, &["0.0"]);
        let text = formatted(body);
        assert!(text.contains("        let name = B(\"#1 \\\"##\");\n        0.0\n"), "{text}");
    }

    #[test]
    fn an_item_placeholder_is_replaced_by_its_lines() {
        let mut item = Lines::new();
        item.line(0, &["/// A \"#quoted#\" doc."]);
        item.line(0, &["pub struct S {"]);
        item.line(4, &["pub a: f64,"]);
        item.line(0, &["}"]);
        let item = item_placeholder(item);
        let file: syn::File = syn::parse2(quote! { mod m { #item } }).expect("parses");
        let text = splice(&prettyplease::unparse(&file));
        let expected = "mod m {\n    /// A \"#quoted#\" doc.\n    pub struct S {\n        pub a: f64,\n    }\n}\n";
        assert_eq!(text, expected);
    }

    #[test]
    fn a_long_placeholder_is_replaced_too() {
        // prettyplease puts a long argument on the line after the macro's name.
        let mut body = Lines::new();
        let names: Vec<String> = (0..40).map(|index| format!("longer_value_{index}")).collect();
        let items = names.iter().map(|name| Piece::Text(name.clone())).collect();
        body.put(0, "", &Piece::List { open: "[".into(), items, close: "]", padded: false }, "");
        let text = formatted(body);
        assert!(
            text.starts_with(
                "mod m {\n    fn f() -> f64 {\n        [\n            longer_value_0,\n"
            )
        );
        assert!(text.ends_with("            longer_value_39,\n        ]\n    }\n}\n"), "{text}");
        assert!(!text.contains(MACRO), "{text}");
    }
}
