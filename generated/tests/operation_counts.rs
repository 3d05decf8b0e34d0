//! The operation counts each generated module publishes (`OPERATION_COUNTS`, quoted in the
//! flop tables of BENCHMARKS.md) against a count of the generated source itself, read back with syn:
//! every binary `+`/`-` is an addition, every `*`/`/` a multiplication, `powi(k)` is |k| − 1
//! multiplications, the sine–cosine kernel's call counts the angles it is given (a lone
//! angle's `sin_cos()` one), and a call
//! of another function of the file (the relative-angle map `absolute_angles::angles`) counts
//! what that function does. The emitter counts its own instruction trees instead, so a count
//! that drifts from the code it prints fails here.

use syn::visit::{self, Visit};
use syn::{BinOp, Expr, ExprCall, ExprMethodCall, Item, Lit};

/// A module's published table: (function, additions, multiplications, angles).
type Published = &'static [(&'static str, usize, usize, usize)];

const BUILT: [(&str, &str, Published); 6] = [
    (
        "garcia2023_exoskeleton",
        include_str!(concat!(env!("OUT_DIR"), "/garcia2023_exoskeleton.rs")),
        exo_generated::garcia2023_exoskeleton::OPERATION_COUNTS,
    ),
    (
        "lavrovsky2014_biped",
        include_str!(concat!(env!("OUT_DIR"), "/lavrovsky2014_biped.rs")),
        exo_generated::lavrovsky2014_biped::OPERATION_COUNTS,
    ),
    (
        "knee_ankle_orthosis",
        include_str!(concat!(env!("OUT_DIR"), "/knee_ankle_orthosis.rs")),
        exo_generated::knee_ankle_orthosis::OPERATION_COUNTS,
    ),
    // The 8-link chains in both angle styles: the Newton–Euler bias and the coordinate map of
    // the flop tables of BENCHMARKS.md.
    (
        "chain8_absolute",
        include_str!(concat!(env!("OUT_DIR"), "/fixtures/chain8_absolute.rs")),
        exo_generated::fixtures::chain8_absolute::OPERATION_COUNTS,
    ),
    (
        "chain8_relative",
        include_str!(concat!(env!("OUT_DIR"), "/fixtures/chain8_relative.rs")),
        exo_generated::fixtures::chain8_relative::OPERATION_COUNTS,
    ),
    (
        "edge_cases",
        include_str!(concat!(env!("OUT_DIR"), "/fixtures/edge_cases.rs")),
        exo_generated::fixtures::edge_cases::OPERATION_COUNTS,
    ),
];

/// Additions, multiplications, angles through the kernel.
#[derive(Debug, Default, PartialEq)]
struct Count(usize, usize, usize);

/// Counts a function body, descending into the calls of the file's other functions (a path
/// of the module the body is in, `module::`, or of the file).
struct Counter<'f> {
    count: Count,
    functions: &'f [(String, &'f syn::ItemFn)],
    module: String,
}

impl<'f> Counter<'f> {
    /// The count of the function the file calls `name`.
    fn of(name: &str, function: &syn::ItemFn, functions: &'f [(String, &'f syn::ItemFn)]) -> Count {
        let module =
            name.rsplit_once("::").map_or(String::new(), |(module, _)| format!("{module}::"));
        let mut counter = Counter { count: Count::default(), functions, module };
        counter.visit_block(&function.block);
        counter.count
    }
}

impl<'a> Visit<'a> for Counter<'_> {
    fn visit_expr_binary(&mut self, binary: &'a syn::ExprBinary) {
        match binary.op {
            BinOp::Add(_) | BinOp::Sub(_) | BinOp::AddAssign(_) | BinOp::SubAssign(_) => {
                self.count.0 += 1
            }
            BinOp::Mul(_) | BinOp::Div(_) | BinOp::MulAssign(_) | BinOp::DivAssign(_) => {
                self.count.1 += 1
            }
            _ => {}
        }
        visit::visit_expr_binary(self, binary);
    }

    fn visit_expr_method_call(&mut self, call: &'a ExprMethodCall) {
        if call.method == "powi"
            && let Some(Expr::Lit(literal)) = call.args.first()
            && let Lit::Int(power) = &literal.lit
        {
            let power: i64 = power.base10_parse().expect("an integer power");
            self.count.1 += power.unsigned_abs().saturating_sub(1) as usize;
        }
        // One angle: `sin_cos()` of a lone angle, or `sin()`/`cos()` each.
        if call.method == "sin" || call.method == "cos" || call.method == "sin_cos" {
            self.count.2 += 1;
        }
        visit::visit_expr_method_call(self, call);
    }

    fn visit_expr_call(&mut self, call: &'a ExprCall) {
        if let Expr::Path(path) = &*call.func {
            let name: Vec<String> =
                path.path.segments.iter().map(|s| s.ident.to_string()).collect();
            if name.last().is_some_and(|last| last == "sin_cos_batch")
                && let Some(Expr::Array(angles)) = call.args.first()
            {
                self.count.2 += angles.elems.len();
            }
            let path = name.join("::");
            let callee = [format!("{}{path}", self.module), path]
                .into_iter()
                .find_map(|path| self.functions.iter().find(|(n, _)| *n == path));
            if let Some((callee_name, callee)) = callee {
                let Count(additions, multiplications, angles) =
                    Counter::of(callee_name, callee, self.functions);
                self.count.0 += additions;
                self.count.1 += multiplications;
                self.count.2 += angles;
            }
        }
        visit::visit_expr_call(self, call);
    }
}

/// Every free function of the file, `module::name` for those in modules.
fn functions<'a>(items: &'a [Item], prefix: &str, out: &mut Vec<(String, &'a syn::ItemFn)>) {
    for item in items {
        match item {
            Item::Fn(function) => out.push((format!("{prefix}{}", function.sig.ident), function)),
            Item::Mod(module) => {
                if let Some((_, inner)) = &module.content {
                    functions(inner, &format!("{prefix}{}::", module.ident), out);
                }
            }
            _ => {}
        }
    }
}

#[test]
fn every_published_count_is_the_count_of_the_generated_source() {
    for (model, source, published) in BUILT {
        let file = syn::parse_file(source).expect("the generated source parses");
        let mut found = Vec::new();
        functions(&file.items, "", &mut found);
        assert!(!published.is_empty(), "{model}: no counts");
        for &(name, additions, multiplications, angles) in published {
            let (_, function) = found
                .iter()
                .find(|(found, _)| found == name)
                .unwrap_or_else(|| panic!("{model}: no function `{name}` in the source"));
            assert_eq!(
                Counter::of(name, function, &found),
                Count(additions, multiplications, angles),
                "{model}::{name}: the source's (additions, multiplications, angles) against the published"
            );
        }
    }
}
