//! What `exo eval --impact FROM:TO` adds: the rigid inelastic impact of switching from phase
//! FROM to phase TO at the state ([`exo_runtime::impact`]): the rates after, each contact's
//! impulse by its reaction's name, the kinetic energy lost and whether the contacts can give
//! the impulses. JSON: {`impact`: {`from`, `to`, `qd_after`: \[n\], `impulses`: {reaction:
//! number}, `energy_loss_j`, `feasible`, `failures`: [{`contact`, `condition`}],
//! `unchecked`: [{`contact`, `condition`}]}}.

use crate::failure::Problem;
use exo_interface::{Model, PhaseId};
use exo_runtime::impact::{Impact, impact};
use serde_json::{Map, Value, json};
use std::fmt::Write;

/// An impact evaluated, with its phases.
pub struct PhaseSwitch {
    phases: [PhaseId; 2],
    impact: Impact,
}

/// Parses `FROM:TO` (`--impact`) and evaluates the switch at (q, `before`).
pub fn evaluate(
    model: &dyn Model,
    switch: &str,
    q: &[f64],
    before: &[f64],
) -> Result<PhaseSwitch, Problem> {
    let info = model.info();
    let flag = |message: String| {
        Problem::flag("--impact", message)
            .with_hint("name the phase before and the phase after, e.g. `--impact flight:stance`")
    };
    let Some((from, to)) = switch.split_once(':') else {
        return Err(flag(format!("`{switch}` is not FROM:TO")));
    };
    let phase = |name: &str| info.phase(name.trim()).map_err(|e| flag(e.to_string()));
    let phases = [phase(from)?, phase(to)?];
    let impact = impact(model, phases, q, before)
        .map_err(|error| Problem::request(error).for_flag("--impact"))?;
    Ok(PhaseSwitch { phases, impact })
}

impl PhaseSwitch {
    fn phase_name<'m>(&self, model: &'m dyn Model, k: usize) -> &'m str {
        model.info().phase_info(self.phases[k]).map_or("?", |p| &*p.name)
    }

    fn reactions<'m>(&self, model: &'m dyn Model) -> Vec<&'m str> {
        let info = model.info();
        info.phase_info(self.phases[1])
            .map_or(Vec::new(), |p| p.reactions.iter().map(|r| &**r).collect())
    }

    fn contact_name(model: &dyn Model, contact: exo_interface::ContactId) -> &str {
        model.info().contact_info(contact).map_or("?", |c| &*c.name)
    }

    pub fn json(&self, model: &dyn Model) -> Value {
        let impulses: Map<String, Value> = self
            .reactions(model)
            .into_iter()
            .zip(&self.impact.impulses)
            .map(|(name, value)| (name.to_string(), json!(value)))
            .collect();
        let conditions = |pairs: Vec<(exo_interface::ContactId, &str)>| -> Vec<Value> {
            pairs
                .into_iter()
                .map(|(contact, condition)| {
                    json!({"contact": Self::contact_name(model, contact), "condition": condition})
                })
                .collect()
        };
        let failures = self.impact.failures.iter().map(|f| (f.contact, f.condition)).collect();
        json!({
            "from": self.phase_name(model, 0),
            "to": self.phase_name(model, 1),
            "qd_after": self.impact.rates_after,
            "impulses": impulses,
            "energy_loss_j": self.impact.energy_loss,
            "feasible": self.impact.feasible(),
            "failures": conditions(failures),
            "unchecked": conditions(self.impact.unchecked.clone()),
        })
    }

    pub fn write_text(&self, out: &mut String, model: &dyn Model) {
        let names = model.info().coordinate_names();
        let _ = writeln!(
            out,
            "\nimpact from phase {} to {} (rigid, inelastic):",
            self.phase_name(model, 0),
            self.phase_name(model, 1)
        );
        let _ = writeln!(out, "  rates after:");
        for (name, value) in names.iter().zip(&self.impact.rates_after) {
            let _ = writeln!(out, "    {name:<8} {value:>12.5}");
        }
        let _ = writeln!(out, "  impulses (N·s, N·m·s for a moment):");
        for (name, value) in self.reactions(model).iter().zip(&self.impact.impulses) {
            let _ = writeln!(out, "    {name:<8} {value:>12.5}");
        }
        let _ = writeln!(out, "  kinetic energy lost: {:.6} J", self.impact.energy_loss);
        for failure in &self.impact.failures {
            let contact = Self::contact_name(model, failure.contact);
            let _ = writeln!(out, "  fails at contact {contact}: {}", failure.condition);
        }
        for (contact, condition) in &self.impact.unchecked {
            let contact = Self::contact_name(model, *contact);
            let _ = writeln!(
                out,
                "  not checked at contact {contact}: {condition} (give the contact's `friction` or `half_length`)"
            );
        }
        let verdict = if self.impact.feasible() {
            "the contacts can give these impulses"
        } else {
            "the switch fails: the contacts cannot give these impulses"
        };
        let _ = writeln!(out, "  {verdict}");
    }
}
