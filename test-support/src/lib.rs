//! What the workspace's tests and benchmarks share, written once: a seeded random generator
//! with the random states the per-model checks use ([`random`]), paper A's programme
//! motion, both as the runtime's law and in closed form ([`paper_a`]), and the independent
//! numerical routes to a model's dynamics that the derived and generated equations are
//! checked against: model-spec's kinematics differentiated exactly ([`reference`](mod@reference)) and the
//! recursive Newton–Euler and composite-rigid-body algorithms on chains ([`recursive`](mod@recursive));
//! and derivatives by extrapolated differences, to check exact ones against ([`differences`]).

pub mod differences;
pub mod paper_a;
pub mod random;
pub mod recursive;
pub mod reference;
