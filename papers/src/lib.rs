//! The two source papers' studies, on any model laid out as theirs: paper A's feasibility
//! scenario ([`paper_a`]) and paper B's walking biped ([`paper_b`]: the gait, the leg's
//! inverse kinematics, one step and its tuning, the torso laws, double support and the full
//! step, the tables and cases files of its reported settings, and the studies the `exo`
//! commands report: one step with the paper's figures, the tables tuned, the full-step cases).
//! A long parallel study tells how far it has got through [`progress`], and fails with the
//! first failure in its inputs' order ([`parallel`]).
//!
//! Everything below this crate is general: nothing there names a paper's coordinate.

pub mod paper_a;
pub mod paper_b;
pub mod parallel;
pub mod progress;
