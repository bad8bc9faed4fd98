//! Error measurement and step-size selection for the embedded 5(4) pair.

use super::options::Options;

/// Order of the error estimate plus one: the local error of the embedded
/// 4th-order solution scales like `h^5`.
const ERROR_EXPONENT_ORDER: f64 = 5.0;

/// Standard weighted RMS norm of the error estimate:
/// `sqrt(mean_i (err_i / (atol + rtol * max(|y_i|, |y_new_i|)))^2)`.
/// A step is acceptable when it is <= 1.
pub(crate) fn error_norm<const N: usize>(
    error: &[f64; N],
    y: &[f64; N],
    y_new: &[f64; N],
    options: &Options,
) -> f64 {
    weighted_rms(error, |i| y[i].abs().max(y_new[i].abs()), options)
}

fn weighted_rms<const N: usize>(v: &[f64; N], magnitude: impl Fn(usize) -> f64, options: &Options) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let sum: f64 = v
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let w = e / (options.atol + options.rtol * magnitude(i));
            w * w
        })
        .sum();
    (sum / N as f64).sqrt()
}

/// Starting step size after Hairer, Nørsett & Wanner (Section II.4, code
/// HINIT), with RMS norms: a first guess `0.01 |y0| / |f0|`, an explicit
/// Euler probe to estimate the second derivative, then the step for which
/// `h^5 max(|f0|, |y''|) = 0.01`, capped at 100 times the first guess and at
/// `limit`. `f1` is `f(t0 + h0, y0 + h0 f0)`, computed by the caller from
/// [`euler_probe_step`] so that right-hand side errors stay with it.
pub(crate) fn initial_step<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    h0: f64,
    f1: &[f64; N],
    options: &Options,
    limit: f64,
) -> f64 {
    let d1 = weighted_rms(f0, |i| y0[i].abs(), options);
    let mut diff = [0.0; N];
    for (d, (a, b)) in diff.iter_mut().zip(f1.iter().zip(f0)) {
        *d = a - b;
    }
    let d2 = weighted_rms(&diff, |i| y0[i].abs(), options) / h0;
    let scale = d1.max(d2);
    let h1 = if !scale.is_finite() {
        // The probe failed to give a usable curvature: stay at the guess.
        h0
    } else if scale <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / scale).powf(1.0 / ERROR_EXPONENT_ORDER)
    };
    (100.0 * h0).min(h1).min(limit)
}

/// First guess of the initial step and length of the Euler probe.
pub(crate) fn euler_probe_step<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    options: &Options,
    limit: f64,
) -> f64 {
    let d0 = weighted_rms(y0, |i| y0[i].abs(), options);
    let d1 = weighted_rms(f0, |i| y0[i].abs(), options);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 || !d1.is_finite() { 1e-6 } else { 0.01 * d0 / d1 };
    h0.min(limit)
}

/// Step-size controller of Hairer's DOPRI5: PI control
/// `h_new = h * safety * err^-(1/5 - 0.75 beta) * err_prev^beta`, limited to
/// `[min_factor, max_factor] * h`. `err_prev` is the error of the previous
/// accepted step (floored at 1e-4 so a lucky tiny error does not inflate the
/// next step).
pub(crate) struct StepController {
    previous_error: f64,
}

impl StepController {
    pub fn new() -> Self {
        Self { previous_error: 1e-4 }
    }

    /// `err^(1/5 - 0.75 beta) / safety`, the classical part of the ratio
    /// h / h_new.
    fn proportional(err: f64, options: &Options) -> f64 {
        err.powf(1.0 / ERROR_EXPONENT_ORDER - 0.75 * options.beta) / options.safety
    }

    /// Next step after an accepted step of size `h` with error norm `err`
    /// (<= 1). After a rejection the step may not grow.
    pub fn accepted(&mut self, h: f64, err: f64, after_rejection: bool, options: &Options) -> f64 {
        let ratio = Self::proportional(err, options) / self.previous_error.powf(options.beta);
        let ratio = ratio.clamp(1.0 / options.max_factor, 1.0 / options.min_factor);
        self.previous_error = err.max(1e-4);
        let h_new = h / ratio;
        if after_rejection { h_new.min(h) } else { h_new }
    }

    /// Smaller step after a rejected step of size `h` with error norm `err`
    /// (> 1, or non-finite, in which case the smallest ratio is used).
    pub fn rejected(&self, h: f64, err: f64, options: &Options) -> f64 {
        let shrink = if err.is_finite() {
            Self::proportional(err, options).min(1.0 / options.min_factor)
        } else {
            1.0 / options.min_factor
        };
        h / shrink
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The norm is the RMS of err / (atol + rtol max(|y|, |y_new|)): checked
    /// on hand-computed weights.
    #[test]
    fn error_norm_is_weighted_rms() {
        let o = Options::with_tolerances(1e-3, 1e-6);
        let e = [1e-6, 2e-3];
        let y = [0.0, 1.0];
        let y_new = [1.0, -0.5];
        // weights: 1e-6 + 1e-3 * 1 = 1.001e-3 for both components.
        let w: f64 = 1.001e-3;
        let want = (((1e-6 / w).powi(2) + (2e-3 / w).powi(2)) / 2.0).sqrt();
        assert!((error_norm(&e, &y, &y_new, &o) - want).abs() < 1e-15);
    }

    /// Controller limits: a zero error grows the step by max_factor (not to
    /// infinity), a huge or non-finite error shrinks it by min_factor, and
    /// after a rejection the step never grows.
    #[test]
    fn controller_respects_its_limits() {
        let o = Options::default();
        let mut c = StepController::new();
        assert!((c.accepted(1.0, 0.0, false, &o) - o.max_factor).abs() < 1e-12);
        assert!((c.rejected(1.0, 1e30, &o) - o.min_factor).abs() < 1e-12);
        assert!((c.rejected(1.0, f64::NAN, &o) - o.min_factor).abs() < 1e-12);
        assert!(c.accepted(1.0, 1e-6, true, &o) <= 1.0);
        // err = 1 with no history effect (beta = 0) gives h * safety.
        let o0 = Options { beta: 0.0, ..o };
        let mut c0 = StepController::new();
        assert!((c0.accepted(1.0, 1.0, false, &o0) - o0.safety).abs() < 1e-12);
    }

    /// Initial step for y' = -y, y(0) = 1 with rtol = 0, atol = 1e-6: the
    /// first guess is 0.01 |y|/|f| = 0.01, the curvature estimate |f1 - f0|/h0
    /// = 1 (in weighted units 1e6), so h = (0.01 / 1e6)^(1/5) = 0.0251...;
    /// the cap 100 h0 = 1 does not bind.
    #[test]
    fn initial_step_follows_hairer() {
        let o = Options { rtol: 0.0, atol: 1e-6, ..Options::default() };
        let (y0, f0) = ([1.0], [-1.0]);
        let h0 = euler_probe_step(&y0, &f0, &o, f64::INFINITY);
        assert!((h0 - 0.01).abs() < 1e-15);
        let f1 = [-(1.0 - h0)];
        let h = initial_step(&y0, &f0, h0, &f1, &o, f64::INFINITY);
        assert!((h - (0.01f64 / 1e6).powf(0.2)).abs() < 1e-12, "{h}");
        // The limit (span or max_step) always binds.
        assert_eq!(initial_step(&y0, &f0, h0, &f1, &o, 1e-3), 1e-3);
    }
}
