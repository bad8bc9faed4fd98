//! Event functions and the location of their zero crossings.
//!
//! An event is a scalar function `g(t, y)` whose sign change in a chosen
//! direction ends the integration (e.g. `g = x - x_end`, rising: the CoM
//! reached the end of the step). Sign changes are detected at the ends of
//! accepted steps and located inside the step on the dense output with
//! Brent's method, so no extra right-hand side evaluations are spent. A
//! function that crosses zero twice within one step is not seen; bound the
//! step with `Options::max_step` if that can happen.

/// Which sign changes of the event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive.
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either of the above.
    Either,
}

impl Direction {
    /// Whether going from `before` to `after` over one step is a crossing.
    /// `before` must be strictly on one side: a zero at the start of the
    /// integration (or exactly at a step end already reported) is not a new
    /// event.
    pub(crate) fn crosses(self, before: f64, after: f64) -> bool {
        let rising = before < 0.0 && after >= 0.0;
        let falling = before > 0.0 && after <= 0.0;
        match self {
            Direction::Rising => rising,
            Direction::Falling => falling,
            Direction::Either => rising || falling,
        }
    }
}

/// A terminal event: integration stops at the first zero crossing of
/// `function` in `direction`.
#[derive(Debug, Clone, Copy)]
pub struct Event<G> {
    /// The event function `g(t, y)`.
    pub function: G,
    /// Which crossings stop the integration.
    pub direction: Direction,
}

impl<G> Event<G> {
    /// Bundles an event function and a direction.
    pub fn new(function: G, direction: Direction) -> Self {
        Self { function, direction }
    }
}

/// Brent's method (Brent 1973, `zeroin`) for a root of `f` in `[a, b]`,
/// given `fa = f(a)` and `fb = f(b)` of strictly opposite signs. Returns
/// the final iterate `b`, which lies within `tolerance + 4 eps |b|` of a
/// sign change. Inverse quadratic or secant steps are used when they stay
/// safely inside the bracket, bisection otherwise, so convergence is
/// guaranteed and superlinear on smooth functions. A non-finite value of `f`
/// is returned as an error with its abscissa.
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tolerance: f64,
) -> Result<f64, (f64, f64)> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    // Bisection alone needs log2(width / tol) < 1100 iterations in f64;
    // Brent at most about the square of that in pathological cases. The cap
    // only guards against a misbehaving (e.g. discontinuous) function.
    for _ in 0..5000 {
        if (fb > 0.0) == (fc > 0.0) {
            // b and c on the same side: restore the bracket [b, a].
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tolerance;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                // Secant.
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                // Inverse quadratic interpolation.
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < 3.0 * xm * q - (tol1 * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return Err((b, fb));
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Crossing rules: strict sign before, zero-or-opposite after.
    #[test]
    fn crossing_rules() {
        use Direction::*;
        assert!(Rising.crosses(-1.0, 1.0) && Rising.crosses(-1.0, 0.0));
        assert!(!Rising.crosses(1.0, -1.0) && !Rising.crosses(0.0, 1.0));
        assert!(Falling.crosses(1.0, -1.0) && Falling.crosses(1.0, 0.0));
        assert!(!Falling.crosses(-1.0, 1.0) && !Falling.crosses(0.0, -1.0));
        assert!(Either.crosses(-1.0, 1.0) && Either.crosses(1.0, -1.0));
        assert!(!Either.crosses(1.0, 2.0) && !Either.crosses(f64::NAN, 1.0));
    }

    /// Brent finds known roots to the requested tolerance: a smooth root
    /// (cos at π/2), a multiple root with a sign change (x³), and a
    /// discontinuous sign change (bisection fallback), each within tol.
    #[test]
    fn brent_finds_known_roots() {
        let tol = 1e-12;
        let r = brent(f64::cos, 1.0, 2.0, 1f64.cos(), 2f64.cos(), tol).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < tol, "{r}");

        let cube = |x: f64| (x - 0.3).powi(3);
        let r = brent(cube, 0.0, 1.0, cube(0.0), cube(1.0), tol).unwrap();
        // x³ is flat (|f| < 1e-12 for |x - 0.3| < 1e-4): the bracket, not
        // |f|, decides convergence, so the sign change is still found to tol.
        assert!((r - 0.3).abs() < 2.0 * tol, "{r}");

        let step = |x: f64| if x < 0.7 { -1.0 } else { 1.0 };
        let r = brent(step, 0.0, 1.0, -1.0, 1.0, tol).unwrap();
        assert!((r - 0.7).abs() < tol, "{r}");
    }

    /// A NaN from the function is reported with its abscissa.
    #[test]
    fn brent_reports_non_finite_values() {
        let f = |x: f64| if x > 0.5 { f64::NAN } else { x - 0.75 };
        let err = brent(f, 0.0, 1.0, -0.75, 0.25, 1e-12).unwrap_err();
        assert!(err.0 > 0.5 && err.1.is_nan());
    }
}
