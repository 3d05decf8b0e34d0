//! Walking: paper B's comfortable gait ([`gait`]), the two-link leg's inverse kinematics
//! ([`leg`]) and one single-support step of a biped under the tracking controller, with its
//! accuracy ρ ([`step`]).

pub mod gait;
pub mod leg;
pub mod step;
pub mod tuning;
