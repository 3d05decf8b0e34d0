//! Programs lowered to register instructions ([`Code`]): every tree of a statement becomes
//! instructions in the order Rust evaluates the printed expression (sums and products from
//! left to right), so the interpreter computes exactly what the compiled code computes; then
//! [`schedule`] groups them into runs.

use std::collections::BTreeMap;

use super::machine::{Code, Instruction, Kind, Source};
use super::schedule::schedule;
use crate::ir::{Array, Local, Method, Node, Operand, ParamsIr, Program, Statement};
use crate::mechanics::absolute_angles::AngleStep;

/// How operands become registers: where the coefficients are, and the change to absolute
/// angles.
pub(crate) struct Layout<'a> {
    /// The `Params` place of coefficient 0 (the number of parameters).
    pub(crate) coefficients: usize,
    /// The coordinates' number.
    pub(crate) n: usize,
    pub(crate) steps: &'a [AngleStep],
}

/// `program`, after mapping `prologue` to absolute coordinates (for a function that the
/// compiled code evaluates in absolute angles by calling it with mapped arrays).
pub(crate) fn lower(program: &Program, prologue: &[Array], layout: &Layout<'_>) -> Code {
    let mut lowering = Lowering::new(program, layout);
    for &array in prologue {
        lowering.absolute_angles(array);
    }
    lowering.finish(program)
}

/// The parameters' program, its given locals loaded from the given values.
pub(crate) fn lower_params(params: &ParamsIr, layout: &Layout<'_>) -> Code {
    let mut lowering = Lowering::new(&params.program, layout);
    for (place, &local) in params.given.iter().enumerate() {
        let register = lowering.load(Source::Given(place as u32));
        lowering.bind(local, register);
    }
    lowering.finish(&params.program)
}

impl<'l, 'a> Lowering<'l, 'a> {
    fn new(program: &Program, layout: &'l Layout<'a>) -> Self {
        Lowering {
            layout,
            code: Code::default(),
            instructions: Vec::new(),
            operands: BTreeMap::new(),
            constants: BTreeMap::new(),
            locals: vec![0; program.locals.len()],
        }
    }

    /// The statements and outputs of `program`.
    fn finish(mut self, program: &Program) -> Code {
        for statement in &program.statements {
            self.statement(statement);
        }
        let outputs: Vec<u32> = program.outputs.iter().map(|output| self.node(output)).collect();
        self.code.outputs = outputs;
        self.code.runs = schedule(&self.instructions);
        self.code
    }
}

struct Lowering<'l, 'a> {
    layout: &'l Layout<'a>,
    code: Code,
    /// The instructions in the order Rust evaluates the printed expressions, before
    /// [`schedule`] groups them.
    instructions: Vec<Instruction>,
    /// The register of each operand read so far.
    operands: BTreeMap<Operand, u32>,
    /// Constants by their bits.
    constants: BTreeMap<u64, u32>,
    /// The register of each local.
    locals: Vec<u32>,
}

impl Lowering<'_, '_> {
    fn fresh(&mut self) -> u32 {
        self.code.registers += 1;
        (self.code.registers - 1) as u32
    }

    fn load(&mut self, source: Source) -> u32 {
        let register = self.fresh();
        self.code.loads.push((register, source));
        register
    }

    fn emit(&mut self, instruction: impl FnOnce(u32) -> Instruction) -> u32 {
        let out = self.fresh();
        self.instructions.push(instruction(out));
        out
    }

    fn statement(&mut self, statement: &Statement) {
        match statement {
            Statement::Let(local, value) => {
                let register = self.node(value);
                self.bind(*local, register);
            }
            Statement::SinCos { angle, sin, cos } => {
                let a = self.node(angle);
                match (sin, cos) {
                    (Some(s), Some(c)) => {
                        let (sin, cos) = (self.fresh(), self.fresh());
                        self.instructions.push(Instruction::sin_cos(sin, cos, a));
                        self.bind(*s, sin);
                        self.bind(*c, cos);
                    }
                    (Some(s), None) => {
                        let sin = self.emit(|out| Instruction::unary(Kind::Sin, out, a));
                        self.bind(*s, sin);
                    }
                    (None, Some(c)) => {
                        let cos = self.emit(|out| Instruction::unary(Kind::Cos, out, a));
                        self.bind(*c, cos);
                    }
                    (None, None) => {}
                }
            }
            Statement::SinCosBatch(angles) => {
                let values: Vec<u32> =
                    angles.iter().map(|(angle, _, _)| self.node(angle)).collect();
                let count = values.len() as u32;
                let start = self.code.registers as u32;
                self.code.registers += 3 * values.len();
                for (lane, a) in values.into_iter().enumerate() {
                    let out = start + lane as u32;
                    self.instructions.push(Instruction::unary(Kind::Copy, out, a));
                }
                self.instructions.push(Instruction::sin_cos_batch(start, count));
                for (lane, (_, sin, cos)) in angles.iter().enumerate() {
                    if let Some(sin) = sin {
                        self.bind(*sin, start + count + lane as u32);
                    }
                    if let Some(cos) = cos {
                        self.bind(*cos, start + 2 * count + lane as u32);
                    }
                }
            }
            Statement::AbsoluteAngles(array) => self.absolute_angles(*array),
        }
    }

