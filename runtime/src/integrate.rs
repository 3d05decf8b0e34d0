//! Integrators for ẏ = f(t, y): classical fixed-step Runge–Kutta (RK4) and adaptive
//! Dormand–Prince 5(4) with error control, both over plain slices so that a state of any
//! size works without allocation per step beyond the integrator's own buffers.

use thiserror::Error;

/// Why an integration stopped early; `E` is why the right-hand side could not be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IntegrationError<E> {
    #[error(
        "the right-hand side is not finite at t = {t} s (a singular pose, or a state out of range)"
    )]
    NotFinite { t: f64 },
    #[error(
        "the step size fell below {minimum:e} s at t = {t} s: the problem is too stiff or singular here"
    )]
    StepTooSmall { t: f64, minimum: f64 },
    #[error("the right-hand side failed at t = {t} s: {cause}")]
    RightHandSide { t: f64, cause: E },
    #[error("the step must be positive, not {step}")]
    Step { step: f64 },
    #[error(
        "invalid tolerances or span: {tolerances:?} from {start} s to {end} s (tolerances and steps must be positive, the minimum step at most the maximum, the span finite)"
    )]
    Tolerances { tolerances: Tolerances, start: f64, end: f64 },
}

impl<E> IntegrationError<E> {
    /// The right-hand side's own failure and when it happened, or the integration's failure
    /// without a right-hand side's cause.
    pub fn split(self) -> Result<IntegrationError<std::convert::Infallible>, (f64, E)> {
        Ok(match self {
            IntegrationError::RightHandSide { t, cause } => return Err((t, cause)),
            IntegrationError::NotFinite { t } => IntegrationError::NotFinite { t },
            IntegrationError::StepTooSmall { t, minimum } => {
                IntegrationError::StepTooSmall { t, minimum }
            }
            IntegrationError::Step { step } => IntegrationError::Step { step },
            IntegrationError::Tolerances { tolerances, start, end } => {
                IntegrationError::Tolerances { tolerances, start, end }
            }
        })
    }
}

/// A right-hand side: writes f(t, y) into `dy`, or says why it cannot.
pub trait RightHandSide {
    type Error;
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;
}

impl<E, F: FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>> RightHandSide for F {
    type Error = E;
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), E> {
        self(t, y, dy)
    }
}

fn call<F: RightHandSide>(
    f: &mut F,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
) -> Result<(), IntegrationError<F::Error>> {
    f.eval(t, y, dy).map_err(|cause| IntegrationError::RightHandSide { t, cause })?;
    if dy.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(IntegrationError::NotFinite { t }) }
}

/// Fixed-step RK4 from `t0` over `steps` steps of `h`; `observe(t, y)` sees the start and
/// every step's end.
pub fn rk4<F: RightHandSide>(
    f: &mut F,
    t0: f64,
    y0: &[f64],
    h: f64,
    steps: usize,
    mut observe: impl FnMut(f64, &[f64]),
) -> Result<Vec<f64>, IntegrationError<F::Error>> {
    if !(h.is_finite() && h > 0.0) {
        return Err(IntegrationError::Step { step: h });
    }
    let n = y0.len();
    let mut y = y0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut stage) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    observe(t0, &y);
    for step in 0..steps {
        let t = t0 + step as f64 * h;
        call(f, t, &y, &mut k1)?;
        for i in 0..n {
            stage[i] = y[i] + 0.5 * h * k1[i];
        }
        call(f, t + 0.5 * h, &stage, &mut k2)?;
        for i in 0..n {
            stage[i] = y[i] + 0.5 * h * k2[i];
        }
        call(f, t + 0.5 * h, &stage, &mut k3)?;
        for i in 0..n {
            stage[i] = y[i] + h * k3[i];
        }
        call(f, t + h, &stage, &mut k4)?;
        for i in 0..n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        observe(t + h, &y);
    }
    Ok(y)
}

/// Tolerances of the adaptive integrator: a step is accepted when its error estimate is
/// below `absolute + relative·|y|` in every component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    pub relative: f64,
    pub absolute: f64,
    pub first_step: f64,
    pub minimum_step: f64,
    pub maximum_step: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            relative: 1e-9,
            absolute: 1e-12,
            first_step: 1e-4,
            minimum_step: 1e-14,
            maximum_step: 0.1,
        }
    }
}

/// Dormand–Prince 5(4) with the usual Butcher tableau, from `t0` to `t1`; `observe` sees
/// every accepted step.
pub fn dormand_prince<F: RightHandSide>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    tolerances: Tolerances,
    observe: impl FnMut(f64, &[f64]),
) -> Result<Vec<f64>, IntegrationError<F::Error>> {
    dormand_prince_controlled_by(f, t0, t1, y0, y0.len(), tolerances, observe)
}

