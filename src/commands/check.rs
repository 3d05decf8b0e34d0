//! `exo check MODEL.yaml [--json] [--params …] [--q …]`: validate a model file and
//! summarise it, or list all its errors.

use crate::assignments;
use crate::report::{Failure, output};
use model_spec::kinematics::Evaluator;
use model_spec::model::{Attachment, ContactKind, CoordinateKind, Model, ParameterId, PhaseId};
use model_spec::{ParameterValues, load_file};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::Path;

pub fn run(
    path: &Path,
    json: bool,
    params: Option<&str>,
    pose: Option<&str>,
) -> Result<(), Failure> {
    let model = load_file(path).map_err(|error| Failure::Model { error, json })?;
    let usage = |message: String| Failure::Usage { message, json };
    let parameter_names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    let overrides: Vec<(ParameterId, f64)> = match params {
        Some(text) => assignments::parse("--params", text, &parameter_names, "parameter")
            .map_err(usage)?
            .into_iter()
            .filter_map(|a| model.parameter(&a.name).map(|id| (id, a.value)))
            .collect(),
        None => Vec::new(),
    };
    let summary = Summary::new(&model, &overrides, pose).map_err(usage)?;
    if json {
        output(&format!(
            "{}\n",
            serde_json::to_string_pretty(&summary.to_json(&model)).unwrap_or_default()
        ));
    } else {
        output(&summary.to_text(&model));
    }
    Ok(())
}

/// Something `exo check` reports without failing: the model is valid but degenerate.
struct Warning {
    code: &'static str,
    message: String,
    hint: &'static str,
}

/// Warnings about the mass matrix at `pose`: a coordinate that carries no inertia (its row
/// of M is zero), or else the directions in which M is singular.
fn mass_matrix_warnings(model: &Model, mass: &[Vec<f64>], pose_name: &str) -> Vec<Warning> {
    use runtime::nalgebra::{DMatrix, SymmetricEigen};
    let n = mass.len();
    let matrix = DMatrix::from_fn(n, n, |i, j| mass[i][j]);
    let scale = matrix.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if n == 0 || !matrix.iter().all(|v| v.is_finite()) {
        return Vec::new();
    }
    let tolerance = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let name = |k: usize| model.coordinates[k].name.as_str();
    let empty: Vec<&str> =
        (0..n).filter(|&k| matrix.row(k).iter().all(|v| v.abs() <= tolerance)).map(name).collect();
    let hint = "add mass or inertia that moves with it, remove the coordinate, or hold it with a phase's contacts (then the phase's system may still be regular)";
    if !empty.is_empty() {
        let list = empty.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", ");
        return vec![Warning {
            code: "singular_mass_matrix",
            message: format!(
                "the mass matrix is singular at the {pose_name}: {list} carr{} no inertia",
                if empty.len() == 1 { "ies" } else { "y" }
            ),
            hint,
        }];
    }
    let eigen = SymmetricEigen::new(matrix);
    let mut warnings = Vec::new();
    for (k, value) in eigen.eigenvalues.iter().enumerate() {
        if value.abs() > 1e-10 * scale {
            continue;
        }
        let direction = eigen.eigenvectors.column(k);
        let involved: Vec<String> = (0..n)
            .filter(|&i| direction[i].abs() > 0.1)
            .map(|i| format!("{:+.3}·{}", direction[i], name(i)))
            .collect();
        warnings.push(Warning {
            code: "singular_mass_matrix",
            message: format!(
                "the mass matrix is singular at the {pose_name}: the motion {} has no inertia",
                involved.join(" ")
            ),
            hint,
        });
    }
    warnings
}

/// The numbers a summary shows, computed once for both output forms.
struct Summary {
    pose: Vec<f64>,
    total_mass: f64,
    center_of_mass: [f64; 2],
    body_masses: Vec<f64>,
    /// Per phase: (degrees of freedom, number of constraints).
    phases: Vec<(usize, usize)>,
    /// Per variant: (total mass, centre of mass at the same pose).
    variants: Vec<(f64, [f64; 2])>,
    warnings: Vec<Warning>,
}

