//! The forces between two bodies that a motion's report gives, along the motion, world
//! axes: each loop's pin force (the force its first body exerts on the second, a reaction of
//! the phase) and each force element's force on its first body (a cuff's push on the limb).
//! They are the JSON keys `loops` and `forces`, tables in the text, CSV columns, plots of
//! their sizes, and, for force elements with a limit (`max_force` in the model or the
//! scenario), a feasibility condition.

use crate::plot::{Series, line_chart};
use exo_interface::{ForceId, Model, ModelError, ModelInfo, PhaseId};
use exo_runtime::inverse_dynamics::Trajectory;
use serde_json::{Map, Value, json};
use std::fmt::Write;

/// One force along a motion.
pub struct ForceSeries<'i> {
    pub name: &'i str,
    /// Its CSV columns (x, then y).
    pub columns: [String; 2],
    /// [x, y] at every instant of the motion.
    values: Vec<[f64; 2]>,
    /// The largest size and when.
    pub peak: f64,
    pub peak_at_s: f64,
    /// The root mean square of the size over the instants.
    pub rms: f64,
    /// The largest size allowed, and the first instant it is exceeded with the size there.
    pub limit: Option<f64>,
    pub exceeded: Option<(f64, f64)>,
}

impl<'i> ForceSeries<'i> {
    fn new(
        name: &'i str,
        columns: [String; 2],
        values: Vec<[f64; 2]>,
        times: &[f64],
        limit: Option<f64>,
    ) -> Self {
        let mut series = ForceSeries {
            name,
            columns,
            values,
            peak: 0.0,
            peak_at_s: 0.0,
            rms: 0.0,
            limit,
            exceeded: None,
        };
        let mut squares = 0.0;
        for (k, &t) in times.iter().enumerate() {
            let size = series.size(k);
            squares += size * size;
            if size > series.peak {
                (series.peak, series.peak_at_s) = (size, t);
            }
            if series.exceeded.is_none() && limit.is_some_and(|limit| size > limit) {
                series.exceeded = Some((t, size));
            }
        }
        series.rms = (squares / times.len().max(1) as f64).sqrt();
        series
    }

    /// [x, y] at instant `k`.
    pub fn at(&self, k: usize) -> [f64; 2] {
        self.values[k]
    }

    fn size(&self, k: usize) -> f64 {
        let [x, y] = self.values[k];
        x.hypot(y)
    }

    /// The condition a limit sets, as reports name it.
    pub fn condition(&self) -> Option<String> {
        let (limit, (_, size)) = (self.limit?, self.exceeded?);
        Some(format!("force of {} at most {limit} N (asked {size:.6})", self.name))
    }
}

/// Every loop's pin force along `trajectory`, a motion in `phase`; CSV columns named after
/// its reactions (`R_x_n`).
pub fn pin_forces<'i>(
    info: &'i ModelInfo,
    phase: PhaseId,
    trajectory: &Trajectory,
) -> Vec<ForceSeries<'i>> {
    let Ok(phase_info) = info.phase_info(phase) else { return Vec::new() };
    info.loops
        .iter()
        .zip(phase_info.loops.iter())
        .map(|(closing, reactions)| {
            let places = [reactions.x.index(), reactions.y.index()];
            let values =
                (0..trajectory.len()).map(|k| places.map(|p| trajectory.reactions(k)[p])).collect();
            let columns = closing.reactions.each_ref().map(|r| format!("{r}_n"));
            ForceSeries::new(&closing.name, columns, values, &trajectory.times, None)
        })
        .collect()
}

