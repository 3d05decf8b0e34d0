//! The YAML document as a tree of nodes that remember where they are in the file.
//!
//! `serde-saphyr` parses the YAML and gives every node its position; this module keeps the
//! tree generic (maps, lists, scalars) so that the schema reader can report every unknown
//! key, missing field and wrong type of a file at once. A derived `Deserialize` for the
//! model types would stop at the first one.

use crate::diagnostic::{Diagnostic, ErrorKind, Span};
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{DuplicateKeyPolicy, Options, Spanned};
use std::fmt;

/// A YAML node and where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub value: Value,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Bool(bool),
    /// A number; its text is read back from the file so that `0.45` stays `0.45`.
    Number(f64),
    String(String),
    List(Vec<Node>),
    /// Entries in file order; duplicate keys are kept so that they can be reported.
    Map(Vec<(Key, Node)>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The key's text; for a key that is not a string, its text as written (`1`, `true`)
    /// or, for a list or mapping, what it is.
    pub name: String,
    pub span: Span,
    /// `None` for a string; otherwise what the key is ("a number", …), and the schema
    /// reader reports it, since every key of the format is a name.
    pub not_a_name: Option<&'static str>,
}

impl Value {
    /// How a node of this type is named in a "wrong type" message.
    pub fn describe(&self) -> &'static str {
        match self {
            Value::Null => "nothing (null)",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::List(_) => "a list",
            Value::Map(_) => "a mapping",
        }
    }
}

/// The options every YAML file of the project is read with (model files, and the CLI's
/// scenarios and tables): YAML 1.2 booleans only, so that a normal force `N` or a coordinate
/// `y` stays a name instead of becoming the YAML 1.1 boolean `false`/`true`; the parser's
/// budgets against alias bombs and deep nesting, with room for every file within the size
/// limit.
pub fn yaml_options() -> Options {
    let mut options = Options::default();
    options.strict_booleans = true;
    // The parser's default budget (250,000 nodes, 10⁶ events) refuses a model of 100,000
    // parameters, a few nodes each; the file's size is capped before parsing
    // ([`crate::load::MAX_FILE_BYTES`], 16 MiB), and a node takes at least two bytes, so
    // these caps bound nothing a file within it can hold while keeping the alias, anchor
    // and depth limits that stop expansion bombs.
    let bytes = crate::load::MAX_FILE_BYTES as usize;
    let mut budget = serde_saphyr::budget::Budget::default();
    budget.max_nodes = bytes / 2;
    budget.max_events = bytes;
    options.budget = Some(budget);
    options
}

/// A YAML error's first line, without the parser's source snippet (the caller shows its own).
pub fn yaml_error_message(error: &serde_saphyr::Error) -> String {
    let message = error.without_snippet().to_string();
    message.lines().next().unwrap_or("invalid YAML").to_string()
}

/// Parses a YAML document into a [`Node`] tree.
pub fn parse_document(source: &str) -> Result<Node, Diagnostic> {
    parse_with(source, yaml_options())
}

/// [`parse_document`] keeping `.nan` and `.inf` as numbers, for a reader that reports each
/// at its place ([`crate::input::InputFile`]) rather than the parser stopping at the first.
pub(crate) fn parse_with_non_finite_numbers(source: &str) -> Result<Node, Diagnostic> {
    let mut options = yaml_options();
    options.non_finite_float_policy = serde_saphyr::options::NonFiniteFloatPolicy::PassThrough;
    parse_with(source, options)
}

fn parse_with(source: &str, mut options: Options) -> Result<Node, Diagnostic> {
    // Duplicates reach the schema reader, which names both places.
    options.duplicate_keys = DuplicateKeyPolicy::PassThrough;
    let raw: Spanned<Value> =
        serde_saphyr::from_str_with_options(source, options).map_err(|error| {
            let span = error.location().map_or(Span::default(), |l| {
                Span::new(offset_of(source, l.line() as usize, l.column() as usize), 0)
            });
            let message = yaml_error_message(&error);
            Diagnostic::new(ErrorKind::YamlSyntax, span, format!("invalid YAML: {message}"))
                .with_hint("check indentation, colons after keys, and matching brackets")
        })?;
    Ok(convert(raw))
}

/// Byte offset of a 1-based line and character column (clamped to the text).
pub(crate) fn offset_of(source: &str, line: usize, column: usize) -> usize {
    let line_start =
        source.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>();
    let rest = &source[line_start.min(source.len())..];
    line_start + rest.chars().take(column.saturating_sub(1)).map(char::len_utf8).sum::<usize>()
}

fn span_of<T>(spanned: &Spanned<T>) -> Span {
    let span = spanned.referenced.span();
    Span::new(span.byte_offset().unwrap_or(0) as usize, span.byte_len().unwrap_or(0) as usize)
}

/// A parsed node with its span; its children were made nodes as they were parsed, so the
/// tree is built once.
fn convert(raw: Spanned<Value>) -> Node {
    Node { span: span_of(&raw), value: raw.value }
}

/// What serde-saphyr hands over for a node, wrapped in its [`Spanned`].
impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(ValueVisitor)
    }
}

