//! `exo eval MODEL.yaml [--phase P] --q … --qd … --qdd … [--params …] [--json]`: the generated
//! mass matrix, bias, input map and energies at one state, and with `--phase` the phase's
//! reactions (and the torques, where the phase has them in closed form). Coordinates not
//! given are 0; parameters not given take the model's values.

use crate::backend::{Backend, open};
use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use crate::report::output;
use exo_interface::owned::Matrix;
use exo_interface::{Model, PhaseId, owned};
use exo_runtime::inverse_dynamics::InverseDynamicsError;
use exo_runtime::linear_response::{TorqueLimit, feasible_torques};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::PathBuf;

/// `exo eval`'s arguments: the state and the options of one evaluation.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// A phase of the model, for its reactions (and torques).
    #[arg(long)]
    phase: Option<String>,
    /// Coordinates, e.g. `--q phi1=pi/2,phi2=1.4` (others are 0).
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse, default_value = "")]
    q: Assignments,
    /// Rates, named by their coordinates.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse, default_value = "")]
    qd: Assignments,
    /// Accelerations, named by their coordinates.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse, default_value = "")]
    qdd: Assignments,
    /// Parameter values instead of the file's.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    params: Option<Assignments>,
    /// With --phase: the torques that keep the contacts feasible here, as G·u <= g.
    #[arg(long)]
    torque_limits: bool,
    #[command(flatten)]
    backend: Backend,
}

pub fn run(args: &Args, json: bool) -> Result<(), Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let mut dynamics = open(&model, args.backend)?;
    let info = dynamics.info().clone();
    let names = info.coordinate_names();
    let q = args.q.vector("--q", &names, "coordinate")?;
    let qd = args.qd.vector("--qd", &names, "coordinate")?;
    let qdd = args.qdd.vector("--qdd", &names, "coordinate")?;
    if let Some(params) = &args.params {
        let given = info.given_parameter_names();
        let mut changes = Vec::new();
        for (place, value) in params.resolve("--params", &given, "given parameter")? {
            let id = info
                .parameter(given[place])
                .map_err(|e| Problem::flag("--params", e.to_string()))?;
            changes.push((id, value));
        }
        dynamics.set_parameters(&changes).map_err(|e| Problem::flag("--params", e.to_string()))?;
    }
    let phase = match &args.phase {
        None => None,
        Some(name) => Some(info.phase(name).map_err(|e| Problem::flag("--phase", e.to_string()))?),
    };
    let mut evaluation = evaluate(dynamics.as_ref(), phase, &q, &qd, &qdd)
        .map_err(|quantity| not_finite(quantity, args))?;
    if args.torque_limits {
        let phase = phase.ok_or_else(|| Problem::flag("--torque-limits", "needs --phase"))?;
        evaluation.limits =
            feasible_torques(dynamics.as_ref(), phase, &q, &qd).map_err(Problem::request)?;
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
    mass_matrix: Matrix,
    bias: Vec<f64>,
    velocity_bias: Vec<f64>,
    gravity_bias: Vec<f64>,
    input_map: Matrix,
    kinetic_energy: f64,
    potential_energy: f64,
    phase: Option<PhaseEvaluation>,
    limits: Vec<TorqueLimit>,
}

struct PhaseEvaluation {
    name: String,
    reactions: Vec<(String, f64)>,
    torques: Vec<(String, f64)>,
    /// How well the given accelerations can be produced (0 in closed form); a large value
    /// means they violate the phase's constraints or need forces no actuator gives.
    residual: f64,
    closed_form: bool,
}