/// Every force element's force on its first body along `trajectory`, with its limit: the
/// scenario's (`limits`) or else the model's; CSV columns `<name>_fx_n`, `<name>_fy_n`.
pub fn element_forces<'i>(
    d: &'i dyn Model,
    trajectory: &Trajectory,
    limits: &[(ForceId, f64)],
) -> Result<Vec<ForceSeries<'i>>, ModelError> {
    let info = d.info();
    let count = info.forces.len();
    let mut all = vec![[0.0; 2]; count * trajectory.len()];
    let mut buffer = vec![0.0; 2 * count];
    for k in 0..trajectory.len() {
        d.element_forces(trajectory.q(k), trajectory.qd(k), &mut buffer)?;
        for (e, pair) in buffer.chunks(2).enumerate() {
            all[e * trajectory.len() + k] = [pair[0], pair[1]];
        }
    }
    (0..count)
        .map(|e| {
            let id = ForceId::new(e);
            let given = limits.iter().find(|(force, _)| *force == id).map(|(_, limit)| *limit);
            let limit = match given {
                Some(limit) => Some(limit),
                None => d.force_limit(id)?,
            };
            let name = &*info.forces[e].name;
            let values = all[e * trajectory.len()..(e + 1) * trajectory.len()].to_vec();
            let columns = [format!("{name}_fx_n"), format!("{name}_fy_n")];
            Ok(ForceSeries::new(name, columns, values, &trajectory.times, limit))
        })
        .collect()
}

/// {name: {`peak_force_n`, `peak_force_at_s`, `rms_force_n`}}, and for a force element
/// `max_force_n` (null without a limit) and `within_limit`.
pub fn json(series: &[ForceSeries<'_>], limits: bool) -> Value {
    let entries: Map<String, Value> = series
        .iter()
        .map(|s| {
            let mut value = json!({
                "peak_force_n": s.peak,
                "peak_force_at_s": s.peak_at_s,
                "rms_force_n": s.rms,
            });
            if let (true, Value::Object(fields)) = (limits, &mut value) {
                fields.insert("max_force_n".into(), json!(s.limit));
                fields.insert("within_limit".into(), json!(s.exceeded.is_none()));
            }
            (s.name.to_string(), value)
        })
        .collect();
    Value::Object(entries)
}

/// A table of the text report, headed by `title`; empty without forces.
pub fn text(title: &str, series: &[ForceSeries<'_>]) -> String {
    if series.is_empty() {
        return String::new();
    }
    // The limit's column only where a force has one.
    let limits = series.iter().any(|s| s.limit.is_some());
    let (head, rule) = if limits { (" limit, N |", " ---: |") } else { ("", "") };
    let mut out = format!(
        "\n{title}:\n\n| name | peak force, N | at t | RMS force, N |{head}\n| --- | ---: | ---: | ---: |{rule}\n"
    );
    for s in series {
        let limit = match (limits, s.limit) {
            (false, _) => String::new(),
            (true, None) => " - |".to_string(),
            (true, Some(limit)) => format!(" {limit} |"),
        };
        let _ = writeln!(
            out,
            "| {} | {:.2} | {:.3} s | {:.2} |{limit}",
            s.name, s.peak, s.peak_at_s, s.rms
        );
    }
    out
}

/// `file`: every force's size against time, titled `title`; none without forces.
pub fn plot(
    file: &str,
    title: &str,
    series: &[ForceSeries<'_>],
    times: &[f64],
) -> Option<(String, String)> {
    if series.is_empty() {
        return None;
    }
    // About 2,000 points, as the other plots of a motion.
    let stride = (times.len() / 2000).max(1);
    let lines: Vec<Series<'_>> = series
        .iter()
        .map(|s| Series {
            name: s.name,
            points: (0..times.len()).step_by(stride).map(|k| (times[k], s.size(k))).collect(),
        })
        .collect();
    Some((file.to_string(), line_chart(title, "t, s", "force, newtons", &lines)))
}

/// The first force element limit exceeded along the motion: (t, condition).
pub fn first_exceeded(series: &[ForceSeries<'_>]) -> Option<(f64, String)> {
    series
        .iter()
        .filter_map(|s| Some((s.exceeded?.0, s.condition()?)))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}
