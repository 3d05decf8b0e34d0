//! What the tree's unit tests share: a document read as its mapping's entries or its list's
//! values, the message of a document refused, and a string value.

use super::{Key, Node, Value, parse_document};
use crate::diagnostic::ErrorKind;

pub(super) fn entries(source: &str) -> Vec<(Key, Node)> {
    match parse_document(source).unwrap().value {
        Value::Map(entries) => entries,
        other => panic!("expected a mapping, got {other:?}"),
    }
}

pub(super) fn items(source: &str) -> Vec<Value> {
    match parse_document(source).unwrap().value {
        Value::List(items) => items.into_iter().map(|node| node.value).collect(),
        other => panic!("expected a list, got {other:?}"),
    }
}

pub(super) fn message(source: &str) -> String {
    let error = parse_document(source).unwrap_err();
    assert_eq!(error.kind, ErrorKind::YamlSyntax);
    error.message
}

pub(super) fn text(value: &str) -> Value {
    Value::String(value.to_string())
}
