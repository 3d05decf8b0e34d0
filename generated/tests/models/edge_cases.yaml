# Emitter edge cases in one small mechanism (not a real device): trig arguments offset by a
# parameter and by pi/3, a half angle in a spring law, a damper, a length coordinate, a
# spring element (whose length is a square root the code binds before use) and a bushing
# with a force limit, and
# names the generated code must spell carefully: a Rust keyword (`type`), an upper-case
# coordinate (`Phi`), a derived parameter called like the module constant `N`, and a
# parameter `k_mm_0_0` that has the name of a coefficient field.
name: edge_cases
description: Cart with a two-link arm; every construct the emitter has a special case for.
gravity: [0, -g]

parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 2.5, unit: kg, doc: mass of each link}
  m_cart: {value: 4, unit: kg}
  l: {value: 0.7, unit: m}
  type: {value: 0.3, unit: m, doc: a keyword as a name (the tip's offset)}
  k_mm_0_0: {value: 40, unit: N*m/rad}
  theta0: {value: 0.2, unit: rad, doc: fixed offset of the arm}
  N: {derived: 2*m*l^2 + sqrt(type)/10, unit: kg*m^2, doc: a name the module also uses}
  I: {derived: m*l^2/12 + N/100, unit: kg*m^2}

coordinates:
  x: {kind: length}
  Phi: {kind: angle, measured_from: horizontal, positive: counterclockwise}
  psi: {kind: angle, measured_from: parent_axis, positive: counterclockwise}

bodies:
  cart: {parent: ground, at: [x, 0], angle: 0, mass: m_cart, inertia: 1, com: [0, 0]}
  arm:
    parent: cart
    at: [0, 0]
    angle: Phi + theta0
    mass: m
    inertia: I
    com: [l/2, 0]
    points: {tip: [l, type]}
  link:
    parent: arm
    at: tip
    angle: Phi + theta0 + psi + pi/3
    mass: m
    inertia: I
    com: [l/2, 0]
    points: {end: [l, 0]}

actuators:
  drive: {between: [cart, arm]}

springs:
  twist: {between: [arm, link], torque: -k_mm_0_0*sin(psi/2) - type*psi_dot}

forces:
  tether: {between: [ground, link], at: [[0, 1], end], kind: spring, stiffness: k_mm_0_0, damping: type, rest_length: l}
  strap: {between: [cart, arm], at: [[0.1, 0], tip], kind: bushing, stiffness: [k_mm_0_0, 2*k_mm_0_0], damping: [type, type], frame: arm, max_force: 10*k_mm_0_0}

contacts:
  end: {body: link, point: end, kind: point, reactions: {tangential: F, normal: R}}

phases:
  free: []
  held: [end]
