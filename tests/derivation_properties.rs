//! Properties of the derived equations at random states, against an independent numerical
//! route: the mass matrix from body Jacobians (finite differences of the positions that
//! model-spec's numeric kinematics computes), and the Lagrange equations from
//! M(q)·q̈ + Ṁ·q̇ − ½∂(q̇ᵀMq̇)/∂q + ∂V/∂q differentiated numerically. None of it uses codegen.

use codegen::mechanics::{Derivation, derive};
use codegen::symbolic::SymbolId;
use model_spec::kinematics::Evaluator;
use model_spec::{Model, ParameterValues, load_file};
use proptest::prelude::*;
use std::path::Path;

fn model(name: &str) -> Model {
    load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("model-spec/models").join(name))
        .expect("model loads")
}

/// Numeric mass matrix and energies from model-spec's kinematics.
struct Numeric<'m> {
    model: &'m Model,
    evaluator: Evaluator<'m>,
}

impl Numeric<'_> {
    fn value(&self, e: &model_spec::expr::Expr) -> f64 {
        let values = self.evaluator.parameters();
        e.eval(&|name| self.model.parameter(name).map(|id| values.get(id)))
            .expect("a parameter expression")
    }

    /// (mass, inertia, world position of the centre of mass, angle) of every body and point mass.
    fn masses(&self, q: &[f64]) -> Vec<(f64, f64, [f64; 2], f64)> {
        let frames = self.evaluator.frames(q).expect("frames");
        let local = |v: &[model_spec::expr::Expr; 2]| [self.value(&v[0]), self.value(&v[1])];
        let mut out: Vec<_> = self
            .model
            .bodies
            .iter()
            .zip(&frames)
            .map(|(b, f)| {
                (self.value(&b.mass), self.value(&b.inertia), f.apply(local(&b.com)), f.angle)
            })
            .collect();
        out.extend(self.model.point_masses.iter().map(|p| {
            let f = frames[p.body.0];
            (self.value(&p.mass), 0.0, f.apply(local(&p.position)), f.angle)
        }));
        out
    }

    fn mass_matrix(&self, q: &[f64]) -> Vec<Vec<f64>> {
        const STEP: f64 = 1e-6;
        let n = q.len();
        let mut jacobians: Vec<Vec<[f64; 3]>> = Vec::new(); // per mass, per coordinate: (∂x, ∂y, ∂θ)
        for k in 0..n {
            let (mut plus, mut minus) = (q.to_vec(), q.to_vec());
            plus[k] += STEP;
            minus[k] -= STEP;
            let (a, b) = (self.masses(&plus), self.masses(&minus));
            for (index, (pa, pb)) in a.iter().zip(&b).enumerate() {
                if jacobians.len() <= index {
                    jacobians.push(Vec::new());
                }
                let d = |u: f64, v: f64| (u - v) / (2.0 * STEP);
                jacobians[index].push([d(pa.2[0], pb.2[0]), d(pa.2[1], pb.2[1]), d(pa.3, pb.3)]);
            }
        }
        let masses = self.masses(q);
        let mut m = vec![vec![0.0; n]; n];
        for ((mass, inertia, _, _), jacobian) in masses.iter().zip(&jacobians) {
            for i in 0..n {
                for j in 0..n {
                    let (a, b) = (jacobian[i], jacobian[j]);
                    m[i][j] += mass * (a[0] * b[0] + a[1] * b[1]) + inertia * a[2] * b[2];
                }
            }
        }
        m
    }

    fn potential(&self, q: &[f64]) -> f64 {
        let g = [self.value(&self.model.gravity[0]), self.value(&self.model.gravity[1])];
        self.masses(q).iter().map(|(m, _, p, _)| -m * (g[0] * p[0] + g[1] * p[1])).sum()
    }

    /// M·q̈ + Ṁ·q̇ − ½ ∂(q̇ᵀ M q̇)/∂q + ∂V/∂q.
    fn lagrange(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        const STEP: f64 = 1e-4;
        let n = q.len();
        let shifted = |direction: &[f64], scale: f64| -> Vec<f64> {
            q.iter().zip(direction).map(|(a, d)| a + scale * d).collect()
        };
        let m = self.mass_matrix(q);
        let (m_plus, m_minus) =
            (self.mass_matrix(&shifted(qd, STEP)), self.mass_matrix(&shifted(qd, -STEP)));
        let quadratic = |matrix: &Vec<Vec<f64>>| -> f64 {
            (0..n).map(|i| (0..n).map(|j| qd[i] * matrix[i][j] * qd[j]).sum::<f64>()).sum()
        };
        (0..n)
            .map(|i| {
                let mut unit = vec![0.0; n];
                unit[i] = 1.0;
                let inertial: f64 = (0..n).map(|j| m[i][j] * qdd[j]).sum();
                let m_dot: f64 =
                    (0..n).map(|j| (m_plus[i][j] - m_minus[i][j]) / (2.0 * STEP) * qd[j]).sum();
                let (up, down) = (shifted(&unit, STEP), shifted(&unit, -STEP));
                let kinetic_slope = (quadratic(&self.mass_matrix(&up))
                    - quadratic(&self.mass_matrix(&down)))
                    / (4.0 * STEP);
                let potential_slope = (self.potential(&up) - self.potential(&down)) / (2.0 * STEP);
                inertial + m_dot - kinetic_slope + potential_slope
            })
            .collect()
    }
}

