//! The periodic gait of paper B's biped: the return map from the state at a step's start to
//! the state at the next step's start (the full step, its touchdown, the legs swapped:
//! [`crate::paper_b::walking`]), its fixed point by Newton's method, and the map's Jacobian
//! there, whose eigenvalues, the Floquet multipliers, say whether small errors die out (all
//! inside the unit circle) and by how much per step (the largest modulus).
//!
//! A step starts in double support with both feet still and the front foot at the origin, so
//! its state is eight numbers ([`StepStart`]): the hip's position and velocity, the torso's
//! angle and rate, and where the rear foot stands. The legs' angles follow by inverse
//! kinematics (knees bent as a human's, [`crate::paper_b::leg`]) and their rates from the feet
//! standing still. The map takes those eight numbers to the same eight of the next start. The
//! rear foot's height is among them: a swing foot that lands off the floor's level leaves the
//! next step's rear foot there.
//!
//! The map's Jacobian comes from the variational equations integrated along the step
//! ([`return_map_with_jacobian`]): the start's eight numbers, and for level ground the ankle
//! springs' β₀, are directions of [`full_step_with_variations`]. Its two ends are closed forms,
//! differenced centrally along each direction: the start's state from its numbers (inverse
//! kinematics), and the touchdown's impact, the swap and the next start's numbers from the
//! end state. Newton's method steps with it, each map a full step integrated with tolerances
//! of 1e-12 ([`TOLERANCES`]). At the fixed point it is checked against central differences of
//! the whole map ([`PeriodicGait::jacobian_check`]), each side integrated ten times tighter
//! ([`CHECK_TOLERANCES`]). At 1e-12 the two sides of a difference may take different
//! sequences of adaptive steps, whose errors differ by some 1e-9 after the step's heel-off
//! and touchdown; over the difference step that is a 1e-4 error in the reference itself (paper
//! B's second case on level ground), while the variational Jacobian moves by under 3e-8 from
//! 1e-10 to 1e-13.
//! The map is the dynamics alone: whether the periodic step can be walked (no stub, no
//! lift-off, a touchdown the floor can give) is checked after, by walking it
//! ([`crate::paper_b::walking::walk_from`]).

use crate::paper_b::full_step::{
    CLOSED_FORM_STEP, FullStepSample, FullStepSettings, StepDirections, difference_scale,
    full_step_from, full_step_with_variations,
};
use crate::paper_b::leg::Reach;
use crate::paper_b::step::{Biped, WalkError, neutral_angle_place};
use crate::paper_b::walking::{TouchedDown, Walk, WalkSettings, touch_down, walk_from};
use exo_interface::{Model, owned};
use exo_runtime::integrate::Tolerances;
use nalgebra::{Complex, DMatrix, DVector};
use thiserror::Error;

/// The integration's tolerances along the return map: 1e-12 relative, 1e-13 absolute.
pub const TOLERANCES: Tolerances = Tolerances {
    relative: 1e-12,
    absolute: 1e-13,
    first_step: 1e-4,
    minimum_step: 1e-14,
    maximum_step: 0.02,
};

/// The tolerances of the central differences that check the variational Jacobian: 1e-13
/// relative, 1e-14 absolute.
pub const CHECK_TOLERANCES: Tolerances =
    Tolerances { relative: 1e-13, absolute: 1e-14, ..TOLERANCES };

/// The central differences' step in each of the start's eight numbers (m, rad, m/s, rad/s).
/// The map bends sharply at the settings whose gait climbs or descends: at 1e-5 the
/// differences' truncation error reaches 1e-4 of the Jacobian there (paper B's second case at
/// the paper's β₀), at 1e-6 it is 1e-6; the integration's error over the step, 1e-13/1e-6,
/// stays below that.
pub const DIFFERENCE_STEP: f64 = 1e-6;

/// Newton's method stops when the start and its image differ by less than this in every
/// number, or after [`MOST_ITERATIONS`].
pub const FIXED_POINT_TOLERANCE: f64 = 1e-10;
pub const MOST_ITERATIONS: usize = 30;

/// The state a step starts from, in the step's frame (the front foot at the origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepStart {
    pub hip: [f64; 2],
    pub hip_rate: [f64; 2],
    /// ψ and ψ̇.
    pub torso: [f64; 2],
    pub rear_foot: [f64; 2],
}

