//! Polynomials defined by boundary conditions (Sections 6.2.1-6.2.2 and
//! 6.3.1-6.3.2 of the paper, eqs. 54-57 and the ZMP paths).
//!
//! The paper prescribes values, slopes and occasionally curvatures of the
//! desired trajectories at the start, middle and end of a step, and takes the
//! polynomial of lowest degree meeting them. Rather than one hand-derived
//! formula per case, [`Polynomial::from_conditions`] solves the generalized
//! (Birkhoff) Vandermonde system for any such set; the named constructors are
//! thin wrappers documenting which equation they implement.
//!
//! Conditioning: the system is built in the scaled abscissa
//! `u = (s - center) / half_width`, with `center` and `half_width` the middle
//! and half-range of the conditions' abscissae, so `|u| <= 1` on the design
//! interval. In `u` the matrix entries are `k!/(k-d)! u^(k-d)`, all of order
//! one, whatever the units or the offset of `s` (a step starting at
//! `x = 10^6` is as well conditioned as one starting at 0). The coefficients
//! are kept in `u`, so evaluation never forms large powers of `s`.

use super::{Sample, TrajectoryError};

/// Largest number of conditions (so largest degree + 1) supported. The
/// paper needs at most 6 (the quintics of eqs. 54-55); 8 leaves room for
/// curvature conditions at both ends without making the fixed-size solver
/// noticeably larger.
pub const MAX_CONDITIONS: usize = 8;

/// Relative pivot magnitude below which a condition set is reported as
/// singular. Rows are equilibrated to unit max-norm before elimination, so an
/// exactly singular set yields pivots at the rounding level (~1e-16) and a
/// pivot of 1e-10 already means the coefficients would amplify the data by
/// ~1e10: no usable trajectory is lost by rejecting it.
pub const PIVOT_TOLERANCE: f64 = 1e-10;

/// One boundary condition: the `derivative`-th derivative of the polynomial
/// at abscissa `at` equals `value`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// Abscissa where the condition holds.
    pub at: f64,
    /// Derivative order: 0 (value), 1 (slope) or 2 (curvature).
    pub derivative: u8,
    /// Prescribed value of that derivative.
    pub value: f64,
}

impl Condition {
    /// `p(at) = value`.
    pub fn value(at: f64, value: f64) -> Self {
        Self { at, derivative: 0, value }
    }

    /// `p'(at) = value`.
    pub fn slope(at: f64, value: f64) -> Self {
        Self { at, derivative: 1, value }
    }

    /// `p''(at) = value`.
    pub fn curvature(at: f64, value: f64) -> Self {
        Self { at, derivative: 2, value }
    }
}

/// A polynomial of degree `count - 1` meeting `count` boundary conditions,
/// stored as coefficients of the scaled abscissa (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Polynomial {
    /// Coefficients of `u^0, u^1, ...`; only the first `len` are used.
    coefficients: [f64; MAX_CONDITIONS],
    len: usize,
    center: f64,
    half_width: f64,
}

/// `k! / (k - d)!`, the factor brought down by differentiating `u^k` `d`
/// times (zero when `d > k`).
fn falling_factorial(k: usize, d: usize) -> f64 {
    if d > k {
        return 0.0;
    }
    ((k - d + 1)..=k).map(|i| i as f64).product()
}

impl Polynomial {
    /// The polynomial of degree `conditions.len() - 1` meeting every
    /// condition, solved by Gaussian elimination with partial pivoting on the
    /// scaled generalized Vandermonde system.
    ///
    /// Any mix of values, slopes and curvatures at any abscissae is accepted
    /// as long as it determines the polynomial uniquely. Errors name the
    /// offending input: an empty or too long list, non-finite numbers,
    /// derivative orders above 2, the same derivative prescribed twice at one
    /// abscissa, and singular sets (e.g. only slopes, or `p(-1)`, `p(1)`,
    /// `p'(0)` for a quadratic, whose solution is not unique).
    pub fn from_conditions(conditions: &[Condition]) -> Result<Self, TrajectoryError> {
        let n = conditions.len();
        if n == 0 {
            return Err(TrajectoryError::NoConditions);
        }
        if n > MAX_CONDITIONS {
            return Err(TrajectoryError::TooManyConditions { count: n, max: MAX_CONDITIONS });
        }
        validate_each(conditions)?;
        reject_repeated(conditions)?;

        let (center, half_width) = scaling(conditions);
        let (mut matrix, mut rhs) = vandermonde_system(conditions, center, half_width);
        let coefficients = solve_in_place(&mut matrix, &mut rhs, n)?;
        if let Some((degree, &value)) = coefficients[..n].iter().enumerate().find(|(_, c)| !c.is_finite()) {
            return Err(TrajectoryError::NonFiniteCoefficient { degree, value });
        }
        Ok(Self { coefficients, len: n, center, half_width })
    }

