//! The workspace's crates are layered around this one, as `ARCHITECTURE.md` draws them, and
//! the layering is read from Cargo's own resolved graph (`cargo metadata`), so that it holds
//! for what is built, not for what a text search finds in the manifests.
//!
//! Normal dependencies only: tests and build scripts may reach further (the generated crate's
//! build script runs the generator; the runtime's tests run generated models).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

/// The platform this test is built for, as rustc names it (`host:` of `rustc -vV`).
fn host() -> String {
    let output = Command::new("rustc").arg("-vV").output().expect("rustc runs");
    let text = String::from_utf8_lossy(&output.stdout);
    let host = text.lines().find_map(|line| line.strip_prefix("host: "));
    host.expect("rustc names its host").to_string()
}

/// Every package of the resolved graph by name, with the names of its normal dependencies.
/// The graph is this platform's: the others' packages (Windows consoles, say) need not be
/// downloaded, and a fresh machine has not.
fn normal_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--locked", "--offline"])
        .args(["--filter-platform", &host()])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    let name_of: BTreeMap<&str, &str> = metadata["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| (p["id"].as_str().expect("an id"), p["name"].as_str().expect("a name")))
        .collect();
    let mut graph = BTreeMap::new();
    for node in metadata["resolve"]["nodes"].as_array().expect("a resolved graph") {
        let name = name_of[node["id"].as_str().expect("an id")].to_string();
        let normal: BTreeSet<String> = node["deps"]
            .as_array()
            .expect("deps")
            .iter()
            .filter(|dep| {
                dep["dep_kinds"].as_array().expect("kinds").iter().any(|k| k["kind"].is_null())
            })
            .map(|dep| name_of[dep["pkg"].as_str().expect("a package")].to_string())
            .collect();
        graph.insert(name, normal);
    }
    graph
}

/// `crate` and everything it depends on, directly or not.
fn closure(graph: &BTreeMap<String, BTreeSet<String>>, krate: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut next = vec![krate.to_string()];
    while let Some(name) = next.pop() {
        for dependency in graph.get(&name).into_iter().flatten() {
            if seen.insert(dependency.clone()) {
                next.push(dependency.clone());
            }
        }
    }
    seen
}

#[test]
fn the_interface_crate_depends_on_nothing_heavier_than_thiserror() {
    let graph = normal_dependencies();
    let direct: Vec<&str> = graph["exo-interface"].iter().map(String::as_str).collect();
    assert_eq!(direct, ["thiserror"]);
}

#[test]
fn the_model_format_knows_nothing_of_the_runtime_nor_of_linear_algebra() {
    let graph = normal_dependencies();
    let below = closure(&graph, "exo-model-spec");
    for heavy in ["nalgebra", "rayon", "argmin", "exo-runtime", "exo-codegen", "exo-papers"] {
        assert!(!below.contains(heavy), "exo-model-spec depends on {heavy}: {below:?}");
    }
}

#[test]
fn generated_code_needs_only_the_interface_crate() {
    let graph = normal_dependencies();
    let direct: Vec<&str> = graph["exo-generated"].iter().map(String::as_str).collect();
    assert_eq!(direct, ["exo-interface"]);
}

#[test]
fn each_layer_reaches_only_down() {
    let graph = normal_dependencies();
    // Each crate, and the workspace crates it must not depend on (those above or beside it).
    let forbidden: [(&str, &[&str]); 6] = [
        ("exo-codegen", &["exo-runtime", "exo-papers", "exo-generated", "exo-cli", "exo"]),
        (
            "exo-runtime",
            &["exo-model-spec", "exo-codegen", "exo-generated", "exo-papers", "exo-cli", "exo"],
        ),
        ("exo-papers", &["exo-codegen", "exo-generated", "exo-cli", "exo"]),
        (
            "exo-generated",
            &["exo-model-spec", "exo-codegen", "exo-runtime", "exo-papers", "exo-cli", "exo"],
        ),
        // The commands take the compiled models as an argument, so that a model file's edit
        // does not recompile them.
        ("exo-cli", &["exo-generated", "exo", "exo-python"]),
        // The Python package and the command-line binary are two products of the same layers,
        // side by side.
        ("exo-python", &["exo"]),
    ];
    for (krate, above) in forbidden {
        let below = closure(&graph, krate);
        for other in above {
            assert!(!below.contains(*other), "{krate} depends on {other}");
        }
    }
    // Only the commands sit above the papers' studies.
    let dependents: Vec<&str> = graph
        .iter()
        .filter(|(_, dependencies)| dependencies.contains("exo-papers"))
        .map(|(name, _)| name.as_str())
        .collect();
    assert_eq!(dependents, ["exo-cli"]);
}