    fn bind(&mut self, local: Local, register: u32) {
        self.locals[local.0 as usize] = register;
    }

    /// From here on `array` reads p = A·q: its elements are copied to new registers and
    /// mapped there step by step, as `absolute_angles::angles` does.
    fn absolute_angles(&mut self, array: Array) {
        let theta: Vec<u32> = (0..self.layout.n)
            .map(|k| self.load(Source::State(array.index() as u8, k as u32)))
            .collect();
        for step in self.layout.steps {
            let j = theta[step.coordinate];
            let instruction = match (step.parent.map(|parent| theta[parent]), step.negated) {
                (Some(parent), false) => Instruction::binary(Kind::Add, j, j, parent),
                (Some(parent), true) => Instruction::binary(Kind::Sub, j, parent, j),
                (None, true) => Instruction::unary(Kind::Neg, j, j),
                (None, false) => continue,
            };
            self.instructions.push(instruction);
        }
        for (k, register) in theta.into_iter().enumerate() {
            self.operands.insert(Operand::Input(array, k), register);
        }
    }

    fn operand(&mut self, operand: Operand) -> u32 {
        if let Some(&register) = self.operands.get(&operand) {
            return register;
        }
        let source = match operand {
            Operand::Local(local) => return self.locals[local.0 as usize],
            Operand::Parameter(index) => Source::Params(index as u32),
            Operand::Coefficient(number) => {
                Source::Params((self.layout.coefficients + number) as u32)
            }
            Operand::Input(array, index) => Source::State(array.index() as u8, index as u32),
            Operand::Pi => Source::Constant(std::f64::consts::PI),
        };
        let register = self.load(source);
        self.operands.insert(operand, register);
        register
    }

    fn constant(&mut self, value: f64) -> u32 {
        if let Some(&register) = self.constants.get(&value.to_bits()) {
            return register;
        }
        let register = self.load(Source::Constant(value));
        self.constants.insert(value.to_bits(), register);
        register
    }

    /// The register holding the tree's value.
    fn node(&mut self, node: &Node) -> u32 {
        match node {
            Node::Literal(value) => self.constant(*value),
            Node::Read(operand) => self.operand(*operand),
            Node::Sum(terms) => {
                let mut terms = terms.iter();
                let Some((negative, first)) = terms.next() else { return self.constant(0.0) };
                let first = self.node(first);
                let mut sum = if *negative {
                    self.emit(|out| Instruction::unary(Kind::Neg, out, first))
                } else {
                    first
                };
                for (negative, term) in terms {
                    let b = self.node(term);
                    let a = sum;
                    sum = if *negative {
                        self.emit(|out| Instruction::binary(Kind::Sub, out, a, b))
                    } else {
                        self.emit(|out| Instruction::binary(Kind::Add, out, a, b))
                    };
                }
                sum
            }
            Node::Product(factors) => {
                let mut factors = factors.iter();
                let Some(first) = factors.next() else { return self.constant(1.0) };
                let mut product = self.node(first);
                for factor in factors {
                    let b = self.node(factor);
                    let a = product;
                    product = self.emit(|out| Instruction::binary(Kind::Mul, out, a, b));
                }
                product
            }
            Node::Quotient(numerator, denominator) => {
                let a = self.node(numerator);
                let b = self.node(denominator);
                self.emit(|out| Instruction::binary(Kind::Div, out, a, b))
            }
            Node::Negative(inner) => {
                let a = self.node(inner);
                self.emit(|out| Instruction::unary(Kind::Neg, out, a))
            }
            Node::Method { receiver, method } => {
                let a = self.node(receiver);
                match method {
                    Method::Sin => self.emit(|out| Instruction::unary(Kind::Sin, out, a)),
                    Method::Cos => self.emit(|out| Instruction::unary(Kind::Cos, out, a)),
                    Method::Sqrt => self.emit(|out| Instruction::unary(Kind::Sqrt, out, a)),
                    Method::Ln => self.emit(|out| Instruction::unary(Kind::Ln, out, a)),
                    Method::Powi(power) => {
                        let power = *power;
                        self.emit(|out| Instruction::powi(out, a, power))
                    }
                    Method::Powf(exponent) => {
                        let b = self.node(exponent);
                        self.emit(|out| Instruction::binary(Kind::Powf, out, a, b))
                    }
                }
            }
        }
    }
}
