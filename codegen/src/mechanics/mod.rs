//! Mechanics: from a loaded model to its equations of motion, exactly.
//!
//! [`derive()`] runs the whole derivation: the model's symbols ([`lower`]), the kinematics of
//! every body ([`kinematics`]), the energies and free Lagrange equations
//! M(q)·q̈ + h_v(q, q̇) + h_g(q) = B·u + Q_springs ([`lagrange`]), and per phase the contact
//! constraints J(q), J̇·q̇ and reactions with Q = Jᵀλ ([`constraints`]), the closed-form
//! reactions where the contacts fix coordinates ([`reactions`]) and the mixed
//! inverse-dynamics system ([`inverse_dynamics`]). [`print`](mod@print) writes all of it as text or LaTeX.
//! For the generated code it also gives the bias as a Newton–Euler sweep ([`newton_euler`])
//! and, where body angles are sums of coordinates, the equations in absolute angles
//! ([`absolute_angles`]) with the mass matrix from composite bodies ([`composite`]), and the exact derivatives of the inverse dynamics with respect to
//! the state and the given parameters ([`derivatives`]).

pub mod absolute_angles;
pub mod composite;
pub mod constraints;
pub mod derivatives;
pub mod forces;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod lagrange;
mod linear;
pub mod lower;
pub mod newton_euler;
pub mod print;
pub mod reactions;
pub mod size;
mod steps;

use absolute_angles::AbsoluteAngles;
use constraints::PhaseEquations;
use exo_model_spec::{Diagnostic, Model};
use inverse_dynamics::MixedSystem;
use kinematics::BodyMotion;
use lagrange::FreeEquations;
use lower::ModelSymbols;
use newton_euler::Sweep;
use reactions::{ClosedForm, NoClosedForm};
use std::sync::OnceLock;

/// Everything derived from one model.
///
/// The equations in the model's own coordinates ([`Derivation::in_coordinates`]) are derived
/// on first use when the model's angles are sums of coordinates and it has no phases: the
/// generated code evaluates such a model in absolute angles ([`Derivation::absolute`]), whose
/// equations grow as n³ where those in joint angles grow as n⁵, so a long joint-angle chain
/// is evaluated, interpreted or emitted without ever building its joint-angle equations.
/// Phases need them (their constraints are in the model's coordinates), so a model with
/// phases derives them at once.
#[derive(Debug, Clone)]
pub struct Derivation {
    pub model_name: String,
    pub symbols: ModelSymbols,
    pub bodies: Vec<BodyMotion>,
    /// B(q): column k is how actuator k's torque enters the equations, in every form.
    pub input_map: Vec<Vec<crate::symbolic::Expr>>,
    /// The free equations in absolute body angles, where the model's angles are sums of
    /// coordinates (the generated code evaluates these and maps them to the coordinates).
    pub absolute: Option<AbsoluteAngles>,
    /// Every force element's force on its first body and its generalized force, and every
    /// loop's gap (second point minus first), in model order; the phases share them.
    pub element_forces: Vec<forces::ElementForce>,
    pub loop_gaps: Vec<kinematics::Point2>,
    pub phases: Vec<DerivedPhase>,
    /// The model, for the equations in its coordinates when they are derived on first use.
    model: Model,
    in_coordinates: OnceLock<Result<InCoordinates, Diagnostic>>,
}

/// The energies and the free equations in the model's own coordinates.
#[derive(Debug, Clone)]
pub struct InCoordinates {
    pub kinetic_energy: crate::symbolic::Expr,
    pub potential_energy: crate::symbolic::Expr,
    pub free: FreeEquations,
    /// h = h_v + h_g as a Newton–Euler sweep (what the generated code evaluates).
    pub sweep: Sweep,
}

/// One phase: constraints, closed-form reactions (or why there are none), mixed system.
#[derive(Debug, Clone)]
pub struct DerivedPhase {
    pub equations: PhaseEquations,
    pub closed_form: Result<ClosedForm, NoClosedForm>,
    pub mixed: MixedSystem,
}

