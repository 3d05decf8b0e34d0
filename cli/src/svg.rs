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

/// No NaN or infinity anywhere in `svg`, every number in its attributes finite, and the
/// document whole: what every figure's tests check.
#[cfg(test)]
pub fn assert_all_numbers_finite(svg: &str) {
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
    for attribute in svg.split('"').skip(1).step_by(2) {
        for word in attribute.split([' ', ',', '(', ')']).filter(|w| !w.is_empty()) {
            if let Ok(number) = word.parse::<f64>() {
                assert!(number.is_finite(), "{word} in {svg}");
            }
        }
    }
    assert!(svg.starts_with("<svg ") && svg.ends_with("</svg>\n"), "{svg}");
}
