//! Command-line assignments `name=value,name=value`, where a value is a number or a
//! constant expression (`pi/2`, `82*pi/180`), checked against the names a model declares.

use model_spec::Span;

/// One `name=value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    pub name: String,
    pub value: f64,
}

/// Parses `text` (the value of `flag`); every name must be in `known` (described as `kind`).
pub fn parse(
    flag: &str,
    text: &str,
    known: &[&str],
    kind: &str,
) -> Result<Vec<Assignment>, String> {
    let mut assignments: Vec<Assignment> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|item| !item.is_empty()) {
        let Some((name, value_text)) = item.split_once('=') else {
            return Err(format!("{flag}: `{item}` is not `name=value`"));
        };
        let name = name.trim();
        if !known.contains(&name) {
            return Err(format!(
                "{flag}: {}",
                model_spec::diagnostic::unknown_name(name, kind, known)
            ));
        }
        if assignments.iter().any(|a| a.name == name) {
            return Err(format!("{flag}: `{name}` is given twice"));
        }
        let value = model_spec::expr::parse(value_text.trim(), Span::default())
            .and_then(|expr| expr.eval(&|_| None))
            .map_err(|d| {
                format!(
                    "{flag}: the value of `{name}`, `{}`, is not a number: {}",
                    value_text.trim(),
                    d.message
                )
            })?;
        assignments.push(Assignment { name: name.to_string(), value });
    }
    Ok(assignments)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_may_be_constant_expressions() {
        let parsed = parse("--q", "phi1=pi/2, x=0.5", &["phi1", "x"], "coordinate").unwrap();
        assert_eq!(parsed[0].value, std::f64::consts::FRAC_PI_2);
        assert_eq!(parsed[1], Assignment { name: "x".into(), value: 0.5 });
    }

    #[test]
    fn unknown_names_and_bad_values_are_explained() {
        let error = parse("--q", "phi9=1", &["phi1"], "coordinate").unwrap_err();
        assert!(error.contains("`phi9` is not a coordinate") && error.contains("phi1"), "{error}");
        assert!(
            parse("--q", "phi1=abc", &["phi1"], "coordinate").unwrap_err().contains("not a number")
        );
        assert!(parse("--q", "phi1", &["phi1"], "coordinate").unwrap_err().contains("name=value"));
        assert!(parse("--q", "phi1=1/0", &["phi1"], "coordinate").is_err());
    }
}
