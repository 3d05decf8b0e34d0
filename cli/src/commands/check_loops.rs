//! `exo check` on a model with loops: each loop's gap at the pose checked, the coordinates a
//! scenario can leave to the loops named, and, where a loop does not close, an error at its
//! line with the values of those coordinates that close it.

use crate::backend::{Backend, choose};
use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use exo_interface::{CoordinateId, PhaseId};
use exo_model_spec::degenerate::Warning;
use exo_model_spec::model::{Attachment, BodyId, CoordinateKind, Model};
use exo_model_spec::{Diagnostic, ErrorKind};
use exo_runtime::closure::{LoopClosure, dependent_choice};
use serde_json::{Value, json};
use std::fmt::Write;

/// A loop whose points are farther apart than this at the pose does not close (m).
pub const CLOSED_WITHIN_M: f64 = 1e-9;

/// The loops at the pose: each one's gap, and the coordinates a scenario leaves to them.
pub struct Loops {
    /// Per loop, its second point minus its first, world [x, y].
    gaps: Vec<[f64; 2]>,
    /// The coordinates the loops solve best at the pose (model order); none where the loops'
    /// constraints are dependent.
    dependent: Option<Vec<usize>>,
}

/// The loops of `model` at `pose`, with `params` set; `None` without loops. An error at the
/// first loop that does not close, with the pose where the loops close in its hint.
pub fn check(
    model: &Model,
    params: Option<&Assignments>,
    pose: &[f64],
    pose_name: &str,
) -> Result<Option<Loops>, Failure> {
    if model.loops.is_empty() {
        return Ok(None);
    }
    let (mut dynamics, _) = choose(model, Backend::default())?;
    if let Some(params) = params {
        super::set_params(dynamics.as_mut(), params)?;
    }
    let d = dynamics.as_ref();
    let mut gaps = vec![0.0; 2 * model.loops.len()];
    d.loop_gaps(pose, &mut gaps).map_err(Problem::request)?;
    let gaps: Vec<[f64; 2]> = gaps.chunks(2).map(|g| [g[0], g[1]]).collect();
    // Loops act in every phase alike; the loader makes sure there is one.
    let phase = PhaseId::new(0);
    // Where the loops' constraints are dependent no coordinates can be left to them.
    let dependent = dependent_choice(d, phase, pose, &preference(model)).ok();
    let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
    let open = gaps.iter().position(|g| g[0].hypot(g[1]) > CLOSED_WITHIN_M);
    if let Some(index) = open {
        let closing = &model.loops[index];
        let [x, y] = gaps[index];
        let message = format!(
            "loop `{}` does not close at the {pose_name}: its second point is {:.6e} m from its first (gap [{x:.6e}, {y:.6e}] m)",
            closing.name,
            x.hypot(y)
        );
        let mut closed = pose.to_vec();
        let solved = dependent.as_ref().map(|dependent| {
            LoopClosure::new(d, phase, dependent)
                .and_then(|mut closure| closure.close_positions(None, &mut closed))
        });
        let hint = match (solved, &dependent) {
            (Some(Ok(())), Some(dependent)) => {
                let values: Vec<String> = dependent
                    .iter()
                    .map(|c| {
                        let (name, value) = (names[c.index()], closed[c.index()]);
                        match model.coordinates[c.index()].kind {
                            CoordinateKind::Angle(_) => {
                                format!("{name} = {value:.12} ({:.6}°)", value.to_degrees())
                            }
                            CoordinateKind::Length => format!("{name} = {value:.12} m"),
                        }
                    })
                    .collect();
                format!(
                    "with the other coordinates as they are, the loops close at {}: give these as the coordinates' `reference` (or correct the loop's points)",
                    values.join(", ")
                )
            }
            (Some(Err(error)), _) => format!(
                "solving the loops from this pose fails ({error}): check the loop's bodies and points"
            ),
            _ => "the loops' constraints are dependent at this pose, so no coordinates can be solved from them: check the loop's bodies and points".to_string(),
        };
        let diagnostic =
            Diagnostic::new(ErrorKind::LoopNotClosed, closing.span, message).with_hint(hint);
        return Err(Failure::in_model(model, vec![diagnostic]));
    }
    let dependent = dependent.map(|dependent| dependent.iter().map(|c| c.index()).collect());
    Ok(Some(Loops { gaps, dependent }))
}

