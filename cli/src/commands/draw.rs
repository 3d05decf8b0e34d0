//! `exo draw MODEL.yaml [--q NAME=VALUE,...] [--out FILE.svg]`: the model drawn at a pose as
//! an SVG file, which is what someone editing a model's geometry looks at first. The pose is
//! the coordinates' `reference` values, changed where `--q` gives others; positions come
//! from model-spec's numeric kinematics, so nothing is derived or generated.
//!
//! What the drawing shows, and the conventions a reader (or a test) can rely on:
//! - the ground line y = 0; the view box fits everything with a margin, y up (the map from
//!   metres to pixels flips y); a scale bar in metres; a title with the model's name and the
//!   pose;
//! - each body as a segment from its joint (the origin of its frame) to the farthest from the
//!   joint of its named points and its centre of mass (no segment when all of them are at
//!   the joint), labelled with the body's name, and its joint as a small hollow circle;
//! - centres of mass as filled circles and point masses as squares, both with an area that
//!   grows with the mass (one scale for the whole drawing); a body of mass 0 gets a hollow
//!   ring;
//! - named points as small dots with their names, point masses with theirs;
//! - each contact at its point, with arrows along the world x and y axes, the directions of
//!   its tangential and normal reactions, labelled with their names; a flat contact also has
//!   its sole (±half_length along the body's x axis) and a counter-clockwise arc arrow for
//!   its moment, labelled with the moment's name;
//! - each force element as a zigzag between its two points, labelled with its name;
//! - each loop as a pin (a double ring) at its first point, with a dashed line to its second
//!   where it does not close at the pose, labelled with its name;
//! - each angle coordinate as an arc arrow at the joint of the first body (in tree order)
//!   whose `angle` uses it, which is where the coordinate turns the mechanism: it starts at
//!   that body's axis and turns in the coordinate's positive sense (its `positive`), and is
//!   labelled with the coordinate's name. Length coordinates appear in the title's pose.
//!
//! The marks carry their place in model metres, so that the geometry can be checked from the
//! file alone: joint circles (`class="joint"`), centres of mass (`com`), named points
//! (`point`), point masses (`point-mass`) and contact points (`contact`) have `data-x` and
//! `data-y`, the world position in metres, and `data-body` or `data-name`; force elements
//! (`force`) and loops (`loop`) have `data-name` and their two points as `data-x1`,
//! `data-y1`, `data-x2`, `data-y2`; centres of mass and
//! point masses also `data-mass` in kg; the scale bar's line (`scale-bar`) has `data-metres`,
//! its length in metres, next to its length in pixels.
//!
//! Every number written is finite: a pose that puts a position out of reach of `f64` is an
//! error naming the body (or coordinate) and no file is written.

use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use crate::report::Findings;
use crate::svg::escape;
use exo_model_spec::kinematics::Evaluator;
use exo_model_spec::model::{CoordinateKind, Model, RotationSense};
use exo_model_spec::scene::{Scene, SceneError};
use exo_model_spec::{Diagnostic, ParameterValues};
use serde_json::json;
use std::f64::consts::PI;
use std::fmt::Write;
use std::path::PathBuf;
use thiserror::Error;

/// `exo draw`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// The pose, e.g. `--q phi1=1.2` (coordinates not given take the file's reference
    /// values).
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    q: Option<Assignments>,
    /// Where to write the drawing (default `out/draw/<model>.svg`).
    #[arg(long, value_name = "FILE.svg")]
    out: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let pose = args.q.as_ref();
    let scene = scene_at(&model, pose)?;
    let title = match pose {
        Some(given) => format!("{}: reference pose with --q {}", model.name, given.text),
        None => format!("{}: reference pose", model.name),
    };
    let svg = to_svg(&scene, &model, &title).map_err(Problem::request)?;
    let file = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/draw").join(format!("{}.svg", model.name)));
    crate::files::write_file(&file, &svg)?;
    Ok(Findings {
        text: format!("wrote {}\n", file.display()),
        json: json!({ "model": model.name, "written": file.display().to_string() }),
    })
}

