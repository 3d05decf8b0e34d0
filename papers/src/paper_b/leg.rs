//! A two-link leg (thigh, shin) by inverse kinematics, with exact rates and accelerations:
//! paper B's eq. (7), foot = hip + 2a·u(α) + 2b·u(β) with u(θ) = (sin θ, −cos θ) (angles from
//! the downward vertical, forward positive), solved for α and β with the knee bent as a human
//! knee bends: in front of the line from the hip to the foot, α ≥ β. (The paper's eq. (13),
//! which gives the same, is garbled in the text.)
//!
//! With φ the direction of the hip-to-foot vector D (D = |D|·u(φ)) and d = |D|, the law of
//! cosines gives the thigh's and the shin's angles to that line, α = φ + θ_a, β = φ − θ_b
//! (their sines and cosines by the angle-sum identities, the angles by `atan2`, so α and β
//! lie in (−π, π]).
//! Differentiating (7), J·(α̇, β̇) = Ḋ and J·(α̈, β̈) = D̈ + 2a·u(α)·α̇² + 2b·u(β)·β̇², where
//! J = [u′(α)·2a, u′(β)·2b] and u′(θ) = (cos θ, sin θ); J is singular only for a straight leg.

use exo_interface::number::rounded;
use thiserror::Error;

/// The leg's two lengths: hip to knee (2a) and knee to ankle (2b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    pub thigh: f64,
    pub shin: f64,
}

/// An angle with its rate and acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Angle {
    pub value: f64,
    pub rate: f64,
    pub acceleration: f64,
}

/// The hip-to-foot vector with its first and second time derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    pub vector: [f64; 2],
    pub rate: [f64; 2],
    pub acceleration: [f64; 2],
}

#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum LegError {
    #[error(
        "the foot is {} m from the hip, beyond the leg's {} m",
        rounded(*.distance, 4),
        rounded(*.length, 4)
    )]
    OutOfReach { distance: f64, length: f64 },
    #[error(
        "the foot is {distance:.4} m from the hip, closer than the leg can fold ({shortest:.4} m)"
    )]
    TooClose { distance: f64, shortest: f64 },
    #[error("the leg is straight (thigh and shin in line): its angles' rates are not determined")]
    Straight,
}

impl Leg {
    /// The thigh (α) and shin (β) angles that put the foot at `reach` from the hip.
    pub fn solve(&self, reach: &Reach) -> Result<(Angle, Angle), LegError> {
        let (two_a, two_b) = (self.thigh, self.shin);
        let [dx, dy] = reach.vector;
        let d = dx.hypot(dy);
        if d > two_a + two_b {
            return Err(LegError::OutOfReach { distance: d, length: two_a + two_b });
        }
        if d < (two_a - two_b).abs() {
            return Err(LegError::TooClose { distance: d, shortest: (two_a - two_b).abs() });
        }
        // D = d·u(φ): sin φ = dx/d, cos φ = −dy/d. The angles' sines and cosines follow from
        // φ and the triangle's angles by the angle-sum identities, with no trig call.
        let (sin_direction, cos_direction) = (dx / d, -dy / d);
        let cos_thigh =
            ((two_a * two_a + d * d - two_b * two_b) / (2.0 * two_a * d)).clamp(-1.0, 1.0);
        let cos_shin =
            ((two_b * two_b + d * d - two_a * two_a) / (2.0 * two_b * d)).clamp(-1.0, 1.0);
        let (sin_thigh, sin_shin) =
            ((1.0 - cos_thigh * cos_thigh).sqrt(), (1.0 - cos_shin * cos_shin).sqrt());
        // α = φ + θ_a, β = φ − θ_b.
        let (sa, ca) = (
            sin_direction * cos_thigh + cos_direction * sin_thigh,
            cos_direction * cos_thigh - sin_direction * sin_thigh,
        );
        let (sb, cb) = (
            sin_direction * cos_shin - cos_direction * sin_shin,
            cos_direction * cos_shin + sin_direction * sin_shin,
        );
        let (alpha, beta) = (sa.atan2(ca), sb.atan2(cb));
        // J = [[2a cos α, 2b cos β], [2a sin α, 2b sin β]], det = 4ab sin(β − α). Near a
        // straight leg the angles are only known to about √ε (acos near 1), so a knee within
        // a micro-radian of straight counts as straight.
        let determinant = two_a * two_b * (ca * sb - sa * cb);
        if determinant.abs() <= 1e-6 * two_a * two_b {
            return Err(LegError::Straight);
        }
        let solve = |[rx, ry]: [f64; 2]| {
            (
                (rx * two_b * sb - ry * two_b * cb) / determinant,
                (ry * two_a * ca - rx * two_a * sa) / determinant,
            )
        };
        let (alpha_rate, beta_rate) = solve(reach.rate);
        let [ax, ay] = reach.acceleration;
        let centripetal = [
            ax + two_a * sa * alpha_rate * alpha_rate + two_b * sb * beta_rate * beta_rate,
            ay - two_a * ca * alpha_rate * alpha_rate - two_b * cb * beta_rate * beta_rate,
        ];
        let (alpha_acceleration, beta_acceleration) = solve(centripetal);
        Ok((
            Angle { value: alpha, rate: alpha_rate, acceleration: alpha_acceleration },
            Angle { value: beta, rate: beta_rate, acceleration: beta_acceleration },
        ))
    }

