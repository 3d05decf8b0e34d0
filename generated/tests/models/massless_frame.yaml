# Edge cases of the model's shape, all in one file: no given parameters (every number is
# written in place), no actuators, no springs, no contacts and no phases, and massless
# bodies: a cart frame of mass 0 and inertia 0 carrying a pendulum, and a pointer frame
# turning by `psi` that carries nothing, so `psi` has no inertia at all and the mass matrix
# is singular (`exo check` warns about it).
name: massless_frame
gravity: [0, -9.81]

parameters:
  length: {derived: 2*0.4, unit: m, doc: "the pendulum's length, derived from numbers only"}

coordinates:
  x: {kind: length, doc: the cart along its rail}
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: -pi/2}
  psi: {kind: angle, measured_from: horizontal, positive: counterclockwise}

bodies:
  cart: {parent: ground, at: [x, 0], angle: 0, mass: 0, inertia: 0, doc: a massless frame}
  pendulum: {parent: cart, at: [0, 0], angle: theta, mass: 1.5, inertia: 0.02, com: [length, 0]}
  pointer: {parent: cart, at: [0, 0], angle: psi, mass: 0, inertia: 0, points: {tip: [0.1, 0]}}
