//! `exo eval MODEL.yaml [--phase P] --q … --qd … --qdd … [--params …] [--json]`: the generated
//! mass matrix, bias, input map and energies at one state, and with `--phase` the phase's
//! reactions (and the torques, where the phase has them in closed form); with `--derivatives`
//! the inverse dynamics τ = M·q̈ + h and its exact derivatives with respect to q, q̇ and every
//! given parameter, with `--phase` those of the phase's reactions and torques, and with
//! `--torques` the phase's forward dynamics linearised, ẋ = A·x + B·u; with `--impact
//! FROM:TO` the rigid inelastic impact of switching phases there ([`super::eval_impact`]).
//! Coordinates not given are 0; parameters not given take the model's values.

use super::eval_impact::PhaseSwitch;
use crate::backend::{Backend, open};
use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use crate::report::Findings;
use exo_interface::owned::Matrix;
use exo_interface::{Model, PhaseId, owned};
use exo_runtime::derivatives::{
    DerivativeError, Linearization, LoadDerivatives, linearization, load_derivatives,
};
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
    /// τ = M·q̈ + h and its exact derivatives ∂τ/∂q, ∂τ/∂q̇ and dτ/dp for every given
    /// parameter; with --phase those of the phase's reactions and torques.
    #[arg(long)]
    derivatives: bool,
    /// With --phase and --derivatives: the torques, e.g. `--torques hip=10,knee=-4` (others
    /// 0), at which the phase's forward dynamics are linearised.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    torques: Option<Assignments>,
    /// The rigid inelastic impact of switching between two phases at the state, e.g.
    /// `--impact single_support:double_support` (--qd are the rates before it).
    #[arg(long, value_name = "FROM:TO")]
    impact: Option<String>,
    #[command(flatten)]
    backend: Backend,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let mut dynamics = open(&model, args.backend)?;
    let info = dynamics.info().clone();
    let names = info.coordinate_names();
    let q = args.q.vector("--q", &names, "coordinate")?;
    let qd = args.qd.vector("--qd", &names, "coordinate")?;
    let qdd = args.qdd.vector("--qdd", &names, "coordinate")?;
    if let Some(params) = &args.params {
        super::set_params(dynamics.as_mut(), params)?;
    }
    let phase = match &args.phase {
        None => None,
        Some(name) => Some(info.phase(name).map_err(|e| Problem::flag("--phase", e.to_string()))?),
    };
    let torques = match &args.torques {
        None => None,
        Some(torques) => {
            if !args.derivatives || phase.is_none() {
                return Err(Problem::flag("--torques", "needs --phase and --derivatives")
                    .with_hint(
                        "the torques are those the phase's forward dynamics are linearised at",
                    )
                    .into());
            }
            let actuators: Vec<&str> = info.actuators.iter().map(|a| &**a).collect();
            Some(torques.vector("--torques", &actuators, "actuator")?)
        }
    };
    let mut evaluation = evaluate(dynamics.as_ref(), phase, [&q, &qd, &qdd], args.derivatives)
        .map_err(|quantity| not_finite(quantity, args))?;
    if let (Some(phase), Some(torques)) = (phase, &torques) {
        let linear = linearization(dynamics.as_ref(), phase, &q, &qd, torques)
            .map_err(|error| Problem::request(error).for_flag("--torques"))?;
        evaluation.linearization = Some(linear);
    }
    if let Some(switch) = &args.impact {
        evaluation.impact = Some(super::eval_impact::evaluate(dynamics.as_ref(), switch, &q, &qd)?);
    }
    if args.torque_limits {
        let phase = phase.ok_or_else(|| Problem::flag("--torque-limits", "needs --phase"))?;
        evaluation.limits =
            feasible_torques(dynamics.as_ref(), phase, &q, &qd).map_err(Problem::request)?;
    }
    Ok(Findings {
        text: evaluation.to_text(dynamics.as_ref()),
        json: evaluation.to_json(dynamics.as_ref()),
    })
}

