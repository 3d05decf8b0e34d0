//! The rules for the names a model file declares, in one table for the loader's checks and
//! for `codegen`, whose symbolic engine and emitter read the same constants and functions.
//!
//! Every name ends up in the equations or the generated Rust code: parameters are fields of
//! `Precomputed` and locals of `precompute`, coordinates are locals (`phi1`, `phi1_dot`,
//! `s_phi1`), bodies and point masses name the steps of the Newton–Euler sweep (`f_shin_x`)
//! and the absolute angles (`shin_angle`), the model and its phases are modules, and the
//! others (points, contacts, reactions, actuators, springs, variants) are symbols or text of
//! the model's description. So one rule holds for all of them ([`name_problem`]): it is what
//! both the symbol registry and a Rust identifier accept, with Rust keywords written as raw
//! identifiers ([`spelling`]).
//!
//! The names the generated code uses itself are of two kinds. A local of a generated
//! function that a model name would make collide (a coordinate `N`, next to the constant `N`)
//! is renamed by the emitter, `N_2`, so no model name is refused for it
//! ([`BINDING_RESERVED`]). A module cannot be renamed, because its path is what callers
//! write (`model::stance::mixed_system`): a phase or a model whose module would collide with
//! an item of the generated code is refused ([`phase_problem`], [`model_problem`]).

use exo_interface::FREE_FUNCTIONS;

/// The keywords of Rust (2024 edition, strict and reserved) that a model may still use as a
/// name: wherever the generated code names something after one, it writes it as a raw
/// identifier (`r#type`, `r#gen`). The weak keywords (`macro_rules`, `raw`, `safe`, `union`)
/// are identifiers wherever the generated code puts a name, so they stay plain.
pub const RAW_KEYWORDS: [&str; 48] = [
    // Strict keywords (but `self`, `Self`, `super`, `crate`: see [`name_problem`]).
    "as", "async", "await", "break", "const", "continue", "dyn", "else", "enum", "extern", "false",
    "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
    "return", "static", "struct", "trait", "true", "type", "unsafe", "use", "where", "while",
    // Reserved keywords.
    "abstract", "become", "box", "do", "final", "gen", "macro", "override", "priv", "try", "typeof",
    "unsized", "virtual", "yield",
];

/// Words Rust cannot use even as raw identifiers (`r#self` is not Rust).
const NOT_RAW: [&str; 4] = ["self", "Self", "super", "crate"];

/// How a model name is written as a Rust identifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spelling {
    /// As it is: `phi1`.
    Plain,
    /// As a raw identifier, because it is a keyword: `r#type`.
    Raw,
}

/// How `name`, a name [`name_problem`] admits, is written as a Rust identifier.
pub fn spelling(name: &str) -> Spelling {
    if RAW_KEYWORDS.contains(&name) { Spelling::Raw } else { Spelling::Plain }
}

/// Names a `let` of a generated function cannot bind. The emitter gives a local that would
/// be spelled so the next free name instead (`N_2`), so these restrict no model name.
pub const BINDING_RESERVED: [&str; 17] = [
    // The arguments of the generated functions and of `precompute`, and the output arrays of
    // the `*_into` functions.
    "p",
    "q",
    "qd",
    "qdd",
    "given",
    "out",
    "matrix",
    "vector",
    // The generated module's constants, static and unit struct: in a pattern such a name is
    // the item, not a new binding (`let N = …` compares with the constant `N`).
    "N",
    "NA",
    "INFO",
    "OPERATION_COUNTS",
    "Equations",
    // The enum variants of Rust's prelude, for the same reason.
    "None",
    "Some",
    "Ok",
    "Err",
];

/// The items of every generated module besides its functions (named by
/// [`exo_interface::Function::name`]): the submodule of a phase sits next to them.
pub const MODULE_ITEMS: [&str; 10] = [
    "N",
    "NA",
    "INFO",
    "OPERATION_COUNTS",
    "Precomputed",
    "Params",
    "Model",
    "Equations",
    "absolute_angles",
    "physical_quantities",
];

/// Names the code of a generated module writes as paths, which a submodule of the same name
/// would hide or take: `core` (`core::f64::consts::PI`), `F` and `P` (what `evaluate` imports
/// `exo_interface::Function` and `PhaseFunction` as), and the primitive types (`[f64; 3]`).
pub const MODULE_PATHS: [&str; 20] = [
    "core", "F", "P", "bool", "char", "str", "f32", "f64", "i8", "i16", "i32", "i64", "i128",
    "isize", "u8", "u16", "u32", "u64", "u128", "usize",
];

/// The items next to the model modules in the index of a crate of generated models
/// (`exo_codegen::emit::models_index`).
pub const INDEX_ITEMS: [&str; 2] = ["MODELS", "all_models"];

