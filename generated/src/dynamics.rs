//! Each generated module's `Model`: its `Given` and `Params` behind the runtime's
//! [`runtime::dynamics::Dynamics`] interface. The index of generated modules invokes
//! [`model_dynamics!`] inside every module with that model's phases, so that the same
//! hand-written glue serves every model file.

/// Defines `Model` in the invoking generated module and implements
/// [`runtime::dynamics::Dynamics`] for it. `phases` lists each phase's submodule with its
/// name in the model file; `closed` lists those with closed-form reactions.
#[macro_export]
macro_rules! model_dynamics {
    (phases: [$(($phase:ident, $phase_name:literal)),* $(,)?], closed: [$(($closed:ident, $closed_name:literal)),* $(,)?]) => {
        /// This model behind the runtime's `Dynamics` interface, with its parameters.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Model {
            given: Given,
            params: Params,
        }

        impl Default for Model {
            fn default() -> Self {
                let given = Given::default();
                Model { given, params: Params::from(given) }
            }
        }

        impl Model {
            /// The parameters the equations read.
            pub fn params(&self) -> &Params {
                &self.params
            }
        }

        impl $crate::runtime::dynamics::Dynamics for Model {
            fn name(&self) -> &'static str {
                NAME
            }
            fn source_sha256(&self) -> &'static str {
                SOURCE_SHA256
            }
            fn coordinates(&self) -> &'static [&'static str] {
                &COORDINATES
            }
            fn actuators(&self) -> &'static [&'static str] {
                &ACTUATORS
            }
            fn parameters(&self) -> &'static [&'static str] {
                &PARAMETERS
            }
            fn phases(&self) -> Vec<$crate::runtime::dynamics::PhaseInfo> {
                let closed: &[&str] = &[$($closed_name),*];
                vec![$($crate::runtime::dynamics::PhaseInfo {
                    name: $phase_name,
                    constraints: &$phase::CONSTRAINTS,
                    reactions: &$phase::REACTIONS,
                    columns: &$phase::COLUMNS,
                    closed_form: closed.contains(&$phase_name),
                }),*]
            }
            fn parameter(&self, name: &str) -> Option<f64> {
                self.params.get(name)
            }
            fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), $crate::runtime::dynamics::DynamicsError> {
                let mut given = self.given;
                given.set(name, value).map_err(|_| $crate::runtime::dynamics::DynamicsError::UnknownParameter { model: NAME, name: name.to_string() })?;
                let params = Params::from(given);
                if !params.is_finite() {
                    return Err($crate::runtime::dynamics::DynamicsError::NotFinite { model: NAME });
                }
                if let Some(name) = params.first_non_positive() {
                    return Err($crate::runtime::dynamics::DynamicsError::NonPositive { model: NAME, name });
                }
                self.given = given;
                self.params = params;
                Ok(())
            }
            fn mass_matrix(&self, q: &[f64]) -> Result<$crate::runtime::nalgebra::DMatrix<f64>, $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                Ok($crate::runtime::dynamics::matrix(&mass_matrix(&self.params, q)))
            }
            fn bias(&self, q: &[f64], qd: &[f64]) -> Result<$crate::runtime::nalgebra::DVector<f64>, $crate::runtime::dynamics::DynamicsError> {
                let (q, qd) = ($crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?, $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?);
                Ok($crate::runtime::nalgebra::DVector::from_row_slice(&bias(&self.params, q, qd)))
            }
            fn mass_matrix_and_bias(&self, q: &[f64], qd: &[f64]) -> Result<($crate::runtime::nalgebra::DMatrix<f64>, $crate::runtime::nalgebra::DVector<f64>), $crate::runtime::dynamics::DynamicsError> {
                let (q, qd) = ($crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?, $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?);
                let (mass, bias) = mass_matrix_and_bias(&self.params, q, qd);
                Ok(($crate::runtime::dynamics::matrix(&mass), $crate::runtime::nalgebra::DVector::from_row_slice(&bias)))
            }
            fn velocity_bias(&self, q: &[f64], qd: &[f64]) -> Result<$crate::runtime::nalgebra::DVector<f64>, $crate::runtime::dynamics::DynamicsError> {
                let (q, qd) = ($crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?, $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?);
                Ok($crate::runtime::nalgebra::DVector::from_row_slice(&velocity_bias(&self.params, q, qd)))
            }
            fn gravity_bias(&self, q: &[f64]) -> Result<$crate::runtime::nalgebra::DVector<f64>, $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                Ok($crate::runtime::nalgebra::DVector::from_row_slice(&gravity_bias(&self.params, q)))
            }
            fn input_map(&self, q: &[f64]) -> Result<$crate::runtime::nalgebra::DMatrix<f64>, $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                Ok($crate::runtime::dynamics::matrix(&input_map(&self.params, q)))
            }
            fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64, $crate::runtime::dynamics::DynamicsError> {
                let (q, qd) = ($crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?, $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?);
                Ok(kinetic_energy(&self.params, q, qd))
            }
            fn potential_energy(&self, q: &[f64]) -> Result<f64, $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                Ok(potential_energy(&self.params, q))
            }
            fn mixed_system(&self, phase: &str, q: &[f64], qd: &[f64]) -> Result<($crate::runtime::nalgebra::DMatrix<f64>, $crate::runtime::nalgebra::DVector<f64>), $crate::runtime::dynamics::DynamicsError> {
                let (q, qd) = ($crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?, $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?);
                match phase {
                    $($phase_name => {
                        let (a, b) = $phase::mixed_system(&self.params, q, qd);
                        Ok(($crate::runtime::dynamics::matrix(&a), $crate::runtime::nalgebra::DVector::from_row_slice(&b)))
                    })*
                    _ => Err(unknown_phase(phase)),
                }
            }
            fn closed_form(&self, phase: &str, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<($crate::runtime::nalgebra::DVector<f64>, $crate::runtime::nalgebra::DVector<f64>), $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                let qd = $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?;
                let qdd = $crate::runtime::dynamics::fixed::<N>(NAME, "qdd", qdd)?;
                // A model without closed-form phases reads none of them.
                let _ = (q, qd, qdd);
                match phase {
                    $($closed_name => Ok((
                        $crate::runtime::nalgebra::DVector::from_row_slice(&$closed::reactions(&self.params, q, qd, qdd)),
                        $crate::runtime::nalgebra::DVector::from_row_slice(&$closed::torques(&self.params, q, qd, qdd)),
                    )),)*
                    _ => Err(no_closed_form(phase)),
                }
            }
            fn closed_form_into(&self, phase: &str, q: &[f64], qd: &[f64], qdd: &[f64], reactions: &mut [f64], torques: &mut [f64]) -> Result<(), $crate::runtime::dynamics::DynamicsError> {
                let q = $crate::runtime::dynamics::fixed::<N>(NAME, "q", q)?;
                let qd = $crate::runtime::dynamics::fixed::<N>(NAME, "qd", qd)?;
                let qdd = $crate::runtime::dynamics::fixed::<N>(NAME, "qdd", qdd)?;
                // A model without closed-form phases reads none of them.
                let _ = (q, qd, qdd, &reactions, &torques);
                match phase {
                    $($closed_name => {
                        let r = $closed::reactions(&self.params, q, qd, qdd);
                        let Some(r_out) = reactions.get_mut(..r.len()) else {
                            return Err($crate::runtime::dynamics::DynamicsError::WrongLength { model: NAME, what: "the reaction slice", expected: r.len(), found: reactions.len() });
                        };
                        r_out.copy_from_slice(&r);
                        // An empty torque slice asks for the reactions only.
                        if !torques.is_empty() {
                            let u = $closed::torques(&self.params, q, qd, qdd);
                            let Some(u_out) = torques.get_mut(..u.len()) else {
                                return Err($crate::runtime::dynamics::DynamicsError::WrongLength { model: NAME, what: "the torque slice", expected: u.len(), found: torques.len() });
                            };
                            u_out.copy_from_slice(&u);
                        }
                        Ok(())
                    })*
                    _ => Err(no_closed_form(phase)),
                }
            }
        }

        const PHASE_NAMES: &[&str] = &[$($phase_name),*];

        fn unknown_phase(phase: &str) -> $crate::runtime::dynamics::DynamicsError {
            $crate::runtime::dynamics::DynamicsError::UnknownPhase { model: NAME, phase: phase.to_string(), known: PHASE_NAMES.join(", ") }
        }

        /// For a phase without closed-form reactions: say so, or that there is no such phase.
        fn no_closed_form(phase: &str) -> $crate::runtime::dynamics::DynamicsError {
            if PHASE_NAMES.contains(&phase) {
                $crate::runtime::dynamics::DynamicsError::NoClosedForm { model: NAME, phase: phase.to_string() }
            } else {
                unknown_phase(phase)
            }
        }
    };
}
