//! The model's description as the interface gives it ([`ModelInfo`]): the same for the
//! compiled backend (the `INFO` of a generated module) and the interpreter.

use exo_interface::{
    ActuatorId, ClosedFormInfo, ContactId, ContactInfo, ContactReactions, CoordinateId,
    CoordinateInfo, DriveInfo, ForceInfo, List, LoopInfo, LoopReactions, ModelInfo, ParameterInfo,
    ParameterSource, PhaseContact, PhaseInfo, QuantityInfo, ReactionId, Rule, Text,
};
use exo_model_spec::Model;
use exo_model_spec::checks::{Bound, physical_quantities};
use exo_model_spec::kinematics::Evaluator;
use exo_model_spec::model::{ContactKind, CoordinateKind, ParameterDefinition};

use crate::ir::PhaseIr;

/// What the model is made of, as the interface describes it.
pub(crate) fn describe(model: &Model, ir_phases: &[PhaseIr], points: &[String]) -> ModelInfo {
    let mut given = 0;
    let parameters: Vec<ParameterInfo> = model
        .parameters
        .iter()
        .map(|p| ParameterInfo {
            name: p.name.clone().into(),
            unit: p.unit.clone().map(Text::from),
            source: match p.definition {
                ParameterDefinition::Value(file_value) => {
                    given += 1;
                    ParameterSource::Given { place: given - 1, file_value }
                }
                ParameterDefinition::Derived(_) => ParameterSource::Derived,
            },
            positive: p.positive_kind().is_some(),
        })
        .collect();
    let quantities = physical_quantities(model);
    let place = |what: String| quantities.iter().position(|q| q.what == what);
    let contacts: Vec<ContactInfo> = model
        .contacts
        .iter()
        .map(|c| {
            let moment = match &c.kind {
                ContactKind::Point => None,
                ContactKind::Flat { moment, .. } => Some(moment.clone().into()),
            };
            ContactInfo {
                name: c.name.clone().into(),
                kind: match c.kind {
                    ContactKind::Point => exo_interface::ContactKind::Point,
                    ContactKind::Flat { .. } => exo_interface::ContactKind::Flat,
                },
                body: model.bodies[c.body.0].name.clone().into(),
                point: c.point_name.clone().map(Text::from),
                position: [c.point[0].to_string().into(), c.point[1].to_string().into()],
                tangential: c.tangential.clone().into(),
                normal: c.normal.clone().into(),
                moment,
                friction: place(format!("the friction coefficient of contact `{}`", c.name)),
                half_length: place(format!("the half-length of contact `{}`", c.name)),
            }
        })
        .collect();
    let forces: Vec<ForceInfo> = model
        .forces
        .iter()
        .map(|f| ForceInfo {
            name: f.name.clone().into(),
            bodies: f.between.map(|b| Text::from(model.attachment_name(b).to_string())),
            max_force: place(format!("the force limit of force `{}`", f.name)),
        })
        .collect();
    let loops: Vec<LoopInfo> = model
        .loops
        .iter()
        .map(|l| LoopInfo {
            name: l.name.clone().into(),
            bodies: l.bodies.map(|b| Text::from(model.attachment_name(b).to_string())),
            at: [0, 1].map(|k| [0, 1].map(|axis| Text::from(l.at[k][axis].to_string()))),
            reactions: l.reactions.clone().map(Text::from),
        })
        .collect();
    let texts = |values: &[String]| -> List<Text> {
        values.iter().cloned().map(Text::from).collect::<Vec<_>>().into()
    };
    let phases: Vec<PhaseInfo> = model
        .phases
        .iter()
        .zip(ir_phases)
        .map(|(phase, derived)| {
            let row =
                |name: &str| derived.reactions.iter().position(|r| r == name).map(ReactionId::new);
            let contacts: Vec<PhaseContact> = phase
                .contacts
                .iter()
                .filter_map(|&id| {
                    let c = &model.contacts[id.0];
                    let moment = match &c.kind {
                        ContactKind::Point => None,
                        ContactKind::Flat { moment, .. } => Some(row(moment)?),
                    };
                    Some(PhaseContact {
                        contact: ContactId::new(id.0),
                        reactions: ContactReactions {
                            tangential: row(&c.tangential)?,
                            normal: row(&c.normal)?,
                            moment,
                        },
                    })
                })
                .collect();
            let loops: Vec<LoopReactions> = model
                .loops
                .iter()
                .filter_map(|l| {
                    Some(LoopReactions { x: row(&l.reactions[0])?, y: row(&l.reactions[1])? })
                })
                .collect();
            PhaseInfo {
                name: phase.name.clone().into(),
                contacts: contacts.into(),
                loops: loops.into(),
                constraints: texts(&derived.constraints),
                reactions: texts(&derived.reactions),
                columns: texts(&derived.columns),
                springs: texts(&derived.springs),
                closed_form: derived.closed_form.as_ref().map(|closed| ClosedFormInfo {
                    free: closed
                        .free
                        .iter()
                        .copied()
                        .map(CoordinateId::new)
                        .collect::<Vec<_>>()
                        .into(),
                }),
            }
        })
        .collect();
    // A file that loaded has a reference pose; zeros stand in only where it overflows.
    let reference = exo_model_spec::ParameterValues::new(model, &[])
        .ok()
        .and_then(|values| Evaluator::new(model, values).reference_pose().ok())
        .filter(|pose| pose.iter().all(|v| v.is_finite()))
        .unwrap_or_else(|| vec![0.0; model.coordinates.len()]);
    let coordinates: Vec<CoordinateInfo> = model
        .coordinates
        .iter()
        .zip(reference)
        .map(|(c, reference)| CoordinateInfo {
            name: c.name.clone().into(),
            angle: matches!(c.kind, CoordinateKind::Angle(_)),
            reference,
        })
        .collect();
    let quantities: Vec<QuantityInfo> = quantities
        .iter()
        .map(|q| QuantityInfo {
            what: q.what.clone().into(),
            rule: match q.bound {
                Bound::Positive => Rule::Positive,
                Bound::NonNegative => Rule::NonNegative,
            },
        })
        .collect();
    let drives: Vec<DriveInfo> = model
        .actuators
        .iter()
        .enumerate()
        .filter_map(|(k, actuator)| {
            let drive = actuator.drive.as_ref()?;
            let owner = format!("actuator `{}`", actuator.name);
            let of = |what: &str| place(format!("the {what} of {owner}"));
            Some(DriveInfo {
                actuator: ActuatorId::new(k),
                gear_ratio: of("gear ratio")?,
                rotor_inertia: drive.rotor_inertia.as_ref().and_then(|_| of("rotor inertia")),
                max_torque: drive.max_torque.as_ref().and_then(|_| of("motor torque limit")),
                max_speed: drive.max_speed.as_ref().and_then(|_| of("motor speed limit")),
            })
        })
        .collect();
    ModelInfo {
        name: model.name.clone().into(),
        structure: crate::fingerprint::fingerprint(model).into(),
        source_sha256: crate::fingerprint::source_digest(&model.source.text).into(),
        coordinates: coordinates.into(),
        actuators: model
            .actuators
            .iter()
            .map(|a| Text::from(a.name.clone()))
            .collect::<Vec<_>>()
            .into(),
        springs: model
            .springs
            .iter()
            .map(|s| Text::from(s.name.clone()))
            .collect::<Vec<_>>()
            .into(),
        parameters: parameters.into(),
        points: texts(points),
        quantities: quantities.into(),
        contacts: contacts.into(),
        forces: forces.into(),
        loops: loops.into(),
        phases: phases.into(),
        drives: drives.into(),
    }
}
