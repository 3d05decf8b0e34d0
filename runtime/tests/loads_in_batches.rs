//! Inverse dynamics in batches of states (`PhaseSolver::loads_of_states`, and along a motion,
//! which takes its instants in batches) against the same states solved one at a time
//! (`loads`): the same numbers to the bit for every phase of every model file through both
//! backends, and an error at the state or instant where one at a time meets it first, every
//! instant before it visited; buffers of the wrong length are an error, not a panic.

use exo_codegen::interpret::Interpreted;
use exo_interface::ModelError;
use exo_interface::motion::{Law, ProgrammeMotion};
use exo_interface::{Model, PhaseId};
use exo_runtime::closure::LoopClosure;
use exo_runtime::inverse_dynamics::{
    InverseDynamicsError, Outputs, PhaseSolver, Unsolved, along_motion, for_each_instant, loads,
};
use exo_test_support::random::Random;
use std::path::Path;
use std::sync::Arc;

/// 151 instants: two whole batches and part of a third.
const STEPS: usize = 150;
const DURATION: f64 = 1.5;

/// Every coordinate swings about its reference value, each at its own frequency.
fn swinging(d: &dyn Model) -> ProgrammeMotion {
    let laws = d.info().coordinates.iter().enumerate().map(|(k, coordinate)| {
        let (centre, omega) = (coordinate.reference, 1.0 + 0.37 * k as f64);
        let amplitude = 0.2;
        Law::Custom(Arc::new(move |t: f64| {
            let (sin, cos) = (omega * t).sin_cos();
            (centre + amplitude * sin, amplitude * omega * cos, -amplitude * omega * omega * sin)
        }))
    });
    ProgrammeMotion { laws: laws.collect() }
}

/// The instants one at a time, as the runtime solved them before it batched them: the state
/// (the loops closed from the last instant's), then `loads`; the instants up to the first
/// error, and that error.
type Solved = (Vec<(f64, Vec<f64>, Vec<f64>, Vec<f64>, f64)>, Option<InverseDynamicsError>);

fn one_at_a_time(d: &dyn Model, phase: PhaseId, motion: &ProgrammeMotion) -> Solved {
    let n = motion.laws.len();
    let mut closure = LoopClosure::of_motion(d, phase, motion).expect("a closure");
    let mut instants = Vec::new();
    for k in 0..=STEPS {
        let t = DURATION * k as f64 / STEPS as f64;
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        motion.at_into(t, &mut q, &mut qd, &mut qdd);
        if let Some(closure) = &mut closure
            && let Err(error) = closure.close(Some(t), &mut q, &mut qd, &mut qdd)
        {
            return (instants, Some(error.into()));
        }
        match loads(d, phase, &q, &qd, &qdd) {
            Ok(loads) => instants.push((t, q, loads.torques, loads.reactions, loads.residual)),
            Err(InverseDynamicsError::Unsolvable { t: None, reason }) => {
                return (instants, Some(InverseDynamicsError::Unsolvable { t: Some(t), reason }));
            }
            Err(InverseDynamicsError::NotFinite { t: None }) => {
                return (instants, Some(InverseDynamicsError::NotFinite { t: Some(t) }));
            }
            Err(error) => return (instants, Some(error)),
        }
    }
    (instants, None)
}

