//! Per-call cost of the generated mass matrix + bias, next to numerical algorithms in the same
//! run: both papers' models, and planar n-link chains against their straight-line baseline, a
//! recursive Newton–Euler pass (bias) plus a composite-rigid-body mass matrix written for one
//! chain length at a time, allocation-free, into the caller's buffers
//! (`exo_test_support::recursive`). Before the timed runs it prints the generated code's
//! operation counts against n, with the composite-rigid-body algorithm's 4n² + 10n flops for
//! scale, then the chains' speed-ups measured in interleaved pairs (below), then criterion's
//! timings.
//!
//! Why pairs: this machine is shared, and its speed drifts by tens of percent within a
//! minute, which criterion's separate runs of the two sides turn into noise in the ratio.
//! Timing a batch of generated calls right before a batch of recursive ones, many times over,
//! and taking the median of the ratios cancels the drift.
//!
//! Run with `cargo bench --features chain-benchmarks --bench generated_code` (the feature
//! generates the chains into the `generated` crate).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use exo_model_spec::chain::{AngleStyle, chain_model};
use exo_test_support::recursive::Chain;
use std::hint::black_box;
use std::time::Instant;

/// Pairs of batches per chain, and calls per batch.
const PAIRS: usize = 201;
const CALLS_PER_BATCH: usize = 500;

/// One chain's interleaved timing: medians per call, and the ratios' median and 10th and
/// 90th percentiles, of the generated call returning its arrays and of the one writing
/// into the caller's (as the baseline does).
struct Paired {
    label: String,
    returned_ns: f64,
    into_ns: f64,
    recursive_ns: f64,
    speed_up_returned: [f64; 3],
    speed_up_into: [f64; 3],
}

fn paired(
    label: String,
    mut returned: impl FnMut(),
    mut into: impl FnMut(),
    mut recursive: impl FnMut(),
) -> Paired {
    fn batch(call: &mut impl FnMut()) -> f64 {
        let start = Instant::now();
        for _ in 0..CALLS_PER_BATCH {
            call();
        }
        start.elapsed().as_secs_f64() * 1e9 / CALLS_PER_BATCH as f64
    }
    let mut times: [Vec<f64>; 3] = Default::default();
    let (mut returned_ratios, mut into_ratios) = (Vec::new(), Vec::new());
    for _ in 0..PAIRS {
        let (v, i, r) = (batch(&mut returned), batch(&mut into), batch(&mut recursive));
        for (time, list) in [v, i, r].into_iter().zip(&mut times) {
            list.push(time);
        }
        returned_ratios.push(r / v);
        into_ratios.push(r / i);
    }
    let quantile = |values: &mut Vec<f64>, q: f64| {
        values.sort_by(f64::total_cmp);
        values[((values.len() - 1) as f64 * q).round() as usize]
    };
    let [returned_ns, into_ns, recursive_ns] = times.map(|mut list| quantile(&mut list, 0.5));
    Paired {
        label,
        returned_ns,
        into_ns,
        recursive_ns,
        speed_up_returned: [0.5, 0.1, 0.9].map(|q| quantile(&mut returned_ratios, q)),
        speed_up_into: [0.5, 0.1, 0.9].map(|q| quantile(&mut into_ratios, q)),
    }
}

fn print_paired(rows: &[Paired]) {
    println!(
        "| chain | generated, into the caller's arrays | generated, returned | straight-line recursive CRBA + RNEA | speed-up into (median of pairs) | 10th–90th percentile | speed-up returned | 10th–90th percentile |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    for row in rows {
        let [into, into_low, into_high] = row.speed_up_into;
        let [returned, low, high] = row.speed_up_returned;
        println!(
            "| {} | {:.0} ns | {:.0} ns | {:.0} ns | {into:.1}× | {into_low:.1}–{into_high:.1}× | {returned:.1}× | {low:.1}–{high:.1}× |",
            row.label, row.into_ns, row.returned_ns, row.recursive_ns
        );
    }
}

/// Flops of `mass_matrix`, `bias` and `mass_matrix_and_bias`, and the sin_cos calls of one.
fn counts(links: usize, style: AngleStyle) -> Option<(usize, usize, usize, usize)> {
    let text = chain_model(links, style);
    let model = exo_model_spec::load_str(&text, "chain.yaml").ok()?;
    let derivation = exo_codegen::mechanics::derive(&model).ok()?;
    let table = exo_codegen::emit::operation_counts(&model, &derivation).ok()?;
    let flops = |name: &str| {
        table
            .iter()
            .find(|(f, _)| f == name)
            .map(|(_, c)| (c.additions + c.multiplications, c.sin_cos_calls))
    };
    let ((m, trig), (b, _), (both, _)) =
        (flops("mass_matrix")?, flops("bias")?, flops("mass_matrix_and_bias")?);
    Some((m, b, both, trig))
}

