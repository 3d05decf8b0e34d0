//! Reading the node tree against the schema: mappings with known keys, strings, numbers,
//! expressions, 2-vectors and name lists. Every problem is recorded and reading goes on,
//! so that one pass reports all the schema mistakes of a file.

use crate::diagnostic::{Diagnostic, ErrorKind, Span, suggestion};
use crate::expr::{self, Expr};
use crate::tree::{Key, Node, Value};

/// The most keys of a mapping whose duplicates are found by a search rather than a hash map:
/// every mapping of the format but a long list of entries has fewer.
const SHORT_MAPPING: usize = 8;

/// Reads nodes of one file and collects diagnostics.
pub struct Reader<'s> {
    source: &'s str,
    pub diagnostics: Vec<Diagnostic>,
}

/// The fields of one mapping, checked against the keys it may have.
pub struct Fields<'n> {
    /// The mapping's owner, e.g. "body `shin`", for messages.
    owner: String,
    /// Where a missing field is reported: the key that names the owner.
    owner_span: Span,
    entries: Vec<(&'n Key, &'n Node)>,
    /// Keys that are not allowed here; a required key that one of them misspells is not
    /// reported missing as well.
    unknown: Vec<String>,
    /// Whether the owner is a mapping at all: if not, its wrong type is reported and its
    /// fields are not reported missing one by one.
    is_mapping: bool,
}

impl<'n> Fields<'n> {
    pub fn get(&self, key: &str) -> Option<&'n Node> {
        self.entries.iter().find(|(k, _)| k.name == key).map(|(_, node)| *node)
    }

    pub fn required(&self, reader: &mut Reader<'_>, key: &str, meaning: &str) -> Option<&'n Node> {
        let node = self.get(key);
        let misspelt = self.unknown.iter().any(|u| crate::diagnostic::closest(u, [key]).is_some());
        if node.is_none() && !misspelt && self.is_mapping {
            reader.push(
                Diagnostic::new(
                    ErrorKind::MissingField,
                    self.owner_span,
                    format!("{} has no `{key}`", self.owner),
                )
                .with_hint(format!("add `{key}:` ({meaning})")),
            );
        }
        node
    }
}

