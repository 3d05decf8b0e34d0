//! Warnings about a valid but degenerate model at a pose, which `exo check` prints without
//! failing: a mass matrix singular in some direction (a coordinate, or a combination of
//! them, that carries no inertia), contacts that hold one motion twice, a phase in which
//! nothing can move, two contacts at one point.

use crate::diagnostic::Diagnostic;
use crate::eigen::SymmetricEigen;
use crate::kinematics::Evaluator;
use crate::model::Model;

/// Something a check reports without failing: the model is valid but degenerate.
pub struct Warning {
    /// A stable snake_case code (`--json`'s `code`).
    pub code: &'static str,
    pub message: String,
    pub hint: &'static str,
}

/// Up to this many coordinates a check also looks for combinations of coordinates that
/// carry no inertia, from M's eigenvalues (time cubic in the size of the model); above it,
/// only for single coordinates, from M's diagonal (quadratic), so that a model of hundreds
/// of bodies is checked in well under a second.
pub const SINGULAR_COMBINATIONS_UP_TO: usize = 64;

/// Warnings about the mass matrix at `pose`: a coordinate that carries no inertia (its
/// diagonal entry of M, and so its row, is zero), or else the directions in which M is
/// singular.
pub fn mass_matrix_warnings(
    model: &Model,
    evaluator: &Evaluator<'_>,
    pose: &[f64],
    pose_name: &str,
) -> Result<Vec<Warning>, Diagnostic> {
    let n = pose.len();
    let diagonal = evaluator.mass_matrix_diagonal(pose)?;
    // M is positive semi-definite: its largest entry is on its diagonal.
    let scale = diagonal.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if n == 0 || !diagonal.iter().all(|v| v.is_finite()) {
        return Ok(Vec::new());
    }
    let tolerance = 1e-12 * scale.max(f64::MIN_POSITIVE);
    let name = |k: usize| model.coordinates[k].name.as_str();
    let empty: Vec<&str> = (0..n).filter(|&k| diagonal[k].abs() <= tolerance).map(name).collect();
    let hint = "add mass or inertia that moves with it, remove the coordinate, or hold it with a phase's contacts (then the phase's system may still be regular)";
    if !empty.is_empty() {
        let list = empty.iter().map(|c| format!("`{c}`")).collect::<Vec<_>>().join(", ");
        return Ok(vec![Warning {
            code: "singular_mass_matrix",
            message: format!(
                "the mass matrix is singular at the {pose_name}: {list} carr{} no inertia",
                if empty.len() == 1 { "ies" } else { "y" }
            ),
            hint,
        }]);
    }
    if n > SINGULAR_COMBINATIONS_UP_TO {
        return Ok(Vec::new());
    }
    let mass = evaluator.mass_matrix(pose)?;
    let eigen = SymmetricEigen::new(&mass);
    let mut warnings = Vec::new();
    for (value, direction) in eigen.values.iter().zip(&eigen.vectors) {
        if value.abs() > 1e-10 * scale {
            continue;
        }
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
    Ok(warnings)
}

/// Warnings about each phase at `pose`: contacts that hold the same motion twice (their
/// reactions are then not all determined by the dynamics), a phase in which nothing can move,
/// and two of its contacts at one point. `phases` are (degrees of freedom, constraints) and
/// `contacts` every contact's world position.
pub fn phase_warnings(
    model: &Model,
    phases: &[(usize, usize)],
    contacts: &[[f64; 2]],
    coordinates: usize,
    pose_name: &str,
) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let scale = contacts.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
    for (phase, &(freedom, constraints)) in model.phases.iter().zip(phases) {
        let independent = coordinates - freedom;
        if constraints > independent {
            warnings.push(Warning {
                code: "dependent_contacts",
                message: format!(
                    "phase `{}`: its contacts{} impose {constraints} constraints at the {pose_name}, of which only {independent} are independent, so the dynamics do not determine all their reactions",
                    phase.name,
                    if model.loops.is_empty() { "" } else { " and the loops" }
                ),
                hint: "drop a contact, make a flat one a point contact, or give the phase a load-sharing relation (as paper B's double support has)",
            });
        }
        if freedom == 0 && coordinates > 0 {
            warnings.push(Warning {
                code: "no_degrees_of_freedom",
                message: format!(
                    "phase `{}` leaves no degree of freedom at the {pose_name}: its contacts{} hold every coordinate",
                    phase.name,
                    if model.loops.is_empty() { "" } else { " and the loops" }
                ),
                hint: "nothing can move in this phase; check its contacts, the loops and the bodies they hold",
            });
        }
        for (k, &first) in phase.contacts.iter().enumerate() {
            for &second in &phase.contacts[k + 1..] {
                let (a, b) = (contacts[first.0], contacts[second.0]);
                if (a[0] - b[0]).hypot(a[1] - b[1]) <= 1e-9 * scale {
                    warnings.push(Warning {
                        code: "coincident_contacts",
                        message: format!(
                            "phase `{}`: contacts `{}` and `{}` are at one point at the {pose_name}",
                            phase.name, model.contacts[first.0].name, model.contacts[second.0].name
                        ),
                        hint: "two contacts at one point hold it twice; move one, or check the pose",
                    });
                }
            }
        }
    }
    warnings
}
