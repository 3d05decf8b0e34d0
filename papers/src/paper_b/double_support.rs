//! Paper B's double support, 0 ≤ t ≤ τ, and what it hands to single support: how the load
//! passes from the rear foot to the front one (20), how the rear heel lifts when the rear leg
//! can no longer reach the floor, and the hip's and the rear foot's paths from where double
//! support leaves them.
//!
//! - Load sharing (20): χ₁ = (τ − t)/τ and χ₂ = k·χ₁ with the rear foot carrying
//!   R₂ₓ = χ₂·R_x^Σ and R₂ᵧ = χ₁·R_y^Σ of the total reactions. The text prints
//!   "χ₂ = 1, 2χ₁"; read with a decimal comma it is k = 1.2, which makes the front foot's
//!   horizontal reaction R₁ₓ = (1 − 1.2·χ₁)·R_x^Σ negative at touchdown, braking, as the text
//!   says human gait does. k is a setting, so the other readings can be run.
//! - Heel-off: with the hip moving as (10) wants, the rear ankle, held at (−L, 0), soon lies
//!   farther from the hip than the rear leg can reach (about 0.07 s into Table 1's first row,
//!   against τ = 0.17 s). The paper splits double support into a "pure" part and a "critical"
//!   one, in which the rear foot bends at its toes, modelled by lifting the ankle vertically
//!   at a varying speed while the foot's reactions and spring stay. The project's lift: the
//!   ankle stays at x = −L, and its height is a function of where the hip is, so that the
//!   leg stays within reach whatever the hip does (with the front shin free, the hip does not
//!   follow (10) exactly): with u the distance the flat foot would have from the hip, the
//!   hip-to-ankle distance is d = u up to ℓ₀ = `start_reach`·ℓ (the foot flat) and
//!   d = ℓ₁ − (ℓ₁ − ℓ₀)·(1 + x)·e^(−2x), x = (u − ℓ₀)/(ℓ₁ − ℓ₀), beyond, ℓ₁ =
//!   `longest_reach`·ℓ: the leg approaches ℓ₁ and never straightens, and the lift starts at
//!   zero speed and acceleration (d and its first two derivatives in u equal u's there), so
//!   the state needs no jump and the dynamics none either, which keeps the integrator's
//!   steps long across heel-off. The constraint that holds the
//!   ankle at that height moves with the hip ([`exo_runtime::control::Goals`]).
//! - The handover to single support: the swing foot follows (11) over the single-support
//!   time, x₂ₚ* = −L·cos Ω's, y₂ₚ* = δ²·sin² Ω's with s = t − τ and Ω' = π/(T − τ), and the
//!   hip follows (10); each plus a correction that starts at the offset and the rate
//!   difference of where double support left it and vanishes with its rate at T,
//!   (e₀ + e₁·s)·(1 − r)²·(1 + 2r), r = s/(T − τ). The legs' desired angles then start at the
//!   ones reached, within reach.

use crate::paper_b::gait::{Gait, Path};
use exo_interface::ContactReactions;
use exo_interface::number::{quoted, rounded};
use thiserror::Error;

/// The load sharing of (20) over double support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSharing {
    /// τ, s.
    pub duration: f64,
    /// k in χ₂ = k·χ₁.
    pub horizontal_factor: f64,
}

impl LoadSharing {
    /// χ₁(t) = (τ − t)/τ, within [0, 1].
    pub fn vertical_share(&self, t: f64) -> f64 {
        ((self.duration - t) / self.duration).clamp(0.0, 1.0)
    }

    /// The two relations among the double-support reactions at t, as weights over them
    /// (row after row, `reactions` entries each): −χ₂·R₁ₓ + (1 − χ₂)·R₂ₓ = 0 and
    /// −χ₁·R₁ᵧ + (1 − χ₁)·R₂ᵧ = 0, which are R₂ = χ·(R₁ + R₂) along each axis.
    pub fn write_relations(
        &self,
        t: f64,
        [front, rear]: [ContactReactions; 2],
        reactions: usize,
        weights: &mut [f64],
    ) {
        let vertical = self.vertical_share(t);
        let horizontal = self.horizontal_factor * vertical;
        weights.fill(0.0);
        let (horizontal_row, vertical_row) = weights.split_at_mut(reactions);
        horizontal_row[front.tangential.index()] = -horizontal;
        horizontal_row[rear.tangential.index()] = 1.0 - horizontal;
        vertical_row[front.normal.index()] = -vertical;
        vertical_row[rear.normal.index()] = 1.0 - vertical;
    }
}

