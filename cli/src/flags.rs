//! Parsers of flag values, used by clap (`value_parser`), so that a malformed value of any
//! flag is a command-line error with the same exit code (2) and JSON shape: `name=value`
//! lists (`--q`, `--params`), grids `FROM:TO:COUNT`, and numbers that must be positive or
//! finite. Values may be constant expressions (`pi/2`, `82*pi/180`). Names are checked
//! against the model later ([`Assignments::resolve`]), once the model file is read.

use crate::failure::Problem;
use exo_model_spec::input::{ConstantError, constant};
use thiserror::Error;

/// What is wrong with a flag's value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlagValueError {
    #[error("`{0}` is not `name=value`")]
    NotAnAssignment(String),
    #[error("`{0}` is given twice")]
    Repeated(String),
    #[error("the value of `{name}`, `{text}`, is not a number: {reason}")]
    NotANumber { name: String, text: String, reason: String },
    #[error("`{0}` is not FROM:TO:COUNT")]
    NotAGrid(String),
    #[error("`{0}` is not a whole number of points")]
    NotACount(String),
    #[error("needs 0 < FROM <= TO and 1 to 10,000 points, got {0}")]
    GridOutOfRange(String),
    #[error(transparent)]
    Constant(#[from] ConstantError),
    #[error("must be a positive number, not `{0}`")]
    NotPositive(String),
}

/// `name=value,name=value`, in the order given.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Assignments {
    /// The flag's value as written, for titles and messages that quote it.
    pub text: String,
    pub values: Vec<(String, f64)>,
}

impl Assignments {
    pub fn parse(text: &str) -> Result<Assignments, FlagValueError> {
        let mut assignments: Vec<(String, f64)> = Vec::new();
        for item in text.split(',').map(str::trim).filter(|item| !item.is_empty()) {
            let Some((name, value_text)) = item.split_once('=') else {
                return Err(FlagValueError::NotAnAssignment(item.to_string()));
            };
            let name = name.trim();
            if name.is_empty() {
                return Err(FlagValueError::NotAnAssignment(item.to_string()));
            }
            if assignments.iter().any(|(known, _)| known == name) {
                return Err(FlagValueError::Repeated(name.to_string()));
            }
            let value_text = value_text.trim();
            let value = constant(value_text).map_err(|error| FlagValueError::NotANumber {
                name: name.to_string(),
                text: value_text.to_string(),
                reason: error.reason,
            })?;
            assignments.push((name.to_string(), value));
        }
        Ok(Assignments { text: text.trim().to_string(), values: assignments })
    }

    /// The places among `known` (described as `kind`) of the names, with their values; a
    /// name the model lacks is an error of `flag`.
    pub fn resolve(
        &self,
        flag: &str,
        known: &[&str],
        kind: &str,
    ) -> Result<Vec<(usize, f64)>, Problem> {
        self.values
            .iter()
            .map(|(name, value)| match known.iter().position(|k| k == name) {
                Some(place) => Ok((place, *value)),
                None => Err(Problem::flag(
                    flag,
                    exo_model_spec::diagnostic::unknown_name(name, kind, known),
                )),
            })
            .collect()
    }

    /// A vector over `known` (zeros where not given), for `--q`, `--qd`, `--qdd`.
    pub fn vector(&self, flag: &str, known: &[&str], kind: &str) -> Result<Vec<f64>, Problem> {
        let mut values = vec![0.0; known.len()];
        for (place, value) in self.resolve(flag, known, kind)? {
            values[place] = value;
        }
        Ok(values)
    }
}

/// `FROM:TO:COUNT`: COUNT evenly spaced values from FROM to TO, both positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

impl Grid {
    pub fn parse(text: &str) -> Result<Grid, FlagValueError> {
        let parts: Vec<&str> = text.split(':').collect();
        let [from, to, count] = parts.as_slice() else {
            return Err(FlagValueError::NotAGrid(text.to_string()));
        };
        let (from, to) = (constant(from)?, constant(to)?);
        let count: usize =
            count.trim().parse().map_err(|_| FlagValueError::NotACount(count.to_string()))?;
        if count == 0 || count > 10_000 || !(from > 0.0 && to >= from) {
            return Err(FlagValueError::GridOutOfRange(text.to_string()));
        }
        Ok(Grid { from, to, count })
    }

    pub fn values(&self) -> Vec<f64> {
        let (from, to, count) = (self.from, self.to, self.count);
        (0..count)
            .map(
                |k| {
                    if count == 1 {
                        from
                    } else {
                        from + (to - from) * k as f64 / (count - 1) as f64
                    }
                },
            )
            .collect()
    }
}

/// A number that must be positive (a height, a length, a duration).
pub fn positive(text: &str) -> Result<f64, FlagValueError> {
    let value = constant(text)?;
    if value > 0.0 { Ok(value) } else { Err(FlagValueError::NotPositive(text.to_string())) }
}

/// Any finite number (a stiffness, an angle).
pub fn finite(text: &str) -> Result<f64, FlagValueError> {
    Ok(constant(text)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_may_be_constant_expressions() {
        let parsed = Assignments::parse("phi1=pi/2, x=0.5").unwrap();
        assert_eq!(parsed.values[0], ("phi1".to_string(), std::f64::consts::FRAC_PI_2));
        assert_eq!(parsed.values[1], ("x".to_string(), 0.5));
    }

    #[test]
    fn unknown_names_and_bad_values_are_explained() {
        let message = |text: &str| Assignments::parse(text).unwrap_err().to_string();
        assert!(message("phi1=abc").contains("not a number"));
        assert!(message("phi1").contains("name=value"));
        assert!(message("phi1=1/0").contains("division by zero"), "{}", message("phi1=1/0"));
        assert!(message("phi1=1e308*10").contains("does not evaluate to a finite number"));
        assert!(message("a=1,a=2").contains("given twice"));
        let parsed = Assignments::parse("phi9=1").unwrap();
        let error = parsed.resolve("--q", &["phi1"], "coordinate").unwrap_err();
        assert_eq!(
            (error.code, error.place.flag.as_deref()),
            (crate::failure::Code::Flag, Some("--q"))
        );
        assert!(
            error.message.contains("`phi9` is not a coordinate") && error.message.contains("phi1")
        );
    }

    #[test]
    fn a_grid_is_evenly_spaced_and_bounded() {
        let grid = Grid::parse("0.5:2:4").unwrap();
        assert_eq!(grid.values(), [0.5, 1.0, 1.5, 2.0]);
        assert_eq!(Grid::parse("1:1:1").unwrap().values(), [1.0]);
        for bad in ["1:2", "0:1:3", "2:1:3", "1:2:0", "1:2:x", "1:2:10001"] {
            assert!(Grid::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(positive("-1"), Err(FlagValueError::NotPositive("-1".into())));
        assert_eq!(positive("0.85"), Ok(0.85));
    }
}
