//! The mass matrix of a relative-angle model from composite bodies, for the generated code.
//!
//! A joint angle q_i of a tree turns the masses beyond its joint, S_i, about the joint's pivot
//! P_i: the velocity column of each mass k in S_i is s_i·ẑ×(r_k − P_i) and its angular-rate
//! column s_i, where s_i = ±1 is the sign of the coordinate's step. For two joint angles
//! whose sets nest, S_i ⊆ S_j (joint j between joint i and the root), the entry of M sums the
//! masses both move:
//!
//! - M_ij = s_i·s_j·Σ_{k ∈ S_i} [I_k + m_k·(r_k − P_i)·(r_k − P_j)] = s_i·s_j·(K_i + G_i·(P_i − P_j)),
//!
//! with the composite body beyond joint i: its inertia about the pivot K_i = Σ I_k + m_k·|r_k −
//! P_i|² and its first moment G_i = Σ m_k·(r_k − P_i). Both are computed from the leaves: a
//! child joint c adds K_c + 2·G_c·(P_c − P_i) + m_c·|P_c − P_i|² and G_c + m_c·(P_c − P_i), m_c
//! the mass beyond it. With the pivots D_i = P_i − P_root relative to their tree's root and
//! c_i = K_i + G_i·D_i, each off-diagonal entry is c_i − G_i·D_j: four operations, against an
//! entry of M_p and its share of the map M_q = Aᵀ·M_p·A. A coordinate that slides the masses
//! it moves along one constant direction u_a (a floating base's x and y) has M_aj = s_j·u_a·(ẑ×G_j)
//! with a joint angle beyond it and M_ab = u_a·u_b·Σ m over the masses both move; the rotors of
//! geared drives add their constant blocks I_r·w·wᵀ. This is the composite-rigid-body
//! algorithm, written as exact expressions.
//!
//! The form is used only where it holds, which is checked rather than assumed: every column is
//! compared with the derivatives of the positions and angles (a body whose angle is not its
//! joint's, or a slide along a turning axis, has none), and the sets of masses must nest.

use super::absolute_angles::{AngleStep, change_of_coordinates};
use super::kinematics::{BodyMotion, Point2, difference};
use super::lagrange::rotors;
use super::lower::ModelSymbols;
use super::steps::Steps;
use crate::symbolic::{Expr, SymbolId};
use exo_model_spec::model::Model;
use exo_model_spec::{Diagnostic, Span};

/// M_q from composite bodies: steps, then the entries, in the absolute coordinates' symbols.
#[derive(Debug, Clone)]
pub struct CompositeMassMatrix {
    /// The symbols the form was built on, plus one input symbol per step.
    pub symbols: ModelSymbols,
    /// `(symbol, value)` in evaluation order: the pivots, the composite bodies' moments and
    /// inertias, and their couplings.
    pub steps: Vec<(SymbolId, Expr)>,
    /// M in the model's coordinates q, both triangles.
    pub mass_matrix: Vec<Vec<Expr>>,
}

/// A mass the kinetic energy sums over: a body (with its inertia and angular rate) or a point
/// mass (with neither).
struct Mass {
    mass: Expr,
    position: Point2,
    inertia: Expr,
    rate: Expr,
}

/// How one coordinate of q moves the masses.
enum Motion {
    /// Turns them about `pivot` (the origin of body `body`), in the sense `sign`.
    Turn { body: usize, pivot: Point2, sign: i64 },
    /// Slides them along `direction`, which no coordinate changes.
    Slide { direction: Point2 },
}

