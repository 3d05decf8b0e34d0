//! Compiling an emitted module on its own and reading what its functions print: for tests
//! of models that are not part of the `generated` crate.

#![allow(dead_code)]

use codegen::mechanics::lower::ModelSymbols;
use codegen::symbolic::{Expr, SymbolId};
use model_spec::{Model, ParameterValues};
use std::fmt::Write;
use std::path::PathBuf;
use std::process::Command;

/// A scratch folder for the program, removed when the test ends.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `count` states (q, q̇) of `n` coordinates, q in [−3, 3] and q̇ in [−2, 2], from `seed`.
pub fn random_states(n: usize, count: usize, seed: u64) -> Vec<[Vec<f64>; 2]> {
    let mut random = seed;
    let mut uniform = |low: f64, high: f64| {
        // A linear congruential step is plenty for a few states.
        random =
            random.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        low + (high - low) * ((random >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..count)
        .map(|_| {
            let q = (0..n).map(|_| uniform(-3.0, 3.0)).collect();
            let qd = (0..n).map(|_| uniform(-2.0, 2.0)).collect();
            [q, qd]
        })
        .collect()
}

/// Compiles `source` as module `model` of a program that prints each of `calls` (functions of
/// `model` with arguments `p`, `q`, `qd`, or blocks that name `model::` themselves) at every state, with `-D warnings` and clippy's lints, runs it
/// and returns its lines: the calls in order, state after state.
pub fn run_calls(
    name: &str,
    source: &str,
    calls: &[&str],
    states: &[[Vec<f64>; 2]],
) -> Vec<String> {
    let scratch = Scratch(std::env::temp_dir().join(format!("exo-{name}-{}", std::process::id())));
    std::fs::create_dir_all(&scratch.0).expect("a scratch folder");
    std::fs::write(scratch.0.join("model.rs"), source).expect("writes the module");
    std::fs::write(scratch.0.join("main.rs"), program(calls, states)).expect("writes the program");
    let binary = scratch.0.join("check");
    let compile = |compiler: &str| {
        Command::new(compiler)
            .args(["--edition", "2024", "-O", "-D", "warnings", "-o"])
            .arg(&binary)
            .arg(scratch.0.join("main.rs"))
            .output()
    };
    // clippy-driver is rustc with clippy's lints (the workspace's `clippy -D warnings`);
    // plain rustc where the clippy component is missing.
    let compiled = compile("clippy-driver").or_else(|_| compile("rustc")).expect("a compiler runs");
    assert!(compiled.status.success(), "{}", String::from_utf8_lossy(&compiled.stderr));
    let run = Command::new(&binary).output().expect("the program runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    String::from_utf8_lossy(&run.stdout).lines().map(str::to_string).collect()
}

/// The printed lines (`calls` in order, state after state) hold the values of `expected`
/// (one list of expressions per call) at each state, with the model's default parameters.
pub fn assert_lines_are(
    model: &Model,
    s: &ModelSymbols,
    printed: &[String],
    calls: &[&str],
    expected: &[Vec<&Expr>],
    states: &[[Vec<f64>; 2]],
) {
    let parameters = ParameterValues::new(model, &[]).expect("parameter values");
    let mut lines = printed.iter();
    for [q, qd] in states {
        let mut values = vec![0.0; s.symbols.len()];
        for (&id, value) in s.parameters.iter().zip(parameters.as_slice()) {
            values[id.index()] = *value;
        }
        for (i, (&coordinate, &rate)) in s.coordinates.iter().zip(&s.velocities).enumerate() {
            values[coordinate.index()] = q[i];
            values[rate.index()] = qd[i];
        }
        let value = |id: SymbolId| values[id.index()];
        for (call, exprs) in calls.iter().zip(expected) {
            assert_line_is(call, lines.next().expect("a printed line"), exprs, &value);
        }
    }
}

/// A printed line holds the values of `exprs` at `value`, to 1e-12 of the largest term.
fn assert_line_is(call: &str, line: &str, exprs: &[&Expr], value: &impl Fn(SymbolId) -> f64) {
    let got: Vec<f64> = line
        .split(|c: char| "[](), ".contains(c))
        .filter(|part| !part.is_empty())
        .map(|part| part.parse().expect("a number"))
        .collect();
    assert_eq!(got.len(), exprs.len(), "{call}: {line}");
    let scale: f64 = exprs
        .iter()
        .map(|e| {
            let terms = e.terms().iter();
            terms.map(|t| (t.coefficient().to_f64() * t.monomial().eval(value)).abs()).sum()
        })
        .fold(0.0, f64::max);
    for (index, (got, e)) in got.iter().zip(exprs).enumerate() {
        let want = e.eval(value);
        assert!((got - want).abs() <= 1e-12 * scale, "{call}[{index}]: {got} vs {want}");
    }
}

/// A program that prints every call's output at `states`, one line per call.
fn program(calls: &[&str], states: &[[Vec<f64>; 2]]) -> String {
    let array = |values: &[f64]| {
        let items: Vec<String> = values.iter().map(|v| format!("{v:?}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut text = String::from(
        "#[allow(dead_code)]\nmod model {\n    include!(\"model.rs\");\n}\n\nfn main() {\n    \
         let p = model::Params::default();\n",
    );
    for [q, qd] in states {
        let _ = writeln!(text, "    let (q, qd) = ({}, {});", array(q), array(qd));
        for call in calls {
            // A block is printed as written; a call is one of the module's functions.
            let path = if call.starts_with('{') { "" } else { "model::" };
            let _ = writeln!(text, "    println!(\"{{:?}}\", {path}{call});");
        }
    }
    text.push_str("}\n");
    text
}