/// The coordinates in the order a scenario would rather leave them to the loops: first the
/// angles of a linkage's own links (bodies no actuator or contact names), then the others;
/// among each, those that move the fewest bodies first; in model order among equals.
fn preference(model: &Model) -> Vec<CoordinateId> {
    // Which coordinates each body's frame depends on: its own angle's and joint's, and its
    // parent's (bodies come in tree order).
    let mut moved_by: Vec<Vec<bool>> = Vec::with_capacity(model.bodies.len());
    for body in &model.bodies {
        let mut depends = match body.parent {
            Attachment::Ground => vec![false; model.coordinates.len()],
            Attachment::Body(parent) => moved_by[parent.0].clone(),
        };
        let named =
            body.angle.symbols().into_iter().chain(body.joint.iter().flat_map(|e| e.symbols()));
        for (name, _) in named {
            if let Some(id) = model.coordinate(name) {
                depends[id.0] = true;
            }
        }
        moved_by.push(depends);
    }
    let acted_on = |body: BodyId| {
        let named = |a: &Attachment| *a == Attachment::Body(body);
        model.actuators.iter().any(|a| a.between.iter().any(named))
            || model.contacts.iter().any(|c| c.body == body)
    };
    // A coordinate is a link's if it turns a body nothing acts on.
    let of_acted_body = |k: usize| {
        model.bodies.iter().enumerate().any(|(b, body)| {
            acted_on(BodyId(b))
                && body
                    .angle
                    .symbols()
                    .iter()
                    .any(|(name, _)| model.coordinate(name).map(|c| c.0) == Some(k))
        })
    };
    let moved = |k: usize| moved_by.iter().filter(|depends| depends[k]).count();
    let mut order: Vec<usize> = (0..model.coordinates.len()).collect();
    order.sort_by_key(|&k| (of_acted_body(k), moved(k), k));
    order.into_iter().map(CoordinateId::new).collect()
}

impl Loops {
    /// `loop_details` and `coordinates_left_to_loops` of `exo check --json`.
    pub fn json(&self, model: &Model) -> Value {
        let details: Vec<Value> = model
            .loops
            .iter()
            .zip(&self.gaps)
            .map(|(l, gap)| {
                json!({
                    "name": l.name,
                    "bodies": l.bodies.map(|b| model.attachment_name(b)),
                    "reactions": l.reactions,
                    "gap_m": gap,
                })
            })
            .collect();
        json!({"loop_details": details, "coordinates_left_to_loops": self.left_names(model)})
    }

    /// The text section.
    pub fn text(&self, model: &Model) -> String {
        let mut out = String::from("\nloops (active in every phase):\n");
        for (l, gap) in model.loops.iter().zip(&self.gaps) {
            let _ = writeln!(
                out,
                "  {:<8} pins {} to {}, reactions {}, {} (on {}); gap {:.1e} m at this pose",
                l.name,
                model.attachment_name(l.bodies[0]),
                model.attachment_name(l.bodies[1]),
                l.reactions[0],
                l.reactions[1],
                model.attachment_name(l.bodies[1]),
                gap[0].hypot(gap[1]),
            );
        }
        match &self.dependent {
            Some(dependent) => {
                let prescribed: Vec<&str> = model
                    .coordinates
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| !dependent.contains(k))
                    .map(|(_, c)| c.name.as_str())
                    .collect();
                let _ = writeln!(
                    out,
                    "  a scenario prescribes {} and leaves {} to the loops",
                    prescribed.join(", "),
                    self.left_names(model).join(", ")
                );
            }
            None => out.push_str("  no coordinates can be left to the loops at this pose\n"),
        }
        out
    }

    /// A warning where the loops' constraints are dependent at the pose.
    pub fn warning(&self, pose_name: &str) -> Option<Warning> {
        self.dependent.is_none().then(|| Warning {
            code: "dependent_loops",
            message: format!(
                "the loops' constraints are dependent at the {pose_name}: no choice of coordinates can be solved from them, so a scenario cannot run there"
            ),
            hint: "check the loops' bodies and points (a pin on a joint the tree already has holds nothing new), or give another pose with --q",
        })
    }

    fn left_names<'m>(&self, model: &'m Model) -> Vec<&'m str> {
        let dependent = self.dependent.as_deref().unwrap_or_default();
        dependent.iter().map(|&k| model.coordinates[k].name.as_str()).collect()
    }
}
