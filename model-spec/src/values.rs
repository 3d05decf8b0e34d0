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
        // What is left unresolved depends on a cycle; report the parameters on one, not
        // those that merely use them.
        let unresolved = |name: &str| model.parameter(name).filter(|id| values[id.0].is_none());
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
