# A knee-ankle-foot orthosis on one leg with its wearer's trunk: a geometry neither paper
# has. Unlike paper A it uses relative joint angles (ankle, knee, hip measured from the
# parent link), a flat foot whose sole lies below and ahead of the ankle, a passive ankle
# with a spring-damper (a torque law using a rate), knee and hip driven by geared motors
# whose rotors add to the mass matrix, and a battery pack on the thigh cuff. The numbers are
# typical adult values, not from a paper.
name: knee_ankle_orthosis
description: >-
  Single-leg knee-ankle-foot orthosis with trunk: foot on the floor, passive spring-damper
  ankle, actuated knee and hip; relative joint angles.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  m_foot:  {value: 1.2, unit: kg, doc: foot with the orthosis foot plate}
  m_shank: {value: 3.6, unit: kg, doc: shank with the orthosis shank shell}
  m_thigh: {value: 8.5, unit: kg, doc: thigh with the orthosis thigh cuff}
  m_trunk: {value: 42, unit: kg, doc: "trunk, head and arms"}
  m_battery: {value: 1.5, unit: kg, doc: battery pack on the thigh cuff}
  foot_com: {value: 0.06, unit: m, doc: foot centre of mass ahead of the ankle}
  ankle_height: {value: 0.08, unit: m, doc: ankle above the sole}
  sole_offset: {value: 0.05, unit: m, doc: middle of the sole ahead of the ankle}
  shank_length: {value: 0.43, unit: m}
  thigh_length: {value: 0.45, unit: m}
  trunk_com: {value: 0.32, unit: m, doc: trunk centre of mass above the hip}
  battery_height: {value: 0.15, unit: m, doc: battery below the hip along the thigh}
  I_foot:  {value: 0.006, unit: kg*m^2}
  I_shank: {derived: m_shank*shank_length^2/12, unit: kg*m^2, doc: uniform shank}
  I_thigh: {derived: m_thigh*thigh_length^2/12, unit: kg*m^2, doc: uniform thigh}
  I_trunk: {value: 1.9, unit: kg*m^2}
  k_ankle: {value: 180, unit: N*m/rad, doc: ankle spring}
  d_ankle: {value: 2.5, unit: N*m*s/rad, doc: ankle damper}
  a: {value: 0.11, unit: m, doc: half-length of the sole}
  f: {value: 0.6, unit: "1", doc: friction coefficient sole-floor}
  # Geared drives at the knee and the hip, with numbers typical of a 70 W flat brushless
  # motor behind a 100:1 strain-wave gear (not a particular product): a rotor of 1.8e-5
  # kg*m^2, which the gear reflects as 0.18 kg*m^2 at the joint, more than the thigh's own
  # central inertia (0.14 kg*m^2); 0.6 N*m peak torque and 6000 rpm at the motor.
  gear_ratio: {value: 100, unit: "1", doc: "motor turns per joint turn, knee and hip"}
  I_rotor: {value: 1.8e-5, unit: kg*m^2, doc: rotor inertia of each motor}
  motor_peak_torque: {value: 0.6, unit: N*m, doc: the motor's peak torque}
  motor_max_speed: {value: 628, unit: rad/s, doc: "the motor's highest speed (6000 rpm)"}

coordinates:
  x_a: {kind: length, doc: "ankle, horizontal"}
  y_a: {kind: length, reference: ankle_height, doc: "ankle, vertical"}
  phi_f: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: foot angle}
  theta_a: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: 0.05, doc: "ankle: shank from the foot's normal"}
  theta_k: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: -0.2, doc: "knee: thigh from the shank (flexion is negative)"}
  theta_h: {kind: angle, measured_from: parent_axis, positive: counterclockwise, reference: 0.15, doc: "hip: trunk from the thigh"}

bodies:
  foot:
    parent: ground
    at: [x_a, y_a]
    angle: phi_f
    mass: m_foot
    inertia: I_foot
    com: [foot_com, -ankle_height/2]
    points: {sole: [sole_offset, -ankle_height]}
  shank:
    parent: foot
    at: [0, 0]
    angle: phi_f + pi/2 + theta_a
    mass: m_shank
    inertia: I_shank
    com: [shank_length/2, 0]
    points: {knee: [shank_length, 0]}
  thigh:
    parent: shank
    at: knee
    angle: phi_f + pi/2 + theta_a + theta_k
    mass: m_thigh
    inertia: I_thigh
    com: [thigh_length/2, 0]
    points: {hip: [thigh_length, 0], battery: [thigh_length - battery_height, 0]}
  trunk:
    parent: thigh
    at: hip
    angle: phi_f + pi/2 + theta_a + theta_k + theta_h
    mass: m_trunk
    inertia: I_trunk
    com: [trunk_com, 0]

point_masses:
  battery: {body: thigh, at: battery, mass: m_battery}

actuators:
  knee: {between: [shank, thigh], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed}
  hip: {between: [thigh, trunk], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed}

springs:
  ankle: {between: [foot, shank], torque: -k_ankle*theta_a - d_ankle*theta_a_dot, doc: passive ankle spring-damper}

contacts:
  sole: {body: foot, point: sole, kind: flat, reactions: {tangential: F_s, normal: N_s, moment: M_s}, friction: f, half_length: a}

phases:
  stance: [sole]
  flight: []
