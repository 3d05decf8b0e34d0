//! One generated function: from output expressions to its [`Program`], the flat instruction
//! list both backends read.
//!
//! Each output is written as Σ over monomials m of m · Σ ±K·t, where K is a precomputed
//! coefficient field of `Params` ([`Coefficients`]), t a trig value of coordinates from the
//! function's [`TrigTable`], and m a product of coordinates and rates. Monomials of degree
//! two or more that occur more than once get a `let`, and so does an output that occurs more
//! than once up to sign (the two triangles of the mass matrix, J and −Jᵀ in the mixed
//! system). Arguments the body does not read are named with a leading underscore.

use std::collections::{BTreeMap, BTreeSet};

// The largest power of a coordinate or rate that is written out as repeated products; the
// loader bounds the model's powers by it.
use exo_model_spec::exact::MAX_EMITTED_POWER as MAX_POWER;

use super::coefficients::{Coefficient, Coefficients, Place, function_stem};
use super::coordinate_map::{CoordinateMap, MatrixSource};
use super::deferred::Deferred;
use super::error::EmitError;
use super::names::LocalNames;
use super::split::{Group, split};
use super::trig::{Coordinates, TrigTable};
use crate::ir::{
    Array, Body, Counts, FunctionIr, Local, Method, Node, Operand, Program, Shape, Statement,
};
use crate::mechanics::lower::ModelSymbols;
use crate::symbolic::{Expr, Monomial, SymbolId, Trig};