/// The model's marks at its reference pose, changed where `--q` gives other values; an error
/// says which pose it was.
fn scene_at<'m>(model: &'m Model, pose_given: Option<&Assignments>) -> Result<Scene<'m>, Failure> {
    let values =
        ParameterValues::new(model, &[]).map_err(|errors| Failure::in_model(model, errors))?;
    let evaluator = Evaluator::new(model, values);
    let mut pose = evaluator.reference_pose().map_err(|d| Failure::in_model(model, vec![d]))?;
    if let Some(given) = pose_given {
        let names: Vec<&str> = model.coordinates.iter().map(|c| c.name.as_str()).collect();
        for (place, value) in given.resolve("--q", &names, "coordinate")? {
            pose[place] = value;
        }
    }
    let at_this_pose = |message: String| match pose_given {
        Some(given) => format!("{message} at this pose (--q {})", given.text),
        None => format!("{message} at the reference pose"),
    };
    Scene::at(model, &evaluator, pose).map_err(|error| match error {
        SceneError::Expression(d) => {
            let message = at_this_pose(d.message.clone());
            Failure::in_model(model, vec![Diagnostic { message, ..d }])
        }
        non_finite @ SceneError::NonFinite { .. } => {
            Failure::from(Problem::non_finite(at_this_pose(non_finite.to_string())))
        }
    })
}

/// A pose that spreads the model wider than `f64` reaches.
#[derive(Debug, Error)]
#[error("the pose spreads the model over more than 1.8e308 m, which no scale can draw")]
struct BeyondScale;

fn to_svg(scene: &Scene<'_>, model: &Model, title: &str) -> Result<String, BeyondScale> {
    let mut header = vec![title.to_string()];
    let values: Vec<String> = model
        .coordinates
        .iter()
        .zip(&scene.pose)
        .map(|(coordinate, value)| match coordinate.kind {
            CoordinateKind::Length => format!("{} = {} m", coordinate.name, readable(*value)),
            // Degrees only where they stay finite (1e308 rad has none in f64).
            CoordinateKind::Angle(_) if !value.to_degrees().is_finite() => {
                format!("{} = {} rad", coordinate.name, readable(*value))
            }
            CoordinateKind::Angle(_) => format!(
                "{} = {} rad ({}°)",
                coordinate.name,
                readable(*value),
                readable(value.to_degrees())
            ),
        })
        .collect();
    header.extend(values.chunks(POSE_VALUES_PER_LINE).map(|line| line.join(", ")));
    if !scene.unplaced_angles.is_empty() {
        header.push(format!(
            "angle coordinates no body's angle uses: {}",
            scene.unplaced_angles.join(", ")
        ));
    }
    let view = View::fit(scene.positions(), header.len())?;
    let mut shapes = String::new();
    let mut labels = String::new();
    let _ = writeln!(
        shapes,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="sans-serif" font-size="12">"#,
        n(view.width),
        n(view.height)
    );
    // A white halo under every label keeps it legible where it crosses a body.
    let _ = writeln!(
        shapes,
        "<style>text {{ paint-order: stroke; stroke: white; stroke-width: 3px; stroke-linejoin: round; }}</style>"
    );
    let _ = writeln!(shapes, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for (index, line) in header.iter().enumerate() {
        let (y, size) = if index == 0 { (22.0, 15) } else { (24.0 + 16.0 * index as f64, 12) };
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="{size}" text-anchor="middle">{}</text>"#,
            n(view.width / 2.0),
            n(y),
            escape(line)
        );
    }
    ground(&view, &mut shapes);
    bodies_and_masses(scene, &view, &mut shapes, &mut labels);
    let mut arcs = ArcRadii::default();
    contact_marks(scene, &view, &mut arcs, &mut shapes, &mut labels);
    force_marks(scene, &view, &mut shapes, &mut labels);
    loop_marks(scene, &view, &mut shapes, &mut labels);
    for angle in &scene.angles {
        let centre = view.at(angle.joint);
        let sweep = match angle.sense {
            RotationSense::CounterClockwise => ANGLE_SWEEP,
            RotationSense::Clockwise => -ANGLE_SWEEP,
        };
        let arc = Arc { centre, radius: arcs.next(centre), start: angle.axis, sweep };
        arc_arrow(&mut shapes, &mut labels, arc, ANGLE_COLOUR, angle.coordinate);
    }
    scale_bar(&view, &mut shapes, &mut labels);
    shapes.push_str(&labels);
    shapes.push_str("</svg>\n");
    Ok(shapes)
}

