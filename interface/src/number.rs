//! Numbers as messages print them: an overflowing `1e300` as written, never as three
//! hundred digits, so that an error about a value reads like the value the user typed.

/// `value` as Rust prints it between 10⁻⁴ and 10⁶ (and 0), in exponent form outside.
pub fn quoted(value: f64) -> String {
    if in_plain_range(value) { value.to_string() } else { format!("{value:e}") }
}

/// `value` with `decimals` decimals between 10⁻⁴ and 10⁶ (and 0), in exponent form with as
/// many decimals outside.
pub fn rounded(value: f64, decimals: usize) -> String {
    if in_plain_range(value) {
        format!("{value:.decimals$}")
    } else {
        format!("{value:.decimals$e}")
    }
}

fn in_plain_range(value: f64) -> bool {
    let size = value.abs();
    size == 0.0 || (1e-4..1e6).contains(&size)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_and_small_numbers_read_as_written() {
        assert_eq!(quoted(1e300), "1e300");
        assert_eq!(quoted(-2.5e-7), "-2.5e-7");
        assert_eq!(quoted(0.865), "0.865");
        assert_eq!(quoted(0.0), "0");
        assert_eq!(rounded(5e299, 4), "5.0000e299");
        assert_eq!(rounded(0.91604, 4), "0.9160");
        assert_eq!(rounded(f64::INFINITY, 2), "inf");
    }
}