fn print_operation_counts() {
    println!(
        "| chain | n | mass_matrix flops | CRBA 4n²+10n | bias flops | mass_matrix_and_bias flops | sin_cos calls |"
    );
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: |");
    for style in [AngleStyle::Absolute, AngleStyle::Relative] {
        for links in [2, 4, 8, 12, 16, 20] {
            let n = links + 2;
            if let Some((m, b, both, trig)) = counts(links, style) {
                println!(
                    "| {} | {links} | {m} | {} | {b} | {both} | {trig} |",
                    style.name(),
                    4 * n * n + 10 * n
                );
            }
        }
    }
}

macro_rules! papers {
    ($c:expr, $($model:ident),*) => {$({
        use exo_generated::$model as model;
        let p = model::Params::default();
        let q: [f64; model::N] = std::array::from_fn(|i| 0.3 + 0.1 * i as f64);
        let qd: [f64; model::N] = std::array::from_fn(|i| 0.2 - 0.05 * i as f64);
        $c.bench_function(concat!(stringify!($model), ": generated mass_matrix + bias"), |b| {
            b.iter(|| (model::mass_matrix(black_box(&p), black_box(&q)), model::bias(black_box(&p), black_box(&q), black_box(&qd))))
        });
        $c.bench_function(concat!(stringify!($model), ": generated mass_matrix_and_bias"), |b| {
            b.iter(|| model::mass_matrix_and_bias(black_box(&p), black_box(&q), black_box(&qd)))
        });
    })*};
}

macro_rules! chains {
    ($group:expr, $rows:expr, $(($module:ident, $links:expr, $style:expr)),*) => {$({
        use exo_generated::chains::$module as model;
        let p = model::Params::default();
        let q: [f64; model::N] = std::array::from_fn(|i| 0.3 + 0.1 * i as f64);
        let qd: [f64; model::N] = std::array::from_fn(|i| 0.2 - 0.05 * i as f64);
        let chain = Chain::<$links>::like_model($style);
        let (mut mass, mut bias) = ([0.0; model::N * model::N], [0.0; model::N]);
        let (mut rows, mut vector) = ([[0.0; model::N]; model::N], [0.0; model::N]);
        let label = format!("{} n={}", $style.name(), $links);
        $rows.push(paired(
            label.clone(),
            || { black_box(model::mass_matrix_and_bias(black_box(&p), black_box(&q), black_box(&qd))); },
            || { model::mass_matrix_and_bias_into(black_box(&p), black_box(&q), black_box(&qd), &mut rows, &mut vector); black_box((&rows, &vector)); },
            || { chain.mass_matrix_and_bias(black_box(&q), black_box(&qd), &mut mass, &mut bias); black_box((&mass, &bias)); },
        ));
        $group.bench_with_input(BenchmarkId::new("generated, two calls", &label), &(), |b, _| {
            b.iter(|| (model::mass_matrix(black_box(&p), black_box(&q)), model::bias(black_box(&p), black_box(&q), black_box(&qd))))
        });
        $group.bench_with_input(BenchmarkId::new("generated, one call", &label), &(), |b, _| {
            b.iter(|| model::mass_matrix_and_bias(black_box(&p), black_box(&q), black_box(&qd)))
        });
        $group.bench_with_input(BenchmarkId::new("recursive (CRBA + RNEA), straight-line", &label), &(), |b, _| {
            b.iter(|| { chain.mass_matrix_and_bias(black_box(&q), black_box(&qd), &mut mass, &mut bias); black_box((&mass, &bias)); })
        });
    })*};
}

fn benchmarks(c: &mut Criterion) {
    print_operation_counts();
    papers!(c, garcia2023_exoskeleton, lavrovsky2014_biped);
    let mut group = c.benchmark_group("chain mass_matrix + bias per call");
    let mut rows = Vec::new();
    chains!(
        group,
        rows,
        (chain2_absolute, 2, AngleStyle::Absolute),
        (chain4_absolute, 4, AngleStyle::Absolute),
        (chain8_absolute, 8, AngleStyle::Absolute),
        (chain12_absolute, 12, AngleStyle::Absolute),
        (chain16_absolute, 16, AngleStyle::Absolute),
        (chain20_absolute, 20, AngleStyle::Absolute),
        (chain2_relative, 2, AngleStyle::Relative),
        (chain4_relative, 4, AngleStyle::Relative),
        (chain8_relative, 8, AngleStyle::Relative),
        (chain12_relative, 12, AngleStyle::Relative),
        (chain16_relative, 16, AngleStyle::Relative),
        (chain20_relative, 20, AngleStyle::Relative)
    );
    group.finish();
    print_paired(&rows);
}

criterion_group!(benches, benchmarks);
criterion_main!(benches);
