//! The loops' pin forces a motion's report gives: each loop's reaction (the force its first
//! body exerts on the second at the pin, world axes) along the motion, as the JSON key
//! `loops`, a table in the text, CSV columns and a plot of the force's size.

use crate::plot::{Series, line_chart};
use exo_interface::{ModelInfo, PhaseId};
use exo_runtime::inverse_dynamics::Trajectory;
use serde_json::{Map, Value, json};
use std::fmt::Write;

/// One loop's pin force along a motion.
pub struct PinForce<'i> {
    pub name: &'i str,
    /// The names of its reactions along x and y.
    pub reactions: [&'i str; 2],
    /// Its places among the phase's reactions.
    places: [usize; 2],
    /// The largest size |R| and when.
    pub peak: f64,
    pub peak_at_s: f64,
    /// The root mean square of |R| over the instants.
    pub rms: f64,
}

/// Every loop's pin force along `trajectory`, a motion in `phase`.
pub fn pin_forces<'i>(
    info: &'i ModelInfo,
    phase: PhaseId,
    trajectory: &Trajectory,
) -> Vec<PinForce<'i>> {
    let Ok(phase_info) = info.phase_info(phase) else { return Vec::new() };
    info.loops
        .iter()
        .zip(phase_info.loops.iter())
        .map(|(closing, reactions)| {
            let places = [reactions.x.index(), reactions.y.index()];
            let mut force = PinForce {
                name: &closing.name,
                reactions: [&closing.reactions[0], &closing.reactions[1]],
                places,
                peak: 0.0,
                peak_at_s: 0.0,
                rms: 0.0,
            };
            let mut squares = 0.0;
            for k in 0..trajectory.len() {
                let size = force.size(trajectory, k);
                squares += size * size;
                if size > force.peak {
                    (force.peak, force.peak_at_s) = (size, trajectory.times[k]);
                }
            }
            force.rms = (squares / trajectory.len().max(1) as f64).sqrt();
            force
        })
        .collect()
}

impl PinForce<'_> {
    /// [R_x, R_y] at instant `k`.
    pub fn at(&self, trajectory: &Trajectory, k: usize) -> [f64; 2] {
        self.places.map(|place| trajectory.reactions(k)[place])
    }

    fn size(&self, trajectory: &Trajectory, k: usize) -> f64 {
        let [x, y] = self.at(trajectory, k);
        x.hypot(y)
    }
}

/// The JSON key `loops`: {name: {`peak_force_n`, `peak_force_at_s`, `rms_force_n`}}.
pub fn json(forces: &[PinForce<'_>]) -> Value {
    let loops: Map<String, Value> = forces
        .iter()
        .map(|f| {
            let value = json!({
                "peak_force_n": f.peak,
                "peak_force_at_s": f.peak_at_s,
                "rms_force_n": f.rms,
            });
            (f.name.to_string(), value)
        })
        .collect();
    Value::Object(loops)
}

/// The table of the text report; empty without loops.
pub fn text(forces: &[PinForce<'_>]) -> String {
    if forces.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "\nloops (the pin's force on the second body, world axes; its size):\n\n| loop | reactions | peak force, N | at t | RMS force, N |\n| --- | --- | ---: | ---: | ---: |\n",
    );
    for f in forces {
        let _ = writeln!(
            out,
            "| {} | {}, {} | {:.2} | {:.3} s | {:.2} |",
            f.name, f.reactions[0], f.reactions[1], f.peak, f.peak_at_s, f.rms
        );
    }
    out
}

/// `loop_forces.svg`: every pin force's size against time; none without loops.
pub fn plot(forces: &[PinForce<'_>], trajectory: &Trajectory) -> Option<(String, String)> {
    if forces.is_empty() {
        return None;
    }
    // About 2,000 points, as the other plots of a motion.
    let stride = (trajectory.len() / 2000).max(1);
    let series: Vec<Series<'_>> = forces
        .iter()
        .map(|f| Series {
            name: f.name,
            points: (0..trajectory.len())
                .step_by(stride)
                .map(|k| (trajectory.times[k], f.size(trajectory, k)))
                .collect(),
        })
        .collect();
    let chart = line_chart("The loops' pin forces", "t, s", "|R|, newtons", &series);
    Some(("loop_forces.svg".to_string(), chart))
}
