//! The module behind the interface: its description as a `static` (`INFO`) and the
//! implementation of `exo_interface::compiled::Equations`, which maps every function the
//! instruction list has to the generated function of that name.

use exo_interface::{ModelInfo, ParameterSource, Rule, Text};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

use exo_model_spec::Model;

use super::arith::is_near_constant;
use super::layout::{Lines, Piece, placeholder};
use super::names::{identifier, local};
use super::params;
use crate::ir::{ModuleIr, Shape};

/// `INFO`, `Model`, `Equations` and the implementation of `exo_interface::compiled::Equations`.
pub(crate) fn items(model: &Model, ir: &ModuleIr) -> TokenStream {
    let info = &ir.info;
    let n = Literal::usize_unsuffixed(info.coordinates.len());
    let given = Literal::usize_unsuffixed(ir.params.given.len());
    let parameters = Literal::usize_unsuffixed(info.parameters.len());
    let description = info_block(info);
    let precompute = params::precompute(model, &ir.params, &ir.coefficients);
    let is_finite = params::is_finite(model, &ir.coefficients);
    let evaluate = evaluate(ir, &n);
    let evaluate_lanes = evaluate_lanes(ir);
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

            #evaluate_lanes
        }
    }
}

/// `fn evaluate_lanes`: one arm per function with a `*_lanes` version, which reads the
/// states into lanes and writes each lane's result back as its state's output.
///
/// The arms are inlined into two functions compiled on x86-64 for AVX2 and for AVX-512, run
/// with the [`Wide`](exo_interface::lanes::Wide) that says the processor has what they need
/// (the batch detects it once, `Compiled::evaluate_states`);
/// the `*_lanes` functions are inlined into them, so that each operation on a
/// [`Lanes`](exo_interface::lanes::Lanes), an AVX intrinsic, is one instruction on a 256-bit
/// register. AVX-512 runs the same instructions with 32 registers instead of 16, so that the
/// larger functions spill less (paper B's batch 0.39–0.42 of the one-state call against
/// 0.47–0.55 with AVX2, the 12-link absolute chain's 0.47–0.50 against 0.59–0.61, in a crate
/// of their own). (Lanes as arrays of four in baseline x86-64's 128-bit registers gained nothing:
/// the one-state functions already fill those by pairing their own operations, and paper A's
/// lanes code executed 321 instructions a state, as its one-state function did, callgrind.)
/// On an x86-64 processor without AVX2 the batch goes state by state.
fn evaluate_lanes(ir: &ModuleIr) -> TokenStream {
    let free: Vec<TokenStream> = super::module::lanes_functions(ir)
        .map(|(function, _)| {
            let variant = local(&format!("{function:?}"));
            let name = local(&format!("{}_lanes", function.name()));
            let arguments = lanes_arguments(function.reads());
            quote!(F::#variant => scatter(&#name(wide, p, #arguments), count, out),)
        })
        .collect();
    let mut phase_arms = Vec::new();
    for (index, phase) in ir.phases.iter().enumerate() {
        let index = Literal::usize_unsuffixed(index);
        let module = identifier(&phase.name);
        for (function, _) in super::module::lanes_phase_functions(phase) {
            let variant = local(&format!("{function:?}"));
            let name = local(&format!("{}_lanes", function.name()));
            let arguments = lanes_arguments(phase_reads(function));
            phase_arms.push(quote! {
                (#index, P::#variant) => {
                    scatter(&#module::#name(wide, p, #arguments), count, out)
                }
            });
        }
    }
    if free.is_empty() && phase_arms.is_empty() {
        return quote!();
    }
    let (phase_import, phase_arm) = phase_match(&phase_arms, quote!());
    let reads = |read: fn(exo_interface::Reads) -> bool, name: &str| {
        let used = super::module::lanes_functions(ir).any(|(key, _)| read(key.reads()))
            || ir.phases.iter().any(|phase| {
                super::module::lanes_phase_functions(phase).any(|(key, _)| read(phase_reads(key)))
            });
        local(&if used { name.to_string() } else { format!("_{name}") })
    };
    let (qd, qdd) = (reads(|r| r.qd, "qd"), reads(|r| r.qdd, "qdd"));
    let parameters = quote! {
        wide: ::exo_interface::lanes::Wide,
        function: ::exo_interface::Function,
        p: &Params,
        states: [&[f64]; 3],
        count: usize,
        out: &mut [f64],
    };
    // The arms compiled for the target features `features` on x86-64.
    let compiled = |name: &str, features: &str, doc: &[&str]| {
        let name = local(name);
        quote! {
            #(#[doc = #doc])*
            #[cfg_attr(target_arch = "x86_64", target_feature(enable = #features))]
            fn #name(#parameters) -> bool {
                arms(wide, function, p, states, count, out)
            }
        }
    };
    let sixteen_registers =
        compiled("sixteen_registers", "avx2", &[" The arms compiled for AVX2 on x86-64."]);
    let thirty_two_registers = compiled(
        "thirty_two_registers",
        "avx2,avx512f,avx512vl",
        &[
            " The arms compiled for AVX-512 (F and VL) on x86-64: the same instructions on",
            " the same four lanes, with 32 registers to hold them.",
        ],
    );
    quote! {
        // `unsafe` is needed on x86-64 alone.
        #[allow(unused_unsafe)]
        fn evaluate_lanes(
            wide: ::exo_interface::lanes::Wide,
            function: ::exo_interface::Function,
            p: &Params,
            states: [&[f64]; 3],
            count: usize,
            out: &mut [f64],
        ) -> bool {
            /// The arms, inlined into the two functions below.
            #[inline(always)]
            fn arms(#parameters) -> bool {
                let [q, #qd, #qdd] = states;
                use ::exo_interface::Function as F;
                use ::exo_interface::lanes::{gather, scatter};
                #phase_import
                match function {
                    #(#free)*
                    #phase_arm
                    _ => return false,
                }
                true
            }
            #sixteen_registers
            #thirty_two_registers
            // SAFETY: on x86-64 the two functions need what `Wide::detect`, which made `wide`,
            // found (AVX2, and for the second AVX-512); elsewhere they are ordinary functions.
            unsafe {
                if wide.has_thirty_two_registers() {
                    thirty_two_registers(wide, function, p, states, count, out)
                } else {
                    sixteen_registers(wide, function, p, states, count, out)
                }
            }
        }
    }
}

/// The import and the match arm that send a phase function to its arm of `arms` (by the
/// phase's index and the function); `none` for the arm where no phase function has one.
fn phase_match(arms: &[TokenStream], none: TokenStream) -> (TokenStream, TokenStream) {
    if arms.is_empty() {
        return (quote!(), none);
    }
    let import = quote!(
        use ::exo_interface::PhaseFunction as P;
    );
    let arm = quote! {
        F::Phase(phase, function) => match (phase.index(), function) {
            #(#arms)*
            _ => return false,
        },
    };
    (import, arm)
}

/// What a phase function reads (the same for every phase).
fn phase_reads(function: exo_interface::PhaseFunction) -> exo_interface::Reads {
    exo_interface::Function::Phase(exo_interface::PhaseId::new(0), function).reads()
}

/// The lanes a `*_lanes` function takes after `p`, gathered from the states.
fn lanes_arguments(reads: exo_interface::Reads) -> TokenStream {
    match (reads.qd, reads.qdd) {
        (false, _) => quote!(&gather(wide, q)),
        (true, false) => quote!(&gather(wide, q), &gather(wide, qd)),
        (true, true) => quote!(&gather(wide, q), &gather(wide, qd), &gather(wide, qdd)),
    }
}

/// `fn evaluate`: one arm per function of the instruction list; `false` for any other.
fn evaluate(ir: &ModuleIr, n: &Literal) -> TokenStream {
    let free = ir.free_functions().map(|(function, ir)| {
        let variant = local(&format!("{function:?}"));
        let call = written(quote!(), function.name(), arguments(function.reads()), ir.shape);
        quote!(F::#variant => #call,)
    });
    let mut arms = Vec::new();
    for (index, phase) in ir.phases.iter().enumerate() {
        let index = Literal::usize_unsuffixed(index);
        let module = identifier(&phase.name);
        for (function, ir) in phase.functions.iter() {
            let variant = local(&format!("{function:?}"));
            let arguments = arguments(phase_reads(function));
            let call = written(quote!(#module::), function.name(), arguments, ir.shape);
            arms.push(quote!((#index, P::#variant) => #call,));
        }
    }
    let (phase_import, phase_arm) = phase_match(&arms, quote!(F::Phase(..) => return false,));
    let reads_qdd = ir.free_functions().any(|(function, _)| function.reads().qdd)
        || ir
            .phases
            .iter()
            .any(|phase| phase.functions.iter().any(|(function, _)| phase_reads(function).qdd));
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

/// The call of the generated function `name` (in `module`) that writes its output for
/// `call`: through its `*_into` version straight into the caller's buffers
/// (`Call::write_with`), or a scalar's value.
fn written(module: TokenStream, name: &str, arguments: TokenStream, shape: Shape) -> TokenStream {
    let size = Literal::usize_unsuffixed;
    let into = local(&format!("{name}_into"));
    let (rows, columns) = shape.rows_and_columns();
    let (rows, columns) = (size(rows), size(columns));
    match shape {
        Shape::Scalar => {
            let name = local(name);
            quote!(call.write_values(&#module #name(p, #arguments)))
        }
        Shape::Vector(n) => {
            let n = size(n);
            quote! {
                call.write_with(|[out]: &mut [[f64; #n]; 1], _: &mut [f64; 0]| {
                    #module #into(p, #arguments, out)
                })
            }
        }
        Shape::System { .. } => quote! {
            call.write_with(|matrix: &mut [[f64; #columns]; #rows], vector: &mut [f64; #rows]| {
                #module #into(p, #arguments, matrix, vector)
            })
        },
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => quote! {
            call.write_with(|out: &mut [[f64; #columns]; #rows], _: &mut [f64; 0]| {
                #module #into(p, #arguments, out)
            })
        },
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

/// The description as a constant Rust block (`Cow::Borrowed` throughout), printed as text.
fn info_block(info: &ModelInfo) -> TokenStream {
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
    let coordinates = slice(coordinates.iter().map(|c| {
        record(
            "m::CoordinateInfo",
            vec![
                ("name", text(&c.name)),
                ("angle", Piece::Text(c.angle.to_string())),
                ("reference", number(c.reference)),
            ],
        )
    }));
    let parameters = slice(parameters.iter().map(|p| {
        let source = match p.source {
            ParameterSource::Given { place, file_value } => record(
                "m::ParameterSource::Given",
                vec![("place", Piece::Text(place.to_string())), ("file_value", number(file_value))],
            ),
            ParameterSource::Derived => Piece::Text("m::ParameterSource::Derived".into()),
        };
        record(
            "m::ParameterInfo",
            vec![
                ("name", text(&p.name)),
                ("unit", optional(p.unit.as_ref().map(|unit| text(unit)))),
                ("source", source),
                ("positive", Piece::Text(p.positive.to_string())),
            ],
        )
    }));
    let quantities = slice(quantities.iter().map(|q| {
        let rule = match q.rule {
            Rule::Positive => "m::Rule::Positive",
            Rule::NonNegative => "m::Rule::NonNegative",
        };
        record("m::QuantityInfo", vec![("what", text(&q.what)), ("rule", Piece::Text(rule.into()))])
    }));
    let contacts = slice(contacts.iter().map(|c| {
        let kind = match c.kind {
            exo_interface::ContactKind::Point => "m::ContactKind::Point",
            exo_interface::ContactKind::Flat => "m::ContactKind::Flat",
        };
        record(
            "m::ContactInfo",
            vec![
                ("name", text(&c.name)),
                ("kind", Piece::Text(kind.into())),
                ("body", text(&c.body)),
                ("point", optional(c.point.as_ref().map(|point| text(point)))),
                ("position", array(c.position.iter().map(|t| text(t)).collect())),
                ("tangential", text(&c.tangential)),
                ("normal", text(&c.normal)),
                ("moment", optional(c.moment.as_ref().map(|moment| text(moment)))),
                ("friction", place(c.friction)),
                ("half_length", place(c.half_length)),
            ],
        )
    }));
    let forces = slice(forces.iter().map(|f| {
        record(
            "m::ForceInfo",
            vec![
                ("name", text(&f.name)),
                ("bodies", array(f.bodies.iter().map(|t| text(t)).collect())),
                ("max_force", place(f.max_force)),
            ],
        )
    }));
    let loops = slice(loops.iter().map(|l| {
        let at = l.at.iter().map(|p| array(p.iter().map(|t| text(t)).collect())).collect();
        record(
            "m::LoopInfo",
            vec![
                ("name", text(&l.name)),
                ("bodies", array(l.bodies.iter().map(|t| text(t)).collect())),
                ("at", array(at)),
                ("reactions", array(l.reactions.iter().map(|t| text(t)).collect())),
            ],
        )
    }));
    let phases = slice(phases.iter().map(|phase| {
        let phase_loops = slice(phase.loops.iter().map(|r| {
            record(
                "m::LoopReactions",
                vec![
                    ("x", handle("ReactionId", r.x.index())),
                    ("y", handle("ReactionId", r.y.index())),
                ],
            )
        }));
        let contacts = slice(phase.contacts.iter().map(|c| {
            let r = &c.reactions;
            let reactions = record(
                "m::ContactReactions",
                vec![
                    ("tangential", handle("ReactionId", r.tangential.index())),
                    ("normal", handle("ReactionId", r.normal.index())),
                    ("moment", optional(r.moment.map(|m| handle("ReactionId", m.index())))),
                ],
            );
            record(
                "m::PhaseContact",
                vec![("contact", handle("ContactId", c.contact.index())), ("reactions", reactions)],
            )
        }));
        let closed_form = optional(phase.closed_form.as_ref().map(|closed| {
            let free = slice(closed.free.iter().map(|c| handle("CoordinateId", c.index())));
            record("m::ClosedFormInfo", vec![("free", free)])
        }));
        record(
            "m::PhaseInfo",
            vec![
                ("name", text(&phase.name)),
                ("contacts", contacts),
                ("loops", phase_loops),
                ("constraints", texts(&phase.constraints)),
                ("reactions", texts(&phase.reactions)),
                ("columns", texts(&phase.columns)),
                ("springs", texts(&phase.springs)),
                ("closed_form", closed_form),
            ],
        )
    }));
    let drives = slice(drives.iter().map(|d| {
        record(
            "m::DriveInfo",
            vec![
                ("actuator", handle("ActuatorId", d.actuator.index())),
                ("gear_ratio", Piece::Text(d.gear_ratio.to_string())),
                ("rotor_inertia", place(d.rotor_inertia)),
                ("max_torque", place(d.max_torque)),
                ("max_speed", place(d.max_speed)),
            ],
        )
    }));
    let description = record(
        "m::ModelInfo",
        vec![
            ("name", text(name)),
            ("structure", text(structure)),
            ("source_sha256", text(source_sha256)),
            ("coordinates", coordinates),
            ("actuators", texts(actuators)),
            ("springs", texts(springs)),
            ("parameters", parameters),
            ("points", texts(points)),
            ("quantities", quantities),
            ("contacts", contacts),
            ("forces", forces),
            ("loops", loops),
            ("phases", phases),
            ("drives", drives),
        ],
    );
    let mut lines = Lines::new();
    lines.line(0, &["use ::exo_interface as m;"]);
    lines.line(0, &["use ::std::borrow::Cow::Borrowed as B;"]);
    lines.put(0, "", &description, "");
    placeholder(lines)
}

/// `B("…")`: a borrowed string (`{:?}` of a `str` is a Rust string literal).
fn text(value: &str) -> Piece {
    Piece::Text(format!("B({value:?})"))
}

fn texts(values: &[Text]) -> Piece {
    slice(values.iter().map(|value| text(value)))
}

/// A number as its shortest literal that reads back the same.
fn number(value: f64) -> Piece {
    Piece::Text(format!("{value:?}"))
}

fn place(value: Option<usize>) -> Piece {
    optional(value.map(|value| Piece::Text(value.to_string())))
}

fn handle(kind: &str, index: usize) -> Piece {
    Piece::Text(format!("m::{kind}::new({index})"))
}

fn optional(value: Option<Piece>) -> Piece {
    match value {
        Some(value) => {
            Piece::List { open: "Some(".into(), items: vec![value], close: ")", padded: false }
        }
        None => Piece::Text("None".into()),
    }
}

/// `[a, b, …]`.
fn array(items: Vec<Piece>) -> Piece {
    Piece::List { open: "[".into(), items, close: "]", padded: false }
}

/// `B(&[a, b, …])`, a borrowed static slice.
fn slice(items: impl Iterator<Item = Piece>) -> Piece {
    Piece::List { open: "B(&[".into(), items: items.collect(), close: "])", padded: false }
}

/// `Type { field: value, … }`.
fn record(type_name: &str, fields: Vec<(&str, Piece)>) -> Piece {
    let items = fields
        .into_iter()
        .map(|(field, value)| Piece::Field { name: format!("{field}: "), value: Box::new(value) })
        .collect();
    Piece::List { open: format!("{type_name} {{"), items, close: "}", padded: true }
}
