//! The emitter on a model made of its special cases (`tests/models/edge_cases.yaml`: trig
//! arguments offset by a parameter and by π/3, a half angle, a damper, a keyword and
//! upper-case names, a derived parameter called `N`): the emitted module compiles with
//! clippy's lints and `-D warnings`, and at a set of random states every function prints what the
//! derivation evaluates to. The model is not part of the `generated` crate, so the test
//! compiles it on its own.

use codegen::emit::emit_model;
use codegen::mechanics::derive;
use codegen::mechanics::kinematics::{vector, velocity};
use codegen::symbolic::{Expr, SymbolId};
use model_spec::{ParameterValues, load_file};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

const STATES: usize = 25;

/// The functions the program prints, one line each per state, with their arguments.
const CALLS: [&str; 14] = [
    "mass_matrix(&p, &q)",
    "velocity_bias(&p, &q, &qd)",
    "gravity_bias(&p, &q)",
    "bias(&p, &q, &qd)",
    "input_map(&p, &q)",
    "kinetic_energy(&p, &q, &qd)",
    "potential_energy(&p, &q)",
    "point_positions(&p, &q)",
    "point_velocities(&p, &q, &qd)",
    "spring_torques(&p, &q, &qd)",
    "held::constraint_jacobian(&p, &q)",
    "held::constraint_bias(&p, &q, &qd)",
    "held::spring_forces(&p, &q, &qd)",
    "held::mixed_system(&p, &q, &qd)",
];

/// A scratch folder for the program, removed when the test ends.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn edge_cases_compile_without_warnings_and_agree_with_the_derivation() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/edge_cases.yaml");
    let model = load_file(&path).expect("the fixture loads");
    let derivation = derive(&model).expect("the fixture derives");
    let source = emit_model(&model, &derivation, "edge_cases.yaml", &model.source.text)
        .expect("the fixture emits");
    // What the special cases must have produced.
    assert!(source.contains("pub r#type: f64"), "a keyword becomes a raw identifier");
    assert!(source.contains("pub k1_0: f64"), "coefficient fields avoid `k_1`");
    assert!(source.contains("#[allow(non_snake_case)]"), "`Phi` needs the allowance");
    assert!(source.contains("(q[2] / 2.0).sin()"), "the half angle is a base angle");

    let n = model.coordinates.len();
    let mut random = 0x0edd_ca5e_u64;
    let mut uniform = |low: f64, high: f64| {
        // A linear congruential step is plenty for a few states.
        random =
            random.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        low + (high - low) * ((random >> 11) as f64 / (1u64 << 53) as f64)
    };
    let states: Vec<[Vec<f64>; 2]> = (0..STATES)
        .map(|_| {
            let q = (0..n).map(|_| uniform(-3.0, 3.0)).collect();
            let qd = (0..n).map(|_| uniform(-2.0, 2.0)).collect();
            [q, qd]
        })
        .collect();

    let scratch =
        Scratch(std::env::temp_dir().join(format!("exo-edge-cases-{}", std::process::id())));
    std::fs::create_dir_all(&scratch.0).expect("a scratch folder");
    std::fs::write(scratch.0.join("model.rs"), &source).expect("writes the module");
    std::fs::write(scratch.0.join("main.rs"), program(&states)).expect("writes the program");
    let binary = scratch.0.join("check");
    let compile = |compiler: &str| {
        Command::new(compiler)
            .args(["--edition", "2024", "-D", "warnings", "-o"])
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
    let printed = String::from_utf8_lossy(&run.stdout).to_string();
    let mut lines = printed.lines();

    let s = &derivation.symbols;
    let parameters = ParameterValues::new(&model, &[]).expect("parameter values");
    let free = &derivation.free;
    let bias: Vec<Expr> =
        free.velocity_bias.iter().zip(&free.gravity_bias).map(|(v, h)| v + h).collect();
    let mut positions = Vec::new();
    for (body, motion) in model.bodies.iter().zip(&derivation.bodies) {
        for point in &body.points {
            positions.push(motion.world(&vector(s, &point.position).expect("a point")));
        }
        positions.push(motion.center_of_mass.clone());
    }
    let velocities: Vec<_> =
        positions.iter().map(|p| velocity(p, s).expect("a velocity")).collect();
    let springs: Vec<Expr> =
        model.springs.iter().map(|spring| s.expr(&spring.torque).expect("a law")).collect();
    let held = derivation.phases.iter().find(|p| p.equations.name == "held").expect("held");
    let constraints = &held.equations.constraints;
    let mut system: Vec<&Expr> = held.mixed.matrix.iter().flatten().collect();
    system.extend(&held.mixed.rhs);
    let expected: [Vec<&Expr>; 14] = [
        free.mass_matrix.iter().flatten().collect(),
        free.velocity_bias.iter().collect(),
        free.gravity_bias.iter().collect(),
        bias.iter().collect(),
        free.input_map.iter().flatten().collect(),
        vec![&derivation.kinetic_energy],
        vec![&derivation.potential_energy],
        positions.iter().flatten().collect(),
        velocities.iter().flatten().collect(),
        springs.iter().collect(),
        constraints.iter().flat_map(|c| &c.jacobian).collect(),
        constraints.iter().map(|c| &c.bias).collect(),
        held.equations.spring_forces.iter().collect(),
        system,
    ];
    for [q, qd] in &states {
        let mut values = vec![0.0; s.symbols.len()];
        for (i, &id) in s.parameters.iter().enumerate() {
            values[id.index()] = parameters.as_slice()[i];
        }
        for i in 0..n {
            values[s.coordinates[i].index()] = q[i];
            values[s.velocities[i].index()] = qd[i];
        }
        let value = |id: SymbolId| values[id.index()];
        for (call, exprs) in CALLS.iter().zip(&expected) {
            let line = lines.next().expect("a printed line");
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
                    terms
                        .map(|t| (t.coefficient().to_f64() * t.monomial().eval(&value)).abs())
                        .sum()
                })
                .fold(0.0, f64::max);
            for (index, (got, e)) in got.iter().zip(exprs).enumerate() {
                let want = e.eval(value);
                assert!((got - want).abs() <= 1e-12 * scale, "{call}[{index}]: {got} vs {want}");
            }
        }
    }
}

/// A program that prints every function's output at `states`, one line per call.
fn program(states: &[[Vec<f64>; 2]]) -> String {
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
        for call in CALLS {
            let _ = writeln!(text, "    println!(\"{{:?}}\", model::{call});");
        }
    }
    text.push_str("}\n");
    text
}