/// Why an evaluation failed: a problem, or the quantity that came out not finite (which
/// the caller blames on the input most likely to have overflowed).
enum EvaluationError {
    Problem(Problem),
    NotFinite(&'static str),
}

impl From<Problem> for EvaluationError {
    fn from(problem: Problem) -> EvaluationError {
        EvaluationError::Problem(problem)
    }
}

/// A quantity that is not finite, blamed on the flag that gave the largest value (the one
/// most likely to overflow), or on the file's values if no flag gave any.
fn not_finite(error: EvaluationError, args: &Args) -> Problem {
    let quantity = match error {
        EvaluationError::Problem(problem) => return problem,
        EvaluationError::NotFinite(quantity) => quantity,
    };
    let problem = Problem::non_finite(format!("{quantity} is not a finite number at this state"));
    let given = [("--q", &args.q), ("--qd", &args.qd), ("--qdd", &args.qdd)]
        .into_iter()
        .chain(args.params.iter().map(|params| ("--params", params)))
        .flat_map(|(flag, assignments)| {
            assignments.values.iter().map(move |(name, value)| (flag, name, *value))
        })
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
    match given {
        Some((flag, name, value)) => problem
            .with_hint(format!(
                "{flag} gives {name} = {}, the largest value given: too large for the model, or a singular state (a division by zero in the model here)",
                exo_interface::number::quoted(value)
            ))
            .for_flag(flag),
        None => problem.with_hint(
            "at the model file's values with every coordinate, rate and acceleration 0: a division by zero in the model there, or values in the file too large for it",
        ),
    }
}

fn evaluate(
    d: &dyn Model,
    phase: Option<PhaseId>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Evaluation, EvaluationError> {
    let phase = match phase {
        None => None,
        Some(phase) => Some(evaluate_phase(d, phase, q, qd, qdd)?),
    };
    let evaluation = Evaluation {
        mass_matrix: owned::mass_matrix(d, q).map_err(Problem::request)?,
        bias: owned::bias(d, q, qd).map_err(Problem::request)?,
        velocity_bias: owned::velocity_bias(d, q, qd).map_err(Problem::request)?,
        gravity_bias: owned::gravity_bias(d, q).map_err(Problem::request)?,
        input_map: owned::input_map(d, q).map_err(Problem::request)?,
        kinetic_energy: d.kinetic_energy(q, qd).map_err(Problem::request)?,
        potential_energy: d.potential_energy(q).map_err(Problem::request)?,
        phase,
        limits: Vec::new(),
    };
    match evaluation.first_non_finite() {
        Some(quantity) => Err(EvaluationError::NotFinite(quantity)),
        None => Ok(evaluation),
    }
}

impl Evaluation {
    /// The first quantity this command would print that is not finite.
    fn first_non_finite(&self) -> Option<&'static str> {
        let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
        let loads: Vec<f64> = self
            .phase
            .iter()
            .flat_map(|p| p.reactions.iter().chain(&p.torques).map(|(_, v)| *v).chain([p.residual]))
            .collect();
        [
            ("the mass matrix M", finite(&self.mass_matrix.entries)),
            ("the bias h", finite(&self.bias)),
            ("the velocity bias", finite(&self.velocity_bias)),
            ("the gravity bias", finite(&self.gravity_bias)),
            ("the input map B", finite(&self.input_map.entries)),
            ("the energies", finite(&[self.kinetic_energy, self.potential_energy])),
            ("a reaction or torque of the phase", finite(&loads)),
        ]
        .into_iter()
        .find(|(_, ok)| !ok)
        .map(|(name, _)| name)
    }
}

/// The phase's reactions and torques (closed form, or least squares on its system).
fn evaluate_phase(
    d: &dyn Model,
    phase: PhaseId,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<PhaseEvaluation, EvaluationError> {
    let info = d.info();
    let phase_info = info.phase_info(phase).map_err(Problem::request)?;
    let loads =
        exo_runtime::inverse_dynamics::loads(d, phase, q, qd, qdd).map_err(
            |error| match error {
                InverseDynamicsError::NotFinite { .. } => {
                    EvaluationError::NotFinite("a reaction or torque of the phase")
                }
                error => EvaluationError::Problem(Problem::request(error)),
            },
        )?;
    let named = |names: &[exo_interface::Text], values: Vec<f64>| {
        names.iter().map(|name| name.to_string()).zip(values).collect()
    };
    Ok(PhaseEvaluation {
        name: phase_info.name.to_string(),
        reactions: named(&phase_info.reactions, loads.reactions),
        torques: named(&info.actuators, loads.torques),
        residual: loads.residual,
        closed_form: phase_info.closed_form.is_some(),
    })
}

fn rows(m: &Matrix) -> Vec<&[f64]> {
    m.row_slices().collect()
}

impl Evaluation {
    fn to_json(&self, d: &dyn Model) -> Value {
        let info = d.info();
        let mut object = json!({
            "model": info.name,
            "backend": d.backend().name(),
            "coordinates": info.coordinate_names(),
            "actuators": info.actuators,
            "mass_matrix": rows(&self.mass_matrix),
            "bias": self.bias.iter().collect::<Vec<_>>(),
            "velocity_bias": self.velocity_bias.iter().collect::<Vec<_>>(),
            "gravity_bias": self.gravity_bias.iter().collect::<Vec<_>>(),
            "input_map": rows(&self.input_map),
            "kinetic_energy_j": self.kinetic_energy,
            "potential_energy_j": self.potential_energy,
        });
        if let (Some(phase), Value::Object(map)) = (&self.phase, &mut object) {
            let named = |pairs: &[(String, f64)]| {
                pairs.iter().map(|(k, v)| (k.clone(), json!(v))).collect::<Map<_, _>>()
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
                .map(|limit| {
                    let coefficients: Map<String, Value> = info
                        .actuators
                        .iter()
                        .zip(&limit.coefficients)
                        .map(|(a, v)| (a.to_string(), json!(v)))
                        .collect();
                    json!({
                        "condition": limit.condition,
                        "coefficients": coefficients,
                        "bound": limit.bound,
                    })
                })
                .collect();
            map.insert("torque_limits".into(), Value::Array(limits));
        }
        object
    }

    fn to_text(&self, d: &dyn Model) -> String {
        let mut out = String::new();
        let info = d.info();
        let names = info.coordinate_names();
        let _ = writeln!(out, "model {}, q = ({})", info.name, names.join(", "));
        let _ = writeln!(out, "\nmass matrix M(q):");
        for (name, row) in names.iter().zip(self.mass_matrix.row_slices()) {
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
        let _ = writeln!(out, "\ninput map B(q) (columns {}):", info.actuators.join(", "));
        for (name, row) in names.iter().zip(self.input_map.row_slices()) {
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
            for limit in &self.limits {
                let terms: Vec<String> = info
                    .actuators
                    .iter()
                    .zip(&limit.coefficients)
                    .map(|(a, v)| format!("{v:+.5}*{a}"))
                    .collect();
                let _ = writeln!(
                    out,
                    "  {:<16} {} <= {:.5}",
                    limit.condition,
                    terms.join(" "),
                    limit.bound
                );
            }
        }
        out
    }
}
