//! What the workspace's tests and benchmarks share, written once: a seeded random generator
//! with the random states the per-model checks use ([`random`]), and paper A's programme
//! motion, both as the runtime's law and in closed form ([`paper_a`]).

pub mod paper_a;
pub mod random;
