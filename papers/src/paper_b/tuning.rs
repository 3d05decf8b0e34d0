//! Tuning the ankle spring's neutral angle β₁⁰ for the most accurate step: ρ(β₁⁰) scanned over
//! a range, then minimised by Brent's method (argmin) in the bracket around the scan's best;
//! the band of β₁⁰ around the optimum where ρ stays below a barrier; and how the tuned step
//! moves with the model's parameters.
//!
//! The tuned angle β* makes ρ = |r| stationary, F = r·∂r/∂β₁⁰ = 0, with r the step's four
//! misses; by the implicit function theorem dβ*/dp = −(∂F/∂p)/(∂F/∂β₁⁰), where
//! ∂F/∂p = ∂r/∂p·∂r/∂β₁⁰ + r·∂²r/∂β₁⁰∂p, while ρ at the optimum moves as ∂ρ/∂p alone (its
//! β₁⁰-term vanishes there). The misses' first derivatives come from the step's variational
//! equations ([`single_support_step_sensitivity`]); their second, across β₁⁰, from central
//! differences of those exact first derivatives at β* ± 10⁻⁴ rad. The misses are smooth in
//! β₁⁰ over some 0.03 rad, so that error is about 10⁻⁵ of them, where ρ itself, nearly a V
//! with a bottom rounded over ρ/|∂r/∂β₁⁰| (10⁻⁵ rad where ρ is a few micrometres), could not
//! be differenced across so wide a step.

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::brent::BrentOpt;
use std::cell::{Cell, RefCell};

use crate::paper_b::step::{
    Biped, StepSettings, WalkError, neutral_angle_place, single_support_step,
};
use crate::paper_b::step_sensitivity::single_support_step_sensitivity;
use exo_interface::Model;

/// The neutral angle that minimises ρ, and ρ there (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuned {
    pub neutral_angle: f64,
    pub rho: f64,
    /// Steps simulated.
    pub steps: usize,
}

/// Where and how finely to look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// The range of β₁⁰ scanned, rad.
    pub range: [f64; 2],
    /// Evenly spaced points of the scan.
    pub points: usize,
    /// Brent's absolute tolerance in β₁⁰, rad.
    pub tolerance: f64,
}

impl Default for Search {
    /// −0.6 to 0.4 rad in 0.02 rad steps (wide around the paper's −0.27 to −0.16), to 1e-6 rad.
    fn default() -> Self {
        Search { range: [-0.6, 0.4], points: 51, tolerance: 1e-6 }
    }
}

/// ρ(β₁⁰) for a search: it counts the steps, and a step the controller cannot finish (a
/// singular pose on the way) counts as infinitely inaccurate, so that the search goes
/// elsewhere.
struct Accuracy<F> {
    rho: RefCell<F>,
    steps: Cell<usize>,
}

impl<F: FnMut(f64) -> Result<f64, WalkError>> Accuracy<F> {
    fn rho(&self, neutral_angle: f64) -> Result<f64, WalkError> {
        self.steps.set(self.steps.get() + 1);
        match (self.rho.borrow_mut())(neutral_angle) {
            Ok(rho) => Ok(rho),
            Err(WalkError::Control(_)) => Ok(f64::INFINITY),
            Err(error) => Err(error),
        }
    }
}

impl<F: FnMut(f64) -> Result<f64, WalkError>> CostFunction for Accuracy<F> {
    type Param = f64;
    type Output = f64;

    fn cost(&self, neutral_angle: &f64) -> Result<f64, ArgminError> {
        self.rho(*neutral_angle).map_err(|error| ArgminError::msg(error.to_string()))
    }
}

/// ρ of one single-support step at each neutral angle, on `model`.
fn single_support_rho<'a>(
    model: &'a mut dyn Model,
    biped: &'a Biped,
    settings: &'a StepSettings,
) -> impl FnMut(f64) -> Result<f64, WalkError> + 'a {
    move |neutral_angle| {
        let settings = StepSettings { neutral_angle, ..*settings };
        single_support_step(model, biped, &settings, false, None).map(|end| end.rho)
    }
}

/// The β₁⁰ that minimises ρ of a single-support step with `settings` (its own neutral angle
/// is not used).
pub fn tune(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
    search: &Search,
) -> Result<Tuned, WalkError> {
    tune_by(single_support_rho(model, biped, settings), search)
}

/// The β₁⁰ that minimises `rho` (ρ in metres of a step with that neutral angle).
pub fn tune_by(
    rho: impl FnMut(f64) -> Result<f64, WalkError>,
    search: &Search,
) -> Result<Tuned, WalkError> {
    let accuracy = Accuracy { rho: RefCell::new(rho), steps: Cell::new(0) };
    let [low, high] = search.range;
    let spacing = (high - low) / (search.points.max(2) - 1) as f64;
    let mut best = (f64::INFINITY, low);
    for k in 0..search.points.max(2) {
        let angle = low + spacing * k as f64;
        let rho = accuracy.rho(angle)?;
        if rho < best.0 {
            best = (rho, angle);
        }
    }
    if !best.0.is_finite() {
        return Err(WalkError::NoFinishingNeutralAngle([low, high]));
    }
    let bracket = [best.1 - spacing, best.1 + spacing];
    let solver = BrentOpt::new(bracket[0], bracket[1]).set_tolerance(1e-10, search.tolerance);
    let result = Executor::new(accuracy, solver)
        .configure(|state| state.max_iters(100))
        .run()
        .map_err(|error| WalkError::Optimiser(error.to_string()))?;
    let state = result.state();
    let (angle, rho) = match state.best_param {
        Some(angle) if state.best_cost < best.0 => (angle, state.best_cost),
        _ => (best.1, best.0),
    };
    let steps = result.problem.problem.as_ref().map_or(0, |a| a.steps.get());
    Ok(Tuned { neutral_angle: angle, rho, steps })
}