impl<'s> Reader<'s> {
    pub fn new(source: &'s str) -> Reader<'s> {
        Reader { source, diagnostics: Vec::new() }
    }

    pub fn push(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    fn wrong_type(&mut self, node: &Node, expected: &str, what: &str) {
        self.push(
            Diagnostic::new(
                ErrorKind::WrongType,
                node.span,
                format!("{what} must be {expected}, found {}", node.value.describe()),
            )
            .with_hint(type_hint(expected)),
        );
    }

    /// The entries of a mapping, with duplicate keys and keys that are not names reported
    /// (and left out; of duplicates the first one is kept). `null` (an empty section) reads
    /// as no entries.
    pub fn entries<'n>(&mut self, node: &'n Node, what: &str) -> Vec<(&'n Key, &'n Node)> {
        let entries = match &node.value {
            Value::Map(entries) => entries,
            Value::Null => return Vec::new(),
            _ => {
                self.wrong_type(node, "a mapping of `name: value` entries", what);
                return Vec::new();
            }
        };
        let mut kept: Vec<(&'n Key, &'n Node)> = Vec::with_capacity(entries.len());
        // The first key of each name: searched among the kept ones in a mapping of a few keys
        // (a parameter's, a body's), hashed in a long one (the parameters), so that a mapping
        // of many entries is read in linear time. The map is looked up, never iterated.
        let long = entries.len() > SHORT_MAPPING;
        let mut seen: std::collections::HashMap<&'n str, &'n Key> =
            std::collections::HashMap::with_capacity(if long { entries.len() } else { 0 });
        for (key, value) in entries {
            if let Some(found) = key.not_a_name {
                self.push(
                    Diagnostic::new(
                        ErrorKind::WrongType,
                        key.span,
                        format!("a key of {what} must be a name, found {found}"),
                    )
                    .with_hint("keys are names: letters, digits and `_`, starting with a letter"),
                );
                continue;
            }
            let first = if long {
                seen.get(key.name.as_str()).copied()
            } else {
                kept.iter().find(|(kept, _)| kept.name == key.name).map(|(kept, _)| *kept)
            };
            if let Some(first) = first {
                let (line, _) = crate::diagnostic::LineIndex::new(self.source)
                    .line_column(self.source, first.span.offset);
                self.push(
                    Diagnostic::new(
                        ErrorKind::DuplicateName,
                        key.span,
                        format!("`{}` appears twice in {what}", key.name),
                    )
                    .with_hint(format!(
                        "the first `{}` is on line {line}; rename or remove one",
                        key.name
                    )),
                );
                continue;
            }
            if long {
                seen.insert(&key.name, key);
            }
            kept.push((key, value));
        }
        kept
    }

    /// A mapping whose keys must be among `allowed`.
    pub fn fields<'n>(
        &mut self,
        node: &'n Node,
        owner: String,
        owner_span: Span,
        allowed: &[&str],
    ) -> Fields<'n> {
        if !matches!(node.value, Value::Map(_)) {
            self.wrong_type(node, &format!("a mapping with keys {}", allowed.join(", ")), &owner);
            return Fields {
                owner,
                owner_span,
                entries: Vec::new(),
                unknown: Vec::new(),
                is_mapping: false,
            };
        }
        let entries = self.entries(node, &owner);
        let mut known = Vec::with_capacity(entries.len());
        let mut unknown = Vec::new();
        for (key, value) in entries {
            if allowed.contains(&key.name.as_str()) {
                known.push((key, value));
                continue;
            }
            unknown.push(key.name.clone());
            let suggestion = suggestion(&key.name, allowed.iter().copied());
            // `{doc: ankle, horizontal}`: the comma ended the doc and `horizontal` became a key.
            let split_text = value.value == Value::Null && self.text(node.span).starts_with('{');
            let suggestion = if split_text {
                format!(
                    "inside `{{...}}` a comma ends a value: quote text that contains commas, e.g. `doc: \"a, b\"`; {suggestion}"
                )
            } else {
                suggestion
            };
            self.push(
                Diagnostic::new(
                    ErrorKind::UnknownKey,
                    key.span,
                    format!("unknown key `{}` in {owner}", key.name),
                )
                .with_hint(format!("{suggestion}the keys of {owner} are: {}", allowed.join(", "))),
            );
        }
        Fields { owner, owner_span, entries: known, unknown, is_mapping: true }
    }

    /// A string. A number or a boolean is not read as its text: where a name is expected
    /// (`parent: 5`) that would turn a typo into a different model.
    pub fn string(&mut self, node: &Node, what: &str) -> Option<String> {
        match &node.value {
            Value::String(text) => Some(text.clone()),
            _ => {
                self.wrong_type(node, "a string", what);
                None
            }
        }
    }

    /// A name that refers to something, `expected` saying what (e.g. "`ground` or one of:
    /// thigh, shank"), so that a wrong type's hint lists the choices.
    pub fn name(&mut self, node: &Node, what: &str, expected: &str) -> Option<String> {
        match &node.value {
            Value::String(text) => Some(text.clone()),
            other => {
                self.push(
                    Diagnostic::new(
                        ErrorKind::WrongType,
                        node.span,
                        format!("{what} must be a name, found {}", other.describe()),
                    )
                    .with_hint(format!("write {expected}")),
                );
                None
            }
        }
    }

    /// The text of a number as written in the file (`1`, `0.50`), for the one place where a
    /// YAML number stands for text: the dimensionless unit `unit: 1`.
    pub fn written_number(&self, node: &Node) -> Option<&'s str> {
        matches!(node.value, Value::Number(_)).then(|| self.text(node.span).trim())
    }

    /// A `.nan` or `.inf` where a number is read: reported, and nothing read.
    fn not_finite<T>(&mut self, node: &Node, what: &str) -> Option<T> {
        self.push(Diagnostic::new(
            ErrorKind::InvalidValue,
            node.span,
            format!("{what} must be a finite number"),
        ));
        None
    }

    pub fn number(&mut self, node: &Node, what: &str) -> Option<f64> {
        match node.value {
            Value::Number(value) if value.is_finite() => Some(value),
            Value::Number(_) => self.not_finite(node, what),
            _ => {
                self.wrong_type(node, "a number", what);
                None
            }
        }
    }

    /// An expression: a YAML number, or a string in the expression language.
    pub fn expr(&mut self, node: &Node, what: &str) -> Option<Expr> {
        match &node.value {
            Value::Number(value) if value.is_finite() => {
                let written = self.text(node.span).trim();
                let literal = if written.parse::<f64>().is_ok() {
                    written.to_string()
                } else {
                    format!("{value:?}")
                };
                Some(Expr {
                    kind: expr::ExprKind::Number { literal, value: *value },
                    span: node.span,
                })
            }
            Value::Number(_) => self.not_finite(node, what),
            Value::String(text) => match expr::parse(text, self.expression_base(node.span, text)) {
                Ok(parsed) => Some(parsed),
                Err(diagnostic) => {
                    self.push(diagnostic);
                    None
                }
            },
            _ => {
                self.wrong_type(node, "a number or an expression", what);
                None
            }
        }
    }

    /// `[x, y]`: two expressions.
    pub fn vector(&mut self, node: &Node, what: &str) -> Option<[Expr; 2]> {
        match &node.value {
            Value::List(items) if items.len() == 2 => {
                let x = self.expr(&items[0], &format!("the x component of {what}"));
                let y = self.expr(&items[1], &format!("the y component of {what}"));
                Some([x?, y?])
            }
            Value::List(items) => {
                self.push(
                    Diagnostic::new(
                        ErrorKind::WrongType,
                        node.span,
                        format!("{what} must have two components [x, y], found {}", items.len()),
                    )
                    .with_hint("the model is planar: write `[x, y]`"),
                );
                None
            }
            _ => {
                self.wrong_type(node, "a 2-vector `[x, y]`", what);
                None
            }
        }
    }

    /// A list of names (`[a, b]`, `[]` for none), or `None` if it is not one (reported).
    /// Neither a single name nor `null` is read as a list: a spring with `phases:` left
    /// empty would otherwise be active in no phase, and a phase would become a flight.
    pub fn names(&mut self, node: &Node, what: &str) -> Option<Vec<(String, Span)>> {
        let Value::List(items) = &node.value else {
            self.wrong_type(node, "a list of names `[a, b]`", what);
            return None;
        };
        let names: Vec<Option<(String, Span)>> = items
            .iter()
            .map(|item| self.string(item, &format!("an entry of {what}")).map(|n| (n, item.span)))
            .collect();
        names.into_iter().collect()
    }

    fn text(&self, span: Span) -> &'s str {
        self.source.get(span.offset..span.offset + span.len).unwrap_or("")
    }

    /// Where the first character of a string scalar's text is in the file. A plain or quoted
    /// single-line scalar is located exactly; for others (escapes, folded lines) positions
    /// fall back to the start of the scalar.
    fn expression_base(&self, span: Span, text: &str) -> Span {
        let written = self.text(span);
        let skip = usize::from(written.starts_with(['"', '\'']));
        if written.get(skip..skip + text.len()) == Some(text) {
            span.sub(skip, text.len())
        } else {
            Span::new(span.offset, 0)
        }
    }
}

fn type_hint(expected: &str) -> String {
    if expected.starts_with("a mapping") {
        "write `key: value` entries, indented below, or `{key: value, ...}`".into()
    } else if expected.contains("2-vector") {
        "write `[x, y]`, e.g. `[l/2, 0]`".into()
    } else if expected.starts_with("a list") {
        "write `[a, b, c]` (`[]` for none)".into()
    } else if expected == "a string" {
        "write a name or text; quote text that YAML reads as a number, a boolean or null (`\"1.0\"`)"
            .into()
    } else if expected.contains("expression") {
        "write a number (`0.5`) or a formula (`l/2`, `pi/2 - psi`)".into()
    } else {
        format!("write {expected}")
    }
}