struct ValueVisitor;

impl<'de> Visitor<'de> for ValueVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a YAML value")
    }
    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }
    fn visit_i128<E>(self, v: i128) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }
    fn visit_u128<E>(self, v: u128) -> Result<Value, E> {
        Ok(Value::Number(v as f64))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
        Ok(Value::Number(v))
    }
    fn visit_str<E>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut access: A) -> Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = access.next_element::<Spanned<Value>>()? {
            items.push(convert(item));
        }
        Ok(Value::List(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<Value, A::Error> {
        let mut entries = Vec::new();
        while let Some(key) = access.next_key::<Spanned<KeyText>>()? {
            let value = access.next_value::<Spanned<Value>>()?;
            let key_span = span_of(&key);
            let KeyText { text, not_a_name } = key.value;
            entries.push((Key { name: text, span: key_span, not_a_name }, convert(value)));
        }
        Ok(Value::Map(entries))
    }
}

/// A mapping key: any node is accepted here, so that a key of the wrong type (`1:`, `true:`,
/// `[a, b]:`) is reported by the schema reader with the file's other mistakes rather than
/// failing the whole parse.
struct KeyText {
    text: String,
    not_a_name: Option<&'static str>,
}

impl KeyText {
    fn other(text: impl ToString, value: &Value) -> KeyText {
        KeyText { text: text.to_string(), not_a_name: Some(value.describe()) }
    }
}

impl<'de> Deserialize<'de> for KeyText {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl<'de> Visitor<'de> for KeyVisitor {
            type Value = KeyText;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a mapping key (a name)")
            }
            fn visit_str<E>(self, v: &str) -> Result<KeyText, E> {
                Ok(KeyText { text: v.to_string(), not_a_name: None })
            }
            fn visit_bool<E>(self, v: bool) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Bool(v)))
            }
            fn visit_i64<E>(self, v: i64) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Number(v as f64)))
            }
            fn visit_u64<E>(self, v: u64) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Number(v as f64)))
            }
            fn visit_i128<E>(self, v: i128) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Number(v as f64)))
            }
            fn visit_u128<E>(self, v: u128) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Number(v as f64)))
            }
            fn visit_f64<E>(self, v: f64) -> Result<KeyText, E> {
                Ok(KeyText::other(v, &Value::Number(v)))
            }
            fn visit_unit<E>(self) -> Result<KeyText, E> {
                Ok(KeyText::other("null", &Value::Null))
            }
            fn visit_none<E>(self) -> Result<KeyText, E> {
                Ok(KeyText::other("null", &Value::Null))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut access: A) -> Result<KeyText, A::Error> {
                while access.next_element::<de::IgnoredAny>()?.is_some() {}
                Ok(KeyText::other("a list", &Value::List(Vec::new())))
            }
            fn visit_map<A: MapAccess<'de>>(self, mut access: A) -> Result<KeyText, A::Error> {
                while access.next_entry::<de::IgnoredAny, de::IgnoredAny>()?.is_some() {}
                Ok(KeyText::other("a mapping", &Value::Map(Vec::new())))
            }
        }
        deserializer.deserialize_any(KeyVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_know_their_byte_ranges() {
        let source = "name: foo\nlist: [1, 2.5]\n";
        let node = parse_document(source).unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries[0].0.name, "name");
        assert_eq!(entries[0].0.span, Span::new(0, 4));
        assert_eq!(entries[0].1.span, Span::new(6, 3));
        let Value::List(items) = &entries[1].1.value else { panic!("expected a list") };
        assert_eq!(items[1].value, Value::Number(2.5));
        assert_eq!(&source[items[1].span.offset..][..items[1].span.len], "2.5");
    }

    #[test]
    fn one_letter_names_are_not_yaml_1_1_booleans() {
        let node = parse_document("normal: N\nat: [x, y]\nflag: true\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries[0].1.value, Value::String("N".into()));
        let Value::List(items) = &entries[1].1.value else { panic!("expected a list") };
        assert_eq!(items[1].value, Value::String("y".into()));
        assert_eq!(entries[2].1.value, Value::Bool(true));
    }

    #[test]
    fn keys_that_are_not_strings_are_kept_with_their_type() {
        let node = parse_document("1: a\ntrue: b\n~: c\n[x, y]: d\n{k: v}: e\nname: f\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        let types: Vec<Option<&str>> = entries.iter().map(|(key, _)| key.not_a_name).collect();
        assert_eq!(
            types,
            [
                Some("a number"),
                Some("a boolean"),
                Some("nothing (null)"),
                Some("a list"),
                Some("a mapping"),
                None
            ]
        );
        assert_eq!(entries[0].0.name, "1");
    }

    #[test]
    fn duplicate_keys_are_kept_for_the_reader() {
        let node = parse_document("a: 1\na: 2\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries.len(), 2);
    }

    #[test]
    fn syntax_errors_have_a_position() {
        let error = parse_document("a: [1, 2\nb: 3\n").unwrap_err();
        assert_eq!(error.kind, ErrorKind::YamlSyntax);
    }
}
