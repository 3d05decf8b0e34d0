//! Paper B's single-support step: one step with the controller's solve at every integration
//! stage, through both backends; Tables 1 and 2 tuned, every row's β₁⁰ by a scan and Brent's
//! method, in parallel, as `exo tune` runs them; and the full step (double support, then
//! single support): one step, and the six reported settings tuned in parallel; walking on: a
//! step of the level-ground periodic gait with its touchdown, the same step with its
//! variational equations (the return map and its Jacobian), twenty steps of it asked for
//! (walked until the unstable gait fails), and that gait found with its Floquet multipliers.

use criterion::{Criterion, criterion_group, criterion_main};
use exo_codegen::interpret::Interpreted;
use exo_interface::Model;
use exo_papers::paper_b::cases::{Cases, Reading};
use exo_papers::paper_b::full_step::{FullStepSettings, TorsoChoice, full_step, tune_full_step};
use exo_papers::paper_b::gait::Gait;
use exo_papers::paper_b::periodic_gait::{
    StepStart, TOLERANCES, Unknowns, periodic_gait, return_map_with_jacobian,
};
use exo_papers::paper_b::step::{Biped, BipedNames, StepSettings, single_support_step};
use exo_papers::paper_b::torso::{GainUnits, TorsoGains};
use exo_papers::paper_b::tuning::{Search, tune};
use exo_papers::paper_b::walking::{WalkSettings, walk_from};
use rayon::prelude::*;
use std::hint::black_box;

const BIPED: &str = include_str!("../model-spec/models/lavrovsky2014_biped.yaml");
const TABLES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_tables.yaml");

/// (h, L, T, load) of every row of the tables' file.
fn rows() -> Vec<[f64; 4]> {
    let number = |line: &str, key: &str| -> f64 {
        let start = line.find(&format!("{key}: ")).expect("a key") + key.len() + 2;
        let rest = &line[start..];
        rest[..rest.find([',', '}']).expect("an end")].trim().parse().expect("a number")
    };
    TABLES
        .lines()
        .filter(|line| line.trim_start().starts_with("- {table:"))
        .map(|line| {
            [
                number(line, "h_cm") / 100.0,
                number(line, "L_cm") / 100.0,
                number(line, "T_s"),
                number(line, "load_kg"),
            ]
        })
        .collect()
}

fn benchmarks(c: &mut Criterion) {
    let gait = Gait { height: 0.865, length: 0.5, period: 0.7, swing_height: 0.02 };
    let settings = StepSettings::paper(gait, -100.0, -0.177);
    let file = exo_model_spec::load_str(BIPED, "lavrovsky2014_biped.yaml").expect("loads");
    let mut compiled: Box<dyn Model> =
        Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let mut interpreted: Box<dyn Model> = Box::new(Interpreted::new(&file).expect("interprets"));
    let biped = Biped::new(compiled.as_ref(), &BipedNames::default()).expect("layout");
    for (backend, model) in [("compiled", &mut compiled), ("interpreted", &mut interpreted)] {
        c.bench_function(&format!("paper B: one single-support step, {backend}"), |b| {
            b.iter(|| {
                single_support_step(model.as_mut(), &biped, black_box(&settings), false, None)
                    .expect("a step")
                    .rho
            })
        });
    }
    let rows = rows();
    assert_eq!(rows.len(), 31);
    let load = compiled.info().parameter("m_load").expect("m_load");
    c.bench_function("paper B: Tables 1 and 2 tuned (31 rows, in parallel)", |b| {
        b.iter(|| {
            rows.par_iter()
                .map(|&[h, l, t, kg]| {
                    let mut model = compiled.clone_box();
                    model.set_parameter(load, kg).expect("a load");
                    let gait = Gait { height: h, length: l, period: t, swing_height: 0.02 };
                    let settings = StepSettings::paper(gait, -100.0, -0.2);
                    tune(model.as_mut(), &biped, &settings, &Search::default()).expect("tuned").rho
                })
                .sum::<f64>()
        })
    });
}

/// The six settings of the full step the text reports: (c, β₀, torso law).
fn full_step_cases() -> [(f64, f64, TorsoChoice); 6] {
    let first = |eta_s| {
        TorsoChoice::First(TorsoGains {
            double: [0.0, 160.0],
            single: [4.0, eta_s],
            units: GainUnits::Torque,
        })
    };
    let second = TorsoChoice::Second { start: [0.02, 0.0] };
    [
        (-100.0, -0.21, first(94.0)),
        (-150.0, -0.223, first(165.0)),
        (-200.0, -0.23, first(170.0)),
        (-100.0, 0.3, second),
        (-150.0, 0.11, second),
        (-200.0, 0.01, second),
    ]
}

