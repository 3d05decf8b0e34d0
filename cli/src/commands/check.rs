//! `exo check MODEL.yaml [--json] [--params …] [--q …]`: validate a model file and
//! summarise it, or list all its errors.

use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use crate::report::Findings;
use exo_model_spec::ParameterValues;
use exo_model_spec::degenerate::{Warning, mass_matrix_warnings, phase_warnings};
use exo_model_spec::kinematics::Evaluator;
use exo_model_spec::model::{
    Attachment, ContactKind, CoordinateKind, ForceKind, Model, ParameterId, PhaseId,
};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

/// `exo check`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// Parameter values to use instead of the file's, e.g. `--params m_load=50,c=-150`.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    params: Option<Assignments>,
    /// The pose for the centre of mass, e.g. `--q phi1=pi/2,phi2=80*pi/180` (coordinates
    /// not given take the file's reference values).
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    q: Option<Assignments>,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let parameter_names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    let overrides: Vec<(ParameterId, f64)> = match &args.params {
        Some(params) => params
            .resolve("--params", &parameter_names, "parameter")?
            .into_iter()
            .map(|(place, value)| (ParameterId(place), value))
            .collect(),
        None => Vec::new(),
    };
    let mut summary = Summary::new(&model, &overrides, args.q.as_ref())?;
    summary.loops =
        super::check_loops::check(&model, args.params.as_ref(), &summary.pose, summary.pose_name)?;
    let warning = summary.loops.as_ref().and_then(|loops| loops.warning(summary.pose_name));
    summary.warnings.extend(warning);
    Ok(Findings { text: summary.to_text(&model), json: summary.to_json(&model) })
}

/// The numbers a summary shows, computed once for both output forms.
struct Summary {
    pose: Vec<f64>,
    total_mass: f64,
    center_of_mass: [f64; 2],
    body_masses: Vec<f64>,
    /// Per actuator, its drive's numbers: G, the rotor's inertia, the motor's limits.
    drives: Vec<Option<DriveNumbers>>,
    /// Per phase: (degrees of freedom, number of constraints).
    phases: Vec<(usize, usize)>,
    /// Per variant: (total mass, centre of mass at the same pose).
    variants: Vec<(f64, [f64; 2])>,
    warnings: Vec<Warning>,
    /// "reference pose" or "pose given by --q", as messages name it.
    pose_name: &'static str,
    /// The loops at the pose, if the model has any.
    loops: Option<super::check_loops::Loops>,
}

/// A drive's numbers with the parameters checked.
#[derive(Debug, Clone, Copy)]
struct DriveNumbers {
    gear_ratio: f64,
    rotor_inertia: Option<f64>,
    max_torque: Option<f64>,
    max_speed: Option<f64>,
}

impl DriveNumbers {
    fn json(&self) -> Value {
        let g = self.gear_ratio;
        json!({
            "gear_ratio": g,
            "rotor_inertia_kg_m2": self.rotor_inertia,
            "reflected_inertia_kg_m2": self.rotor_inertia.map(|i| i * g * g),
            "max_torque_nm": self.max_torque,
            "max_speed_rad_s": self.max_speed,
            "joint_max_torque_nm": self.max_torque.map(|t| t * g),
            "joint_max_speed_rad_s": self.max_speed.map(|w| w / g),
        })
    }

    /// `geared 100:1, rotor … (… at the joint), motor ≤ … N·m (… at the joint), ≤ … rad/s (…)`.
    fn text(&self) -> String {
        let g = self.gear_ratio;
        let mut parts = vec![format!("geared {g}:1")];
        if let Some(i) = self.rotor_inertia {
            parts.push(format!("rotor {i:e} kg·m² ({:.3} kg·m² at the joint)", i * g * g));
        }
        if let Some(t) = self.max_torque {
            parts.push(format!("motor ≤ {t} N·m ({:.3} N·m at the joint)", t * g));
        }
        if let Some(w) = self.max_speed {
            parts.push(format!("≤ {w} rad/s ({:.3} rad/s at the joint)", w / g));
        }
        parts.join(", ")
    }
}

