//! Paper B's biped walking on: full steps ([`crate::paper_b::full_step`]) one after another,
//! each starting where the one before ended.
//!
//! At the end of a step, t = T, the swing foot touches down. Its velocity then is what the
//! tracking left (the desired one is zero), so touchdown is a rigid inelastic impact
//! ([`exo_runtime::impact`]) from single support into double support: the rates jump so that
//! both feet stand still, and both feet take impulses. Then the legs swap: the foot that
//! landed is the new front foot and the origin of the next step's frame, the old stance foot
//! the new rear one. The controller's schedule switches at T whatever the foot does, so the
//! swing foot must meet the floor then: within [`FLOOR_TOLERANCE`] of it at T, and never
//! deeper into it before (it approaches the floor tangentially, its desired height and rate
//! both zero at T, so the tolerance is what "at the floor" means for a computed step). The
//! next frame's origin is the landing point, within that tolerance of the floor. With the coordinates laid out as paper B's (absolute angles), the swap exchanges
//! α₁ with α₂ and β₁ with β₂ and shifts the hip by the landing point. The next step's
//! controller tracks the same desired motion from that state: what the step before left
//! over is an error its error dynamics take out, or do not.
//!
//! The walk stops at the first step that cannot be walked, and says where and why:
//! - a stub or a missed floor: the swing foot below the floor by more than the tolerance
//!   before T (it strikes the floor early), or above it at T;
//! - a fall: the hip lower than half the leg's length above the stance foot, or the torso
//!   past the horizontal;
//! - a lift-off: a foot that should stand pulling on the floor (its vertical reaction below
//!   zero, by more than [`PULL_TOLERANCE`] of the weight, the rounding of a foot unloaded on
//!   purpose);
//! - a slip, where the floor's friction coefficient is known: a loaded foot (one carrying
//!   [`LOADED_SHARE`] of the weight) needing more, |R_x|/R_y > f;
//! - an infeasible touchdown: an impulse pulling on the floor, or one outside the friction
//!   cone. The impact is rigid, instantaneous, so a pulling impulse is a foot that leaves
//!   the floor however small it is; a real touchdown lasts milliseconds, over which the foot's
//!   load just before, R⁻ (the trailing foot carries the weight), gives R⁻·Δt of impulse too.
//!   With a touchdown duration Δt given ([`WalkSettings::touchdown_duration`]) a trailing
//!   foot's normal impulse Λ_n counts as pulling only below −R⁻·Δt. Each step reports the time
//!   its trailing foot's load needs to cancel Λ_n, −Λ_n/R⁻, so either reading can be judged;
//! - a step that cannot be run: a desired pose out of reach, a singular system.

use crate::paper_b::cases::{Foot, LOADED_SHARE};
use crate::paper_b::full_step::{FullStepSample, FullStepSettings, full_step_from};
use crate::paper_b::step::{Biped, WalkError};
use exo_interface::{Model, owned};
use exo_runtime::impact::{PULLING, SLIDING, impact};
use std::fmt;

/// How near the floor the swing foot must be at touchdown, and how far into it it may dip
/// before, m.
pub const FLOOR_TOLERANCE: f64 = 1e-3;

/// A vertical reaction below −this share of the weight is a foot pulling on the floor; above
/// it, the rounding of a reaction that the load sharing sets to zero.
pub const PULL_TOLERANCE: f64 = 1e-6;

/// What a walk is run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkSettings {
    /// Every step's settings (the same for each).
    pub step: FullStepSettings,
    /// How many steps to walk.
    pub steps: usize,
    /// The floor's friction coefficient: `None` if not known, and then a slip is not
    /// checked for (the friction every step needs is reported all the same).
    pub friction: Option<f64>,
    /// Δt, s: how long a touchdown lasts, over which the trailing foot's load before it
    /// pushes too (zero: the rigid impact's own rule, every normal impulse ≥ 0).
    pub touchdown_duration: f64,
}

/// A foot's impulse at touchdown, N·s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    pub tangential: f64,
    pub normal: f64,
}

