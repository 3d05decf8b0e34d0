//! The interpreted backend: a model file with no compiled code, derived in-process and
//! evaluated numerically behind the runtime's [`Model`] interface.
//!
//! It runs the very instruction list the Rust printer prints (`ir`: shared
//! subexpressions bound once, one kernel call for the sines and cosines of a function's
//! angles), lowered to register instructions (`lower`), grouped into runs of one kind
//! (`schedule`) that a small machine executes (`machine`), each register computed as the
//! compiled code computes it. The two backends cannot drift
//! apart: they share the programs, the description and the parameter rules.

mod lower;
mod machine;
mod schedule;

use std::sync::Arc;

use exo_interface::{
    Backend, Call, FREE_FUNCTIONS, Function, Model, ModelError, ModelInfo, PHASE_FUNCTIONS,
    ParameterId,
};
use exo_model_spec::Model as ModelFile;

use crate::compile;
use crate::ir::{Body, DynamicsIr, FunctionIr, ModuleIr};
use crate::mechanics::Derivation;
use lower::{Layout, lower, lower_params};
use machine::{Code, Inputs};

/// Why a model file cannot be interpreted: the pipeline's error.
pub use crate::compile::CompileError as InterpretError;

/// A model evaluated by the interpreter, with its parameters.
#[derive(Debug, Clone)]
pub struct Interpreted {
    info: ModelInfo,
    code: Arc<Codes>,
    given: Vec<f64>,
    /// Every `Params` field: the parameters in model order, then the coefficients.
    params: Vec<f64>,
    quantities: Vec<f64>,
}

/// Every function's lowered program.
#[derive(Debug)]
struct Codes {
    params: Code,
    quantities: Code,
    /// In the order of [`FREE_FUNCTIONS`].
    free: Vec<Option<Code>>,
    /// Per phase, in the order of [`PHASE_FUNCTIONS`] (reactions and torques only with a
    /// closed form).
    phases: Vec<Vec<Option<Code>>>,
    parameters: usize,
}

impl Interpreted {
    /// The program of `function`, or the error that the model has none.
    fn code_of(&self, function: Function) -> Result<&Code, ModelError> {
        self.code.of(function).ok_or_else(|| ModelError::NoFunction {
            model: self.info.name.to_string(),
            function: function.name(),
        })
    }

    /// Derives `model` and prepares its programs, with the file's parameter values.
    pub fn new(model: &ModelFile) -> Result<Interpreted, InterpretError> {
        compile::interpreted(model)
    }

    /// [`Interpreted::new`] for a model already derived.
    pub fn from_derivation(
        model: &ModelFile,
        derivation: &Derivation,
    ) -> Result<Interpreted, InterpretError> {
        Ok(Interpreted::from_ir(crate::lower::module(model, derivation)?))
    }

    /// The interpreter of a module's instruction list, with the file's parameter values.
    pub(crate) fn from_ir(ir: ModuleIr) -> Interpreted {
        let given = ir.info.file_values();
        let code = Arc::new(Codes::new(&ir));
        let mut interpreted = Interpreted {
            info: ir.info,
            code,
            given: Vec::new(),
            params: Vec::new(),
            quantities: Vec::new(),
        };
        let (params, quantities) = interpreted.computed(&given);
        (interpreted.given, interpreted.params, interpreted.quantities) =
            (given, params, quantities);
        interpreted
    }

    /// `Params` and the quantities for these given values.
    fn computed(&self, given: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let inputs = Inputs { params: &[], given, state: [&[], &[], &[]] };
        let params: Vec<f64> = self.code.params.run(inputs, |outputs| outputs.to_vec());
        let inputs = Inputs { params: &params, given, state: [&[], &[], &[]] };
        let quantities = self.code.quantities.run(inputs, |outputs| outputs.to_vec());
        (params, quantities)
    }
}

impl Codes {
    fn new(ir: &ModuleIr) -> Codes {
        let info = &ir.info;
        let layout = Layout {
            coefficients: info.parameters.len(),
            n: info.coordinates.len(),
            steps: ir.dynamics.steps(),
        };
        // An energy of a relative-angle model runs the absolute-angle program on the mapped
        // state; every other function runs its own program.
        let program = |key: Function, function: &FunctionIr| match (&function.body, &ir.dynamics) {
            (Body::Program(program), _) => Some(lower(program, &[], &layout)),
            (Body::InAbsoluteAngles, DynamicsIr::InAbsoluteAngles(absolute)) => {
                match absolute.inner.get(key) {
                    Some(FunctionIr { body: Body::Program(program), .. }) => {
                        Some(lower(program, function.arrays, &layout))
                    }
                    _ => None,
                }
            }
            (Body::InAbsoluteAngles, DynamicsIr::Direct(_)) => None,
        };
        let free = FREE_FUNCTIONS
            .iter()
            .map(|&key| ir.free_function(key).and_then(|function| program(key, function)))
            .collect();
        let phases = ir
            .phases
            .iter()
            .enumerate()
            .map(|(index, phase)| {
                let phase_id = exo_interface::PhaseId::new(index);
                PHASE_FUNCTIONS
                    .iter()
                    .map(|&kind| {
                        let function = phase.functions.get(kind)?;
                        program(Function::Phase(phase_id, kind), function)
                    })
                    .collect()
            })
            .collect();
        Codes {
            params: lower_params(&ir.params, &layout),
            quantities: lower(&ir.quantities, &[], &layout),
            free,
            phases,
            parameters: info.parameters.len(),
        }
    }

    fn of(&self, function: Function) -> Option<&Code> {
        match function {
            Function::Phase(phase, kind) => {
                let place = PHASE_FUNCTIONS.iter().position(|k| *k == kind)?;
                self.phases.get(phase.index())?.get(place)?.as_ref()
            }
            free => {
                let place = FREE_FUNCTIONS.iter().position(|f| *f == free)?;
                self.free.get(place)?.as_ref()
            }
        }
    }
}

impl Model for Interpreted {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn backend(&self) -> Backend {
        Backend::Interpreted
    }

    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }

    fn parameter_values(&self) -> &[f64] {
        &self.params[..self.code.parameters]
    }

    fn quantities(&self) -> &[f64] {
        &self.quantities
    }

    fn set_parameters(&mut self, changes: &[(ParameterId, f64)]) -> Result<(), ModelError> {
        let given = exo_interface::parameters::changed_given(&self.info, &self.given, changes)?;
        let (params, quantities) = self.computed(&given);
        let finite = params.iter().all(|value| value.is_finite());
        exo_interface::parameters::validate(
            &self.info,
            &params[..self.code.parameters],
            &quantities,
            finite,
        )?;
        (self.given, self.params, self.quantities) = (given, params, quantities);
        Ok(())
    }

    fn evaluate(&self, call: Call<'_>) -> Result<(), ModelError> {
        let function = call.function();
        let code = self.code_of(function)?;
        let inputs = Inputs { params: &self.params, given: &self.given, state: call.state() };
        code.run(inputs, |outputs| call.write_each(|k| outputs.entry(k)));
        Ok(())
    }

    /// [`LANES`](exo_interface::lanes::LANES) states per run of the program: each
    /// instruction is dispatched once for all of them.
    fn evaluate_states(
        &self,
        function: Function,
        count: usize,
        states: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let code = self.code_of(function)?;
        let n = self.info.coordinates.len();
        for (in_run, state, out) in exo_interface::lanes::runs(count, n, states, out) {
            let inputs = Inputs { params: &self.params, given: &self.given, state };
            code.run_lanes(inputs, in_run, out);
        }
        Ok(())
    }
}
