//! The structure fingerprint of a model: a SHA-256 over everything the generated code
//! depends on, leaving out what it does not (the values of given parameters, docs,
//! descriptions, comments, layout, reference poses, variants).
//!
//! Two model files with the same fingerprint have the same generated functions of
//! (parameters, q, q̇, q̈), so compiled code built from one runs the other with the other's
//! parameter values: a file that differs from a built one only in its numbers needs no
//! rebuild. (The sign a precomputed coefficient is written with follows the file's values,
//! but it is the same in the coefficient's definition and in its uses, so either file's
//! code computes the same functions.) Every field of the model is named below (destructured, so that a new field
//! does not compile until it is placed on one side or the other); a field that is left out
//! is so on purpose, with the reason.

use exo_model_spec::Model;
use exo_model_spec::expr::Expr;
use exo_model_spec::model::{
    AngleConvention, Attachment, Body, Contact, ContactKind, Coordinate, CoordinateKind, Drive,
    ForceElement, ForceKind, Loop, Parameter, ParameterDefinition, Phase, Point, PointMass, Spring,
};
use sha2::{Digest, Sha256};

/// The fingerprint, as `structure-v2:<hex>`. The version changes whenever the emitter's
/// output for the same structure changes, so that old compiled code is never matched.
pub fn fingerprint(model: &Model) -> String {
    let digest: String =
        Sha256::digest(canonical(model).as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
    format!("structure-v2:{digest}")
}

/// The SHA-256 of a model file's text, in hex: what a generated module names as its source.
pub fn source_digest(source_text: &str) -> String {
    Sha256::digest(source_text.as_bytes()).iter().map(|byte| format!("{byte:02x}")).collect()
}

/// The canonical text the fingerprint hashes, one item per line.
pub fn canonical(model: &Model) -> String {
    let Model {
        name,
        // Docs and the file itself do not enter the equations.
        description: _,
        source: _,
        gravity,
        parameters,
        coordinates,
        bodies,
        point_masses,
        actuators,
        springs,
        forces,
        contacts,
        loops,
        phases,
        // Variants are sets of parameter values, which the generated code takes at run time.
        variants: _,
    } = model;
    let mut text = String::new();
    let mut line = |parts: &[&str]| {
        text.push_str(&parts.join(" "));
        text.push('\n');
    };
    line(&["model", name]);
    line(&["gravity", &vector(gravity)]);
    for parameter in parameters {
        let Parameter { name, span: _, definition, unit, doc: _ } = parameter;
        let definition = match definition {
            // The value is only the default of the generated `Params`.
            ParameterDefinition::Value(_) => "given".to_string(),
            ParameterDefinition::Derived(expr) => format!("derived {}", text_of(expr)),
        };
        line(&["parameter", name, unit.as_deref().unwrap_or("-"), &definition]);
    }
    for coordinate in coordinates {
        let Coordinate { name, span: _, kind, doc: _, reference } = coordinate;
        let kind = match kind {
            CoordinateKind::Length => "length".to_string(),
            CoordinateKind::Angle(AngleConvention { from, positive }) => {
                format!("angle {} {}", from.name(), positive.name())
            }
        };
        // The reference pose serves summaries, not the equations, except that a model's
        // loops are solved from it (the description's `reference`): there it is structure.
        if loops.is_empty() {
            line(&["coordinate", name, &kind]);
        } else {
            line(&["coordinate", name, &kind, &text_of(reference)]);
        }
    }
    for body in bodies {
        let Body {
            name,
            span: _,
            parent,
            joint,
            joint_point,
            angle,
            mass,
            com,
            inertia,
            points,
            doc: _,
        } = body;
        line(&[
            "body",
            name,
            &attachment(model, *parent),
            &vector(joint),
            joint_point.as_deref().unwrap_or("-"),
            &text_of(angle),
            &text_of(mass),
            &vector(com),
            &text_of(inertia),
        ]);
        for Point { name, span: _, position } in points {
            line(&["point", name, &vector(position)]);
        }
    }
    for point_mass in point_masses {
        let PointMass { name, span: _, body, position, mass, doc: _ } = point_mass;
        let body = &model.bodies[body.0].name;
        line(&["point_mass", name, body, &vector(position), &text_of(mass)]);
    }
    for actuator in actuators {
        let exo_model_spec::model::Actuator { name, span: _, between, drive, doc: _ } = actuator;
        line(&["actuator", name, &attachment(model, between[0]), &attachment(model, between[1])]);
        // A model without drives keeps its fingerprint: the line is written only for one.
        if let Some(Drive { gear_ratio, rotor_inertia, max_torque, max_speed }) = drive {
            let optional = |e: &Option<Expr>| e.as_ref().map_or("-".to_string(), text_of);
            line(&[
                "drive",
                &text_of(gear_ratio),
                &optional(rotor_inertia),
                &optional(max_torque),
                &optional(max_speed),
            ]);
        }
    }
    for spring in springs {
        let Spring { name, span: _, between, torque, phases: active, doc: _ } = spring;
        let active = match active {
            None => "all".to_string(),
            Some(ids) => {
                ids.iter().map(|id| phases[id.0].name.as_str()).collect::<Vec<_>>().join(",")
            }
        };
        line(&[
            "spring",
            name,
            &attachment(model, between[0]),
            &attachment(model, between[1]),
            &text_of(torque),
            &active,
        ]);
    }
    for force in forces {
        let ForceElement { name, span: _, between, at, kind, max_force, doc: _ } = force;
        let kind = match kind {
            ForceKind::Bushing { stiffness, damping, frame } => format!(
                "bushing {} {} {}",
                vector(stiffness),
                vector(damping),
                attachment(model, *frame)
            ),
            ForceKind::Spring { stiffness, damping, rest_length } => format!(
                "spring {} {} {}",
                text_of(stiffness),
                text_of(damping),
                text_of(rest_length)
            ),
        };
        line(&[
            "force",
            name,
            &attachment(model, between[0]),
            &attachment(model, between[1]),
            &vector(&at[0]),
            &vector(&at[1]),
            &kind,
            &max_force.as_ref().map_or("-".to_string(), text_of),
        ]);
    }
    for contact in contacts {
        let Contact {
            name,
            span: _,
            body,
            point,
            point_name,
            kind,
            tangential,
            normal,
            friction,
            doc: _,
        } = contact;
        let kind = match kind {
            ContactKind::Point => "point".to_string(),
            ContactKind::Flat { moment, half_length } => {
                format!("flat {moment} {}", text_of(half_length))
            }
        };
        let friction = friction.as_ref().map_or("-".to_string(), text_of);
        line(&[
            "contact",
            name,
            &model.bodies[body.0].name,
            &vector(point),
            point_name.as_deref().unwrap_or("-"),
            &kind,
            tangential,
            normal,
            &friction,
        ]);
    }
    for closing in loops {
        let Loop { name, span: _, bodies, at, reactions, doc: _ } = closing;
        line(&[
            "loop",
            name,
            &attachment(model, bodies[0]),
            &attachment(model, bodies[1]),
            &vector(&at[0]),
            &vector(&at[1]),
            &reactions[0],
            &reactions[1],
        ]);
    }
    for phase in phases {
        let Phase { name, span: _, contacts: active, doc: _ } = phase;
        let active: Vec<&str> = active.iter().map(|id| contacts[id.0].name.as_str()).collect();
        line(&["phase", name, &active.join(",")]);
    }
    text
}

/// An expression as its canonical text: fully parenthesised where needed, numbers as
/// written (two spellings of one number count as different structures, which only costs a
/// fallback to the interpreter, never a wrong match).
fn text_of(expr: &Expr) -> String {
    format!("({expr})")
}

fn vector(v: &[Expr; 2]) -> String {
    format!("[{}, {}]", text_of(&v[0]), text_of(&v[1]))
}

fn attachment(model: &Model, attachment: Attachment) -> String {
    match attachment {
        Attachment::Ground => "ground".to_string(),
        Attachment::Body(id) => model.bodies[id.0].name.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::PENDULUM;

    fn of(text: &str) -> String {
        fingerprint(&exo_model_spec::load_str(text, "pendulum.yaml").expect("loads"))
    }

    #[test]
    fn numbers_docs_and_comments_leave_the_fingerprint_alone() {
        let base = of(PENDULUM);
        let renumbered = PENDULUM.replace("value: 2,", "value: 3.5,").replace(
            "drive: {between: [ground, rod]}",
            "drive: {between: [ground, rod], doc: a motor}",
        );
        assert_eq!(of(&renumbered), base);
        assert_eq!(of(&format!("# a comment\n{PENDULUM}\n\n")), base);
        let spaced = PENDULUM.replace("derived: m*l^2/12", "derived:   m * l ^ 2 / 12");
        assert_eq!(of(&spaced), base);
    }

    #[test]
    fn anything_the_equations_read_changes_it() {
        let base = of(PENDULUM);
        for (from, to) in [
            ("com: [l/2, 0]", "com: [l/3, 0]"),
            ("angle: theta, mass", "angle: 2*theta, mass"),
            ("unit: kg}", "unit: kg*m}"),
            ("gravity: [0, -g]", "gravity: [-g, 0]"),
            ("name: pendulum", "name: pendulum2"),
        ] {
            let changed = PENDULUM.replace(from, to);
            assert_ne!(changed, PENDULUM, "{from}");
            assert_ne!(of(&changed), base, "{from} → {to}");
        }
    }
}