/// A function to generate.
#[derive(Debug, Clone)]
pub(crate) struct Function<'e> {
    /// The path used in operation counts and errors (`stance::mixed_system`).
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

    /// What one call of `function` (with `map`, as [`Context::function_mapped`]) would cost,
    /// leaving no trace (no coefficient fields, no counts): to choose between two forms of
    /// the same function.
    pub(crate) fn trial(
        &mut self,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<Counts, EmitError> {
        let coefficients = self.coefficients.clone();
        let recorded = self.counts.len();
        let result = self.function_mapped(function, map);
        let counts = self.counts.get(recorded).map(|(_, counts)| *counts).unwrap_or_default();
        self.coefficients = coefficients;
        self.counts.truncate(recorded);
        result.map(|_| counts)
    }

    /// The function; its operation counts are recorded in [`Context::counts`].
    pub(crate) fn function(&mut self, function: &Function<'_>) -> Result<FunctionIr, EmitError> {
        self.function_mapped(function, None)
    }

    /// The function for expressions in the absolute coordinates p = A·q when `map` is given:
    /// it takes the model's coordinates, maps them to p first and its results back.
    pub(crate) fn function_mapped(
        &mut self,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<FunctionIr, EmitError> {
        let mut body = Builder::new(self, function, map)?;
        body.returned(function, map)?;
        if let Some(map) = map {
            body.counts.additions += map.prologue_additions(function.arrays);
        }
        let counts = body.counts;
        let program = body.program;
        self.counts.push((function.path.clone(), counts));
        Ok(FunctionIr {
            doc: function.doc.clone(),
            arrays: function.arrays,
            shape: function.shape,
            body: Body::Program(program),
        })
    }
}

/// A program as it is built.
struct Builder<'c, 'a> {
    context: &'c mut Context<'a>,
    path: String,
    names: LocalNames,
    program: Program,
    counts: Counts,
    trig: TrigTable,
    /// Monomials bound to a `let`.
    monomials: BTreeMap<Monomial, Local>,
    /// The `let` of each step's symbol.
    locals: BTreeMap<SymbolId, Local>,
    /// Each distinct output (up to sign) and its split form.
    distinct: Vec<(Expr, Vec<Group>)>,
    /// Per output: whether it enters negated and which distinct output it is (none for 0).
    signs: Vec<Option<(bool, usize)>>,
    /// `k_mm`: the stem of the names of coefficients first read here.
    stem: String,
    /// The steps not yet bound (all but the springs' lengths, which come first).
    deferred: Deferred,
}

/// A fresh local named after `base` (made unique among the function's names).
pub(crate) fn fresh(program: &mut Program, names: &mut LocalNames, base: &str) -> Local {
    program.push_local(names.fresh(base))
}

impl<'c, 'a> Builder<'c, 'a> {
    fn new(
        context: &'c mut Context<'a>,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<Self, EmitError> {
        let mut index: BTreeMap<Expr, usize> = BTreeMap::new();
        let mut distinct: Vec<(Expr, Vec<Group>)> = Vec::new();
        let mut signs = Vec::with_capacity(function.outputs.len());
        for output in &function.outputs {
            if output.is_zero() {
                signs.push(None);
                continue;
            }
            // An output seen before (the other triangle of a matrix, J and −Jᵀ) is not split
            // again: the index holds each value in the sign the rule below chose for it.
            if let Some(&i) = index.get(*output) {
                signs.push(Some((false, i)));
                continue;
            }
            let negated = -*output;
            if let Some(&i) = index.get(&negated) {
                signs.push(Some((true, i)));
                continue;
            }
            let mut groups = split(output, context.symbols, &function.path)?;
            // The sign rule of the coefficients, applied to the output's first one: an output
            // and its negative (the two triangles of a matrix) are one value.
            let negative = groups
                .first()
                .and_then(|(_, items)| items.first())
                .is_some_and(|(_, coefficient)| context.coefficients.is_negative(coefficient));
            let canonical = if negative { negated } else { (*output).clone() };
            if negative {
                for (_, items) in &mut groups {
                    for (_, coefficient) in items.iter_mut() {
                        *coefficient = -&*coefficient;
                    }
                }
            }
            signs.push(Some((negative, distinct.len())));
            index.insert(canonical.clone(), distinct.len());
            distinct.push((canonical, groups));
        }
        let mut names = LocalNames::bindings();
        let mut program = Program::default();
        for &array in function.arrays {
            let inputs = (0..context.n)
                .map(|index| names.fresh(&context.input_name(array, index)))
                .collect();
            program.inputs.push((array, inputs));
        }
        if map.is_some() {
            program
                .statements
                .extend(function.arrays.iter().map(|&a| Statement::AbsoluteAngles(a)));
        }
        let mut locals = BTreeMap::new();
        let mut steps = Vec::with_capacity(function.steps.len());
        // A spring's ℓ² comes first where the function reads its ℓ or 1/ℓ, bound as a step
        // and followed by ℓ = √ℓ² and 1/ℓ (`roots`: ℓ², ℓ, 1/ℓ).
        let symbols: &'a ModelSymbols = context.symbols;
        let reads = |atom: SymbolId| {
            function.outputs.iter().any(|e| e.contains(atom))
                || function.steps.iter().any(|(_, value)| value.contains(atom))
        };
        let mut roots = Vec::new();
        for length in symbols.lengths.iter().filter(|l| reads(l.length) || reads(l.inverse)) {
            for symbol in [length.squared, length.length, length.inverse] {
                let name = symbols.symbols.name(symbol).unwrap_or("length");
                locals.insert(symbol, fresh(&mut program, &mut names, name));
            }
            steps.push((length.squared, split(&length.squared_value(), symbols, &function.path)?));
            roots.push([length.squared, length.length, length.inverse]);
        }
        for (symbol, value) in function.steps {
            let name = context.symbols.symbols.name(*symbol).unwrap_or("step");
            locals.insert(*symbol, fresh(&mut program, &mut names, name));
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
        let trig = TrigTable::build(
            &trigs,
            &context.coordinates,
            &mut program,
            &mut names,
            &function.path,
        )?;
        let mut body = Builder {
            context,
            path: function.path.clone(),
            names,
            program,
            counts: trig.counts,
            trig,
            monomials: BTreeMap::new(),
            locals,
            distinct,
            signs,
            stem: format!("k_{}", function_stem(&function.path)),
            deferred: Deferred::default(),
        };
        for (monomial, uses) in monomial_uses {
            if uses > 1 && degree(&monomial) > 1 {
                let base = body.context.monomial_name(&monomial, &body.locals, &body.program);
                let name = fresh(&mut body.program, &mut body.names, &base);
                let value = body.context.monomial_product(&monomial, &body.locals);
                body.counts += value.counts();
                body.program.statements.push(Statement::Let(name, value));
                body.monomials.insert(monomial, name);
            }
        }
        for (symbol, groups) in &steps {
            let step = body.program.name(body.locals[symbol]).to_string();
            let place = Place {
                name: format!("{}_{step}", body.stem),
                description: format!("`{}`, step `{step}`", body.path),
            };
            let node = body.node(groups, &place)?;
            body.counts += node.counts();
            let name = body.locals[symbol];
            let Some([_, length, inverse]) = roots.iter().find(|root| root[0] == *symbol) else {
                body.deferred.push(name, node);
                continue;
            };
            // A spring's length and its inverse are bound at once, before everything.
            body.program.statements.push(Statement::Let(name, node));
            let read = |local| Box::new(Node::read(Operand::Local(local)));
            let (length, inverse) = (body.locals[length], body.locals[inverse]);
            let root = Node::Method { receiver: read(name), method: Method::Sqrt };
            let reciprocal = Node::Quotient(Box::new(Node::Literal(1.0)), read(length));
            for (local, value) in [(length, root), (inverse, reciprocal)] {
                body.counts += value.counts();
                body.program.statements.push(Statement::Let(local, value));
            }
        }
        Ok(body)
    }

    /// The outputs: shared ones bound first, then the entries (or the scalar), mapped to the
    /// model's coordinates by `map` if given (every output then gets a `let`, because the
    /// map reads it more than once).
    fn returned(
        &mut self,
        function: &Function<'_>,
        map: Option<CoordinateMap<'_>>,
    ) -> Result<(), EmitError> {
        let mut uses = vec![0usize; self.distinct.len()];
        let mut first_position = vec![0usize; self.distinct.len()];
        for (position, sign) in self.signs.iter().enumerate() {
            if let Some((_, i)) = *sign {
                if uses[i] == 0 {
                    first_position[i] = position;
                }
                uses[i] += 1;
            }
        }
        let mut values = Vec::with_capacity(self.distinct.len());
        for i in 0..self.distinct.len() {
            let groups = self.distinct[i].1.clone();
            let place = self.place(function.shape, first_position[i]);
            let node = self.node(&groups, &place)?;
            // Counted once: a value used twice is bound, and a trivial one costs nothing.
            self.counts += node.counts();
            if (uses[i] > 1 || map.is_some()) && !node.is_trivial() {
                let base = entry_name(function.shape, first_position[i]);
                values.push(Value::Unbound { base, node });
            } else {
                values.push(Value::Bound(node));
            }
        }
        let mut outputs = Outputs {
            names: &mut self.names,
            program: &mut self.program,
            counts: &mut self.counts,
            deferred: &mut self.deferred,
            values,
            signs: &self.signs,
        };
        let entries = match map {
            Some(map) => mapped(function.shape, &mut outputs, map),
            None => outputs.all(0..self.signs.len()),
        };
        self.deferred.flush(&mut self.program);
        self.program.outputs = entries;
        Ok(())
    }

    /// Where the output at `position` is, as the name of a coefficient first read there
    /// (`k_mm_3_4`) and in words (`mass_matrix[3][4]`).
    fn place(&self, shape: Shape, position: usize) -> Place {
        let path = &self.path;
        let cell = |columns: usize| {
            let (row, column) = (position / columns.max(1), position % columns.max(1));
            (format!("_{row}_{column}"), format!("`{path}[{row}][{column}]`"))
        };
        let (label, description) = match shape {
            Shape::Scalar => (String::new(), format!("`{path}`")),
            Shape::Vector(_) => (format!("_{position}"), format!("`{path}[{position}]`")),
            Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
                cell(shape.rows_and_columns().1)
            }
            Shape::System { rows, columns } if position < rows * columns => cell(columns),
            Shape::System { rows, columns } => {
                let entry = position - rows * columns;
                (format!("_rhs_{entry}"), format!("the right-hand side of `{path}`, entry {entry}"))
            }
        };
        Place { name: format!("{}{label}", self.stem), description }
    }

    /// Σ over monomials m · Σ ±K·t: a distinct output or a step, read at `place`.
    fn node(&mut self, groups: &[Group], place: &Place) -> Result<Node, EmitError> {
        let mut terms: Vec<(bool, Node)> = Vec::new();
        for (monomial, items) in groups {
            // Each item is ±(coefficient field)·(trig value), either factor possibly absent.
            let mut inner: Vec<(bool, Vec<Node>)> = Vec::with_capacity(items.len());
            for (trig, coefficient) in items {
                let (mut negative, coefficient) =
                    self.context.coefficients.intern(coefficient, place, trig);
                let mut factors = Vec::with_capacity(2);
                if let Coefficient::Field(field) = coefficient {
                    factors.push(Node::read(field));
                }
                if trig != &Trig::One {
                    let (negated, value) = self.trig.get(trig).copied().ok_or_else(|| {
                        EmitError::UnsupportedAngle {
                            function: self.path.clone(),
                            angle: format!("{trig:?}"),
                        }
                    })?;
                    negative ^= negated;
                    factors.push(Node::read(Operand::Local(value)));
                }
                inner.push((negative, factors));
            }
            if monomial.is_one() {
                terms.extend(inner.into_iter().map(|(negative, f)| (negative, Node::product(f))));
                continue;
            }
            let rates = match self.monomials.get(monomial) {
                Some(name) => Node::read(Operand::Local(*name)),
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

/// A distinct output's value: its expression until a `let` binds it, then the `let`'s read
/// (or the expression itself, if trivial or read once).
enum Value {
    Unbound { base: String, node: Node },
    Bound(Node),
}

/// The outputs of a function as its last statements read them. Each distinct value gets its
/// `let` when it is first read, so that the coordinate map, which reads the mass matrix's
/// entries one row of the lower triangle after another, finds each computed just before.
struct Outputs<'b> {
    names: &'b mut LocalNames,
    program: &'b mut Program,
    counts: &'b mut Counts,
    /// The steps, bound as the outputs' `let`s first read them.
    deferred: &'b mut Deferred,
    values: Vec<Value>,
    /// Per output: whether it enters negated and which distinct value it is (none for 0).
    signs: &'b [Option<(bool, usize)>],
}

impl Outputs<'_> {
    /// The output at `position`, its value bound first if this is its first read.
    fn read(&mut self, position: usize) -> Node {
        let Some((negative, i)) = self.signs[position] else { return Node::Literal(0.0) };
        let value = match &self.values[i] {
            Value::Bound(value) => value.clone(),
            Value::Unbound { base, node } => {
                // Counted when it was built, as every distinct value is.
                let (base, node) = (base.clone(), node.clone());
                let read = self.push_let(&base, node);
                self.values[i] = Value::Bound(read.clone());
                read
            }
        };
        // A sign is distributed into a sum rather than written before parentheses.
        Node::sum(vec![(negative, value)])
    }

    fn all(&mut self, positions: std::ops::Range<usize>) -> Vec<Node> {
        positions.map(|position| self.read(position)).collect()
    }

    /// The first n × n outputs, a symmetric matrix given row by row, bound one row of its
    /// lower triangle after another. An entry of M from composite bodies reads the deeper
    /// coordinate's moment and coupling and the other's pivot; in the lower triangle the
    /// deeper coordinate is the row's, so a row's entries share theirs (kept in registers)
    /// and are stored next to each other.
    fn by_lower_rows(&mut self, n: usize) -> Vec<Node> {
        for row in (0..n).rev() {
            for column in 0..=row {
                self.read(row * n + column);
            }
        }
        self.all(0..n * n)
    }

    /// A sum of the map bound to a new `let`, counted.
    fn bind(&mut self, base: String, node: Node) -> Node {
        *self.counts += node.counts();
        self.push_let(&base, node)
    }

    /// `let <fresh name after base> = node;`, read back.
    fn push_let(&mut self, base: &str, node: Node) -> Node {
        self.deferred.require(&node, self.program);
        let name = fresh(self.program, self.names, base);
        self.program.statements.push(Statement::Let(name, node));
        Node::read(Operand::Local(name))
    }
}

/// The first n × n outputs as a square matrix given row by row, for the matrix map.
struct Square<'o, 'b> {
    outputs: &'o mut Outputs<'b>,
    n: usize,
}

impl MatrixSource for Square<'_, '_> {
    fn entry(&mut self, row: usize, column: usize) -> Node {
        self.outputs.read(row * self.n + column)
    }

    fn bind(&mut self, base: String, node: Node) -> Node {
        self.outputs.bind(base, node)
    }
}

/// The entries of a matrix, vector or system in p mapped to the model's coordinates.
fn mapped(shape: Shape, outputs: &mut Outputs<'_>, map: CoordinateMap<'_>) -> Vec<Node> {
    let count = outputs.signs.len();
    match shape {
        Shape::Scalar => outputs.all(0..count),
        Shape::Vector(_) => {
            let entries = outputs.all(0..count);
            map.vector(entries, &mut |base, node| outputs.bind(base, node))
        }
        Shape::Matrix(n, _) if !map.maps_matrix => outputs.by_lower_rows(n),
        Shape::Matrix(n, _) => map.matrix(n, &mut Square { outputs, n }),
        Shape::System { rows, .. } => {
            // The right-hand side first: a bias written as a Newton–Euler sweep has read its
            // sweep's values before the matrix's entries are computed, rather than holding
            // them to the end (the 20-link relative chain's M and h took 637–675 ns with the
            // matrix first, 590–597 ns with the bias first).
            let rhs = outputs.all(rows * rows..count);
            let rhs = map.vector(rhs, &mut |base, node| outputs.bind(base, node));
            let mut mapped = if map.maps_matrix {
                map.matrix(rows, &mut Square { outputs, n: rows })
            } else {
                outputs.by_lower_rows(rows)
            };
            mapped.extend(rhs);
            mapped
        }
        Shape::Jacobians { n, .. } => {
            let entries = outputs.all(0..count);
            let mut bind = |base, node| outputs.bind(base, node);
            let mut mapped = Vec::with_capacity(entries.len());
            let mut rest = entries;
            while !rest.is_empty() {
                let tail = rest.split_off((n * n).min(rest.len()));
                mapped.extend(map.jacobian(n, rest, &mut bind));
                rest = tail;
            }
            mapped
        }
        Shape::Forces { n, columns } => {
            let entries = outputs.all(0..count);
            map.forces(n, columns, entries, &mut |base, node| outputs.bind(base, node))
        }
    }
}

impl Context<'_> {
    /// Every atom of a run-time monomial must be an argument of the function or a step's
    /// symbol, with a positive power.
    fn check_monomial(
        &self,
        monomial: &Monomial,
        function: &Function<'_>,
        locals: &BTreeMap<SymbolId, Local>,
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
    fn monomial_product(&self, monomial: &Monomial, locals: &BTreeMap<SymbolId, Local>) -> Node {
        let mut factors = Vec::new();
        for &(atom, exponent) in monomial.factors() {
            let factor = match (self.variables.get(&atom), locals.get(&atom)) {
                (Some(&(array, index)), _) => Node::read(Operand::Input(array, index)),
                (None, Some(name)) => Node::read(Operand::Local(*name)),
                (None, None) => continue,
            };
            for _ in 0..exponent {
                factors.push(factor.clone());
            }
        }
        Node::product(factors)
    }

    /// `phi1`, `phi1_dot`, `phi1_ddot`: the name of element `index` of `array` (a
    /// coordinate, its rate, its acceleration), as the model's expressions spell them.
    fn input_name(&self, array: Array, index: usize) -> String {
        let coordinate = self.symbols.coordinates.get(index);
        let name = coordinate.and_then(|&q| self.symbols.symbols.name(q)).unwrap_or("q");
        match array {
            Array::Q => name.to_string(),
            Array::Qd => format!("{name}_dot"),
            Array::Qdd => format!("{name}_ddot"),
        }
    }

    /// `phi1_dot_phi2_dot`, `phi1_dot_sq`: the name of a monomial's `let`.
    fn monomial_name(
        &self,
        monomial: &Monomial,
        locals: &BTreeMap<SymbolId, Local>,
        program: &Program,
    ) -> String {
        let mut parts = Vec::new();
        for &(atom, exponent) in monomial.factors() {
            let part = match (self.variables.get(&atom), locals.get(&atom)) {
                (Some(&(array, index)), _) => self.input_name(array, index),
                (None, Some(name)) => program.name(*name).to_string(),
                (None, None) => continue,
            };
            parts.push(match exponent {
                1 => part,
                2 => format!("{part}_sq"),
                _ => format!("{part}_pow{exponent}"),
            });
        }
        parts.join("_")
    }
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
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            let columns = shape.rows_and_columns().1.max(1);
            format!("e_{}_{}", position / columns, position % columns)
        }
        Shape::System { rows, columns } if position >= rows * columns => {
            format!("b_{}", position - rows * columns)
        }
        Shape::System { columns, .. } => {
            format!("a_{}_{}", position / columns.max(1), position % columns.max(1))
        }
    }
}
