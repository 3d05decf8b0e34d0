# A lower-limb exoskeleton with its wearer, for standing up from a chair: both legs lumped
# into one (a symmetric motion), the feet flat on the floor, and geared motors at the ankle,
# the knee and the hip. A device neither paper has; what it is for is actuator sizing (`exo
# feasibility` with model-spec/scenarios/sit_to_stand.yaml): which peak and RMS torques,
# speeds and powers the drives must give, against the motors' limits.
#
# Sources of the numbers:
# - the wearer, 75 kg and 1.75 m, by Winter's anthropometric table (D. A. Winter,
#   Biomechanics and Motor Control of Human Movement): shank 0.0465 and thigh 0.100 of the
#   body mass each, head-arms-trunk 0.678; shank 0.246 and thigh 0.245 of the height long;
#   each centre of mass 0.433 of its segment from the proximal joint; radii of gyration about
#   the centre of mass 0.302 (shank) and 0.323 (thigh) of the segment's length;
# - taken, not from a source: the trunk's centre of mass 0.30 m above the hips and its
#   central inertia 2.5 kg*m^2, the ankle 8 cm above the sole, the exoskeleton's own segments
#   (2 kg shanks, 3 kg thighs, a 5 kg pelvis and back frame, as uniform bars);
# - the drives, typical of a 200 W brushless motor behind a 100:1 strain-wave gear (not a
#   particular product): a rotor of 3.3e-5 kg*m^2 (0.33 kg*m^2 at the joint, about the
#   shanks' own central inertia), 1.5 N*m peak torque and 5000 rpm at the motor.
name: sit_to_stand_exoskeleton
description: >-
  Lower-limb exoskeleton and wearer standing up, both legs lumped: flat feet on the floor,
  geared motors at the ankles, knees and hips; absolute angles from the horizontal.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  body_mass: {value: 75, unit: kg, doc: the wearer's mass}
  height: {value: 1.75, unit: m, doc: the wearer's height}
  m_foot: {value: 2.2, unit: kg, doc: "both feet with the exoskeleton's foot plates"}
  m_shank_exo: {value: 2, unit: kg, doc: "both exoskeleton shanks (taken)"}
  m_thigh_exo: {value: 3, unit: kg, doc: "both exoskeleton thighs (taken)"}
  m_frame: {value: 5, unit: kg, doc: "the exoskeleton's pelvis and back frame (taken)"}
  trunk_com: {value: 0.30, unit: m, doc: "the trunk's centre of mass above the hips (taken)"}
  I_trunk: {value: 2.5, unit: kg*m^2, doc: "the trunk's central inertia (taken)"}
  ankle_height: {value: 0.08, unit: m, doc: "the ankle above the sole (taken)"}
  sole_offset: {value: 0.05, unit: m, doc: the middle of the sole ahead of the ankle}
  a: {value: 0.11, unit: m, doc: half-length of the sole}
  f: {value: 0.6, unit: "1", doc: friction coefficient sole-floor}
  gear_ratio: {value: 100, unit: "1", doc: motor turns per joint turn}
  I_rotor: {value: 3.3e-5, unit: kg*m^2, doc: each motor's rotor inertia}
  motor_peak_torque: {value: 1.5, unit: N*m, doc: each motor's peak torque}
  motor_max_speed: {value: 524, unit: rad/s, doc: "each motor's highest speed (5000 rpm)"}

  shank_length: {derived: 0.246*height, unit: m, doc: knee to ankle (Winter)}
  thigh_length: {derived: 0.245*height, unit: m, doc: hip to knee (Winter)}
  m_shank_human: {derived: 2*0.0465*body_mass, unit: kg, doc: both shanks (Winter)}
  m_thigh_human: {derived: 2*0.100*body_mass, unit: kg, doc: both thighs (Winter)}
  m_shank: {derived: m_shank_human + m_shank_exo, unit: kg}
  m_thigh: {derived: m_thigh_human + m_thigh_exo, unit: kg}
  m_trunk: {derived: 0.678*body_mass + m_frame, unit: kg, doc: "head, arms and trunk (Winter) with the frame"}
  shank_com:
    derived: (m_shank_human*0.567*shank_length + m_shank_exo*shank_length/2)/m_shank
    unit: m
    doc: "the shanks' centre of mass above the ankle (Winter's 0.433 from the knee; the exoskeleton's at the middle)"
  thigh_com:
    derived: (m_thigh_human*0.567*thigh_length + m_thigh_exo*thigh_length/2)/m_thigh
    unit: m
    doc: the thighs' centre of mass above the knee
  I_shank:
    derived: m_shank_human*(0.302*shank_length)^2 + m_shank_human*(0.567*shank_length - shank_com)^2 + m_shank_exo*shank_length^2/12 + m_shank_exo*(shank_length/2 - shank_com)^2
    unit: kg*m^2
    doc: central inertia of both shanks (Winter's radius of gyration; parallel axes)
  I_thigh:
    derived: m_thigh_human*(0.323*thigh_length)^2 + m_thigh_human*(0.567*thigh_length - thigh_com)^2 + m_thigh_exo*thigh_length^2/12 + m_thigh_exo*(thigh_length/2 - thigh_com)^2
    unit: kg*m^2
    doc: central inertia of both thighs
  I_foot: {derived: m_foot*(2*a)^2/12, unit: kg*m^2, doc: the feet as a uniform bar of the sole's length}

coordinates:
  x_o: {kind: length, doc: "the ankle, horizontal (forward positive)"}
  y_o: {kind: length, reference: ankle_height, doc: "the ankle, vertical"}
  phi0: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: the feet}
  phi1: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the shanks, ankle to knee"}
  phi2: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the thighs, knee to hip"}
  phi3: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the trunk, hips up"}

bodies:
  feet:
    parent: ground
    at: [x_o, y_o]
    angle: phi0
    mass: m_foot
    inertia: I_foot
    com: [sole_offset, -ankle_height/2]
    points: {sole: [sole_offset, -ankle_height]}
  shanks:
    parent: feet
    at: [0, 0]
    angle: phi1
    mass: m_shank
    inertia: I_shank
    com: [shank_com, 0]
    points: {knee: [shank_length, 0]}
  thighs:
    parent: shanks
    at: knee
    angle: phi2
    mass: m_thigh
    inertia: I_thigh
    com: [thigh_com, 0]
    points: {hip: [thigh_length, 0]}
  trunk:
    parent: thighs
    at: hip
    angle: phi3
    mass: m_trunk
    inertia: I_trunk
    com: [trunk_com, 0]

actuators:
  ankle: {between: [feet, shanks], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed}
  knee: {between: [shanks, thighs], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed}
  hip: {between: [thighs, trunk], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed}

contacts:
  floor: {body: feet, point: sole, kind: flat, reactions: {tangential: F, normal: N, moment: M_floor}, friction: f, half_length: a}

phases:
  stance: [floor]
  flight: []
