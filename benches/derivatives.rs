//! What the exact derivatives of the inverse dynamics cost next to `mass_matrix_and_bias`,
//! measured in the same run: ∂τ/∂q with ∂τ/∂q̇ (one call) and dτ/dp for every given
//! parameter, for both papers' models and the planar chains of 4 to 20 links in both angle
//! styles, compiled, through the model interface. Before criterion's timings it prints their
//! operation counts and the ratios, each the median of interleaved pairs of batches (this
//! shared machine's speed drifts within a minute; pairs cancel the drift).
//!
//! Run with `cargo bench --features chain-benchmarks --bench derivatives`.

use criterion::{Criterion, criterion_group, criterion_main};
use exo_interface::{Function, Model};
use exo_model_spec::chain::{AngleStyle, chain_model};
use std::hint::black_box;
use std::time::Instant;

const PAIRS: usize = 101;
const CALLS_PER_BATCH: usize = 500;
const LINKS: [usize; 5] = [4, 8, 12, 16, 20];

/// A state with every coordinate, rate and acceleration non-zero.
fn state(n: usize) -> [Vec<f64>; 3] {
    [
        (0..n).map(|i| 0.3 + 0.17 * i as f64).collect(),
        (0..n).map(|i| 0.5 - 0.11 * i as f64).collect(),
        (0..n).map(|i| -0.2 + 0.07 * i as f64).collect(),
    ]
}

/// Nanoseconds per call of `function` at `state`, over a batch.
fn per_call(model: &dyn Model, function: Function, state: [&[f64]; 3], out: &mut [f64]) -> f64 {
    let start = Instant::now();
    for _ in 0..CALLS_PER_BATCH {
        model.evaluate_into(function, black_box(state), out).expect("evaluates");
        black_box(&out);
    }
    start.elapsed().as_secs_f64() * 1e9 / CALLS_PER_BATCH as f64
}

/// Median ns per call of `mass_matrix_and_bias` and of `function`, and the median of their
/// ratios, from interleaved pairs of batches.
fn paired(model: &dyn Model, function: Function) -> (f64, f64, f64) {
    let info = model.info();
    let [q, qd, qdd] = state(info.coordinates.len());
    let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
    let mut base_out = vec![0.0; info.output_len(Function::MassMatrixAndBias).expect("length")];
    let mut out = vec![0.0; info.output_len(function).expect("length")];
    let (mut base, mut other, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..PAIRS {
        let b = per_call(model, Function::MassMatrixAndBias, state, &mut base_out);
        let o = per_call(model, function, state, &mut out);
        base.push(b);
        other.push(o);
        ratios.push(o / b);
    }
    let median = |values: &mut Vec<f64>| {
        values.sort_by(f64::total_cmp);
        values[values.len() / 2]
    };
    (median(&mut base), median(&mut other), median(&mut ratios))
}

/// Flops (additions and multiplications) of the model's three functions, from the
/// generator's operation counts.
fn flops(text: &str) -> Option<[usize; 3]> {
    let model = exo_model_spec::load_str(text, "model.yaml").ok()?;
    let derivation = exo_codegen::mechanics::derive(&model).ok()?;
    let table = exo_codegen::emit::operation_counts(&model, &derivation).ok()?;
    let of = |name: &str| {
        table.iter().find(|(f, _)| f == name).map(|(_, c)| c.additions + c.multiplications)
    };
    Some([
        of("mass_matrix_and_bias")?,
        of("inverse_dynamics_state_derivatives")?,
        of("inverse_dynamics_parameter_derivatives")?,
    ])
}

/// The models of the table: both papers' and the chains, with their model-file texts.
fn models() -> Vec<(String, String, Box<dyn Model>)> {
    let mut models = Vec::new();
    for (name, text) in [
        (
            "garcia2023_exoskeleton",
            include_str!("../model-spec/models/garcia2023_exoskeleton.yaml"),
        ),
        ("lavrovsky2014_biped", include_str!("../model-spec/models/lavrovsky2014_biped.yaml")),
    ] {
        let compiled = exo_generated::all_models()
            .into_iter()
            .find(|m| m.info().name == name)
            .expect("a built model");
        models.push((name.to_string(), text.to_string(), compiled));
    }
    for style in [AngleStyle::Relative, AngleStyle::Absolute] {
        for links in LINKS {
            let name = format!("chain{links}_{}", style.name());
            let compiled = exo_generated::chains::all_models()
                .into_iter()
                .find(|m| m.info().name == name)
                .expect("a built chain");
            models.push((name, chain_model(links, style), compiled));
        }
    }
    models
}

fn print_table(models: &[(String, String, Box<dyn Model>)]) {
    println!(
        "| model | n | given parameters | mass_matrix_and_bias | ∂τ/∂q and ∂τ/∂q̇ | ratio | dτ/dp | ratio | flops: M and h / ∂τ/∂x / dτ/dp |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for (name, text, model) in models {
        let info = model.info();
        let (base, state_ns, state_ratio) =
            paired(model.as_ref(), Function::InverseDynamicsStateDerivatives);
        let (_, parameter_ns, parameter_ratio) =
            paired(model.as_ref(), Function::InverseDynamicsParameterDerivatives);
        let counts =
            flops(text).map(|[m, s, p]| format!("{m} / {s} / {p}")).unwrap_or_else(|| "?".into());
        println!(
            "| {name} | {} | {} | {base:.0} ns | {state_ns:.0} ns | {state_ratio:.2}× | {parameter_ns:.0} ns | {parameter_ratio:.2}× | {counts} |",
            info.coordinates.len(),
            info.given_parameters()
        );
    }
}

fn benchmarks(c: &mut Criterion) {
    let models = models();
    print_table(&models);
    for (name, _, model) in models.iter().take(2) {
        let [q, qd, qdd] = state(model.info().coordinates.len());
        let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        for function in [
            Function::MassMatrixAndBias,
            Function::InverseDynamicsStateDerivatives,
            Function::InverseDynamicsParameterDerivatives,
        ] {
            let mut out = vec![0.0; model.info().output_len(function).expect("length")];
            c.bench_function(&format!("{name}: {}", function.name()), |b| {
                b.iter(|| model.evaluate_into(function, black_box(state), &mut out).expect("runs"))
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = benchmarks
}
criterion_main!(benches);
