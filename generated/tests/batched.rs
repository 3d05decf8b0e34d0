//! A batch of states gives each state what a call for it alone gives: for every compiled
//! model, `mass_matrix_and_bias_batch` (which runs the generated `*_lanes` function on four
//! states at a time, and the rest one by one) against one `mass_matrix_and_bias` call per
//! state, to the bit, for batches of every length from 0 to 11, and the same for every
//! phase's closed form (`reactions_lanes`, `torques_lanes`); the interpreter's batch (its
//! programs run on four states at once) the same way; and a batch whose buffers do not fit
//! is an error that says which.

use exo_interface::{Function, Model, ModelError, PhaseFunction};

#[path = "support/model_files.rs"]
mod model_files;

/// A state per index, every coordinate and rate different, the angles within a few turns.
fn states(count: usize, n: usize) -> (Vec<f64>, Vec<f64>) {
    let value = |state: usize, index: usize, scale: f64| {
        let phase = (state * 7 + index * 3) as f64;
        scale * (0.37 * phase).sin() + 0.1 * index as f64
    };
    let q = (0..count * n).map(|k| value(k / n, k % n, 2.5)).collect();
    let qd = (0..count * n).map(|k| value(k / n + 5, k % n, 1.5)).collect();
    (q, qd)
}

/// The batch and the one-by-one calls, entry by entry, as bits.
fn batch_and_calls(model: &dyn Model, count: usize) -> (Vec<u64>, Vec<u64>) {
    let n = model.info().coordinates.len();
    let (q, qd) = states(count, n);
    let mut batch = vec![f64::NAN; count * (n * n + n)];
    model.mass_matrix_and_bias_batch(&q, &qd, &mut batch).expect("a batch");
    let mut calls = Vec::new();
    for state in 0..count {
        let (mut mass, mut bias) = (vec![0.0; n * n], vec![0.0; n]);
        let range = state * n..(state + 1) * n;
        model
            .mass_matrix_and_bias(&q[range.clone()], &qd[range], &mut mass, &mut bias)
            .expect("a call");
        calls.extend(mass.iter().chain(&bias).map(|value| value.to_bits()));
    }
    (batch.iter().map(|value| value.to_bits()).collect(), calls)
}

#[test]
fn every_compiled_models_batch_gives_each_state_its_own_call() {
    for model in exo_generated::all_models() {
        for count in 0..12 {
            let (batch, calls) = batch_and_calls(model.as_ref(), count);
            assert!(
                batch == calls,
                "{}: a batch of {count} differs from its calls",
                model.info().name
            );
        }
    }
}

