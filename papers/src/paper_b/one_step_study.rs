//! One single-support step of paper B's controller, studied as the paper shows it: ρ (16) and
//! where the step ends, the stance foot's feasibility along it, every accepted integration
//! step with its loads, and the data of the paper's figures (the ankle torque against β₁,
//! Fig. 2: the spring's along the step and the nominal one the desired motion needs; the
//! torso angle against time, Fig. 3; the swing foot's path, Fig. 4; each with the desired
//! motion) and the biped's pose at nine instants.

use crate::paper_b::step::{
    Biped, BipedNames, Desired, StepEnd, StepSettings, WalkError, required_ankle_torques,
    single_support_step,
};
use crate::paper_b::tables::{StanceFoot, Tables};
use exo_interface::{Model, ModelError, Text, owned};
use exo_model_spec::LoadError;
use exo_runtime::control::Sample;
use exo_runtime::sizing::{ActuatorSizing, size_actuators};
use thiserror::Error;

/// Why the step could not be studied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OneStepStudyError {
    #[error(transparent)]
    Walk(#[from] WalkError),
    /// The built-in tables, which name the load parameter, did not parse.
    #[error(transparent)]
    Tables(#[from] LoadError),
    /// The load asked for cannot be set on the model.
    #[error(transparent)]
    Load(ModelError),
}

/// Every accepted integration step: t, q, the loads and the ankle spring's torque.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRecord {
    pub times: Vec<f64>,
    pub positions: Vec<Vec<f64>>,
    pub rates: Vec<Vec<f64>>,
    /// The actuators' torques, in the model's order.
    pub torques: Vec<Vec<f64>>,
    /// The single-support phase's reactions, in its order ([`OneStepStudy::reaction_names`]).
    pub reactions: Vec<Vec<f64>>,
    /// c·(β₁ − β₁⁰).
    pub spring_torques: Vec<f64>,
}

/// The biped at one instant: the points a stick figure joins, and every point of the model
/// (which the figure's frame must hold).
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    pub points: Vec<[f64; 2]>,
    pub hip: [f64; 2],
    /// Front, rear.
    pub knees: [[f64; 2]; 2],
    pub ankles: [[f64; 2]; 2],
    /// The torso drawn from the hip through its centre of mass to twice that distance.
    pub torso_top: [f64; 2],
}

/// The paper's figures' curves, each a list of (x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct StepFigures {
    /// Fig. 2: (β₁, c·(β₁ − β₁⁰)) along the step, and (β₁*, M₁₁) the desired motion needs
    /// at 101 instants.
    pub spring_torque: Vec<(f64, f64)>,
    pub needed_torque: Vec<(f64, f64)>,
    /// Fig. 3: ψ against t, desired (12) at 101 instants and simulated.
    pub desired_torso: Vec<(f64, f64)>,
    pub torso: Vec<(f64, f64)>,
    /// Fig. 4: the swing foot's path, desired (11) at 101 instants and simulated.
    pub desired_swing_foot: Vec<(f64, f64)>,
    pub swing_foot: Vec<(f64, f64)>,
    /// The biped at nine instants from t = 0 to T.
    pub poses: Vec<Pose>,
}

/// What the step gave.
#[derive(Debug, Clone, PartialEq)]
pub struct OneStepStudy {
    pub settings: StepSettings,
    pub end: StepEnd,
    pub stance: StanceFoot,
    pub record: StepRecord,
    /// The names of the single-support phase's reactions.
    pub reaction_names: Vec<Text>,
    /// Each actuator's peaks, RMS torque, work and motor side along the step, in the model's
    /// order.
    pub actuators: Vec<ActuatorSizing>,
    pub figures: StepFigures,
}

/// Instants at which the desired motion is sampled for the figures.
const DESIRED_INSTANTS: u32 = 100;

