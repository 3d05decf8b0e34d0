//! Everything one generated module computes: the free-mechanism functions, the phases, how
//! the parameters and the precomputed coefficients are computed, the quantities that must
//! stay physical, and the model's description.

use exo_interface::{Function, ModelInfo};

use super::counts::Counts;
use super::function::{FunctionIr, Functions};
use super::operand::Local;
use super::phase::PhaseIr;
use super::program::Program;
use crate::mechanics::absolute_angles::AngleStep;

/// The submodule of the functions in absolute angles; it also prefixes their paths in
/// operation counts (`absolute_angles::mass_matrix`).
pub(crate) const ABSOLUTE_MODULE: &str = "absolute_angles";

/// Everything a generated module computes: what the Rust printer prints and the
/// interpreter runs.
#[derive(Debug, Clone)]
pub(crate) struct ModuleIr {
    /// The description both backends give (`INFO` of a generated module).
    pub(crate) info: ModelInfo,
    /// Mass matrix, biases, energies: in the model's coordinates, or (relative angles)
    /// evaluated in absolute ones.
    pub(crate) dynamics: DynamicsIr,
    /// `input_map`, `point_positions`, `point_velocities`, `spring_torques`.
    pub(crate) functions: Functions<Function>,
    pub(crate) phases: Vec<PhaseIr>,
    pub(crate) params: ParamsIr,
    /// The outputs of `physical_quantities(p)`: what must stay physical.
    pub(crate) quantities: Program,
    /// The precomputed coefficients, by number ([`super::Operand::Coefficient`]).
    pub(crate) coefficients: Vec<Coefficient>,
    /// Operation counts per function, in the order the functions were built.
    pub(crate) counts: Vec<(String, Counts)>,
}

/// The dynamics functions, evaluated in the model's coordinates or in absolute angles.
#[derive(Debug, Clone)]
pub(crate) enum DynamicsIr {
    Direct(Functions<Function>),
    InAbsoluteAngles(AbsoluteIr),
}

/// The functions of a model in relative angles: those in absolute angles p = A·q and those
/// of the same keys in the model's coordinates.
#[derive(Debug, Clone)]
pub(crate) struct AbsoluteIr {
    /// The change of coordinates p = A·q.
    pub(crate) steps: Vec<AngleStep>,
    /// The absolute-angle equations, in p.
    pub(crate) inner: Functions<Function>,
    /// The model module's functions of the same keys: the inner expressions with the state
    /// mapped to p and the result mapped back, or a call of the inner energy.
    pub(crate) wrappers: Functions<Function>,
    /// `x`, `link1_angle`, …: the absolute coordinates, for docs.
    pub(crate) coordinates: String,
}

/// How the parameters and coefficients are computed from the given values: the derived
/// parameters as `let`s in dependency order, then one output per parameter (model order) and
/// per coefficient (by number).
#[derive(Debug, Clone)]
pub(crate) struct ParamsIr {
    /// The local holding each given value, in the order of the given parameters.
    pub(crate) given: Vec<Local>,
    pub(crate) program: Program,
}

/// One precomputed coefficient: its field's name and what it is, for the field's doc.
#[derive(Debug, Clone)]
pub(crate) struct Coefficient {
    pub(crate) field: String,
    /// The coefficient's value in the parameters, as text.
    pub(crate) value: String,
    /// `mass_matrix[3][4]`: the first place that reads it.
    pub(crate) first_use: String,
}

impl DynamicsIr {
    /// The model module's dynamics functions (for absolute angles, the wrappers).
    pub(crate) fn functions(&self) -> &Functions<Function> {
        match self {
            DynamicsIr::Direct(functions) => functions,
            DynamicsIr::InAbsoluteAngles(absolute) => &absolute.wrappers,
        }
    }

    /// Adds the functions of `later` after these; `false` (and nothing added) if `later`
    /// was lowered in the other form.
    pub(crate) fn append(&mut self, later: DynamicsIr) -> bool {
        match (self, later) {
            (DynamicsIr::Direct(functions), DynamicsIr::Direct(more)) => functions.append(more),
            (DynamicsIr::InAbsoluteAngles(absolute), DynamicsIr::InAbsoluteAngles(more)) => {
                absolute.inner.append(more.inner);
                absolute.wrappers.append(more.wrappers);
            }
            _ => return false,
        }
        true
    }

    /// The change to absolute angles, if the dynamics are evaluated in them.
    pub(crate) fn steps(&self) -> &[AngleStep] {
        match self {
            DynamicsIr::Direct(_) => &[],
            DynamicsIr::InAbsoluteAngles(absolute) => &absolute.steps,
        }
    }
}

impl ModuleIr {
    /// The model module's function for `function` (not a phase's), if it has one.
    pub(crate) fn free_function(&self, function: Function) -> Option<&FunctionIr> {
        self.dynamics.functions().get(function).or_else(|| self.functions.get(function))
    }

    /// Every function of the model module, with its key, in printing order.
    pub(crate) fn free_functions(&self) -> impl Iterator<Item = (Function, &FunctionIr)> {
        self.dynamics.functions().iter().chain(self.functions.iter())
    }
}

/// The Rust printer's token types (identifiers, token streams) are neither `Send` nor `Sync`: this
/// does not compile if one finds its way into the instruction list.
const _: fn() = || {
    fn plain_data<T: Send + Sync + 'static>() {}
    plain_data::<ModuleIr>();
};