fn bodies_and_masses(scene: &Scene<'_>, view: &View, shapes: &mut String, labels: &mut String) {
    let heaviest = scene
        .bodies
        .iter()
        .map(|b| b.mass)
        .chain(scene.point_masses.iter().map(|p| p.mass))
        .fold(0.0, f64::max);
    // The radius of a mark whose area grows with the mass, from MASS_RADIUS.0 towards
    // MASS_RADIUS.1 for the heaviest mass; `None` for no mass, drawn hollow.
    let radius = |mass: f64| {
        (mass > 0.0)
            .then(|| MASS_RADIUS.0 + (MASS_RADIUS.1 - MASS_RADIUS.0) * (mass / heaviest).sqrt())
    };
    for body in &scene.bodies {
        let (joint, end) = (view.at(body.joint), view.at(body.end));
        let along = [end[0] - joint[0], end[1] - joint[1]];
        let length = along[0].hypot(along[1]);
        if length > 0.5 {
            let _ = writeln!(
                shapes,
                r#"<line class="body" data-body="{}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{BODY_COLOUR}" stroke-width="4" stroke-linecap="round"/>"#,
                escape(body.name),
                n(joint[0]),
                n(joint[1]),
                n(end[0]),
                n(end[1])
            );
        }
        // The name beside the middle of the segment, on the side of the perpendicular
        // that points right (or up); beside the joint when the segment has no length.
        let (anchor, label) = if length > 0.5 {
            let mut normal = [-along[1] / length, along[0] / length];
            if normal[0] < 0.0 || (normal[0] == 0.0 && normal[1] > 0.0) {
                normal = [-normal[0], -normal[1]];
            }
            let middle = [(joint[0] + end[0]) / 2.0, (joint[1] + end[1]) / 2.0];
            let anchor = if normal[0] > 0.3 { "start" } else { "middle" };
            (anchor, [middle[0] + 16.0 * normal[0], middle[1] + 16.0 * normal[1] + 4.0])
        } else {
            ("end", [joint[0] - 12.0, joint[1] + 18.0])
        };
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" text-anchor="{anchor}" fill="{BODY_COLOUR}">{}</text>"#,
            n(label[0]),
            n(label[1]),
            escape(body.name)
        );
        let com = view.at(body.com);
        let (r, fill) = match radius(body.mass) {
            Some(r) => (r, "#222"),
            None => (MASS_RADIUS.0 + 1.0, "none"),
        };
        let _ = writeln!(
            shapes,
            r##"<circle class="com" data-body="{}" data-x="{}" data-y="{}" data-mass="{}" cx="{}" cy="{}" r="{}" fill="{fill}" stroke="#222" stroke-width="1.2"><title>centre of mass of {0}, {} kg</title></circle>"##,
            escape(body.name),
            body.com[0],
            body.com[1],
            body.mass,
            n(com[0]),
            n(com[1]),
            n(r),
            readable(body.mass)
        );
    }
    // Joints as rings after the segments and centres of mass: a centre of mass at a joint
    // (a foot's, often) shows through the ring.
    for body in &scene.bodies {
        let joint = view.at(body.joint);
        let _ = writeln!(
            shapes,
            r#"<circle class="joint" data-body="{}" data-x="{}" data-y="{}" cx="{}" cy="{}" r="5" fill="none" stroke="{BODY_COLOUR}" stroke-width="1.5"><title>joint of {0}</title></circle>"#,
            escape(body.name),
            body.joint[0],
            body.joint[1],
            n(joint[0]),
            n(joint[1])
        );
    }
    for body in &scene.bodies {
        for (name, position) in &body.points {
            let at = view.at(*position);
            let _ = writeln!(
                shapes,
                r#"<circle class="point" data-body="{}" data-name="{}" data-x="{}" data-y="{}" cx="{}" cy="{}" r="2.5" fill="{POINT_COLOUR}"/>"#,
                escape(body.name),
                escape(name),
                position[0],
                position[1],
                n(at[0]),
                n(at[1])
            );
            let _ = writeln!(
                labels,
                r#"<text x="{}" y="{}" font-size="11" text-anchor="end" fill="{POINT_COLOUR}">{}</text>"#,
                n(at[0] - 7.0),
                n(at[1] + 13.0),
                escape(name)
            );
        }
    }
    for point_mass in &scene.point_masses {
        let at = view.at(point_mass.position);
        // Point masses are positive (the loader requires it), so every square has an area.
        let half = radius(point_mass.mass).unwrap_or(MASS_RADIUS.0) * (PI.sqrt() / 2.0);
        let _ = writeln!(
            shapes,
            r#"<rect class="point-mass" data-name="{}" data-x="{}" data-y="{}" data-mass="{}" x="{}" y="{}" width="{}" height="{6}" fill="{POINT_MASS_COLOUR}" fill-opacity="0.8"><title>point mass {0}, {} kg</title></rect>"#,
            escape(point_mass.name),
            point_mass.position[0],
            point_mass.position[1],
            point_mass.mass,
            n(at[0] - half),
            n(at[1] - half),
            n(2.0 * half),
            readable(point_mass.mass)
        );
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="11" fill="{POINT_MASS_COLOUR}">{}</text>"#,
            n(at[0] + half + 4.0),
            n(at[1] + 4.0),
            escape(point_mass.name)
        );
    }
}

