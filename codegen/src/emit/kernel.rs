//! The `sin_cos_batch` item of the generated modules: the kernel's source
//! (`sin_cos_batch.rs`, plain Rust that the tests here compile and check) parsed into tokens,
//! and the `use` that submodules need to call it.

use proc_macro2::TokenStream;
use quote::quote;

use super::error::EmitError;
use super::function::identifiers;

/// The kernel's source text, copied into each generated module that calls it.
const SOURCE: &str = include_str!("sin_cos_batch.rs");

/// The name generated code calls.
pub(crate) const NAME: &str = "sin_cos_batch";

/// The kernel function, if any of `items` calls it (a model with at most one angle per
/// function has no use for it).
pub(crate) fn kernel_item(items: &[TokenStream]) -> Result<Option<TokenStream>, EmitError> {
    if !calls_kernel(items) {
        return Ok(None);
    }
    let file = syn::parse_file(SOURCE).map_err(|error| EmitError::Syntax {
        what: format!("the kernel `{NAME}`"),
        message: error.to_string(),
    })?;
    let items = file.items;
    Ok(Some(quote!(#(#items)*)))
}

/// `use super::sin_cos_batch;` for a submodule whose `items` call the kernel.
pub(crate) fn kernel_import(items: &[TokenStream]) -> Option<TokenStream> {
    calls_kernel(items).then(|| {
        quote!(
            use super::sin_cos_batch;
        )
    })
}

fn calls_kernel(items: &[TokenStream]) -> bool {
    items.iter().any(|item| identifiers(item).contains(NAME))
}

#[cfg(test)]
#[path = "sin_cos_batch.rs"]
mod source;

#[cfg(test)]
mod tests {
    use super::source::sin_cos_batch;

    /// The largest difference from `f64::sin_cos`, in units of f64::EPSILON relative to the
    /// larger of the value and 2⁻²⁰ (near a zero of sin or cos the absolute error counts).
    fn worst_error<const K: usize>(angles: [f64; K]) -> f64 {
        let (sines, cosines) = sin_cos_batch(angles);
        let mut worst = 0.0f64;
        for ((angle, sine), cosine) in angles.iter().zip(sines).zip(cosines) {
            let (expected_sine, expected_cosine) = angle.sin_cos();
            for (got, expected) in [(sine, expected_sine), (cosine, expected_cosine)] {
                let scale = expected.abs().max(1.0 / 1048576.0) * f64::EPSILON;
                worst = worst.max((got - expected).abs() / scale);
            }
        }
        worst
    }

    #[test]
    fn kernel_agrees_with_libm_to_an_ulp_over_the_range() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut worst = 0.0f64;
        for scale in [1e-9, 1e-3, 0.7, 3.2, 10.0, 100.0, 1e4, 1048576.0] {
            for _ in 0..20_000 {
                let angles: [f64; 7] = std::array::from_fn(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    ((state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
                });
                worst = worst.max(worst_error(angles));
            }
        }
        assert!(worst <= 2.0, "{worst} ulp");
    }

    #[test]
    fn quadrant_boundaries_and_tiny_angles_are_within_an_ulp() {
        let quarter = std::f64::consts::FRAC_PI_2;
        let angles: [f64; 9] = [
            0.0,
            -0.0,
            quarter,
            -quarter,
            2.0 * quarter,
            3.0 * quarter,
            -5.0 * quarter,
            1e-300,
            7.5,
        ];
        assert!(worst_error(angles) <= 2.0);
    }

    #[test]
    fn out_of_range_and_non_finite_angles_fall_back_to_libm() {
        let angles = [0.5, 1e7, f64::INFINITY, f64::NAN, -3e300];
        let (sines, cosines) = sin_cos_batch(angles);
        for ((angle, sine), cosine) in angles.iter().zip(sines).zip(cosines) {
            let (s, c) = angle.sin_cos();
            assert!(sine.to_bits() == s.to_bits() && cosine.to_bits() == c.to_bits(), "{angle}");
        }
    }
}
