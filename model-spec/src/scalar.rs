//! Numbers the numeric evaluation can run on: plain `f64`, and hyper-dual numbers, which carry
//! exact first and second derivatives along two directions through every operation. With
//! them the numeric kinematics gives body Jacobians and second derivatives to rounding error,
//! an independent reference for the symbolic derivation and the generated code (finite
//! differences would be accurate to 1e-6 at best).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The operations expressions and kinematics need.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn constant(value: f64) -> Self;
    /// The plain value (the real part).
    fn value(self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sqrt(self) -> Self;
    /// `self` to a constant power.
    fn powf(self, exponent: f64) -> Self;
}

impl Scalar for f64 {
    fn constant(value: f64) -> f64 {
        value
    }
    fn value(self) -> f64 {
        self
    }
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn powf(self, exponent: f64) -> f64 {
        f64::powf(self, exponent)
    }
}

/// a + b·ε₁ + c·ε₂ + d·ε₁ε₂ with ε₁² = ε₂² = 0: evaluating f at x + u·ε₁ + v·ε₂ gives f(x),
/// the directional derivatives ∇f·u and ∇f·v, and the second derivative uᵀ(∇²f)v, exactly.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HyperDual {
    pub re: f64,
    pub e1: f64,
    pub e2: f64,
    pub e12: f64,
}

impl HyperDual {
    pub fn new(re: f64, e1: f64, e2: f64) -> HyperDual {
        HyperDual { re, e1, e2, e12: 0.0 }
    }

    /// f(x) for a function with value f, first derivative f1 and second derivative f2 at x.
    fn chain(self, f: f64, f1: f64, f2: f64) -> HyperDual {
        HyperDual {
            re: f,
            e1: f1 * self.e1,
            e2: f1 * self.e2,
            e12: f1 * self.e12 + f2 * self.e1 * self.e2,
        }
    }
}

impl Add for HyperDual {
    type Output = HyperDual;
    fn add(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re + o.re,
            e1: self.e1 + o.e1,
            e2: self.e2 + o.e2,
            e12: self.e12 + o.e12,
        }
    }
}

impl Sub for HyperDual {
    type Output = HyperDual;
    fn sub(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re - o.re,
            e1: self.e1 - o.e1,
            e2: self.e2 - o.e2,
            e12: self.e12 - o.e12,
        }
    }
}

impl Mul for HyperDual {
    type Output = HyperDual;
    fn mul(self, o: HyperDual) -> HyperDual {
        HyperDual {
            re: self.re * o.re,
            e1: self.re * o.e1 + self.e1 * o.re,
            e2: self.re * o.e2 + self.e2 * o.re,
            e12: self.re * o.e12 + self.e1 * o.e2 + self.e2 * o.e1 + self.e12 * o.re,
        }
    }
}

impl Div for HyperDual {
    type Output = HyperDual;
    fn div(self, o: HyperDual) -> HyperDual {
        let inverse = o.chain(1.0 / o.re, -1.0 / (o.re * o.re), 2.0 / (o.re * o.re * o.re));
        self * inverse
    }
}

impl Neg for HyperDual {
    type Output = HyperDual;
    fn neg(self) -> HyperDual {
        HyperDual { re: -self.re, e1: -self.e1, e2: -self.e2, e12: -self.e12 }
    }
}

impl Scalar for HyperDual {
    fn constant(value: f64) -> HyperDual {
        HyperDual { re: value, ..HyperDual::default() }
    }
    fn value(self) -> f64 {
        self.re
    }
    fn sin(self) -> HyperDual {
        let (s, c) = self.re.sin_cos();
        self.chain(s, c, -s)
    }
    fn cos(self) -> HyperDual {
        let (s, c) = self.re.sin_cos();
        self.chain(c, -s, -c)
    }
    fn sqrt(self) -> HyperDual {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r, -0.25 / (r * self.re))
    }
    fn powf(self, n: f64) -> HyperDual {
        self.chain(
            self.re.powf(n),
            n * self.re.powf(n - 1.0),
            n * (n - 1.0) * self.re.powf(n - 2.0),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_derivatives_are_exact() {
        // f(x, y) = sin(x)·y², at (0.3, 2): ∂f/∂x = cos(0.3)·4, ∂f/∂y = sin(0.3)·4,
        // ∂²f/∂x∂y = cos(0.3)·4.
        let x = HyperDual::new(0.3, 1.0, 0.0);
        let y = HyperDual::new(2.0, 0.0, 1.0);
        let f = Scalar::sin(x) * y * y;
        assert_eq!(f.re, 0.3f64.sin() * 4.0);
        assert_eq!(f.e1, 0.3f64.cos() * 4.0);
        assert_eq!(f.e2, 0.3f64.sin() * 4.0);
        assert!((f.e12 - 0.3f64.cos() * 4.0).abs() < 1e-15);
        // g(x) = 1/x along both directions: g'' = 2/x³.
        let x = HyperDual::new(2.0, 1.0, 1.0);
        let g = HyperDual::constant(1.0) / x;
        assert_eq!((g.re, g.e1, g.e12), (0.5, -0.25, 0.25));
    }
}
