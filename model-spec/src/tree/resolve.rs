//! A scalar's type, as serde-saphyr read it with `strict_booleans`: its tag first, then
//! for a plain untyped scalar null (empty, `~`, `null`), a YAML 1.2 boolean, an integer
//! (signs, `0x`, `0o`, `0b`, `_` between digits), a float (`1e3`, `.5`, `.inf`, `.nan`) and
//! else a string; a quoted or block scalar is a string.

use super::Value;
use super::tags::TagKind;
use granit_parser::ScalarStyle;
use std::borrow::Cow;

/// A scalar read as the type its tag and text give it, before it becomes a value or a key:
/// a key keeps an integer's exact digits, which a value's `f64` may not.
#[derive(Clone)]
pub(super) enum Scalar {
    Null,
    Bool(bool),
    Signed(i128),
    Unsigned(u128),
    Float(f64),
    Text(String),
}

impl Scalar {
    pub(super) fn into_value(self) -> Value {
        match self {
            Scalar::Null => Value::Null,
            Scalar::Bool(b) => Value::Bool(b),
            Scalar::Signed(n) => Value::Number(n as f64),
            Scalar::Unsigned(n) => Value::Number(n as f64),
            Scalar::Float(x) => Value::Number(x),
            Scalar::Text(text) => Value::String(text),
        }
    }

