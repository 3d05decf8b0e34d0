//! What a node's tag means: the tags serde-saphyr tells apart, and the one kind of node
//! (scalar, list or mapping) each is for.

use granit_parser::Tag;

/// What the tags serde-saphyr tells apart mean for a node (its `SfTag`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TagKind {
    /// No tag.
    None,
    Null,
    Bool,
    Int,
    Float,
    Str,
    /// The bare `!`, which keeps a scalar's text.
    NonSpecific,
    Seq,
    Map,
    Binary,
    Timestamp,
    /// serde-saphyr's unit tags (`!degrees`, `!radians`, `!time`), which it refuses here
    /// since its angle conversions are off.
    Unit,
    Include,
    /// `!!merge`, which makes a `<<` key a merge key whatever its style.
    Merge,
    /// `!!value`, a YAML 1.1 key tag with no meaning here.
    YamlValue,
    /// Any other tag, which leaves the node as if it had none.
    Other,
}

/// The kind of node a tag is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Shape {
    Scalar,
    Sequence,
    Mapping,
}

const YAML_TAGS: &str = "tag:yaml.org,2002:";

impl TagKind {
    /// A tag's meaning as serde-saphyr reads it: `!include` first, then the core schema's
    /// seven, then YAML's other tags and the local ones it knows.
    pub(super) fn of(tag: Option<&Tag>) -> TagKind {
        let Some(tag) = tag else { return TagKind::None };
        let include = ["!include", "tag:yaml.org,2002:include", "tag:yaml.org,2002:!include"];
        if include.iter().any(|prefix| {
            tag.suffix_in_namespace(prefix)
                .is_some_and(|rest| rest.is_empty() || rest.starts_with('#'))
        }) {
            return TagKind::Include;
        }
        match tag.core_suffix() {
            Some("null") => return TagKind::Null,
            Some("bool") => return TagKind::Bool,
            Some("int") => return TagKind::Int,
            Some("float") => return TagKind::Float,
            Some("str") => return TagKind::Str,
            Some("seq") => return TagKind::Seq,
            Some("map") => return TagKind::Map,
            _ => {}
        }
        if let Some(suffix) = tag.suffix_in_namespace(YAML_TAGS) {
            return match suffix.as_ref() {
                "merge" => TagKind::Merge,
                "value" => TagKind::YamlValue,
                "timestamp" => TagKind::Timestamp,
                "binary" => TagKind::Binary,
                "time" | "!time" | "degrees" | "!degrees" | "radians" | "!radians" => TagKind::Unit,
                _ => TagKind::Other,
            };
        }
        match tag.suffix_in_namespace("!").as_deref() {
            Some("") => TagKind::NonSpecific,
            Some("time" | "degrees" | "radians") => TagKind::Unit,
            _ => TagKind::Other,
        }
    }

    /// The one kind of node the tag can be on, if it is for one only.
    pub(super) fn shape(self) -> Option<Shape> {
        match self {
            TagKind::None | TagKind::NonSpecific | TagKind::Other => None,
            TagKind::Seq => Some(Shape::Sequence),
            TagKind::Map => Some(Shape::Mapping),
            _ => Some(Shape::Scalar),
        }
    }

    /// Whether a plain scalar with this tag has its type read from its text.
    pub(super) fn is_untyped(self) -> bool {
        matches!(
            self,
            TagKind::None | TagKind::Merge | TagKind::YamlValue | TagKind::Include | TagKind::Other
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::tree::Value;
    use crate::tree::testing::{items, message, text};

    #[test]
    fn core_tags_decide_a_scalars_type() {
        let values = items(
            "[!!str 1, !!str true, !!int \"12\", !!int -0x10, !!float 3, !!float \"2.5\", \
             !!bool \"false\", ! 12, !foo 12, !foo '12', !!binary aGVsbG8=]",
        );
        let expected = [
            text("1"),
            text("true"),
            Value::Number(12.0),
            Value::Number(-16.0),
            Value::Number(3.0),
            Value::Number(2.5),
            Value::Bool(false),
            text("12"),
            Value::Number(12.0),
            text("12"),
            text("hello"),
        ];
        assert_eq!(values, expected);
        for (source, error) in [
            ("a: !!int 1.5", "invalid u128 at line 1, column 10"),
            ("a: !!int -x", "invalid i128 at line 1, column 10"),
            ("a: !!float x", "invalid floating point at line 1, column 12"),
            ("a: !!binary aGVsbG8", "invalid !!binary base64 at line 1, column 13"),
            ("a: !!str [x]", "unsupported tag `!!str` at line 1, column 10"),
            ("a: !!seq {b: 1}", "unsupported tag `!!seq` at line 1, column 10"),
        ] {
            assert_eq!(message(source), format!("invalid YAML: {error}"));
        }
    }
}