    /// Cubic with prescribed values and slopes at both ends: the shape of
    /// eq. 56 (horizontal swing-foot motion, `x_f(x+*) = -S`, `x_f(x-*) = S`
    /// with start slope from the post-impact velocity and zero end slope), of
    /// eq. 57 (orientation and upper-body joints) and of the ZMP path `p_x`
    /// of Section 6.3.2.
    pub fn cubic_hermite(
        s0: f64,
        v0: f64,
        d0: f64,
        s1: f64,
        v1: f64,
        d1: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::from_conditions(&[
            Condition::value(s0, v0),
            Condition::slope(s0, d0),
            Condition::value(s1, v1),
            Condition::slope(s1, d1),
        ])
    }

    /// Quartic with values and slopes at both ends and a value at an
    /// intermediate abscissa: the ZMP path `p_y` of Section 6.3.2
    /// (`p_y(0) = p_y0`, `p_y(T/2) = p_ym`, `p_y(T) = p_yf`, zero end slopes).
    #[allow(clippy::too_many_arguments)] // mirrors the paper's condition list
    pub fn quartic_through_midpoint(
        s0: f64,
        v0: f64,
        d0: f64,
        sm: f64,
        vm: f64,
        s1: f64,
        v1: f64,
        d1: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::from_conditions(&[
            Condition::value(s0, v0),
            Condition::slope(s0, d0),
            Condition::value(sm, vm),
            Condition::value(s1, v1),
            Condition::slope(s1, d1),
        ])
    }

    /// Quintic with values and slopes at the start, an intermediate point and
    /// the end: eq. 54 (vertical CoM motion, `z(x_m) = z_0 + α_z`) and eq. 55
    /// (vertical swing-foot motion reaching `h_z` at `x_m` and landing with
    /// slope `v_z / ẋ-*`).
    #[allow(clippy::too_many_arguments)] // mirrors the paper's condition list
    pub fn quintic_through_midpoint(
        s0: f64,
        v0: f64,
        d0: f64,
        sm: f64,
        vm: f64,
        dm: f64,
        s1: f64,
        v1: f64,
        d1: f64,
    ) -> Result<Self, TrajectoryError> {
        Self::from_conditions(&[
            Condition::value(s0, v0),
            Condition::slope(s0, d0),
            Condition::value(sm, vm),
            Condition::slope(sm, dm),
            Condition::value(s1, v1),
            Condition::slope(s1, d1),
        ])
    }

    /// Value and exact first and second derivatives at `s` (Horner's scheme
    /// in the scaled abscissa, no allocation). Outside the conditions'
    /// interval the polynomial is simply extrapolated.
    pub fn eval(&self, s: f64) -> Sample {
        let u = (s - self.center) / self.half_width;
        let a = &self.coefficients[..self.len];
        // Simultaneous Horner for p, p' and p''/2 (the last coefficient seeds p).
        let mut p = a[self.len - 1];
        let mut dp = 0.0;
        let mut half_ddp = 0.0;
        for &c in a[..self.len - 1].iter().rev() {
            half_ddp = half_ddp * u + dp;
            dp = dp * u + p;
            p = p * u + c;
        }
        // Chain rule: d/ds = (1/half_width) d/du.
        Sample {
            value: p,
            d1: dp / self.half_width,
            d2: 2.0 * half_ddp / (self.half_width * self.half_width),
        }
    }

    /// Degree of the polynomial (number of conditions - 1). A coefficient
    /// may vanish, so the actual degree can be lower.
    pub fn degree(&self) -> usize {
        self.len - 1
    }

    /// Center of the scaled abscissa `u = (s - center) / half_width`.
    pub fn center(&self) -> f64 {
        self.center
    }

    /// Half-width of the scaled abscissa (1 when all conditions share one
    /// abscissa, i.e. a Taylor polynomial).
    pub fn half_width(&self) -> f64 {
        self.half_width
    }

    /// Coefficients of `u^0, u^1, ..., u^degree` in the scaled abscissa.
    pub fn scaled_coefficients(&self) -> &[f64] {
        &self.coefficients[..self.len]
    }
}

/// Each condition must be finite and of derivative order 0, 1 or 2.
fn validate_each(conditions: &[Condition]) -> Result<(), TrajectoryError> {
    for (index, c) in conditions.iter().enumerate() {
        if !c.at.is_finite() || !c.value.is_finite() {
            return Err(TrajectoryError::NonFiniteCondition { index, at: c.at, value: c.value });
        }
        if c.derivative > 2 {
            return Err(TrajectoryError::DerivativeOrderTooHigh { index, derivative: c.derivative });
        }
    }
    Ok(())
}

