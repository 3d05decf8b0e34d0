//! Actuator sizing against a motion whose every figure is known in closed form: a link
//! turning in a horizontal plane (no gravity) about a geared motor at the ground, θ = A·sin ωt
//! over one period. With J = m·c² + I + I_r·G² (the rotor reflected by the square of the gear
//! ratio), τ = J·θ̈ = −J·A·ω²·sin ωt, the speed is A·ω·cos ωt and the power
//! −½·J·A²·ω³·sin 2ωt, so: peak torque J·A·ω², RMS torque J·A·ω²/√2, peak speed A·ω, peak
//! power ½·J·A²·ω³, work J·A²·ω² each way (the kinetic energy's peak, given and taken back
//! twice); the motor gives τ/G at G·ω, and a torque limit below J·A·ω²/G is first exceeded at
//! sin ωt = G·limit/(J·A·ω).

use exo_codegen::interpret::Interpreted;
use exo_interface::{ActuatorId, Model};
use exo_runtime::sizing::{MotorLimit, Sizer, SizingError};

const LINK: &str = r#"
name: turntable
gravity: [0, 0]
parameters:
  m: {value: 3, unit: kg}
  c: {value: 0.2, unit: m}
  I: {value: 0.05, unit: kg*m^2}
  G: {value: 50, unit: "1"}
  I_r: {value: 2e-5, unit: kg*m^2}
  limit: {value: 10, unit: N*m}
coordinates:
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  link: {parent: ground, at: [0, 0], angle: theta, mass: m, inertia: I, com: [c, 0]}
actuators:
  motor: {between: [ground, link], gear_ratio: G, rotor_inertia: I_r, max_torque: limit}
phases:
  free: []
"#;
const AMPLITUDE: f64 = 0.8;
const OMEGA: f64 = 3.0;
const SAMPLES: usize = 20_001;

fn model() -> Interpreted {
    let file = exo_model_spec::load_str(LINK, "turntable.yaml").expect("loads");
    Interpreted::new(&file).expect("interprets")
}

/// The sizing of one period of θ = A·sin ωt on `model`.
fn sized(model: &dyn Model) -> Result<exo_runtime::sizing::ActuatorSizing, SizingError> {
    let period = 2.0 * std::f64::consts::PI / OMEGA;
    let mut sizer = Sizer::new(model)?;
    for k in 0..SAMPLES {
        let t = period * k as f64 / (SAMPLES - 1) as f64;
        let (s, c) = (OMEGA * t).sin_cos();
        let (q, qd, qdd) =
            ([AMPLITUDE * s], [AMPLITUDE * OMEGA * c], [-AMPLITUDE * OMEGA * OMEGA * s]);
        let mut torque = [0.0];
        model.inverse_dynamics(&q, &qd, &qdd, &mut torque)?;
        sizer.push(model, t, [&q, &qd], &torque)?;
    }
    Ok(sizer.finish()?.remove(0))
}

#[test]
fn a_turntables_sizing_matches_its_closed_form() {
    let model = model();
    let inertia = 3.0 * 0.2 * 0.2 + 0.05 + 2e-5 * 50.0 * 50.0;
    let sizing = sized(&model).unwrap();
    let (a, w) = (AMPLITUDE, OMEGA);
    let close = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-7 * want.abs(), "{what}: {got} against {want}");
    };
    close(sizing.peak_torque.value.abs(), inertia * a * w * w, "peak torque");
    close(sizing.rms_torque, inertia * a * w * w / 2f64.sqrt(), "RMS torque");
    close(sizing.peak_speed.value.abs(), a * w, "peak speed");
    close(sizing.peak_power.value.abs(), 0.5 * inertia * a * a * w * w * w, "peak power");
    close(sizing.positive_work, inertia * a * a * w * w, "positive work");
    close(-sizing.negative_work, inertia * a * a * w * w, "negative work");
    let motor = sizing.motor.expect("a drive");
    close(motor.peak_torque.value.abs(), inertia * a * w * w / 50.0, "motor torque");
    close(motor.peak_speed.value.abs(), a * w * 50.0, "motor speed");
    // 10 N·m at the motor is 500 N·m at the joint: far above what the motion asks.
    assert!(motor.within_limits());
}

#[test]
fn a_torque_limit_is_first_exceeded_where_the_closed_form_puts_it() {
    let mut model = model();
    let inertia = 3.0 * 0.2 * 0.2 + 0.05 + 2e-5 * 50.0 * 50.0;
    let peak = inertia * AMPLITUDE * OMEGA * OMEGA / 50.0;
    let limit = model.info().parameter("limit").unwrap();
    model.set_parameters(&[(limit, 0.6 * peak)]).unwrap();
    let motor = sized(&model).unwrap().motor.unwrap();
    let exceeded = motor.exceeded.expect("the limit is exceeded");
    assert_eq!(exceeded.limit, MotorLimit::Torque);
    // |sin ωt| first reaches 0.6 after the first peak of the torque's magnitude, which
    // −sin ωt has at the start's quarter period.
    let expected = 0.6f64.asin() / OMEGA;
    let step = 2.0 * std::f64::consts::PI / OMEGA / (SAMPLES - 1) as f64;
    assert!((exceeded.t - expected).abs() <= step, "{} against {expected}", exceeded.t);
    assert!(!motor.within_limits());
    assert_eq!(model.drive(ActuatorId::new(0)).unwrap().unwrap().max_torque, Some(0.6 * peak));
}

#[test]
fn no_samples_and_samples_back_in_time_are_errors() {
    let model = model();
    assert_eq!(Sizer::new(&model).unwrap().finish().unwrap_err(), SizingError::Empty);
    let mut sizer = Sizer::new(&model).unwrap();
    sizer.push(&model, 1.0, [&[0.0], &[0.0]], &[0.0]).unwrap();
    let error = sizer.push(&model, 0.5, [&[0.0], &[0.0]], &[0.0]).unwrap_err();
    assert_eq!(error, SizingError::Backwards { t: 0.5 });
    let error = sizer.push(&model, 2.0, [&[0.0], &[0.0]], &[f64::NAN]).unwrap_err();
    assert_eq!(error, SizingError::NotFinite { t: 2.0 });
}
