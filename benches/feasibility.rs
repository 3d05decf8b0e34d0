//! Paper A's whole scenario, and the 10,000-scenario sweep of `exo sweep`.
//!
//! The scenario: 20 s at 1 ms, 20,001 instants of inverse dynamics through the
//! generated closed form, then the conditions (8), streamed and stored (as `exo feasibility`
//! runs it).

#[path = "../tests/support/paper_a.rs"]
mod paper_a;

use criterion::{Criterion, criterion_group, criterion_main};
use runtime::dynamics::Dynamics;
use runtime::feasibility::{Assessor, ContactSample, assess};
use runtime::inverse_dynamics::{Outputs, along_motion, for_each_instant};
use runtime::sweep::{ContactColumns, Study, sweep};
use std::hint::black_box;

fn benchmarks(c: &mut Criterion) {
    let model = generated::garcia2023_exoskeleton::Model::default();
    let motion = paper_a::motion(0.5, 1.0);
    c.bench_function(
        "paper A scenario, streamed: 20 s at 1 ms, inverse dynamics + conditions (8)",
        |b| {
            b.iter(|| {
                let mut assessor = Assessor::new(Some(0.5), Some(0.1));
                for_each_instant(
                    &model as &dyn Dynamics,
                    "stance",
                    black_box(&motion),
                    20.0,
                    20_000,
                    Outputs::ReactionsAndTorques,
                    |t, _, _, r| {
                        let _ = assessor.push(&ContactSample {
                            t,
                            tangential: r[0],
                            normal: r[1],
                            moment: Some(r[2]),
                        });
                    },
                )
                .expect("runs");
                assessor.finish().expect("assesses")
            })
        },
    );
    c.bench_function(
        "paper A scenario, stored: 20 s at 1 ms, inverse dynamics + conditions (8)",
        |b| {
            b.iter(|| {
                let trajectory = along_motion(
                    &model as &dyn Dynamics,
                    "stance",
                    black_box(&motion),
                    20.0,
                    20_000,
                )
                .expect("runs");
                let samples: Vec<ContactSample> = (0..trajectory.len())
                    .map(|k| {
                        let r = trajectory.reactions(k);
                        ContactSample {
                            t: trajectory.times[k],
                            tangential: r[0],
                            normal: r[1],
                            moment: Some(r[2]),
                        }
                    })
                    .collect();
                assess(&samples, Some(0.5), Some(0.1)).expect("assesses")
            })
        },
    );
}

/// The default `exo sweep`: 100 rates × 100 deviation scales, each 20 s at 1 ms, on all cores.
fn sweep_benchmark(c: &mut Criterion) {
    let model = generated::garcia2023_exoskeleton::Model::default();
    let study = Study {
        phase: "stance",
        duration: 20.0,
        steps: 20_000,
        contact: ContactColumns { tangential: 0, normal: 1, moment: Some(2) },
    };
    let grid = |k: usize| 0.1 + 1.9 * k as f64 / 99.0;
    let motion_of = |index: usize| Ok(paper_a::motion(grid(index / 100), grid(index % 100)));
    c.bench_function("paper A sweep: 10,000 scenarios of 20 s at 1 ms", |b| {
        b.iter(|| {
            sweep(&model as &dyn Dynamics, &study, 10_000, &motion_of, &|| {})
                .expect("sweeps")
                .len()
        })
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