/// How many numbers a [`StepStart`] is.
pub const START_NUMBERS: usize = 8;

/// The names of a start's numbers, in [`StepStart::numbers`]' order.
pub const START_NAMES: [&str; START_NUMBERS] = [
    "hip_x_m",
    "hip_y_m",
    "psi_rad",
    "rear_foot_x_m",
    "rear_foot_y_m",
    "hip_x_rate_m_s",
    "hip_y_rate_m_s",
    "psi_rate_rad_s",
];

impl StepStart {
    pub fn numbers(&self) -> [f64; START_NUMBERS] {
        [
            self.hip[0],
            self.hip[1],
            self.torso[0],
            self.rear_foot[0],
            self.rear_foot[1],
            self.hip_rate[0],
            self.hip_rate[1],
            self.torso[1],
        ]
    }

    pub fn from_numbers(n: &[f64]) -> StepStart {
        StepStart {
            hip: [n[0], n[1]],
            torso: [n[2], n[7]],
            rear_foot: [n[3], n[4]],
            hip_rate: [n[5], n[6]],
        }
    }

    /// The start of a state of double support (q, q̇) of `model`.
    pub fn of(model: &dyn Model, biped: &Biped, [q, qd]: [&[f64]; 2]) -> Result<Self, WalkError> {
        let points = owned::point_positions(model, q)?;
        let [x, y, psi] = [biped.x, biped.y, biped.psi].map(|c| c.index());
        Ok(StepStart {
            hip: [q[x], q[y]],
            hip_rate: [qd[x], qd[y]],
            torso: [q[psi], qd[psi]],
            rear_foot: points[biped.ankles[1].index()],
        })
    }

    /// The model's (q, q̇) of `n` coordinates for this start (the others zero): the legs'
    /// angles by inverse kinematics, their rates those that keep both feet still.
    pub fn state(&self, biped: &Biped, n: usize) -> Result<[Vec<f64>; 2], WalkError> {
        let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
        let [x, y, psi] = [biped.x, biped.y, biped.psi].map(|c| c.index());
        [q[x], q[y], q[psi]] = [self.hip[0], self.hip[1], self.torso[0]];
        [qd[x], qd[y], qd[psi]] = [self.hip_rate[0], self.hip_rate[1], self.torso[1]];
        let still = [-self.hip_rate[0], -self.hip_rate[1]];
        let feet = [("front", [0.0, 0.0]), ("rear", self.rear_foot)];
        for (k, (leg, foot)) in feet.into_iter().enumerate() {
            let reach = Reach {
                vector: [foot[0] - self.hip[0], foot[1] - self.hip[1]],
                rate: still,
                acceleration: [0.0; 2],
            };
            let (alpha, beta) = biped.legs[k].solve(&reach).map_err(|error| WalkError::Reach {
                leg,
                t: 0.0,
                error,
            })?;
            [q[biped.alpha[k].index()], qd[biped.alpha[k].index()]] = [alpha.value, alpha.rate];
            [q[biped.beta[k].index()], qd[biped.beta[k].index()]] = [beta.value, beta.rate];
        }
        Ok([q, qd])
    }
}

/// One application of the return map: the step from `start` with `settings` (integrated with
/// the settings' tolerances), its touchdown, and the next start.
pub fn return_map(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    start: &StepStart,
) -> Result<(StepStart, TouchedDown), WalkError> {
    let n = model.info().coordinates.len();
    let [q, qd] = start.state(biped, n)?;
    let mut stance_load = 0.0;
    let mut observe = |s: FullStepSample<'_>| stance_load = s.front[1];
    let end = full_step_from(model, biped, settings, Some([&q, &qd]), Some(&mut observe))?.end;
    let touched = touch_down(model, biped, [&end.q, &end.qd], stance_load)?;
    let [q, qd] = &touched.next_start;
    Ok((StepStart::of(model, biped, [q, qd])?, touched))
}