impl Summary {
    fn new(
        model: &Model,
        overrides: &[(ParameterId, f64)],
        pose_text: Option<&str>,
    ) -> Result<Summary, String> {
        let describe = |d: model_spec::Diagnostic| d.message;
        let values = ParameterValues::new(model, overrides)
            .map_err(|errors| errors.into_iter().map(describe).collect::<Vec<_>>().join("; "))?;
        let evaluator = Evaluator::new(model, values);
        let mut pose = evaluator.reference_pose().map_err(describe)?;
        if let Some(text) = pose_text {
            let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
            for assignment in assignments::parse("--q", text, &names, "coordinate")? {
                if let Some(id) = model.coordinate(&assignment.name) {
                    pose[id.0] = assignment.value;
                }
            }
        }
        let lookup = |name: &str| model.parameter(name).map(|id| evaluator.parameters().get(id));
        let body_masses = model
            .bodies
            .iter()
            .map(|b| b.mass.eval(&lookup))
            .collect::<Result<Vec<_>, _>>()
            .map_err(describe)?;
        let phases = (0..model.phases.len())
            .map(|p| evaluator.degrees_of_freedom(PhaseId(p), &pose))
            .collect::<Result<Vec<_>, _>>()
            .map_err(describe)?;
        let mut variants = Vec::new();
        for variant in &model.variants {
            let mut merged: Vec<(ParameterId, f64)> = variant.values.clone();
            merged.extend(
                overrides.iter().filter(|(id, _)| !variant.values.iter().any(|(v, _)| v == id)),
            );
            let values = ParameterValues::new(model, &merged).map_err(|errors| {
                errors.into_iter().map(describe).collect::<Vec<_>>().join("; ")
            })?;
            let evaluator = Evaluator::new(model, values);
            variants.push((
                evaluator.total_mass().map_err(describe)?,
                evaluator.center_of_mass(&pose).map_err(describe)?,
            ));
        }
        let pose_name = if pose_text.is_some() { "pose given by --q" } else { "reference pose" };
        let mass = evaluator.mass_matrix(&pose).map_err(describe)?;
        let warnings = mass_matrix_warnings(model, &mass, pose_name);
        Ok(Summary {
            warnings,
            total_mass: evaluator.total_mass().map_err(describe)?,
            center_of_mass: evaluator.center_of_mass(&pose).map_err(describe)?,
            pose,
            body_masses,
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
        let variants: serde_json::Map<String, Value> = model
            .variants
            .iter()
            .zip(&self.variants)
            .map(|(v, (mass, com))| {
                (v.name.clone(), json!({"total_mass_kg": mass, "center_of_mass_m": com}))
            })
            .collect();
        json!({
            "name": model.name,
            "file": model.source.path,
            "description": model.description,
            "coordinates": coordinates,
            "coordinate_details": coordinate_details,
            "bodies": bodies,
            "body_details": body_details,
            "point_masses": model.point_masses.iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
            "actuators": model.actuators.iter().map(|a| a.name.as_str()).collect::<Vec<_>>(),
            "springs": model.springs.iter().map(|s| s.name.as_str()).collect::<Vec<_>>(),
            "contacts": model.contacts.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
            "phases": phases,
            "phase_details": phase_details,
            "total_mass_kg": self.total_mass,
            "center_of_mass_m": self.center_of_mass,
            "variants": variants,
            "warnings": self.warnings.iter().map(|w| json!({"code": w.code, "message": w.message, "hint": w.hint})).collect::<Vec<_>>(),
        })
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
                CoordinateKind::Length => ("length".to_string(), format!("{value:.4} m")),
                CoordinateKind::Angle(convention) => (
                    format!(
                        "angle from {}, {}",
                        convention.from.name().replace('_', " "),
                        convention.positive.name()
                    ),
                    format!("{value:.4} rad ({:.2}°)", value.to_degrees()),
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
            for a in &model.actuators {
                let _ = writeln!(out, "  {:<6} {}", a.name, between(&a.between));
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