impl Summary {
    fn new(
        model: &Model,
        overrides: &[(ParameterId, f64)],
        pose_given: Option<&Assignments>,
    ) -> Result<Summary, Failure> {
        // A value the file's expressions cannot give at the pose: reported at its line.
        let describe = |d: exo_model_spec::Diagnostic| Failure::in_model(model, vec![d]);
        let joined = |errors: Vec<exo_model_spec::Diagnostic>| {
            errors.into_iter().map(|d| d.message).collect::<Vec<_>>().join("; ")
        };
        // The file's own values were checked as it loaded; only overrides need it again.
        if !overrides.is_empty() {
            let problems = exo_model_spec::checks::check_overrides(model, overrides);
            if !problems.is_empty() {
                return Err(Problem::flag("--params", joined(problems)).into());
            }
        }
        let values = ParameterValues::new(model, overrides)
            .map_err(|errors| Problem::flag("--params", joined(errors)))?;
        let evaluator = Evaluator::new(model, values);
        let mut pose = evaluator.reference_pose().map_err(describe)?;
        if let Some(given) = pose_given {
            let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
            for (place, value) in given.resolve("--q", &names, "coordinate")? {
                pose[place] = value;
            }
        }
        let lookup = |name: &str| model.parameter(name).map(|id| evaluator.parameters().get(id));
        let body_masses = model
            .bodies
            .iter()
            .map(|b| b.mass.eval(&lookup))
            .collect::<Result<Vec<_>, _>>()
            .map_err(describe)?;
        let number = |e: &exo_model_spec::expr::Expr| e.eval(&lookup).map_err(describe);
        let optional = |e: &Option<exo_model_spec::expr::Expr>| e.as_ref().map(number).transpose();
        let drives = model
            .actuators
            .iter()
            .map(|a| {
                a.drive
                    .as_ref()
                    .map(|d| {
                        Ok(DriveNumbers {
                            gear_ratio: number(&d.gear_ratio)?,
                            rotor_inertia: optional(&d.rotor_inertia)?,
                            max_torque: optional(&d.max_torque)?,
                            max_speed: optional(&d.max_speed)?,
                        })
                    })
                    .transpose()
            })
            .collect::<Result<Vec<_>, Failure>>()?;
        let phases = (0..model.phases.len())
            .map(|p| evaluator.degrees_of_freedom(PhaseId(p), &pose))
            .collect::<Result<Vec<_>, _>>()
            .map_err(describe)?;
        let total_mass = evaluator.total_mass().map_err(describe)?;
        let mut variants = Vec::new();
        for variant in &model.variants {
            let mut merged: Vec<(ParameterId, f64)> = variant.values.clone();
            merged.extend(
                overrides.iter().filter(|(id, _)| !variant.values.iter().any(|(v, _)| v == id)),
            );
            let values = ParameterValues::new(model, &merged).map_err(|errors| {
                Problem::flag(
                    "--params",
                    format!("with variant `{}`: {}", variant.name, joined(errors)),
                )
            })?;
            let evaluator = Evaluator::new(model, values);
            variants.push((
                evaluator.total_mass().map_err(describe)?,
                evaluator.center_of_mass(&pose).map_err(describe)?,
            ));
        }
        let pose_name = if pose_given.is_some() { "pose given by --q" } else { "reference pose" };
        let center_of_mass = evaluator.center_of_mass(&pose).map_err(describe)?;
        let printed = center_of_mass.iter().chain(variants.iter().flat_map(|(_, com)| com));
        if !printed.chain(&pose).all(|v| v.is_finite()) {
            let problem = Problem::non_finite(format!(
                "the centre of mass at the {pose_name} is not a finite number"
            ));
            return Err(match pose_given {
                Some(_) => problem
                    .with_hint("a coordinate given by --q is too large for the model's geometry")
                    .for_flag("--q"),
                None => problem.with_hint(
                    "the products of the model's masses and lengths overflow: check their magnitudes",
                ),
            }
            .into());
        }
        let mut warnings =
            mass_matrix_warnings(model, &evaluator, &pose, pose_name).map_err(describe)?;
        let contacts = evaluator.contact_positions(&pose).map_err(describe)?;
        warnings.extend(phase_warnings(model, &phases, &contacts, pose.len(), pose_name));
        Ok(Summary {
            pose_name,
            loops: None,
            warnings,
            total_mass,
            center_of_mass,
            pose,
            body_masses,
            drives,
            phases,
            variants,
        })
    }

