//! One generated function: from output expressions to a flat Rust function.
//!
//! Each output is written as Σ over monomials m of m · Σ ±K·t, where K is a precomputed
//! coefficient field of `Params` ([`Coefficients`]), t a trig value of coordinates from the
//! function's [`TrigTable`], and m a product of coordinates and rates. Monomials of degree
//! two or more that occur more than once get a `let`, and so does an output that occurs more
//! than once up to sign (the two triangles of the mass matrix, J and −Jᵀ in the mixed
//! system). Arguments the body does not read are named with a leading underscore.

use std::collections::{BTreeMap, BTreeSet};

use proc_macro2::{Ident, Literal, TokenStream, TokenTree};
use quote::quote;

use super::arith::{Counts, Node};
use super::coefficients::{Coefficient, Coefficients};
use super::coordinate_map::CoordinateMap;
use super::error::EmitError;
use super::names::{LocalNames, local};
use super::split::{Group, split};
use super::trig::{Coordinates, TrigTable};
use crate::mechanics::lower::ModelSymbols;
use crate::symbolic::{Expr, Monomial, SymbolId, Trig};

/// The largest power of a coordinate or rate that is written out as repeated products.
const MAX_POWER: i32 = 16;

/// The state arrays a generated function can take, in argument order after `p`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Array {
    Q,
    Qd,
    Qdd,
}

impl Array {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Array::Q => "q",
            Array::Qd => "qd",
            Array::Qdd => "qdd",
        }
    }

    pub(crate) fn doc(self) -> &'static str {
        match self {
            Array::Q => "coordinates",
            Array::Qd => "rates",
            Array::Qdd => "accelerations",
        }
    }
}

/// What a function returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    Scalar,
    Vector(usize),
    /// Rows, columns; outputs row by row.
    Matrix(usize, usize),
    /// A matrix and a right-hand side with one entry per row: the matrix row by row, then
    /// the right-hand side.
    System {
        rows: usize,
        columns: usize,
    },
}

/// A function to generate.
#[derive(Debug, Clone)]
pub(crate) struct Function<'e> {
    /// The name, and the path used in operation counts and errors (`stance::mixed_system`).
    pub(crate) name: &'static str,
    pub(crate) path: String,
    pub(crate) doc: Vec<String>,
    pub(crate) arrays: &'static [Array],
    pub(crate) shape: Shape,
    pub(crate) outputs: Vec<&'e Expr>,
    /// Intermediate values `(symbol, value)`, bound in this order before the outputs; a
    /// value and the outputs may read the symbols of earlier steps.
    pub(crate) steps: &'e [(SymbolId, Expr)],
}

/// What every function of a model shares: the symbols, the coefficient table, the counts.
#[derive(Debug)]
pub(crate) struct Context<'a> {
    pub(crate) symbols: &'a ModelSymbols,
    pub(crate) coordinates: Coordinates,
    /// The number of coordinates (the length of q, q̇ and q̈).
    pub(crate) n: usize,
    pub(crate) coefficients: Coefficients,
    pub(crate) counts: Vec<(String, Counts)>,
    variables: BTreeMap<SymbolId, (Array, usize)>,
}

impl<'a> Context<'a> {
    pub(crate) fn new(symbols: &'a ModelSymbols, coefficients: Coefficients) -> Self {
        let mut variables = BTreeMap::new();
        let mut coordinates = Coordinates::new();
        for (index, &q) in symbols.coordinates.iter().enumerate() {
            variables.insert(q, (Array::Q, index));
            let name = symbols.symbols.name(q).unwrap_or("q").to_string();
            coordinates.insert(q, (index, name));
        }
        for (index, &rate) in symbols.velocities.iter().enumerate() {
            variables.insert(rate, (Array::Qd, index));
        }
        for (index, &acceleration) in symbols.accelerations.iter().enumerate() {
            variables.insert(acceleration, (Array::Qdd, index));
        }
        Context {
            symbols,
            coordinates,
            n: symbols.coordinates.len(),
            coefficients,
            counts: Vec::new(),
            variables,
        }
    }

