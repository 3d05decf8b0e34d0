//! A model at one pose as the marks of a drawing, in world metres: each body's joint, segment,
//! centre of mass and named points, point masses, contacts with their reaction directions and
//! soles, and where each angle coordinate turns the mechanism. Every position is checked
//! finite, so a renderer (the CLI's `exo draw`) writes only numbers; the geometry comes from
//! the numeric kinematics ([`crate::kinematics::Evaluator`]), nothing is derived.

use thiserror::Error;

use crate::diagnostic::{Diagnostic, Span};
use crate::expr::Expr;
use crate::kinematics::Evaluator;
use crate::model::{Attachment, ContactKind, CoordinateKind, Model, RotationSense, Vector};

/// Why a model has no drawing at a pose.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SceneError {
    /// An expression of the file that has no value at this pose; the message names its owner
    /// and the span is the expression's.
    #[error("{}", .0.message)]
    Expression(Diagnostic),
    /// A mark out of the reach of `f64`.
    #[error("{owner}: {what} is not at a finite position")]
    NonFinite { owner: String, what: String },
}

/// The model at one pose, in world metres: every mark a drawing of it has, each checked finite.
pub struct Scene<'m> {
    pub pose: Vec<f64>,
    pub bodies: Vec<BodyMarks<'m>>,
    pub point_masses: Vec<PointMassMark<'m>>,
    pub contacts: Vec<ContactMarks<'m>>,
    pub forces: Vec<PointPair<'m>>,
    /// The loops' pins: the two points a loop holds together (apart where it does not close).
    pub loops: Vec<PointPair<'m>>,
    pub angles: Vec<AngleMark<'m>>,
    /// Angle coordinates that no body's angle uses: they have no joint to be drawn at, so
    /// the title lists them.
    pub unplaced_angles: Vec<&'m str>,
}

pub struct BodyMarks<'m> {
    pub name: &'m str,
    pub joint: [f64; 2],
    /// The far end of the body's segment; the joint itself when everything is at the joint.
    pub end: [f64; 2],
    pub com: [f64; 2],
    pub mass: f64,
    pub points: Vec<(&'m str, [f64; 2])>,
}

pub struct PointMassMark<'m> {
    pub name: &'m str,
    pub position: [f64; 2],
    pub mass: f64,
}

/// A force element's or a loop's two points, the first body's then the second's.
pub struct PointPair<'m> {
    pub name: &'m str,
    pub ends: [[f64; 2]; 2],
}

pub struct ContactMarks<'m> {
    pub name: &'m str,
    pub point: [f64; 2],
    pub tangential: &'m str,
    pub normal: &'m str,
    pub sole: Option<Sole<'m>>,
}

/// The sole of a flat contact: its two ends and the name of its reaction moment.
pub struct Sole<'m> {
    pub moment: &'m str,
    pub ends: [[f64; 2]; 2],
}

pub struct AngleMark<'m> {
    pub coordinate: &'m str,
    pub joint: [f64; 2],
    /// The world angle of the axis of the body the coordinate turns, where the arc starts.
    pub axis: f64,
    pub sense: RotationSense,
}

impl<'m> Scene<'m> {
    /// The marks of `model` at `pose`, with the parameter values `evaluator` holds.
    pub fn at(
        model: &'m Model,
        evaluator: &Evaluator<'m>,
        pose: Vec<f64>,
    ) -> Result<Scene<'m>, SceneError> {
        // A value the file's expressions cannot give at this pose (a division by zero): the
        // diagnostic keeps its line, and its message names the expression's owner.
        let at_line = |d: Diagnostic| {
            let message = match owner_of(model, d.span) {
                Some(owner) => format!("{owner}: {}", d.message),
                None => d.message.clone(),
            };
            SceneError::Expression(Diagnostic { message, ..d })
        };
        let frames = evaluator.frames(&pose).map_err(at_line)?;
        let masses = evaluator.mass_elements(&pose).map_err(at_line)?;
        let parameter = |name: &str| model.parameter(name).map(|id| evaluator.parameters().get(id));
        let constant = |expr: &Expr| expr.eval(&parameter).map_err(at_line);
        let local = |vector: &Vector| -> Result<[f64; 2], SceneError> {
            Ok([constant(&vector[0])?, constant(&vector[1])?])
        };
        let finite = |owner: String, what: &str, position: [f64; 2]| {
            if position.iter().all(|v| v.is_finite()) {
                Ok(position)
            } else {
                Err(SceneError::NonFinite { owner, what: what.to_string() })
            }
        };

