//! Actuator sizing along a motion: per actuator the peak and RMS torque, the peak speed and
//! power, the positive and negative work, and with a geared drive the motor-side torque and
//! speed against the motor's limits, with the first instant one is exceeded. What a designer
//! reads off a motion to choose a motor and a gear.
//!
//! The joint's speed is its relative rate ω = ω_second − ω_first, which is the actuator's
//! column of the input map times q̇ (that column is ∂ω/∂q̇, as the torque's power is τ·ω);
//! the power is τ·ω. The motor gives τ/G at G·ω. Integrals over the motion (the RMS torque,
//! the work) are by the trapezoidal rule over the samples, the work split by the sign of the
//! power at each sample.

use exo_interface::{ActuatorId, Drive, Model, ModelError};
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum SizingError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("no samples: the motion has no instants")]
    Empty,
    #[error("{found} torques given at t = {t} s for {expected} actuators")]
    Torques { t: f64, expected: usize, found: usize },
    #[error("a torque or a joint speed is not finite at t = {t} s (a singular pose?)")]
    NotFinite { t: f64 },
    #[error("the samples go back in time at t = {t} s")]
    Backwards { t: f64 },
}

/// The largest magnitude of a quantity over the motion: its signed value there, and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub value: f64,
    pub t: f64,
}

impl Peak {
    fn update(&mut self, value: f64, t: f64) {
        if value.abs() > self.value.abs() {
            *self = Peak { value, t };
        }
    }
}

/// Which limit of a motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotorLimit {
    Torque,
    Speed,
}

impl MotorLimit {
    pub fn name(self) -> &'static str {
        match self {
            MotorLimit::Torque => "motor torque",
            MotorLimit::Speed => "motor speed",
        }
    }
}

/// The first instant a motor is asked for more than its limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitExceeded {
    pub t: f64,
    pub limit: MotorLimit,
    /// The motor-side value asked for, and the limit.
    pub value: f64,
    pub maximum: f64,
}

/// The motor side of a geared drive along the motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSizing {
    pub drive: Drive,
    /// τ/G and G·ω at their largest.
    pub peak_torque: Peak,
    pub peak_speed: Peak,
    pub exceeded: Option<LimitExceeded>,
}

impl MotorSizing {
    /// Every limit the drive has holds throughout (a drive without limits is within them).
    pub fn within_limits(&self) -> bool {
        self.exceeded.is_none()
    }
}

/// One actuator along the motion (joint side unless said otherwise).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorSizing {
    pub actuator: ActuatorId,
    pub peak_torque: Peak,
    pub rms_torque: f64,
    pub peak_speed: Peak,
    pub peak_power: Peak,
    /// ∫ max(P, 0) dt and ∫ min(P, 0) dt, J.
    pub positive_work: f64,
    pub negative_work: f64,
    pub motor: Option<MotorSizing>,
    /// (speed, torque) at every sample, for a torque–speed plot.
    pub operating_points: Vec<(f64, f64)>,
}

/// Sizes `model`'s actuators along `samples`, each (t, [q, q̇], the torques) in time order.
pub fn size_actuators<'s>(
    model: &dyn Model,
    samples: impl IntoIterator<Item = (f64, [&'s [f64]; 2], &'s [f64])>,
) -> Result<Vec<ActuatorSizing>, SizingError> {
    let mut sizer = Sizer::new(model)?;
    for (t, state, torques) in samples {
        sizer.push(model, t, state, torques)?;
    }
    sizer.finish()
}

/// Sizes the actuators of a motion one sample at a time.
#[derive(Debug, Clone)]
pub struct Sizer {
    actuators: Vec<ActuatorSizing>,
    input_map: Vec<f64>,
    /// The first sample's time, and the last sample's time with each actuator's τ², P⁺, P⁻.
    first: Option<f64>,
    last: Option<(f64, Vec<[f64; 3]>)>,
    squared_torque: Vec<f64>,
}