/// Values of every symbol of the derivation: parameters from the model, the state given.
fn values(
    d: &Derivation,
    parameters: &ParameterValues,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> impl Fn(SymbolId) -> f64 {
    let s = &d.symbols;
    let mut table = vec![0.0; s.symbols.len()];
    for (i, &p) in s.parameters.iter().enumerate() {
        table[p.index()] = parameters.as_slice()[i];
    }
    for i in 0..q.len() {
        table[s.coordinates[i].index()] = q[i];
        table[s.velocities[i].index()] = qd[i];
        table[s.accelerations[i].index()] = qdd[i];
    }
    move |id: SymbolId| table[id.index()]
}

fn is_positive_definite(m: &[Vec<f64>]) -> bool {
    // Cholesky: all pivots positive.
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let pivot = m[i][i] - sum;
                if pivot <= 0.0 {
                    return false;
                }
                l[i][i] = pivot.sqrt();
            } else {
                l[i][j] = (m[i][j] - sum) / l[j][j];
            }
        }
    }
    true
}

fn check_state(name: &str, state: &[f64]) {
    let model = model(name);
    let d = derive(&model).expect("derives");
    let parameters = ParameterValues::new(&model, &[]).expect("parameters");
    let numeric = Numeric { model: &model, evaluator: Evaluator::new(&model, parameters.clone()) };
    let n = model.coordinates.len();
    let (q, rest) = state.split_at(n);
    let (qd, qdd) = rest.split_at(n);
    let at = values(&d, &parameters, q, qd, qdd);
    let mass: Vec<Vec<f64>> =
        d.free.mass_matrix.iter().map(|row| row.iter().map(|e| e.eval(&at)).collect()).collect();
    for i in 0..n {
        for j in 0..n {
            assert_eq!(
                d.free.mass_matrix[i][j], d.free.mass_matrix[j][i],
                "M is symmetric exactly"
            );
        }
    }
    assert!(is_positive_definite(&mass), "{name}: M is not positive definite at {q:?}");
    let reference = numeric.mass_matrix(q);
    let scale = reference.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
    for i in 0..n {
        for j in 0..n {
            assert!(
                (mass[i][j] - reference[i][j]).abs() <= 1e-7 * scale,
                "{name}: M[{i}][{j}] {} vs {}",
                mass[i][j],
                reference[i][j]
            );
        }
    }
    let expected = numeric.lagrange(q, qd, qdd);
    let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    for i in 0..n {
        let ours: f64 = (0..n).map(|j| mass[i][j] * qdd[j]).sum::<f64>()
            + d.free.velocity_bias[i].eval(&at)
            + d.free.gravity_bias[i].eval(&at);
        assert!(
            (ours - expected[i]).abs() <= 1e-5 * scale,
            "{name}: row {i}: {ours} vs {}",
            expected[i]
        );
    }
    // The velocity bias is exactly the acceleration-free part: M·q̈ + h_v has no other q̈ terms.
    let accelerations = &d.symbols.accelerations;
    for h in &d.free.velocity_bias {
        assert!(accelerations.iter().all(|&a| !h.contains(a)));
    }
}

fn state(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, 3 * n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn paper_a_equations_match_the_numerical_route(s in state(6)) {
        check_state("garcia2023_exoskeleton.yaml", &s);
    }

    #[test]
    fn paper_b_equations_match_the_numerical_route(s in state(7)) {
        check_state("lavrovsky2014_biped.yaml", &s);
    }
}