fn contact_marks(
    scene: &Scene<'_>,
    view: &View,
    arcs: &mut ArcRadii,
    shapes: &mut String,
    labels: &mut String,
) {
    for contact in &scene.contacts {
        let at = view.at(contact.point);
        if let Some(sole) = &contact.sole {
            let (a, b) = (view.at(sole.ends[0]), view.at(sole.ends[1]));
            let _ = writeln!(
                shapes,
                r#"<line class="sole" data-name="{}" x1="{}" y1="{}" x2="{}" y2="{}" stroke="{REACTION_COLOUR}" stroke-width="5" stroke-opacity="0.45" stroke-linecap="round"/>"#,
                escape(contact.name),
                n(a[0]),
                n(a[1]),
                n(b[0]),
                n(b[1])
            );
        }
        let _ = writeln!(
            shapes,
            r#"<circle class="contact" data-name="{}" data-x="{}" data-y="{}" cx="{}" cy="{}" r="3" fill="{REACTION_COLOUR}"><title>contact {0}</title></circle>"#,
            escape(contact.name),
            contact.point[0],
            contact.point[1],
            n(at[0]),
            n(at[1])
        );
        // The reactions act along the world axes (they hold the point's x and y), so the
        // arrows do too, whatever the body's angle; y is up, so the normal points up.
        let tangential_tip = [at[0] + REACTION_ARROW, at[1]];
        let normal_tip = [at[0], at[1] - REACTION_ARROW];
        arrow(shapes, at, tangential_tip, REACTION_COLOUR);
        arrow(shapes, at, normal_tip, REACTION_COLOUR);
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="11" fill="{REACTION_COLOUR}">{}</text>"#,
            n(tangential_tip[0] + 4.0),
            n(tangential_tip[1] + 4.0),
            escape(contact.tangential)
        );
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="11" text-anchor="middle" fill="{REACTION_COLOUR}">{}</text>"#,
            n(normal_tip[0]),
            n(normal_tip[1] - 5.0),
            escape(contact.normal)
        );
        if let Some(sole) = &contact.sole {
            // The moment is counter-clockwise positive, as every torque of a model is.
            let arc =
                Arc { centre: at, radius: arcs.next(at), start: 0.25 * PI, sweep: MOMENT_SWEEP };
            arc_arrow(shapes, labels, arc, REACTION_COLOUR, sole.moment);
        }
    }
}

/// Each force element as a zigzag (a spring's sign) between its two points, labelled with
/// its name; the line carries both points in metres.
fn force_marks(scene: &Scene<'_>, view: &View, shapes: &mut String, labels: &mut String) {
    for force in &scene.forces {
        let (a, b) = (view.at(force.ends[0]), view.at(force.ends[1]));
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy);
        // Six teeth across the middle of the gap, square to it; a gap of zero (the points at
        // rest on each other) is a dot.
        let (ux, uy) = if length > 0.0 { (dx / length, dy / length) } else { (1.0, 0.0) };
        let mut path = format!("M {} {}", n(a[0]), n(a[1]));
        for k in 1..=12 {
            let along = 0.2 + 0.6 * f64::from(k) / 13.0;
            let side = FORCE_TOOTH * if k % 2 == 0 { -1.0 } else { 1.0 };
            let point = [a[0] + along * dx - side * uy, a[1] + along * dy + side * ux];
            let _ = write!(path, " L {} {}", n(point[0]), n(point[1]));
        }
        let _ = write!(path, " L {} {}", n(b[0]), n(b[1]));
        let _ = writeln!(
            shapes,
            r#"<path class="force" data-name="{}" data-x1="{}" data-y1="{}" data-x2="{}" data-y2="{}" d="{path}" fill="none" stroke="{FORCE_COLOUR}" stroke-width="1.5"><title>force {0}</title></path>"#,
            escape(force.name),
            force.ends[0][0],
            force.ends[0][1],
            force.ends[1][0],
            force.ends[1][1]
        );
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="11" fill="{FORCE_COLOUR}">{}</text>"#,
            n(0.5 * (a[0] + b[0]) + FORCE_TOOTH + 4.0),
            n(0.5 * (a[1] + b[1]) - FORCE_TOOTH - 4.0),
            escape(force.name)
        );
    }
}