    /// The hip-to-foot vector of angles α, β (eq. 7).
    pub fn reach(&self, alpha: f64, beta: f64) -> [f64; 2] {
        [
            self.thigh * alpha.sin() + self.shin * beta.sin(),
            -self.thigh * alpha.cos() - self.shin * beta.cos(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LEG: Leg = Leg { thigh: 0.514, shin: 0.402 };

    /// A reach that moves: the hip-to-foot vector of angles moving as α(t) = 0.3 + 0.4t − t²,
    /// β(t) = 0.1 − 0.2t + 0.5t², with its derivatives by differentiating (7) by hand.
    fn moving(t: f64) -> (Reach, [f64; 6]) {
        let (alpha, alpha_rate, alpha_acceleration) = (0.3 + 0.4 * t - t * t, 0.4 - 2.0 * t, -2.0);
        let (beta, beta_rate, beta_acceleration) = (0.1 - 0.2 * t + 0.5 * t * t, -0.2 + t, 1.0);
        let (two_a, two_b) = (LEG.thigh, LEG.shin);
        let vector = LEG.reach(alpha, beta);
        let rate = [
            two_a * alpha.cos() * alpha_rate + two_b * beta.cos() * beta_rate,
            two_a * alpha.sin() * alpha_rate + two_b * beta.sin() * beta_rate,
        ];
        let acceleration = [
            two_a * (alpha.cos() * alpha_acceleration - alpha.sin() * alpha_rate * alpha_rate)
                + two_b * (beta.cos() * beta_acceleration - beta.sin() * beta_rate * beta_rate),
            two_a * (alpha.sin() * alpha_acceleration + alpha.cos() * alpha_rate * alpha_rate)
                + two_b * (beta.sin() * beta_acceleration + beta.cos() * beta_rate * beta_rate),
        ];
        let angles = [alpha, alpha_rate, alpha_acceleration, beta, beta_rate, beta_acceleration];
        (Reach { vector, rate, acceleration }, angles)
    }

    #[test]
    fn inverse_kinematics_recovers_the_angles_their_rates_and_accelerations() {
        for t in [0.0, 0.1, 0.25, 0.4] {
            let (reach, [a, ad, add, b, bd, bdd]) = moving(t);
            let (alpha, beta) = LEG.solve(&reach).expect("within reach");
            for (got, want) in [
                (alpha.value, a),
                (alpha.rate, ad),
                (alpha.acceleration, add),
                (beta.value, b),
                (beta.rate, bd),
                (beta.acceleration, bdd),
            ] {
                assert!((got - want).abs() < 1e-12, "t = {t}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn the_knee_bends_forward_and_out_of_reach_is_an_error() {
        // The foot straight below the hip, 0.85 m down: the knee is in front (α > 0 > β).
        let reach = Reach { vector: [0.0, -0.85], rate: [0.0; 2], acceleration: [0.0; 2] };
        let (alpha, beta) = LEG.solve(&reach).expect("within reach");
        assert!(alpha.value > 0.0 && beta.value < 0.0 && alpha.value > beta.value);
        let far = Reach { vector: [0.5, -0.8], ..reach };
        assert!(matches!(LEG.solve(&far), Err(LegError::OutOfReach { .. })));
        let straight = Reach { vector: [0.0, -(LEG.thigh + LEG.shin)], ..reach };
        assert!(matches!(LEG.solve(&straight), Err(LegError::Straight)));
    }
}