/// `along_motion` and `for_each_instant` against [`one_at_a_time`]; how many instants agreed.
fn check(d: &dyn Model, phase: PhaseId, motion: &ProgrammeMotion, name: &str) -> usize {
    let (expected, error) = one_at_a_time(d, phase, motion);
    let mut visited = 0;
    let streamed = for_each_instant(
        d,
        phase,
        motion,
        DURATION,
        STEPS,
        Outputs::ReactionsAndTorques,
        |t, q, torques, reactions| {
            let (t_one, q_one, torques_one, reactions_one, _) = &expected[visited];
            assert_eq!((t, q), (*t_one, q_one.as_slice()), "{name}: instant {visited}");
            assert_eq!(torques, torques_one.as_slice(), "{name}: torques at t = {t}");
            assert_eq!(reactions, reactions_one.as_slice(), "{name}: reactions at t = {t}");
            visited += 1;
        },
    );
    assert_eq!(visited, expected.len(), "{name}: instants visited before the end or the error");
    assert_eq!(streamed.err(), error, "{name}: for_each_instant");
    match along_motion(d, phase, motion, DURATION, STEPS) {
        Ok(trajectory) => {
            assert_eq!(error, None, "{name}: along_motion went past an error");
            for (k, (t, q, torques, reactions, _)) in expected.iter().enumerate() {
                assert_eq!(trajectory.times[k], *t, "{name}");
                assert_eq!(trajectory.q(k), q.as_slice(), "{name}: q at t = {t}");
                assert_eq!(trajectory.torques(k), torques.as_slice(), "{name}: torques at t = {t}");
                assert_eq!(trajectory.reactions(k), reactions.as_slice(), "{name}: at t = {t}");
            }
            let worst = expected.iter().map(|instant| instant.4).fold(0.0, f64::max);
            assert_eq!(trajectory.worst_residual(), worst, "{name}: the worst residual");
            assert_eq!(trajectory.len(), STEPS + 1, "{name}");
        }
        Err(along) => assert_eq!(Some(along), error, "{name}: along_motion"),
    }
    expected.len()
}

/// Every model file, compiled (`exo-generated`) and interpreted.
fn for_every_model(mut each: impl FnMut(&dyn Model)) {
    for compiled in exo_generated::all_models() {
        each(compiled.as_ref());
    }
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    for path in exo_model_spec::load::model_files(&folder).expect("the models folder") {
        let file = exo_model_spec::load_file(&path).expect("loads");
        each(&Interpreted::new(&file).expect("interprets"));
    }
}

#[test]
fn every_phase_along_a_motion_gives_each_instants_own_loads_through_both_backends() {
    let (mut phases, mut instants, mut mixed) = (0, 0, 0);
    for_every_model(|model| {
        let info = model.info();
        let motion = swinging(model);
        for phase in info.phase_ids() {
            let phase_info = info.phase_info(phase).unwrap();
            let name = format!("{} ({}), {}", info.name, model.backend().name(), phase_info.name);
            instants += check(model, phase, &motion, &name);
            phases += 1;
            mixed += usize::from(phase_info.closed_form.is_none());
        }
    });
    // Every model file's phases, both backends; some phases solve their mixed system.
    assert!(phases >= 2 * 10, "{phases} phases");
    assert!(mixed > 0, "no phase without a closed form");
    assert!(instants > phases * STEPS / 2, "{instants} instants agreed");
}

#[test]
fn a_loads_error_inside_a_batch_stops_the_walk_at_its_instant() {
    // Paper A's closed form, with a coordinate that is NaN from t = 0.5 s on: the 51st
    // instant of the first batch of states.
    let model = exo_generated::garcia2023_exoskeleton::Model::default();
    let phase = model.info().phase("stance").unwrap();
    let mut motion = swinging(&model);
    motion.laws[3] =
        Law::Custom(Arc::new(
            |t: f64| if t < 0.5 { (0.3, 0.0, 0.0) } else { (f64::NAN, 0.0, 0.0) },
        ));
    let visited = check(&model, phase, &motion, "paper A, NaN from 0.5 s");
    assert_eq!(visited, 50);
    let error = along_motion(&model, phase, &motion, DURATION, STEPS).unwrap_err();
    assert_eq!(error, InverseDynamicsError::NotFinite { t: Some(0.5) });
}

#[test]
fn a_loop_that_cannot_close_inside_a_batch_stops_the_walk_at_its_instant() {
    // The four-bar orthosis with its front and rear links left to the loop: the thigh's
    // angle swings, and from t = 1.2 s on it is NaN, which no link angles close. The
    // instants before are solved through the closure, in order, each from the last one's.
    let model = exo_generated::four_bar_knee_orthosis::Model::default();
    let info = model.info();
    let phase = info.phase("stance").unwrap();
    let mut motion = swinging(&model);
    for name in ["phi_front", "phi_rear"] {
        let k = info.coordinate(name).unwrap().index();
        motion.laws[k] = Law::ClosedByLoops { guess: info.coordinates[k].reference };
    }
    let thigh = info.coordinate("phi2").unwrap().index();
    let swing = std::mem::replace(&mut motion.laws[thigh], Law::Held(0.0));
    motion.laws[thigh] =
        Law::Custom(Arc::new(
            move |t: f64| {
                if t < 1.2 { swing.at(t) } else { (f64::NAN, 0.0, 0.0) }
            },
        ));
    let visited = check(&model, phase, &motion, "four-bar, thigh NaN from 1.2 s");
    assert_eq!(visited, 120);
}

