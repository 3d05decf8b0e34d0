//! Compiled models: the one adapter ([`Compiled`]) between a generated module and the
//! [`Model`] interface.
//!
//! The emitter writes, into every generated module, an implementation of [`Equations`]: the
//! module's static description, how its parameters are computed, and one `evaluate` that
//! maps each [`Function`] to the generated function over fixed-size arrays. Everything else
//! (the parameters by name or handle, their changes and validation, length checks, the
//! conversion to slices) is here, once, generic over the module: [`Params`] and
//! [`Compiled`].

use std::marker::PhantomData;

use crate::call::Call;
use crate::error::ModelError;
use crate::function::{Backend, Function};
use crate::handle::ParameterId;
use crate::info::ModelInfo;
use crate::model::Model;

/// What a generated module provides (implemented by generated code).
pub trait Equations: Send + Sync + Sized + 'static {
    /// `[f64; G]`: the given parameters, in model order.
    type Given: Copy + AsRef<[f64]> + for<'a> TryFrom<&'a [f64]> + Send + Sync + 'static;
    /// `[f64; P]`: every parameter, given and derived, in model order.
    type Values: Copy + AsRef<[f64]> + Send + Sync + 'static;
    /// The module's `Precomputed`: everything its functions read, computed once from the
    /// given parameters.
    type Precomputed: Copy + PartialEq + std::fmt::Debug + Send + Sync + 'static;
    /// `[f64; N]`: coordinates, rates or accelerations.
    type State: Copy + for<'a> TryFrom<&'a [f64]>;

    /// A state of zeros, for the arrays a function does not read.
    const ZERO: Self::State;

    /// The module's description.
    fn info() -> &'static ModelInfo;
    /// The model file's values of the given parameters ([`file_values`]).
    fn given() -> Self::Given;
    /// Every parameter's value and what the functions read, from the given values.
    fn precompute(given: &Self::Given) -> (Self::Values, Self::Precomputed);
    /// Whether every field of `Precomputed` is a finite number.
    fn is_finite(precomputed: &Self::Precomputed) -> bool;
    /// The quantities of [`ModelInfo::quantities`].
    fn quantities(params: &Params<Self>) -> impl Values;
    /// Writes `function` at (q, q̇, q̈) into `call`; `false` if the module has no such
    /// function (a phase without a closed form has no reactions).
    fn evaluate(
        function: Function,
        params: &Params<Self>,
        state: [&Self::State; 3],
        call: Call<'_>,
    ) -> bool;

    /// Writes `function` at up to [`LANES`](crate::lanes::LANES) states at once into `out`
    /// (each state's output in turn), from `states` (each array's `count` states one after
    /// another), with the module's `*_lanes` function compiled for what `wide` says the
    /// processor has; `false` if it has none for `function`.
    fn evaluate_lanes(
        _wide: crate::lanes::Wide,
        _function: Function,
        _params: &Params<Self>,
        _states: [&[f64]; 3],
        _count: usize,
        _out: &mut [f64],
    ) -> bool {
        false
    }
}

/// The parameters of a generated module: the given values, every parameter's value and
/// what the module's functions read (which a `Params` dereferences to), always consistent
/// and valid by the rules of [`crate::parameters::validate`].
///
/// Parameters are looked up by name or [`ParameterId`] in the module's description, so a
/// generated module spells each name once, in its `INFO`.
pub struct Params<E: Equations> {
    given: E::Given,
    values: E::Values,
    precomputed: E::Precomputed,
    quantities: Vec<f64>,
}

impl<E: Equations> Params<E> {
    /// The parameters for these given values (in model order); an error if one is not
    /// finite or makes a mass, a length or a quantity unphysical.
    pub fn new(given: &E::Given) -> Result<Self, ModelError> {
        let params = Self::computed(*given);
        params.validate()?;
        Ok(params)
    }