/// When and how the rear heel lifts (the module's doc has the law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeelOff {
    /// ℓ₀/ℓ: the heel lifts once the flat rear foot would be this fraction of the leg's
    /// length from the hip.
    pub start_reach: f64,
    /// ℓ₁/ℓ: the hip-to-ankle distance the lifted foot approaches.
    pub longest_reach: f64,
}

impl Default for HeelOff {
    /// The heel lifts at 99 % of the leg's length and the leg approaches 99.8 % of it (a knee
    /// bent by about 5°, where the leg's Jacobian is still far from singular).
    fn default() -> Self {
        HeelOff { start_reach: 0.99, longest_reach: 0.998 }
    }
}

/// The rear ankle over double support: held at x = −L, its height a function of where the
/// hip is (the module's doc has the law), so that the leg stays within reach whatever the
/// hip does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RearAnkle {
    gait: Gait,
    /// ℓ₀ and ℓ₁, metres.
    reach: [f64; 2],
    /// When the heel lifts with the hip on its desired path (10).
    pub desired_heel_off: f64,
    /// Where the flat foot stands: (−L, 0) as the gait places it, or where the step before
    /// left it in a walk.
    foot: [f64; 2],
}

/// The rear ankle's height for a hip at (x, y) moving at (ẋ, ẏ): the height g, its rate,
/// ∇g over (x, y), and g's second derivative along the motion with the hip not accelerating
/// (the part of g̈ that ẍ, ÿ do not multiply).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lift {
    pub height: f64,
    pub rate: f64,
    pub gradient: [f64; 2],
    pub curvature: f64,
}

/// Why the rear ankle's lift cannot be set up.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum RearAnkleError {
    /// The heel-off reaches are not ℓ₀ < ℓ₁ < ℓ.
    #[error(
        "the heel-off reaches must satisfy start < longest < 1, not {} and {}",
        .0.start_reach,
        .0.longest_reach
    )]
    Reaches(HeelOff),
    /// The step is too long for the legs: the flat rear foot is past the heel-off reach
    /// already at t = 0.
    #[error(
        "at t = 0 the rear foot is {} m from the hip, beyond the {} m at which its heel must lift (h = {} m, L = {} m)",
        rounded(*.distance, 4),
        rounded(*.heel_off_reach, 4),
        quoted(.gait.height),
        quoted(.gait.length)
    )]
    TooFar { distance: f64, heel_off_reach: f64, gait: Gait },
}

impl RearAnkle {
    /// The rear ankle for `gait` and a rear leg `leg_length` long; an error if the flat foot
    /// is already beyond the heel-off reach at t = 0 (a step too long for the legs).
    pub fn new(
        gait: Gait,
        leg_length: f64,
        heel_off: HeelOff,
    ) -> Result<RearAnkle, RearAnkleError> {
        let reach = [heel_off.start_reach * leg_length, heel_off.longest_reach * leg_length];
        if !(reach[0] < reach[1] && reach[1] < leg_length) {
            return Err(RearAnkleError::Reaches(heel_off));
        }
        let sigma = gait.length / 2.0;
        // u(t)² = (V·t + σ)² + h² (the hip at V·t − σ, the ankle at −L = −2σ).
        let horizontal = reach[0] * reach[0] - gait.height * gait.height;
        if horizontal < sigma * sigma {
            return Err(RearAnkleError::TooFar {
                distance: sigma.hypot(gait.height),
                heel_off_reach: reach[0],
                gait,
            });
        }
        let desired_heel_off = (horizontal.sqrt() - sigma) / gait.speed();
        Ok(RearAnkle { gait, reach, desired_heel_off, foot: [-gait.length, 0.0] })
    }

