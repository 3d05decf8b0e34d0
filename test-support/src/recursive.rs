//! Recursive numerical dynamics of the planar n-link chains of `exo_model_spec::chain`: a
//! recursive Newton–Euler pass for M·q̈ + h (O(n)) and a composite-rigid-body mass matrix
//! (O(n²)), written directly from the chain's geometry. The benchmarks time them next to the
//! generated code as its straight-line baseline; `recursive_chain.rs` checks them against the
//! exact reference.
//!
//! The chain's length is a constant (`LINKS`) and every buffer a fixed-size array on the
//! stack, the outputs the caller's: the compiler sees flat code with constant trip counts, as
//! hand-written C for one chain would be, and no call allocates. Each pass computes its sines
//! and cosines first with the generated code's kernel, eight angles per call, so that trig
//! costs both sides of the comparison the same.

// The matrix formulas read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use exo_model_spec::chain::AngleStyle;

/// Link k: mass, length, central inertia; the centre of mass is at mid-length.
#[derive(Debug, Clone)]
pub struct Chain<const LINKS: usize> {
    pub masses: [f64; LINKS],
    pub lengths: [f64; LINKS],
    pub inertias: [f64; LINKS],
    pub gravity: f64,
    pub style: AngleStyle,
}

/// The link angles' sines and cosines, absolute.
type Trig<const LINKS: usize> = [(f64, f64); LINKS];

impl<const LINKS: usize> Chain<LINKS> {
    /// The coordinates: the base's x and y, then one angle per link.
    pub const COORDINATES: usize = LINKS + 2;

    /// The values `exo_model_spec::chain::chain_model` writes into its model file.
    pub fn like_model(style: AngleStyle) -> Chain<LINKS> {
        let masses =
            std::array::from_fn(|k| ((1.0 + 0.1 * (k + 1) as f64) * 100.0).round() / 100.0);
        let lengths =
            std::array::from_fn(|k| ((0.3 + 0.01 * (k + 1) as f64) * 100.0).round() / 100.0);
        let inertias: [f64; LINKS] =
            std::array::from_fn(|k| masses[k] * lengths[k] * lengths[k] / 12.0);
        Chain { masses, lengths, inertias, gravity: 9.81, style }
    }

    /// Absolute link angles (or their rates, accelerations) from the coordinates' angles.
    fn absolute(&self, values: &[f64]) -> [f64; LINKS] {
        let mut angles: [f64; LINKS] = std::array::from_fn(|k| values[k]);
        if self.style == AngleStyle::Relative {
            for k in 1..LINKS {
                angles[k] += angles[k - 1];
            }
        }
        angles
    }

    /// (sin θ, cos θ) of every absolute angle, by the generated code's kernel in batches of
    /// eight (its width).
    fn trig(&self, q: &[f64]) -> Trig<LINKS> {
        let theta = self.absolute(&q[2..]);
        let mut values = [(0.0, 0.0); LINKS];
        for (start, chunk) in (0..LINKS).step_by(8).zip(theta.chunks(8)) {
            let eight: [f64; 8] =
                std::array::from_fn(|lane| chunk.get(lane).map_or(0.0, |angle| *angle));
            let (sines, cosines) = exo_interface::kernel::sin_cos_batch(eight);
            for lane in 0..chunk.len() {
                values[start + lane] = (sines[lane], cosines[lane]);
            }
        }
        values
    }