/// M_q of a model in the absolute coordinates of `s`, where p = A·q by `steps` (`pivots[k]` is
/// the body step k turns), its bodies move as `motions` and its point masses are at
/// `point_positions`; `None` where some coordinate is neither a turn nor a slide of the masses
/// it moves, or their sets do not nest.
pub fn composite_mass_matrix(
    model: &Model,
    s: &ModelSymbols,
    steps: &[AngleStep],
    pivots: &[usize],
    motions: &[BodyMotion],
    point_positions: &[Point2],
) -> Result<Option<CompositeMassMatrix>, Diagnostic> {
    let span = model.bodies.first().map_or(Span::default(), |body| body.span);
    let n = s.coordinates.len();
    let change = change_of_coordinates(n, steps);
    let masses = masses(model, s, motions, point_positions)?;
    let mut motions_of_q = Vec::with_capacity(n);
    let mut moved: Vec<Vec<bool>> = Vec::with_capacity(n);
    for j in 0..n {
        let Some((motion, is_moved)) = motion_of(j, &masses, s, &change, steps, pivots, motions)
        else {
            return Ok(None);
        };
        motions_of_q.push(motion);
        moved.push(is_moved);
    }
    if !nested(&motions_of_q, &moved) {
        return Ok(None);
    }
    let mut builder = Steps::new(s.clone());
    let mut bodies = Bodies::new(&mut builder, model, &masses, &motions_of_q, &moved, span)?;
    let mut mass_matrix = vec![vec![Expr::zero(); n]; n];
    for a in 0..n {
        for b in 0..=a {
            let shared: Vec<usize> =
                (0..masses.len()).filter(|&k| moved[a][k] && moved[b][k]).collect();
            if shared.is_empty() {
                continue;
            }
            let entry = match (&motions_of_q[a], &motions_of_q[b]) {
                (Motion::Turn { sign: first, .. }, Motion::Turn { sign: second, .. }) => {
                    let (deep, shallow) =
                        if bodies.key(a) <= bodies.key(b) { (a, b) } else { (b, a) };
                    Expr::integer(first * second)
                        * bodies.coupling(&mut builder, deep, shallow, span)?
                }
                (Motion::Turn { sign, .. }, Motion::Slide { direction })
                | (Motion::Slide { direction }, Motion::Turn { sign, .. }) => {
                    let turn = if matches!(motions_of_q[a], Motion::Turn { .. }) { a } else { b };
                    let moment = &bodies.moments[turn];
                    Expr::integer(*sign) * (&direction[1] * &moment[0] - &direction[0] * &moment[1])
                }
                (Motion::Slide { direction: first }, Motion::Slide { direction: second }) => {
                    let total: Expr = shared.iter().map(|&k| masses[k].mass.clone()).sum();
                    (&first[0] * &second[0] + &first[1] * &second[1]) * total
                }
            };
            mass_matrix[a][b] = entry;
        }
    }
    for (inertia, rate) in rotors(model, s, motions)? {
        let weights: Vec<Expr> = (0..n).map(|j| rate_column(&rate, s, &change, j)).collect();
        for a in 0..n {
            for b in 0..=a {
                mass_matrix[a][b] += &inertia * &weights[a] * &weights[b];
            }
        }
    }
    // The upper triangle mirrors the lower one.
    let mass_matrix: Vec<Vec<Expr>> =
        (0..n).map(|a| (0..n).map(|b| mass_matrix[a.max(b)][a.min(b)].clone()).collect()).collect();
    let outputs: Vec<&Expr> = mass_matrix.iter().flatten().collect();
    let (symbols, steps) = builder.live(&outputs);
    Ok(Some(CompositeMassMatrix { symbols, steps, mass_matrix }))
}