#[test]
fn every_closed_forms_batch_gives_each_state_its_own_call() {
    let mut checked = 0;
    for model in exo_generated::all_models() {
        let info = model.info();
        let n = info.coordinates.len();
        for phase in info.phase_ids() {
            if info.phase_info(phase).unwrap().closed_form.is_none() {
                continue;
            }
            for function in [PhaseFunction::Reactions, PhaseFunction::Torques] {
                let function = Function::Phase(phase, function);
                let size = info.output_len(function).unwrap();
                for count in 0..12 {
                    let (q, qd) = states(count, n);
                    let (qdd, _) = states(count + 3, n);
                    let qdd = &qdd[3 * n..];
                    let mut batch = vec![f64::NAN; count * size];
                    model.evaluate_batch(function, [&q, &qd, qdd], &mut batch).expect("a batch");
                    for state in 0..count {
                        let range = state * n..(state + 1) * n;
                        let mut call = vec![0.0; size];
                        let one = [&q[range.clone()], &qd[range.clone()], &qdd[range]];
                        model.evaluate_into(function, one, &mut call).expect("a call");
                        let bits =
                            |values: &[f64]| values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                        assert_eq!(
                            bits(&batch[state * size..(state + 1) * size]),
                            bits(&call),
                            "{}: {function:?}, state {state} of a batch of {count}",
                            info.name
                        );
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 24, "{checked} batches checked");
    // The batch runs the lanes versions (not only one call per state): paper A's, lane by lane.
    use exo_generated::garcia2023_exoskeleton::stance;
    use exo_interface::lanes::{LANES, Lanes, Wide};
    let Some(wide) = Wide::detect() else {
        eprintln!("this processor has no AVX2: the lanes functions are not run here");
        return;
    };
    let p = exo_generated::garcia2023_exoskeleton::Params::default();
    let (q, qd) = states(LANES, 6);
    let lanes = |values: &[f64]| -> [Lanes; 6] {
        std::array::from_fn(|index| {
            wide.lanes(std::array::from_fn(|lane| values[lane * 6 + index]))
        })
    };
    let (q_lanes, qd_lanes) = (lanes(&q), lanes(&qd));
    let reactions = stance::reactions_lanes(wide, &p, &q_lanes, &qd_lanes, &qd_lanes);
    let torques = stance::torques_lanes(wide, &p, &q_lanes, &qd_lanes, &qd_lanes);
    for lane in 0..LANES {
        let state: [f64; 6] = std::array::from_fn(|index| q[lane * 6 + index]);
        let rates: [f64; 6] = std::array::from_fn(|index| qd[lane * 6 + index]);
        let one_reactions = stance::reactions(&p, &state, &rates, &rates);
        let one_torques = stance::torques(&p, &state, &rates, &rates);
        for k in 0..3 {
            assert_eq!(reactions[k].to_array()[lane].to_bits(), one_reactions[k].to_bits());
            assert_eq!(torques[k].to_array()[lane].to_bits(), one_torques[k].to_bits());
        }
    }
}

#[test]
fn every_interpreted_models_batch_gives_each_state_its_own_call() {
    // The interpreter runs each program on four states at once (every instruction dispatched
    // once for the four): every model file, batches of every length from 0 to 9.
    for path in model_files::model_files("../model-spec/models") {
        let file = exo_model_spec::load_file(&path).expect("loads");
        let interpreted = exo_codegen::interpret::Interpreted::new(&file).expect("interprets");
        for count in 0..10 {
            let (batch, calls) = batch_and_calls(&interpreted, count);
            assert!(batch == calls, "{}: a batch of {count} differs from its calls", file.name);
        }
    }
    // And the two backends agree on a batch (they run the same programs).
    let text = include_str!("../../model-spec/models/lavrovsky2014_biped.yaml");
    let file = exo_model_spec::load_str(text, "lavrovsky2014_biped.yaml").expect("loads");
    let interpreted = exo_codegen::interpret::Interpreted::new(&file).expect("interprets");
    let compiled = exo_generated::lavrovsky2014_biped::Model::default();
    assert_eq!(batch_and_calls(&compiled, 7).0, batch_and_calls(&interpreted, 7).0);
}

#[test]
fn a_batch_whose_buffers_do_not_fit_says_which() {
    let model = exo_generated::garcia2023_exoskeleton::Model::default();
    let n = model.info().coordinates.len();
    let (q, qd) = states(3, n);
    // Room for two and a half states' outputs.
    let mut out = vec![0.0; 2 * (n * n + n) + 3];
    let error = model.mass_matrix_and_bias_batch(&q, &qd, &mut out).expect_err("does not fit");
    assert!(
        matches!(error, ModelError::WrongLength { what: "the batch's outputs", .. }),
        "{error}"
    );
    // Outputs for three states, rates for two.
    let mut out = vec![0.0; 3 * (n * n + n)];
    let error = model.mass_matrix_and_bias_batch(&q, &qd[..2 * n], &mut out).expect_err("short");
    assert!(
        matches!(error, ModelError::WrongLength { what: "qd", expected, .. } if expected == 3 * n),
        "{error}"
    );
    // A function that reads no rates takes an empty array for them.
    let mut mass = vec![0.0; 3 * n * n];
    model.evaluate_batch(Function::MassMatrix, [&q, &[], &[]], &mut mass).expect("no rates needed");
}

#[test]
fn the_lanes_function_is_the_one_state_function_in_each_lane() {
    use exo_generated::lavrovsky2014_biped as biped;
    use exo_interface::lanes::{LANES, Lanes, Wide};
    let Some(wide) = Wide::detect() else {
        eprintln!("this processor has no AVX2: the lanes functions are not run here");
        return;
    };
    let p = biped::Params::default();
    let (q, qd) = states(LANES, 7);
    let lanes = |values: &[f64]| -> [Lanes; 7] {
        std::array::from_fn(|index| {
            wide.lanes(std::array::from_fn(|lane| values[lane * 7 + index]))
        })
    };
    let (mass, bias) = biped::mass_matrix_and_bias_lanes(wide, &p, &lanes(&q), &lanes(&qd));
    for lane in 0..LANES {
        let state: [f64; 7] = std::array::from_fn(|index| q[lane * 7 + index]);
        let rates: [f64; 7] = std::array::from_fn(|index| qd[lane * 7 + index]);
        let (one_mass, one_bias) = biped::mass_matrix_and_bias(&p, &state, &rates);
        for row in 0..7 {
            assert_eq!(bias[row].to_array()[lane].to_bits(), one_bias[row].to_bits());
            for column in 0..7 {
                let lanes = mass[row][column].to_array();
                assert_eq!(lanes[lane].to_bits(), one_mass[row][column].to_bits());
            }
        }
    }
}
