//! A whole module's instruction list: the free-mechanism functions, one set per phase, the
//! parameters' program and the quantities, with the model's description.

use exo_interface::Function as Key;
use exo_model_spec::Model;
use exo_model_spec::model::ParameterDefinition;

use super::absolute::absolute_functions;
use super::coefficients::Coefficients;
use super::error::EmitError;
use super::function::{Context, Function};
use super::info::describe;
use super::names::checked;
use super::params;
use super::phase::{phase_derivatives, phase_ir};
use super::points::points;
use crate::ir::{Array, Coefficient, DynamicsIr, Functions, ModuleIr, Shape};
use crate::mechanics::absolute_angles::AbsoluteAngles;
use crate::mechanics::derivatives::{
    InverseDynamicsDerivatives, StateColumns, derivative_rows, inverse_dynamics_derivatives,
};
use crate::mechanics::newton_euler::Sweep;
use crate::mechanics::{Derivation, InCoordinates};
use crate::symbolic::Expr;
use crate::symbolic::SymbolId;

/// Which equations the dynamics functions evaluate: those in the model's coordinates (and
/// the sweep's symbols), or those in absolute angles.
#[derive(Clone, Copy)]
enum Form<'d> {
    Coordinates(&'d InCoordinates),
    AbsoluteAngles(&'d AbsoluteAngles),
}

/// The instruction list of the module for `model`.
pub(crate) fn module(model: &Model, derivation: &Derivation) -> Result<ModuleIr, EmitError> {
    checked(&model.name, "the model name")?;
    let s = &derivation.symbols;
    for parameter in &model.parameters {
        checked(&parameter.name, "the parameter")?;
    }
    let names: Vec<String> = model.parameters.iter().map(|p| p.name.clone()).collect();
    // The sweep's symbols are the model's plus those of its steps.
    // The coefficients' signs follow their values at the file's numbers, and a coefficient
    // equal to a derived parameter's definition reads that parameter.
    let values = exo_model_spec::values::ParameterValues::new(model, &[])
        .map(|values| values.as_slice().to_vec())
        .unwrap_or_default();
    let definitions: Vec<(usize, Expr)> = model
        .parameters
        .iter()
        .enumerate()
        .filter_map(|(index, p)| match &p.definition {
            ParameterDefinition::Derived(definition) => {
                s.expr(definition).ok().map(|value| (index, value))
            }
            ParameterDefinition::Value(_) => None,
        })
        .collect();
    let coefficients = Coefficients::new(&s.parameters, &names, &values, &definitions);
    // Without an absolute-angle form the functions are the equations in the coordinates,
    // and the sweep's symbols are the model's plus those of its steps.
    let form = match &derivation.absolute {
        Some(absolute) => Form::AbsoluteAngles(absolute),
        None => {
            Form::Coordinates(derivation.in_coordinates().map_err(|d| EmitError::Lowering {
                what: "the equations in the model's coordinates".into(),
                message: d.message,
            })?)
        }
    };
    let symbols = match form {
        Form::Coordinates(equations) => &equations.sweep.symbols,
        Form::AbsoluteAngles(_) => &derivation.symbols,
    };
    let mut context = Context::new(symbols, coefficients);
    for coordinate in &model.coordinates {
        // Coordinate names become parts of local names (`s_phi1`).
        checked(&coordinate.name, "the coordinate")?;
    }

    let (n, na, ns) = (s.coordinates.len(), s.actuators.len(), s.springs.len());
    let points = points(model, derivation)?;
    let springs: Vec<Expr> = model
        .springs
        .iter()
        .map(|spring| {
            s.expr(&spring.torque).map_err(|d| EmitError::Lowering {
                what: format!("the torque of spring `{}`", spring.name),
                message: d.message,
            })
        })
        .collect::<Result<_, _>>()?;
    let loop_gaps: Vec<&Expr> = derivation.loop_gaps.iter().flatten().collect();
    let element_forces: Vec<&Expr> =
        derivation.element_forces.iter().flat_map(|force| &force.world).collect();
    let np = points.names.len();
    let given: Vec<SymbolId> = s.given_parameters(model).collect();
    let equations = match form {
        Form::Coordinates(form) => Dynamics::new(
            (&form.free.mass_matrix, &form.free.velocity_bias, &form.free.gravity_bias),
            &form.sweep,
            (&form.kinetic_energy, &form.potential_energy),
            &given,
        ),
        Form::AbsoluteAngles(absolute) => Dynamics::new(
            (
                &absolute.equations.mass_matrix,
                &absolute.equations.velocity_bias,
                &absolute.equations.gravity_bias,
            ),
            &absolute.sweep,
            (&absolute.kinetic_energy, &absolute.potential_energy),
            &given,
        ),
    };
    let mut dynamics = dynamics_ir(&mut context, form, |context| equations.functions(context))?;
    let specifications = [
        (
            Key::InputMap,
            Function {
                path: Key::InputMap.name().into(),
                doc: vec![
                    "The input map B(q): column k is how the torque of [`INFO`]`.actuators[k]` enters \
                 the equations."
                        .into(),
                ],
                arrays: &[Array::Q],
                shape: Shape::Matrix(n, na),
                outputs: derivation.input_map.iter().flatten().collect(),
                steps: &[],
            },
        ),
        (
            Key::PointPositions,
            Function {
                path: Key::PointPositions.name().into(),
                doc: vec!["The world position [x, y] of each of [`INFO`]`.points`.".into()],
                arrays: &[Array::Q],
                shape: Shape::Matrix(np, 2),
                outputs: points.positions.iter().collect(),
                steps: &[],
            },
        ),
        (
            Key::PointVelocities,
            Function {
                path: Key::PointVelocities.name().into(),
                doc: vec!["The world velocity [ẋ, ẏ] of each of [`INFO`]`.points`.".into()],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::Matrix(np, 2),
                outputs: points.velocities.iter().collect(),
                steps: &[],
            },
        ),
        (
            Key::SpringTorques,
            Function {
                path: Key::SpringTorques.name().into(),
                doc: vec!["The torque of each of [`INFO`]`.springs`, by its law.".into()],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::Vector(ns),
                outputs: springs.iter().collect(),
                steps: &[],
            },
        ),
        (
            Key::LoopGaps,
            Function {
                path: Key::LoopGaps.name().into(),
                doc: vec![
                    "The gap [x, y] of each of [`INFO`]`.loops`: its second point minus its \
                     first, world axes (zero where the loop closes)."
                        .into(),
                ],
                arrays: &[Array::Q],
                shape: Shape::Matrix(model.loops.len(), 2),
                outputs: loop_gaps,
                steps: &[],
            },
        ),
        (
            Key::ElementForces,
            Function {
                path: Key::ElementForces.name().into(),
                doc: vec![
                    "The force [x, y] of each of [`INFO`]`.forces` on its first body, world axes \
                     (the second body takes the opposite)."
                        .into(),
                ],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::Matrix(model.forces.len(), 2),
                outputs: element_forces,
                steps: &[],
            },
        ),
    ];
    let mut functions = Functions::default();
    for (key, function) in &specifications {
        functions.push(*key, context.function(function)?);
    }
    let mut phases = Vec::new();
    for (phase, derived) in model.phases.iter().zip(&derivation.phases) {
        let contacts: Vec<&str> =
            phase.contacts.iter().map(|id| model.contacts[id.0].name.as_str()).collect();
        phases.push(phase_ir(&mut context, phase, &contacts, derived, na)?);
    }
    // The derivatives come last, so that the coefficients the other functions share with
    // them keep the names of their first use there.
    let derivatives = dynamics_ir(&mut context, form, |_| Ok(equations.derivative_functions(n)))?;
    if !dynamics.append(derivatives) {
        return Err(EmitError::Lowering {
            what: "the derivatives of the inverse dynamics".into(),
            message: "they were lowered in another form than the dynamics".into(),
        });
    }
    let input_map_rows = derivative_rows(
        s,
        &given,
        StateColumns::PositionsAndRates,
        &derivation.input_map.iter().flatten().collect::<Vec<_>>(),
    );
    let key = Key::InputMapDerivatives;
    let input_map_derivatives = context.function(&Function {
        path: key.name().into(),
        doc: vec![
            "The derivatives of [`input_map`]: a row per entry (entry (i, k) at row i·NA + k), \
             columns ∂/∂q, ∂/∂q̇ (zero) and d/dp of each given parameter (in the order of \
             `INFO.given_parameter_names()`)."
                .into(),
        ],
        arrays: &[Array::Q],
        shape: Shape::Matrix(n * na, 2 * n + given.len()),
        outputs: input_map_rows.iter().collect(),
        steps: &[],
    })?;
    functions.push(key, input_map_derivatives);
    for (phase, derived) in phases.iter_mut().zip(&derivation.phases) {
        phase_derivatives(&mut context, phase, derived, &given)?;
    }
    let params =
        params::params_program(model, &s.parameters, &s.sensitivities, &context.coefficients)?;
    let quantities = params::quantities_program(model)?;
    let coefficients = context
        .coefficients
        .entries()
        .iter()
        .map(|entry| Coefficient {
            field: entry.field.clone(),
            value: entry.value.to_text(&s.symbols),
            first_use: entry.first_use.clone(),
        })
        .collect();
    Ok(ModuleIr {
        info: describe(model, &phases, &points.names),
        dynamics,
        functions,
        phases,
        params,
        quantities,
        coefficients,
        counts: context.counts,
    })
}

/// The dynamics functions `functions` of the equations in `form`: as they are, or in
/// absolute angles with wrappers in the model's coordinates.
/// The functions are listed by `functions` with the context they are lowered in (the
/// absolute-angle one has their symbols), which may try forms to choose the cheaper.
fn dynamics_ir<'e>(
    context: &mut Context<'_>,
    form: Form<'_>,
    functions: impl FnOnce(&mut Context<'_>) -> Result<Vec<(Key, Function<'e>)>, EmitError>,
) -> Result<DynamicsIr, EmitError> {
    Ok(match form {
        Form::Coordinates(_) => {
            let mut lowered = Functions::default();
            for (key, function) in &functions(context)? {
                lowered.push(*key, context.function(function)?);
            }
            DynamicsIr::Direct(lowered)
        }
        Form::AbsoluteAngles(absolute) => {
            DynamicsIr::InAbsoluteAngles(absolute_functions(context, absolute, functions)?)
        }
    })
}

