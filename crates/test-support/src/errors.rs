//! Error measures between two vectors of the same length.

/// max |a - b| / max(1, max |a|, max |b|): a relative error with an absolute floor of one unit
/// (N, N m, m, rad/s ...) so that near-zero quantities are compared absolutely.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(1.0_f64, |s, x| s.max(x.abs()));
    abs_err(a, b) / scale
}

/// max |a - b|.
pub fn abs_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0_f64, |e, (x, y)| e.max((x - y).abs()))
}

/// max |a|.
pub fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0_f64, |s, x| s.max(x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_relative_error_has_a_floor_of_one_unit() {
        assert_eq!(abs_err(&[1.0, -2.0], &[1.5, -2.0]), 0.5);
        assert_eq!(rel_err(&[0.001], &[0.002]), 0.001);
        assert_eq!(rel_err(&[10.0], &[11.0]), 1.0 / 11.0);
        assert_eq!(max_abs(&[0.5, -3.0, 2.0]), 3.0);
    }
}
