//! `exo eval MODEL.yaml [--phase P] --q … --qd … --qdd … [--params …] [--json]`: the generated
//! mass matrix, bias, input map and energies at one state, and with `--phase` the phase's
//! reactions (and the torques, where the phase has them in closed form). Coordinates not
//! given are 0; parameters not given take the model's values.

use crate::assignments;
use crate::report::{Failure, output};
use model_spec::load_file;
use runtime::dynamics::Dynamics;
use runtime::nalgebra::{DMatrix, DVector};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::Path;

/// The state and the options of one evaluation, as given on the command line.
pub struct Request<'a> {
    pub phase: Option<&'a str>,
    pub q: Option<&'a str>,
    pub qd: Option<&'a str>,
    pub qdd: Option<&'a str>,
    pub params: Option<&'a str>,
    /// Also print the torques that keep the phase's contacts feasible, as G·u ≤ g.
    pub torque_limits: bool,
    pub json: bool,
}

pub fn run(path: &Path, request: &Request<'_>) -> Result<(), Failure> {
    let json = request.json;
    let model = load_file(path).map_err(|error| Failure::Model { error, json })?;
    let usage = |message: String| Failure::Usage { message, json };
    let mut dynamics = crate::generated_model::for_file(&model).map_err(usage)?;
    let names: Vec<&str> = dynamics.coordinates().to_vec();
    let vector = |flag: &str, text: Option<&str>| -> Result<Vec<f64>, String> {
        let mut values = vec![0.0; names.len()];
        for a in assignments::parse(flag, text.unwrap_or(""), &names, "coordinate")? {
            if let Some(i) = names.iter().position(|n| *n == a.name) {
                values[i] = a.value;
            }
        }
        Ok(values)
    };
    let q = vector("--q", request.q).map_err(usage)?;
    let qd = vector("--qd", request.qd).map_err(usage)?;
    let qdd = vector("--qdd", request.qdd).map_err(usage)?;
    if let Some(text) = request.params {
        let parameters: Vec<&str> = dynamics.parameters().to_vec();
        for a in assignments::parse("--params", text, &parameters, "parameter").map_err(usage)? {
            dynamics.set_parameter(&a.name, a.value).map_err(|e| usage(e.to_string()))?;
        }
    }
    let mut evaluation =
        evaluate(dynamics.as_ref(), request.phase, &q, &qd, &qdd).map_err(usage)?;
    if request.torque_limits {
        let phase = request.phase.ok_or_else(|| usage("--torque-limits needs --phase".into()))?;
        evaluation.limits =
            torque_limits(dynamics.as_ref(), &model, phase, &q, &qd).map_err(usage)?;
    }
    if json {
        output(&format!(
            "{}\n",
            serde_json::to_string_pretty(&evaluation.to_json(dynamics.as_ref()))
                .unwrap_or_default()
        ));
    } else {
        output(&evaluation.to_text(dynamics.as_ref()));
    }
    Ok(())
}

struct Evaluation {
    mass_matrix: DMatrix<f64>,
    bias: DVector<f64>,
    velocity_bias: DVector<f64>,
    gravity_bias: DVector<f64>,
    input_map: DMatrix<f64>,
    kinetic_energy: f64,
    potential_energy: f64,
    phase: Option<PhaseEvaluation>,
    /// Rows of G·u ≤ g: (contact and condition, coefficient per actuator, bound).
    limits: Vec<(String, Vec<f64>, f64)>,
}

