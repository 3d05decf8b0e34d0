//! Paper B's single-support step: one step with the controller's solve at every integration
//! stage, through both backends; and Tables 1 and 2 tuned, every row's β₁⁰ by a scan and
//! Brent's method, in parallel, as `exo tune` runs them.

use codegen::interpret::Interpreted;
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use runtime::model::Model;
use runtime::walking::gait::Gait;
use runtime::walking::step::{Biped, BipedNames, StepSettings, single_support_step};
use runtime::walking::tuning::{Search, tune};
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
    let file = model_spec::load_str(BIPED, "lavrovsky2014_biped.yaml").expect("loads");
    let mut compiled: Box<dyn Model> = Box::new(generated::lavrovsky2014_biped::Model::default());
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

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = benchmarks
}
criterion_main!(benches);