impl Impulse {
    /// |Λ_t|/Λ_n: the friction the impulse needs (infinite if it does not push).
    pub fn required_friction(&self) -> f64 {
        if self.normal > 0.0 { self.tangential.abs() / self.normal } else { f64::INFINITY }
    }
}

/// The touchdown at a step's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Touchdown {
    /// Where the swing foot landed, from the stance foot, m.
    pub landing: [f64; 2],
    /// The swing foot's speed just before, m/s.
    pub speed: f64,
    /// The kinetic energy the impact takes, J.
    pub energy_loss: f64,
    /// The landing foot's impulse and the trailing (old stance) foot's.
    pub landing_impulse: Impulse,
    pub trailing_impulse: Impulse,
    /// The trailing foot's vertical reaction just before, N.
    pub trailing_load: f64,
}

impl Touchdown {
    /// The impulses the floor gives over a touchdown of `duration`, landing foot then
    /// trailing: the impact's, the trailing foot's normal one plus its load before times the
    /// duration.
    pub fn floor_impulses(&self, duration: f64) -> [(FootName, Impulse); 2] {
        let trailing = Impulse {
            normal: self.trailing_impulse.normal + self.trailing_load * duration,
            ..self.trailing_impulse
        };
        [(FootName::Landing, self.landing_impulse), (FootName::Trailing, trailing)]
    }

    /// −Λ_n/R⁻: how long the trailing foot's load before touchdown takes to cancel a pulling
    /// normal impulse, s (zero if the impulse pushes).
    pub fn unloading_time(&self) -> f64 {
        (-self.trailing_impulse.normal / self.trailing_load).max(0.0)
    }
}

/// One walked step's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkedStep {
    /// From 1.
    pub step: usize,
    /// ρ (16) of the step's end against the gait, m.
    pub rho: f64,
    pub psi_range: [f64; 2],
    /// The stance foot, and the rear foot over double support.
    pub front: Foot,
    pub rear: Foot,
    pub touchdown: Touchdown,
    /// The most friction the step needs: its feet's where loaded, and its touchdown's
    /// impulses (`None` if no foot was ever loaded and no impulse pushed).
    pub required_friction: Option<f64>,
}

/// A foot, as a failure names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootName {
    Front,
    Rear,
    Landing,
    Trailing,
}

impl fmt::Display for FootName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FootName::Front => "front",
            FootName::Rear => "rear",
            FootName::Landing => "landing",
            FootName::Trailing => "trailing",
        })
    }
}

/// Why a walk stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum WalkFailureReason {
    /// The hip `height` above the stance foot, below half the leg's `length`.
    HipFell {
        height: f64,
        leg_length: f64,
    },
    /// The torso at `angle` from the vertical.
    TorsoFell {
        angle: f64,
    },
    LiftOff {
        foot: FootName,
        normal_force: f64,
    },
    /// The swing foot `depth` m into the floor before the step's end.
    Stub {
        depth: f64,
    },
    /// The swing foot `height` m above the floor at the step's end.
    MissedFloor {
        height: f64,
    },
    Slip {
        foot: FootName,
        needed: f64,
        friction: f64,
    },
    /// A touchdown impulse the floor cannot give (the trailing foot's with its load over the
    /// touchdown's duration).
    Touchdown {
        foot: FootName,
        condition: &'static str,
        impulse: Impulse,
    },
    /// The step could not be run (a desired pose out of reach, a singular system, …).
    Step(WalkError),
}