impl Derivation {
    /// Whether the equations in the model's coordinates are derived yet: a joint-angle
    /// chain without phases leaves them for first use.
    pub fn has_in_coordinates(&self) -> bool {
        self.in_coordinates.get().is_some()
    }

    /// The energies and free equations in the model's coordinates, derived now if they were
    /// left for first use. Errors point at the model expression the engine cannot represent.
    pub fn in_coordinates(&self) -> Result<&InCoordinates, Diagnostic> {
        self.in_coordinates
            .get_or_init(|| in_coordinates(&self.model, &self.symbols, &self.bodies))
            .as_ref()
            .map_err(Clone::clone)
    }
}

/// Derives the equations of `model`. Errors point at the model expression the symbolic
/// engine cannot represent exactly.
pub fn derive(model: &Model) -> Result<Derivation, Diagnostic> {
    let mut symbols = ModelSymbols::new(model)?;
    let bodies = kinematics::body_motions(model, &symbols)?;
    symbols.set_lengths(model, &bodies)?;
    let input_map = lagrange::input_map(model, &symbols, &bodies);
    let absolute = absolute_angles::absolute_angles(model, &symbols, &bodies)?;
    let in_coordinates_now = OnceLock::new();
    if absolute.is_none() || !model.phases.is_empty() {
        let _ = in_coordinates_now.set(Ok(in_coordinates(model, &symbols, &bodies)?));
    }
    let element_forces = forces::element_forces(model, &symbols, &bodies)?;
    let loop_gaps = model
        .loops
        .iter()
        .map(|l| kinematics::gap(&symbols, &bodies, l.bodies, &l.at))
        .collect::<Result<Vec<_>, _>>()?;
    let mut derivation = Derivation {
        model_name: model.name.clone(),
        symbols,
        bodies,
        input_map,
        absolute,
        element_forces,
        loop_gaps,
        phases: Vec::new(),
        model: model.clone(),
        in_coordinates: in_coordinates_now,
    };
    let shared = (derivation.element_forces.as_slice(), derivation.loop_gaps.as_slice());
    let phase_equations =
        constraints::phase_equations(model, &derivation.symbols, &derivation.bodies, shared)?;
    for equations in phase_equations {
        let span = model.phases[equations.phase.0].span;
        let free = &derivation.in_coordinates()?.free;
        let closed_form = reactions::closed_form(&derivation.symbols, free, &equations)
            .map_err(|e| kinematics::at(e, span))?;
        let mixed = inverse_dynamics::mixed_system(&derivation.symbols, free, &equations);
        derivation.phases.push(DerivedPhase { equations, closed_form, mixed });
    }
    Ok(derivation)
}

fn in_coordinates(
    model: &Model,
    symbols: &ModelSymbols,
    bodies: &[BodyMotion],
) -> Result<InCoordinates, Diagnostic> {
    let energies = lagrange::energies(model, symbols, bodies)?;
    let free = lagrange::free_equations(model, symbols, bodies, &energies)?;
    let point_positions = kinematics::point_positions(model, symbols, bodies)?;
    let sweep = newton_euler::sweep(model, symbols, bodies, &point_positions)?;
    Ok(InCoordinates {
        kinetic_energy: energies.kinetic,
        potential_energy: energies.potential,
        free,
        sweep,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use exo_model_spec::chain::{AngleStyle, chain_model};

    fn chain(style: AngleStyle) -> Derivation {
        let model = exo_model_spec::load_str(&chain_model(4, style), "chain").expect("loads");
        derive(&model).expect("derives")
    }

    #[test]
    fn a_joint_angle_chain_without_phases_derives_its_coordinates_form_on_first_use() {
        let derivation = chain(AngleStyle::Relative);
        assert!(!derivation.has_in_coordinates(), "left for first use");
        assert_eq!(derivation.in_coordinates().expect("derives").free.mass_matrix.len(), 6);
        assert!(derivation.has_in_coordinates());
        // An absolute-angle chain has no other form: derived at once.
        assert!(chain(AngleStyle::Absolute).has_in_coordinates());
    }
}
