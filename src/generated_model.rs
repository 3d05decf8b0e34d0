//! The generated code of a model file, found by the model's name among the `generated`
//! crate's modules and checked to come from this very file (its SHA-256).

use runtime::dynamics::Dynamics;

/// The generated module for the model, checked to be generated from this very file.
pub fn for_file(model: &model_spec::Model) -> Result<Box<dyn Dynamics>, String> {
    let all = generated::all_models();
    let names: Vec<&str> = all.iter().map(|m| m.name()).collect();
    let Some(found) = all.into_iter().find(|m| m.name() == model.name) else {
        return Err(format!(
            "model `{}` has no generated code: code is generated for the files in model-spec/models/ ({}); put the file there and rebuild",
            model.name,
            names.join(", ")
        ));
    };
    if found.source_sha256() != codegen::emit::source_digest(&model.source.text) {
        return Err(format!(
            "the generated code for `{}` comes from a different version of {}: rebuild (`cargo build`) to regenerate it from this file",
            model.name, model.source.path
        ));
    }
    Ok(found)
}