impl fmt::Display for WalkFailureReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WalkFailureReason::HipFell { height, leg_length } => write!(
                f,
                "fall: the hip is {height:.3} m above the stance foot, below half the leg's {leg_length:.3} m"
            ),
            WalkFailureReason::TorsoFell { angle } => {
                write!(f, "fall: the torso is {angle:.3} rad from the vertical, past horizontal")
            }
            WalkFailureReason::LiftOff { foot, normal_force } => write!(
                f,
                "lift-off: the {foot} foot pulls on the floor (vertical reaction {normal_force:.3} N)"
            ),
            WalkFailureReason::Stub { depth } => write!(
                f,
                "stub: the swing foot is {:.1} mm into the floor before the step's end (it strikes it early)",
                depth * 1e3
            ),
            WalkFailureReason::MissedFloor { height } => write!(
                f,
                "missed floor: the swing foot is {:.1} mm above the floor when the step ends",
                height * 1e3
            ),
            WalkFailureReason::Slip { foot, needed, friction } => write!(
                f,
                "slip: the {foot} foot needs a friction coefficient of {needed:.3}, the floor's is {friction}"
            ),
            WalkFailureReason::Touchdown { foot, condition, impulse } => write!(
                f,
                "infeasible touchdown: the {foot} foot's impulse ({:.4}, {:.4}) N·s breaks {condition}",
                impulse.tangential, impulse.normal
            ),
            WalkFailureReason::Step(error) => write!(f, "the step cannot be walked: {error}"),
        }
    }
}

/// Where and why a walk stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkFailure {
    /// The step it stopped in, from 1.
    pub step: usize,
    /// Since the walk began, s: (step − 1)·T plus the time into the step.
    pub t: f64,
    pub reason: WalkFailureReason,
}

/// The steps walked, and the failure that stopped the walk short (`None` if every step of
/// the settings was walked).
#[derive(Debug, Clone, PartialEq)]
pub struct Walk {
    pub steps: Vec<WalkedStep>,
    pub failure: Option<WalkFailure>,
}

/// Walks `settings.steps` full steps from the desired state, each from where the one before
/// left the biped (after its touchdown, legs swapped). A setting no step can be run with (no
/// double support, a double support outlasting the step) is an error; whatever stops the walk
/// once it runs is its [`Walk::failure`].
pub fn walk(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &WalkSettings,
) -> Result<Walk, WalkError> {
    walk_from(model, biped, settings, None, None)
}

/// One accepted integration step of a walk.
pub struct WalkSample<'a> {
    /// The step, from 1.
    pub step: usize,
    /// Since the walk began, s.
    pub t: f64,
    /// In the step's frame.
    pub q: &'a [f64],
    pub qd: &'a [f64],
    /// Where the step's frame has its origin (its stance foot), in the first step's frame.
    pub origin: [f64; 2],
    pub double_support: bool,
}