    /// The key's name and what it is when not a string, as serde handed a key's value to the
    /// old key visitor (`v.to_string()` of the integer, float or boolean).
    pub(super) fn key_name(&self) -> (String, Option<&'static str>) {
        match self {
            Scalar::Null => ("null".to_string(), Some(Value::Null.describe())),
            Scalar::Bool(b) => (b.to_string(), Some(Value::Bool(*b).describe())),
            Scalar::Signed(n) => (n.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Unsigned(n) => (n.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Float(x) => (x.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Text(text) => (text.clone(), None),
        }
    }
}

/// A scalar as serde-saphyr's `deserialize_any` read it: tags first, then for a plain
/// untyped scalar null, boolean, integer, float and string in that order; a float that is
/// not finite is refused unless `keep_non_finite`. An error is its message, which the builder
/// places at the scalar.
pub(super) fn resolve(
    text: Cow<'_, str>,
    style: ScalarStyle,
    kind: TagKind,
    keep_non_finite: bool,
) -> Result<Scalar, String> {
    let error = |message: &str| message.to_string();
    if is_null(kind, &text, style) {
        return Ok(Scalar::Null);
    }
    match kind {
        TagKind::Null => return Err(error("unexpected value for unit")),
        TagKind::Bool => {
            return yaml12_bool(yaml_trim(&text))
                .map(Scalar::Bool)
                .ok_or_else(|| error("invalid boolean (strict mode expects true/false)"));
        }
        TagKind::Int => {
            let trimmed = yaml_trim(&text);
            let ty = if trimmed.starts_with('-') { "invalid i128" } else { "invalid u128" };
            return integer(trimmed).ok_or_else(|| error(ty));
        }
        TagKind::Float => {
            let value = tagged_float(&text).ok_or_else(|| error("invalid floating point"))?;
            return finite(value, &text, keep_non_finite);
        }
        TagKind::Unit => return Err(error("invalid floating point")),
        _ => {}
    }
    if !style.is_plain() || !kind.is_untyped() {
        return match kind {
            TagKind::Binary => {
                let bytes = base64(&text).ok_or_else(|| error("invalid !!binary base64"))?;
                String::from_utf8(bytes).map(Scalar::Text).map_err(|_| {
                    error(
                        "!!binary scalar is not valid UTF-8 so cannot be stored into string. \
                         If you just use !!binary for documentation/annotation, set \
                         ignore_binary_tag_for_string in Options",
                    )
                })
            }
            TagKind::Timestamp => Err(error("cannot deserialize tagged scalar into string")),
            _ => Ok(Scalar::Text(text.into_owned())),
        };
    }
    let trimmed = yaml_trim(&text);
    if let Some(b) = yaml12_bool(trimmed) {
        return Ok(Scalar::Bool(b));
    }
    // Every number starts so (`inf` and `nan` stay text); most names do not, and skip
    // the readings below.
    let numeric = |b: &u8| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.');
    if !trimmed.as_bytes().first().is_some_and(numeric) || is_signed_nan(trimmed) {
        return Ok(Scalar::Text(text.into_owned()));
    }
    if let Some(integer) = integer(trimmed) {
        return Ok(integer);
    }
    if !keeps_integer_spelling(trimmed)
        && let Some(value) = non_finite(trimmed).or_else(|| decimal(trimmed))
    {
        return finite(value, &text, keep_non_finite);
    }
    Ok(Scalar::Text(text.into_owned()))
}

/// A float, refused when not finite unless the caller keeps those.
fn finite(value: f64, text: &str, keep_non_finite: bool) -> Result<Scalar, String> {
    if value.is_finite() || keep_non_finite {
        Ok(Scalar::Float(value))
    } else {
        Err(format!("non-finite float `{text}` rejected by the configured policy"))
    }
}

/// The padding serde-saphyr trims before reading a number or a boolean.
fn yaml_trim(text: &str) -> &str {
    // ASCII bytes, so that the cuts fall between characters.
    let padding = |b: &u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n');
    let bytes = text.as_bytes();
    let start = bytes.iter().position(|b| !padding(b)).unwrap_or(bytes.len());
    let end = bytes.iter().rposition(|b| !padding(b)).map_or(start, |last| last + 1);
    &text[start..end]
}

/// The YAML 1.2 core schema's spellings of null.
fn is_null_spelling(text: &str) -> bool {
    matches!(text, "" | "~" | "null" | "Null" | "NULL")
}

/// Whether a scalar is null: a null spelling, plain and untyped, or in any style under
/// `!!null`.
pub(super) fn is_null(kind: TagKind, text: &str, style: ScalarStyle) -> bool {
    is_null_spelling(text) && (kind == TagKind::Null || (kind.is_untyped() && style.is_plain()))
}

/// The YAML 1.2 booleans, the only ones with `strict_booleans` (`yes`, `on`, `y` stay text).
fn yaml12_bool(trimmed: &str) -> Option<bool> {
    match trimmed {
        "true" | "True" | "TRUE" => Some(true),
        "false" | "False" | "FALSE" => Some(false),
        _ => None,
    }
}

/// `+.nan` and `-.nan`, which YAML's core schema leaves a string.
fn is_signed_nan(trimmed: &str) -> bool {
    trimmed.strip_prefix(['+', '-']).is_some_and(|rest| matches!(rest, ".nan" | ".NaN" | ".NAN"))
}

/// The radix an integer's prefix gives, and its digits.
fn radix_and_digits(unsigned: &str) -> (u32, &str) {
    for (prefixes, radix) in [(["0x", "0X"], 16), (["0o", "0O"], 8), (["0b", "0B"], 2)] {
        if let Some(digits) = prefixes.iter().find_map(|prefix| unsigned.strip_prefix(prefix)) {
            return (radix, digits);
        }
    }
    (10, unsigned)
}

/// The digits' value, with `_` allowed between two digits; `None` when empty, invalid or
/// past 128 bits.
fn digits_value(digits: &str, radix: u32) -> Option<u128> {
    let bytes = digits.as_bytes();
    let mut value: u128 = 0;
    let mut any = false;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'_' {
            let between =
                i > 0 && bytes[i - 1] != b'_' && bytes.get(i + 1).is_some_and(|&n| n != b'_');
            if !between {
                return None;
            }
            continue;
        }
        let digit = (b as char).to_digit(16).filter(|&d| d < radix)?;
        value = value.checked_mul(u128::from(radix))?.checked_add(u128::from(digit))?;
        any = true;
    }
    any.then_some(value)
}

/// The magnitude of an integer without its sign, decimal ones refused with a leading zero.
fn magnitude(unsigned: &str) -> Option<u128> {
    match radix_and_digits(unsigned) {
        (10, digits) if digits.starts_with('0') && digits != "0" => None,
        (radix, digits) => digits_value(digits, radix),
    }
}

/// A trimmed scalar as an integer: signed when written with `-`, as serde-saphyr reads it
/// into `i128` or `u128`.
fn integer(trimmed: &str) -> Option<Scalar> {
    if let Some(unsigned) = trimmed.strip_prefix('-') {
        let magnitude = magnitude(unsigned)?;
        let value = if magnitude == i128::MIN.unsigned_abs() {
            i128::MIN
        } else {
            -i128::try_from(magnitude).ok()?
        };
        Some(Scalar::Signed(value))
    } else {
        magnitude(trimmed.strip_prefix('+').unwrap_or(trimmed)).map(Scalar::Unsigned)
    }
}

/// Whether a trimmed scalar that is no integer must stay text rather than be read as a
/// float: a radix prefix, or decimal digits with `_`, would otherwise lose their meaning.
fn keeps_integer_spelling(trimmed: &str) -> bool {
    let unsigned = trimmed.strip_prefix(['+', '-']).unwrap_or(trimmed);
    radix_and_digits(unsigned).0 != 10
        || (!unsigned.starts_with('0')
            && unsigned.contains('_')
            && unsigned.bytes().all(|b| b.is_ascii_digit() || b == b'_'))
}

/// A `!!float` scalar's value: a trimmed float's, or an integer's, so that `0x10` is 16 and
/// `-0` is -0.0, or for `-.nan` a NaN with its sign.
fn tagged_float(text: &str) -> Option<f64> {
    let t = yaml_trim(text);
    if is_signed_nan(t) {
        return Some(f64::NAN.copysign(if t.starts_with('-') { -1.0 } else { 1.0 }));
    }
    if let Some(value) = non_finite(t) {
        return Some(value);
    }
    match integer(t) {
        Some(Scalar::Signed(0)) => Some(-0.0),
        Some(Scalar::Signed(n)) => Some(n as f64),
        Some(Scalar::Unsigned(n)) => Some(n as f64),
        _ => decimal(t),
    }
}

/// `.inf`, `-.inf` and `.nan` (signs allowed, three cases each).
fn non_finite(trimmed: &str) -> Option<f64> {
    let (negative, unsigned) = match trimmed.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, trimmed.strip_prefix('+').unwrap_or(trimmed)),
    };
    match unsigned {
        ".nan" | ".NaN" | ".NAN" => Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" if negative => Some(f64::NEG_INFINITY),
        ".inf" | ".Inf" | ".INF" => Some(f64::INFINITY),
        _ => None,
    }
}