    fn to_json(&self, model: &Model) -> Value {
        let coordinates: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
        let bodies: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
        let phases: serde_json::Map<String, Value> = model
            .phases
            .iter()
            .zip(&self.phases)
            .map(|(p, (dof, _))| (p.name.clone(), json!(dof)))
            .collect();
        let phase_details: Vec<Value> = model
            .phases
            .iter()
            .zip(&self.phases)
            .map(|(p, (dof, constraints))| {
                let contacts: Vec<&str> = p.contacts.iter().map(|c| model.contacts[c.0].name.as_str()).collect();
                json!({"name": p.name, "contacts": contacts, "constraints": constraints, "degrees_of_freedom": dof})
            })
            .collect();
        let coordinate_details: Vec<Value> = model
            .coordinates
            .iter()
            .zip(&self.pose)
            .map(|(c, value)| match c.kind {
                CoordinateKind::Length => {
                    json!({"name": c.name, "kind": "length", "pose_value": value})
                }
                CoordinateKind::Angle(convention) => json!({
                    "name": c.name, "kind": "angle", "pose_value": value,
                    "measured_from": convention.from.name(), "positive": convention.positive.name(),
                }),
            })
            .collect();
        let body_details: Vec<Value> = model
            .bodies
            .iter()
            .zip(&self.body_masses)
            .map(|(b, mass)| json!({"name": b.name, "parent": model.attachment_name(b.parent), "mass_kg": mass}))
            .collect();
        let drives: serde_json::Map<String, Value> = model
            .actuators
            .iter()
            .zip(&self.drives)
            .filter_map(|(a, d)| d.map(|d| (a.name.clone(), d.json())))
            .collect();
        let variants: serde_json::Map<String, Value> = model
            .variants
            .iter()
            .zip(&self.variants)
            .map(|(v, (mass, com))| {
                (v.name.clone(), json!({"total_mass_kg": mass, "center_of_mass_m": com}))
            })
            .collect();
        let mut summary = json!({
            "name": model.name,
            "file": model.source.path,
            "description": model.description,
            "coordinates": coordinates,
            "coordinate_details": coordinate_details,
            "bodies": bodies,
            "body_details": body_details,
            "point_masses": model.point_masses.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
            "actuators": model.actuators.iter().map(|a| a.name.as_str()).collect::<Vec<_>>(),
            "drives": drives,
            "springs": model.springs.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(),
            "forces": model.forces.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
            "contacts": model.contacts.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
            "phases": phases,
            "phase_details": phase_details,
            "total_mass_kg": self.total_mass,
            "center_of_mass_m": self.center_of_mass,
            "variants": variants,
            "warnings": self.warnings.iter().map(|w| json!({"code": w.code, "message": w.message, "hint": w.hint})).collect::<Vec<_>>(),
            "loops": model.loops.iter().map(|l| l.name.as_str()).collect::<Vec<_>>(),
        });
        if let (Some(loops), Value::Object(fields)) = (&self.loops, &mut summary)
            && let Value::Object(details) = loops.json(model)
        {
            fields.extend(details);
        }
        summary
    }

