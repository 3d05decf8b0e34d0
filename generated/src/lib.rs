//! Rust generated at build time from the model files, one module per file.
//!
//! The build script loads every `*.yaml` in `model-spec/models/`, derives its equations
//! exactly (`exo_codegen::mechanics`) and emits them as flat `f64` code (`exo_codegen::emit`): the
//! module `garcia2023_exoskeleton` comes from `garcia2023_exoskeleton.yaml`, and so on. Add a
//! model file and rebuild to get a new module; an invalid file fails the build with the
//! messages `exo check` prints. Set `EXO_GENERATED_DIR` to a folder to get a readable copy
//! of the generated sources there.
//!
//! Every module has the same shape: `INFO`, the model's description as static data (the
//! names behind every index, the parameters with the model file's values), `Params` (the
//! interface's generic parameters: by name or handle, validated, computed once into
//! `Precomputed`), the free equations M(q)·q̈ + h(q, q̇) = B(q)·u + Q_springs
//! (`mass_matrix`, `bias`, `input_map`, …; `mass_matrix_and_bias_lanes` for four states at
//! once, `exo_interface::lanes`), energies and point kinematics, one submodule per
//! phase with its constraints and inverse-dynamics system, and `Model`, the module behind
//! the runtime's interface (`exo_interface::Model`). The build script is
//! `exo_codegen::Build`, which a crate of one's own can use the same way.
//!
//! ```
//! use exo_generated::garcia2023_exoskeleton as model;
//!
//! let p = model::Params::default();
//! let q = [0.0, 0.0, 0.0, 1.5, 1.6, 1.4];
//! let m = model::mass_matrix(&p, &q);
//! assert_eq!(m[3][4], m[4][3]);
//! ```

include!(concat!(env!("OUT_DIR"), "/models.rs"));

/// The compiled model whose structure fingerprint is `structure` (`exo_codegen::fingerprint`),
/// with its model file's parameter values: the code for a model file that differs from a
/// built one at most in its numbers.
pub fn compiled(structure: &str) -> Option<Box<dyn exo_interface::Model>> {
    exo_interface::registry::find(MODELS, structure).map(|model| (model.new)())
}

/// The benchmark chains, generated like the model files (feature `chains`).
#[cfg(feature = "chains")]
pub mod chains {
    include!(concat!(env!("OUT_DIR"), "/chains/index.rs"));
}

/// The emitter's test fixtures (`generated/tests/models/`, 8-link chains in both angle
/// styles), compiled like the model files so that the workspace's lints check them too.
#[doc(hidden)]
pub mod fixtures {
    include!(concat!(env!("OUT_DIR"), "/fixtures/index.rs"));
}