    /// Everything computed from `given`, not yet validated.
    fn computed(given: E::Given) -> Self {
        let (values, precomputed) = E::precompute(&given);
        let mut params = Params { given, values, precomputed, quantities: Vec::new() };
        let quantities: Vec<f64> = E::quantities(&params).slices().concat();
        params.quantities = quantities;
        params
    }

    fn validate(&self) -> Result<(), ModelError> {
        let finite = E::is_finite(&self.precomputed);
        crate::parameters::validate(E::info(), self.values(), &self.quantities, finite)
    }

    /// The given values, in model order.
    pub fn given(&self) -> &[f64] {
        self.given.as_ref()
    }

    /// Every parameter's value, given and derived, in model order.
    pub fn values(&self) -> &[f64] {
        self.values.as_ref()
    }

    /// The quantities of [`ModelInfo::quantities`], in order.
    pub fn quantities(&self) -> &[f64] {
        &self.quantities
    }

    /// What the module's functions read.
    pub fn precomputed(&self) -> &E::Precomputed {
        &self.precomputed
    }

    /// The value of parameter `id`, given or derived.
    pub fn parameter(&self, id: ParameterId) -> Result<f64, ModelError> {
        E::info().parameter_info(id)?;
        Ok(self.values()[id.index()])
    }

    /// The value of the parameter called `name`, given or derived.
    pub fn get(&self, name: &str) -> Result<f64, ModelError> {
        self.parameter(E::info().parameter(name)?)
    }

    /// Sets the given parameter called `name`; see [`Params::set_parameters`].
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        self.set_parameters(&[(E::info().parameter(name)?, value)])
    }

    /// Sets given parameters and recomputes the rest. The change is refused, and the
    /// parameters left as they were, if it names a derived parameter or a value is not
    /// finite or makes a mass, a length or a quantity unphysical.
    pub fn set_parameters(&mut self, changes: &[(ParameterId, f64)]) -> Result<(), ModelError> {
        let info = E::info();
        let given = crate::parameters::changed_given(info, self.given(), changes)?;
        let Ok(given) = E::Given::try_from(given.as_slice()) else {
            return Err(ModelError::WrongLength {
                model: info.name.to_string(),
                what: "the given parameters",
                expected: self.given().len(),
                found: given.len(),
            });
        };
        let changed = Self::computed(given);
        changed.validate()?;
        *self = changed;
        Ok(())
    }
}

impl<E: Equations> Default for Params<E> {
    /// The model file's values (which the loader has checked).
    fn default() -> Self {
        Params::computed(E::given())
    }
}

impl<E: Equations> Clone for Params<E> {
    fn clone(&self) -> Self {
        Params {
            given: self.given,
            values: self.values,
            precomputed: self.precomputed,
            quantities: self.quantities.clone(),
        }
    }
}

impl<E: Equations> PartialEq for Params<E> {
    fn eq(&self, other: &Self) -> bool {
        self.given() == other.given() && self.precomputed == other.precomputed
    }
}

impl<E: Equations> std::fmt::Debug for Params<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Params")
            .field("model", &E::info().name)
            .field("values", &self.values())
            .field("precomputed", &self.precomputed)
            .finish()
    }
}

/// A generated function reads the fields of `Precomputed` through the `Params` it takes
/// (`p.k_mm_0_1`).
impl<E: Equations> std::ops::Deref for Params<E> {
    type Target = E::Precomputed;

    fn deref(&self) -> &E::Precomputed {
        &self.precomputed
    }
}

/// What a generated function returns: its entries row by row, as one or two slices (a
/// system's matrix, then its right-hand side), of `f64` for one state or of
/// [`Lanes`](crate::lanes::Lanes) for a `*_lanes` function's states.
pub trait Values<T = f64> {
    fn slices(&self) -> [&[T]; 2];
}

impl Values for f64 {
    fn slices(&self) -> [&[f64]; 2] {
        [std::slice::from_ref(self), &[]]
    }
}

