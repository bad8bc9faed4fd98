//! Cycloidal swing-foot motion of Section 6.1.1.
//!
//! A cycloid starts and ends with zero velocity (and zero acceleration for
//! the advance), so the swing foot leaves and touches the ground without
//! impact, which the 3D LIP cannot model. The paper gives
//!
//! ```text
//! x_f(t) = x_f0 + 2S (t/T - sin(2πt/T) / (2π))
//! z_f(t) = h_z (2t/T - sin(4πt/T) / (2π))                 t <= T/2
//!        = h_z - h_z ((2t - T)/T - sin(4πt/T) / (2π))     t >  T/2
//! ```
//!
//! with `x_f0 = -S`, so the foot travels from `-S` to `+S` while lifting to
//! `h_z` at mid-step. Outside `[0, T]` the same formulas are evaluated as is
//! (the first branch of the lift for `t < 0`, the second for `t > T`).

use super::{Sample, TrajectoryError};
use std::f64::consts::PI;

fn finite(name: &'static str, value: f64) -> Result<f64, TrajectoryError> {
    if value.is_finite() { Ok(value) } else { Err(TrajectoryError::NonFiniteParameter { name, value }) }
}

fn positive_duration(duration: f64) -> Result<f64, TrajectoryError> {
    if duration.is_finite() && duration > 0.0 {
        Ok(duration)
    } else {
        Err(TrajectoryError::NonPositiveDuration { duration })
    }
}

/// Horizontal cycloid of Section 6.1.1: from `start` at `t = 0` to
/// `start + length` at `t = duration`, with zero velocity and acceleration
/// at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycloidAdvance {
    start: f64,
    length: f64,
    duration: f64,
}

impl CycloidAdvance {
    /// A cycloid from `start` to `start + length` over `duration` (> 0).
    /// `length` may be negative (walking backwards) or zero.
    pub fn new(start: f64, length: f64, duration: f64) -> Result<Self, TrajectoryError> {
        Ok(Self {
            start: finite("start", start)?,
            length: finite("length", length)?,
            duration: positive_duration(duration)?,
        })
    }

    /// The paper's swing foot, Section 6.1.1: `x_f0 = -S` and travel `2S`,
    /// i.e. from `-S` to `+S` (in the stance-foot frame) over one step.
    pub fn swing_foot(step_length: f64, duration: f64) -> Result<Self, TrajectoryError> {
        let s = finite("step_length", step_length)?;
        Self::new(-s, 2.0 * s, duration)
    }

    /// Position at `t = 0`.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Signed distance travelled over the duration (`2S` in the paper).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Duration `T` of the motion.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Section 6.1.1, `x_f,d(t) = x_f0 + 2S (t/T - sin(2πt/T)/(2π))`, with
    /// its exact time derivatives.
    pub fn eval(&self, t: f64) -> Sample {
        let tau = t / self.duration;
        let (sin, cos) = (2.0 * PI * tau).sin_cos();
        let rate = self.length / self.duration;
        Sample {
            value: self.start + self.length * (tau - sin / (2.0 * PI)),
            d1: rate * (1.0 - cos),
            d2: rate * 2.0 * PI / self.duration * sin,
        }
    }
}

/// Vertical cycloid of Section 6.1.1: from 0 up to `height` at mid-duration
/// and back to 0, with zero velocity at the start, the apex and the end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycloidLift {
    height: f64,
    duration: f64,
}

impl CycloidLift {
    /// A lift of apex `height` (`h_z`) over `duration` (> 0).
    pub fn new(height: f64, duration: f64) -> Result<Self, TrajectoryError> {
        Ok(Self { height: finite("height", height)?, duration: positive_duration(duration)? })
    }