    fn to_text(&self, model: &Model) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "model {} ({})", model.name, model.source.path);
        if let Some(description) = &model.description {
            let _ = writeln!(out, "  {description}");
        }
        let _ = writeln!(out, "\ncoordinates ({}):", model.coordinates.len());
        for (c, value) in model.coordinates.iter().zip(&self.pose) {
            let (kind, pose) = match c.kind {
                CoordinateKind::Length => ("length".to_string(), pose_value(*value, "m")),
                CoordinateKind::Angle(convention) => (
                    format!(
                        "angle from {}, {}",
                        convention.from.name().replace('_', " "),
                        convention.positive.name()
                    ),
                    angle_pose(*value),
                ),
            };
            let _ = writeln!(out, "  {:<10} {:<48} pose {pose}", c.name, kind);
        }
        let _ = writeln!(out, "\nbodies ({}):", model.bodies.len());
        for (b, mass) in model.bodies.iter().zip(&self.body_masses) {
            let attached = b.joint_point.as_deref().map(|p| format!(" at {p}")).unwrap_or_default();
            let _ = writeln!(
                out,
                "  {:<12} parent {:<18} mass {mass:>8.3} kg",
                b.name,
                format!("{}{attached}", model.attachment_name(b.parent))
            );
        }
        for p in &model.point_masses {
            let _ = writeln!(out, "  {:<12} point mass on {}", p.name, model.bodies[p.body.0].name);
        }
        let between = |pair: &[Attachment; 2]| {
            format!("{} → {}", model.attachment_name(pair[0]), model.attachment_name(pair[1]))
        };
        if !model.actuators.is_empty() {
            let _ = writeln!(out, "\nactuators (+ on the second body):");
            for (a, drive) in model.actuators.iter().zip(&self.drives) {
                let drive = drive.map(|d| format!("  {}", d.text())).unwrap_or_default();
                let _ = writeln!(out, "  {:<6} {}{drive}", a.name, between(&a.between));
            }
        }
        if !model.springs.is_empty() {
            let _ = writeln!(out, "\nsprings:");
            for s in &model.springs {
                let _ = writeln!(
                    out,
                    "  {:<6} {:<22} torque {}",
                    s.name,
                    between(&s.between),
                    s.torque
                );
            }
        }
        if !model.forces.is_empty() {
            let _ =
                writeln!(out, "\nforce elements (on the first body, the opposite on the second):");
            for f in &model.forces {
                let kind = match &f.kind {
                    ForceKind::Bushing { stiffness, damping, frame } => {
                        let frame = match frame {
                            Attachment::Ground => "world".to_string(),
                            Attachment::Body(_) => model.attachment_name(*frame).to_string(),
                        };
                        format!(
                            "bushing, stiffness [{}, {}], damping [{}, {}] along {frame}'s axes",
                            stiffness[0], stiffness[1], damping[0], damping[1]
                        )
                    }
                    ForceKind::Spring { stiffness, damping, rest_length } => format!(
                        "spring, stiffness {stiffness}, damping {damping}, rest length {rest_length} along the line between the points"
                    ),
                };
                let _ = writeln!(out, "  {:<12} {:<22} {kind}", f.name, between(&f.between));
            }
        }
        if !model.contacts.is_empty() {
            let _ = writeln!(out, "\ncontacts:");
            for c in &model.contacts {
                let (kind, reactions) = match &c.kind {
                    ContactKind::Point => ("point", format!("{}, {}", c.tangential, c.normal)),
                    ContactKind::Flat { moment, .. } => {
                        ("flat", format!("{}, {}, {}", c.tangential, c.normal, moment))
                    }
                };
                let _ = writeln!(
                    out,
                    "  {:<8} {kind} contact on {}, reactions {reactions}",
                    c.name, model.bodies[c.body.0].name
                );
            }
        }
        if let Some(loops) = &self.loops {
            out.push_str(&loops.text(model));
        }
        let _ = writeln!(out, "\nphases:");
        for (p, (dof, constraints)) in model.phases.iter().zip(&self.phases) {
            let contacts: Vec<&str> =
                p.contacts.iter().map(|c| model.contacts[c.0].name.as_str()).collect();
            let contacts =
                if contacts.is_empty() { "no contact".to_string() } else { contacts.join(", ") };
            let _ = writeln!(
                out,
                "  {:<16} {:<14} {dof} degrees of freedom at this pose ({} coordinates, {constraints} constraints)",
                p.name,
                contacts,
                model.coordinates.len()
            );
        }
        let _ = writeln!(out, "\ntotal mass {:.3} kg", self.total_mass);
        let _ = writeln!(
            out,
            "centre of mass at this pose: x = {:.4} m, y = {:.4} m",
            self.center_of_mass[0], self.center_of_mass[1]
        );
        if !model.variants.is_empty() {
            let _ = writeln!(out, "\nvariants:");
            for (v, (mass, com)) in model.variants.iter().zip(&self.variants) {
                let _ = writeln!(
                    out,
                    "  {:<12} total mass {mass:.3} kg, centre of mass x = {:.4} m, y = {:.4} m",
                    v.name, com[0], com[1]
                );
            }
        }
        for warning in &self.warnings {
            let _ = writeln!(
                out,
                "\nwarning[{}]: {}\n  hint: {}",
                warning.code, warning.message, warning.hint
            );
        }
        out
    }
}

/// A pose value with its unit: four decimals, or the exponent form for a value so large
/// that fixed decimals would print hundreds of digits.
fn pose_value(value: f64, unit: &str) -> String {
    if value.abs() < 1e9 { format!("{value:.4} {unit}") } else { format!("{value:e} {unit}") }
}

/// An angle of the pose in radians and degrees (degrees only where they stay finite: a
/// pose of 1e308 rad has no degree value in f64).
fn angle_pose(value: f64) -> String {
    let radians = pose_value(value, "rad");
    if value.abs() < 1e9 { format!("{radians} ({:.2}°)", value.to_degrees()) } else { radians }
}
