//! What every SVG the CLI writes shares: text escaped one way, for the figures (`plot`), the
//! drawing of a model (`exo draw`) and the stick figure of a step (`exo walk`).

/// Text as XML character data: markup escaped, and the control characters XML 1.0 does not
/// allow left out.
pub fn escape(text: &str) -> String {
    let mut escaped = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => escaped.push_str("&amp;"),
            '<' => escaped.push_str("&lt;"),
            '>' => escaped.push_str("&gt;"),
            '"' => escaped.push_str("&quot;"),
            '\t' | '\n' | '\r' => escaped.push(c),
            c if c.is_control() => {}
            c => escaped.push(c),
        }
    }
    escaped
}
