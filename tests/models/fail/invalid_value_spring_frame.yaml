# mistake: a spring element given a frame, which only a bushing has
# expect: invalid_value at 38:106
name: fixture
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m_thigh: {value: 5, unit: kg}
  m_shank: {value: 3, unit: kg}
  l: {value: 0.4, unit: m}
  k: {value: 20, unit: N*m/rad}
  I_thigh: {derived: m_thigh*l^2/12, unit: kg*m^2}
  I_shank: {derived: m_shank*l^2/12, unit: kg*m^2}
coordinates:
  x: {kind: length}
  y: {kind: length}
  theta1: {kind: angle, measured_from: horizontal, positive: counterclockwise}
  theta2: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  thigh:
    parent: ground
    at: [x, y]
    angle: theta1
    mass: m_thigh
    inertia: I_thigh
    com: [l/2, 0]
    points: {knee: [l, 0]}
  shank:
    parent: thigh
    at: knee
    angle: theta2
    mass: m_shank
    inertia: I_shank
    com: [l/2, 0]
    points: {foot: [l, 0]}
actuators:
  hip: {between: [ground, thigh]}
forces:
  tether: {between: [thigh, shank], at: [knee, foot], kind: spring, stiffness: k, rest_length: l, frame: thigh}
springs:
  knee_spring: {between: [thigh, shank], torque: -k*(theta2 - theta1)}
contacts:
  sole: {body: shank, point: foot, kind: point, reactions: {tangential: F, normal: N}}
phases:
  stance: [sole]
