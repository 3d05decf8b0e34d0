//! The actuator sizing a command reports ([`exo_runtime::sizing`]): the JSON key `actuators`,
//! a table in the text, a torque–speed plot per actuator (motor side with the motor's limits
//! drawn as its envelope, as motor catalogues show it, where the actuator has a drive), and
//! the first instant a motor's limit is exceeded, which makes a motion infeasible.

use crate::plot::{Series, line_chart};
use exo_interface::ModelInfo;
use exo_runtime::sizing::{ActuatorSizing, LimitExceeded};
use serde_json::{Map, Value, json};
use std::fmt::Write;

/// The actuators' sizing by name: {`peak_torque_nm`, `rms_torque_nm`, `peak_speed_rad_s`,
/// `peak_power_w`, `positive_work_j`, `negative_work_j`, `motor`: null or
/// {`peak_torque_nm`, `peak_speed_rad_s`, `within_limits`, …}} (peaks are magnitudes, with
/// the instants in `…_at_s`).
pub fn json(info: &ModelInfo, sizings: &[ActuatorSizing]) -> Value {
    let actuators: Map<String, Value> = info
        .actuators
        .iter()
        .zip(sizings)
        .map(|(name, s)| {
            let motor = s.motor.as_ref().map(|m| {
                json!({
                    "gear_ratio": m.drive.gear_ratio,
                    "peak_torque_nm": m.peak_torque.value.abs(),
                    "peak_torque_at_s": m.peak_torque.t,
                    "peak_speed_rad_s": m.peak_speed.value.abs(),
                    "peak_speed_at_s": m.peak_speed.t,
                    "max_torque_nm": m.drive.max_torque,
                    "max_speed_rad_s": m.drive.max_speed,
                    "within_limits": m.within_limits(),
                    "exceeded": m.exceeded.map(|e| json!({
                        "t_s": e.t,
                        "limit": e.limit.name(),
                        "value": e.value,
                        "maximum": e.maximum,
                    })),
                })
            });
            let value = json!({
                "peak_torque_nm": s.peak_torque.value.abs(),
                "peak_torque_at_s": s.peak_torque.t,
                "rms_torque_nm": s.rms_torque,
                "peak_speed_rad_s": s.peak_speed.value.abs(),
                "peak_speed_at_s": s.peak_speed.t,
                "peak_power_w": s.peak_power.value.abs(),
                "peak_power_at_s": s.peak_power.t,
                "positive_work_j": s.positive_work,
                "negative_work_j": s.negative_work,
                "motor": motor,
            });
            (name.to_string(), value)
        })
        .collect();
    Value::Object(actuators)
}

/// The table of the text report.
pub fn text(info: &ModelInfo, sizings: &[ActuatorSizing]) -> String {
    let mut out = String::from(
        "\nactuators (joint side; peaks are magnitudes; the motor side where a drive is given):\n\n",
    );
    let _ = writeln!(
        out,
        "| actuator | peak torque, N·m | RMS torque, N·m | peak speed, rad/s | peak power, W | work +, J | work −, J | motor torque, N·m (limit) | motor speed, rad/s (limit) |"
    );
    let _ = writeln!(out, "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
    let limit = |value: f64, maximum: Option<f64>| match maximum {
        Some(maximum) => format!("{value:.3} ({maximum})"),
        None => format!("{value:.3}"),
    };
    for (name, s) in info.actuators.iter().zip(sizings) {
        let (motor_torque, motor_speed) = match &s.motor {
            Some(m) => (
                limit(m.peak_torque.value.abs(), m.drive.max_torque),
                limit(m.peak_speed.value.abs(), m.drive.max_speed),
            ),
            None => ("-".into(), "-".into()),
        };
        let _ = writeln!(
            out,
            "| {name} | {:.2} | {:.2} | {:.3} | {:.2} | {:.3} | {:.3} | {motor_torque} | {motor_speed} |",
            s.peak_torque.value.abs(),
            s.rms_torque,
            s.peak_speed.value.abs(),
            s.peak_power.value.abs(),
            s.positive_work,
            s.negative_work,
        );
    }
    out
}

/// The first motor limit exceeded along the motion, with the actuator's name.
pub fn first_exceeded<'i>(
    info: &'i ModelInfo,
    sizings: &[ActuatorSizing],
) -> Option<(&'i str, LimitExceeded)> {
    info.actuators
        .iter()
        .zip(sizings)
        .filter_map(|(name, s)| Some((&**name, s.motor.as_ref()?.exceeded?)))
        .min_by(|a, b| a.1.t.total_cmp(&b.1.t))
}

/// The condition a motor limit states, as the feasibility reports name conditions.
pub fn condition(actuator: &str, exceeded: &LimitExceeded) -> String {
    format!(
        "{} of {actuator} at most {} (asked {:.4})",
        exceeded.limit.name(),
        exceeded.maximum,
        exceeded.value.abs()
    )
}

/// `torque_speed_<actuator>.svg` for every actuator: the motion's path in the torque–speed
/// plane, motor side with the limits' rectangle where the actuator has a drive.
pub fn plots(info: &ModelInfo, sizings: &[ActuatorSizing]) -> Vec<(String, String)> {
    info.actuators
        .iter()
        .zip(sizings)
        .map(|(name, s)| {
            let (ratio, side) = match &s.motor {
                Some(m) => (m.drive.gear_ratio, "motor"),
                None => (1.0, "joint"),
            };
            // Thinned to about 2,000 points, as the time plots are.
            let stride = (s.operating_points.len() / 2000).max(1);
            let path: Vec<(f64, f64)> = s
                .operating_points
                .iter()
                .step_by(stride)
                .map(|&(w, t)| (w * ratio, t / ratio))
                .collect();
            let mut series = vec![Series { name: "the motion", points: path }];
            if let Some(m) = &s.motor
                && let (Some(torque), Some(speed)) = (m.drive.max_torque, m.drive.max_speed)
            {
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0)];
                let envelope = corners.iter().map(|(w, t)| (w * speed, t * torque)).collect();
                series.push(Series { name: "the motor's limits", points: envelope });
            }
            let title = format!("{name}: torque against speed, {side} side");
            let chart = line_chart(
                &title,
                &format!("{side} speed, rad/s"),
                &format!("{side} torque, N·m"),
                &series,
            );
            (format!("torque_speed_{name}.svg"), chart)
        })
        .collect()
}