/// How coordinate `j` moves the masses, and which it moves; `None` if it neither turns them
/// about its joint nor slides them along a fixed direction.
fn motion_of(
    j: usize,
    masses: &[Mass],
    s: &ModelSymbols,
    change: &[Vec<i64>],
    steps: &[AngleStep],
    pivots: &[usize],
    motions: &[BodyMotion],
) -> Option<(Motion, Vec<bool>)> {
    // The velocity and angular-rate columns of every mass.
    let columns: Vec<(Point2, Expr)> =
        masses.iter().map(|mass| column(mass, s, change, j)).collect();
    let moved: Vec<bool> = columns
        .iter()
        .map(|(velocity, rate)| !(velocity[0].is_zero() && velocity[1].is_zero() && rate.is_zero()))
        .collect();
    let motion = match steps.iter().position(|step| step.coordinate == j) {
        Some(k) => {
            let body = pivots[k];
            let sign = if steps[k].negated { -1 } else { 1 };
            let pivot = motions[body].origin.clone();
            let turns = masses.iter().zip(&columns).zip(&moved).all(
                |((mass, (velocity, rate)), &is_moved)| {
                    !is_moved || is_turned(mass, velocity, rate, &pivot, sign)
                },
            );
            if !turns {
                return None;
            }
            Motion::Turn { body, pivot, sign }
        }
        None => {
            let mut direction: Option<&Point2> = None;
            for ((velocity, rate), _) in columns.iter().zip(&moved).filter(|(_, m)| **m) {
                let same = direction.is_none_or(|d| equal(d, velocity));
                let fixed = !s
                    .coordinates
                    .iter()
                    .any(|&p| velocity[0].contains(p) || velocity[1].contains(p));
                if !rate.is_zero() || !same || !fixed {
                    return None;
                }
                direction = Some(velocity);
            }
            Motion::Slide { direction: direction.cloned().unwrap_or([Expr::zero(), Expr::zero()]) }
        }
    };
    Some((motion, moved))
}

/// The bodies, then the point masses, as the kinetic energy sums them.
fn masses(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
    point_positions: &[Point2],
) -> Result<Vec<Mass>, Diagnostic> {
    let mut masses = Vec::with_capacity(model.bodies.len() + model.point_masses.len());
    for (body, motion) in model.bodies.iter().zip(motions) {
        masses.push(Mass {
            mass: s.expr(&body.mass)?,
            position: motion.center_of_mass.clone(),
            inertia: s.expr(&body.inertia)?,
            rate: motion.angular_velocity.clone(),
        });
    }
    for (point, position) in model.point_masses.iter().zip(point_positions) {
        masses.push(Mass {
            mass: s.expr(&point.mass)?,
            position: position.clone(),
            inertia: Expr::zero(),
            rate: Expr::zero(),
        });
    }
    Ok(masses)
}

/// ∂r/∂q_j and ∂ω/∂q̇_j of a mass: Σ_i A_ij·∂/∂p_i.
fn column(mass: &Mass, s: &ModelSymbols, change: &[Vec<i64>], j: usize) -> (Point2, Expr) {
    let mut velocity = [Expr::zero(), Expr::zero()];
    for (i, row) in change.iter().enumerate().filter(|(_, row)| row[j] != 0) {
        let coefficient = Expr::integer(row[j]);
        let p = s.coordinates[i];
        velocity[0] += &coefficient * mass.position[0].diff(p);
        velocity[1] += &coefficient * mass.position[1].diff(p);
    }
    (velocity, rate_column(&mass.rate, s, change, j))
}

/// ∂ω/∂q̇_j of an angular rate ω linear in ṗ.
fn rate_column(rate: &Expr, s: &ModelSymbols, change: &[Vec<i64>], j: usize) -> Expr {
    change
        .iter()
        .zip(&s.velocities)
        .filter(|(row, _)| row[j] != 0)
        .map(|(row, &rate_of_p)| Expr::integer(row[j]) * rate.diff(rate_of_p))
        .sum()
}

/// Whether a mass's columns are those of a turn about `pivot`: s·ẑ×(r − P), and s for a body's
/// rate (a point mass has no inertia, so its rate does not enter M).
fn is_turned(mass: &Mass, velocity: &Point2, rate: &Expr, pivot: &Point2, sign: i64) -> bool {
    let arm = difference(&mass.position, pivot);
    let sign = Expr::integer(sign);
    let turned = [-(&sign * &arm[1]), &sign * &arm[0]];
    let rate_turns = mass.inertia.is_zero() && rate.is_zero() || (rate - &sign).is_zero();
    rate_turns && equal(velocity, &turned)
}

fn equal(a: &Point2, b: &Point2) -> bool {
    (&a[0] - &b[0]).is_zero() && (&a[1] - &b[1]).is_zero()
}