#[test]
fn a_batch_of_states_gives_each_state_its_own_loads_and_stops_at_the_first_it_cannot_solve() {
    let mut random = Random::new(0xBA7C);
    let mut solved = 0;
    for_every_model(|model| {
        let info = model.info();
        let (n, actuators) = (info.coordinates.len(), info.actuators.len());
        for phase in info.phase_ids() {
            let name = format!("{} ({})", info.name, model.backend().name());
            let count = 77;
            let states: [Vec<f64>; 3] = std::array::from_fn(|_| {
                (0..count * n).map(|_| random.between(-1.0, 1.0)).collect()
            });
            let reaction_count = info.phase_info(phase).unwrap().reactions.len();
            let mut reactions = vec![0.0; count * reaction_count];
            let mut torques = vec![0.0; count * actuators];
            let mut residuals = vec![0.0; count];
            let mut solver = PhaseSolver::new(model, phase).unwrap();
            let batch = solver.loads_of_states(
                None,
                [&states[0], &states[1], &states[2]],
                &mut reactions,
                &mut torques,
                &mut residuals,
            );
            let done = batch.as_ref().map_or_else(|unsolved| unsolved.state, |()| count);
            for k in 0..count {
                let [q, qd, qdd] = [0, 1, 2].map(|a| &states[a][k * n..(k + 1) * n]);
                match loads(model, phase, q, qd, qdd) {
                    Ok(alone) if k < done => {
                        assert_eq!(
                            &torques[k * actuators..(k + 1) * actuators],
                            alone.torques,
                            "{name}"
                        );
                        let part = &reactions[k * reaction_count..(k + 1) * reaction_count];
                        assert_eq!(part, alone.reactions, "{name}: state {k}");
                        assert_eq!(residuals[k], alone.residual, "{name}: state {k}");
                        solved += 1;
                    }
                    Ok(_) => panic!("{name}: the batch stopped at {done}, state {k} solves alone"),
                    Err(error) => {
                        assert_eq!(batch, Err(Unsolved { state: k, error }), "{name}");
                        break;
                    }
                }
            }
        }
    });
    assert!(solved > 1000, "{solved} states agreed");
}

#[test]
fn batch_buffers_of_the_wrong_length_are_an_error_that_names_them() {
    let model = exo_generated::garcia2023_exoskeleton::Model::default();
    let phase = model.info().phase("stance").unwrap();
    let mut solver = PhaseSolver::new(&model, phase).unwrap();
    let (q, qd, qdd) = (vec![0.1; 12], vec![0.0; 12], vec![0.0; 12]);
    let (mut reactions, mut torques, mut residuals) = (vec![0.0; 6], vec![0.0; 5], vec![0.0; 2]);
    let error = solver
        .loads_of_states(None, [&q, &qd, &qdd], &mut reactions, &mut torques, &mut residuals)
        .unwrap_err();
    let expected = ModelError::WrongLength {
        model: "garcia2023_exoskeleton".into(),
        what: "the torques",
        expected: 6,
        found: 5,
    };
    assert_eq!(error, Unsolved { state: 0, error: expected.into() });
    // The states too: two states' worth of q for three states' outputs.
    let (mut reactions, mut torques, mut residuals) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 3]);
    let error = solver
        .loads_of_states(None, [&q, &qd, &qdd], &mut reactions, &mut torques, &mut residuals)
        .unwrap_err();
    assert!(
        matches!(error.error, InverseDynamicsError::Model(ModelError::WrongLength { .. })),
        "{error}"
    );
}