/// One application of the return map with its Jacobian from the variational equations: the
/// next start and ∂(next start)/∂(start) in [`START_NAMES`]' order, a column per number, and a
/// last column ∂(next start)/∂β₀ if `with_neutral_angle`.
pub fn return_map_with_jacobian(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    start: &StepStart,
    with_neutral_angle: bool,
) -> Result<(StepStart, DMatrix<f64>), WalkError> {
    let n = model.info().coordinates.len();
    let [q, qd] = start.state(biped, n)?;
    let numbers = start.numbers();
    let mut initial = Vec::with_capacity(2 * n * (START_NUMBERS + 1));
    for k in 0..START_NUMBERS {
        let state = |sign: f64| -> Result<Vec<f64>, WalkError> {
            let mut moved = numbers;
            moved[k] += sign * CLOSED_FORM_STEP;
            let [q, qd] = StepStart::from_numbers(&moved).state(biped, n)?;
            Ok([q, qd].concat())
        };
        let (plus, minus) = (state(1.0)?, state(-1.0)?);
        initial.extend(plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * CLOSED_FORM_STEP)));
    }
    let mut parameters = vec![None; START_NUMBERS];
    if with_neutral_angle {
        initial.extend(std::iter::repeat_n(0.0, 2 * n));
        parameters.push(Some(neutral_angle_place(model, biped)?));
    }
    let directions = StepDirections { initial, parameters };
    let (end, sensitivities) =
        full_step_with_variations(model, biped, settings, [&q, &qd], directions)?;
    let end_state = [end.end.q, end.end.qd].concat();
    // The touchdown, the swap and the next start's numbers, a closed form of the end state.
    let next = |state: &[f64]| -> Result<[f64; START_NUMBERS], WalkError> {
        let (q, qd) = state.split_at(n);
        let touched = touch_down(model, biped, [q, qd], 0.0)?;
        let [q, qd] = &touched.next_start;
        Ok(StepStart::of(model, biped, [q, qd])?.numbers())
    };
    let image = next(&end_state)?;
    let mut columns = Vec::with_capacity(sensitivities.len() / (2 * n));
    for s in sensitivities.chunks_exact(2 * n) {
        let h = difference_scale(s);
        let side = |sign: f64| {
            let moved: Vec<f64> = end_state.iter().zip(s).map(|(v, d)| v + sign * h * d).collect();
            next(&moved)
        };
        let (plus, minus) = (side(1.0)?, side(-1.0)?);
        columns.push(DVector::from_iterator(
            START_NUMBERS,
            plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h)),
        ));
    }
    Ok((StepStart::from_numbers(&image), DMatrix::from_columns(&columns)))
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum PeriodicGaitError {
    #[error(transparent)]
    Walk(#[from] WalkError),
    #[error(
        "Newton's method did not close the step within {iterations} iterations (the start and its image still {residual:e} apart)"
    )]
    NoFixedPoint { iterations: usize, residual: f64 },
    #[error("the return map's Jacobian less the identity is singular: no isolated fixed point")]
    Singular,
}

/// A Floquet multiplier.
pub type Multiplier = Complex<f64>;

/// The periodic gait of a setting.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicGait {
    pub fixed_point: StepStart,
    /// The ankle springs' β₀ of the gait (the settings' unless Newton's method chose it).
    pub neutral_angle: f64,
    /// The model's (q, q̇) at the fixed point.
    pub state: [Vec<f64>; 2],
    /// ∂(next start)/∂(start) at the fixed point, in [`START_NAMES`]' order, from the
    /// variational equations.
    pub jacobian: DMatrix<f64>,
    /// The largest difference between `jacobian` and central differences of the map.
    pub jacobian_check: f64,
    /// The Jacobian's eigenvalues, largest modulus first.
    pub multipliers: Vec<Multiplier>,
    pub iterations: usize,
    /// The largest difference between the fixed point and its image.
    pub residual: f64,
    /// The same difference with the step integrated at the settings' own tolerances: one
    /// more step of the walk from the fixed point returns to it to within this.
    pub residual_at_settings: f64,
    /// The periodic step walked, with the walk's checks (a stub, a lift-off, the touchdown).
    pub walked: Walk,
}

impl PeriodicGait {
    /// [`PeriodicGait::jacobian_check`] relative to the Jacobian's largest entry.
    pub fn relative_jacobian_check(&self) -> f64 {
        self.jacobian_check / self.jacobian.amax()
    }

    /// Every multiplier inside the unit circle.
    pub fn stable(&self) -> bool {
        self.multipliers.iter().all(|m| m.norm() < 1.0)
    }

