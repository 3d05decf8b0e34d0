# A knee orthosis with a polycentric (four-bar) knee on its wearer, both legs lumped into one
# (a symmetric squat): flat feet on the floor, the shank carrying the knee's two lower
# pivots, a front and a rear link, and the thigh hung from the front link's tip and pinned to
# the rear link's (the loop). The knee's instant centre moves as it bends, unlike a pin
# knee's. A geared motor on the shank turns the thighs; the wearer's ankle and hip
# give torques of their own. What it is for: the four-bar's pin forces, the knee motor's
# sizing and whether the squat keeps the feet on the floor (`exo feasibility` with
# model-spec/scenarios/four_bar_squat.yaml).
#
# Sources of the numbers:
# - the wearer, 75 kg and 1.75 m, by Winter's anthropometric table (D. A. Winter,
#   Biomechanics and Motor Control of Human Movement), as in sit_to_stand_exoskeleton.yaml:
#   shank 0.0465 and thigh 0.100 of the body mass each, head-arms-trunk 0.678; shank 0.246
#   and thigh 0.245 of the height long; centres of mass 0.433 of the segment from the
#   proximal joint; radii of gyration 0.302 (shank) and 0.323 (thigh) of the length;
# - taken, not from a source: the trunk's centre of mass 0.30 m above the hips and its
#   central inertia 2.5 kg*m^2, the ankle 8 cm above the sole, the orthoses' shells (1.5 kg
#   on both shanks, 2 kg on both thighs);
# - the four-bar, of the size of polycentric orthotic knee joints (taken, not a product):
#   lower pivots 3 cm apart at the top of the shank, a 4.6 cm front and a 4.1 cm rear link
#   (aluminium, 60 g each) leaning towards each other, upper pivots 1.1 cm apart, so that at
#   full extension the instant centre is 6.4 cm above the lower pivots; the loop closes at
#   the reference pose (everything vertical);
# - the knee drive, typical of a 200 W brushless motor behind a 100:1 strain-wave gear (not
#   a particular product): rotor 3.3e-5 kg*m^2, 1.5 N*m peak torque, 5000 rpm at the motor.
name: four_bar_knee_orthosis
description: >-
  Knee orthosis with a four-bar (polycentric) knee and its wearer, both legs lumped: flat
  feet on the floor, a geared knee motor between shanks and thighs; absolute angles from the
  horizontal.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  body_mass: {value: 75, unit: kg, doc: the wearer's mass}
  height: {value: 1.75, unit: m, doc: the wearer's height}
  m_foot: {value: 2.2, unit: kg, doc: "both feet with the orthoses' foot plates"}
  m_shell_shank: {value: 1.5, unit: kg, doc: "both orthoses' shank shells (taken)"}
  m_shell_thigh: {value: 2, unit: kg, doc: "both orthoses' thigh shells (taken)"}
  trunk_com: {value: 0.30, unit: m, doc: "the trunk's centre of mass above the hips (taken)"}
  I_trunk: {value: 2.5, unit: kg*m^2, doc: "the trunk's central inertia (taken)"}
  ankle_height: {value: 0.08, unit: m, doc: "the ankle above the sole (taken)"}
  sole_offset: {value: 0.05, unit: m, doc: the middle of the sole ahead of the ankle}
  a: {value: 0.11, unit: m, doc: half-length of the sole}
  f: {value: 0.6, unit: "1", doc: friction coefficient sole-floor}
  pivot_front: {value: 0.015, unit: m, doc: the front lower pivot ahead of the shank's axis}
  pivot_rear: {value: 0.015, unit: m, doc: the rear lower pivot behind the shank's axis}
  front_rise: {value: 0.045, unit: m, doc: "the front link's upper pivot above its lower one, at extension"}
  front_lean: {value: 0.010, unit: m, doc: "the front link's upper pivot behind its lower one, at extension"}
  rear_rise: {value: 0.040, unit: m, doc: "the rear link's upper pivot above its lower one, at extension"}
  rear_lean: {value: 0.010, unit: m, doc: "the rear link's upper pivot ahead of its lower one, at extension"}
  m_link: {value: 0.06, unit: kg, doc: each link (aluminium)}
  gear_ratio: {value: 100, unit: "1", doc: motor turns per turn of the knee}
  I_rotor: {value: 3.3e-5, unit: kg*m^2, doc: the knee motor's rotor inertia}
  motor_peak_torque: {value: 1.5, unit: N*m, doc: the knee motor's peak torque}
  motor_max_speed: {value: 524, unit: rad/s, doc: "the knee motor's highest speed (5000 rpm)"}

  shank_length: {derived: 0.246*height, unit: m, doc: ankle to the lower pivots (Winter)}
  thigh_length: {derived: 0.245*height, unit: m, doc: knee to hip (Winter)}
  m_shank_human: {derived: 2*0.0465*body_mass, unit: kg, doc: both shanks (Winter)}
  m_thigh_human: {derived: 2*0.100*body_mass, unit: kg, doc: both thighs (Winter)}
  m_shank: {derived: m_shank_human + m_shell_shank, unit: kg}
  m_thigh: {derived: m_thigh_human + m_shell_thigh, unit: kg}
  m_trunk: {derived: 0.678*body_mass, unit: kg, doc: "head, arms and trunk (Winter)"}
  shank_com:
    derived: (m_shank_human*0.567*shank_length + m_shell_shank*shank_length/2)/m_shank
    unit: m
    doc: "the shanks' centre of mass above the ankle (Winter's 0.433 from the knee; the shells' at the middle)"
  thigh_com:
    derived: (m_thigh_human*0.567*thigh_length + m_shell_thigh*thigh_length/2)/m_thigh
    unit: m
    doc: the thighs' centre of mass above the knee
  I_shank:
    derived: m_shank_human*(0.302*shank_length)^2 + m_shank_human*(0.567*shank_length - shank_com)^2 + m_shell_shank*shank_length^2/12 + m_shell_shank*(shank_length/2 - shank_com)^2
    unit: kg*m^2
    doc: central inertia of both shanks (Winter's radius of gyration; parallel axes)
  I_thigh:
    derived: m_thigh_human*(0.323*thigh_length)^2 + m_thigh_human*(0.567*thigh_length - thigh_com)^2 + m_shell_thigh*thigh_length^2/12 + m_shell_thigh*(thigh_length/2 - thigh_com)^2
    unit: kg*m^2
    doc: central inertia of both thighs
  I_foot: {derived: m_foot*(2*a)^2/12, unit: kg*m^2, doc: the feet as a uniform bar of the sole's length}
  I_front: {derived: m_link*(front_rise^2 + front_lean^2)/12, unit: kg*m^2, doc: the front link as a uniform bar}
  I_rear: {derived: m_link*(rear_rise^2 + rear_lean^2)/12, unit: kg*m^2, doc: the rear link as a uniform bar}

coordinates:
  x_o: {kind: length, doc: "the ankle, horizontal (forward positive)"}
  y_o: {kind: length, reference: ankle_height, doc: "the ankle, vertical"}
  phi0: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: the feet}
  phi1: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the shanks, ankle to knee"}
  phi_front: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the front link's frame (its x axis along the shank's at extension)"}
  phi_rear: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the rear link's frame (its x axis along the shank's at extension)"}
  phi2: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the thighs, knee to hip"}
  phi3: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: "the trunk, hips up"}

# Each body's x axis points from its joint to the next (up the leg at extension), its y axis
# a quarter turn counter-clockwise from it: backwards when the leg stands, so a point
# `[along, -d]` lies d ahead of the axis.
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
    points:
      front_pivot: [shank_length, -pivot_front]
      rear_pivot: [shank_length, pivot_rear]
  front_link:
    parent: shanks
    at: front_pivot
    angle: phi_front
    mass: m_link
    inertia: I_front
    com: [front_rise/2, front_lean/2]
    points: {tip: [front_rise, front_lean]}
  rear_link:
    parent: shanks
    at: rear_pivot
    angle: phi_rear
    mass: m_link
    inertia: I_rear
    com: [rear_rise/2, -rear_lean/2]
    points: {tip: [rear_rise, -rear_lean]}
  thighs:
    parent: front_link
    at: tip
    angle: phi2
    mass: m_thigh
    inertia: I_thigh
    com: [thigh_com, 0]
    points:
      # The rear link's tip at extension, seen from the front link's: (rear_rise − front_rise)
      # along the thigh and (pivot_front + pivot_rear − front_lean − rear_lean) behind it.
      rear_pivot: [rear_rise - front_rise, pivot_front + pivot_rear - front_lean - rear_lean]
      hip: [thigh_length, 0]
  trunk:
    parent: thighs
    at: hip
    angle: phi3
    mass: m_trunk
    inertia: I_trunk
    com: [trunk_com, 0]

loops:
  four_bar:
    bodies: [rear_link, thighs]
    at: [tip, rear_pivot]
    reactions: {x: R_x, y: R_y}
    doc: the rear link's tip pinned to the thighs

actuators:
  ankle: {between: [feet, shanks], doc: the wearer's ankle muscles}
  knee: {between: [shanks, thighs], gear_ratio: gear_ratio, rotor_inertia: I_rotor, max_torque: motor_peak_torque, max_speed: motor_max_speed, doc: "the orthosis' motor, on the shanks, turning the thighs through a geared segment (a motor on the front link could not: the links turn it back and forth as the knee bends)"}
  hip: {between: [thighs, trunk], doc: the wearer's hip muscles}

contacts:
  floor: {body: feet, point: sole, kind: flat, reactions: {tangential: F, normal: N, moment: M_floor}, friction: f, half_length: a}

phases:
  stance: [floor]
