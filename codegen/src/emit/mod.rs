//! The Rust printer: a model's instruction list (`ir`) as the source of one
//! module.
//!
//! [`emit_model`] writes the contents of one module per model (the `generated` crate
//! includes one per model file): the sizes `N` and `NA`, `Precomputed` (what the functions
//! read), the free-mechanism functions (mass matrix, biases, input map, energies, points, springs), one
//! submodule per phase (constraints, mixed inverse-dynamics system, closed-form reactions and
//! torques), and `INFO`, `Params` and `Model`, the module behind the interface
//! (`interface`). The functions are
//! `f64` arrays: no allocation, no panics, no traits; they call only the interface's
//! sine–cosine kernel. Each with arrays for output comes as `<name>`, which returns them, and
//! `<name>_into`, which writes into the caller's: a small function's body returns and its
//! `_into` assigns the result; a large one's body is its `_into`, which stores each entry
//! next to its value (`stores`). How the instruction list is made fast is `lower`'s part.
//!
//! [`operation_counts`] reports what one call of each function costs; the same table is
//! written into the module as `OPERATION_COUNTS`.
//!
//! # Determinism
//! The same instruction list gives the same bytes: the printer walks its lists in order,
//! and the text is formatted by `prettyplease` (no rustfmt at build time), except the
//! functions' bodies, which `layout` prints in its manner and splices in. The first line
//! names the model file and the SHA-256 of its text.
//!
//! The arithmetic trees are printed with exactly the needed parentheses (`arith`); names
//! from the model become identifiers (`names`), raw for keywords.

mod absolute;
mod arith;
mod constants;
mod function;
mod interface;
mod layout;
mod module;
mod names;
mod params;
mod phase;
mod program;
mod stores;

pub use crate::fingerprint::source_digest;
pub use crate::ir::Counts;
pub use crate::lower::EmitError;

use exo_model_spec::Model;
use exo_model_spec::names::model_problem;
use proc_macro2::TokenStream;
use quote::quote;

use crate::ir::ModuleIr;
use crate::mechanics::Derivation;

/// The formatted Rust source of the module for `model`, starting with the line
/// `// Generated from <source_path> (sha256 <hex>) by codegen; do not edit.`
pub fn emit_model(
    model: &Model,
    derivation: &Derivation,
    source_path: &str,
    source_text: &str,
) -> Result<String, EmitError> {
    let ir = crate::lower::module(model, derivation)?;
    module_source(model, &ir, source_path, source_text)
}

/// The formatted source of the module printed from `ir`, the instruction list of `model`.
pub(crate) fn module_source(
    model: &Model,
    ir: &ModuleIr,
    source_path: &str,
    source_text: &str,
) -> Result<String, EmitError> {
    let body = format(module::print(model, ir), &model.name)?;
    Ok(format!("{}\n\n{body}", header(source_path, source_text)))
}

/// What one call of each generated function costs, in emission order; phase functions are
/// named `phase::function`.
pub fn operation_counts(
    model: &Model,
    derivation: &Derivation,
) -> Result<Vec<(String, Counts)>, EmitError> {
    Ok(crate::lower::module(model, derivation)?.counts)
}

