//! Paper A's programme motion (eq. 9) for tests and benchmarks: the foot held at the origin,
//! the shin, thigh and upper body approaching 90° from 82°, 80°, 78°, at rate λ, with the
//! initial deviation from 90° scaled by `deviation` (1 is the paper's).

#![allow(dead_code)]

use runtime::motion::{Law, ProgrammeMotion};

/// Paper A's model file.
pub const MODEL: &str = include_str!("../../model-spec/models/garcia2023_exoskeleton.yaml");

pub fn motion(rate: f64, deviation: f64) -> ProgrammeMotion {
    let target = 90f64.to_radians();
    let approach = |from: f64| Law::ExponentialApproach {
        start: target - deviation * (target - from.to_radians()),
        target,
        rate,
    };
    ProgrammeMotion {
        laws: vec![
            Law::Held(0.0),
            Law::Held(0.0),
            Law::Held(0.0),
            approach(82.0),
            approach(80.0),
            approach(78.0),
        ],
    }
}
