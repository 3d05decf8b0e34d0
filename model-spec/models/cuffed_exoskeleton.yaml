# A wearer and a lower-limb exoskeleton as two mechanisms coupled by cuffs, both legs lumped
# into one (a symmetric squat): the wearer's feet flat on the floor, shanks, thighs and
# trunk; the exoskeleton's thighs hinged to the trunk at the hips (its frame strapped to the
# pelvis) and its shanks hinged to its thighs at its own knee axis, which may sit above the
# wearer's (`knee_misalignment`). A thigh cuff and a shank cuff strap each exoskeleton
# segment to the limb as bushings (strap and soft tissue), at rest when the wearer stands
# straight; geared motors drive the exoskeleton's hips and knees, and the wearer's ankles,
# knees and hips give torques of their own. What it is for: the cuffs' forces, which the
# misalignment of the two knee axes makes grow as the knee bends, against a comfort limit,
# and the drives' sizing (`exo feasibility` with model-spec/scenarios/cuffed_squat.yaml).
#
# Sources of the numbers:
# - the wearer, 75 kg and 1.75 m, by Winter's anthropometric table (D. A. Winter,
#   Biomechanics and Motor Control of Human Movement), as in sit_to_stand_exoskeleton.yaml:
#   shank 0.0465 and thigh 0.100 of the body mass each, head-arms-trunk 0.678; shank 0.246
#   and thigh 0.245 of the height long; centres of mass 0.433 of the segment from the
#   proximal joint; radii of gyration 0.302 (shank) and 0.323 (thigh) of the length;
# - taken, not from a source: the trunk's centre of mass 0.30 m above the hips and its
#   central inertia 2.5 kg*m^2, the ankle 8 cm above the sole; the exoskeleton's segments as
#   uniform bars (3 kg thighs, 2 kg shanks for both legs); the cuffs 15 cm from the knee
#   along each segment, each 15 kN/m stiff and 200 N*s/m damped along both of the
#   exoskeleton segment's axes (strap and soft tissue together, of the order measured for
#   orthotic cuffs), and a comfort limit of 150 N on each (about 30 kPa over a 50 cm² strap);
# - the drives, typical of a 200 W brushless motor behind a 100:1 strain-wave gear (not a
#   particular product): rotor 3.3e-5 kg*m^2, 1.5 N*m peak torque, 5000 rpm at the motor.
name: cuffed_exoskeleton
description: >-
  Wearer and lower-limb exoskeleton coupled by a thigh and a shank cuff (bushings), both legs
  lumped: flat feet, an exoskeleton knee axis that may be misaligned with the wearer's,
  geared motors at the exoskeleton's hips and knees; absolute angles from the horizontal.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  body_mass: {value: 75, unit: kg, doc: the wearer's mass}
  height: {value: 1.75, unit: m, doc: the wearer's height}
  m_foot: {value: 2.2, unit: kg, doc: both feet with the exoskeleton's foot plates}
  trunk_com: {value: 0.30, unit: m, doc: "the trunk's centre of mass above the hips (taken)"}
  I_trunk: {value: 2.5, unit: kg*m^2, doc: "the trunk's central inertia (taken)"}
  ankle_height: {value: 0.08, unit: m, doc: "the ankle above the sole (taken)"}
  sole_offset: {value: 0.05, unit: m, doc: the middle of the sole ahead of the ankle}
  a: {value: 0.11, unit: m, doc: half-length of the sole}
  f: {value: 0.6, unit: "1", doc: friction coefficient sole-floor}
  m_exo_thigh: {value: 3, unit: kg, doc: "both exoskeleton thighs (taken)"}
  m_exo_shank: {value: 2, unit: kg, doc: "both exoskeleton shanks (taken)"}
  knee_misalignment: {value: 0.01, unit: m, doc: "the exoskeleton's knee axis above the wearer's, along the thigh"}
  cuff_from_knee: {value: 0.15, unit: m, doc: "each cuff's distance from the wearer's knee along its segment (taken)"}
  k_cuff: {value: 15000, unit: N/m, doc: "each cuff's stiffness along both axes (taken)"}
  d_cuff: {value: 200, unit: N*s/m, doc: "each cuff's damping along both axes (taken)"}
  cuff_limit: {value: 150, unit: N, doc: "the most a cuff may push with (taken: about 30 kPa over 50 cm^2)"}
  gear_ratio: {value: 100, unit: "1", doc: motor turns per joint turn}
  I_rotor: {value: 3.3e-5, unit: kg*m^2, doc: each motor's rotor inertia}
  motor_peak_torque: {value: 1.5, unit: N*m, doc: each motor's peak torque}
  motor_max_speed: {value: 524, unit: rad/s, doc: "each motor's highest speed (5000 rpm)"}

  shank_length: {derived: 0.246*height, unit: m, doc: ankle to knee (Winter)}
  thigh_length: {derived: 0.245*height, unit: m, doc: knee to hip (Winter)}
  m_shank: {derived: 2*0.0465*body_mass, unit: kg, doc: both shanks (Winter)}
  m_thigh: {derived: 2*0.100*body_mass, unit: kg, doc: both thighs (Winter)}
  m_trunk: {derived: 0.678*body_mass, unit: kg, doc: "head, arms and trunk (Winter)"}
  I_shank: {derived: m_shank*(0.302*shank_length)^2, unit: kg*m^2, doc: "both shanks (Winter's radius of gyration)"}
  I_thigh: {derived: m_thigh*(0.323*thigh_length)^2, unit: kg*m^2, doc: "both thighs (Winter's radius of gyration)"}
  I_foot: {derived: m_foot*(2*a)^2/12, unit: kg*m^2, doc: the feet as a uniform bar of the sole's length}
  exo_thigh_length: {derived: thigh_length - knee_misalignment, unit: m, doc: the exoskeleton's hip to its knee axis}
  I_exo_thigh: {derived: m_exo_thigh*exo_thigh_length^2/12, unit: kg*m^2, doc: a uniform bar}
  I_exo_shank: {derived: m_exo_shank*shank_length^2/12, unit: kg*m^2, doc: a uniform bar}

coordinates:
  x_o: {kind: length, doc: "the ankle, horizontal (forward positive)"}
  y_o: {kind: length, reference: ankle_height, doc: "the ankle, vertical"}
  phi0: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: the feet}
  phi1: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the wearer's shanks, ankle to knee"}
  phi2: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the wearer's thighs, knee to hip"}
  phi3: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the trunk, hips up"}
  phi_exo_thigh: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the exoskeleton's thighs, knee to hip (as the wearer's)"}
  phi_exo_shank: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the exoskeleton's shanks, ankle to knee (as the wearer's)"}

# Each frame's x axis points up the leg (ankle to knee, knee to hip, hips up); the
# exoskeleton's frames have their origins at its joints above (its thighs' at the hip, its
# shanks' at its knee axis), so their points lie at negative x.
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
    com: [0.567*shank_length, 0]
    points:
      knee: [shank_length, 0]
      cuff: [shank_length - cuff_from_knee, 0]
  thighs:
    parent: shanks
    at: knee
    angle: phi2
    mass: m_thigh
    inertia: I_thigh
    com: [0.567*thigh_length, 0]
    points:
      hip: [thigh_length, 0]
      cuff: [cuff_from_knee, 0]
  trunk:
    parent: thighs
    at: hip
    angle: phi3
    mass: m_trunk
    inertia: I_trunk
    com: [trunk_com, 0]
  exo_thighs:
    parent: trunk
    at: [0, 0]
    angle: phi_exo_thigh
    mass: m_exo_thigh
    inertia: I_exo_thigh
    com: [-exo_thigh_length/2, 0]
    points:
      knee: [-exo_thigh_length, 0]
      # The wearer's thigh cuff when the leg is straight.
      cuff: [cuff_from_knee - thigh_length, 0]
  exo_shanks:
    parent: exo_thighs
    at: knee
    angle: phi_exo_shank
    mass: m_exo_shank
    inertia: I_exo_shank
    com: [-shank_length/2, 0]
    points:
      # The wearer's shank cuff when the leg is straight: farther from the exoskeleton's
      # knee by the misalignment.
      cuff: [-(cuff_from_knee + knee_misalignment), 0]

forces:
  thigh_cuff: {between: [thighs, exo_thighs], at: [cuff, cuff], kind: bushing, stiffness: [k_cuff, k_cuff], damping: [d_cuff, d_cuff], frame: exo_thighs, max_force: cuff_limit, doc: the thigh cuff}
  shank_cuff: {between: [shanks, exo_shanks], at: [cuff, cuff], kind: bushing, stiffness: [k_cuff, k_cuff], damping: [d_cuff, d_cuff], frame: exo_shanks, max_force: cuff_limit, doc: the shank cuff}

actuators:
  ankle: {between: [feet, shanks], doc: the wearer's ankle muscles}
  knee: {between: [shanks, thighs], doc: the wearer's knee muscles}
  hip: {between: [thighs, trunk], doc: the wearer's hip muscles}
  exo_hip: {between: [trunk, exo_thighs], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed, doc: "the exoskeleton's hip motor, on its frame"}
  exo_knee: {between: [exo_thighs, exo_shanks], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed, doc: "the exoskeleton's knee motor, on its thigh"}

contacts:
  floor: {body: feet, point: sole, kind: flat, reactions: {tangential: F, normal: N, moment: M_floor}, friction: f, half_length: a}

phases:
  stance: [floor]