/// The index of a crate of generated modules: `pub mod <name> { include!(…/<name>.rs); }`
/// per model, documented with the model's description and file, and `all_models()`, every
/// model behind the runtime's interface. The modules' files are expected in `OUT_DIR`, in
/// its subfolder `folder` (empty for `OUT_DIR` itself).
pub fn models_index(models: &[&Model], folder: &std::path::Path) -> Result<String, EmitError> {
    let mut items = Vec::with_capacity(models.len());
    let mut registry = Vec::with_capacity(models.len());
    let mut seen = std::collections::BTreeSet::new();
    for model in models {
        crate::lower::checked_name(&model.name, "the model name")?;
        crate::lower::checked_name_by(&model.name, "the model name", model_problem)?;
        let module = names::identifier(&model.name);
        if !seen.insert(model.name.as_str()) {
            return Err(EmitError::DuplicateName {
                what: "the model name",
                name: model.name.clone(),
            });
        }
        let mut doc = vec![format!("The model `{}`, from `{}`.", model.name, model.source.path)];
        if let Some(description) = &model.description {
            doc.push(String::new());
            doc.push(crate::lower::params::one_line(description));
        }
        let doc = constants::doc_lines(&doc);
        let allow = (!names::is_snake_case(&model.name)).then(|| quote!(#[allow(non_snake_case)]));
        let file = format!("/{}", folder.join(format!("{}.rs", model.name)).display());
        items.push(quote! {
            #doc
            #allow
            pub mod #module {
                include!(concat!(env!("OUT_DIR"), #file));
            }
        });
        let (name, structure) = (&model.name, crate::fingerprint::fingerprint(model));
        registry.push(quote! {
            ::exo_interface::registry::CompiledModel {
                name: #name,
                structure: #structure,
                new: || ::std::boxed::Box::new(#module::Model::default()),
            }
        });
    }
    items.push(quote! {
        /// Every generated model, by the fingerprint of its structure.
        pub static MODELS: &[::exo_interface::registry::CompiledModel] = &[#(#registry),*];

        /// Every generated model behind the interface, with the parameters of its model file.
        pub fn all_models() -> ::std::vec::Vec<::std::boxed::Box<dyn ::exo_interface::Model>> {
            MODELS.iter().map(|model| (model.new)()).collect()
        }
    });
    format(quote!(#(#items)*), "the models index")
}

/// The first line of a generated file.
fn header(source_path: &str, source_text: &str) -> String {
    let hex = source_digest(source_text);
    // A path with a line break would end the comment early.
    let path = source_path.escape_debug();
    format!("// Generated from {path} (sha256 {hex}) by codegen; do not edit.")
}

/// Tokens to formatted source.
fn format(tokens: TokenStream, what: &str) -> Result<String, EmitError> {
    let file: syn::File = syn::parse2(tokens).map_err(|error| EmitError::Syntax {
        what: what.to_string(),
        message: error.to_string(),
    })?;
    Ok(layout::splice(&prettyplease::unparse(&file)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::derive;
    use crate::test_models::PENDULUM as FIXTURE;

    fn fixture() -> (Model, Derivation) {
        let model = exo_model_spec::load_str(FIXTURE, "pendulum.yaml").expect("the fixture loads");
        let derivation = derive(&model).expect("the fixture derives");
        (model, derivation)
    }

    #[test]
    fn emission_starts_with_the_generated_from_line() {
        let (model, derivation) = fixture();
        let source =
            emit_model(&model, &derivation, "models/pendulum.yaml", FIXTURE).expect("emits");
        // The fixture's SHA-256, computed outside the project (Python's hashlib).
        let expected = "// Generated from models/pendulum.yaml (sha256 \
            90fa92b3e75e6ec4786ca4e2f4409d4072322d5ed082d896028f50ad55c119b8) by codegen; do not edit.\n";
        assert!(source.starts_with(expected), "{}", &source[..200.min(source.len())]);
    }

    #[test]
    fn one_sin_cos_per_angle_and_no_per_call_parameter_arithmetic() {
        let (model, derivation) = fixture();
        let source = emit_model(&model, &derivation, "pendulum.yaml", FIXTURE).expect("emits");
        assert!(source.contains("let (s_theta, c_theta) = theta.sin_cos();"), "{source}");
        let counts = operation_counts(&model, &derivation).expect("counts");
        let mass_matrix = counts.iter().find(|(name, _)| name == "mass_matrix").map(|c| c.1);
        // M = [[m, −(ml/2)·sin θ], [·, ml²/4 + I]]: one product with a precomputed
        // coefficient, shared by both triangles, and one sin.
        assert_eq!(
            mass_matrix,
            Some(Counts { additions: 0, multiplications: 1, sin_cos_calls: 1 })
        );
        assert!(counts.iter().any(|(name, _)| name == "held::mixed_system"));
    }

    #[test]
    fn a_name_rust_cannot_spell_is_an_error() {
        let text = FIXTURE.replace("name: pendulum", "name: self");
        let refused =
            exo_model_spec::load_str(&text, "bad.yaml").expect_err("the loader refuses it");
        assert_eq!(refused.diagnostics[0].kind, exo_model_spec::ErrorKind::InvalidName);
        // A model built in code skips the loader; the emitter refuses the name by itself.
        let (mut model, derivation) = fixture();
        model.name = "self".to_string();
        let error = emit_model(&model, &derivation, "bad.yaml", &text);
        assert!(matches!(error, Err(EmitError::Identifier { .. })), "{error:?}");
    }

    /// The emitter evaluates a joint-angle chain in absolute angles and never asks for its
    /// equations in the joint angles (O(n⁵) terms).
    #[test]
    fn a_joint_angle_chain_emits_without_its_joint_angle_equations() {
        use exo_model_spec::chain::{AngleStyle, chain_model};
        let text = chain_model(4, AngleStyle::Relative);
        let model = exo_model_spec::load_str(&text, "chain.yaml").expect("loads");
        let derivation = derive(&model).expect("derives");
        emit_model(&model, &derivation, "chain.yaml", &text).expect("emits");
        assert!(!derivation.has_in_coordinates());
    }

    #[test]
    fn the_loader_keeps_phases_off_every_module_item_the_emitter_writes() {
        let written = [crate::ir::ABSOLUTE_MODULE, "physical_quantities", "Equations", "core"];
        for item in written.into_iter().chain(exo_interface::FREE_FUNCTIONS.map(|f| f.name())) {
            assert!(exo_model_spec::names::phase_problem(item).is_some(), "{item}");
        }
    }

    #[test]
    fn the_index_names_no_type_a_model_module_could_hide() {
        let (mut model, _) = fixture();
        model.name = "Box".to_string();
        let index = models_index(&[&model], std::path::Path::new("")).expect("indexes");
        assert!(index.contains("::std::boxed::Box::new(Box::Model::default())"), "{index}");
        assert!(!index.contains(" Vec<"), "{index}");
    }
}
