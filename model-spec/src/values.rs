//! Numeric values of a model's parameters: the file's values, optionally overridden (by a
//! variant or the command line), and the derived parameters computed from them in
//! dependency order.

use crate::diagnostic::{Diagnostic, ErrorKind};
use crate::model::{Model, ParameterDefinition, ParameterId};

/// One value per parameter, indexed by [`ParameterId`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValues {
    values: Vec<f64>,
}

impl ParameterValues {
    /// The values with `overrides` applied before derived parameters are computed.
    /// Errors: a derived parameter that depends on itself, or one that is not a finite number.
    pub fn new(
        model: &Model,
        overrides: &[(ParameterId, f64)],
    ) -> Result<ParameterValues, Vec<Diagnostic>> {
        let mut values: Vec<Option<f64>> = model
            .parameters
            .iter()
            .map(|p| match p.definition {
                ParameterDefinition::Value(v) => Some(v),
                ParameterDefinition::Derived(_) => None,
            })
            .collect();
        for &(id, value) in overrides {
            values[id.0] = Some(value);
        }
        let mut errors = Vec::new();
        // Repeatedly compute every derived parameter whose inputs are known; what is left
        // when nothing more can be computed depends on itself.
        loop {
            let mut progressed = false;
            for (index, parameter) in model.parameters.iter().enumerate() {
                let ParameterDefinition::Derived(expr) = &parameter.definition else { continue };
                if values[index].is_some() {
                    continue;
                }
                let ready = expr.symbols().iter().all(|(name, _)| {
                    model.parameter(name).is_some_and(|id| values[id.0].is_some())
                });
                if !ready {
                    continue;
                }
                let lookup = |name: &str| model.parameter(name).and_then(|id| values[id.0]);
                match expr.eval(&lookup) {
                    Ok(value) => values[index] = Some(value),
                    Err(error) => {
                        errors.push(error);
                        values[index] = Some(f64::NAN);
                    }
                }
                progressed = true;
            }
            if !progressed {
                break;
            }
        }
        for (index, parameter) in model.parameters.iter().enumerate() {
            if values[index].is_none() {
                let waiting: Vec<&str> = match &parameter.definition {
                    ParameterDefinition::Derived(expr) => expr
                        .symbols()
                        .into_iter()
                        .map(|(name, _)| name)
                        .filter(|name| {
                            model.parameter(name).is_some_and(|id| values[id.0].is_none())
                        })
                        .collect(),
                    ParameterDefinition::Value(_) => Vec::new(),
                };
                errors.push(
                    Diagnostic::new(
                        ErrorKind::ParameterCycle,
                        parameter.span,
                        format!("derived parameter `{}` depends on itself (through {})", parameter.name, waiting.join(", ")),
                    )
                    .with_hint("a derived parameter is computed from given ones; break the cycle by giving one of them a `value`"),
                );
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(ParameterValues { values: values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect() })
    }

    pub fn get(&self, id: ParameterId) -> f64 {
        self.values[id.0]
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.values
    }
}