    /// The largest modulus: how much of a small error is left after a step.
    pub fn spectral_radius(&self) -> f64 {
        self.multipliers.first().map_or(0.0, |m| m.norm())
    }
}

/// What Newton's method may change to close the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unknowns {
    /// The start's eight numbers, β₀ as the settings have it: the periodic gait may climb or
    /// descend, its rear foot starting above or below the front one by whatever it needs.
    Start,
    /// The start's numbers but the rear foot's height, which stays at the front foot's, and
    /// the ankle springs' β₀: the periodic gait on level ground.
    LevelGround,
}

/// The start's number that level ground holds: the rear foot's height.
const REAR_FOOT_HEIGHT: usize = 4;

/// The periodic gait of `settings.step` with `unknowns`, from the desired start: Newton's
/// method on the return map, the map's Jacobian at the fixed point and its multipliers, and
/// the periodic step walked once with `settings`' floor and touchdown.
pub fn periodic_gait(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &WalkSettings,
    unknowns: Unknowns,
) -> Result<PeriodicGait, PeriodicGaitError> {
    let biped = &biped.measured(model)?;
    let n = model.info().coordinates.len();
    let accurate = |neutral_angle: f64| FullStepSettings {
        step: crate::paper_b::step::StepSettings {
            tolerances: TOLERANCES,
            neutral_angle,
            ..settings.step.step
        },
        ..settings.step
    };
    let given_angle = settings.step.step.neutral_angle;
    // The desired start, as the walk's first step takes it.
    let first = crate::paper_b::full_step::desired_start(model, biped, &settings.step)?;
    let desired = StepStart::of(model, biped, [&first[0], &first[1]])?.numbers();
    // The unknowns z as a start and a β₀, and back.
    let split = |z: &DVector<f64>| -> (StepStart, f64) {
        match unknowns {
            Unknowns::Start => (StepStart::from_numbers(z.as_slice()), given_angle),
            Unknowns::LevelGround => {
                let mut numbers = [0.0; START_NUMBERS];
                let mut free = z.iter();
                for (k, slot) in numbers.iter_mut().enumerate() {
                    if k != REAR_FOOT_HEIGHT {
                        *slot = free.next().copied().unwrap_or_default();
                    }
                }
                (StepStart::from_numbers(&numbers), z[START_NUMBERS - 1])
            }
        }
    };
    let z0 = match unknowns {
        Unknowns::Start => DVector::from_row_slice(&desired),
        Unknowns::LevelGround => DVector::from_iterator(
            START_NUMBERS,
            desired
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != REAR_FOOT_HEIGHT)
                .map(|(_, &value)| value)
                .chain([given_angle]),
        ),
    };
    // The residual map(start) − start in z, and with it, if asked, its Jacobian: the map's
    // less the identity in the start's free numbers, and the map's by β₀ on level ground.
    let columns: Vec<usize> = match unknowns {
        Unknowns::Start => (0..START_NUMBERS).collect(),
        Unknowns::LevelGround => (0..=START_NUMBERS).filter(|&k| k != REAR_FOOT_HEIGHT).collect(),
    };
    let identity = DMatrix::<f64>::identity(START_NUMBERS, START_NUMBERS + 1);
    let mut residual = |z: &DVector<f64>, with_jacobian: bool| -> Result<Residual, WalkError> {
        let (start, neutral_angle) = split(z);
        let accurate = accurate(neutral_angle);
        let here = DVector::from_row_slice(&start.numbers());
        if !with_jacobian {
            let (next, _) = return_map(model, biped, &accurate, &start)?;
            return Ok((DVector::from_row_slice(&next.numbers()) - here, None));
        }
        let level = unknowns == Unknowns::LevelGround;
        let (next, map) = return_map_with_jacobian(model, biped, &accurate, &start, level)?;
        let jacobian = DMatrix::from_columns(
            &columns.iter().map(|&k| map.column(k) - identity.column(k)).collect::<Vec<_>>(),
        );
        Ok((DVector::from_row_slice(&next.numbers()) - here, Some(jacobian)))
    };
    let (z, iterations, closed) = newton(&mut residual, z0)?;
    let (start, neutral_angle) = split(&z);
    let numbers = DVector::from_row_slice(&start.numbers());
    let at_fixed_point = accurate(neutral_angle);
    let (_, jacobian) = return_map_with_jacobian(model, biped, &at_fixed_point, &start, false)?;
    let checking = FullStepSettings {
        step: crate::paper_b::step::StepSettings {
            tolerances: CHECK_TOLERANCES,
            ..at_fixed_point.step
        },
        ..at_fixed_point
    };
    let mut map = |x: &DVector<f64>| -> Result<DVector<f64>, WalkError> {
        let start = StepStart::from_numbers(x.as_slice());
        let (next, _) = return_map(model, biped, &checking, &start)?;
        Ok(DVector::from_row_slice(&next.numbers()))
    };
    let differenced = central_differences(&mut map, &numbers)?;
    let jacobian_check = (&jacobian - &differenced).amax();
    let mut multipliers: Vec<Multiplier> = jacobian.complex_eigenvalues().iter().copied().collect();
    multipliers.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    let state = start.state(biped, n)?;
    let walk_settings = WalkSettings {
        step: FullStepSettings {
            step: crate::paper_b::step::StepSettings { neutral_angle, ..settings.step.step },
            ..settings.step
        },
        steps: 1,
        ..*settings
    };
    let (at_settings, _) = return_map(model, biped, &walk_settings.step, &start)?;
    let residual_at_settings = at_settings
        .numbers()
        .iter()
        .zip(numbers.iter())
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let walked = walk_from(model, biped, &walk_settings, Some([&state[0], &state[1]]), None)?;
    Ok(PeriodicGait {
        fixed_point: start,
        neutral_angle,
        state,
        jacobian,
        jacobian_check,
        multipliers,
        iterations,
        residual: closed,
        residual_at_settings,
        walked,
    })
}

