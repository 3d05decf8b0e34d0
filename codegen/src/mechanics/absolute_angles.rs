//! The absolute-angle form of a model whose body angles are sums of coordinates.
//!
//! With joint (relative) angles, link k of a chain turns by θ_k = q_1 + … + q_k, and every
//! entry M_ij of the mass matrix in q sums the couplings of all links beyond i and j: the
//! entries have O(n²) terms each and the matrix O(n⁴). In the absolute body angles θ = A·q
//! (a constant matrix) the kinetic energy couples pairs of bodies only, so M_θ has entries of
//! a term or two, and the equations in q follow exactly from
//!
//! - M_q(q) = Aᵀ·M_θ(θ)·A and h_q(q, q̇) = Aᵀ·h_θ(θ, A·q̇), with θ = A·q,
//!
//! because T(q, q̇) = T_θ(A·q, A·q̇) and V(q) = V_θ(A·q). The generated code evaluates the
//! θ form and applies A, which costs O(n) additions per vector and O(n²) per matrix
//! (see `emit::absolute`).
//!
//! A is found as a forest of [`AngleStep`]s θ_j = θ_parent ± q_j, one per angle coordinate:
//! the absolute angle that coordinate j adds to its parent body's. Models whose body angles
//! are single coordinates already (both papers') have no such form and need none.

use super::composite::{CompositeMassMatrix, composite_mass_matrix};
use super::kinematics::{self, BodyMotion, angular_velocity, velocity};
use super::lagrange::{Energies, LagrangeRows, energies, lagrange_rows};
use super::lower::ModelSymbols;
use super::newton_euler::{self, Sweep};
use crate::symbolic::{Expr, LinearForm, Rational, SymbolId, SymbolKind, SymbolicError};
use exo_model_spec::Diagnostic;
use exo_model_spec::model::Model;

/// θ at position `coordinate` of the absolute coordinates is θ at position `parent` (or zero)
/// plus `q[coordinate]`, or minus it when `negated`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AngleStep {
    pub coordinate: usize,
    pub parent: Option<usize>,
    pub negated: bool,
}

/// The model's equations in the absolute coordinates p = A·q: length coordinates as they
/// are, each angle coordinate's place taken by the absolute angle of the body it turns.
#[derive(Debug, Clone)]
pub struct AbsoluteAngles {
    /// The symbols with p as the coordinates (the angles are named `<body>_angle`).
    pub symbols: ModelSymbols,
    /// How p is computed from q, a parent's step before its children's.
    pub steps: Vec<AngleStep>,
    pub kinetic_energy: Expr,
    pub potential_energy: Expr,
    pub equations: LagrangeRows,
    /// h_p as a Newton–Euler sweep in p.
    pub sweep: Sweep,
    /// M_q from composite bodies, where the model's joints turn the bodies beyond them (on
    /// the sweep's symbols).
    pub composite: Option<CompositeMassMatrix>,
}

impl AbsoluteAngles {
    /// The symbols the functions in p are lowered with: those of the sweep's steps and, if
    /// there is one, of the composite bodies'.
    pub fn lowering_symbols(&self) -> &ModelSymbols {
        self.composite.as_ref().map_or(&self.sweep.symbols, |composite| &composite.symbols)
    }
}

