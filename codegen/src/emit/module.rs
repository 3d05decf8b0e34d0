//! A whole generated module printed from its instruction list: constants, parameter types,
//! the quantities, the free-mechanism functions, one submodule per phase, the
//! operation-count table and the module behind the interface, in that order.

use exo_model_spec::Model;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::constants::{counts_table, model_constants};
use super::function::{item, lanes_item};
use super::names::identifier;
use super::program::Naming;
use super::{absolute, interface, params, phase};
use crate::ir::{Array, Body, DynamicsIr, FunctionIr, ModuleIr, PhaseIr, Shape};

/// The functions a module also has for [`exo_interface::lanes::LANES`] states at once
/// (`<name>_lanes`): what batches of independent states evaluate (sweeps, tables, the Python
/// package's arrays).
const LANES_FUNCTIONS: [exo_interface::Function; 1] = [exo_interface::Function::MassMatrixAndBias];

/// The functions a phase module also has for [`exo_interface::lanes::LANES`] states at once:
/// the closed form, which inverse dynamics along a motion and at many states evaluates
/// (`exo_runtime::inverse_dynamics`). The mixed system has none: its lanes version doubled
/// the time to rebuild after an edit of the orthosis (9–12 s against 5–6 s, where the
/// edit–rebuild loop's target is 8 s).
const LANES_PHASE_FUNCTIONS: [exo_interface::PhaseFunction; 2] =
    [exo_interface::PhaseFunction::Reactions, exo_interface::PhaseFunction::Torques];

/// The functions of `ir` that get a `<name>_lanes` version: those of [`LANES_FUNCTIONS`]
/// printed from a program of their own (not computed as a whole in another module).
pub(crate) fn lanes_functions(
    ir: &ModuleIr,
) -> impl Iterator<Item = (exo_interface::Function, &FunctionIr)> {
    ir.dynamics.functions().iter().filter(|(key, function)| {
        LANES_FUNCTIONS.contains(key) && matches!(function.body, Body::Program(_))
    })
}

/// The functions of `phase` that get a `<name>_lanes` version: those of
/// [`LANES_PHASE_FUNCTIONS`] printed from a program.
pub(crate) fn lanes_phase_functions(
    phase: &PhaseIr,
) -> impl Iterator<Item = (exo_interface::PhaseFunction, &FunctionIr)> {
    phase.functions.iter().filter(|(key, function)| {
        LANES_PHASE_FUNCTIONS.contains(key) && matches!(function.body, Body::Program(_))
    })
}

/// The module's items; `model` gives the docs of its parameters, coordinates and the like.
pub(crate) fn print(model: &Model, ir: &ModuleIr) -> TokenStream {
    let n = ir.info.coordinates.len();
    let parameters: Vec<Ident> = ir.info.parameters.iter().map(|p| identifier(&p.name)).collect();
    let coefficients: Vec<Ident> = ir.coefficients.iter().map(|c| identifier(&c.field)).collect();
    let naming =
        Naming { parameters: &parameters, coefficients: &coefficients, locals: &[], inputs: &[] };
    let print_all = |functions: &crate::ir::Functions<exo_interface::Function>| {
        functions
            .iter()
            .map(|(key, function)| item(key.name(), function, &naming, n))
            .collect::<Vec<_>>()
    };
    let mut items = print_all(ir.dynamics.functions());
    // The functions that also evaluate several states at once.
    for (key, function) in lanes_functions(ir) {
        items.extend(lanes_item(key.name(), function, &naming, n));
    }
    if let DynamicsIr::InAbsoluteAngles(absolute) = &ir.dynamics {
        items.push(absolute::module(absolute, &naming, n));
    }
    items.extend(print_all(&ir.functions));
    let phases: Vec<TokenStream> =
        ir.phases.iter().map(|phase| phase::module(phase, &naming, n)).collect();
    let constants = model_constants(model);
    let precomputed = params::precomputed(model, &ir.coefficients);
    let quantities = FunctionIr {
        doc: vec![
            "The quantities that must stay physical for any parameter values (`exo check` \
             reports each that does not): body masses and inertias, point masses, contact \
             half-lengths and friction coefficients, in the order of the model's \
             description."
                .into(),
        ],
        arrays: &[] as &[Array],
        shape: Shape::Vector(ir.quantities.outputs.len()),
        body: Body::Program(ir.quantities.clone()),
    };
    let quantities = item("physical_quantities", &quantities, &naming, n);
    let table = counts_table(&ir.counts);
    let interface = interface::items(model, ir);
    quote! {
        #constants
        #precomputed
        #quantities
        #(#items)*
        #(#phases)*
        #table
        #interface
    }
}