struct PhaseEvaluation {
    name: String,
    reactions: Vec<(&'static str, f64)>,
    torques: Vec<(&'static str, f64)>,
    /// How well the given accelerations can be produced (0 in closed form); a large value
    /// means they violate the phase's constraints or need forces no actuator gives.
    residual: f64,
    closed_form: bool,
}

fn evaluate(
    d: &dyn Dynamics,
    phase: Option<&str>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Evaluation, String> {
    let text = |e: runtime::dynamics::DynamicsError| e.to_string();
    let phase = match phase {
        None => None,
        Some(name) => Some(evaluate_phase(d, name, q, qd, qdd)?),
    };
    let evaluation = Evaluation {
        mass_matrix: d.mass_matrix(q).map_err(text)?,
        bias: d.bias(q, qd).map_err(text)?,
        velocity_bias: d.velocity_bias(q, qd).map_err(text)?,
        gravity_bias: d.gravity_bias(q).map_err(text)?,
        input_map: d.input_map(q).map_err(text)?,
        kinetic_energy: d.kinetic_energy(q, qd).map_err(text)?,
        potential_energy: d.potential_energy(q).map_err(text)?,
        phase,
        limits: Vec::new(),
    };
    let finite = evaluation.mass_matrix.iter().chain(evaluation.bias.iter()).all(|v| v.is_finite());
    if !finite {
        return Err("the equations are not finite at this state (check the parameters)".into());
    }
    Ok(evaluation)
}

/// The phase's reactions and torques (closed form, or least squares on its system).
fn evaluate_phase(
    d: &dyn Dynamics,
    name: &str,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<PhaseEvaluation, String> {
    let info = d.phases().into_iter().find(|p| p.name == name).ok_or_else(|| {
        let known: Vec<&str> = d.phases().iter().map(|p| p.name).collect();
        format!(
            "--phase: model `{}` has no phase `{name}`; its phases are: {}",
            d.name(),
            known.join(", ")
        )
    })?;
    let loads = runtime::inverse_dynamics::loads(d, name, q, qd, qdd).map_err(|e| e.to_string())?;
    Ok(PhaseEvaluation {
        name: name.to_string(),
        reactions: info.reactions.iter().copied().zip(loads.reactions).collect(),
        torques: d.actuators().iter().copied().zip(loads.torques).collect(),
        residual: loads.residual,
        closed_form: info.closed_form,
    })
}

/// The torques for which every contact of the phase stays feasible at (q, q̇): its reactions
/// depend on the torques affinely (the phase's system with the torques as inputs), so
/// N ≥ 0, |F| ≤ f·N and |M| ≤ a·N are linear inequalities G·u ≤ g. The friction coefficient
/// and half-length are the contact's, with the current parameter values.
fn torque_limits(
    d: &dyn Dynamics,
    model: &model_spec::Model,
    phase: &str,
    q: &[f64],
    qd: &[f64],
) -> Result<Vec<(String, Vec<f64>, f64)>, String> {
    use runtime::linear_response::{AffineResponse, ContactRows, contact_limits};
    let info = d
        .phases()
        .into_iter()
        .find(|p| p.name == phase)
        .ok_or_else(|| format!("--phase: no phase `{phase}`"))?;
    let (a, b) = d.mixed_system(phase, q, qd).map_err(|e| e.to_string())?;
    let (n, actuators) = (q.len(), d.actuators().len());
    let inputs: Vec<usize> = (n..n + actuators).collect();
    let response =
        AffineResponse::new(&a, &b, &inputs).map_err(|e| format!("--torque-limits: {e}"))?;
    let value = |expr: &model_spec::expr::Expr| expr.eval(&|name| d.parameter(name)).ok();
    let mut rows = Vec::new();
    for contact in &model.contacts {
        let column =
            |name: &str| info.reactions.iter().position(|r| *r == name).map(|i| n + actuators + i);
        let (Some(tangential), Some(normal)) =
            (column(&contact.tangential), column(&contact.normal))
        else {
            continue;
        };
        let (moment, half_length) = match &contact.kind {
            model_spec::model::ContactKind::Flat { moment, half_length } => {
                (column(moment), value(half_length))
            }
            model_spec::model::ContactKind::Point => (None, None),
        };
        let row = |c: usize| response.row_of(c).ok_or("a reaction column is an input".to_string());
        let contact_rows = ContactRows {
            tangential: row(tangential)?,
            normal: row(normal)?,
            moment: moment.map(row).transpose()?,
        };
        let friction = contact.friction.as_ref().and_then(value);
        let limits = contact_limits(
            &response,
            contact_rows,
            friction.unwrap_or(0.0),
            half_length.unwrap_or(0.0),
        );
        for (i, name) in limits.names.iter().enumerate() {
            // Without a friction coefficient only the normal force is bounded.
            if friction.is_none() && name.contains('F') {
                continue;
            }
            rows.push((
                format!("{}: {name}", contact.name),
                limits.matrix.row(i).iter().copied().collect(),
                limits.bound[i],
            ));
        }
    }
    Ok(rows)
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect()
}

impl Evaluation {
    fn to_json(&self, d: &dyn Dynamics) -> Value {
        let mut object = json!({
            "model": d.name(),
            "coordinates": d.coordinates(),
            "actuators": d.actuators(),
            "mass_matrix": rows(&self.mass_matrix),
            "bias": self.bias.iter().collect::<Vec<_>>(),
            "velocity_bias": self.velocity_bias.iter().collect::<Vec<_>>(),
            "gravity_bias": self.gravity_bias.iter().collect::<Vec<_>>(),
            "input_map": rows(&self.input_map),
            "kinetic_energy_j": self.kinetic_energy,
            "potential_energy_j": self.potential_energy,
        });
        if let (Some(phase), Value::Object(map)) = (&self.phase, &mut object) {
            let named = |pairs: &[(&str, f64)]| {
                pairs.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<Map<_, _>>()
            };
            map.insert("phase".into(), json!(phase.name));
            map.insert("reactions".into(), Value::Object(named(&phase.reactions)));
            map.insert("torques".into(), Value::Object(named(&phase.torques)));
            map.insert("closed_form".into(), json!(phase.closed_form));
            map.insert("residual".into(), json!(phase.residual));
        }
        if let (false, Value::Object(map)) = (self.limits.is_empty(), &mut object) {
            let limits: Vec<Value> = self
                .limits
                .iter()
                .map(|(condition, g, bound)| {
                    let coefficients: Map<String, Value> = d
                        .actuators()
                        .iter()
                        .zip(g)
                        .map(|(a, v)| (a.to_string(), json!(v)))
                        .collect();
                    json!({"condition": condition, "coefficients": coefficients, "bound": bound})
                })
                .collect();
            map.insert("torque_limits".into(), Value::Array(limits));
        }
        object
    }

    fn to_text(&self, d: &dyn Dynamics) -> String {
        let mut out = String::new();
        let names = d.coordinates();
        let _ = writeln!(out, "model {}, q = ({})", d.name(), names.join(", "));
        let _ = writeln!(out, "\nmass matrix M(q):");
        for (name, row) in names.iter().zip(self.mass_matrix.row_iter()) {
            let row: Vec<String> = row.iter().map(|v| format!("{v:>11.5}")).collect();
            let _ = writeln!(out, "  {name:<8} {}", row.join(" "));
        }
        let _ = writeln!(out, "\nbias h = h_v + h_g:");
        for (i, name) in names.iter().enumerate() {
            let _ = writeln!(
                out,
                "  {name:<8} {:>12.5} = {:>12.5} + {:>12.5}",
                self.bias[i], self.velocity_bias[i], self.gravity_bias[i]
            );
        }
        let _ = writeln!(out, "\ninput map B(q) (columns {}):", d.actuators().join(", "));
        for (name, row) in names.iter().zip(self.input_map.row_iter()) {
            let row: Vec<String> = row.iter().map(|v| format!("{v:>8.3}")).collect();
            let _ = writeln!(out, "  {name:<8} {}", row.join(" "));
        }
        let _ =
            writeln!(out, "\nT = {:.6} J, V = {:.6} J", self.kinetic_energy, self.potential_energy);
        if let Some(phase) = &self.phase {
            let how = if phase.closed_form {
                "closed form"
            } else {
                "least squares on the phase's system"
            };
            let _ = writeln!(out, "\nphase {} ({how}):", phase.name);
            for (name, value) in phase.reactions.iter().chain(&phase.torques) {
                let _ = writeln!(out, "  {name:<8} {value:>12.5}");
            }
            if !phase.closed_form {
                let _ = writeln!(
                    out,
                    "  residual {:.3e} (large: the accelerations break the constraints or need forces no actuator gives)",
                    phase.residual
                );
            }
        }
        if !self.limits.is_empty() {
            let _ = writeln!(out, "\ntorques keeping the contacts feasible (G·u <= g):");
            for (condition, g, bound) in &self.limits {
                let terms: Vec<String> =
                    d.actuators().iter().zip(g).map(|(a, v)| format!("{v:+.5}*{a}")).collect();
                let _ = writeln!(out, "  {condition:<16} {} <= {bound:.5}", terms.join(" "));
            }
        }
        out
    }
}
