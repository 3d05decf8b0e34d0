//! The module behind the interface: its description as a `static` (`INFO`) and the
//! implementation of `exo_interface::compiled::Equations`, which maps every function the
//! instruction list has to the generated function of that name.

use exo_interface::{ModelInfo, ParameterSource, Rule, Text};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

use exo_model_spec::Model;

use super::arith::is_near_constant;
use super::names::{identifier, local};
use super::params;
use crate::ir::ModuleIr;

/// `INFO`, `Model`, `Equations` and the implementation of `exo_interface::compiled::Equations`.
pub(crate) fn items(model: &Model, ir: &ModuleIr) -> TokenStream {
    let info = &ir.info;
    let n = Literal::usize_unsuffixed(info.coordinates.len());
    let given = Literal::usize_unsuffixed(ir.params.given.len());
    let parameters = Literal::usize_unsuffixed(info.parameters.len());
    let description = info_tokens(info);
    let precompute = params::precompute(model, &ir.params, &ir.coefficients);
    let is_finite = params::is_finite(model, &ir.coefficients);
    let evaluate = evaluate(ir, &n);
    // The file's numbers (a reference pose of π/2, a parameter of 3.14) are written as they
    // are, not as the constants clippy would have them be.
    let file_values = info.parameters.iter().filter_map(|p| match p.source {
        ParameterSource::Given { file_value, .. } => Some(file_value),
        ParameterSource::Derived => None,
    });
    let near_constant =
        info.coordinates.iter().map(|c| c.reference).chain(file_values).any(is_near_constant);
    let approx = near_constant.then(|| quote!(#[allow(clippy::approx_constant)]));
    quote! {
        /// What this model is made of, in the order of every array its functions read and
        /// write: coordinates, actuators, springs, parameters (with the model file's values),
        /// points, contacts and phases.
        #approx
        pub static INFO: ::exo_interface::ModelInfo = #description;

        /// The parameters the functions take: `Params::default()` has the model file's
        /// values; `get` and `set` take a parameter's name or handle.
        pub type Params = ::exo_interface::compiled::Params<Equations>;

        /// This model behind the interface's [`Model`](::exo_interface::Model) trait;
        /// `Model::default()` has the model file's parameter values.
        pub type Model = ::exo_interface::compiled::Compiled<Equations>;

        /// The functions of this module, for [`Model`].
        pub struct Equations;

        impl ::exo_interface::compiled::Equations for Equations {
            type Given = [f64; #given];
            type Values = [f64; #parameters];
            type Precomputed = Precomputed;
            type State = [f64; #n];

            const ZERO: [f64; #n] = [0.0; #n];

            fn info() -> &'static ::exo_interface::ModelInfo {
                &INFO
            }

            fn given() -> [f64; #given] {
                ::exo_interface::compiled::file_values(&INFO)
            }

            #precompute

            #is_finite

            fn quantities(p: &Params) -> impl ::exo_interface::compiled::Values {
                physical_quantities(p)
            }

            #evaluate
        }
    }
}

/// `fn evaluate`: one arm per function of the instruction list; `false` for any other.
fn evaluate(ir: &ModuleIr, n: &Literal) -> TokenStream {
    let free = ir.free_functions().map(|(function, _)| {
        let variant = local(&format!("{function:?}"));
        let name = local(function.name());
        let arguments = arguments(function.reads());
        quote!(F::#variant => call.write_values(&#name(p, #arguments)),)
    });
    let mut arms = Vec::new();
    for (index, phase) in ir.phases.iter().enumerate() {
        let index = Literal::usize_unsuffixed(index);
        let module = identifier(&phase.name);
        for (function, _) in phase.functions.iter() {
            let variant = local(&format!("{function:?}"));
            let name = local(function.name());
            let arguments = arguments(
                exo_interface::Function::Phase(exo_interface::PhaseId::new(0), function).reads(),
            );
            arms.push(quote! {
                (#index, P::#variant) => call.write_values(&#module::#name(p, #arguments)),
            });
        }
    }
    let (phase_import, phase_arm) = if arms.is_empty() {
        (quote!(), quote!(F::Phase(..) => return false,))
    } else {
        (
            quote!(
                use ::exo_interface::PhaseFunction as P;
            ),
            quote! {
                F::Phase(phase, function) => match (phase.index(), function) {
                    #(#arms)*
                    _ => return false,
                },
            },
        )
    };
    let reads_qdd = ir.free_functions().any(|(function, _)| function.reads().qdd)
        || ir.phases.iter().any(|phase| {
            phase.functions.iter().any(|(function, _)| {
                exo_interface::Function::Phase(exo_interface::PhaseId::new(0), function).reads().qdd
            })
        });
    let qdd = if reads_qdd { quote!(qdd) } else { quote!(_qdd) };
    // A free function the instruction list lacks has no code (the match would not be
    // exhaustive without this arm, and with every one present the arm would be unreachable).
    let complete = exo_interface::FREE_FUNCTIONS.iter().all(|f| ir.free_function(*f).is_some());
    let other_free = (!complete).then(|| quote!(_ => return false,));
    quote! {
        fn evaluate(
            function: ::exo_interface::Function,
            p: &Params,
            [q, qd, #qdd]: [&[f64; #n]; 3],
            call: ::exo_interface::Call<'_>,
        ) -> bool {
            use ::exo_interface::Function as F;
            #phase_import
            match function {
                #(#free)*
                #phase_arm
                #other_free
            }
            true
        }
    }
}

/// The arrays a function takes after `p`.
fn arguments(reads: exo_interface::Reads) -> TokenStream {
    match (reads.qd, reads.qdd) {
        (false, _) => quote!(q),
        (true, false) => quote!(q, qd),
        (true, true) => quote!(q, qd, qdd),
    }
}

/// The description as a constant Rust expression (`Cow::Borrowed` throughout).
fn info_tokens(info: &ModelInfo) -> TokenStream {
    let text = |value: &str| quote!(B(#value));
    let texts = |values: &[Text]| list(values.iter().map(|v| text(v)).collect());
    let optional = |value: &Option<Text>| match value {
        Some(value) => {
            let value = text(value);
            quote!(Some(#value))
        }
        None => quote!(None),
    };
    let place = |value: Option<usize>| match value {
        Some(value) => {
            let value = Literal::usize_unsuffixed(value);
            quote!(Some(#value))
        }
        None => quote!(None),
    };
    let handle = |kind: &str, index: usize| {
        let (kind, index) = (local(kind), Literal::usize_unsuffixed(index));
        quote!(m::#kind::new(#index))
    };
    let ModelInfo {
        name,
        structure,
        source_sha256,
        coordinates,
        actuators,
        springs,
        parameters,
        points,
        quantities,
        contacts,
        forces,
        loops,
        phases,
        drives,
    } = info;
    let coordinates = list(
        coordinates
            .iter()
            .map(|c| {
                let (name, angle) = (text(&c.name), c.angle);
                let reference = Literal::f64_unsuffixed(c.reference);
                quote!(m::CoordinateInfo { name: #name, angle: #angle, reference: #reference })
            })
            .collect(),
    );
    let parameters = list(
        parameters
            .iter()
            .map(|p| {
                let (name, unit, positive) = (text(&p.name), optional(&p.unit), p.positive);
                let source = match p.source {
                    ParameterSource::Given { place, file_value } => {
                        let place = Literal::usize_unsuffixed(place);
                        let value = Literal::f64_unsuffixed(file_value);
                        quote!(m::ParameterSource::Given { place: #place, file_value: #value })
                    }
                    ParameterSource::Derived => quote!(m::ParameterSource::Derived),
                };
                quote!(m::ParameterInfo { name: #name, unit: #unit, source: #source, positive: #positive })
            })
            .collect(),
    );
    let quantities = list(
        quantities
            .iter()
            .map(|q| {
                let what = text(&q.what);
                let rule = match q.rule {
                    Rule::Positive => quote!(m::Rule::Positive),
                    Rule::NonNegative => quote!(m::Rule::NonNegative),
                };
                quote!(m::QuantityInfo { what: #what, rule: #rule })
            })
            .collect(),
    );
    let contacts = list(
        contacts
            .iter()
            .map(|c| {
                let kind = match c.kind {
                    exo_interface::ContactKind::Point => quote!(m::ContactKind::Point),
                    exo_interface::ContactKind::Flat => quote!(m::ContactKind::Flat),
                };
                let (name, body, point) = (text(&c.name), text(&c.body), optional(&c.point));
                let (x, y) = (text(&c.position[0]), text(&c.position[1]));
                let (tangential, normal, moment) =
                    (text(&c.tangential), text(&c.normal), optional(&c.moment));
                let (friction, half_length) = (place(c.friction), place(c.half_length));
                quote! {
                    m::ContactInfo {
                        name: #name,
                        kind: #kind,
                        body: #body,
                        point: #point,
                        position: [#x, #y],
                        tangential: #tangential,
                        normal: #normal,
                        moment: #moment,
                        friction: #friction,
                        half_length: #half_length,
                    }
                }
            })
            .collect(),
    );
    let forces = list(
        forces
            .iter()
            .map(|f| {
                let name = text(&f.name);
                let [first, second] = f.bodies.each_ref().map(|t| text(t));
                let max_force = place(f.max_force);
                quote!(m::ForceInfo { name: #name, bodies: [#first, #second], max_force: #max_force })
            })
            .collect(),
    );
    let loops = list(
        loops
            .iter()
            .map(|l| {
                let name = text(&l.name);
                let [first, second] = l.bodies.each_ref().map(|t| text(t));
                let [[x1, y1], [x2, y2]] = l.at.each_ref().map(|p| p.each_ref().map(|t| text(t)));
                let [rx, ry] = l.reactions.each_ref().map(|t| text(t));
                quote! {
                    m::LoopInfo {
                        name: #name,
                        bodies: [#first, #second],
                        at: [[#x1, #y1], [#x2, #y2]],
                        reactions: [#rx, #ry],
                    }
                }
            })
            .collect(),
    );
    let phases = list(
        phases
            .iter()
            .map(|phase| {
                let name = text(&phase.name);
                let phase_loops = list(
                    phase
                        .loops
                        .iter()
                        .map(|r| {
                            let (x, y) = (
                                handle("ReactionId", r.x.index()),
                                handle("ReactionId", r.y.index()),
                            );
                            quote!(m::LoopReactions { x: #x, y: #y })
                        })
                        .collect(),
                );
                let contacts = list(
                    phase
                        .contacts
                        .iter()
                        .map(|c| {
                            let contact = handle("ContactId", c.contact.index());
                            let r = &c.reactions;
                            let tangential = handle("ReactionId", r.tangential.index());
                            let normal = handle("ReactionId", r.normal.index());
                            let moment = match r.moment {
                                Some(moment) => {
                                    let moment = handle("ReactionId", moment.index());
                                    quote!(Some(#moment))
                                }
                                None => quote!(None),
                            };
                            quote! {
                                m::PhaseContact {
                                    contact: #contact,
                                    reactions: m::ContactReactions {
                                        tangential: #tangential,
                                        normal: #normal,
                                        moment: #moment,
                                    },
                                }
                            }
                        })
                        .collect(),
                );
                let (constraints, reactions) = (texts(&phase.constraints), texts(&phase.reactions));
                let (columns, springs) = (texts(&phase.columns), texts(&phase.springs));
                let closed_form = match &phase.closed_form {
                    Some(closed) => {
                        let free = list(
                            closed.free.iter().map(|c| handle("CoordinateId", c.index())).collect(),
                        );
                        quote!(Some(m::ClosedFormInfo { free: #free }))
                    }
                    None => quote!(None),
                };
                quote! {
                    m::PhaseInfo {
                        name: #name,
                        contacts: #contacts,
                        loops: #phase_loops,
                        constraints: #constraints,
                        reactions: #reactions,
                        columns: #columns,
                        springs: #springs,
                        closed_form: #closed_form,
                    }
                }
            })
            .collect(),
    );
    let drives = list(
        drives
            .iter()
            .map(|d| {
                let actuator = handle("ActuatorId", d.actuator.index());
                let gear_ratio = Literal::usize_unsuffixed(d.gear_ratio);
                let (rotor_inertia, max_torque, max_speed) =
                    (place(d.rotor_inertia), place(d.max_torque), place(d.max_speed));
                quote! {
                    m::DriveInfo {
                        actuator: #actuator,
                        gear_ratio: #gear_ratio,
                        rotor_inertia: #rotor_inertia,
                        max_torque: #max_torque,
                        max_speed: #max_speed,
                    }
                }
            })
            .collect(),
    );
    let (name, structure, source_sha256) = (text(name), text(structure), text(source_sha256));
    let (actuators, springs, points) = (texts(actuators), texts(springs), texts(points));
    quote! {
        {
            use ::exo_interface as m;
            use ::std::borrow::Cow::Borrowed as B;
            m::ModelInfo {
                name: #name,
                structure: #structure,
                source_sha256: #source_sha256,
                coordinates: #coordinates,
                actuators: #actuators,
                springs: #springs,
                parameters: #parameters,
                points: #points,
                quantities: #quantities,
                contacts: #contacts,
                forces: #forces,
                loops: #loops,
                phases: #phases,
                drives: #drives,
            }
        }
    }
}

/// `B(&[a, b, …])`, a borrowed static slice.
fn list(items: Vec<TokenStream>) -> TokenStream {
    quote!(B(&[#(#items),*]))
}
