//! A rigid inelastic impact at a phase switch: when a phase begins whose contacts hold points
//! that are still moving (a foot touching down), the rates jump so that every constraint of
//! the new phase holds, and the contacts take impulses.
//!
//! Over the instant of the impact the positions do not change and the finite forces
//! (gravity, torques, springs) give no impulse, so with M and the new phase's constraint
//! Jacobian J at q:
//!
//! M·(q̇⁺ − q̇⁻) = Jᵀ·Λ,  J·q̇⁺ = 0,
//!
//! solved together as one square system (by LU) for the rates after, q̇⁺, and the impulses Λ,
//! one per reaction of the new phase (N·s; N·m·s for a moment), with the reactions' own signs.
//! The kinetic energy lost is ½·q̇⁻ᵀ·M·q̇⁻ − ½·q̇⁺ᵀ·M·q̇⁺ (never negative: an inelastic impact
//! only takes energy). The impact is what a switch can do only if the impulses are ones the
//! contacts can give: every normal impulse pushing (Λ_n ≥ 0), every tangential one within the
//! friction cone (|Λ_t| ≤ f·Λ_n), and a flat contact's moment within its foot
//! (|Λ_m| ≤ a·Λ_n).

use exo_interface::{ContactId, Model, ModelError, PhaseId, owned};
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImpactError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(
        "the rates before the impact break phase `{phase}`'s constraints (its contacts' points move at up to {residual:e}): the state is not one of that phase"
    )]
    NotInPhase { phase: String, residual: f64 },
    #[error(
        "the impact's system is singular here: the new phase's constraints are dependent, or a coordinate carries no inertia"
    )]
    Singular,
    #[error("the impact's solution is not finite (a singular pose?)")]
    NotFinite,
}

/// A condition of the contacts an impact breaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactFailure {
    pub contact: ContactId,
    pub condition: &'static str,
}

/// The pulling condition, as reports name it.
pub const PULLING: &str = "normal impulse >= 0 (the contact would have to pull)";
/// The sliding condition, as reports name it.
pub const SLIDING: &str = "|tangential impulse| <= f * normal impulse (the contact slides)";
/// The tipping condition, as reports name it.
pub const TIPPING: &str = "|moment impulse| <= a * normal impulse (the foot tips)";

/// How fast, relative to the largest rate (or 1), the constraints of the phase before may
/// still move their points for the rates to count as that phase's.
pub const IN_PHASE_TOLERANCE: f64 = 1e-6;

/// What an impact does.
#[derive(Debug, Clone, PartialEq)]
pub struct Impact {
    pub rates_after: Vec<f64>,
    /// One per reaction of the new phase, in its order.
    pub impulses: Vec<f64>,
    pub energy_loss: f64,
    /// The conditions the impulses break, contact by contact.
    pub failures: Vec<ImpactFailure>,
    /// The conditions that could not be checked, for want of a friction coefficient or a
    /// half-length: never reported as met.
    pub unchecked: Vec<(ContactId, &'static str)>,
}

impl Impact {
    /// Every condition was checked and none broken.
    pub fn feasible(&self) -> bool {
        self.failures.is_empty() && self.unchecked.is_empty()
    }
}

/// The impact of switching from phase `from` to phase `to` at q with the rates `before`
/// (which must satisfy `from`'s constraints).
pub fn impact(
    model: &dyn Model,
    [from, to]: [PhaseId; 2],
    q: &[f64],
    before: &[f64],
) -> Result<Impact, ImpactError> {
    let info = model.info();
    let n = q.len();
    let from_info = info.phase_info(from)?;
    let held = constraint_jacobian(model, from, q)?;
    let moving = &held * DVector::from_row_slice(before);
    let residual = moving.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = before.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    // A state integrated under the phase's constraints (held at the acceleration level)
    // drifts off them by about the integration's tolerance, 1e-8 over a step of paper B's
    // biped; a state of another phase breaks them by its contacts' whole speed.
    if residual > IN_PHASE_TOLERANCE * scale {
        return Err(ImpactError::NotInPhase { phase: from_info.name.to_string(), residual });
    }
    let jacobian = constraint_jacobian(model, to, q)?;
    let m = jacobian.nrows();
    let mass = owned::mass_matrix(model, q)?;
    let mass = DMatrix::from_row_slice(n, n, &mass.entries);
    let mut system = DMatrix::zeros(n + m, n + m);
    system.view_mut((0, 0), (n, n)).copy_from(&mass);
    system.view_mut((0, n), (n, m)).copy_from(&-jacobian.transpose());
    system.view_mut((n, 0), (m, n)).copy_from(&jacobian);
    let momentum = &mass * DVector::from_row_slice(before);
    let mut rhs = DVector::zeros(n + m);
    rhs.rows_mut(0, n).copy_from(&momentum);
    let solution = system.lu().solve(&rhs).ok_or(ImpactError::Singular)?;
    if !solution.iter().all(|v| v.is_finite()) {
        return Err(ImpactError::NotFinite);
    }
    let after = solution.rows(0, n).into_owned();
    let impulses: Vec<f64> = solution.rows(n, m).iter().copied().collect();
    let energy = |v: &DVector<f64>| 0.5 * v.dot(&(&mass * v));
    let energy_loss = energy(&DVector::from_row_slice(before)) - energy(&after);
    let (failures, unchecked) = conditions(model, to, &impulses)?;
    Ok(Impact {
        rates_after: after.iter().copied().collect(),
        impulses,
        energy_loss,
        failures,
        unchecked,
    })
}

/// J of `phase` at q, a row per constraint.
fn constraint_jacobian(
    model: &dyn Model,
    phase: PhaseId,
    q: &[f64],
) -> Result<DMatrix<f64>, ModelError> {
    let jacobian = owned::constraint_jacobian(model, phase, q)?;
    Ok(DMatrix::from_row_slice(jacobian.rows, jacobian.columns, &jacobian.entries))
}

/// The contacts' conditions on the impulses of `phase`.
type Conditions = (Vec<ImpactFailure>, Vec<(ContactId, &'static str)>);

fn conditions(
    model: &dyn Model,
    phase: PhaseId,
    impulses: &[f64],
) -> Result<Conditions, ModelError> {
    let mut failures = Vec::new();
    let mut unchecked = Vec::new();
    for held in model.info().phase_info(phase)?.contacts.iter() {
        let limits = model.contact_limits(held.contact)?;
        let normal = impulses[held.reactions.normal.index()];
        let tangential = impulses[held.reactions.tangential.index()];
        let mut fail =
            |condition| failures.push(ImpactFailure { contact: held.contact, condition });
        if normal < 0.0 {
            fail(PULLING);
        }
        match limits.friction {
            Some(f) if tangential.abs() > f * normal.max(0.0) => fail(SLIDING),
            Some(_) => {}
            None => unchecked.push((held.contact, SLIDING)),
        }
        if let Some(moment) = held.reactions.moment {
            let moment = impulses[moment.index()];
            match limits.half_length {
                Some(a) if moment.abs() > a * normal.max(0.0) => fail(TIPPING),
                Some(_) => {}
                None => unchecked.push((held.contact, TIPPING)),
            }
        }
    }
    Ok((failures, unchecked))
}
