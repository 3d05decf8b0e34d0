//! Merge keys (`<<`): the entries a merge key's value (a mapping, a list of mappings, or
//! null) adds to its mapping, after the mapping's own and only for the keys it does not have.

use super::{Key, Node, Value};
use std::collections::HashSet;

/// The entries a merge key's value adds: a mapping's, each of a list's mappings' in order,
/// none for null.
pub(super) fn merge_entries(value: Node, merged: &mut Vec<(Key, Node)>) {
    let mut todo = vec![value];
    while let Some(node) = todo.pop() {
        match node.value {
            Value::Map(entries) => merged.extend(entries),
            Value::List(items) => todo.extend(items.into_iter().rev()),
            _ => {}
        }
    }
}

/// The first node of a merge key's value that cannot be merged from: a scalar but null.
pub(super) fn unmergeable(value: &Node) -> Option<&Node> {
    let mut todo = vec![value];
    while let Some(node) = todo.pop() {
        match &node.value {
            Value::Null | Value::Map(_) => {}
            Value::List(items) => todo.extend(items.iter().rev()),
            _ => return Some(node),
        }
    }
    None
}

/// The mapping's entries: those written, then those of its merge keys' values whose keys it
/// does not have yet, the first of a key winning.
pub(super) fn with_merged(
    mut entries: Vec<(Key, Node)>,
    merged: Vec<(Key, Node)>,
) -> Vec<(Key, Node)> {
    if merged.is_empty() {
        return entries;
    }
    let mut seen: HashSet<(String, Option<&str>)> =
        entries.iter().map(|(key, _)| (key.name.clone(), key.not_a_name)).collect();
    for (key, value) in merged {
        if seen.insert((key.name.clone(), key.not_a_name)) {
            entries.push((key, value));
        }
    }
    entries
}

pub(super) const MERGE_VALUE: &str = "YAML merge value must be mapping or sequence of mappings";

#[cfg(test)]
mod tests {
    use crate::diagnostic::Span;
    use crate::tree::Value;
    use crate::tree::testing::{entries, message};

    #[test]
    fn merge_keys_add_the_entries_the_mapping_does_not_have() {
        let source = "base: &b {x: 1, y: 2}\nd:\n  <<: *b\n  y: 3\ne:\n  <<: [{z: 0}, *b]\n";
        let entries = entries(source);
        let Value::Map(d) = &entries[1].1.value else { panic!("expected a map") };
        let read: Vec<(&str, &Value)> =
            d.iter().map(|(key, node)| (key.name.as_str(), &node.value)).collect();
        assert_eq!(read, [("y", &Value::Number(3.0)), ("x", &Value::Number(1.0))]);
        // The merged entry is placed at the alias ("*b" at 31).
        assert_eq!((d[1].0.span, d[1].1.span), (Span::new(31, 2), Span::new(31, 2)));
        let Value::Map(e) = &entries[2].1.value else { panic!("expected a map") };
        let names: Vec<&str> = e.iter().map(|(key, _)| key.name.as_str()).collect();
        assert_eq!(names, ["z", "x", "y"]);
        // An inline mapping's entries are placed at the mapping ("{" at 51).
        assert_eq!((e[0].0.span, e[0].1.span), (Span::new(51, 1), Span::new(51, 1)));
        assert_eq!(
            message("d:\n  <<: [1]\n"),
            "invalid YAML: YAML merge value must be mapping or sequence of mappings at line 2, \
             column 8"
        );
        // A quoted "<<" is an ordinary key.
        let quoted = self::entries("d: {\"<<\": {a: 1}}\n");
        let Value::Map(d) = &quoted[0].1.value else { panic!("expected a map") };
        assert_eq!(d[0].0.name, "<<");
    }
}
