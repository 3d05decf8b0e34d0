//! Walking: paper B's comfortable gait ([`gait`]), the two-link leg's inverse kinematics
//! ([`leg`]), one single-support step of a biped under the tracking controller, with its
//! accuracy ρ ([`step`]) and its derivatives by the model's parameters
//! ([`step_sensitivity`]), the tuning of the ankle springs ([`tuning`]), and the full step
//! with double support first: its torso laws ([`torso`]), the load sharing and heel-off of double
//! support ([`double_support`]) and the step itself ([`full_step`]); and the studies of them
//! the `exo` commands report: one step with the paper's figures ([`one_step_study`]), the
//! tables tuned ([`tables_study`]) and the full-step cases ([`cases_study`]); and walking on,
//! full step after full step with the touchdown impacts between ([`walking`]), and the
//! periodic gait with its Floquet multipliers ([`periodic_gait`]) for every case
//! ([`periodic_study`]), and how far the gait holds from perturbed starts ([`walk_region`]).

pub mod cases;
pub mod cases_study;
pub mod double_support;
pub mod full_step;
pub mod gait;
pub mod leg;
pub mod one_step_study;
pub mod periodic_gait;
pub mod periodic_study;
pub mod step;
pub mod step_sensitivity;
pub mod tables;
pub mod tables_study;
pub mod torso;
pub mod tuning;
pub mod walk_region;
pub mod walking;

/// The model file, as built into the program (and into its compiled code).
pub const MODEL: (&str, &str) = (
    "model-spec/models/lavrovsky2014_biped.yaml",
    include_str!("../../../model-spec/models/lavrovsky2014_biped.yaml"),
);