    /// Recursive Newton–Euler: (M·q̈ + h)(q, q̇, q̈) into `out`, q = (x, y, q1..qn).
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        let rates = [self.absolute(&qd[2..]), self.absolute(&qdd[2..])];
        self.inverse_dynamics_with(&self.trig(q), rates, [qdd[0], qdd[1]], out);
    }

    /// M(q), row by row, into `out`.
    pub fn mass_matrix(&self, q: &[f64], out: &mut [f64]) {
        self.mass_matrix_with(&self.trig(q), out);
    }

    /// M(q) and h(q, q̇) = (M·q̈ + h) at q̈ = 0 from one pass of trig, as the generated
    /// `mass_matrix_and_bias` gives them.
    pub fn mass_matrix_and_bias(&self, q: &[f64], qd: &[f64], mass: &mut [f64], bias: &mut [f64]) {
        let trig = self.trig(q);
        self.mass_matrix_with(&trig, mass);
        let rates = [self.absolute(&qd[2..]), [0.0; LINKS]];
        self.inverse_dynamics_with(&trig, rates, [0.0; 2], bias);
    }

    /// The pass with the links' absolute rates ω and accelerations α and the base's
    /// acceleration.
    fn inverse_dynamics_with(
        &self,
        trig: &Trig<LINKS>,
        [omega, alpha]: [[f64; LINKS]; 2],
        base: [f64; 2],
        out: &mut [f64],
    ) {
        // Forward: joint accelerations, then each link's inertial-plus-gravity force F_k.
        let mut joint = base;
        let mut force = [[0.0; 2]; LINKS];
        for k in 0..LINKS {
            let (s, c) = trig[k];
            let (along, normal) = ([c, s], [-s, c]);
            let half = 0.5 * self.lengths[k];
            let tangential = alpha[k];
            let centripetal = omega[k] * omega[k];
            let com = [
                joint[0] + half * (tangential * normal[0] - centripetal * along[0]),
                joint[1] + half * (tangential * normal[1] - centripetal * along[1]),
            ];
            force[k] = [self.masses[k] * com[0], self.masses[k] * (com[1] + self.gravity)];
            let l = self.lengths[k];
            joint = [
                joint[0] + l * (tangential * normal[0] - centripetal * along[0]),
                joint[1] + l * (tangential * normal[1] - centripetal * along[1]),
            ];
        }
        // Backward: the force carried by each joint, and each angle's generalized force.
        let mut carried = [0.0; 2];
        for k in (0..LINKS).rev() {
            let (s, c) = trig[k];
            let normal = [-s, c];
            let half = 0.5 * self.lengths[k];
            out[2 + k] = normal[0] * (half * force[k][0] + self.lengths[k] * carried[0])
                + normal[1] * (half * force[k][1] + self.lengths[k] * carried[1])
                + self.inertias[k] * alpha[k];
            carried = [carried[0] + force[k][0], carried[1] + force[k][1]];
        }
        out[..2].copy_from_slice(&carried);
        // The absolute angles' forces mapped to the coordinates (Aᵀ·Q): suffix sums.
        if self.style == AngleStyle::Relative {
            for k in (2..Self::COORDINATES - 1).rev() {
                out[k] += out[k + 1];
            }
        }
    }

    fn mass_matrix_with(&self, trig: &Trig<LINKS>, m: &mut [f64]) {
        let size = Self::COORDINATES;
        // The mass beyond link k (carried at its tip), the whole chain's, and each link's
        // first moment about its joint.
        let mut beyond = [0.0; LINKS];
        for k in (0..LINKS.saturating_sub(1)).rev() {
            beyond[k] = beyond[k + 1] + self.masses[k + 1];
        }
        let total = beyond.first().map_or(0.0, |b| b + self.masses[0]);
        let moment: [f64; LINKS] = std::array::from_fn(|k| {
            0.5 * self.lengths[k] * self.masses[k] + self.lengths[k] * beyond[k]
        });
        m[..size * size].fill(0.0);
        m[0] = total;
        m[size + 1] = total;
        for i in 0..LINKS {
            m[2 + i] = -moment[i] * trig[i].0;
            m[size + 2 + i] = moment[i] * trig[i].1;
            let half = 0.5 * self.lengths[i];
            m[(2 + i) * size + 2 + i] = self.inertias[i]
                + self.masses[i] * half * half
                + self.lengths[i] * self.lengths[i] * beyond[i];
            for j in i + 1..LINKS {
                // cos(θi − θj) = cos θi cos θj + sin θi sin θj
                let cosine = trig[i].1 * trig[j].1 + trig[i].0 * trig[j].0;
                m[(2 + i) * size + 2 + j] = self.lengths[i] * moment[j] * cosine;
            }
        }
        for i in 0..size {
            for j in 0..i {
                m[i * size + j] = m[j * size + i];
            }
        }
        if self.style == AngleStyle::Relative {
            // Aᵀ M A with A lower-triangular ones on the angle block: suffix sums of rows,
            // then of columns.
            for i in (2..size - 1).rev() {
                for j in 0..size {
                    m[i * size + j] += m[(i + 1) * size + j];
                }
            }
            for j in (2..size - 1).rev() {
                for i in 0..size {
                    m[i * size + j] += m[i * size + j + 1];
                }
            }
        }
    }
}