/// [`dormand_prince`] with the error estimated on the first `controlled` components only:
/// the others ride along on the steps those choose. Variational equations appended to a
/// state then leave its steps, and so its values, exactly those of the state integrated
/// alone.
pub fn dormand_prince_controlled_by<F: RightHandSide>(
    f: &mut F,
    t0: f64,
    t1: f64,
    y0: &[f64],
    controlled: usize,
    tolerances: Tolerances,
    mut observe: impl FnMut(f64, &[f64]),
) -> Result<Vec<f64>, IntegrationError<F::Error>> {
    const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
    const A: [[f64; 6]; 7] = [
        [0.0; 6],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
        [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    // Fifth-order weights are A[6]; the error is the difference to the fourth-order ones.
    const E: [f64; 7] = [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ];
    let t = tolerances;
    if !(t.relative > 0.0
        && t.absolute >= 0.0
        && t.first_step > 0.0
        && t.minimum_step > 0.0
        && t.maximum_step >= t.minimum_step
        && t1 >= t0)
    {
        return Err(IntegrationError::Tolerances { tolerances, start: t0, end: t1 });
    }
    let n = y0.len();
    let mut y = y0.to_vec();
    let mut k: Vec<Vec<f64>> = vec![vec![0.0; n]; 7];
    let mut stage = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut time = t0;
    let mut h = t.first_step.min(t.maximum_step);
    observe(time, &y);
    call(f, time, &y, &mut k[0])?;
    while time < t1 {
        h = h.min(t1 - time);
        for s in 1..7 {
            for i in 0..n {
                stage[i] = y[i] + h * (0..s).map(|j| A[s][j] * k[j][i]).sum::<f64>();
            }
            call(f, time + C[s] * h, &stage, &mut k[s])?;
        }
        // The last stage is evaluated at the fifth-order solution (first-same-as-last).
        next.copy_from_slice(&stage);
        let mut error: f64 = 0.0;
        for i in 0..controlled.min(n) {
            let estimate = h * (0..7).map(|s| E[s] * k[s][i]).sum::<f64>();
            let scale = t.absolute + t.relative * y[i].abs().max(next[i].abs());
            error = error.max((estimate / scale).abs());
        }
        if error <= 1.0 {
            time += h;
            y.copy_from_slice(&next);
            let last = k[6].clone();
            k[0].copy_from_slice(&last);
            observe(time, &y);
        }
        let factor = if error == 0.0 { 5.0 } else { (0.9 * error.powf(-0.2)).clamp(0.2, 5.0) };
        h = (h * factor).min(t.maximum_step);
        if h < t.minimum_step && time < t1 {
            return Err(IntegrationError::StepTooSmall { t: time, minimum: t.minimum_step });
        }
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// The harmonic oscillator ẍ = −x from (1, 0): x(t) = cos t.
    fn oscillator(_t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[1];
        dy[1] = -y[0];
        Ok(())
    }

    #[test]
    fn rk4_is_fourth_order_on_the_oscillator() {
        let error = |steps: usize| {
            let y = rk4(&mut oscillator, 0.0, &[1.0, 0.0], 1.0 / steps as f64, steps, |_, _| {})
                .unwrap();
            (y[0] - 1f64.cos()).abs()
        };
        // Halving the step divides the error by about 2⁴.
        let ratio = error(50) / error(100);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn dormand_prince_meets_its_tolerance_on_the_oscillator() {
        let mut steps = 0;
        let y = dormand_prince(
            &mut oscillator,
            0.0,
            10.0,
            &[1.0, 0.0],
            Tolerances::default(),
            |_, _| steps += 1,
        )
        .unwrap();
        assert!((y[0] - 10f64.cos()).abs() < 1e-8 && (y[1] + 10f64.sin()).abs() < 1e-8, "{y:?}");
        assert!(steps > 10);
    }

    #[test]
    fn a_non_finite_right_hand_side_is_an_error_with_the_time() {
        let mut blow_up = |t: f64, _: &[f64], dy: &mut [f64]| -> Result<(), Infallible> {
            dy[0] = if t > 0.5 { f64::NAN } else { 1.0 };
            Ok(())
        };
        let error = rk4(&mut blow_up, 0.0, &[0.0], 0.1, 10, |_, _| {}).unwrap_err();
        assert!(matches!(error, IntegrationError::NotFinite { t } if t > 0.5));
        assert!(rk4(&mut oscillator, 0.0, &[1.0, 0.0], -1.0, 1, |_, _| {}).is_err());
    }
}