/// The same derivative twice at one abscissa is reported explicitly (rather
/// than as a generic singular system) because it is the common mistake and
/// the values tell whether it is a mere repetition or a contradiction.
fn reject_repeated(conditions: &[Condition]) -> Result<(), TrajectoryError> {
    for (i, a) in conditions.iter().enumerate() {
        for b in &conditions[i + 1..] {
            if a.at == b.at && a.derivative == b.derivative {
                return Err(if a.value == b.value {
                    TrajectoryError::DuplicateCondition { at: a.at, derivative: a.derivative, value: a.value }
                } else {
                    TrajectoryError::ContradictoryConditions {
                        at: a.at,
                        derivative: a.derivative,
                        first: a.value,
                        second: b.value,
                    }
                });
            }
        }
    }
    Ok(())
}

/// Center and half-width of the abscissae. Halves are taken before the
/// sum/difference so that abscissae near `f64::MAX` cannot overflow. When all
/// abscissae coincide (a Taylor polynomial) any positive width works; 1 keeps
/// `u` in the caller's units.
fn scaling(conditions: &[Condition]) -> (f64, f64) {
    let (lo, hi) = conditions
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.at), hi.max(c.at)));
    let center = lo / 2.0 + hi / 2.0;
    let half_width = hi / 2.0 - lo / 2.0;
    (center, if half_width > 0.0 { half_width } else { 1.0 })
}

type Matrix = [[f64; MAX_CONDITIONS]; MAX_CONDITIONS];

/// Row `i` states `sum_k a_k d^d/du^d u^k (u_i) = value_i h^d`: the
/// condition on `d^d p / ds^d` multiplied by `h^d` so that it reads in `u`.
fn vandermonde_system(
    conditions: &[Condition],
    center: f64,
    half_width: f64,
) -> (Matrix, [f64; MAX_CONDITIONS]) {
    let n = conditions.len();
    let mut matrix = [[0.0; MAX_CONDITIONS]; MAX_CONDITIONS];
    let mut rhs = [0.0; MAX_CONDITIONS];
    for ((row, b), c) in matrix.iter_mut().zip(rhs.iter_mut()).zip(conditions) {
        let u = (c.at - center) / half_width;
        let d = usize::from(c.derivative);
        for (k, entry) in row.iter_mut().enumerate().take(n).skip(d) {
            // powi with a small non-negative exponent: 0^0 = 1 as required.
            *entry = falling_factorial(k, d) * u.powi((k - d) as i32);
        }
        *b = c.value * half_width.powi(i32::from(c.derivative));
    }
    (matrix, rhs)
}