/// Each loop as a pin: a double ring at its first point, and a dashed line to its second
/// where the loop does not close at the pose; labelled with its name, both points in metres on
/// the mark.
fn loop_marks(scene: &Scene<'_>, view: &View, shapes: &mut String, labels: &mut String) {
    for closing in &scene.loops {
        let (a, b) = (view.at(closing.ends[0]), view.at(closing.ends[1]));
        let _ = writeln!(
            shapes,
            r#"<g class="loop" data-name="{}" data-x1="{}" data-y1="{}" data-x2="{}" data-y2="{}"><title>loop {0}</title><circle cx="{}" cy="{}" r="{LOOP_PIN}" fill="none" stroke="{LOOP_COLOUR}" stroke-width="1.5"/><circle cx="{5}" cy="{6}" r="{}" fill="none" stroke="{LOOP_COLOUR}" stroke-width="1"/><line x1="{5}" y1="{6}" x2="{}" y2="{}" stroke="{LOOP_COLOUR}" stroke-width="1" stroke-dasharray="3 2"/></g>"#,
            escape(closing.name),
            closing.ends[0][0],
            closing.ends[0][1],
            closing.ends[1][0],
            closing.ends[1][1],
            n(a[0]),
            n(a[1]),
            LOOP_PIN / 2.0,
            n(b[0]),
            n(b[1])
        );
        let _ = writeln!(
            labels,
            r#"<text x="{}" y="{}" font-size="11" fill="{LOOP_COLOUR}">{}</text>"#,
            n(a[0] + LOOP_PIN + 4.0),
            n(a[1] + LOOP_PIN + 10.0),
            escape(closing.name)
        );
    }
}

// Layout, in pixels.
/// The longer side of the model's extent.
const DRAWING: f64 = 560.0;
/// Around the model's extent: room for the reaction arrows, arcs and labels.
const MARGIN: f64 = 90.0;
/// Wide enough for the title and the legend whatever the model's shape.
const MIN_WIDTH: f64 = 720.0;
/// Below the drawing: the scale bar and the legend.
const FOOTER: f64 = 76.0;
/// A drawing whose marks are all within this many metres still gets a sensible scale.
const MIN_SPAN: f64 = 0.2;
const POSE_VALUES_PER_LINE: usize = 4;
const HATCH_STEP: f64 = 14.0;
const REACTION_ARROW: f64 = 50.0;
/// Radii of a mass mark: (lightest, heaviest).
const MASS_RADIUS: (f64, f64) = (2.5, 10.0);
/// The first arc at a point and how much further out each next one there is.
const ARC_RADIUS: (f64, f64) = (20.0, 11.0);
const ANGLE_SWEEP: f64 = PI / 3.0;
const MOMENT_SWEEP: f64 = 1.5 * PI;
const BODY_COLOUR: &str = "#1f77b4";
const REACTION_COLOUR: &str = "#d62728";
const ANGLE_COLOUR: &str = "#2ca02c";
const POINT_MASS_COLOUR: &str = "#9467bd";
const POINT_COLOUR: &str = "#ff7f0e";
const FORCE_COLOUR: &str = "#8c564b";
/// Half the width of a force element's zigzag.
const FORCE_TOOTH: f64 = 5.0;
const LOOP_COLOUR: &str = "#17becf";
/// The outer radius of a loop's pin.
const LOOP_PIN: f64 = 6.0;

/// The map from world metres to pixels: uniform scale, y flipped so that up is up.
struct View {
    x_min: f64,
    y_max: f64,
    /// Pixels per metre.
    scale: f64,
    left: f64,
    top: f64,
    width: f64,
    height: f64,
}

