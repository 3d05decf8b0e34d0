//! A model file the unit tests of several modules share: a rod on a cart, with a derived
//! inertia, an actuator, a point contact and two phases.

/// The rod on a cart.
pub(crate) const PENDULUM: &str = "\
name: pendulum
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 2, unit: kg}
  l: {value: 0.5, unit: m}
  I: {derived: m*l^2/12, unit: kg*m^2}
coordinates:
  x: {kind: length}
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  rod: {parent: ground, at: [x, 0], angle: theta, mass: m, inertia: I, com: [l/2, 0], points: {tip: [l, 0]}}
actuators:
  drive: {between: [ground, rod]}
contacts:
  tip: {body: rod, point: tip, kind: point, reactions: {tangential: F, normal: R}}
phases:
  free: []
  held: [tip]
";
