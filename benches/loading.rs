//! Loading and checking a model file as `exo check` does, at sizes far past hand-written
//! files: paper A's model with 100,000 given parameters added, and with a chain of 100,000
//! derived ones, each defined by the one before. Before the timed runs it prints how much of
//! a load is the YAML parser's own (granit-parser's events, from which the model's tree is
//! built, read to the end), so that the rest, this project's, can be told apart.

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Instant;

const PAPER_A: &str = include_str!("../model-spec/models/garcia2023_exoskeleton.yaml");
const PARAMETERS: usize = 100_000;

/// Paper A's model with `line(k)` added to its parameters for k in 0..PARAMETERS.
fn with_parameters(line: impl Fn(usize) -> String) -> String {
    let (head, tail) = PAPER_A.split_once("parameters:\n").expect("a parameters section");
    let added: String = (0..PARAMETERS).map(|k| line(k) + "\n").collect();
    format!("{head}parameters:\n{added}{tail}")
}

fn files() -> [(&'static str, String); 2] {
    [
        (
            "100,000 given parameters",
            with_parameters(|k| format!("  p{k}: {{value: {k}.5, unit: kg}}")),
        ),
        (
            "a 100,000-deep chain of derived parameters",
            with_parameters(|k| match k {
                0 => "  c0: {value: 1, unit: kg}".to_string(),
                k => format!("  c{k}: {{derived: c{} + 1, unit: kg}}", k - 1),
            }),
        ),
    ]
}

fn benchmarks(c: &mut Criterion) {
    for (name, text) in files() {
        let start = Instant::now();
        let mut events = granit_parser::Parser::new_from_str(&text);
        while let Some(event) = events.next_event() {
            event.expect("parses");
        }
        let parser = start.elapsed();
        let start = Instant::now();
        exo_model_spec::load_str(&text, "many.yaml").expect("loads");
        println!(
            "{name}: {} kB, load and check {:.2} s, of which the YAML parser alone {:.2} s",
            text.len() / 1000,
            start.elapsed().as_secs_f64(),
            parser.as_secs_f64()
        );
        c.bench_function(&format!("load and check: paper A with {name}"), |b| {
            b.iter(|| exo_model_spec::load_str(&text, "many.yaml").expect("loads"))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = benchmarks
}
criterion_main!(benches);