impl View {
    /// A view of every position and the ground (y = 0), under `header_lines` of title.
    fn fit(
        positions: impl Iterator<Item = [f64; 2]>,
        header_lines: usize,
    ) -> Result<View, BeyondScale> {
        let (mut x_lo, mut x_hi, mut y_lo, mut y_hi) = (f64::MAX, f64::MIN, 0.0f64, 0.0f64);
        for [x, y] in positions {
            x_lo = x_lo.min(x);
            x_hi = x_hi.max(x);
            y_lo = y_lo.min(y);
            y_hi = y_hi.max(y);
        }
        if x_lo > x_hi {
            (x_lo, x_hi) = (0.0, 0.0);
        }
        let (x_span, y_span) = (x_hi - x_lo, y_hi - y_lo);
        if !(x_span.is_finite() && y_span.is_finite()) {
            return Err(BeyondScale);
        }
        let (x_span, y_span) = (x_span.max(MIN_SPAN), y_span.max(MIN_SPAN));
        let x_min = x_lo + (x_hi - x_lo) / 2.0 - x_span / 2.0;
        let y_max = y_lo + (y_hi - y_lo) / 2.0 + y_span / 2.0;
        let scale = DRAWING / x_span.max(y_span);
        let width = (x_span * scale + 2.0 * MARGIN).max(MIN_WIDTH);
        let top = 24.0 + 16.0 * header_lines as f64 + MARGIN;
        Ok(View {
            x_min,
            y_max,
            scale,
            left: (width - x_span * scale) / 2.0,
            top,
            width,
            height: top + y_span * scale + MARGIN + FOOTER,
        })
    }

    fn x(&self, x: f64) -> f64 {
        self.left + (x - self.x_min) * self.scale
    }

    fn y(&self, y: f64) -> f64 {
        self.top + (self.y_max - y) * self.scale
    }

    fn at(&self, position: [f64; 2]) -> [f64; 2] {
        [self.x(position[0]), self.y(position[1])]
    }
}

/// Radii for arcs drawn around points, so that arcs sharing a point (a foot's angle, the
/// shin's angle and the contact moment all at the ankle) nest instead of overlapping.
#[derive(Default)]
struct ArcRadii {
    used: Vec<([f64; 2], usize)>,
}

impl ArcRadii {
    fn next(&mut self, centre: [f64; 2]) -> f64 {
        let near = |p: &[f64; 2]| (p[0] - centre[0]).hypot(p[1] - centre[1]) < 1.0;
        let count = match self.used.iter_mut().find(|(p, _)| near(p)) {
            Some((_, count)) => {
                *count += 1;
                *count - 1
            }
            None => {
                self.used.push((centre, 1));
                0
            }
        };
        ARC_RADIUS.0 + ARC_RADIUS.1 * count as f64
    }
}