struct Evaluation {
    mass_matrix: Matrix,
    bias: Vec<f64>,
    velocity_bias: Vec<f64>,
    gravity_bias: Vec<f64>,
    input_map: Matrix,
    kinetic_energy: f64,
    potential_energy: f64,
    /// Every force element's force on its first body, world [x, y].
    forces: Vec<[f64; 2]>,
    phase: Option<PhaseEvaluation>,
    limits: Vec<TorqueLimit>,
    derivatives: Option<Derivatives>,
    linearization: Option<Linearization>,
    impact: Option<PhaseSwitch>,
}

/// τ and its derivatives at the state.
struct Derivatives {
    inverse_dynamics: Vec<f64>,
    d_dq: Matrix,
    d_dqd: Matrix,
    /// (given parameter, dτ/dp).
    d_dparams: Vec<(String, Vec<f64>)>,
}

impl Derivatives {
    fn at(d: &dyn Model, state: [&[f64]; 3]) -> Result<Derivatives, exo_interface::ModelError> {
        let info = d.info();
        let n = info.coordinates.len();
        let [q, qd, qdd] = state;
        let mut inverse_dynamics = vec![0.0; n];
        d.inverse_dynamics(q, qd, qdd, &mut inverse_dynamics)?;
        let (mut d_dq, mut d_dqd) = (Matrix::zeros(n, n), Matrix::zeros(n, n));
        d.inverse_dynamics_state_derivatives(state, &mut d_dq.entries, &mut d_dqd.entries)?;
        let given = info.given_parameter_names();
        let mut by_parameter = vec![0.0; n * given.len()];
        d.inverse_dynamics_parameter_derivatives(state, &mut by_parameter)?;
        let d_dparams = given
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let column = by_parameter.iter().skip(k).step_by(given.len()).copied().collect();
                (name.to_string(), column)
            })
            .collect();
        Ok(Derivatives { inverse_dynamics, d_dq, d_dqd, d_dparams })
    }

    fn is_finite(&self) -> bool {
        let finite = |values: &[f64]| values.iter().all(|v| v.is_finite());
        finite(&self.inverse_dynamics)
            && finite(&self.d_dq.entries)
            && finite(&self.d_dqd.entries)
            && self.d_dparams.iter().all(|(_, column)| finite(column))
    }
}

struct PhaseEvaluation {
    name: String,
    reactions: Vec<(String, f64)>,
    torques: Vec<(String, f64)>,
    /// How well the given accelerations can be produced (0 in closed form); a large value
    /// means they violate the phase's constraints or need forces no actuator gives.
    residual: f64,
    closed_form: bool,
    /// With --derivatives: the derivatives of the torques and the reactions.
    derivatives: Option<LoadDerivatives>,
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
    [q, qd, qdd]: [&[f64]; 3],
    derivatives: bool,
) -> Result<Evaluation, EvaluationError> {
    let phase = match phase {
        None => None,
        Some(phase) => Some(evaluate_phase(d, phase, [q, qd, qdd], derivatives)?),
    };
    let evaluation = Evaluation {
        mass_matrix: owned::mass_matrix(d, q).map_err(Problem::request)?,
        bias: owned::bias(d, q, qd).map_err(Problem::request)?,
        velocity_bias: owned::velocity_bias(d, q, qd).map_err(Problem::request)?,
        gravity_bias: owned::gravity_bias(d, q).map_err(Problem::request)?,
        input_map: owned::input_map(d, q).map_err(Problem::request)?,
        kinetic_energy: d.kinetic_energy(q, qd).map_err(Problem::request)?,
        potential_energy: d.potential_energy(q).map_err(Problem::request)?,
        forces: {
            let mut forces = vec![0.0; 2 * d.info().forces.len()];
            d.element_forces(q, qd, &mut forces).map_err(Problem::request)?;
            forces.chunks(2).map(|f| [f[0], f[1]]).collect()
        },
        phase,
        limits: Vec::new(),
        linearization: None,
        impact: None,
        derivatives: match derivatives {
            true => Some(Derivatives::at(d, [q, qd, qdd]).map_err(Problem::request)?),
            false => None,
        },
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
            ("a force element's force", finite(self.forces.as_flattened())),
            ("a reaction or torque of the phase", finite(&loads)),
            (
                "the inverse dynamics τ or a derivative of it",
                self.derivatives.as_ref().is_none_or(Derivatives::is_finite),
            ),
        ]
        .into_iter()
        .find(|(_, ok)| !ok)
        .map(|(name, _)| name)
    }
}