    /// What one call of `function` would cost, leaving no trace (no coefficient fields, no
    /// counts): to choose between two forms of the same function.
    pub(crate) fn trial(&mut self, function: &Function<'_>) -> Result<Counts, EmitError> {
        let coefficients = self.coefficients.clone();
        let recorded = self.counts.len();
        let result = self.function(function);
        let counts = self.counts.get(recorded).map(|(_, counts)| *counts).unwrap_or_default();
        self.coefficients = coefficients;
        self.counts.truncate(recorded);
        result.map(|_| counts)
    }

    /// The function item; its operation counts are recorded in [`Context::counts`].
    pub(crate) fn function(&mut self, function: &Function<'_>) -> Result<TokenStream, EmitError> {
        self.function_mapped(function, None)
    }

    /// The function item for expressions in the absolute coordinates p = A·q when `map` is
    /// given: it takes the model's coordinates, maps them to p first and its results back.
    pub(crate) fn function_mapped(
        &mut self,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<TokenStream, EmitError> {
        let (block, counts, snake_case) = {
            let mut body = Body::new(self, function)?;
            let returned = body.returned(function, map)?;
            let prologue = map.map(|map| map.prologue(function.arrays));
            if let Some(map) = map {
                body.counts.additions += map.prologue_additions(function.arrays);
            }
            let statements = &body.statements;
            (
                quote!({ #prologue #(#statements)* #returned }),
                body.counts,
                body.names.all_snake_case(),
            )
        };
        let used = identifiers(&block);
        let argument = |name: &str| {
            local(&if used.contains(name) { name.to_string() } else { format!("_{name}") })
        };
        let p = argument("p");
        let n = Literal::usize_unsuffixed(self.n);
        let arrays = function.arrays.iter().map(|array| {
            let name = argument(array.name());
            quote!(#name: &[f64; #n])
        });
        let output = shape_type(function.shape);
        let name = local(function.name);
        let mut doc = function.doc.clone();
        let inputs: Vec<String> = function
            .arrays
            .iter()
            .map(|array| format!("`{}` the {}", array.name(), array.doc()))
            .collect();
        if !inputs.is_empty() {
            doc.push(String::new());
            doc.push(format!("Arguments: `p` the parameters, {}.", inputs.join(", ")));
        }
        let doc = doc.iter().map(|line| format!(" {line}"));
        let allow = (!snake_case).then(|| quote!(#[allow(non_snake_case)]));
        self.counts.push((function.path.clone(), counts));
        Ok(quote! {
            #(#[doc = #doc])*
            #allow
            pub fn #name(#p: &Params, #(#arrays),*) -> #output #block
        })
    }
}

/// The statements of a function body as they are built.
struct Body<'c, 'a> {
    context: &'c mut Context<'a>,
    path: String,
    names: LocalNames,
    statements: Vec<TokenStream>,
    counts: Counts,
    trig: TrigTable,
    /// Monomials bound to a `let`.
    monomials: BTreeMap<Monomial, Ident>,
    /// The `let` of each step's symbol.
    locals: BTreeMap<SymbolId, Ident>,
    /// Each distinct output (up to sign) and its split form.
    distinct: Vec<(Expr, Vec<Group>)>,
    index: BTreeMap<Expr, usize>,
}

impl<'c, 'a> Body<'c, 'a> {
    fn new(context: &'c mut Context<'a>, function: &Function<'_>) -> Result<Self, EmitError> {
        let mut index: BTreeMap<Expr, usize> = BTreeMap::new();
        let mut distinct: Vec<(Expr, Vec<Group>)> = Vec::new();
        for output in &function.outputs {
            let (_, canonical) = canonical(output);
            if canonical.is_zero() || index.contains_key(&canonical) {
                continue;
            }
            let groups = split(&canonical, context.symbols, &function.path)?;
            index.insert(canonical.clone(), distinct.len());
            distinct.push((canonical, groups));
        }
        let mut names = LocalNames::new(&["p", "q", "qd", "qdd"]);
        let mut locals = BTreeMap::new();
        let mut steps = Vec::with_capacity(function.steps.len());
        for (symbol, value) in function.steps {
            let name = context.symbols.symbols.name(*symbol).unwrap_or("step");
            locals.insert(*symbol, names.fresh(name));
            steps.push((*symbol, split(value, context.symbols, &function.path)?));
        }
        let mut trigs: BTreeSet<Trig> = BTreeSet::new();
        let mut monomial_uses: BTreeMap<Monomial, usize> = BTreeMap::new();
        for groups in steps.iter().map(|(_, groups)| groups).chain(distinct.iter().map(|(_, g)| g))
        {
            for (monomial, items) in groups {
                context.check_monomial(monomial, function, &locals)?;
                if !monomial.factors().iter().any(|(atom, _)| locals.contains_key(atom)) {
                    *monomial_uses.entry(monomial.clone()).or_default() += 1;
                }
                trigs.extend(items.iter().map(|(trig, _)| trig.clone()));
            }
        }
        let trig = TrigTable::build(&trigs, &context.coordinates, &mut names, &function.path)?;
        let mut body = Body {
            context,
            path: function.path.clone(),
            names,
            statements: trig.statements.clone(),
            counts: trig.counts,
            trig,
            monomials: BTreeMap::new(),
            locals,
            distinct,
            index,
        };
        for (monomial, uses) in monomial_uses {
            if uses > 1 && degree(&monomial) > 1 {
                let name = body.names.fresh(&body.context.monomial_name(&monomial, &body.locals));
                let value = body.context.monomial_product(&monomial, &body.locals);
                body.counts += value.counts();
                body.statements.push(quote!(let #name = #value;));
                body.monomials.insert(monomial, name);
            }
        }
        for (symbol, groups) in &steps {
            let node = body.node(groups)?;
            body.counts += node.counts();
            let name = &body.locals[symbol];
            body.statements.push(quote!(let #name = #node;));
        }
        Ok(body)
    }

    /// The returned value: shared outputs bound first, then the array (or scalar), mapped to
    /// the model's coordinates by `map` if given (every output then gets a `let`, because the
    /// map reads it more than once).
    fn returned(
        &mut self,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<TokenStream, EmitError> {
        let mut uses = vec![0usize; self.distinct.len()];
        let mut first_position = vec![0usize; self.distinct.len()];
        for (position, output) in function.outputs.iter().enumerate() {
            if let Some(&i) = self.index.get(&canonical(output).1) {
                if uses[i] == 0 {
                    first_position[i] = position;
                }
                uses[i] += 1;
            }
        }
        let mut values: Vec<Node> = Vec::with_capacity(self.distinct.len());
        for i in 0..self.distinct.len() {
            let groups = self.distinct[i].1.clone();
            let node = self.node(&groups)?;
            // Counted once: a value used twice is bound, and a trivial one costs nothing.
            self.counts += node.counts();
            if (uses[i] > 1 || map.is_some()) && !node.is_trivial() {
                let name = self.names.fresh(&entry_name(function.shape, first_position[i]));
                self.statements.push(quote!(let #name = #node;));
                values.push(Node::atom(name));
            } else {
                values.push(node);
            }
        }
        let mut entries: Vec<Node> = function
            .outputs
            .iter()
            .map(|output| {
                let (negative, canonical) = canonical(output);
                // A sign is distributed into a sum rather than written before parentheses.
                match self.index.get(&canonical) {
                    Some(&i) => Node::sum(vec![(negative, values[i].clone())]),
                    None => Node::Literal(0.0),
                }
            })
            .collect();
        if let Some(map) = map {
            entries = self.mapped(function.shape, entries, map);
        }
        let entries: Vec<TokenStream> = entries.iter().map(|entry| quote!(#entry)).collect();
        Ok(arrange(function.shape, &entries))
    }

    /// The entries of a matrix, vector or system in p mapped to the model's coordinates.
    fn mapped(
        &mut self,
        shape: Shape,
        mut entries: Vec<Node>,
        map: CoordinateMap<'_>,
    ) -> Vec<Node> {
        let (names, statements, counts) = (&mut self.names, &mut self.statements, &mut self.counts);
        let mut bind = |base: String, node: Node| {
            *counts += node.counts();
            let name = names.fresh(&base);
            statements.push(quote!(let #name = #node;));
            Node::atom(name)
        };
        match shape {
            Shape::Scalar => entries,
            Shape::Vector(_) => map.vector(entries, &mut bind),
            Shape::Matrix(n, _) => map.matrix(n, entries, &mut bind),
            Shape::System { rows, .. } => {
                let rhs = entries.split_off(rows * rows);
                let mut mapped = map.matrix(rows, entries, &mut bind);
                mapped.extend(map.vector(rhs, &mut bind));
                mapped
            }
        }
    }

    /// Σ over monomials m · Σ ±K·t: a distinct output or a step.
    fn node(&mut self, groups: &[Group]) -> Result<Node, EmitError> {
        let mut terms: Vec<(bool, Node)> = Vec::new();
        for (monomial, items) in groups {
            // Each item is ±(coefficient field)·(trig value), either factor possibly absent.
            let mut inner: Vec<(bool, Vec<Node>)> = Vec::with_capacity(items.len());
            for (trig, coefficient) in items {
                let (mut negative, coefficient) = self.context.coefficients.intern(coefficient);
                let mut factors = Vec::with_capacity(2);
                if let Coefficient::Field(field) = coefficient {
                    factors.push(Node::atom(quote!(p.#field)));
                }
                if trig != &Trig::One {
                    let (negated, ident) = self.trig.get(trig).cloned().ok_or_else(|| {
                        EmitError::UnsupportedAngle {
                            function: self.path.clone(),
                            angle: format!("{trig:?}"),
                        }
                    })?;
                    negative ^= negated;
                    factors.push(Node::atom(ident));
                }
                inner.push((negative, factors));
            }
            if monomial.is_one() {
                terms.extend(inner.into_iter().map(|(negative, f)| (negative, Node::product(f))));
                continue;
            }
            let rates = match self.monomials.get(monomial) {
                Some(name) => Node::atom(name),
                None => self.context.monomial_product(monomial, &self.locals),
            };
            // m·(−a − b) is written −m·(a + b).
            let all_negative = inner.iter().all(|(negative, _)| *negative);
            let product = match inner.as_slice() {
                [(_, factors)] => Node::product(factors.iter().cloned().chain([rates]).collect()),
                _ => {
                    let sum = inner
                        .into_iter()
                        .map(|(negative, f)| (negative && !all_negative, Node::product(f)))
                        .collect();
                    Node::product(vec![rates, Node::sum(sum)])
                }
            };
            terms.push((all_negative, product));
        }
        Ok(Node::sum(terms))
    }
}

impl Context<'_> {
    /// Every atom of a run-time monomial must be an argument of the function or a step's
    /// symbol, with a positive power.
    fn check_monomial(
        &self,
        monomial: &Monomial,
        function: &Function<'_>,
        locals: &BTreeMap<SymbolId, Ident>,
    ) -> Result<(), EmitError> {
        for &(atom, exponent) in monomial.factors() {
            let symbol = || self.symbols.symbols.name(atom).unwrap_or("?").to_string();
            match self.variables.get(&atom) {
                Some((array, _)) if function.arrays.contains(array) => {}
                _ if locals.contains_key(&atom) => {}
                _ => {
                    let kind = self
                        .symbols
                        .symbols
                        .kind(atom)
                        .map_or("not in the registry", |kind| kind.describe());
                    return Err(EmitError::UnexpectedSymbol {
                        function: function.path.clone(),
                        symbol: symbol(),
                        kind,
                    });
                }
            }
            if !(1..=MAX_POWER).contains(&exponent) {
                return Err(EmitError::UnsupportedPower {
                    function: function.path.clone(),
                    symbol: symbol(),
                    exponent,
                    limit: MAX_POWER,
                });
            }
        }
        Ok(())
    }

    /// `qd[3] * qd[4]`: the monomial as a product of array elements and steps' values.
    fn monomial_product(&self, monomial: &Monomial, locals: &BTreeMap<SymbolId, Ident>) -> Node {
        let mut factors = Vec::new();
        for &(atom, exponent) in monomial.factors() {
            let factor = match (self.variables.get(&atom), locals.get(&atom)) {
                (Some(&(array, index)), _) => {
                    let array = local(array.name());
                    let index = Literal::usize_unsuffixed(index);
                    Node::atom(quote!(#array[#index]))
                }
                (None, Some(name)) => Node::atom(name),
                (None, None) => continue,
            };
            for _ in 0..exponent {
                factors.push(factor.clone());
            }
        }
        Node::product(factors)
    }

    /// `qd3_qd4`, `qd3_qd3`: the name of a monomial's `let`.
    fn monomial_name(&self, monomial: &Monomial, locals: &BTreeMap<SymbolId, Ident>) -> String {
        let mut parts = Vec::new();
        for &(atom, exponent) in monomial.factors() {
            let part = match (self.variables.get(&atom), locals.get(&atom)) {
                (Some(&(array, index)), _) => format!("{}{index}", array.name()),
                (None, Some(name)) => name.to_string(),
                (None, None) => continue,
            };
            for _ in 0..exponent {
                parts.push(part.clone());
            }
        }
        parts.join("_")
    }
}

/// The output with a positive leading coefficient, and whether it was negated to get there.
fn canonical(output: &Expr) -> (bool, Expr) {
    let negative = output.terms().first().is_some_and(|term| term.coefficient().is_negative());
    (negative, if negative { -output } else { output.clone() })
}

fn degree(monomial: &Monomial) -> i64 {
    monomial.factors().iter().map(|&(_, exponent)| i64::from(exponent)).sum()
}

/// The name of a bound output after the first place it appears: `e_3_4` for row 3,
/// column 4 of a matrix, `b_2` for a right-hand side entry.
fn entry_name(shape: Shape, position: usize) -> String {
    match shape {
        Shape::Scalar => "value".to_string(),
        Shape::Vector(_) => format!("e_{position}"),
        Shape::Matrix(_, columns) => {
            format!("e_{}_{}", position / columns.max(1), position % columns.max(1))
        }
        Shape::System { rows, columns } if position >= rows * columns => {
            format!("b_{}", position - rows * columns)
        }
        Shape::System { columns, .. } => {
            format!("a_{}_{}", position / columns.max(1), position % columns.max(1))
        }
    }
}

fn shape_type(shape: Shape) -> TokenStream {
    let size = Literal::usize_unsuffixed;
    match shape {
        Shape::Scalar => quote!(f64),
        Shape::Vector(n) => {
            let n = size(n);
            quote!([f64; #n])
        }
        Shape::Matrix(rows, columns) => {
            let (rows, columns) = (size(rows), size(columns));
            quote!([[f64; #columns]; #rows])
        }
        Shape::System { rows, columns } => {
            let (rows, columns) = (size(rows), size(columns));
            quote!(([[f64; #columns]; #rows], [f64; #rows]))
        }
    }
}

/// The entries laid out in the shape.
fn arrange(shape: Shape, entries: &[TokenStream]) -> TokenStream {
    // Row by row; a matrix without columns is still `rows` empty rows.
    let matrix = |rows: usize, columns: usize, entries: &[TokenStream]| {
        let rows = (0..rows).map(|row| {
            let row = entries.get(row * columns..(row + 1) * columns).unwrap_or_default();
            quote!([#(#row),*])
        });
        quote!([#(#rows),*])
    };
    match shape {
        Shape::Scalar => entries.first().cloned().unwrap_or_else(|| quote!(0.0)),
        Shape::Vector(_) => quote!([#(#entries),*]),
        Shape::Matrix(rows, columns) => matrix(rows, columns, entries),
        Shape::System { rows, columns } => {
            let (matrix_entries, rhs) = entries.split_at((rows * columns).min(entries.len()));
            let matrix = matrix(rows, columns, matrix_entries);
            quote!((#matrix, [#(#rhs),*]))
        }
    }
}

/// Every identifier in a token stream except field and method names (to see which
/// arguments a body reads: a parameter field `p.q` is not a use of `q`).
pub(crate) fn identifiers(tokens: &TokenStream) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    let mut stack: Vec<TokenStream> = vec![tokens.clone()];
    while let Some(stream) = stack.pop() {
        let mut after_dot = false;
        for token in stream {
            match &token {
                TokenTree::Ident(ident) if !after_dot => {
                    found.insert(ident.to_string());
                }
                TokenTree::Group(group) => stack.push(group.stream()),
                _ => {}
            }
            after_dot = matches!(&token, TokenTree::Punct(punct) if punct.as_char() == '.');
        }
    }
    found
}
