//! The two backends behind the model interface agree: for every model file and the emitter's
//! fixtures (`tests/models/`, 8-link chains in both angle styles), the compiled module
//! (`generated`) and the interpreter running the same programs give the same numbers for
//! every function, at 1,000 random states, to 1e-12 of each output's size (they evaluate the same operations in the same order, so the
//! observed difference is zero; the tolerance only allows for a compiler that contracts
//! multiply–adds).

use exo_codegen::interpret::Interpreted;
use exo_interface::{Model, PhaseId};
use exo_model_spec::chain::{AngleStyle, chain_model};
use exo_model_spec::load_file;
use std::collections::BTreeSet;
use std::path::Path;

#[path = "support/model_files.rs"]
mod model_files;
#[path = "support/symbolic.rs"]
mod symbolic;

use model_files::model_files;

const STATES: usize = 1000;

/// Every output of every function at (q, q̇, q̈), as named lists.
fn everything(model: &dyn Model, [q, qd, qdd]: [&[f64]; 3]) -> Vec<(String, Vec<f64>)> {
    let info = model.info();
    let (n, na, np, ns) =
        (info.coordinates.len(), info.actuators.len(), info.points.len(), info.springs.len());
    let mut outputs: Vec<(String, Vec<f64>)> = Vec::new();
    let mut push = |name: &str, values: &[f64]| outputs.push((name.to_string(), values.to_vec()));
    let mut mass = vec![0.0; n * n];
    model.mass_matrix(q, &mut mass).expect("M");
    push("mass_matrix", mass.as_slice());
    let mut vector = vec![0.0; n];
    model.velocity_bias(q, qd, &mut vector).expect("h_v");
    push("velocity_bias", &vector);
    model.gravity_bias(q, &mut vector).expect("h_g");
    push("gravity_bias", &vector);
    model.bias(q, qd, &mut vector).expect("h");
    push("bias", &vector);
    let mut bias = vec![0.0; n];
    model.mass_matrix_and_bias(q, qd, &mut mass, &mut bias).expect("M and h");
    push("mass_matrix_and_bias.M", mass.as_slice());
    push("mass_matrix_and_bias.h", bias.as_slice());
    let mut input = vec![0.0; n * na];
    model.input_map(q, &mut input).expect("B");
    push("input_map", input.as_slice());
    push("kinetic_energy", &[model.kinetic_energy(q, qd).expect("T")]);
    push("potential_energy", &[model.potential_energy(q).expect("V")]);
    let mut points = vec![0.0; 2 * np];
    model.point_positions(q, &mut points).expect("points");
    push("point_positions", &points);
    model.point_velocities(q, qd, &mut points).expect("point velocities");
    push("point_velocities", &points);
    let mut springs = vec![0.0; ns];
    model.spring_torques(q, qd, &mut springs).expect("springs");
    push("spring_torques", &springs);
    let mut gaps = vec![0.0; 2 * info.loops.len()];
    model.loop_gaps(q, &mut gaps).expect("loop gaps");
    push("loop_gaps", &gaps);
    let mut forces = vec![0.0; 2 * info.forces.len()];
    model.element_forces(q, qd, &mut forces).expect("element forces");
    push("element_forces", &forces);
    model.inverse_dynamics(q, qd, qdd, &mut vector).expect("τ");
    push("inverse_dynamics", &vector);
    let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
    model.inverse_dynamics_state_derivatives([q, qd, qdd], &mut dq, &mut dqd).expect("∂τ/∂x");
    push("d_inverse_dynamics_dq", &dq);
    push("d_inverse_dynamics_dqd", &dqd);
    let mut dparams = vec![0.0; n * info.given_parameters()];
    model.inverse_dynamics_parameter_derivatives([q, qd, qdd], &mut dparams).expect("∂τ/∂p");
    push("d_inverse_dynamics_dparams", &dparams);
    let wide = 2 * n + info.given_parameters();
    let mut input_map_rows = vec![0.0; n * na * wide];
    model.input_map_derivatives(q, &mut input_map_rows).expect("∂B");
    push("input_map_derivatives", &input_map_rows);
    for phase in info.phase_ids() {
        let phase_info = info.phase_info(phase).expect("a phase of the model");
        let name = |what: &str| format!("{}::{what}", phase_info.name);
        let m = phase_info.constraints.len();
        let mut jacobian = vec![0.0; m * n];
        model.constraint_jacobian(phase, q, &mut jacobian).expect("J");
        push(&name("constraint_jacobian"), jacobian.as_slice());
        let mut constraint_bias = vec![0.0; m];
        model.constraint_bias(phase, q, qd, &mut constraint_bias).expect("J̇q̇");
        push(&name("constraint_bias"), &constraint_bias);
        model.spring_forces(phase, q, qd, &mut vector).expect("spring forces");
        push(&name("spring_forces"), &vector);
        let (mut a, mut b) = (vec![0.0; (n + m) * phase_info.columns.len()], vec![0.0; n + m]);
        model.mixed_system(phase, q, qd, &mut a, &mut b).expect("mixed system");
        push(&name("mixed_system.A"), a.as_slice());
        push(&name("mixed_system.b"), b.as_slice());
        let mut rows = vec![0.0; (m * n + m + n) * wide];
        model.constraint_and_spring_derivatives(phase, q, qd, &mut rows).expect("∂J, ∂Q");
        push(&name("constraint_and_spring_derivatives"), &rows);
        if phase_info.closed_form.is_some() {
            let (mut reactions, mut torques) = (vec![0.0; m], vec![0.0; na]);
            model.closed_form(phase, [q, qd, qdd], &mut reactions, &mut torques).expect("closed");
            push(&name("reactions"), &reactions);
            push(&name("torques"), &torques);
            let mut rows = vec![0.0; (m + na) * (wide + n)];
            model.closed_form_derivatives(phase, [q, qd, qdd], &mut rows).expect("closed ∂");
            push(&name("closed_form_derivatives"), &rows);
        }
    }
    outputs
}