    /// The same ankle with its flat foot standing at `foot` (the lift measured from there).
    pub fn standing_at(self, foot: [f64; 2]) -> RearAnkle {
        RearAnkle { foot, ..self }
    }

    /// Where the flat foot stands.
    pub fn foot(&self) -> [f64; 2] {
        self.foot
    }

    /// The ankle's height for the hip at `hip` moving at `rate`.
    pub fn lift(&self, hip: [f64; 2], rate: [f64; 2]) -> Lift {
        self.lift_with_tangent(hip, rate, [[0.0; 2]; 3]).0
    }

    /// [`RearAnkle::lift`] and its derivative along a change `[hip, rate, foot]` of the hip's
    /// position and rate and of where the flat foot stands (each field's derivative in the
    /// second [`Lift`]): forward-mode differentiation written out, each value's line followed
    /// by its derivative's (`t_` for tangent), so the variational equations get the lift's
    /// derivatives exact. The lift varies over the few millimetres between ℓ₀ and ℓ₁, too
    /// short a scale for differences of it to be both accurate and free of rounding.
    pub fn lift_with_tangent(
        &self,
        hip: [f64; 2],
        rate: [f64; 2],
        [t_hip, t_rate, t_foot]: [[f64; 2]; 3],
    ) -> (Lift, Lift) {
        let [start, longest] = self.reach;
        // X: the hip ahead of the ankle; u: the flat foot's distance from the hip.
        let (along, up) = (hip[0] - self.foot[0], hip[1] - self.foot[1]);
        let (t_along, t_up) = (t_hip[0] - t_foot[0], t_hip[1] - t_foot[1]);
        let u = along.hypot(up);
        if u <= start {
            let flat = |height| Lift { height, ..Lift::default() };
            return (flat(self.foot[1]), flat(t_foot[1]));
        }
        let t_u = (along * t_along + up * t_up) / u;
        let [vx, vy] = rate;
        let [t_vx, t_vy] = t_rate;
        let u_rate = (along * vx + up * vy) / u;
        let t_u_rate = (t_along * vx + along * t_vx + t_up * vy + up * t_vy - u_rate * t_u) / u;
        let u_curvature = (vx * vx + vy * vy - u_rate * u_rate) / u;
        let t_u_curvature =
            (2.0 * (vx * t_vx + vy * t_vy - u_rate * t_u_rate) - u_curvature * t_u) / u;
        // d = ℓ₁ − (ℓ₁ − ℓ₀)·(1 + x)·e^(−2x), x = (u − ℓ₀)/(ℓ₁ − ℓ₀), and its slope in u.
        let span = longest - start;
        let x = (u - start) / span;
        let t_x = t_u / span;
        let decay = (-2.0 * x).exp();
        let t_decay = -2.0 * decay * t_x;
        let d = longest - span * (1.0 + x) * decay;
        let t_d = -span * (t_x * decay + (1.0 + x) * t_decay);
        let approach = (1.0 + 2.0 * x) * decay;
        let t_approach = 2.0 * t_x * decay + (1.0 + 2.0 * x) * t_decay;
        let bend = -4.0 * x * decay / span;
        let t_bend = -4.0 * (t_x * decay + x * t_decay) / span;
        let d_rate = approach * u_rate;
        let t_d_rate = t_approach * u_rate + approach * t_u_rate;
        let d_curvature = bend * u_rate * u_rate + approach * u_curvature;
        let t_d_curvature = t_bend * u_rate * u_rate
            + 2.0 * bend * u_rate * t_u_rate
            + t_approach * u_curvature
            + approach * t_u_curvature;
        // The height is y − √w with w = d² − X².
        let w = d * d - along * along;
        let t_w = 2.0 * (d * t_d - along * t_along);
        let root = w.sqrt();
        let t_root = t_w / (2.0 * root);
        let w_rate = 2.0 * (d * d_rate - along * vx);
        let t_w_rate = 2.0 * (t_d * d_rate + d * t_d_rate - t_along * vx - along * t_vx);
        let w_curvature = 2.0 * (d_rate * d_rate + d * d_curvature - vx * vx);
        let t_w_curvature = 2.0
            * (2.0 * d_rate * t_d_rate + t_d * d_curvature + d * t_d_curvature - 2.0 * vx * t_vx);
        let ahead = d * approach * along / u;
        let t_ahead = (t_d * approach * along + d * t_approach * along + d * approach * t_along)
            / u
            - ahead * t_u / u;
        let above = d * approach * up / (u * root);
        let t_above = (t_d * approach * up + d * t_approach * up + d * approach * t_up)
            / (u * root)
            - above * (t_u / u + t_root / root);
        let bending = -w_curvature / (2.0 * root);
        let t_bending = -t_w_curvature / (2.0 * root) + w_curvature * t_root / (2.0 * root * root);
        let turning = w_rate * w_rate / (4.0 * w * root);
        let t_turning =
            2.0 * w_rate * t_w_rate / (4.0 * w * root) - turning * (t_w / w + t_root / root);
        let value = Lift {
            height: hip[1] - root,
            rate: vy - w_rate / (2.0 * root),
            gradient: [-(ahead - along) / root, 1.0 - above],
            curvature: bending + turning,
        };
        let tangent = Lift {
            height: t_hip[1] - t_root,
            rate: t_vy - (t_w_rate * root - w_rate * t_root) / (2.0 * root * root),
            gradient: [
                -(t_ahead - t_along) / root + (ahead - along) * t_root / (root * root),
                -t_above,
            ],
            curvature: t_bending + t_turning,
        };
        (value, tangent)
    }