/// Rust's reading of a trimmed decimal float: finite, or infinite for a numeral too large
/// for `f64` (`1e999`), but not for `inf` or `nan`.
fn decimal(trimmed: &str) -> Option<f64> {
    let parsed = trimmed.parse::<f64>().ok()?;
    let unsigned = trimmed.strip_prefix(['+', '-']).unwrap_or(trimmed);
    (parsed.is_finite()
        || (parsed.is_infinite() && unsigned.as_bytes().first().is_some_and(u8::is_ascii_digit)))
    .then_some(parsed)
}

/// The bytes of a `!!binary` scalar (base64, with ASCII whitespace anywhere).
fn base64(text: &str) -> Option<Vec<u8>> {
    let clean: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if !clean.len().is_multiple_of(4) {
        return None;
    }
    let mut bytes = Vec::with_capacity(clean.len() / 4 * 3);
    let chunks = clean.len() / 4;
    for (index, chunk) in clean.chunks(4).enumerate() {
        let pad = chunk.iter().rev().take_while(|&&b| b == b'=').count();
        if pad > 2 || (pad > 0 && index + 1 != chunks) {
            return None;
        }
        let mut triple = 0u32;
        for &b in &chunk[..4 - pad] {
            let sextet = match b {
                b'A'..=b'Z' => b - b'A',
                b'a'..=b'z' => b - b'a' + 26,
                b'0'..=b'9' => b - b'0' + 52,
                b'+' => 62,
                b'/' => 63,
                _ => return None,
            };
            triple = (triple << 6) | u32::from(sextet);
        }
        triple <<= 6 * pad;
        // Padding must not hide set bits.
        if triple & ((1 << (8 * pad)) - 1) != 0 {
            return None;
        }
        bytes.extend_from_slice(&triple.to_be_bytes()[1..4 - pad]);
    }
    Some(bytes)
}

#[cfg(test)]
mod tests {
    use crate::diagnostic::Span;
    use crate::tree::testing::{entries, items, message, text};
    use crate::tree::{Value, parse_document, parse_with_non_finite_numbers};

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
    fn null_is_empty_a_tilde_or_null_in_three_cases_when_plain() {
        let values = items("[~, null, Null, NULL, nULL, '', \"~\", !!null ~, !!str ~, !!str]");
        let expected = [
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
            text("nULL"),
            text(""),
            text("~"),
            Value::Null,
            text("~"),
            text(""),
        ];
        assert_eq!(values, expected);
        // A key without a value has an empty one, placed at the colon.
        let entries = entries("a:\nb: 1\n");
        assert_eq!(entries[0].1.value, Value::Null);
        assert_eq!(entries[0].1.span, Span::new(1, 0));
        assert_eq!(
            message("a: !!null x"),
            "invalid YAML: unexpected value for unit at line 1, column 11"
        );
    }

    #[test]
    fn booleans_are_yaml_1_2_only() {
        let values = items("[true, True, TRUE, false, False, FALSE, tRUE, yes, no, on, off, y, n]");
        assert_eq!(values[..6], [true, true, true, false, false, false].map(Value::Bool));
        let spelled = ["tRUE", "yes", "no", "on", "off", "y", "n"];
        assert_eq!(values[6..], spelled.map(text));
        assert_eq!(
            message("a: !!bool yes"),
            "invalid YAML: invalid boolean (strict mode expects true/false) at line 1, column 11"
        );
    }

