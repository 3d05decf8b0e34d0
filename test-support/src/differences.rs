//! Derivatives by differences, accurate enough to check exact ones: central differences
//! extrapolated to step zero (Richardson), the one-sided formula for a value at the edge of
//! its range, and the relative error the checks compare with.

/// The derivative of `f` at 0 by central differences with steps `step`, `step`/2, …,
/// `step`/2^(levels − 1), extrapolated to step zero: each level removes the next even power
/// of the step, so the error is O(step^(2·levels)). `None` if `f` has no value at a step.
pub fn richardson(
    step: f64,
    levels: usize,
    f: impl Fn(f64) -> Option<Vec<f64>>,
) -> Option<Vec<f64>> {
    let central = |h: f64| -> Option<Vec<f64>> {
        let (up, down) = (f(h)?, f(-h)?);
        Some(up.iter().zip(&down).map(|(a, b)| (a - b) / (2.0 * h)).collect())
    };
    let mut table: Vec<Vec<f64>> =
        (0..levels).map(|k| central(step / 2f64.powi(k as i32))).collect::<Option<_>>()?;
    for level in 1..levels {
        // (4^k·D(h/2) − D(h)) / (4^k − 1)
        let factor = 4f64.powi(level as i32);
        table = table
            .windows(2)
            .map(|pair| {
                pair[0]
                    .iter()
                    .zip(&pair[1])
                    .map(|(a, b)| (factor * b - a) / (factor - 1.0))
                    .collect()
            })
            .collect();
    }
    table.pop()
}

/// The derivative of `f` at 0 from one side, for a value at the edge of its range (a
/// parameter that is 0 and may not be negative): the five-point forward formula, error
/// O(step⁴), exact for polynomials of degree four or less.
pub fn one_sided(step: f64, f: impl Fn(f64) -> Option<Vec<f64>>) -> Option<Vec<f64>> {
    let values: Vec<Vec<f64>> = (0..5).map(|k| f(step * f64::from(k))).collect::<Option<_>>()?;
    let weights = [-25.0, 48.0, -36.0, 16.0, -3.0];
    Some(
        (0..values[0].len())
            .map(|i| {
                weights.iter().zip(&values).map(|(w, v)| w * v[i]).sum::<f64>() / (12.0 * step)
            })
            .collect(),
    )
}

/// The largest difference over the largest entry of `expected` (at least 1).
pub fn relative_error(ours: &[f64], expected: &[f64]) -> f64 {
    let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    ours.iter().zip(expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extrapolation_removes_the_step_errors_of_a_sine() {
        // d/dx sin(1 + x) at 0 is cos 1; one central difference at 0.2 is off by 7e-3.
        let f = |h: f64| Some(vec![(1.0 + h).sin()]);
        let plain = richardson(0.2, 1, f).unwrap()[0];
        let extrapolated = richardson(0.2, 4, f).unwrap()[0];
        assert!((plain - 1f64.cos()).abs() > 1e-3);
        assert!((extrapolated - 1f64.cos()).abs() < 1e-12, "{extrapolated}");
        let forward = one_sided(1e-3, |h| Some(vec![(1.0 + h).powi(3)])).unwrap()[0];
        assert!((forward - 3.0).abs() < 1e-9, "{forward}");
    }
}
