//! Mechanics: from a loaded model to its equations of motion, exactly.
//!
//! [`derive`] runs the whole derivation: the model's symbols ([`lower`]), the kinematics of
//! every body ([`kinematics`]), the energies and free Lagrange equations
//! M(q)·q̈ + h_v(q, q̇) + h_g(q) = B·u + Q_springs ([`lagrange`]), and per phase the contact
//! constraints J(q), J̇·q̇ and reactions with Q = Jᵀλ ([`constraints`]), the closed-form
//! reactions where the contacts fix coordinates ([`reactions`]) and the mixed
//! inverse-dynamics system ([`inverse_dynamics`]). [`print`] writes all of it as text or LaTeX.
//! For the generated code it also gives the bias as a Newton–Euler sweep ([`newton_euler`])
//! and, where body angles are sums of coordinates, the equations in absolute angles
//! ([`absolute_angles`]).

pub mod absolute_angles;
pub mod constraints;
pub mod inverse_dynamics;
pub mod kinematics;
pub mod lagrange;
mod linear;
pub mod lower;
pub mod newton_euler;
pub mod print;
pub mod reactions;
pub mod size;

use absolute_angles::AbsoluteAngles;
use constraints::PhaseEquations;
use inverse_dynamics::MixedSystem;
use kinematics::BodyMotion;
use lagrange::FreeEquations;
use lower::ModelSymbols;
use model_spec::{Diagnostic, Model};
use newton_euler::Sweep;
use reactions::{ClosedForm, NoClosedForm};

/// Everything derived from one model.
#[derive(Debug, Clone)]
pub struct Derivation {
    pub model_name: String,
    pub symbols: ModelSymbols,
    pub bodies: Vec<BodyMotion>,
    pub kinetic_energy: crate::symbolic::Expr,
    pub potential_energy: crate::symbolic::Expr,
    pub free: FreeEquations,
    /// h = h_v + h_g as a Newton–Euler sweep (what the generated code evaluates).
    pub sweep: Sweep,
    /// The free equations in absolute body angles, where the model's angles are sums of
    /// coordinates (the generated code evaluates these and maps them to the coordinates).
    pub absolute: Option<AbsoluteAngles>,
    pub phases: Vec<DerivedPhase>,
}

/// One phase: constraints, closed-form reactions (or why there are none), mixed system.
#[derive(Debug, Clone)]
pub struct DerivedPhase {
    pub equations: PhaseEquations,
    pub closed_form: Result<ClosedForm, NoClosedForm>,
    pub mixed: MixedSystem,
}

/// Derives the equations of `model`. Errors point at the model expression the symbolic
/// engine cannot represent exactly.
pub fn derive(model: &Model) -> Result<Derivation, Diagnostic> {
    let symbols = ModelSymbols::new(model)?;
    let bodies = kinematics::body_motions(model, &symbols)?;
    let energies = lagrange::energies(model, &symbols, &bodies)?;
    let free = lagrange::free_equations(model, &symbols, &bodies, &energies)?;
    let point_positions = kinematics::point_positions(model, &symbols, &bodies)?;
    let sweep = newton_euler::sweep(model, &symbols, &bodies, &point_positions)?;
    let absolute = absolute_angles::absolute_angles(model, &symbols, &bodies)?;
    let phase_equations = constraints::phase_equations(model, &symbols, &bodies)?;
    let mut phases = Vec::with_capacity(phase_equations.len());
    for equations in phase_equations {
        let span = model.phases[equations.phase.0].span;
        let closed_form = reactions::closed_form(&symbols, &free, &equations)
            .map_err(|e| kinematics::at(e, span))?;
        let mixed = inverse_dynamics::mixed_system(&symbols, &free, &equations);
        phases.push(DerivedPhase { equations, closed_form, mixed });
    }
    Ok(Derivation {
        model_name: model.name.clone(),
        symbols,
        bodies,
        kinetic_energy: energies.kinetic,
        potential_energy: energies.potential,
        free,
        sweep,
        absolute,
        phases,
    })
}