    /// The ankle's path with the hip on its desired path (10) (which does not accelerate).
    pub fn along_desired(&self, t: f64) -> Path {
        let hip = self.gait.hip(t);
        let lift = self.lift(hip.position, hip.rate);
        Path {
            position: [self.foot[0], lift.height],
            rate: [0.0, lift.rate],
            acceleration: [0.0, lift.curvature],
        }
    }
}

/// A correction that carries a path from where double support left a point to the path
/// single support wants for it: at `start` it makes up the offset and the rate difference,
/// and it vanishes with its rate at the step's end (the module's doc has the law).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handover {
    start: f64,
    duration: f64,
    /// e₀ and e₁ per axis.
    offset: [f64; 2],
    rate: [f64; 2],
}

impl Handover {
    /// From `reached` (where the point is at `start`) onto `wanted` (the path's value there),
    /// over `start` to `end`.
    pub fn new([start, end]: [f64; 2], reached: Path, wanted: Path) -> Handover {
        let minus = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
        Handover {
            start,
            duration: end - start,
            offset: minus(reached.position, wanted.position),
            rate: minus(reached.rate, wanted.rate),
        }
    }

    /// `path` at t with the correction added.
    pub fn apply(&self, t: f64, mut path: Path) -> Path {
        let (s, duration) = (t - self.start, self.duration);
        // w(r) = (1 − r)²(1 + 2r) and its derivatives in t.
        let r = s / duration;
        let w = (1.0 - r) * (1.0 - r) * (1.0 + 2.0 * r);
        let w_rate = -6.0 * r * (1.0 - r) / duration;
        let w_acceleration = (12.0 * r - 6.0) / (duration * duration);
        for axis in 0..2 {
            let (e0, e1) = (self.offset[axis], self.rate[axis]);
            let linear = e0 + e1 * s;
            path.position[axis] += linear * w;
            path.rate[axis] += e1 * w + linear * w_rate;
            path.acceleration[axis] += 2.0 * e1 * w_rate + linear * w_acceleration;
        }
        path
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use exo_interface::ReactionId;

    const GAIT: Gait = Gait { height: 0.865, length: 0.5, period: 0.7, swing_height: 0.02 };
    const LEG: f64 = 0.916;

    /// The rate and acceleration of `path` against central differences of its values.
    fn assert_derivatives(path: impl Fn(f64) -> Path, times: &[f64]) {
        let step = 1e-6;
        for &t in times {
            let (p, before, after) = (path(t), path(t - step), path(t + step));
            for axis in 0..2 {
                let rate = (after.position[axis] - before.position[axis]) / (2.0 * step);
                let acceleration = (after.rate[axis] - before.rate[axis]) / (2.0 * step);
                assert!((p.rate[axis] - rate).abs() < 1e-7, "t = {t}, axis {axis}");
                assert!((p.acceleration[axis] - acceleration).abs() < 1e-5, "t = {t}");
            }
        }
    }

    #[test]
    fn the_load_moves_to_the_front_foot_and_the_front_foot_brakes_at_touchdown() {
        let sharing = LoadSharing { duration: 0.17, horizontal_factor: 1.2 };
        let front = ContactReactions {
            tangential: ReactionId::new(0),
            normal: ReactionId::new(1),
            moment: None,
        };
        let rear = ContactReactions {
            tangential: ReactionId::new(2),
            normal: ReactionId::new(3),
            moment: None,
        };
        let mut weights = [0.0; 8];
        // Total reactions (100, 1800) N split as (20) says, at t = 0.05 s.
        let t = 0.05;
        sharing.write_relations(t, [front, rear], 4, &mut weights);
        let chi1 = (0.17 - t) / 0.17;
        let chi2 = 1.2 * chi1;
        let split = [(1.0 - chi2) * 100.0, (1.0 - chi1) * 1800.0, chi2 * 100.0, chi1 * 1800.0];
        for row in weights.chunks(4) {
            let residual: f64 = row.iter().zip(split).map(|(w, r)| w * r).sum();
            assert!(residual.abs() < 1e-12, "{row:?}");
        }
        assert!(split[0] > 0.0, "past τ/6 the front foot pushes");
        // Just after touchdown χ₂ = 1.2·χ₁ > 1: the front foot brakes.
        sharing.write_relations(0.01, [front, rear], 4, &mut weights);
        // R₁ₓ = (1 − χ₂)·R_x^Σ, and the first weight is −χ₂.
        let front_share = 1.0 + weights[0];
        assert!(front_share < 0.0, "R₁ₓ/R_x^Σ = {front_share}");
        sharing.write_relations(0.17, [front, rear], 4, &mut weights);
        assert_eq!(weights, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0], "the rear foot unloaded");
    }