/// The line y = 0 across the drawing, hatched below.
fn ground(view: &View, svg: &mut String) {
    let y = view.y(0.0);
    let (left, right) = (10.0, view.width - 10.0);
    let _ = writeln!(
        svg,
        r##"<line class="ground" data-y="0" x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="#444" stroke-width="1.5"/>"##,
        n(left),
        n(y),
        n(right)
    );
    // Hatching below the line, the drawing convention for a fixed support.
    let mut hatching = String::new();
    let mut x = left + HATCH_STEP;
    while x <= right {
        let _ = write!(hatching, "M {} {} l -{2} {2} ", n(x), n(y), n(HATCH_STEP * 0.6));
        x += HATCH_STEP;
    }
    let _ = writeln!(svg, r##"<path d="{}" stroke="#999"/>"##, hatching.trim_end());
}

/// A straight arrow in pixels, head at `to`.
fn arrow(svg: &mut String, from: [f64; 2], to: [f64; 2], colour: &str) {
    let _ = writeln!(
        svg,
        r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{colour}" stroke-width="1.6"/>"#,
        n(from[0]),
        n(from[1]),
        n(to[0]),
        n(to[1])
    );
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let length = dx.hypot(dy).max(f64::MIN_POSITIVE);
    arrow_head(svg, to, [dx / length, dy / length], colour);
}

/// A filled arrow head with its tip at `tip`, pointing along the unit vector `direction`
/// (pixels).
fn arrow_head(svg: &mut String, tip: [f64; 2], direction: [f64; 2], colour: &str) {
    let (back, side) = (8.0, 3.5);
    let base = [tip[0] - back * direction[0], tip[1] - back * direction[1]];
    let normal = [-direction[1], direction[0]];
    let _ = writeln!(
        svg,
        r#"<polygon points="{},{} {},{} {},{}" fill="{colour}"/>"#,
        n(tip[0]),
        n(tip[1]),
        n(base[0] + side * normal[0]),
        n(base[1] + side * normal[1]),
        n(base[0] - side * normal[0]),
        n(base[1] - side * normal[1])
    );
}

/// An arc around `centre` (pixels) at `radius`, from the world direction `start`, turning by
/// `sweep` radians (counter-clockwise as seen when positive).
struct Arc {
    centre: [f64; 2],
    radius: f64,
    start: f64,
    sweep: f64,
}

/// `arc` drawn as an arrow into `svg`, with `text` in `labels` just outside its head.
fn arc_arrow(svg: &mut String, labels: &mut String, arc: Arc, colour: &str, text: &str) {
    let Arc { centre, radius, start, sweep } = arc;
    // A world direction at this radius, in pixels (y flipped).
    let on_circle = |angle: f64, r: f64| [centre[0] + r * angle.cos(), centre[1] - r * angle.sin()];
    let end = start + sweep;
    let (from, to) = (on_circle(start, radius), on_circle(end, radius));
    let large_arc = u8::from(sweep.abs() > PI);
    // SVG's sweep flag 1 turns clockwise on the screen, which is clockwise in the world too.
    let clockwise = u8::from(sweep < 0.0);
    let _ = writeln!(
        svg,
        r#"<path d="M {} {} A {} {} 0 {large_arc} {clockwise} {} {}" fill="none" stroke="{colour}" stroke-width="1.4"/>"#,
        n(from[0]),
        n(from[1]),
        n(radius),
        n(radius),
        n(to[0]),
        n(to[1])
    );
    let turning = sweep.signum();
    let tangent = [-turning * end.sin(), -turning * end.cos()];
    arrow_head(svg, to, tangent, colour);
    let label = on_circle(end, radius + 12.0);
    let _ = writeln!(
        labels,
        r#"<text x="{}" y="{}" font-size="11" text-anchor="middle" fill="{colour}">{}</text>"#,
        n(label[0]),
        n(label[1] + 4.0),
        escape(text)
    );
}

/// A bar of a round number of metres (1, 2 or 5 times a power of ten, about a quarter of
/// the drawing) under the drawing, and the legend.
fn scale_bar(view: &View, shapes: &mut String, labels: &mut String) {
    let quarter = DRAWING / view.scale / 4.0;
    let power = 10f64.powf(quarter.log10().floor());
    let metres = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|step| step * power)
        .find(|length| *length <= quarter)
        .unwrap_or(power);
    let (left, y) = (20.0, view.height - 44.0);
    let right = left + metres * view.scale;
    let _ = writeln!(
        shapes,
        r##"<line class="scale-bar" data-metres="{metres}" x1="{}" y1="{}" x2="{}" y2="{1}" stroke="#222" stroke-width="2"/>"##,
        n(left),
        n(y),
        n(right)
    );
    for x in [left, right] {
        let _ = writeln!(
            shapes,
            r##"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="#222" stroke-width="1.5"/>"##,
            n(x),
            n(y - 4.0),
            n(y + 4.0)
        );
    }
    let _ = writeln!(
        labels,
        r#"<text x="{}" y="{}" text-anchor="middle">{} m</text>"#,
        n((left + right) / 2.0),
        n(y - 8.0),
        readable(metres)
    );
    let legend = [
        "○ joint   ● centre of mass (area grows with mass; hollow: massless)   ■ point mass   • point",
        "red: a contact's reactions (normal, tangential, moment)   green: the positive sense of an angle",
    ];
    for (line, text) in legend.iter().enumerate() {
        let _ = writeln!(
            labels,
            r##"<text x="{}" y="{}" font-size="11" fill="#444">{}</text>"##,
            n(left),
            n(view.height - 26.0 + 14.0 * line as f64),
            escape(text)
        );
    }
}

/// A pixel coordinate: two decimals are a hundredth of a pixel.
fn n(value: f64) -> String {
    format!("{value:.2}")
}

/// A number for a person: four decimals at most, trailing zeros dropped, and scientific
/// notation outside 0.001 to a million.
fn readable(value: f64) -> String {
    let trim = |text: String| {
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    };
    if value == 0.0 {
        "0".into()
    } else if (1e-3..1e6).contains(&value.abs()) {
        trim(format!("{value:.4}"))
    } else {
        let text = format!("{value:.3e}");
        match text.split_once('e') {
            Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa.to_string())),
            None => text,
        }
    }
}