impl<T, const N: usize> Values<T> for [T; N] {
    fn slices(&self) -> [&[T]; 2] {
        [self, &[]]
    }
}

impl<T, const R: usize, const C: usize> Values<T> for [[T; C]; R] {
    fn slices(&self) -> [&[T]; 2] {
        [self.as_flattened(), &[]]
    }
}

impl<T, const R: usize, const C: usize> Values<T> for ([[T; C]; R], [T; R]) {
    fn slices(&self) -> [&[T]; 2] {
        [self.0.as_flattened(), &self.1]
    }
}

impl Call<'_> {
    /// Writes a generated function's result.
    pub fn write_values(self, values: &impl Values) {
        self.write_slices(values.slices())
    }
}

/// The model file's values of the given parameters of `info`, as a generated module's array
/// (`Params::default()` computes from it).
pub fn file_values<const G: usize>(info: &ModelInfo) -> [f64; G] {
    let mut values = [0.0; G];
    for (slot, value) in values.iter_mut().zip(info.file_values()) {
        *slot = value;
    }
    values
}

/// A generated module behind the [`Model`] interface, with its parameters.
pub struct Compiled<E: Equations> {
    params: Params<E>,
    equations: PhantomData<E>,
}

impl<E: Equations> Default for Compiled<E> {
    /// The model with its file's parameter values.
    fn default() -> Self {
        Compiled { params: Params::default(), equations: PhantomData }
    }
}

impl<E: Equations> Clone for Compiled<E> {
    fn clone(&self) -> Self {
        Compiled { params: self.params.clone(), equations: PhantomData }
    }
}

impl<E: Equations> Compiled<E> {
    pub fn new() -> Self {
        Self::default()
    }

    /// The parameters the generated functions read (to call them directly).
    pub fn params(&self) -> &Params<E> {
        &self.params
    }
}

impl<E: Equations> Model for Compiled<E> {
    fn info(&self) -> &ModelInfo {
        E::info()
    }

    fn backend(&self) -> Backend {
        Backend::Compiled
    }

    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }

    fn parameter_values(&self) -> &[f64] {
        self.params.values()
    }

    fn quantities(&self) -> &[f64] {
        self.params.quantities()
    }

    fn set_parameters(&mut self, changes: &[(ParameterId, f64)]) -> Result<(), ModelError> {
        self.params.set_parameters(changes)
    }

    fn evaluate(&self, call: Call<'_>) -> Result<(), ModelError> {
        let function = call.function();
        let state = |values: &[f64]| {
            if values.is_empty() { Some(E::ZERO) } else { E::State::try_from(values).ok() }
        };
        let [q, qd, qdd] = call.state();
        let missing = || ModelError::NoFunction {
            model: E::info().name.to_string(),
            function: function.name(),
        };
        let (Some(q), Some(qd), Some(qdd)) = (state(q), state(qd), state(qdd)) else {
            return Err(missing());
        };
        if E::evaluate(function, &self.params, [&q, &qd, &qdd], call) {
            Ok(())
        } else {
            Err(missing())
        }
    }

    /// Runs of [`LANES`](crate::lanes::LANES) states through the module's lanes version of
    /// `function`, where it has one and the processor runs lanes; else state by state.
    fn evaluate_states(
        &self,
        function: Function,
        count: usize,
        states: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let n = E::info().coordinates.len();
        // Whether the module has a lanes version depends on the function alone, so a `false`
        // comes at the first run, before anything is written.
        let has_lanes = crate::lanes::Wide::detect().is_some_and(|wide| {
            crate::lanes::runs(count, n, states, &mut *out).all(|(in_run, part, run_out)| {
                E::evaluate_lanes(wide, function, &self.params, part, in_run, run_out)
            })
        });
        if has_lanes {
            Ok(())
        } else {
            crate::model::state_by_state(self, function, count, states, out)
        }
    }
}