        let mut bodies = Vec::with_capacity(model.bodies.len());
        for ((body, frame), element) in model.bodies.iter().zip(&frames).zip(&masses) {
            let owner = || format!("body `{}`", body.name);
            let joint = finite(owner(), "its joint", frame.origin)?;
            let com = finite(owner(), "its centre of mass", element.position)?;
            let mut points = Vec::with_capacity(body.points.len());
            for point in &body.points {
                let position = frame.apply(local(&point.position)?);
                points.push((
                    point.name.as_str(),
                    finite(owner(), &format!("point `{}`", point.name), position)?,
                ));
            }
            let distance = |p: &[f64; 2]| (p[0] - joint[0]).hypot(p[1] - joint[1]);
            let end = points
                .iter()
                .map(|(_, p)| *p)
                .chain([com])
                .max_by(|a, b| distance(a).total_cmp(&distance(b)))
                .unwrap_or(joint);
            bodies.push(BodyMarks {
                name: &body.name,
                joint,
                end,
                com,
                mass: element.mass,
                points,
            });
        }
        let mut point_masses = Vec::with_capacity(model.point_masses.len());
        for (point_mass, element) in model.point_masses.iter().zip(&masses[model.bodies.len()..]) {
            let owner = format!("point mass `{}`", point_mass.name);
            point_masses.push(PointMassMark {
                name: &point_mass.name,
                position: finite(owner, "it", element.position)?,
                mass: element.mass,
            });
        }
        let mut contacts = Vec::with_capacity(model.contacts.len());
        for contact in &model.contacts {
            let frame = frames[contact.body.0];
            let owner = || format!("contact `{}`", contact.name);
            let point = finite(owner(), "its point", frame.apply(local(&contact.point)?))?;
            let sole = match &contact.kind {
                ContactKind::Point => None,
                ContactKind::Flat { moment, half_length } => {
                    let half_length = constant(half_length)?;
                    let end = |side: f64| {
                        let along = [
                            side * half_length * frame.angle.cos(),
                            side * half_length * frame.angle.sin(),
                        ];
                        finite(owner(), "its sole", [point[0] + along[0], point[1] + along[1]])
                    };
                    Some(Sole { moment, ends: [end(-1.0)?, end(1.0)?] })
                }
            };
            contacts.push(ContactMarks {
                name: &contact.name,
                point,
                tangential: &contact.tangential,
                normal: &contact.normal,
                sole,
            });
        }
        let pair = |name: &'m str, what: &str, bodies: &[Attachment; 2], at: &[Vector; 2]| {
            let mut ends = [[0.0; 2]; 2];
            for (end, (attachment, at)) in ends.iter_mut().zip(bodies.iter().zip(at)) {
                let position = match attachment {
                    Attachment::Ground => local(at)?,
                    Attachment::Body(id) => frames[id.0].apply(local(at)?),
                };
                *end = finite(format!("{what} `{name}`"), "a point", position)?;
            }
            Ok::<_, SceneError>(PointPair { name, ends })
        };
        let forces = model
            .forces
            .iter()
            .map(|f| pair(&f.name, "force", &f.between, &f.at))
            .collect::<Result<Vec<_>, _>>()?;
        let loops = model
            .loops
            .iter()
            .map(|l| pair(&l.name, "loop", &l.bodies, &l.at))
            .collect::<Result<Vec<_>, _>>()?;
        let mut angles = Vec::new();
        let mut unplaced_angles = Vec::new();
        for coordinate in &model.coordinates {
            let CoordinateKind::Angle(convention) = coordinate.kind else { continue };
            let turned = model.bodies.iter().position(|body| {
                body.angle.symbols().iter().any(|(name, _)| *name == coordinate.name)
            });
            match turned {
                Some(index) => angles.push(AngleMark {
                    coordinate: &coordinate.name,
                    joint: bodies[index].joint,
                    axis: frames[index].angle,
                    sense: convention.positive,
                }),
                None => unplaced_angles.push(coordinate.name.as_str()),
            }
        }
        Ok(Scene { pose, bodies, point_masses, contacts, forces, loops, angles, unplaced_angles })
    }
    /// Every world position the drawing marks, for fitting the view.
    pub fn positions(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        let bodies = self.bodies.iter().flat_map(|b| {
            [b.joint, b.end, b.com].into_iter().chain(b.points.iter().map(|(_, p)| *p))
        });
        let point_masses = self.point_masses.iter().map(|p| p.position);
        let contacts = self
            .contacts
            .iter()
            .flat_map(|c| std::iter::once(c.point).chain(c.sole.iter().flat_map(|sole| sole.ends)));
        let pairs = self.forces.iter().chain(&self.loops).flat_map(|f| f.ends);
        bodies.chain(point_masses).chain(contacts).chain(pairs)
    }
}

/// What the byte range `span` of the file is inside, named: the body, point mass, contact or
/// coordinate whose expression holds it (the messages of numeric evaluation name only the
/// expression).
pub fn owner_of(model: &Model, span: Span) -> Option<String> {
    let inside =
        |expr: &Expr| (expr.span.offset..expr.span.offset + expr.span.len).contains(&span.offset);
    let vector = |v: &Vector| v.iter().any(&inside);
    for body in &model.bodies {
        let points = body.points.iter().any(|p| vector(&p.position));
        if inside(&body.angle)
            || vector(&body.joint)
            || vector(&body.com)
            || inside(&body.mass)
            || points
        {
            return Some(format!("body `{}`", body.name));
        }
    }
    for point_mass in &model.point_masses {
        if vector(&point_mass.position) || inside(&point_mass.mass) {
            return Some(format!("point mass `{}`", point_mass.name));
        }
    }
    for force in &model.forces {
        if force.at.iter().any(vector) {
            return Some(format!("force `{}`", force.name));
        }
    }
    for closing in &model.loops {
        if closing.at.iter().any(vector) {
            return Some(format!("loop `{}`", closing.name));
        }
    }
    for contact in &model.contacts {
        let half_length = match &contact.kind {
            ContactKind::Flat { half_length, .. } => inside(half_length),
            ContactKind::Point => false,
        };
        if vector(&contact.point) || half_length {
            return Some(format!("contact `{}`", contact.name));
        }
    }
    model
        .coordinates
        .iter()
        .find(|c| inside(&c.reference))
        .map(|c| format!("the reference value of coordinate `{}`", c.name))
}