    /// Apex height `h_z`, reached at `duration / 2`.
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Duration `T` of the motion.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Section 6.1.1, the piecewise `z_f,d(t)` (rising branch for
    /// `t <= T/2`, falling branch after), with its exact time derivatives.
    /// Both branches meet at `T/2` with value `h_z` and zero velocity and
    /// acceleration, so the lift is C² (its jerk jumps there).
    pub fn eval(&self, t: f64) -> Sample {
        let tau = t / self.duration;
        let (sin, cos) = (4.0 * PI * tau).sin_cos();
        let h = self.height;
        let speed = 2.0 * h / self.duration * (1.0 - cos);
        let accel = 8.0 * PI * h / (self.duration * self.duration) * sin;
        if tau <= 0.5 {
            Sample { value: h * (2.0 * tau - sin / (2.0 * PI)), d1: speed, d2: accel }
        } else {
            Sample {
                value: h - h * ((2.0 * t - self.duration) / self.duration - sin / (2.0 * PI)),
                d1: -speed,
                d2: -accel,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Rounding of sin(2π) etc. is ~2.5e-16, times the amplitudes below.
    const TOL: f64 = 1e-14;

    /// Case I of the paper: S = 0.3 m, T = 0.5 s. The foot goes from -S to +S
    /// (x_f0 = -S plus 2S), at rest at both ends, through 0 at T/2 with the
    /// cycloid's peak speed 2 * 2S / T.
    #[test]
    fn advance_goes_from_minus_s_to_plus_s_at_rest() {
        let (s, t) = (0.3, 0.5);
        let a = CycloidAdvance::swing_foot(s, t).unwrap();
        let (start, end, mid) = (a.eval(0.0), a.eval(t), a.eval(t / 2.0));
        assert!((start.value + s).abs() < TOL && start.d1.abs() < TOL && start.d2.abs() < TOL);
        assert!((end.value - s).abs() < TOL && end.d1.abs() < TOL && end.d2.abs() < TOL);
        assert!(mid.value.abs() < TOL);
        assert!((mid.d1 - 2.0 * 2.0 * s / t).abs() < TOL);
        // Quarter step: -S + 2S (1/4 - 1/(2π)), acceleration 2S 2π / T^2.
        let q = a.eval(t / 4.0);
        assert!((q.value - (-s + 2.0 * s * (0.25 - 1.0 / (2.0 * PI)))).abs() < TOL);
        assert!((q.d2 - 2.0 * s * 2.0 * PI / (t * t)).abs() < 1e-12);
    }

    /// The lift leaves and lands with zero height and velocity, peaks at h
    /// at T/2 with zero velocity and acceleration, and is symmetric in time
    /// (z(t) = z(T - t)), as the paper's two branches imply.
    #[test]
    fn lift_is_at_rest_at_ends_and_peaks_at_mid_step() {
        let (h, t) = (0.05, 0.5);
        let l = CycloidLift::new(h, t).unwrap();
        for end in [l.eval(0.0), l.eval(t)] {
            assert!(end.value.abs() < TOL && end.d1.abs() < TOL, "{end:?}");
        }
        let apex = l.eval(t / 2.0);
        assert!((apex.value - h).abs() < TOL && apex.d1.abs() < TOL && apex.d2.abs() < 1e-13);
        // Just after the apex (falling branch) the state is continuous.
        let after = l.eval(t / 2.0 * (1.0 + 1e-12));
        assert!((after.value - h).abs() < 1e-12 && after.d1.abs() < 1e-10);
        for i in 1..50 {
            let s = t * f64::from(i) / 100.0;
            let (up, down) = (l.eval(s), l.eval(t - s));
            assert!((up.value - down.value).abs() < TOL, "asymmetric at {s}");
            assert!((up.d1 + down.d1).abs() < 1e-13, "velocity not mirrored at {s}");
            assert!(up.d1 > 0.0 && down.d1 < 0.0, "not monotone around {s}");
        }
        // Quarter step: h (1/2 - sin(π)/(2π)) = h/2, speed 2h/T (1 - cos π) = 4h/T.
        let q = l.eval(t / 4.0);
        assert!((q.value - h / 2.0).abs() < TOL && (q.d1 - 4.0 * h / t).abs() < 1e-13);
    }

    /// Outside [0, T] the formula continues as is: the advance keeps moving
    /// (x(T + δ) = x_f0 + 2S (1 + δ/T - sin(2πδ/T)/(2π))), the lift goes below
    /// the ground on the falling branch.
    #[test]
    fn formulas_extend_outside_the_interval() {
        let a = CycloidAdvance::new(-0.15, 0.3, 0.5).unwrap();
        let d = 0.01;
        let want = -0.15 + 0.3 * (1.0 + d / 0.5 - (2.0 * PI * d / 0.5).sin() / (2.0 * PI));
        assert!((a.eval(0.5 + d).value - want).abs() < TOL);
        assert!(CycloidLift::new(0.05, 0.5).unwrap().eval(0.51).value < 0.0);
    }

    /// Bad parameters are typed errors carrying the value.
    #[test]
    fn bad_parameters_are_rejected() {
        assert_eq!(
            CycloidAdvance::new(f64::NAN, 1.0, 1.0).unwrap_err().to_string(),
            "parameter `start` is not finite (NaN)"
        );
        assert_eq!(
            CycloidAdvance::swing_foot(0.3, 0.0),
            Err(TrajectoryError::NonPositiveDuration { duration: 0.0 })
        );
        assert_eq!(
            CycloidLift::new(0.05, -1.0),
            Err(TrajectoryError::NonPositiveDuration { duration: -1.0 })
        );
        assert!(matches!(
            CycloidLift::new(f64::INFINITY, 1.0),
            Err(TrajectoryError::NonFiniteParameter { name: "height", .. })
        ));
        assert!(CycloidLift::new(0.05, f64::INFINITY).is_err());
    }

    fn central_differences(f: impl Fn(f64) -> f64, s: f64, delta: f64) -> (f64, f64) {
        let (sp, sm) = (s + delta, s - delta);
        let (fp, f0, fm) = (f(sp), f(s), f(sm));
        let d1 = (fp - fm) / (sp - sm);
        let d2 = 2.0 * ((fp - f0) / (sp - s) - (f0 - fm) / (s - sm)) / (sp - sm);
        (d1, d2)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// Exact derivatives vs central differences, in the normalized time
        /// τ = t/T with step δτ. For the advance, |d³x/dτ³| <= 4π² |L| and
        /// |d⁴x/dτ⁴| <= 8π³ |L|; with δτ = 1e-4 the first difference errs by
        /// <= 4π² |L| δτ²/6 + eps (|x0| + |L|)/δτ ~ 7e-8 |L| + 2e-12 (|x0|+|L|),
        /// with δτ = 1e-3 the second by <= 8π³|L| δτ²/12 + 4 eps (..)/δτ² ~
        /// 2e-5 |L| + 1e-9 (..). Checked at 2e-7 and 5e-5 of (|x0| + |L|),
        /// then scaled by 1/T and 1/T².
        #[test]
        fn advance_derivatives_match_finite_differences(
            start in -1.0..1.0f64,
            length in -1.0..1.0f64,
            duration in 0.1..2.0f64,
            tau in -0.1..1.1f64,
        ) {
            let a = CycloidAdvance::new(start, length, duration).unwrap();
            let t = tau * duration;
            let scale = start.abs() + length.abs();
            let (fd1, _) = central_differences(|x| a.eval(x).value, t, 1e-4 * duration);
            let (_, fd2) = central_differences(|x| a.eval(x).value, t, 1e-3 * duration);
            let e = a.eval(t);
            prop_assert!((fd1 - e.d1).abs() <= 2e-7 * scale / duration, "{} vs {}", e.d1, fd1);
            prop_assert!((fd2 - e.d2).abs() <= 5e-5 * scale / (duration * duration), "{} vs {}", e.d2, fd2);
        }

        /// Same for the lift: |d³z/dτ³| <= 32π² |h| and |d⁴z/dτ⁴| <= 128π³ |h|
        /// (piecewise), so with the same steps the bounds are ~6e-7 |h| and
        /// ~3.3e-4 |h|; checked at 1e-6 and 1e-3 of |h| (|z''| reaches 8π|h|,
        /// so the second check is still relative 4e-5). The second difference
        /// needs f''' continuous across the stencil, so points within 2 δτ of
        /// the apex (where the jerk jumps) are excluded; the apex itself is
        /// covered by the deterministic test.
        #[test]
        fn lift_derivatives_match_finite_differences(
            height in -0.2..0.2f64,
            duration in 0.1..2.0f64,
            tau in -0.1..1.1f64,
        ) {
            let l = CycloidLift::new(height, duration).unwrap();
            let t = tau * duration;
            let (fd1, _) = central_differences(|x| l.eval(x).value, t, 1e-4 * duration);
            let e = l.eval(t);
            prop_assert!((fd1 - e.d1).abs() <= 1e-6 * height.abs() / duration, "{} vs {}", e.d1, fd1);
            if (tau - 0.5).abs() > 2e-3 {
                let (_, fd2) = central_differences(|x| l.eval(x).value, t, 1e-3 * duration);
                prop_assert!(
                    (fd2 - e.d2).abs() <= 1e-3 * height.abs() / (duration * duration),
                    "{} vs {}", e.d2, fd2
                );
            }
        }
    }
}