fn full_step_benchmarks(c: &mut Criterion) {
    let gait = Gait { height: 0.865, length: 0.5, period: 0.7, swing_height: 0.02 };
    let mut compiled: Box<dyn Model> =
        Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let biped = Biped::new(compiled.as_ref(), &BipedNames::default()).expect("layout");
    let cases = full_step_cases();
    let (stiffness, neutral_angle, torso) = cases[0];
    let settings = FullStepSettings::paper(gait, stiffness, neutral_angle, torso);
    c.bench_function("paper B: one full step (double, then single support), compiled", |b| {
        b.iter(|| {
            full_step(compiled.as_mut(), &biped, black_box(&settings), None)
                .expect("a step")
                .end
                .rho
        })
    });
    // As `exo step` searches: 81 points over [−0.8, 0.8] rad, then Brent.
    let search = Search { range: [-0.8, 0.8], points: 81, tolerance: 1e-6 };
    c.bench_function("paper B: the six full-step settings tuned (in parallel)", |b| {
        b.iter(|| {
            cases
                .par_iter()
                .map(|&(stiffness, neutral_angle, torso)| {
                    let mut model = compiled.clone_box();
                    let settings = FullStepSettings::paper(gait, stiffness, neutral_angle, torso);
                    tune_full_step(model.as_mut(), &biped, &settings, &search).expect("tuned").rho
                })
                .sum::<f64>()
        })
    });
}

fn walking_on_benchmarks(c: &mut Criterion) {
    let mut compiled: Box<dyn Model> =
        Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let biped = Biped::new(compiled.as_ref(), &BipedNames::default()).expect("layout");
    let cases = Cases::paper().expect("the paper's cases");
    let load = compiled.info().parameter(&cases.load_parameter).expect("the load");
    compiled.set_parameter(load, cases.load_kg).expect("a load");
    // Paper B's first case from the β₀ `exo step` tunes it to.
    let step = cases.settings(&cases.cases[0], 0.5205371511957204, &Reading::default());
    let settings = WalkSettings { step, steps: 1, friction: None, touchdown_duration: 0.005 };
    c.bench_function("paper B: the level-ground periodic gait with its multipliers", |b| {
        b.iter(|| {
            periodic_gait(compiled.as_mut(), &biped, black_box(&settings), Unknowns::LevelGround)
                .expect("a periodic gait")
                .spectral_radius()
        })
    });
    let periodic = periodic_gait(compiled.as_mut(), &biped, &settings, Unknowns::LevelGround)
        .expect("a periodic gait");
    let step = FullStepSettings {
        step: StepSettings { neutral_angle: periodic.neutral_angle, ..step.step },
        ..step
    };
    let start: StepStart = periodic.fixed_point;
    let accurate =
        FullStepSettings { step: StepSettings { tolerances: TOLERANCES, ..step.step }, ..step };
    for (tolerances, settings) in [("the walk's", &step), ("the return map's 1e-12", &accurate)] {
        let name = format!(
            "paper B: one step of the periodic gait with its variational equations (8 directions), {tolerances} tolerances"
        );
        c.bench_function(&name, |b| {
            b.iter(|| {
                let measured = biped.measured(compiled.as_ref()).expect("measured");
                return_map_with_jacobian(compiled.as_mut(), &measured, settings, &start, false)
                    .expect("the map and its Jacobian")
                    .1
                    .amax()
            })
        });
    }
    let [q, qd] = &periodic.state;
    for steps in [1, 5] {
        let walk = WalkSettings { step, steps, ..settings };
        let name =
            format!("paper B: {steps} steps of the periodic gait walked, touchdowns included");
        c.bench_function(&name, |b| {
            b.iter(|| {
                let walked = walk_from(compiled.as_mut(), &biped, &walk, Some([q, qd]), None)
                    .expect("a walk");
                assert!(walked.failure.is_none());
                walked.steps.len()
            })
        });
    }
    // Twenty asked for: the unstable gait walks 11 and stubs its foot in the twelfth.
    let walk = WalkSettings { step, steps: 20, ..settings };
    let name = "paper B: 20 steps of the periodic gait asked for, walked until it fails";
    c.bench_function(name, |b| {
        b.iter(|| {
            let walked =
                walk_from(compiled.as_mut(), &biped, &walk, Some([q, qd]), None).expect("a walk");
            assert!(walked.failure.is_some() && walked.steps.len() < 20);
            walked.steps.len()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = benchmarks, full_step_benchmarks, walking_on_benchmarks
}
criterion_main!(benches);
