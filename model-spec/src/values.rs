//! Numeric values of a model's parameters: the file's values, optionally overridden (by a
//! variant or the command line), and the derived parameters computed from them in
//! dependency order.

use std::collections::HashMap;

use crate::diagnostic::{Diagnostic, ErrorKind};
use crate::model::{Model, ParameterDefinition, ParameterId};

/// One value per parameter, indexed by [`ParameterId`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterValues {
    values: Vec<f64>,
}

impl ParameterValues {
    /// The values with `overrides` (of given parameters) applied before derived parameters are
    /// computed, in [`Model::parameter_order`]. Errors: an override of a derived parameter, a
    /// derived parameter that depends on itself, or one that is not a finite number.
    pub fn new(
        model: &Model,
        overrides: &[(ParameterId, f64)],
    ) -> Result<ParameterValues, Vec<Diagnostic>> {
        ParameterValues::with_names(model, &model.parameter_names(), overrides)
    }

    /// [`ParameterValues::new`] with the model's [`Model::parameter_names`] already built.
    pub(crate) fn with_names(
        model: &Model,
        names: &HashMap<&str, ParameterId>,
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
        let mut errors = Vec::new();
        for &(id, value) in overrides {
            let parameter = &model.parameters[id.0];
            if matches!(parameter.definition, ParameterDefinition::Derived(_)) {
                errors.push(
                    Diagnostic::new(
                        ErrorKind::InvalidValue,
                        parameter.span,
                        format!("`{}` is a derived parameter and cannot be set", parameter.name),
                    )
                    .with_hint("set the parameters it is derived from instead"),
                );
            } else {
                values[id.0] = Some(value);
            }
        }
        let (order, _) = model.parameter_order_by(names);
        for id in order {
            let ParameterDefinition::Derived(expr) = &model.parameters[id.0].definition else {
                continue;
            };
            let lookup = |name: &str| names.get(name).and_then(|id| values[id.0]);
            let value = expr.eval(&lookup).unwrap_or_else(|error| {
                errors.push(error);
                f64::NAN
            });
            values[id.0] = Some(value);
        }
        // What is left unresolved depends on a cycle; report the parameters on one, not
        // those that merely use them.
        let unresolved = |name: &str| names.get(name).copied().filter(|id| values[id.0].is_none());
        let waits_on = |index: usize| -> Vec<usize> {
            match &model.parameters[index].definition {
                ParameterDefinition::Derived(expr) => expr
                    .symbols()
                    .into_iter()
                    .filter_map(|(name, _)| unresolved(name))
                    .map(|id| id.0)
                    .collect(),
                ParameterDefinition::Value(_) => Vec::new(),
            }
        };
        for (index, parameter) in model.parameters.iter().enumerate() {
            if values[index].is_some() || !reaches(index, index, &waits_on) {
                continue;
            }
            let through: Vec<&str> =
                waits_on(index).into_iter().map(|i| model.parameters[i].name.as_str()).collect();
            errors.push(
                Diagnostic::new(
                    ErrorKind::ParameterCycle,
                    parameter.span,
                    format!("derived parameter `{}` depends on itself (through {})", parameter.name, through.join(", ")),
                )
                .with_hint("a derived parameter is computed from given ones; break the cycle by giving one of them a `value`"),
            );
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

/// Whether `target` can be reached from `start` by one or more steps of `next`.
fn reaches(start: usize, target: usize, next: &dyn Fn(usize) -> Vec<usize>) -> bool {
    let mut seen = vec![start];
    let mut stack = next(start);
    while let Some(current) = stack.pop() {
        if current == target {
            return true;
        }
        if !seen.contains(&current) {
            seen.push(current);
            stack.extend(next(current));
        }
    }
    false
}