/// Runs one step of `settings` on `model` (a biped laid out as paper B's), with the load
/// parameter the paper's tables name set to `load` first if given.
pub fn study_one_step(
    model: &mut dyn Model,
    settings: &StepSettings,
    load: Option<f64>,
) -> Result<OneStepStudy, OneStepStudyError> {
    let biped = Biped::new(model, &BipedNames::default())?;
    if let Some(load) = load {
        let tables = Tables::paper()?;
        let parameter =
            model.info().parameter(&tables.load_parameter).map_err(OneStepStudyError::Load)?;
        model.set_parameter(parameter, load).map_err(OneStepStudyError::Load)?;
    }
    let mut record = StepRecord {
        times: Vec::new(),
        positions: Vec::new(),
        rates: Vec::new(),
        torques: Vec::new(),
        reactions: Vec::new(),
        spring_torques: Vec::new(),
    };
    let spring =
        |q: &[f64]| settings.stiffness * (q[biped.beta[0].index()] - settings.neutral_angle);
    let mut stance = StanceFoot::default();
    let mut observe = |sample: Sample<'_>| {
        stance.push(biped.stance_reactions, &sample);
        record.times.push(sample.t);
        record.positions.push(sample.q.to_vec());
        record.rates.push(sample.qd.to_vec());
        record.torques.push(sample.loads.torques.clone());
        record.reactions.push(sample.loads.reactions.clone());
        record.spring_torques.push(spring(sample.q));
    };
    let end = single_support_step(model, &biped, settings, false, Some(&mut observe))?;
    let gait = settings.gait;
    let instants: Vec<f64> = (0..=DESIRED_INSTANTS)
        .map(|k| gait.period * f64::from(k) / f64::from(DESIRED_INSTANTS))
        .collect();
    let needed_torque = required_ankle_torques(model, &biped, gait, &instants)?;
    let model: &dyn Model = model;
    let desired = Desired::new(&biped, gait, biped.torso(model)?);
    let reaction_names =
        model.info().phase_info(biped.single_support).map_err(WalkError::from)?.reactions.to_vec();
    let n = model.info().coordinates.len();
    let mut desired_torso = Vec::new();
    let mut desired_swing_foot = Vec::new();
    for &t in &instants {
        desired_torso.push((t, desired.at(t, n)?[biped.psi.index()].value));
        let foot = gait.swing_foot(t);
        desired_swing_foot.push((foot.position[0], foot.position[1]));
    }
    let swing_ankle = biped.ankles[1].index();
    let swing_foot = record
        .positions
        .iter()
        .map(|q| owned::point_positions(model, q).map(|p| (p[swing_ankle][0], p[swing_ankle][1])))
        .collect::<Result<_, _>>()
        .map_err(WalkError::from)?;
    let along = |of: &dyn Fn(usize) -> (f64, f64)| (0..record.times.len()).map(of).collect();
    let figures = StepFigures {
        spring_torque: along(&|k| {
            (record.positions[k][biped.beta[0].index()], record.spring_torques[k])
        }),
        needed_torque,
        desired_torso,
        torso: along(&|k| (record.times[k], record.positions[k][biped.psi.index()])),
        desired_swing_foot,
        swing_foot,
        poses: poses(model, &biped, &record.positions)?,
    };
    let along = (0..record.times.len()).map(|k| {
        let state = [record.positions[k].as_slice(), record.rates[k].as_slice()];
        (record.times[k], state, record.torques[k].as_slice())
    });
    let actuators = size_actuators(model, along).map_err(WalkError::from)?;
    Ok(OneStepStudy {
        settings: *settings,
        end,
        stance,
        record,
        reaction_names,
        actuators,
        figures,
    })
}

/// The biped at nine instants evenly spread over the recorded step (`positions` non-empty).
fn poses(model: &dyn Model, biped: &Biped, positions: &[Vec<f64>]) -> Result<Vec<Pose>, WalkError> {
    let last = positions.len() - 1;
    (0..9).map(|k| Pose::at(model, biped, &positions[last * k / 8])).collect()
}

impl Pose {
    /// The biped at `q`, from the model's own points.
    pub fn at(model: &dyn Model, biped: &Biped, q: &[f64]) -> Result<Pose, WalkError> {
        let points = owned::point_positions(model, q)?;
        let at = |point: exo_interface::PointId| points[point.index()];
        let (hip, torso) = (at(biped.hip), at(biped.torso_com));
        Ok(Pose {
            hip,
            knees: biped.knees.map(at),
            ankles: biped.ankles.map(at),
            torso_top: [2.0 * torso[0] - hip[0], 2.0 * torso[1] - hip[1]],
            points,
        })
    }
}