    #[test]
    fn the_heel_lifts_smoothly_and_keeps_the_leg_within_reach() {
        let ankle = RearAnkle::new(GAIT, LEG, HeelOff::default()).expect("reachable at t = 0");
        // Flat until the flat foot would be 99 % of the leg away: X² + h² = (0.99·ℓ)².
        let along = ((0.99 * LEG).powi(2) - 0.865f64.powi(2)).sqrt();
        let heel_off = ankle.desired_heel_off;
        assert!((heel_off - (along - 0.25) / (0.5 / 0.7)).abs() < 1e-12);
        assert!(heel_off > 0.0 && heel_off < 0.17);
        assert_eq!(ankle.along_desired(heel_off - 1e-3).position, [-0.5, 0.0]);
        // Zero height and speed just after heel-off.
        let lifted = ankle.along_desired(heel_off + 1e-9);
        assert!(lifted.position[1].abs() < 1e-12 && lifted.rate[1].abs() < 1e-7);
        for t in [0.08, 0.12, 0.17] {
            let p = ankle.along_desired(t);
            let hip = GAIT.hip(t).position;
            let distance = (hip[0] - p.position[0]).hypot(hip[1] - p.position[1]);
            assert!(distance < 0.998 * LEG && distance > 0.99 * LEG, "t = {t}: {distance}");
            assert!(p.position[1] > 0.0);
        }
        assert_derivatives(|t| ankle.along_desired(t), &[0.08, 0.12, 0.16]);
        // For any hip motion, the gradient and the curvature make the height's rate and
        // second derivative: along hip(s) = p + s·v, d²g/ds² is the curvature.
        let (p, v) = ([-0.1, 0.85], [0.7, -0.2]);
        let at = |s: f64| ankle.lift([p[0] + s * v[0], p[1] + s * v[1]], v);
        let step = 1e-5;
        let (before, middle, after) = (at(-step), at(0.0), at(step));
        let rate = (after.height - before.height) / (2.0 * step);
        let curvature = (after.height - 2.0 * middle.height + before.height) / (step * step);
        let along_gradient = middle.gradient[0] * v[0] + middle.gradient[1] * v[1];
        assert!((middle.rate - rate).abs() < 1e-8 && (along_gradient - rate).abs() < 1e-8);
        assert!((middle.curvature - curvature).abs() < 1e-4, "{} vs {curvature}", middle.curvature);
        let too_long = Gait { length: 0.9, ..GAIT };
        assert!(RearAnkle::new(too_long, LEG, HeelOff::default()).is_err());
    }