/// Whether every two coordinates' sets of masses are disjoint or one holds the other, and a
/// slide's holds every turn's it meets (a slide beyond a turn moves along a turning axis).
fn nested(motions: &[Motion], moved: &[Vec<bool>]) -> bool {
    let within = |inner: &[bool], outer: &[bool]| inner.iter().zip(outer).all(|(&i, &o)| !i || o);
    let meet = |a: &[bool], b: &[bool]| a.iter().zip(b).any(|(&x, &y)| x && y);
    (0..moved.len()).all(|a| {
        (0..a).all(|b| {
            if !meet(&moved[a], &moved[b]) {
                return true;
            }
            match (&motions[a], &motions[b]) {
                (Motion::Turn { .. }, Motion::Slide { .. }) => within(&moved[a], &moved[b]),
                (Motion::Slide { .. }, Motion::Turn { .. }) => within(&moved[b], &moved[a]),
                _ => within(&moved[a], &moved[b]) || within(&moved[b], &moved[a]),
            }
        })
    })
}

/// The composite bodies of the turns, from the leaves, as steps.
struct Bodies {
    /// Per coordinate: (number of masses moved, coordinate), the order of the tree (a turn's
    /// composite body lies within those of larger keys that it meets).
    keys: Vec<(usize, usize)>,
    /// Per coordinate: the pivot relative to its tree's root (zero for a slide and a root).
    pivots: Vec<Point2>,
    moments: Vec<Point2>,
    inertias: Vec<Expr>,
    /// c_i = K_i + G_i·D_i, made when first read.
    couplings: Vec<Option<Expr>>,
    names: Vec<String>,
}

impl Bodies {
    fn new(
        builder: &mut Steps,
        model: &Model,
        masses: &[Mass],
        motions: &[Motion],
        moved: &[Vec<bool>],
        span: Span,
    ) -> Result<Self, Diagnostic> {
        let n = motions.len();
        let zero = || [Expr::zero(), Expr::zero()];
        let keys: Vec<(usize, usize)> =
            (0..n).map(|j| (moved[j].iter().filter(|&&m| m).count(), j)).collect();
        let within = |inner: usize, outer: usize| {
            moved[inner].iter().zip(&moved[outer]).all(|(&i, &o)| !i || o)
        };
        let turns: Vec<usize> = (0..n)
            .filter(|&j| matches!(motions[j], Motion::Turn { .. }) && keys[j].0 > 0)
            .collect();
        // A turn's parent: the smallest turn after it in key order whose masses hold its own.
        let parents: Vec<Option<usize>> = (0..n)
            .map(|i| {
                if !turns.contains(&i) {
                    return None;
                }
                turns
                    .iter()
                    .copied()
                    .filter(|&j| keys[j] > keys[i] && within(i, j))
                    .min_by_key(|&j| keys[j])
            })
            .collect();
        let mut by_key = turns.clone();
        by_key.sort_by_key(|&j| keys[j]);
        let names: Vec<String> = motions
            .iter()
            .map(|motion| match motion {
                Motion::Turn { body, .. } => model.bodies[*body].name.clone(),
                Motion::Slide { .. } => String::new(),
            })
            .collect();
        let pivot_of = |j: usize| match &motions[j] {
            Motion::Turn { pivot, .. } => pivot.clone(),
            Motion::Slide { .. } => zero(),
        };
        // The pivots from the roots outward.
        let mut pivots: Vec<Point2> = (0..n).map(|_| zero()).collect();
        for &i in by_key.iter().rev() {
            if let Some(parent) = parents[i] {
                let step = difference(&pivot_of(i), &pivot_of(parent));
                let value = [&pivots[parent][0] + &step[0], &pivots[parent][1] + &step[1]];
                pivots[i] = builder.point(&format!("pivot_{}", names[i]), value, span)?;
            }
        }
        // The composite bodies from the leaves inward.
        let mut moments: Vec<Point2> = (0..n).map(|_| zero()).collect();
        let mut inertias: Vec<Expr> = vec![Expr::zero(); n];
        for &i in &by_key {
            let pivot = pivot_of(i);
            let children: Vec<usize> =
                by_key.iter().copied().filter(|&c| parents[c] == Some(i)).collect();
            let mut moment = zero();
            let mut inertia = Expr::zero();
            for (k, mass) in masses.iter().enumerate() {
                if !moved[i][k] || children.iter().any(|&c| moved[c][k]) {
                    continue;
                }
                let arm = difference(&mass.position, &pivot);
                moment[0] += &mass.mass * &arm[0];
                moment[1] += &mass.mass * &arm[1];
                inertia += &mass.inertia + &mass.mass * (&arm[0] * &arm[0] + &arm[1] * &arm[1]);
            }
            for &c in &children {
                let arm = difference(&pivot_of(c), &pivot);
                let mass: Expr = (0..masses.len())
                    .filter(|&k| moved[c][k])
                    .map(|k| masses[k].mass.clone())
                    .sum();
                moment[0] += &moments[c][0] + &mass * &arm[0];
                moment[1] += &moments[c][1] + &mass * &arm[1];
                inertia += &inertias[c]
                    + Expr::integer(2) * (&moments[c][0] * &arm[0] + &moments[c][1] * &arm[1])
                    + &mass * (&arm[0] * &arm[0] + &arm[1] * &arm[1]);
            }
            moments[i] = builder.point(&format!("moment_{}", names[i]), moment, span)?;
            inertias[i] = builder.scalar(&format!("inertia_{}", names[i]), inertia, span)?;
        }
        Ok(Bodies { keys, pivots, moments, inertias, couplings: vec![None; n], names })
    }