/// The band of β₁⁰ around `tuned` in which ρ of a single-support step stays below `barrier`
/// (metres): its two ends, found by bisection on each side to 1e-6 rad (ρ is assumed to rise
/// on both sides of the optimum).
pub fn band(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
    tuned: &Tuned,
    barrier: f64,
) -> Result<[f64; 2], WalkError> {
    let accuracy = Accuracy {
        rho: RefCell::new(single_support_rho(model, biped, settings)),
        steps: Cell::new(0),
    };
    let mut ends = [tuned.neutral_angle; 2];
    for (side, direction) in [-1.0f64, 1.0].into_iter().enumerate() {
        // Widen until ρ exceeds the barrier, then bisect.
        let mut inside = tuned.neutral_angle;
        let mut width = 0.005;
        let mut outside = inside + direction * width;
        while accuracy.rho(outside)? < barrier {
            inside = outside;
            width *= 2.0;
            outside = tuned.neutral_angle + direction * width;
            if width > 2.0 {
                return Err(WalkError::UnboundedBand { barrier });
            }
        }
        while (outside - inside).abs() > 1e-6 {
            let middle = 0.5 * (inside + outside);
            if accuracy.rho(middle)? < barrier { inside = middle } else { outside = middle }
        }
        ends[side] = inside;
    }
    Ok(ends)
}

/// How a tuned step moves with the model's given parameters (in their order).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedSensitivity {
    /// The given parameters' values at the optimum (the stiffness and the tuned β₁⁰ too).
    pub values: Vec<f64>,
    /// ∂ρ/∂p at the tuned β₁⁰, metres per unit (for β₁⁰ itself nearly 0: the optimum).
    pub rho: Vec<f64>,
    /// dβ*/dp of the tuned angle, rad per unit; `None` for β₁⁰ itself, which tuning sets.
    pub neutral_angle: Vec<Option<f64>>,
    /// ∂²ρ/∂β₁⁰² at the optimum, m/rad²: (∂F/∂β₁⁰)/ρ.
    pub curvature: f64,
    /// −F/(∂F/∂β₁⁰), rad: how far the tuned angle is from where the derivatives put the
    /// stationary point (Brent's method on ρ alone reaches it to about 10⁻⁶ rad).
    pub to_stationary: f64,
}

/// The half-width of the central differences across β₁⁰, rad.
const ACROSS_NEUTRAL_ANGLE: f64 = 1e-4;

/// How the step tuned to `tuned` (with `settings` otherwise) moves with every given parameter
/// of `model`.
pub fn tuned_sensitivity(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
    tuned: &Tuned,
) -> Result<TunedSensitivity, WalkError> {
    let place = neutral_angle_place(model, biped)?;
    let at = |model: &mut dyn Model, offset: f64| {
        let neutral_angle = tuned.neutral_angle + offset;
        single_support_step_sensitivity(model, biped, &StepSettings { neutral_angle, ..*settings })
    };
    let optimum = at(model, 0.0)?;
    let info = model.info();
    let values = info
        .given_parameter_names()
        .iter()
        .map(|name| model.parameter(info.parameter(name)?))
        .collect::<Result<_, _>>()?;
    let (up, down) = (at(model, ACROSS_NEUTRAL_ANGLE)?, at(model, -ACROSS_NEUTRAL_ANGLE)?);
    let dot = |a: &[f64; 4], b: &[f64; 4]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let r = &optimum.misses;
    let r_beta = &optimum.d_misses[place];
    // ∂F/∂p_j = ∂r/∂p_j·∂r/∂β + r·∂²r/∂β∂p_j.
    let d_stationarity: Vec<f64> = (0..optimum.d_misses.len())
        .map(|j| {
            let across: [f64; 4] = std::array::from_fn(|i| {
                (up.d_misses[j][i] - down.d_misses[j][i]) / (2.0 * ACROSS_NEUTRAL_ANGLE)
            });
            dot(&optimum.d_misses[j], r_beta) + dot(r, &across)
        })
        .collect();
    let bending = d_stationarity[place];
    let curvature = bending / optimum.end.rho;
    if curvature.is_nan() || curvature <= 0.0 {
        return Err(WalkError::NotAMinimum { neutral_angle: tuned.neutral_angle, curvature });
    }
    let neutral_angle = d_stationarity
        .iter()
        .enumerate()
        .map(|(j, d)| (j != place).then_some(-d / bending))
        .collect();
    let to_stationary = -dot(r, r_beta) / bending;
    Ok(TunedSensitivity { values, rho: optimum.rho, neutral_angle, curvature, to_stationary })
}