    #[test]
    fn integers_take_signs_radix_prefixes_and_underscores() {
        let values =
            items("[0, +7, -7, 0x1F, 0X1f, -0x10, 0o17, 0b101, 1_000, 0x, 0x_1, 1__0, _1, 1_]");
        let numbers = [0.0, 7.0, -7.0, 31.0, 31.0, -16.0, 15.0, 5.0, 1000.0];
        assert_eq!(values[..9], numbers.map(Value::Number));
        assert_eq!(values[9..], ["0x", "0x_1", "1__0", "_1", "1_"].map(text));
        // `-0` is the integer 0, positive; `-0.0` is the float, negative.
        let zeros = items("[-0, -0.0]");
        let [Value::Number(integer), Value::Number(float)] = zeros[..] else { panic!("{zeros:?}") };
        assert!(integer.is_sign_positive() && float.is_sign_negative());
    }

    #[test]
    fn a_leading_zero_or_more_than_128_bits_make_a_decimal_a_float() {
        // 41 nines, past u128 (39 digits): the nearest f64 is 1e41.
        let zeros = "0".repeat(41);
        let values = items(&format!("[010, -010, {}, 1_{zeros}]", "9".repeat(41)));
        assert_eq!(values[..3], [10.0, -10.0, 1e41].map(Value::Number));
        // With `_` it stays text rather than lose digits.
        assert_eq!(values[3], text(&format!("1_{zeros}")));
        // A key keeps an integer's digits, which the f64 of a value would round.
        let keys = entries(
            "340282366920938463463374607431768211455: a\n\
             -170141183460469231731687303715884105728: b\n",
        );
        assert_eq!(keys[0].0.name, "340282366920938463463374607431768211455");
        assert_eq!(keys[1].0.name, "-170141183460469231731687303715884105728");
        assert_eq!(keys[0].0.not_a_name, Some("a number"));
    }

    #[test]
    fn floats_are_read_as_yaml_1_2_spells_them() {
        let values = items(
            "[1e3, 1E3, .5, -.5, +.5, 5., 1.5e-3, 1e-999, inf, nan, infinity, -.nan, +.NaN, 1.2.3, e5]",
        );
        let numbers = [1000.0, 1000.0, 0.5, -0.5, 0.5, 5.0, 0.0015, 0.0];
        assert_eq!(values[..8], numbers.map(Value::Number));
        let spelled = ["inf", "nan", "infinity", "-.nan", "+.NaN", "1.2.3", "e5"];
        assert_eq!(values[8..], spelled.map(text));
    }

    #[test]
    fn non_finite_floats_are_refused_unless_kept() {
        for (source, spelled, column) in [
            ("a: .inf", ".inf", 4),
            ("a: [1, -.INF]", "-.INF", 8),
            ("a: 1e999", "1e999", 4),
            ("a: !!float .nan", ".nan", 12),
        ] {
            assert_eq!(
                message(source),
                format!(
                    "invalid YAML: non-finite float `{spelled}` rejected by the configured \
                     policy at line 1, column {column}"
                )
            );
        }
        let kept =
            parse_with_non_finite_numbers("[.inf, -.Inf, .NaN, 1e999, -1e999, !!float -.nan]");
        let Value::List(items) = kept.unwrap().value else { panic!("expected a list") };
        let numbers: Vec<f64> = items
            .iter()
            .map(|node| match node.value {
                Value::Number(x) => x,
                ref other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(numbers[..2], [f64::INFINITY, f64::NEG_INFINITY]);
        assert!(numbers[2].is_nan());
        assert_eq!(numbers[3..5], [f64::INFINITY, f64::NEG_INFINITY]);
        assert!(numbers[5].is_nan() && numbers[5].is_sign_negative());
    }

    #[test]
    fn quoted_and_block_scalars_are_strings() {
        let source = "a: \"1\"\nb: 'true'\nc: |\n  3\nd: >-\n  1e3\n   x\ne: \"tab\\there\"\n";
        let values: Vec<Value> = entries(source).into_iter().map(|(_, node)| node.value).collect();
        assert_eq!(values, ["1", "true", "3\n", "1e3\n x", "tab\there"].map(text));
    }

    #[test]
    fn number_keys_are_named_by_their_value() {
        let source = "0x10: a\n1.50: b\n1e3: c\n\"0x10\": d\nTrue: e\n";
        let names: Vec<String> = entries(source).into_iter().map(|(key, _)| key.name).collect();
        assert_eq!(names, ["16", "1.5", "1000", "0x10", "true"]);
    }
}