/// The phase's reactions and torques (closed form, or least squares on its system), and
/// their derivatives if asked.
fn evaluate_phase(
    d: &dyn Model,
    phase: PhaseId,
    [q, qd, qdd]: [&[f64]; 3],
    with_derivatives: bool,
) -> Result<PhaseEvaluation, EvaluationError> {
    let info = d.info();
    let phase_info = info.phase_info(phase).map_err(Problem::request)?;
    let not_finite = || EvaluationError::NotFinite("a reaction or torque of the phase");
    // With derivatives, the loads are those the derivatives were taken at: solved once.
    let (loads, derivatives) = if with_derivatives {
        let derivatives =
            load_derivatives(d, phase, [q, qd, qdd]).map_err(|error| match error {
                DerivativeError::InverseDynamics(InverseDynamicsError::NotFinite { .. }) => {
                    not_finite()
                }
                DerivativeError::NotFinite => {
                    EvaluationError::NotFinite("a derivative of the phase's reactions or torques")
                }
                error => EvaluationError::Problem(Problem::request(error)),
            })?;
        (derivatives.loads.clone(), Some(derivatives))
    } else {
        let loads = exo_runtime::inverse_dynamics::loads(d, phase, q, qd, qdd).map_err(
            |error| match error {
                InverseDynamicsError::NotFinite { .. } => not_finite(),
                error => EvaluationError::Problem(Problem::request(error)),
            },
        )?;
        (loads, None)
    };
    let named = |names: &[exo_interface::Text], values: Vec<f64>| {
        names.iter().map(|name| name.to_string()).zip(values).collect()
    };
    Ok(PhaseEvaluation {
        name: phase_info.name.to_string(),
        reactions: named(&phase_info.reactions, loads.reactions),
        torques: named(&info.actuators, loads.torques),
        residual: loads.residual,
        closed_form: phase_info.closed_form.is_some(),
        derivatives,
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
            "forces": info.forces.iter().zip(&self.forces).map(|(f, value)| (f.name.to_string(), json!(value))).collect::<Map<_, _>>(),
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
            if let Some(derivatives) = &phase.derivatives {
                let named = |loads: &[(String, f64)], rows: Vec<&[f64]>| -> Value {
                    let entries = loads.iter().zip(rows);
                    Value::Object(
                        entries
                            .map(|((name, _), row)| (name.clone(), derivative_json(info, row)))
                            .collect(),
                    )
                };
                let reactions =
                    (0..phase.reactions.len()).map(|r| derivatives.reaction(r)).collect();
                let torques = (0..phase.torques.len()).map(|k| derivatives.torque(k)).collect();
                map.insert("d_reactions".into(), named(&phase.reactions, reactions));
                map.insert("d_torques".into(), named(&phase.torques, torques));
            }
        }
        if let (Some(linear), Value::Object(map)) = (&self.linearization, &mut object) {
            let n2 = 2 * info.coordinates.len();
            let rows = |entries: &[f64], columns: usize| -> Vec<Vec<f64>> {
                entries.chunks(columns.max(1)).map(<[f64]>::to_vec).collect()
            };
            let eigenvalues: Vec<Value> =
                linear.eigenvalues.iter().map(|(re, im)| json!({"re": re, "im": im})).collect();
            map.insert(
                "linearization".into(),
                json!({
                    "A": rows(&linear.a, n2),
                    "B": rows(&linear.b, info.actuators.len()),
                    "eigenvalues": eigenvalues,
                }),
            );
        }
        if let (Some(switch), Value::Object(map)) = (&self.impact, &mut object) {
            map.insert("impact".into(), switch.json(d));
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
        if let (Some(derivatives), Value::Object(map)) = (&self.derivatives, &mut object) {
            map.insert("inverse_dynamics".into(), json!(derivatives.inverse_dynamics));
            map.insert("d_inverse_dynamics_dq".into(), json!(rows(&derivatives.d_dq)));
            map.insert("d_inverse_dynamics_dqd".into(), json!(rows(&derivatives.d_dqd)));
            let by_parameter: Map<String, Value> = derivatives
                .d_dparams
                .iter()
                .map(|(name, column)| (name.clone(), json!(column)))
                .collect();
            map.insert("d_inverse_dynamics_dparams".into(), Value::Object(by_parameter));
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
        if !self.forces.is_empty() {
            let _ = writeln!(out, "\nforce elements (on the first body, world axes, N):");
            for (element, [x, y]) in info.forces.iter().zip(&self.forces) {
                let _ = writeln!(out, "  {:<12} fx = {x:>12.5}, fy = {y:>12.5}", element.name);
            }
        }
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
            if let Some(derivatives) = &phase.derivatives {
                write_load_derivatives(&mut out, info, phase, derivatives);
            }
        }
        if let Some(linear) = &self.linearization {
            write_linearization(&mut out, info, linear);
        }
        if let Some(derivatives) = &self.derivatives {
            derivatives.write_text(&mut out, &names);
        }
        if let Some(switch) = &self.impact {
            switch.write_text(&mut out, d);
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

impl Derivatives {
    /// τ, then ∂τ/∂q and ∂τ/∂q̇ (a row per τ_i, a column per coordinate), then dτ/dp (a row
    /// per given parameter, a column per τ_i, which keeps a long parameter list readable).
    fn write_text(&self, out: &mut String, names: &[&str]) {
        let _ = writeln!(out, "\ninverse dynamics τ = M·q̈ + h:");
        for (name, value) in names.iter().zip(&self.inverse_dynamics) {
            let _ = writeln!(out, "  {name:<8} {value:>12.5}");
        }
        let header: Vec<String> = names.iter().map(|name| format!("{name:>11}")).collect();
        for (title, matrix) in [("∂τ/∂q", &self.d_dq), ("∂τ/∂q̇", &self.d_dqd)] {
            let _ = writeln!(out, "\n{title} (row τ_i, column {}):", names.join(", "));
            let _ = writeln!(out, "  {:<8} {}", "", header.join(" "));
            for (name, row) in names.iter().zip(matrix.row_slices()) {
                let row: Vec<String> = row.iter().map(|v| format!("{v:>11.5}")).collect();
                let _ = writeln!(out, "  {name:<8} {}", row.join(" "));
            }
        }
        let _ = writeln!(out, "\ndτ/dp (row: given parameter, column τ_i):");
        let _ = writeln!(out, "  {:<10} {}", "", header.join(" "));
        for (name, column) in &self.d_dparams {
            let row: Vec<String> = column.iter().map(|v| format!("{v:>11.5}")).collect();
            let _ = writeln!(out, "  {name:<10} {}", row.join(" "));
        }
    }
}

/// One load's derivatives as `eval --json` prints them: `dq`, `dqd` and `dqdd`, n numbers
/// each, and `dparams`, a number per given parameter by name.
fn derivative_json(info: &exo_interface::ModelInfo, row: &[f64]) -> Value {
    let n = info.coordinates.len();
    let parameters: Map<String, Value> = info
        .given_parameter_names()
        .iter()
        .zip(&row[3 * n..])
        .map(|(name, value)| (name.to_string(), json!(value)))
        .collect();
    json!({
        "dq": &row[..n],
        "dqd": &row[n..2 * n],
        "dqdd": &row[2 * n..3 * n],
        "dparams": parameters,
    })
}

/// The derivatives of each reaction and torque by q, q̇ and q̈ (a row each per load), then
/// by the given parameters.
fn write_load_derivatives(
    out: &mut String,
    info: &exo_interface::ModelInfo,
    phase: &PhaseEvaluation,
    derivatives: &LoadDerivatives,
) {
    let names = info.coordinate_names();
    let n = names.len();
    let header: Vec<String> = names.iter().map(|name| format!("{name:>11}")).collect();
    let loads: Vec<(&str, &[f64])> = phase
        .reactions
        .iter()
        .enumerate()
        .map(|(r, (name, _))| (name.as_str(), derivatives.reaction(r)))
        .chain(
            phase
                .torques
                .iter()
                .enumerate()
                .map(|(k, (name, _))| (name.as_str(), derivatives.torque(k))),
        )
        .collect();
    for (title, offset) in [("q", 0), ("q̇", n), ("q̈", 2 * n)] {
        let _ = writeln!(out, "\nd(reaction or torque)/d{title} (columns {}):", names.join(", "));
        let _ = writeln!(out, "  {:<8} {}", "", header.join(" "));
        for (name, row) in &loads {
            let row: Vec<String> =
                row[offset..offset + n].iter().map(|v| format!("{v:>11.5}")).collect();
            let _ = writeln!(out, "  {name:<8} {}", row.join(" "));
        }
    }
    let load_names: Vec<String> = loads.iter().map(|(name, _)| format!("{name:>11}")).collect();
    let _ = writeln!(out, "\nd(reaction or torque)/dp (row: given parameter):");
    let _ = writeln!(out, "  {:<10} {}", "", load_names.join(" "));
    for (k, parameter) in info.given_parameter_names().iter().enumerate() {
        let row: Vec<String> =
            loads.iter().map(|(_, row)| format!("{:>11.5}", row[3 * n + k])).collect();
        let _ = writeln!(out, "  {parameter:<10} {}", row.join(" "));
    }
}

/// A and B of ẋ = A·x + B·u (the rows of q̈ only: those of q are `[0, I]` and `[0]`) and A's
/// eigenvalues.
fn write_linearization(out: &mut String, info: &exo_interface::ModelInfo, linear: &Linearization) {
    let names = info.coordinate_names();
    let n = names.len();
    let columns: Vec<String> = names
        .iter()
        .map(|name| format!("{name:>11}"))
        .chain(names.iter().map(|name| format!("{:>11}", format!("{name}_dot"))))
        .chain(info.actuators.iter().map(|a| format!("{a:>11}")))
        .collect();
    let _ = writeln!(out, "\nlinearised forward dynamics, q̈ rows of [A | B] (ẋ = A·x + B·u):");
    let _ = writeln!(out, "  {:<8} {}", "", columns.join(" "));
    let na = info.actuators.len();
    for (i, name) in names.iter().enumerate() {
        let a = &linear.a[(n + i) * 2 * n..(n + i + 1) * 2 * n];
        let b = &linear.b[(n + i) * na..(n + i + 1) * na];
        let row: Vec<String> = a.iter().chain(b).map(|v| format!("{v:>11.5}")).collect();
        let _ = writeln!(out, "  {name:<8} {}", row.join(" "));
    }
    let eigenvalues: Vec<String> =
        linear.eigenvalues.iter().map(|(re, im)| format!("{re:.5}{im:+.5}i")).collect();
    let _ = writeln!(out, "  eigenvalues of A: {}", eigenvalues.join(", "));
}