/// The point every body has without declaring it: its centre of mass, `<body>.com` in the
/// list of points.
pub const CENTRE_OF_MASS_POINT: &str = "com";

/// Why `name` cannot be a symbol of the equations, if it cannot: a symbol is an ASCII letter
/// followed by ASCII letters, digits and `_`.
pub fn symbol_spelling(name: &str) -> Option<&'static str> {
    let mut characters = name.chars();
    if !characters.next().is_some_and(|first| first.is_ascii_alphabetic()) {
        return Some("names start with an ASCII letter");
    }
    if !characters.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Some("names contain only ASCII letters, digits and '_'");
    }
    None
}

/// Why `name` cannot name something in a model file, if it cannot: it must be spelled as a
/// symbol ([`symbol_spelling`]) and be a word Rust can write as an identifier (keywords such
/// as `type` become raw identifiers, `r#type`; `self`, `Self`, `super` and `crate` cannot).
pub fn name_problem(name: &str) -> Option<&'static str> {
    symbol_spelling(name).or_else(|| {
        NOT_RAW.contains(&name).then_some("it is a Rust keyword that cannot be used as a name")
    })
}

/// The suffixes of the other versions of a generated function (`mass_matrix_into`,
/// `mass_matrix_and_bias_lanes`), each an item of the module too.
pub const FUNCTION_VERSIONS: [&str; 2] = ["_into", "_lanes"];

/// Why `name` cannot name a phase, whose submodule sits in the generated module, beyond
/// [`name_problem`]: the module has an item of that name ([`MODULE_ITEMS`], its functions
/// and their versions, [`FUNCTION_VERSIONS`]) or its code writes the name as a path
/// ([`MODULE_PATHS`]).
pub fn phase_problem(name: &str) -> Option<&'static str> {
    let item =
        FUNCTION_VERSIONS.iter().filter_map(|suffix| name.strip_suffix(suffix)).chain([name]).any(
            |base| MODULE_ITEMS.contains(&base) || FREE_FUNCTIONS.iter().any(|f| f.name() == base),
        );
    if item {
        Some("the generated module of the model has an item of that name")
    } else if MODULE_PATHS.contains(&name) {
        Some(
            "the generated module's code writes that name as a path, which the phase's submodule would hide",
        )
    } else {
        None
    }
}

/// Why `name` cannot name a model, whose module sits in the index of generated models,
/// beyond [`name_problem`]: the index has an item of that name ([`INDEX_ITEMS`]).
pub fn model_problem(name: &str) -> Option<&'static str> {
    INDEX_ITEMS.contains(&name).then_some(
        "the index of generated models has an item of that name next to the model's module",
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_ascii_identifiers_that_rust_can_write() {
        assert_eq!(name_problem("m_load"), None);
        assert_eq!(name_problem("type"), None);
        assert_eq!(
            name_problem("self"),
            Some("it is a Rust keyword that cannot be used as a name")
        );
        assert_eq!(name_problem("2a"), Some("names start with an ASCII letter"));
        assert_eq!(name_problem("_a"), Some("names start with an ASCII letter"));
        assert_eq!(name_problem(""), Some("names start with an ASCII letter"));
        assert_eq!(name_problem("φ1"), Some("names start with an ASCII letter"));
        assert_eq!(name_problem("a-b"), Some("names contain only ASCII letters, digits and '_'"));
        assert_eq!(symbol_spelling("self"), None);
    }

    #[test]
    fn keywords_are_raw_and_weak_keywords_plain() {
        for keyword in ["type", "fn", "gen", "try", "async", "dyn", "yield"] {
            assert_eq!(spelling(keyword), Spelling::Raw, "{keyword}");
        }
        for word in ["union", "macro_rules", "raw", "safe", "phi1", "Type"] {
            assert_eq!(spelling(word), Spelling::Plain, "{word}");
        }
    }

    #[test]
    fn modules_stay_off_the_generated_codes_own_names() {
        assert!(phase_problem("Params").is_some());
        assert!(phase_problem("mass_matrix").is_some());
        // The other versions of the functions are items of the module too.
        assert!(phase_problem("mass_matrix_into").is_some());
        assert!(phase_problem("physical_quantities_into").is_some());
        assert!(phase_problem("mass_matrix_and_bias_lanes").is_some());
        assert_eq!(phase_problem("stance_into"), None);
        assert!(phase_problem("f64").is_some());
        assert!(phase_problem("F").is_some());
        assert_eq!(phase_problem("stance"), None);
        assert!(model_problem("MODELS").is_some());
        assert_eq!(model_problem("Params"), None);
    }
}
