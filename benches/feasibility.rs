//! Paper A's whole scenario, and the 10,000-scenario sweep of `exo sweep`.
//!
//! The scenario: 20 s at 1 ms, 20,001 instants of inverse dynamics through the
//! generated closed form, then the conditions (8), streamed and stored (as `exo feasibility`
//! runs it), through the compiled module and through the interpreter.

use criterion::{Criterion, criterion_group, criterion_main};
use exo_codegen::interpret::Interpreted;
use exo_interface::Model;
use exo_runtime::feasibility::{Assessor, ContactSample, assess};
use exo_runtime::inverse_dynamics::{Outputs, along_motion, for_each_instant};
use exo_runtime::sweep::{Study, sweep};
use exo_test_support::paper_a;
use std::hint::black_box;

/// Paper A's stance phase and its floor contact, as the model declares them.
fn study(model: &dyn Model) -> Study {
    let info = model.info();
    let phase = info.phase("stance").expect("a stance phase");
    let contact = info.contact("floor").expect("a floor contact");
    let reactions = info.phase_contact(phase, contact).expect("the floor is held").reactions;
    Study {
        phase,
        duration: 20.0,
        steps: 20_000,
        contact: reactions,
        friction: None,
        half_length: None,
    }
}

fn benchmarks(c: &mut Criterion) {
    let compiled = exo_generated::garcia2023_exoskeleton::Model::default();
    let file =
        exo_model_spec::load_str(paper_a::MODEL, "garcia2023_exoskeleton.yaml").expect("loads");
    let interpreted = Interpreted::new(&file).expect("interprets");
    let motion = paper_a::motion(0.5, 1.0);
    for (backend, model) in [("compiled", &compiled as &dyn Model), ("interpreted", &interpreted)] {
        let study = study(model);
        c.bench_function(
            &format!(
                "paper A scenario, streamed, {backend}: 20 s at 1 ms, inverse dynamics + conditions (8)"
            ),
            |b| {
                b.iter(|| {
                    let mut assessor = Assessor::new(Some(0.5), Some(0.1));
                    for_each_instant(
                        model,
                        study.phase,
                        black_box(&motion),
                        study.duration,
                        study.steps,
                        Outputs::ReactionsAndTorques,
                        |t, _, _, r| {
                            let sample = ContactSample::of(study.contact, t, r).expect("reactions");
                            let _ = assessor.push(&sample);
                        },
                    )
                    .expect("runs");
                    assessor.finish().expect("assesses")
                })
            },
        );
        c.bench_function(
            &format!(
                "paper A scenario, stored, {backend}: 20 s at 1 ms, inverse dynamics + conditions (8)"
            ),
            |b| {
                b.iter(|| {
                    let trajectory = along_motion(
                        model,
                        study.phase,
                        black_box(&motion),
                        study.duration,
                        study.steps,
                    )
                    .expect("runs");
                    let samples: Vec<ContactSample> = (0..trajectory.len())
                        .map(|k| {
                            ContactSample::of(study.contact, trajectory.times[k], trajectory.reactions(k))
                        })
                        .collect::<Result<_, _>>()
                        .expect("reactions");
                    assess(&samples, Some(0.5), Some(0.1)).expect("assesses")
                })
            },
        );
    }
}

/// The default `exo sweep`: 100 rates × 100 deviation scales, each 20 s at 1 ms, on all cores.
fn sweep_benchmark(c: &mut Criterion) {
    let model = exo_generated::garcia2023_exoskeleton::Model::default();
    let study = study(&model);
    let grid = |k: usize| 0.1 + 1.9 * k as f64 / 99.0;
    let motion_of = |index: usize| paper_a::motion(grid(index / 100), grid(index % 100));
    c.bench_function("paper A sweep: 10,000 scenarios of 20 s at 1 ms", |b| {
        b.iter(|| sweep(&model, &study, 10_000, &motion_of, &|| {}).expect("sweeps").len())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = benchmarks
}
criterion_group! {
    name = sweeps;
    config = Criterion::default().sample_size(10);
    targets = sweep_benchmark
}
criterion_main!(benches, sweeps);