/// The model file a compiled module came from.
fn file_of(name: &str) -> exo_model_spec::Model {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    for folder in ["../model-spec/models", "tests/models"] {
        let path = manifest.join(folder).join(format!("{name}.yaml"));
        if path.exists() {
            return load_file(&path).expect("the model loads");
        }
    }
    let style = [AngleStyle::Absolute, AngleStyle::Relative]
        .into_iter()
        .find(|style| name == format!("chain8_{}", style.name()))
        .expect("a model file or a chain");
    exo_model_spec::load_str(&chain_model(8, style), name).expect("the chain loads")
}

/// The models' names, sorted.
fn names(models: &[Box<dyn Model>]) -> BTreeSet<String> {
    models.iter().map(|model| model.info().name.to_string()).collect()
}

/// The stems of the YAML files in `folder` (relative to this crate).
fn stems(folder: &str) -> BTreeSet<String> {
    model_files(folder)
        .iter()
        .map(|path| path.file_stem().expect("a file name").to_string_lossy().into_owned())
        .collect()
}

#[test]
fn compiled_and_interpreted_models_agree_on_every_function() {
    let models = exo_generated::all_models();
    assert_eq!(names(&models), stems("../model-spec/models"), "a module per model file");
    let fixtures = exo_generated::fixtures::all_models();
    let mut expected = stems("tests/models");
    expected.extend(["chain8_absolute".to_string(), "chain8_relative".to_string()]);
    assert_eq!(names(&fixtures), expected, "a module per fixture and the two chains");
    for compiled in models.into_iter().chain(fixtures) {
        let info = compiled.info();
        let file = file_of(&info.name);
        let interpreted = Interpreted::new(&file).expect("the model interprets");
        let n = info.coordinates.len();
        let mut worst = 0.0f64;
        for (k, [q, qd]) in
            exo_test_support::random::states(n, STATES, 0x5eed_0010).iter().enumerate()
        {
            let qdd: Vec<f64> = q.iter().zip(qd).map(|(a, b)| 0.5 * a - b).collect();
            let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
            let expected = everything(compiled.as_ref(), state);
            let got = everything(&interpreted, state);
            for ((name, want), (_, have)) in expected.iter().zip(&got) {
                let scale = want.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                for (i, (w, h)) in want.iter().zip(have).enumerate() {
                    let difference = (w - h).abs() / scale;
                    worst = worst.max(difference);
                    assert!(
                        difference <= 1e-12,
                        "{} state {k}: {name}[{i}] compiled {w}, interpreted {h}",
                        info.name
                    );
                }
            }
        }
        eprintln!("{}: worst relative difference {worst:e} over {STATES} states", info.name);
    }
}

#[test]
fn parameter_changes_reach_both_backends_alike() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    let mut compiled = exo_generated::lavrovsky2014_biped::Model::default();
    let file = load_file(&root.join("lavrovsky2014_biped.yaml")).expect("loads");
    let mut interpreted = Interpreted::new(&file).expect("interprets");
    let load = compiled.info().parameter("m_load").expect("a load parameter");
    compiled.set_parameter(load, 50.0).expect("compiled takes 50 kg");
    interpreted.set_parameter(load, 50.0).expect("interpreted takes 50 kg");
    let phase: PhaseId = compiled.info().phase("single_support").expect("single support");
    let q = [-0.2, 0.85, 0.05, 0.3, -0.25, 0.1, -0.35];
    let qd = [0.5, 0.0, 0.1, 0.4, -1.0, 0.2, -0.8];
    let (a, b) = exo_interface::owned::mixed_system(&compiled, phase, &q, &qd).expect("A, b");
    let (a2, b2) = exo_interface::owned::mixed_system(&interpreted, phase, &q, &qd).expect("A, b");
    assert_eq!(a, a2);
    assert_eq!(b, b2);
    // The derived total mass follows: 136.4 kg with a 50 kg load (Appendix 1's numbers).
    let total = compiled.info().parameter("M").expect("M");
    assert!(
        (compiled.parameter(total).expect("a parameter") - 136.4).abs() < 1e-9,
        "{}",
        compiled.parameter(total).expect("a parameter")
    );
    assert_eq!(
        compiled.parameter(total).expect("a parameter"),
        interpreted.parameter(total).expect("a parameter")
    );
    // A derived parameter cannot be set, and an unphysical value is refused by both alike.
    assert!(compiled.set_parameter(total, 1.0).is_err());
    let thigh = compiled.info().parameter("m_thigh_human").expect("thigh mass");
    let refused = compiled.set_parameter(thigh, -1.0).expect_err("a negative mass");
    assert_eq!(interpreted.set_parameter(thigh, -1.0).expect_err("a negative mass"), refused);
    // Refused changes leave the parameters as they were.
    assert_eq!(compiled.parameter(thigh).expect("a parameter"), 9.0);
    assert_eq!(interpreted.parameter(thigh).expect("a parameter"), 9.0);
}
