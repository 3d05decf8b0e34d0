# A knee-assist exoskeleton on one leg with its wearer's trunk, for the example crate: the
# foot flat on the floor, motors at the ankle, knee and hip, a torsion spring in parallel
# with the knee motor that helps the knee extend, and a backpack on the trunk. Relative
# joint angles; typical adult numbers, not from a paper.
name: knee_assist
description: >-
  Knee-assist exoskeleton: flat foot, motorised ankle, knee and hip, a knee spring and a
  backpack; relative joint angles.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  m_foot:  {value: 1.1, unit: kg}
  m_shank: {value: 4.0, unit: kg, doc: shank with the exoskeleton shank link}
  m_thigh: {value: 9.0, unit: kg, doc: thigh with the exoskeleton thigh link}
  m_trunk: {value: 40, unit: kg, doc: "trunk, head and arms"}
  m_pack:  {value: 6, unit: kg, doc: backpack with the battery}
  shank_length: {value: 0.44, unit: m}
  thigh_length: {value: 0.46, unit: m}
  trunk_com: {value: 0.3, unit: m, doc: trunk centre of mass above the hip}
  pack_height: {value: 0.35, unit: m, doc: backpack above the hip}
  pack_offset: {value: 0.12, unit: m, doc: backpack behind the trunk's axis}
  I_foot:  {value: 0.005, unit: kg*m^2}
  I_shank: {derived: m_shank*shank_length^2/12, unit: kg*m^2}
  I_thigh: {derived: m_thigh*thigh_length^2/12, unit: kg*m^2}
  I_trunk: {value: 1.6, unit: kg*m^2}
  k_knee: {value: 40, unit: N*m/rad, doc: knee assist spring}
  knee_rest: {value: -0.1, unit: rad, doc: knee angle at which the spring is relaxed}
  a: {value: 0.1, unit: m, doc: half-length of the sole}
  f: {value: 0.6, unit: "1", doc: friction coefficient sole-floor}

coordinates:
  x: {kind: length, doc: "ankle, horizontal"}
  y: {kind: length, doc: "ankle, vertical"}
  phi: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: foot angle}
  ankle: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: 0.1, doc: shank from the foot's normal}
  knee: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: -0.3, doc: "thigh from the shank (flexion is negative)"}
  hip: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: 0.25, doc: trunk from the thigh}

bodies:
  foot: {parent: ground, at: [x, y], angle: phi, mass: m_foot, inertia: I_foot, com: [0.05, 0]}
  shank:
    parent: foot
    at: [0, 0]
    angle: phi + pi/2 + ankle
    mass: m_shank
    inertia: I_shank
    com: [shank_length/2, 0]
    points: {knee_joint: [shank_length, 0]}
  thigh:
    parent: shank
    at: knee_joint
    angle: phi + pi/2 + ankle + knee
    mass: m_thigh
    inertia: I_thigh
    com: [thigh_length/2, 0]
    points: {hip_joint: [thigh_length, 0]}
  trunk:
    parent: thigh
    at: hip_joint
    angle: phi + pi/2 + ankle + knee + hip
    mass: m_trunk
    inertia: I_trunk
    com: [trunk_com, 0]
    points: {pack: [pack_height, -pack_offset]}

point_masses:
  backpack: {body: trunk, at: pack, mass: m_pack}

actuators:
  ankle_motor: {between: [foot, shank]}
  knee_motor: {between: [shank, thigh]}
  hip_motor: {between: [thigh, trunk]}

springs:
  knee_spring: {between: [shank, thigh], torque: -k_knee*(knee - knee_rest)}

contacts:
  sole:
    body: foot
    point: [0, 0]
    kind: flat
    reactions: {tangential: F, normal: N, moment: M_sole}
    friction: f
    half_length: a

phases:
  stance: [sole]