/// [`walk`] from `start` = (q, q̇), a state of double support in the first step's frame, where
/// given; `observe` sees every accepted integration step of every step.
pub fn walk_from(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &WalkSettings,
    start: Option<[&[f64]; 2]>,
    mut observe: Option<&mut dyn FnMut(WalkSample<'_>)>,
) -> Result<Walk, WalkError> {
    if biped.double_support.is_none() {
        return Err(WalkError::NoDoubleSupport);
    }
    let period = settings.step.step.gait.period;
    let duration = settings.step.load_sharing.duration;
    if !(duration > 0.0 && duration < period) {
        return Err(WalkError::DoubleSupportDuration { duration, period });
    }
    let biped = &biped.measured(model)?;
    let weight = {
        let torso = biped.torso(model)?;
        torso.total_mass * torso.gravity
    };
    let leg_length = biped.legs[0].thigh + biped.legs[0].shin;
    let mut steps = Vec::with_capacity(settings.steps);
    let mut start: Option<[Vec<f64>; 2]> = start.map(|[q, qd]| [q.to_vec(), qd.to_vec()]);
    let mut origin = [0.0; 2];
    for step in 1..=settings.steps {
        let mut watch = StepWatch::new(weight, leg_length, settings.friction);
        let began = (step - 1) as f64 * period;
        let mut watched = |sample: FullStepSample<'_>| {
            watch.push(biped, &sample);
            if let Some(observe) = observe.as_mut() {
                observe(WalkSample {
                    step,
                    t: began + sample.t,
                    q: sample.q,
                    qd: sample.qd,
                    origin,
                    double_support: sample.double_support,
                });
            }
        };
        let ran = full_step_from(
            model,
            biped,
            &settings.step,
            start.as_ref().map(|[q, qd]| [q.as_slice(), qd.as_slice()]),
            Some(&mut watched),
        );
        let failure = |t: f64, reason| WalkFailure { step, t: began + t, reason };
        if let Some((t, reason)) = watch.failure.take() {
            return Ok(Walk { steps, failure: Some(failure(t, reason)) });
        }
        let end = match ran {
            Ok(end) => end.end,
            Err(error) => {
                let reason = WalkFailureReason::Step(error);
                return Ok(Walk { steps, failure: Some(failure(watch.last_t, reason)) });
            }
        };
        let touched = match touch_down(model, biped, [&end.q, &end.qd], watch.last_load) {
            Ok(touched) => touched,
            Err(error) => {
                let reason = WalkFailureReason::Step(error);
                return Ok(Walk { steps, failure: Some(failure(period, reason)) });
            }
        };
        let touchdown = touched.touchdown;
        if touchdown.landing[1] > FLOOR_TOLERANCE {
            let reason = WalkFailureReason::MissedFloor { height: touchdown.landing[1] };
            return Ok(Walk { steps, failure: Some(failure(period, reason)) });
        }
        let impulses = touchdown.floor_impulses(settings.touchdown_duration);
        let required_friction = [watch.front.required_friction, watch.rear.required_friction]
            .into_iter()
            .flatten()
            .chain(impulses.iter().map(|(_, i)| i.required_friction()).filter(|f| f.is_finite()))
            .reduce(f64::max);
        steps.push(WalkedStep {
            step,
            rho: end.rho,
            psi_range: watch.psi_range,
            front: watch.front,
            rear: watch.rear,
            touchdown,
            required_friction,
        });
        if let Some(reason) = touchdown_failure(&impulses, settings.friction) {
            return Ok(Walk { steps, failure: Some(failure(period, reason)) });
        }
        start = Some(touched.next_start);
        origin = [origin[0] + touchdown.landing[0], origin[1] + touchdown.landing[1]];
    }
    Ok(Walk { steps, failure: None })
}

/// The first impulse of a touchdown the floor cannot give, if any.
fn touchdown_failure(
    impulses: &[(FootName, Impulse)],
    friction: Option<f64>,
) -> Option<WalkFailureReason> {
    impulses.iter().find_map(|&(foot, impulse)| {
        if impulse.normal < 0.0 {
            Some(WalkFailureReason::Touchdown { foot, condition: PULLING, impulse })
        } else {
            let f = friction?;
            (impulse.required_friction() > f).then_some(WalkFailureReason::Touchdown {
                foot,
                condition: SLIDING,
                impulse,
            })
        }
    })
}

/// A touchdown and the next step's start.
#[derive(Debug, Clone, PartialEq)]
pub struct TouchedDown {
    pub touchdown: Touchdown,
    /// (q, q̇) in the next step's frame, the legs swapped, the rates after the impact.
    pub next_start: [Vec<f64>; 2],
}

/// The touchdown at (q, q̇), a state of single support at a step's end whose stance foot
/// carries `trailing_load` (its vertical reaction, N): the impact into double support, and the
/// state the next step starts from.
pub fn touch_down(
    model: &dyn Model,
    biped: &Biped,
    [q, qd]: [&[f64]; 2],
    trailing_load: f64,
) -> Result<TouchedDown, WalkError> {
    let double = biped.double_support.ok_or(WalkError::NoDoubleSupport)?;
    let points = owned::point_positions(model, q)?;
    let landing = points[biped.ankles[1].index()];
    let jacobian = owned::constraint_jacobian(model, double.phase, q)?;
    let [front, rear] = double.reactions;
    let rate = |row: usize| jacobian.row(row).iter().zip(qd).map(|(j, v)| j * v).sum::<f64>();
    let speed = rate(rear.tangential.index()).hypot(rate(rear.normal.index()));
    let impact = impact(model, [biped.single_support, double.phase], q, qd)?;
    let impulse = |r: exo_interface::ContactReactions| Impulse {
        tangential: impact.impulses[r.tangential.index()],
        normal: impact.impulses[r.normal.index()],
    };
    let touchdown = Touchdown {
        landing,
        speed,
        energy_loss: impact.energy_loss,
        landing_impulse: impulse(rear),
        trailing_impulse: impulse(front),
        trailing_load,
    };
    Ok(TouchedDown { touchdown, next_start: swapped(biped, landing, q, &impact.rates_after) })
}