/// A residual's value, and its Jacobian where asked for.
type Residual = (DVector<f64>, Option<DMatrix<f64>>);

/// A zero of `residual` by Newton's method from `z` (`residual(z, true)` gives the Jacobian
/// too), each step halved until the residual shrinks: the zero, the iterations taken, and the
/// residual's largest entry there.
fn newton(
    residual: &mut impl FnMut(&DVector<f64>, bool) -> Result<Residual, WalkError>,
    mut z: DVector<f64>,
) -> Result<(DVector<f64>, usize, f64), PeriodicGaitError> {
    let (mut value, mut jacobian) = residual(&z, true)?;
    let mut iterations = 0;
    while value.amax() > FIXED_POINT_TOLERANCE {
        if iterations == MOST_ITERATIONS {
            return Err(PeriodicGaitError::NoFixedPoint { iterations, residual: value.amax() });
        }
        iterations += 1;
        let step = jacobian
            .take()
            .ok_or(PeriodicGaitError::Singular)?
            .lu()
            .solve(&-&value)
            .ok_or(PeriodicGaitError::Singular)?;
        // Halve the step until the residual shrinks (or the step is a thousandth).
        let mut scale = 1.0;
        loop {
            let trial = &z + &step * scale;
            match residual(&trial, false) {
                Ok((trial_value, _)) if trial_value.amax() < value.amax() || scale < 1e-3 => {
                    z = trial;
                    value = trial_value;
                    break;
                }
                Err(error) if scale < 1e-3 => return Err(error.into()),
                _ => scale /= 2.0,
            }
        }
        if value.amax() > FIXED_POINT_TOLERANCE {
            (value, jacobian) = residual(&z, true)?;
        }
    }
    Ok((z, iterations, value.amax()))
}

/// ∂f/∂x by central differences, a column per entry of x.
fn central_differences(
    f: &mut impl FnMut(&DVector<f64>) -> Result<DVector<f64>, WalkError>,
    x: &DVector<f64>,
) -> Result<DMatrix<f64>, WalkError> {
    let mut columns = Vec::with_capacity(x.len());
    for k in 0..x.len() {
        let mut side = |sign: f64| {
            let mut moved = x.clone();
            moved[k] += sign * DIFFERENCE_STEP;
            f(&moved)
        };
        columns.push((side(1.0)? - side(-1.0)?) / (2.0 * DIFFERENCE_STEP));
    }
    Ok(DMatrix::from_columns(&columns))
}