    fn key(&self, coordinate: usize) -> (usize, usize) {
        self.keys[coordinate]
    }

    /// K_deep on the diagonal, c_deep − G_deep·D_shallow for a turn `shallow` whose
    /// composite body holds that of `deep`.
    fn coupling(
        &mut self,
        builder: &mut Steps,
        deep: usize,
        shallow: usize,
        span: Span,
    ) -> Result<Expr, Diagnostic> {
        if deep == shallow {
            return Ok(self.inertias[deep].clone());
        }
        let coupling = match &self.couplings[deep] {
            Some(coupling) => coupling.clone(),
            None => {
                let [moment, pivot] = [&self.moments[deep], &self.pivots[deep]];
                let value = &self.inertias[deep] + &moment[0] * &pivot[0] + &moment[1] * &pivot[1];
                let coupling =
                    builder.scalar(&format!("coupling_{}", self.names[deep]), value, span)?;
                self.couplings[deep] = Some(coupling.clone());
                coupling
            }
        };
        let [moment, pivot] = [&self.moments[deep], &self.pivots[shallow]];
        Ok(coupling - &moment[0] * &pivot[0] - &moment[1] * &pivot[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::absolute_angles::AbsoluteAngles;
    use crate::mechanics::derive;
    use exo_model_spec::chain::{AngleStyle, chain_model};

    /// A floating pelvis with two legs: a thigh and shank on one side, a thigh turned the
    /// other way on the other (a negated step), a point load on the first thigh, and a geared
    /// drive whose rotor turns with the left knee.
    const BRANCHED: &str = "\
name: branched
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 2, unit: kg}
  l: {value: 0.4, unit: m}
  I: {value: 0.03, unit: kg*m^2}
  m_load: {value: 0.5, unit: kg}
  gear: {value: 50, unit: '1'}
  I_rotor: {value: 2e-5, unit: kg*m^2}
coordinates:
  x: {kind: length}
  y: {kind: length}
  phi: {kind: angle, measured_from: horizontal, positive: counterclockwise}
  left: {kind: angle, measured_from: parent_axis, positive: counterclockwise}
  right: {kind: angle, measured_from: parent_axis, positive: clockwise}
  left_knee: {kind: angle, measured_from: parent_axis, positive: counterclockwise}
bodies:
  pelvis: {parent: ground, at: [x, y], angle: phi, mass: m, inertia: I, com: [0, 0.1], points: {hip: [0.05, 0]}}
  left_thigh: {parent: pelvis, at: hip, angle: phi + left, mass: m, inertia: I, com: [l/2, 0], points: {knee: [l, 0]}}
  right_thigh: {parent: pelvis, at: [0, 0], angle: phi - right, mass: m, inertia: I, com: [l/2, 0.01]}
  left_shank: {parent: left_thigh, at: knee, angle: phi + left + left_knee, mass: m, inertia: I, com: [l/2, 0]}
point_masses:
  load: {body: left_thigh, at: [0.1, 0.02], mass: m_load}
actuators:
  knee_drive: {between: [left_thigh, left_shank], gear_ratio: gear, rotor_inertia: I_rotor}
";

    fn absolute_form(text: &str) -> AbsoluteAngles {
        let model = exo_model_spec::load_str(text, "model.yaml").expect("the model loads");
        derive(&model).expect("the model derives").absolute.expect("an absolute-angle form")
    }

    /// The composite bodies' M, its steps substituted back, is Aᵀ·M_p·A of the Lagrange M_p in
    /// absolute angles, entry by entry and exactly.
    fn assert_composite_is_the_mapped_lagrange_mass_matrix(text: &str) {
        let absolute = absolute_form(text);
        let composite = absolute.composite.as_ref().expect("a composite form");
        let mass = &absolute.equations.mass_matrix;
        let n = mass.len();
        let a = change_of_coordinates(n, &absolute.steps);
        for i in 0..n {
            for j in 0..n {
                let mut mapped = Expr::zero();
                for (k, row) in mass.iter().enumerate() {
                    for (l, entry) in row.iter().enumerate() {
                        mapped += Expr::integer(a[k][i] * a[l][j]) * entry;
                    }
                }
                let mut expanded = composite.mass_matrix[i][j].clone();
                for (symbol, value) in composite.steps.iter().rev() {
                    expanded =
                        expanded.substitute(*symbol, value, &composite.symbols.symbols).unwrap();
                }
                assert!((expanded - mapped).is_zero(), "M[{i}][{j}]");
            }
        }
    }

    #[test]
    fn composite_mass_matrix_of_a_floating_relative_chain_is_the_lagrange_one() {
        assert_composite_is_the_mapped_lagrange_mass_matrix(&chain_model(5, AngleStyle::Relative));
    }

    #[test]
    fn composite_mass_matrix_of_the_orthosis_with_its_rotors_and_battery_is_the_lagrange_one() {
        assert_composite_is_the_mapped_lagrange_mass_matrix(include_str!(
            "../../../model-spec/models/knee_ankle_orthosis.yaml"
        ));
    }

    #[test]
    fn composite_mass_matrix_of_two_legs_with_a_negated_joint_and_a_rotor_is_the_lagrange_one() {
        assert_composite_is_the_mapped_lagrange_mass_matrix(BRANCHED);
    }

    /// Every model file with relative angles: where it has a composite form, the form is exact.
    #[test]
    fn composite_mass_matrices_of_the_shipped_models_are_the_lagrange_ones() {
        let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/../model-spec/models");
        let mut checked = 0;
        for entry in std::fs::read_dir(folder).expect("the models folder") {
            let path = entry.expect("an entry").path();
            let text = std::fs::read_to_string(&path).expect("a model file");
            let model = exo_model_spec::load_str(&text, "model.yaml").expect("the model loads");
            let derivation = derive(&model).expect("the model derives");
            if derivation.absolute.as_ref().is_some_and(|a| a.composite.is_some()) {
                assert_composite_is_the_mapped_lagrange_mass_matrix(&text);
                checked += 1;
            }
        }
        assert!(checked >= 1, "no shipped model has a composite form");
    }

    /// A link that slides along a turning link (a telescope) moves along no fixed direction,
    /// so the model has no composite form, and keeps M_p and the map.
    #[test]
    fn telescoping_link_has_no_composite_form() {
        let text = "\
name: telescope
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 1, unit: kg}
  I: {value: 0.01, unit: kg*m^2}
coordinates:
  q1: {kind: angle, measured_from: horizontal, positive: counterclockwise}
  d: {kind: length}
  q2: {kind: angle, measured_from: parent_axis, positive: counterclockwise}
bodies:
  inner: {parent: ground, at: [0, 0], angle: q1, mass: m, inertia: I, com: [0.2, 0]}
  outer: {parent: inner, at: [d, 0], angle: q1 + q2, mass: m, inertia: I, com: [0.2, 0]}
";
        assert!(absolute_form(text).composite.is_none());
    }
}
