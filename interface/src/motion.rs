//! Programme motions: a prescribed q(t) with exact q̇(t) and q̈(t), coordinate by coordinate.
//! Paper A's exponential approach law (eq. 9) is one law; a user's own law is a closure.
//! Scenario files and the runtime share this vocabulary.

use std::sync::Arc;

/// Position, rate and acceleration of every coordinate at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionState {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// How one coordinate moves.
#[derive(Clone)]
pub enum Law {
    /// Held at a value.
    Held(f64),
    /// Paper A's eq. (9): φ(t) = φ₀ + (φ_d − φ₀)(1 − e^(−λt)).
    ExponentialApproach { start: f64, target: f64, rate: f64 },
    /// Any law, as a closure t ↦ (q, q̇, q̈).
    Custom(Arc<dyn Fn(f64) -> (f64, f64, f64) + Send + Sync>),
    /// Not prescribed: solved from the model's loops at every instant, given the prescribed
    /// coordinates (the runtime's `closure`); the solve starts from `guess` at the first
    /// instant and from the previous instant's value after it. On its own the law only
    /// gives the guess, at rest.
    ClosedByLoops { guess: f64 },
}

impl std::fmt::Debug for Law {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Law::Held(value) => f.debug_tuple("Held").field(value).finish(),
            Law::ExponentialApproach { start, target, rate } => f
                .debug_struct("ExponentialApproach")
                .field("start", start)
                .field("target", target)
                .field("rate", rate)
                .finish(),
            Law::Custom(_) => f.write_str("Custom"),
            Law::ClosedByLoops { guess } => {
                f.debug_struct("ClosedByLoops").field("guess", guess).finish()
            }
        }
    }
}

impl Law {
    /// (q, q̇, q̈) at time t.
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        match self {
            Law::Held(value) => (*value, 0.0, 0.0),
            Law::ExponentialApproach { start, target, rate } => {
                let decay = (-rate * t).exp();
                let span = target - start;
                (start + span * (1.0 - decay), span * rate * decay, -span * rate * rate * decay)
            }
            Law::Custom(law) => law(t),
            Law::ClosedByLoops { guess } => (*guess, 0.0, 0.0),
        }
    }
}

/// A law for every coordinate of a model, in coordinate order.
#[derive(Debug, Clone)]
pub struct ProgrammeMotion {
    pub laws: Vec<Law>,
}

impl ProgrammeMotion {
    /// The coordinates the loops close ([`Law::ClosedByLoops`]), in coordinate order.
    pub fn closed_by_loops(&self) -> Vec<crate::CoordinateId> {
        let closed = |(k, law): (usize, &Law)| {
            matches!(law, Law::ClosedByLoops { .. }).then_some(crate::CoordinateId::new(k))
        };
        self.laws.iter().enumerate().filter_map(closed).collect()
    }

    pub fn at(&self, t: f64) -> MotionState {
        let n = self.laws.len();
        let mut state = MotionState { q: vec![0.0; n], qd: vec![0.0; n], qdd: vec![0.0; n] };
        self.at_into(t, &mut state.q, &mut state.qd, &mut state.qdd);
        state
    }

    /// [`ProgrammeMotion::at`] into caller-owned slices (as many as there are laws).
    pub fn at_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.laws.len().min(q.len()).min(qd.len()).min(qdd.len());
        for (k, law) in self.laws.iter().enumerate().take(n) {
            (q[k], qd[k], qdd[k]) = law.at(t);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_approach_matches_eq_9_and_its_derivatives() {
        // φ₀ = 82°, φ_d = 90°, λ = 0.5 s⁻¹ (paper A's shin): at t = 2 s, e^(−1) of the gap remains.
        let (start, target, rate) = (82f64.to_radians(), 90f64.to_radians(), 0.5);
        let law = Law::ExponentialApproach { start, target, rate };
        let (q, qd, qdd) = law.at(2.0);
        let gap = target - start;
        assert!((q - (target - gap * (-1f64).exp())).abs() < 1e-15);
        assert!((qd - gap * 0.5 * (-1f64).exp()).abs() < 1e-15);
        assert!((qdd + gap * 0.25 * (-1f64).exp()).abs() < 1e-15);
        // At the start: q = φ₀, q̇ = λ·gap.
        assert_eq!(law.at(0.0).0, start);
        // Rates agree with central differences of the position.
        let h = 1e-6;
        let numeric = (law.at(1.0 + h).0 - law.at(1.0 - h).0) / (2.0 * h);
        assert!((numeric - law.at(1.0).1).abs() < 1e-9);
    }

    #[test]
    fn a_motion_evaluates_every_coordinate() {
        let motion = ProgrammeMotion {
            laws: vec![Law::Held(0.0), Law::Custom(Arc::new(|t| (t * t, 2.0 * t, 2.0)))],
        };
        let state = motion.at(3.0);
        assert_eq!(state.q, vec![0.0, 9.0]);
        assert_eq!(state.qd, vec![0.0, 6.0]);
        assert_eq!(state.qdd, vec![0.0, 2.0]);
    }
}