impl Sizer {
    /// A sizer for `model`'s actuators, with their drives as the parameters are now.
    pub fn new(model: &dyn Model) -> Result<Sizer, ModelError> {
        let info = model.info();
        let count = info.actuators.len();
        let zero = Peak { value: 0.0, t: 0.0 };
        let mut actuators = Vec::with_capacity(count);
        for k in 0..count {
            let actuator = ActuatorId::new(k);
            let motor = model.drive(actuator)?.map(|drive| MotorSizing {
                drive,
                peak_torque: zero,
                peak_speed: zero,
                exceeded: None,
            });
            actuators.push(ActuatorSizing {
                actuator,
                peak_torque: zero,
                rms_torque: 0.0,
                peak_speed: zero,
                peak_power: zero,
                positive_work: 0.0,
                negative_work: 0.0,
                motor,
                operating_points: Vec::new(),
            });
        }
        Ok(Sizer {
            input_map: vec![0.0; info.coordinates.len() * count],
            actuators,
            first: None,
            last: None,
            squared_torque: vec![0.0; count],
        })
    }

    /// The sample at t: the state (q, q̇) and the actuators' torques.
    pub fn push(
        &mut self,
        model: &dyn Model,
        t: f64,
        [q, qd]: [&[f64]; 2],
        torques: &[f64],
    ) -> Result<(), SizingError> {
        let count = self.actuators.len();
        if torques.len() != count {
            return Err(SizingError::Torques { t, expected: count, found: torques.len() });
        }
        if let Some((previous, _)) = &self.last
            && t < *previous
        {
            return Err(SizingError::Backwards { t });
        }
        model.input_map(q, &mut self.input_map)?;
        let mut integrands = Vec::with_capacity(count);
        for (k, (sizing, &torque)) in self.actuators.iter_mut().zip(torques).enumerate() {
            let speed: f64 =
                qd.iter().enumerate().map(|(i, rate)| self.input_map[i * count + k] * rate).sum();
            let power = torque * speed;
            if !(torque.is_finite() && speed.is_finite()) {
                return Err(SizingError::NotFinite { t });
            }
            if self.first.is_none() {
                sizing.peak_torque = Peak { value: torque, t };
                sizing.peak_speed = Peak { value: speed, t };
                sizing.peak_power = Peak { value: power, t };
            }
            sizing.peak_torque.update(torque, t);
            sizing.peak_speed.update(speed, t);
            sizing.peak_power.update(power, t);
            sizing.operating_points.push((speed, torque));
            if let Some(motor) = &mut sizing.motor {
                let ratio = motor.drive.gear_ratio;
                let (motor_torque, motor_speed) = (torque / ratio, speed * ratio);
                if self.first.is_none() {
                    motor.peak_torque = Peak { value: motor_torque, t };
                    motor.peak_speed = Peak { value: motor_speed, t };
                }
                motor.peak_torque.update(motor_torque, t);
                motor.peak_speed.update(motor_speed, t);
                let limits = [
                    (MotorLimit::Torque, motor_torque, motor.drive.max_torque),
                    (MotorLimit::Speed, motor_speed, motor.drive.max_speed),
                ];
                for (limit, value, maximum) in limits {
                    if let Some(maximum) = maximum
                        && motor.exceeded.is_none()
                        && value.abs() > maximum
                    {
                        motor.exceeded = Some(LimitExceeded { t, limit, value, maximum });
                    }
                }
            }
            integrands.push([torque * torque, power.max(0.0), power.min(0.0)]);
        }
        if let Some((previous, before)) = &self.last {
            let step = t - previous;
            for ((sizing, squared), (now, then)) in self
                .actuators
                .iter_mut()
                .zip(&mut self.squared_torque)
                .zip(integrands.iter().zip(before))
            {
                *squared += 0.5 * step * (now[0] + then[0]);
                sizing.positive_work += 0.5 * step * (now[1] + then[1]);
                sizing.negative_work += 0.5 * step * (now[2] + then[2]);
            }
        }
        self.first.get_or_insert(t);
        self.last = Some((t, integrands));
        Ok(())
    }

    /// Every actuator's sizing, in the model's order.
    pub fn finish(mut self) -> Result<Vec<ActuatorSizing>, SizingError> {
        let (Some(first), Some((last, at_last))) = (self.first, &self.last) else {
            return Err(SizingError::Empty);
        };
        let span = last - first;
        for ((sizing, squared), at_last) in
            self.actuators.iter_mut().zip(&self.squared_torque).zip(at_last)
        {
            // A single instant has its own torque as the mean square.
            sizing.rms_torque =
                if span > 0.0 { (squared / span).sqrt() } else { at_last[0].sqrt() };
        }
        Ok(self.actuators)
    }
}