/// The arrays of a function of the whole state.
const STATE: &[Array] = &[Array::Q, Array::Qd, Array::Qdd];

/// The free-mechanism equations the dynamics functions are made of, in the model's
/// coordinates or in absolute angles.
pub(crate) struct Dynamics<'e> {
    pub(crate) mass_matrix: &'e [Vec<Expr>],
    pub(crate) velocity_bias: &'e [Expr],
    pub(crate) gravity_bias: &'e [Expr],
    /// h = h_v + h_g from the Lagrange equations.
    pub(crate) bias: Vec<Expr>,
    /// The same h as a Newton–Euler sweep.
    pub(crate) sweep: &'e Sweep,
    pub(crate) kinetic_energy: &'e Expr,
    pub(crate) potential_energy: &'e Expr,
    /// τ = M·q̈ + h and its derivatives, from the Lagrange rows (a derivative of the sweep
    /// would be one of its steps as well).
    pub(crate) derivatives: InverseDynamicsDerivatives,
}

impl<'e> Dynamics<'e> {
    /// From M, h_v and h_g, the sweep, T and V, and the symbols of the given parameters.
    pub(crate) fn new(
        (mass_matrix, velocity_bias, gravity_bias): (&'e [Vec<Expr>], &'e [Expr], &'e [Expr]),
        sweep: &'e Sweep,
        (kinetic_energy, potential_energy): (&'e Expr, &'e Expr),
        given: &[SymbolId],
    ) -> Self {
        let bias = crate::mechanics::lagrange::total_bias(velocity_bias, gravity_bias);
        let derivatives = inverse_dynamics_derivatives(
            &sweep.symbols,
            given,
            (mass_matrix, velocity_bias, gravity_bias),
        );
        Dynamics {
            mass_matrix,
            velocity_bias,
            gravity_bias,
            bias,
            sweep,
            kinetic_energy,
            potential_energy,
            derivatives,
        }
    }

    /// `mass_matrix`, the biases, `mass_matrix_and_bias` and the energies, for n coordinates,
    /// with h in whichever form, Lagrange or Newton–Euler, costs fewer operations (the sweep
    /// is O(n) but has a constant overhead that small models do not repay).
    pub(crate) fn functions(
        &'e self,
        context: &mut Context<'_>,
    ) -> Result<Vec<(Key, Function<'e>)>, EmitError> {
        let n = context.n;
        let sweep = context.trial(&self.bias_function(n, true), None)?.flops();
        let lagrange = context.trial(&self.bias_function(n, false), None)?.flops();
        let use_sweep = sweep < lagrange;
        let (outputs, steps): (&'e [Expr], &'e [(SymbolId, Expr)]) =
            if use_sweep { (&self.sweep.bias, &self.sweep.steps) } else { (&self.bias, &[]) };
        let mass_matrix: Vec<&'e Expr> = self.mass_matrix.iter().flatten().collect();
        Ok(vec![
            (
                Key::MassMatrix,
                Function {
                    path: Key::MassMatrix.name().into(),
                    doc: vec!["The mass matrix M(q), both triangles.".into()],
                    arrays: &[Array::Q],
                    shape: Shape::Matrix(n, n),
                    outputs: mass_matrix.clone(),
                    steps: &[],
                },
            ),
            (
                Key::VelocityBias,
                Function {
                    path: Key::VelocityBias.name().into(),
                    doc: vec![
                        "The velocity bias h_v(q, q̇): Coriolis and centrifugal terms.".into(),
                    ],
                    arrays: &[Array::Q, Array::Qd],
                    shape: Shape::Vector(n),
                    outputs: self.velocity_bias.iter().collect(),
                    steps: &[],
                },
            ),
            (
                Key::GravityBias,
                Function {
                    path: Key::GravityBias.name().into(),
                    doc: vec!["The gravity bias h_g(q) = ∂V/∂q.".into()],
                    arrays: &[Array::Q],
                    shape: Shape::Vector(n),
                    outputs: self.gravity_bias.iter().collect(),
                    steps: &[],
                },
            ),
            (Key::Bias, self.bias_function(n, use_sweep)),
            (
                Key::MassMatrixAndBias,
                Function {
                    path: Key::MassMatrixAndBias.name().into(),
                    doc: vec![
                        "(M(q), h(q, q̇)) in one call, sharing the sines, cosines and products: \
                     what a controller or a forward-dynamics step needs."
                            .into(),
                    ],
                    arrays: &[Array::Q, Array::Qd],
                    shape: Shape::System { rows: n, columns: n },
                    outputs: mass_matrix.into_iter().chain(outputs).collect(),
                    steps,
                },
            ),
            (
                Key::KineticEnergy,
                Function {
                    path: Key::KineticEnergy.name().into(),
                    doc: vec!["The kinetic energy T(q, q̇).".into()],
                    arrays: &[Array::Q, Array::Qd],
                    shape: Shape::Scalar,
                    outputs: vec![self.kinetic_energy],
                    steps: &[],
                },
            ),
            (
                Key::PotentialEnergy,
                Function {
                    path: Key::PotentialEnergy.name().into(),
                    doc: vec!["The potential energy V(q) of gravity.".into()],
                    arrays: &[Array::Q],
                    shape: Shape::Scalar,
                    outputs: vec![self.potential_energy],
                    steps: &[],
                },
            ),
        ])
    }

    /// τ = M·q̈ + h, ∂τ/∂q with ∂τ/∂q̇, and dτ/dp, for n coordinates.
    pub(crate) fn derivative_functions(&'e self, n: usize) -> Vec<(Key, Function<'e>)> {
        vec![
            (
                Key::InverseDynamics,
                Function {
                    path: Key::InverseDynamics.name().into(),
                    doc: vec![
                        "τ(q, q̇, q̈) = M(q)·q̈ + h(q, q̇): the generalized forces the motion \
                         needs (B·u + Q_springs + Jᵀλ in a phase)."
                            .into(),
                    ],
                    arrays: STATE,
                    shape: Shape::Vector(n),
                    outputs: self.derivatives.torques.iter().collect(),
                    steps: &[],
                },
            ),
            (
                Key::InverseDynamicsStateDerivatives,
                Function {
                    path: Key::InverseDynamicsStateDerivatives.name().into(),
                    doc: vec![
                        "∂τ/∂q (rows 0..n) and ∂τ/∂q̇ (rows n..2n): row i, column j is \
                         ∂τ_i/∂q_j, exactly; ∂τ/∂q̈ is the mass matrix."
                            .into(),
                    ],
                    arrays: STATE,
                    shape: Shape::Jacobians { blocks: 2, n },
                    outputs: self.derivatives.state.iter().collect(),
                    steps: &[],
                },
            ),
            (
                Key::InverseDynamicsParameterDerivatives,
                Function {
                    path: Key::InverseDynamicsParameterDerivatives.name().into(),
                    doc: vec![
                        "dτ/dp: row i, column k is dτ_i/dp_k for the k-th given parameter \
                         (in the order of `INFO.given_parameter_names()`), a derived \
                         parameter acting through its definition."
                            .into(),
                    ],
                    arrays: STATE,
                    shape: Shape::Forces { n, columns: self.derivatives.given },
                    outputs: self.derivatives.parameters.iter().collect(),
                    steps: &[],
                },
            ),
        ]
    }

    /// `bias`, as a sweep or as the Lagrange h.
    fn bias_function(&'e self, n: usize, sweep: bool) -> Function<'e> {
        let mut doc = vec![
            "h(q, q̇) = h_v + h_g: the free equations are M(q)·q̈ + h(q, q̇) = B·u + Q_springs."
                .to_string(),
        ];
        if sweep {
            doc.push(String::new());
            doc.push(
                "Computed by a Newton–Euler sweep over the bodies, O(n): `a_…` are the \
                 accelerations of the body origins with q̈ = 0, `f_…` the forces m·(a − g) of \
                 the masses, `joint_…` the forces the joints carry."
                    .into(),
            );
        }
        Function {
            path: Key::Bias.name().into(),
            doc,
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Vector(n),
            outputs: if sweep {
                self.sweep.bias.iter().collect()
            } else {
                self.bias.iter().collect()
            },
            steps: if sweep { &self.sweep.steps } else { &[] },
        }
    }
}