/// (q, q̇) with the legs swapped and the origin moved to `landing`.
fn swapped(biped: &Biped, landing: [f64; 2], q: &[f64], qd: &[f64]) -> [Vec<f64>; 2] {
    let swap = |values: &[f64]| {
        let mut out = values.to_vec();
        for pair in [biped.alpha, biped.beta] {
            out[pair[0].index()] = values[pair[1].index()];
            out[pair[1].index()] = values[pair[0].index()];
        }
        out
    };
    let mut q = swap(q);
    q[biped.x.index()] -= landing[0];
    q[biped.y.index()] -= landing[1];
    [q, swap(qd)]
}

/// What one step's samples show: its figures so far, and the first failure among them.
struct StepWatch {
    weight: f64,
    leg_length: f64,
    friction: Option<f64>,
    psi_range: [f64; 2],
    front: Foot,
    rear: Foot,
    last_t: f64,
    /// The stance foot's vertical reaction at the last sample, N.
    last_load: f64,
    /// The time into the step, and why.
    failure: Option<(f64, WalkFailureReason)>,
}

impl StepWatch {
    fn new(weight: f64, leg_length: f64, friction: Option<f64>) -> StepWatch {
        StepWatch {
            weight,
            leg_length,
            friction,
            psi_range: [f64::INFINITY, f64::NEG_INFINITY],
            front: Foot::new(),
            rear: Foot::new(),
            last_t: 0.0,
            last_load: 0.0,
            failure: None,
        }
    }

    fn push(&mut self, biped: &Biped, s: &FullStepSample<'_>) {
        self.last_t = s.t;
        self.last_load = s.front[1];
        let psi = s.q[biped.psi.index()];
        self.psi_range = [self.psi_range[0].min(psi), self.psi_range[1].max(psi)];
        self.front.push(s.front, self.weight);
        if s.double_support {
            self.rear.push(s.rear, self.weight);
        }
        if self.failure.is_none() {
            self.failure = self.failure_at(biped, s).map(|reason| (s.t, reason));
        }
    }

    fn failure_at(&self, biped: &Biped, s: &FullStepSample<'_>) -> Option<WalkFailureReason> {
        let height = s.q[biped.y.index()];
        if height < 0.5 * self.leg_length {
            return Some(WalkFailureReason::HipFell { height, leg_length: self.leg_length });
        }
        let psi = s.q[biped.psi.index()];
        if psi.abs() > std::f64::consts::FRAC_PI_2 {
            return Some(WalkFailureReason::TorsoFell { angle: psi });
        }
        if !s.double_support {
            let [alpha, beta] = [biped.alpha[1], biped.beta[1]].map(|c| s.q[c.index()]);
            let foot = height + biped.legs[1].reach(alpha, beta)[1];
            if foot < -FLOOR_TOLERANCE {
                return Some(WalkFailureReason::Stub { depth: -foot });
            }
        }
        let feet: &[(FootName, [f64; 2])] = if s.double_support {
            &[(FootName::Front, s.front), (FootName::Rear, s.rear)]
        } else {
            &[(FootName::Front, s.front)]
        };
        feet.iter().find_map(|&(foot, [tangential, normal])| {
            if normal < -PULL_TOLERANCE * self.weight {
                return Some(WalkFailureReason::LiftOff { foot, normal_force: normal });
            }
            let friction = self.friction?;
            let needed = tangential.abs() / normal;
            (normal >= LOADED_SHARE * self.weight && needed > friction)
                .then_some(WalkFailureReason::Slip { foot, needed, friction })
        })
    }
}
