//! The trivial trajectory: a fixed value.

use super::Sample;

/// A trajectory that keeps one value for every abscissa (e.g. the constant
/// CoM height of Case I, or a fixed upper-body joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constant(pub f64);

impl Constant {
    /// The value, with both derivatives zero, whatever `s`.
    pub fn eval(&self, _s: f64) -> Sample {
        Sample { value: self.0, d1: 0.0, d2: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant has its value everywhere and no slope or curvature,
    /// including far outside any interval of interest.
    #[test]
    fn constant_has_zero_derivatives_everywhere() {
        for s in [-1e9, -1.0, 0.0, 0.25, 1e9] {
            assert_eq!(Constant(-0.7).eval(s), Sample { value: -0.7, d1: 0.0, d2: 0.0 });
        }
    }
}