    #[test]
    fn the_lifts_tangent_is_its_derivative_along_the_change() {
        let ankle =
            RearAnkle::new(GAIT, LEG, HeelOff::default()).unwrap().standing_at([-0.5, 0.01]);
        let change = [[0.3, -0.2], [1.5, 0.7], [-0.4, 0.25]];
        // Lifted (the flat foot 0.93 m from the hip), just lifted (0.9075 m, ℓ₀ being 0.9068 m)
        // and flat (0.87 m).
        let poses = [
            ([-0.1, 0.85], [0.7, -0.2], true),
            ([-0.182, 0.86], [0.6, 0.1], true),
            ([-0.4, 0.87], [0.5, 0.0], false),
        ];
        for (hip, rate, lifted) in poses {
            let (value, tangent) = ankle.lift_with_tangent(hip, rate, change);
            assert_eq!(value, ankle.lift(hip, rate));
            assert_eq!(value.height > 0.01, lifted, "{hip:?}: {value:?}");
            let moved = |h: f64| {
                let [[a, b], [c, d], [e, f]] = change;
                ankle
                    .standing_at([-0.5 + h * e, 0.01 + h * f])
                    .lift([hip[0] + h * a, hip[1] + h * b], [rate[0] + h * c, rate[1] + h * d])
            };
            let step = 1e-6;
            let (plus, minus) = (moved(step), moved(-step));
            let difference = |a: f64, b: f64| (a - b) / (2.0 * step);
            let expected = [
                difference(plus.height, minus.height),
                difference(plus.rate, minus.rate),
                difference(plus.gradient[0], minus.gradient[0]),
                difference(plus.gradient[1], minus.gradient[1]),
                difference(plus.curvature, minus.curvature),
            ];
            let ours = [
                tangent.height,
                tangent.rate,
                tangent.gradient[0],
                tangent.gradient[1],
                tangent.curvature,
            ];
            for (k, (a, b)) in ours.iter().zip(expected).enumerate() {
                assert!(
                    (a - b).abs() < 1e-6 * b.abs().max(1.0),
                    "hip {hip:?}, field {k}: {a} against {b}"
                );
            }
        }
    }

    #[test]
    fn the_swing_starts_at_the_lifted_ankle_and_lands_at_l() {
        let ankle = RearAnkle::new(GAIT, LEG, HeelOff::default()).unwrap();
        let from = ankle.along_desired(0.17);
        let base = |t| GAIT.swing_from(0.17, t);
        let handover = Handover::new([0.17, 0.7], from, base(0.17));
        let swing = |t| handover.apply(t, base(t));
        let start = swing(0.17);
        for axis in 0..2 {
            assert!((start.position[axis] - from.position[axis]).abs() < 1e-15);
            assert!((start.rate[axis] - from.rate[axis]).abs() < 1e-15);
        }
        let end = swing(0.7);
        assert!((end.position[0] - 0.5).abs() < 1e-15 && end.position[1].abs() < 1e-15);
        assert!(end.rate[0].abs() < 1e-12 && end.rate[1].abs() < 1e-12);
        assert_derivatives(swing, &[0.2, 0.4, 0.65]);
    }
}
