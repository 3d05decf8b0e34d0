# Paper A: Garcia, Saypulaev, Saypulaev, Astakhov, Ninalalov, Deeb, Salimov (MPEI, 2023),
# "Conditions of feasibility of motion of an active exoskeleton without lift-off and slipping
# of the contact points with the supporting surface".
#
# Sagittal plane; four bodies (foot 0, shin 1 = OA, thigh 2 = AB, upper body 3 = BC) and six
# coordinates q = (x_o, y_o, phi0, phi1, phi2, phi3) as in the paper: x_o, y_o locate the
# ankle O (the shin-foot joint), phi_i is the angle of body i from the horizontal, counted
# counter-clockwise (absolute angles). Numbers are the paper's eq. (10); where the paper gives
# none (I0, a, f) the choice is stated at the parameter.
name: garcia2023_exoskeleton
description: >-
  Garcia et al. (2023): four-body exoskeleton (foot, shin, thigh, upper body) with a flat
  foot on the floor; absolute angles from the horizontal, counter-clockwise.
gravity: [0, -g]

parameters:
  g:  {value: 9.81, unit: m/s^2, doc: acceleration of gravity}
  m0: {value: 2, unit: kg, doc: mass of the foot (eq. 10)}
  m1: {value: 7, unit: kg, doc: mass of the shin and of the thigh (eq. 10)}
  m:  {value: 40, unit: kg, doc: mass of the upper body (eq. 10)}
  l:  {value: 0.5, unit: m, doc: length of the shin OA and of the thigh AB (eq. 10)}
  h:  {value: 0.4, unit: m, doc: distance from the hip B to the upper body's centre of mass C (eq. 10)}
  I1:
    value: 0.583
    unit: kg*m^2
    doc: >-
      central moment of inertia of the shin and of the thigh (eq. 10). Numerically it is
      m1*l^2/3, a uniform rod about its end, but the paper uses it as the central inertia
      (I_2s = I1 + (m1/4 + m)*l^2), and so does this model.
  J:
    value: 2.133
    unit: kg*m^2
    doc: central moment of inertia of the upper body (eq. 10; numerically m*h^2/3)
  a:
    value: 0.1
    unit: m
    doc: >-
      half-length of the foot. The paper asks which a suffices (a > 16.5 cm for its
      motion); 0.1 m is a typical adult value, used only as the default of the check.
  f:
    value: 0.5
    unit: "1"
    doc: friction coefficient between foot and floor (not given in the paper; a dry-floor value)
  I0:
    derived: m0*(2*a)^2/12
    unit: kg*m^2
    doc: >-
      central moment of inertia of the foot. Not given in the paper; taken as a uniform bar
      of length 2a. It does not enter the reactions or torques while the foot is held
      (phi0 = 0, so I0*phi0_ddot = 0).
  # The paper's lumped parameters of eq. (2). The bodies below do not use them; they are
  # here so that the derived kinetic energy can be compared with eq. (2) as printed.
  m_s:     {derived: m0 + 2*m1 + m, unit: kg, doc: mass of the whole system (eq. 2)}
  I_2s:    {derived: I1 + (m1/4 + m)*l^2, unit: kg*m^2, doc: reduced moment of inertia (eq. 2)}
  I_1s:    {derived: I_2s + m1*l^2, unit: kg*m^2, doc: reduced moment of inertia (eq. 2)}
  I_3s:    {derived: J + m*h^2, unit: kg*m^2, doc: reduced moment of inertia (eq. 2)}
  mu2:     {derived: m1*l + 2*m*l, unit: kg*m, doc: mass-geometric parameter (eq. 2)}
  mu1:     {derived: mu2 + 2*m1*l, unit: kg*m, doc: mass-geometric parameter (eq. 2)}
  mu3:     {derived: 2*m*h, unit: kg*m, doc: mass-geometric parameter (eq. 2)}
  gamma12: {derived: mu2*l, unit: kg*m^2, doc: mass-geometric parameter (eq. 2)}
  gamma13: {derived: mu3*l, unit: kg*m^2, doc: "mass-geometric parameter (eq. 2); the paper's gamma23 equals it"}

coordinates:
  x_o:  {kind: length, doc: horizontal position of the ankle O}
  y_o:  {kind: length, doc: vertical position of the ankle O}
  phi0: {kind: angle, measured_from: horizontal, positive: counterclockwise, doc: angle of the foot}
  phi1: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: angle of the shin OA}
  phi2: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: angle of the thigh AB}
  phi3: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/2, doc: angle of the upper body BC}

bodies:
  foot:
    parent: ground
    at: [x_o, y_o]
    angle: phi0
    mass: m0
    inertia: I0
    com: [0, 0]   # the paper puts the foot's centre of mass at O
    doc: body 0; its frame's origin is the ankle O
  shin:
    parent: foot
    at: [0, 0]
    angle: phi1
    mass: m1
    inertia: I1
    com: [l/2, 0]
    points: {knee: [l, 0]}
    doc: body 1, OA
  thigh:
    parent: shin
    at: knee
    angle: phi2
    mass: m1
    inertia: I1
    com: [l/2, 0]
    points: {hip: [l, 0]}
    doc: body 2, AB
  upper_body:
    parent: thigh
    at: hip
    angle: phi3
    mass: m
    inertia: J
    com: [h, 0]
    doc: body 3, BC; C is the centre of mass

# Each torque acts +M on the second body and -M on the first, counter-clockwise positive,
# which is the paper's eq. (3): (M_TP - M1)*phi0' + (M1 - M2)*phi1' + (M2 - M3)*phi2' + M3*phi3'.
actuators:
  M1: {between: [foot, shin], doc: ankle torque}
  M2: {between: [shin, thigh], doc: knee torque}
  M3: {between: [thigh, upper_body], doc: hip torque}

contacts:
  floor:
    body: foot
    point: [0, 0]
    kind: flat
    reactions: {tangential: F_TP, normal: N, moment: M_TP}
    friction: f
    half_length: a
    doc: >-
      the floor on the foot: friction force F_TP along x, normal force N along y (both at O,
      as in the paper, which neglects the height of the ankle above the sole) and the
      friction moment M_TP from the uneven pressure under the foot.

phases:
  stance: {contacts: [floor], doc: the foot neither slips nor lifts (eq. 6)}
  flight: {contacts: [], doc: no contact; the free floating-base model}