/// The absolute-angle form, if the body angles are sums of coordinates that a forest of
/// [`AngleStep`]s produces (and some body angle has more than one coordinate).
pub fn absolute_angles(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Option<AbsoluteAngles>, Diagnostic> {
    let Some((steps, bodies)) = find_steps(s, motions) else { return Ok(None) };
    let at = |error: SymbolicError| super::kinematics::at(error, model.bodies[0].span);
    let mut symbols = s.clone();
    for (step, body) in steps.iter().zip(&bodies) {
        let name = unused_name(&symbols, &format!("{}_angle", model.bodies[*body].name));
        let theta = symbols.symbols.add_angle_coordinate(&name).map_err(at)?;
        // A new coordinate always has its rate and acceleration.
        let (Some(rate), Some(acceleration)) =
            (symbols.symbols.velocity_of(theta), symbols.symbols.acceleration_of(theta))
        else {
            return Ok(None);
        };
        symbols.coordinates[step.coordinate] = theta;
        symbols.velocities[step.coordinate] = rate;
        symbols.accelerations[step.coordinate] = acceleration;
    }
    // q_j = ±(θ_j − θ_parent), and the same for the rates: (q_j, q̇_j, angle, rate).
    let mut replacements: Vec<(SymbolId, SymbolId, LinearForm, Expr)> =
        Vec::with_capacity(steps.len());
    for step in &steps {
        let theta = |index: usize| LinearForm::angle(symbols.coordinates[index], &symbols.symbols);
        let mut angle = theta(step.coordinate).map_err(at)?;
        let mut rate = Expr::symbol(symbols.velocities[step.coordinate]);
        if let Some(parent) = step.parent {
            angle = angle - theta(parent).map_err(at)?;
            rate -= Expr::symbol(symbols.velocities[parent]);
        }
        if step.negated {
            angle = -angle;
            rate = -rate;
        }
        let coordinate = step.coordinate;
        replacements.push((s.coordinates[coordinate], s.velocities[coordinate], angle, rate));
    }
    let substitute = |expr: &Expr| -> Result<Expr, SymbolicError> {
        let mut result = expr.clone();
        for (coordinate, velocity, angle, rate) in &replacements {
            if result.contains(*coordinate) {
                result = result.substitute_angle(*coordinate, angle, &symbols.symbols)?;
            }
            if result.contains(*velocity) {
                result = result.substitute(*velocity, rate, &symbols.symbols)?;
            }
        }
        Ok(result)
    };
    let mut absolute_motions = Vec::with_capacity(motions.len());
    for motion in motions {
        let mut angle = motion.angle.clone();
        for (coordinate, _, replacement, _) in &replacements {
            angle = angle.substitute(*coordinate, replacement);
        }
        let origin = [
            substitute(&motion.origin[0]).map_err(at)?,
            substitute(&motion.origin[1]).map_err(at)?,
        ];
        let center_of_mass = [
            substitute(&motion.center_of_mass[0]).map_err(at)?,
            substitute(&motion.center_of_mass[1]).map_err(at)?,
        ];
        absolute_motions.push(BodyMotion {
            cos: Expr::cos_of(&angle),
            sin: Expr::sin_of(&angle),
            angular_velocity: angular_velocity(&angle, &symbols),
            center_of_mass_velocity: velocity(&center_of_mass, &symbols).map_err(at)?,
            angle,
            origin,
            center_of_mass,
        });
    }
    let computed = energies(model, &symbols, &absolute_motions)?;
    // Point masses are placed from the model's expressions, which may name coordinates.
    let energies = Energies {
        kinetic: substitute(&computed.kinetic).map_err(at)?,
        potential: substitute(&computed.potential).map_err(at)?,
    };
    let equations = lagrange_rows(&symbols, &energies).map_err(at)?;
    let mut point_positions = Vec::with_capacity(model.point_masses.len());
    for position in kinematics::point_positions(model, &symbols, &absolute_motions)? {
        point_positions
            .push([substitute(&position[0]).map_err(at)?, substitute(&position[1]).map_err(at)?]);
    }
    let sweep = newton_euler::sweep(model, &symbols, &absolute_motions, &point_positions)?;
    let composite = composite_mass_matrix(
        model,
        &sweep.symbols,
        &steps,
        &bodies,
        &absolute_motions,
        &point_positions,
    )?;
    Ok(Some(AbsoluteAngles {
        symbols,
        steps,
        kinetic_energy: energies.kinetic,
        potential_energy: energies.potential,
        equations,
        sweep,
        composite,
    }))
}

/// A as integers: row i holds p_i's coefficients of q (a step's row is its parent's plus ±1
/// at its own coordinate, the other coordinates' rows are those of the identity).
pub(crate) fn change_of_coordinates(n: usize, steps: &[AngleStep]) -> Vec<Vec<i64>> {
    let mut rows: Vec<Vec<i64>> =
        (0..n).map(|i| (0..n).map(|j| i64::from(i == j)).collect()).collect();
    for step in steps {
        let mut row = match step.parent {
            Some(parent) => rows[parent].clone(),
            None => vec![0; n],
        };
        row[step.coordinate] = if step.negated { -1 } else { 1 };
        rows[step.coordinate] = row;
    }
    rows
}

/// Whether the model's angles are sums of coordinates, so that it has an absolute-angle form
/// (what [`absolute_angles`] derives when it does).
pub(crate) fn applies(s: &ModelSymbols, motions: &[BodyMotion]) -> bool {
    find_steps(s, motions).is_some()
}

/// The steps and, for each, the first body whose angle it is; `None` when the body angles
/// are single coordinates already or no forest of steps produces them.
fn find_steps(s: &ModelSymbols, motions: &[BodyMotion]) -> Option<(Vec<AngleStep>, Vec<usize>)> {
    let position = |atom: SymbolId| s.coordinates.iter().position(|&q| q == atom);
    let angle_coordinates = s
        .coordinates
        .iter()
        .filter(|&&q| s.symbols.kind(q) == Some(SymbolKind::Coordinate { angle: true }))
        .count();
    // Each body angle's coordinate part, as (position in q, coefficient), sign-normalised.
    let mut forms: Vec<(Vec<(usize, Rational)>, usize)> = Vec::new();
    for (body, motion) in motions.iter().enumerate() {
        let mut form: Vec<(usize, Rational)> = motion
            .angle
            .atoms()
            .iter()
            .filter_map(|(atom, coefficient)| Some((position(*atom)?, coefficient.clone())))
            .collect();
        if form.first().is_some_and(|(_, coefficient)| coefficient.is_negative()) {
            form = form.into_iter().map(|(index, coefficient)| (index, -coefficient)).collect();
        }
        if !form.is_empty() && !forms.iter().any(|(known, _)| known == &form) {
            forms.push((form, body));
        }
    }
    if forms.iter().all(|(form, _)| form.len() == 1) || forms.len() != angle_coordinates {
        return None;
    }
    let mut steps: Vec<AngleStep> = Vec::with_capacity(forms.len());
    let mut used = vec![false; s.coordinates.len()];
    for (index, (form, _)) in forms.iter().enumerate() {
        // The parent is an earlier form (or zero) that differs from this one in one coordinate
        // with coefficient ±1.
        let mut candidates = std::iter::once(None).chain((0..index).map(Some));
        let step = candidates.find_map(|parent| {
            let base: &[(usize, Rational)] = parent.map_or(&[], |p: usize| &forms[p].0);
            let difference = difference(form, base);
            match difference.as_slice() {
                [(coordinate, coefficient)]
                    if !used[*coordinate]
                        && (coefficient.is_one() || (-coefficient.clone()).is_one()) =>
                {
                    Some(AngleStep {
                        coordinate: *coordinate,
                        parent: parent.map(|p| steps[p].coordinate),
                        negated: coefficient.is_negative(),
                    })
                }
                _ => None,
            }
        })?;
        used[step.coordinate] = true;
        steps.push(step);
    }
    Some((steps, forms.iter().map(|(_, body)| *body).collect()))
}

/// `form − base`, without zero coefficients, sorted by position.
fn difference(form: &[(usize, Rational)], base: &[(usize, Rational)]) -> Vec<(usize, Rational)> {
    let mut result: Vec<(usize, Rational)> = form.to_vec();
    for (index, coefficient) in base {
        match result.iter_mut().find(|(i, _)| i == index) {
            Some(entry) => entry.1 = &entry.1 - coefficient,
            None => result.push((*index, -coefficient.clone())),
        }
    }
    result.retain(|(_, coefficient)| !coefficient.is_zero());
    result.sort_by_key(|(index, _)| *index);
    result
}

/// `base`, or `base_` with as many underscores as it takes to be a new name.
fn unused_name(s: &ModelSymbols, base: &str) -> String {
    let mut name = base.to_string();
    while s.symbols.by_name(&name).is_some() {
        name.push('_');
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::derive;
    use exo_model_spec::chain::{AngleStyle, chain_model};

    /// Aᵀ·M_θ(A·q)·A and Aᵀ·h_θ(A·q, A·q̇), written back in q, equal the equations derived in
    /// q directly: exactly, term by term.
    fn assert_change_of_coordinates_is_exact(text: &str, expected_steps: usize) {
        let model = exo_model_spec::load_str(text, "model.yaml").expect("the model loads");
        let derivation = derive(&model).expect("the model derives");
        let absolute = derivation.absolute.as_ref().expect("an absolute-angle form");
        assert_eq!(absolute.steps.len(), expected_steps);
        let s = &derivation.symbols;
        let p = &absolute.symbols;
        let n = s.coordinates.len();
        let a: Vec<Vec<Rational>> = change_of_coordinates(n, &absolute.steps)
            .into_iter()
            .map(|row| row.into_iter().map(Rational::from).collect())
            .collect();
        let back = |expr: &Expr| {
            let mut result = expr.clone();
            for step in &absolute.steps {
                let i = step.coordinate;
                let mut angle = LinearForm::zero();
                let mut rate = Expr::zero();
                for (j, coefficient) in a[i].iter().enumerate() {
                    let q = LinearForm::angle(s.coordinates[j], &s.symbols);
                    if !coefficient.is_zero() {
                        angle = angle + q.expect("an angle coordinate").scaled(coefficient);
                        rate += Expr::constant(coefficient.clone()) * Expr::symbol(s.velocities[j]);
                    }
                }
                result = result.substitute_angle(p.coordinates[i], &angle, &p.symbols).unwrap();
                result = result.substitute(p.velocities[i], &rate, &p.symbols).unwrap();
            }
            result
        };
        let equations = &absolute.equations;
        let mass: Vec<Vec<Expr>> =
            equations.mass_matrix.iter().map(|row| row.iter().map(back).collect()).collect();
        let scale = |k: usize, i: usize, e: &Expr| Expr::constant(a[k][i].clone()) * e.clone();
        for i in 0..n {
            for j in 0..n {
                let mut transformed = Expr::zero();
                for (k, row) in mass.iter().enumerate() {
                    for (l, entry) in row.iter().enumerate() {
                        transformed += scale(k, i, &scale(l, j, entry));
                    }
                }
                assert!(
                    (transformed
                        - &derivation.in_coordinates().expect("in coordinates").free.mass_matrix
                            [i][j])
                        .is_zero(),
                    "M[{i}][{j}]"
                );
            }
            for (absolute_bias, bias) in [
                (
                    &equations.velocity_bias,
                    &derivation.in_coordinates().expect("in coordinates").free.velocity_bias,
                ),
                (
                    &equations.gravity_bias,
                    &derivation.in_coordinates().expect("in coordinates").free.gravity_bias,
                ),
            ] {
                let transformed: Expr = (0..n).map(|k| scale(k, i, &back(&absolute_bias[k]))).sum();
                assert!((transformed - &bias[i]).is_zero(), "h[{i}]");
            }
        }
    }

    #[test]
    fn relative_chain_equations_are_the_absolute_ones_mapped_by_the_change_of_coordinates() {
        assert_change_of_coordinates_is_exact(&chain_model(4, AngleStyle::Relative), 4);
    }

    #[test]
    fn knee_ankle_orthosis_equations_are_the_absolute_ones_mapped_by_the_change_of_coordinates() {
        let text = include_str!("../../../model-spec/models/knee_ankle_orthosis.yaml");
        assert_change_of_coordinates_is_exact(text, 4);
    }

    #[test]
    fn models_in_absolute_angles_have_no_second_form() {
        let model = exo_model_spec::load_str(&chain_model(3, AngleStyle::Absolute), "chain.yaml")
            .expect("the chain loads");
        assert!(derive(&model).expect("derives").absolute.is_none());
    }
}