/// Gaussian elimination with partial pivoting on the leading `n x n` block,
/// after scaling each row to unit max-norm so that the pivot test is relative
/// (a row of curvature conditions has entries up to 42, a value row at most 1).
fn solve_in_place(
    matrix: &mut Matrix,
    rhs: &mut [f64; MAX_CONDITIONS],
    n: usize,
) -> Result<[f64; MAX_CONDITIONS], TrajectoryError> {
    for (row, b) in matrix.iter_mut().zip(rhs.iter_mut()).take(n) {
        let norm = row[..n].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if norm > 0.0 {
            row[..n].iter_mut().for_each(|x| *x /= norm);
            *b /= norm;
        }
    }

    for col in 0..n {
        // total_cmp ranks NaN (from overflowed entries) highest, so a NaN
        // column is picked and reported as singular below.
        let pivot_row =
            (col..n).max_by(|&a, &b| matrix[a][col].abs().total_cmp(&matrix[b][col].abs())).unwrap_or(col);
        let pivot = matrix[pivot_row][col].abs();
        if pivot.is_nan() || pivot < PIVOT_TOLERANCE {
            return Err(TrajectoryError::SingularConditions {
                column: col,
                pivot,
                tolerance: PIVOT_TOLERANCE,
            });
        }
        matrix.swap(col, pivot_row);
        rhs.swap(col, pivot_row);
        let (upper, lower) = matrix.split_at_mut(col + 1);
        let pivot_values = &upper[col];
        for (offset, row) in lower[..n - col - 1].iter_mut().enumerate() {
            let factor = row[col] / pivot_values[col];
            if factor != 0.0 {
                for (x, p) in row[col..n].iter_mut().zip(&pivot_values[col..n]) {
                    *x -= factor * p;
                }
                rhs[col + 1 + offset] -= factor * rhs[col];
            }
        }
    }

    let mut x = [0.0; MAX_CONDITIONS];
    for i in (0..n).rev() {
        let tail: f64 = (i + 1..n).map(|k| matrix[i][k] * x[k]).sum();
        x[i] = (rhs[i] - tail) / matrix[i][i];
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    /// Cubic Hermite basis on \[s0, s1\], written independently of the solver.
    fn hermite_closed_form(s0: f64, v0: f64, d0: f64, s1: f64, v1: f64, d1: f64, s: f64) -> Sample {
        let l = s1 - s0;
        let t = (s - s0) / l;
        let (t2, t3) = (t * t, t * t * t);
        let value = v0 * (2.0 * t3 - 3.0 * t2 + 1.0)
            + l * d0 * (t3 - 2.0 * t2 + t)
            + v1 * (-2.0 * t3 + 3.0 * t2)
            + l * d1 * (t3 - t2);
        let dt = v0 * (6.0 * t2 - 6.0 * t)
            + l * d0 * (3.0 * t2 - 4.0 * t + 1.0)
            + v1 * (-6.0 * t2 + 6.0 * t)
            + l * d1 * (3.0 * t2 - 2.0 * t);
        let ddt = v0 * (12.0 * t - 6.0)
            + l * d0 * (6.0 * t - 4.0)
            + v1 * (-12.0 * t + 6.0)
            + l * d1 * (6.0 * t - 2.0);
        Sample { value, d1: dt / l, d2: ddt / (l * l) }
    }

    /// The cubic of eq. 56 must coincide with the textbook Hermite cubic
    /// (value, slope and curvature) at interior and exterior points.
    #[test]
    fn cubic_hermite_matches_hermite_basis() {
        let (s0, v0, d0, s1, v1, d1) = (-0.15, -0.3, 0.8, 0.15, 0.3, 0.0);
        let p = Polynomial::cubic_hermite(s0, v0, d0, s1, v1, d1).unwrap();
        for i in 0..=20 {
            let s = -0.2 + 0.02 * f64::from(i);
            let (got, want) = (p.eval(s), hermite_closed_form(s0, v0, d0, s1, v1, d1, s));
            assert!(close(got.value, want.value, 1e-14), "{got:?} {want:?}");
            assert!(close(got.d1, want.d1, 1e-12), "{got:?} {want:?}");
            assert!(close(got.d2, want.d2, 1e-10), "{got:?} {want:?}");
        }
    }

    /// The scaled abscissa makes the result independent of the offset of s:
    /// a unit interval starting at 1e6 (where s^3 ~ 1e18 would wreck a
    /// monomial basis) still reproduces the Hermite cubic to ~1e-9 relative
    /// (the residual loss is the rounding of s - 1e6 itself, ~1e-10).
    #[test]
    fn far_offset_interval_is_well_conditioned() {
        let (s0, s1) = (1e6, 1e6 + 1.0);
        let p = Polynomial::cubic_hermite(s0, 1.0, -2.0, s1, 3.0, 0.5).unwrap();
        for i in 0..=10 {
            let s = s0 + 0.1 * f64::from(i);
            let (got, want) = (p.eval(s), hermite_closed_form(s0, 1.0, -2.0, s1, 3.0, 0.5, s));
            assert!(close(got.value, want.value, 1e-9), "{got:?} {want:?}");
            assert!(close(got.d1, want.d1, 1e-8), "{got:?} {want:?}");
            assert!(close(got.d2, want.d2, 1e-7), "{got:?} {want:?}");
        }
    }

    /// Eq. 54 with zero slopes everywhere and equal end values has the closed
    /// form z0 + αz 16 τ²(1-τ)², τ = (s-s0)/(s1-s0): the quintic's leading
    /// coefficient must vanish and the rest must match.
    #[test]
    fn quintic_eq54_symmetric_bump_closed_form() {
        let (x0, x1, z0, alpha) = (-0.16, 0.16, 0.65, 0.02);
        let p = Polynomial::quintic_through_midpoint(x0, z0, 0.0, 0.0, z0 + alpha, 0.0, x1, z0, 0.0).unwrap();
        assert_eq!(p.degree(), 5);
        for i in 0..=16 {
            let s = x0 + 0.02 * f64::from(i);
            let t = (s - x0) / (x1 - x0);
            let l = x1 - x0;
            let value = z0 + alpha * 16.0 * t * t * (1.0 - t) * (1.0 - t);
            let d1 = alpha * 16.0 * (2.0 * t - 6.0 * t * t + 4.0 * t * t * t) / l;
            let d2 = alpha * 16.0 * (2.0 - 12.0 * t + 12.0 * t * t) / (l * l);
            let got = p.eval(s);
            assert!(close(got.value, value, 1e-14), "{got:?}");
            assert!(close(got.d1, d1, 1e-12), "{got:?}");
            assert!(close(got.d2, d2, 1e-10), "{got:?}");
        }
    }

    /// The ZMP path p_y of Section 6.3.2 (0.01 -> 0 at T/2 -> 0.01, zero end
    /// slopes) is 0.01 (1 - 16 τ²(1-τ)²): checked at the nodes and between.
    #[test]
    fn quartic_zmp_path_closed_form() {
        let t_step = 0.6;
        let p = Polynomial::quartic_through_midpoint(0.0, 0.01, 0.0, 0.3, 0.0, t_step, 0.01, 0.0).unwrap();
        for i in 0..=12 {
            let t = 0.05 * f64::from(i);
            let tau = t / t_step;
            let want = 0.01 * (1.0 - 16.0 * tau * tau * (1.0 - tau) * (1.0 - tau));
            assert!(close(p.eval(t).value, want, 1e-15), "t = {t}");
        }
        // Zero slope at both ends is part of the specification.
        assert!(p.eval(0.0).d1.abs() < 1e-14);
        assert!(p.eval(t_step).d1.abs() < 1e-14);
    }

    /// A single condition gives a constant; a Taylor set at one abscissa
    /// gives the Taylor polynomial (half-width fallback path).
    #[test]
    fn degenerate_interval_sets() {
        let c = Polynomial::from_conditions(&[Condition::value(3.0, 2.5)]).unwrap();
        assert_eq!(c.eval(-7.0), Sample { value: 2.5, d1: 0.0, d2: 0.0 });

        // p(s) = 1 + 2(s-2) + (3/2)(s-2)^2 from p(2)=1, p'(2)=2, p''(2)=3.
        let p = Polynomial::from_conditions(&[
            Condition::curvature(2.0, 3.0),
            Condition::value(2.0, 1.0),
            Condition::slope(2.0, 2.0),
        ])
        .unwrap();
        let got = p.eval(4.0);
        assert!(close(got.value, 1.0 + 4.0 + 6.0, 1e-13), "{got:?}");
        assert!(close(got.d1, 2.0 + 6.0, 1e-13), "{got:?}");
        assert!(close(got.d2, 3.0, 1e-13), "{got:?}");
    }

    /// Every kind of bad input is rejected with the offending values, never
    /// a panic.
    #[test]
    fn bad_inputs_are_typed_errors() {
        use TrajectoryError as E;
        assert_eq!(Polynomial::from_conditions(&[]), Err(E::NoConditions));

        let many: Vec<_> = (0..9).map(|i| Condition::value(f64::from(i), 0.0)).collect();
        assert_eq!(Polynomial::from_conditions(&many), Err(E::TooManyConditions { count: 9, max: 8 }));
        // Exactly 8 distinct values is the supported maximum (degree 7).
        assert_eq!(Polynomial::from_conditions(&many[..8]).unwrap().degree(), 7);

        let nan = [Condition::value(0.0, 1.0), Condition::value(f64::NAN, 1.0)];
        assert!(matches!(Polynomial::from_conditions(&nan), Err(E::NonFiniteCondition { index: 1, .. })));
        let inf = [Condition::slope(0.0, f64::INFINITY)];
        assert!(matches!(
            Polynomial::from_conditions(&inf),
            Err(E::NonFiniteCondition { index: 0, at: 0.0, value }) if value == f64::INFINITY
        ));

        let jerk = [Condition::value(0.0, 1.0), Condition { at: 1.0, derivative: 3, value: 0.0 }];
        assert_eq!(
            Polynomial::from_conditions(&jerk),
            Err(E::DerivativeOrderTooHigh { index: 1, derivative: 3 })
        );

        let dup = [Condition::value(0.5, 1.0), Condition::value(1.0, 0.0), Condition::value(0.5, 1.0)];
        assert_eq!(
            Polynomial::from_conditions(&dup),
            Err(E::DuplicateCondition { at: 0.5, derivative: 0, value: 1.0 })
        );
        let contra = [Condition::slope(0.5, 1.0), Condition::value(1.0, 0.0), Condition::slope(0.5, 2.0)];
        assert_eq!(
            Polynomial::from_conditions(&contra),
            Err(E::ContradictoryConditions { at: 0.5, derivative: 1, first: 1.0, second: 2.0 })
        );
    }

    /// Singular sets that are not simple repetitions: detected by the pivot
    /// test. Each has a nonzero polynomial meeting the homogeneous
    /// conditions, so no unique solution exists.
    #[test]
    fn singular_sets_are_rejected() {
        let singular = |c: &[Condition]| {
            matches!(Polynomial::from_conditions(c), Err(TrajectoryError::SingularConditions { .. }))
        };
        // Only slopes: constants are in the kernel.
        assert!(singular(&[Condition::slope(0.0, 1.0), Condition::slope(1.0, 1.0)]));
        // Curvature on a line: x -> 0 and x -> s both are in the kernel.
        assert!(singular(&[Condition::value(0.0, 1.0), Condition::curvature(1.0, 1.0)]));
        // p(-1), p(1), p'(0) on quadratics: s^2 - 1 is in the kernel.
        assert!(singular(&[
            Condition::value(-1.0, 0.0),
            Condition::value(1.0, 0.0),
            Condition::slope(0.0, 1.0)
        ]));
        // Two values 1e-14 apart on a unit interval: numerically duplicate.
        assert!(singular(&[
            Condition::value(0.0, 0.0),
            Condition::value(1.0, 1.0),
            Condition::value(1.0 - 1e-14, 2.0)
        ]));
    }

    /// Overflowing data is reported, not turned into a polynomial of infinities.
    #[test]
    fn overflowing_coefficients_are_rejected() {
        // Slope 1e300 over a half-width of 1e100 is 1e400 in the scaled system.
        let c = [Condition::value(-1e100, 0.0), Condition::slope(1e100, 1e300)];
        let r = Polynomial::from_conditions(&c);
        assert!(matches!(r, Err(TrajectoryError::NonFiniteCoefficient { .. })), "{r:?}");
    }

    // ----- property tests -------------------------------------------------

    /// A random condition set: nodes spread over [a, a + length] with gaps of
    /// at least ~5 % of the length, and at each node a non-empty subset of
    /// derivative orders {0, 1, 2}. Node 0 always carries a value condition,
    /// the total is 2..=6. Returned as (nodes, per-condition (node, order)).
    fn condition_layout() -> impl Strategy<Value = (Vec<f64>, Vec<(usize, u8)>)> {
        (nodes(0), prop::collection::vec(1u8..8, 6)).prop_map(|(nodes, masks)| {
            let mut layout = Vec::new();
            for (node, &mask) in masks.iter().enumerate().take(nodes.len()) {
                let mask = if node == 0 { mask | 1 } else { mask };
                for order in 0..3u8 {
                    if mask & (1 << order) != 0 && layout.len() < 6 {
                        layout.push((node, order));
                    }
                }
            }
            if layout.len() < 2 {
                // Only p(a) so far: add the slope there (a Taylor pair).
                layout.push((0, 1));
            }
            (nodes, layout)
        })
    }

    /// Sorted abscissae: the first at a random a in [-100, 100], then
    /// `min_gaps..=5` gaps, each 0.2..1 relative to the others (so at least
    /// ~5 % of the total), scaled to a total length 10^[-3, 3].
    fn nodes(min_gaps: usize) -> impl Strategy<Value = Vec<f64>> {
        (-100.0..100.0f64, -3.0..3.0f64, prop::collection::vec(0.2..1.0f64, min_gaps..6)).prop_map(
            |(a, log_len, gaps)| {
                let length = 10f64.powf(log_len);
                let total: f64 = gaps.iter().sum();
                let mut nodes = vec![a];
                let mut acc = 0.0;
                for g in &gaps {
                    acc += g;
                    nodes.push(a + length * acc / total);
                }
                nodes
            },
        )
    }

    /// A Hermite layout (orders 0..m_i at node i, m_i in 1..=3) over at
    /// least 2 nodes, truncated to 6 conditions: always uniquely solvable.
    fn hermite_layout() -> impl Strategy<Value = (Vec<f64>, Vec<(usize, u8)>)> {
        (nodes(1), prop::collection::vec(1u8..=3, 6)).prop_map(|(nodes, counts)| {
            let mut layout = Vec::new();
            for (node, &count) in counts.iter().enumerate().take(nodes.len()) {
                for order in 0..count {
                    if layout.len() < 6 {
                        layout.push((node, order));
                    }
                }
            }
            (nodes, layout)
        })
    }

    /// Pólya condition: for every k, at least k+1 conditions of order <= k.
    /// Necessary for a unique solution whatever the nodes: the columns of
    /// degree <= k are zero in the rows of order > k.
    fn polya(layout: &[(usize, u8)]) -> bool {
        (0..layout.len()).all(|k| layout.iter().filter(|(_, d)| usize::from(*d) <= k).count() > k)
    }

    /// Atkinson-Sharma (1969): Pólya plus no odd supported sequence implies
    /// the Birkhoff problem is uniquely solvable for all ordered distinct
    /// nodes. A sequence is a maximal run of consecutive orders at one node;
    /// it is supported when nodes on both sides carry lower orders.
    fn atkinson_sharma_poised(layout: &[(usize, u8)], node_count: usize) -> bool {
        if !polya(layout) {
            return false;
        }
        let has = |node: usize, order: u8| layout.contains(&(node, order));
        for node in 0..node_count {
            let mut order = 1u8;
            while order < 3 {
                if has(node, order) && !has(node, order - 1) {
                    let mut len = 0;
                    while order + len < 3 && has(node, order + len) {
                        len += 1;
                    }
                    let lower = |n: usize| layout.iter().any(|&(m, d)| m == n && d < order);
                    let left = (0..node).any(lower);
                    let right = (node + 1..node_count).any(lower);
                    if len % 2 == 1 && left && right {
                        return false;
                    }
                    order += len;
                } else {
                    order += 1;
                }
            }
        }
        true
    }

    fn to_conditions(nodes: &[f64], layout: &[(usize, u8)], values: &[f64]) -> Vec<Condition> {
        layout
            .iter()
            .zip(values)
            .map(|(&(node, derivative), &value)| Condition { at: nodes[node], derivative, value })
            .collect()
    }

    /// Normwise residual of the conditions in the scaled system, relative to
    /// ||A||_inf ||a||_inf + ||b||_inf (the backward-error scale). Row i of A
    /// is recomputed here from the definition of the condition.
    fn relative_residual(p: &Polynomial, conditions: &[Condition]) -> f64 {
        let h = p.half_width();
        let a_norm = p.scaled_coefficients().iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let mut worst_row_sum = 0.0_f64;
        let mut b_norm = 0.0_f64;
        let mut worst_residual = 0.0_f64;
        for c in conditions {
            let d = i32::from(c.derivative);
            let u = (c.at - p.center()) / h;
            let row_sum: f64 = (0..conditions.len())
                .map(|k| falling_factorial(k, d as usize) * u.abs().powi((k as i32 - d).max(0)))
                .sum();
            worst_row_sum = worst_row_sum.max(row_sum);
            let sample = p.eval(c.at);
            let got = [sample.value, sample.d1, sample.d2][d as usize];
            b_norm = b_norm.max((c.value * h.powi(d)).abs());
            worst_residual = worst_residual.max(((got - c.value) * h.powi(d)).abs());
        }
        worst_residual / (worst_row_sum * a_norm + b_norm).max(f64::MIN_POSITIVE)
    }

    /// First and second central differences of `f` at `s` with step `delta`,
    /// using the abscissae actually representable (`s + delta` rounds when
    /// |s| >> delta), so that the only errors are truncation and the
    /// rounding of the function values.
    fn central_differences(f: impl Fn(f64) -> f64, s: f64, delta: f64) -> (f64, f64) {
        let (sp, sm) = (s + delta, s - delta);
        let (fp, f0, fm) = (f(sp), f(s), f(sm));
        let d1 = (fp - fm) / (sp - sm);
        let d2 = 2.0 * ((fp - f0) / (sp - s) - (f0 - fm) / (s - sm)) / (sp - sm);
        (d1, d2)
    }

    // Tolerance justification for the residual checks: Gaussian elimination
    // with partial pivoting is normwise backward stable with
    // ||r|| <= gamma_{3n} rho_n n ||A|| ||a||, gamma_{3n} ~ 3n eps and the
    // growth rho_n <= 2^(n-1) = 32 for n = 6, i.e. <= ~4e-12 in the worst
    // case and ~1e-15 in practice; Horner adds ~2n eps of the same scale.
    // 1e-11 therefore cannot fail for a correct solver, while any real bug
    // (a wrong scaling power, a swapped row) leaves residuals of order one.
    const RESIDUAL_TOL: f64 = 1e-11;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// Every accepted polynomial meets its conditions; poised sets
        /// (Atkinson-Sharma) must be accepted; sets violating Pólya must be
        /// rejected as singular (they are singular for every choice of nodes).
        #[test]
        fn polynomial_meets_random_conditions(
            (nodes, layout) in condition_layout(),
            values in prop::collection::vec(-10.0..10.0f64, 6),
        ) {
            let conditions = to_conditions(&nodes, &layout, &values);
            let result = Polynomial::from_conditions(&conditions);
            if !polya(&layout) {
                let singular = matches!(result, Err(TrajectoryError::SingularConditions { .. }));
                prop_assert!(singular, "{:?}", result);
            } else {
                if atkinson_sharma_poised(&layout, nodes.len()) {
                    prop_assert!(result.is_ok(), "poised set rejected: {:?} {:?}", conditions, result);
                }
                match result {
                    Ok(p) => {
                        prop_assert_eq!(p.degree(), conditions.len() - 1);
                        let r = relative_residual(&p, &conditions);
                        prop_assert!(r <= RESIDUAL_TOL, "residual {} for {:?}", r, conditions);
                    }
                    Err(e) => prop_assert!(
                        matches!(e, TrajectoryError::SingularConditions { .. }),
                        "unexpected {:?}", e
                    ),
                }
            }
        }

        /// Conditions sampled from a known polynomial of the right degree
        /// give back that polynomial everywhere on the interval (uniqueness
        /// plus forward accuracy). The known polynomial q(u) = sum b_k u^k
        /// lives in the scaled abscissa of the nodes, |b_k| <= 1. Hermite
        /// layouts (orders 0..m at each node) are always poised. The forward
        /// error is bounded by cond(A) times the ~1e-15 backward error; with
        /// node gaps >= ~5 % of the interval the worst error seen over 20 000
        /// cases was 2.5e-14 sum |b_k|, so the 1e-9 bound still admits
        /// condition numbers up to ~1e6 while any wrong coefficient shows up
        /// at order one.
        #[test]
        fn polynomial_reproduces_its_own_degree(
            (nodes, hermite) in hermite_layout(),
            b in prop::collection::vec(-1.0..1.0f64, 6),
            probes in prop::collection::vec(0.0..1.0f64, 8),
        ) {
            let n = hermite.len();
            let (lo, hi) = (nodes[0], nodes[nodes.len() - 1]);
            let (c, h) = (lo / 2.0 + hi / 2.0, hi / 2.0 - lo / 2.0);
            let q = |s: f64, d: u8| -> f64 {
                let u = (s - c) / h;
                let du: f64 = (0..n)
                    .map(|k| b[k] * falling_factorial(k, usize::from(d)) * u.powi((k as i32 - i32::from(d)).max(0)))
                    .sum();
                du / h.powi(i32::from(d))
            };
            let conditions: Vec<Condition> = hermite
                .iter()
                .map(|&(node, d)| Condition { at: nodes[node], derivative: d, value: q(nodes[node], d) })
                .collect();
            let used_hi = conditions.iter().fold(f64::NEG_INFINITY, |m, c| m.max(c.at));
            let p = Polynomial::from_conditions(&conditions).unwrap();
            let scale: f64 = b[..n].iter().map(|x| x.abs()).sum::<f64>();
            for t in probes {
                let s = lo + t * (used_hi - lo);
                let err = (p.eval(s).value - q(s, 0)).abs();
                prop_assert!(err <= 1e-9 * scale, "err {} at {} for {:?}", err, s, conditions);
            }
        }

        /// Exact derivatives agree with central finite differences. In the
        /// scaled abscissa with |u| <= 1 and degree <= 5, |p'''| <= 60 A and
        /// |p''''| <= 120 A with A = sum |a_k|. With du = 1e-4 the first
        /// difference errs by <= 60 A du^2 / 6 + eps A / du ~ 1e-7 A, and with
        /// du = 1e-3 the second by <= 120 A du^2 / 12 + 4 eps A / du^2 ~ 1e-5 A
        /// (in u units; divided by h and h^2 for s units). Checked at 2e-7 A
        /// and 2e-5 A, far below the error of a wrong chain-rule factor.
        #[test]
        fn polynomial_derivatives_match_finite_differences(
            (nodes, layout) in condition_layout(),
            values in prop::collection::vec(-10.0..10.0f64, 6),
            t in 0.0..1.0f64,
        ) {
            let conditions = to_conditions(&nodes, &layout, &values);
            let Ok(p) = Polynomial::from_conditions(&conditions) else {
                return Ok(());
            };
            let h = p.half_width();
            let big_a: f64 = p.scaled_coefficients().iter().map(|x| x.abs()).sum();
            // A point of the design interval (|u| <= 1 - du so probes stay inside).
            let u = -0.998 + 1.996 * t;
            let s = p.center() + h * u;
            let f = |x: f64| p.eval(x).value;
            let (fd1, _) = central_differences(f, s, 1e-4 * h);
            let (_, fd2) = central_differences(f, s, 1e-3 * h);
            let exact = p.eval(s);
            prop_assert!((fd1 - exact.d1).abs() <= 2e-7 * big_a / h, "d1 {} vs {}", exact.d1, fd1);
            prop_assert!((fd2 - exact.d2).abs() <= 2e-5 * big_a / (h * h), "d2 {} vs {}", exact.d2, fd2);
        }
    }
}
