//! The 3D Linear Inverted Pendulum (Section 2.3, eqs. 19-20) and its
//! symmetric periodic step (Section 5.1 with `Dx = Dy = 0`).
//!
//! With a constant CoM height `z` and no change of angular momentum, the CoM
//! obeys `x'' = (g/z)(x - p_x)`, `y'' = (g/z)(y - p_y)`: two decoupled linear
//! equations with the ZMP `(p_x, p_y)` as input. This is the baseline the
//! essential model is compared with in Case I, and a known-solution test
//! problem for the integrator.
//!
//! States are `[x, y, ẋ, ẏ]` in the stance-foot frame.

/// Why LIP parameters were rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum LipError {
    /// A parameter is NaN or infinite.
    #[error("LIP parameter `{name}` is not finite ({value})")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter that must be strictly positive is not.
    #[error("LIP parameter `{name}` must be positive, got {value}")]
    NonPositive {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

fn finite(name: &'static str, value: f64) -> Result<f64, LipError> {
    if value.is_finite() { Ok(value) } else { Err(LipError::NonFinite { name, value }) }
}

fn positive(name: &'static str, value: f64) -> Result<f64, LipError> {
    if finite(name, value)? > 0.0 { Ok(value) } else { Err(LipError::NonPositive { name, value }) }
}

/// Validated pendulum parameters: CoM height `z > 0` and gravity `g > 0`,
/// with the natural frequency `ω = sqrt(g/z)` computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipParameters {
    com_height: f64,
    gravity: f64,
    omega: f64,
}

impl LipParameters {
    /// Checks that both are finite and positive.
    pub fn new(com_height: f64, gravity: f64) -> Result<Self, LipError> {
        let com_height = positive("com_height", com_height)?;
        let gravity = positive("gravity", gravity)?;
        Ok(Self { com_height, gravity, omega: (gravity / com_height).sqrt() })
    }

    /// CoM height `z`, in metres.
    pub fn com_height(&self) -> f64 {
        self.com_height
    }

    /// Gravity `g`, in m/s².
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Natural frequency `ω = sqrt(g/z)`, in 1/s.
    pub fn omega(&self) -> f64 {
        self.omega
    }
}

/// Eqs. 19-20, the 3D LIP as a first-order system: the time derivative of
/// `[x, y, ẋ, ẏ]` for the ZMP at `zmp = [p_x, p_y]`, i.e.
/// `[ẋ, ẏ, (g/z)(x - p_x), (g/z)(y - p_y)]`.
pub fn lip_rhs(state: &[f64; 4], zmp: [f64; 2], lip: &LipParameters) -> [f64; 4] {
    let w2 = lip.omega * lip.omega;
    [state[2], state[3], w2 * (state[0] - zmp[0]), w2 * (state[1] - zmp[1])]
}

/// State and CoM acceleration of the LIP at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipSample {
    /// `[x, y, ẋ, ẏ]`.
    pub state: [f64; 4],
    /// `[ẍ, ÿ]`.
    pub acceleration: [f64; 2],
}

/// Closed-form solution of eqs. 19-20 for a constant ZMP: from `initial` at
/// time 0, after time `t` (any sign),
/// `x(t) = p + (x0 - p) cosh(ωt) + (ẋ0/ω) sinh(ωt)` and likewise for `y`.
/// The hyperbolic functions overflow for `ωt > ~710`, far beyond any step.
pub fn lip_closed_form(lip: &LipParameters, initial: &[f64; 4], zmp: [f64; 2], t: f64) -> LipSample {
    let w = lip.omega;
    let (c, s) = ((w * t).cosh(), (w * t).sinh());
    let axis = |pos: f64, vel: f64, p: f64| {
        let e = pos - p;
        let x = p + e * c + vel / w * s;
        let v = e * w * s + vel * c;
        (x, v, w * w * (x - p))
    };
    let (x, vx, ax) = axis(initial[0], initial[2], zmp[0]);
    let (y, vy, ay) = axis(initial[1], initial[3], zmp[1]);
    LipSample { state: [x, y, vx, vy], acceleration: [ax, ay] }
}

/// The symmetric periodic step of the LIP with the ZMP at the stance-foot
/// origin: the states at the start and at the end of the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicStep {
    /// `x+* = [-S/2, D/2, ẋ*, -ẏ*]`, just after the support exchange.
    pub start: [f64; 4],
    /// `x-* = [S/2, D/2, ẋ*, ẏ*]`, eq. 52 with `Dx = Dy = 0`.
    pub end: [f64; 4],
}

/// Eq. 52 (Section 5.1) for the LIP with `Dx = Dy = 0`: the periodic state
/// at the end of a step of length `S`, width `D` and duration `T` with the
/// ZMP at the stance origin, `x-* = [S/2, D/2, (S/2) ω coth(ωT/2),
/// (D/2) ω tanh(ωT/2)]`, and the matching start `x+* = [-S/2, D/2, ẋ-*, -ẏ-*]`
/// (the transition of Section 5.1 without impact).
///
/// Why: with the ZMP fixed at 0, `x` must be odd about `T/2`
/// (`x = a sinh(ω(t - T/2))`) to go from `-S/2` to `S/2` with equal end
/// velocities, and `y` even (`y = b cosh(ω(t - T/2))`) to start and end at
/// `D/2` with opposite velocities; evaluating their derivatives at `T` gives
/// the closed forms.
pub fn lip_periodic_step(
    lip: &LipParameters,
    step_length: f64,
    step_width: f64,
    step_duration: f64,
) -> Result<PeriodicStep, LipError> {
    let s = finite("step_length", step_length)?;
    let d = finite("step_width", step_width)?;
    let t = positive("step_duration", step_duration)?;
    let w = lip.omega;
    let th = (w * t / 2.0).tanh();
    let vx = s / 2.0 * w / th;
    let vy = d / 2.0 * w * th;
    Ok(PeriodicStep { start: [-s / 2.0, d / 2.0, vx, -vy], end: [s / 2.0, d / 2.0, vx, vy] })
}

/// Support exchange without impact (Section 5.1): the CoM state at the end
/// of a step, in the old stance-foot frame, expressed in the frame of the new
/// stance foot, which landed at `(step_length, step_width)` in the old frame.
/// The lateral axis is mirrored because left and right legs alternate, so
/// `[x, y, ẋ, ẏ] -> [x - S, D - y, ẋ, -ẏ]`. At the periodic state this is the
/// paper's `x+* = -x-*`, `y+* = y-*`, `ẋ+* = ẋ-*`, `ẏ+* = -ẏ-*`.
pub fn lip_support_exchange(end: &[f64; 4], step_length: f64, step_width: f64) -> [f64; 4] {
    [end[0] - step_length, step_width - end[1], end[2], -end[3]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn case_one() -> LipParameters {
        LipParameters::new(0.65, 9.81).unwrap()
    }

    /// The paper's Case I (S = 0.3, D = 0.15, T = 0.5, z = 0.65, g = 9.81)
    /// prints x-* = [0.15, 0.075, 0.777764, 0.218303]: reproduced to its 6
    /// printed digits.
    #[test]
    fn case_one_periodic_state_matches_paper() {
        let step = lip_periodic_step(&case_one(), 0.3, 0.15, 0.5).unwrap();
        let paper = [0.15, 0.075, 0.777764, 0.218303];
        for (got, want) in step.end.iter().zip(paper) {
            assert!((got - want).abs() < 5e-7, "{:?} vs {paper:?}", step.end);
        }
        assert_eq!(step.start, [-0.15, 0.075, step.end[2], -step.end[3]]);
    }

    /// Flowing the closed form from x+* for T must land on x-*: the periodic
    /// formulas and the solution formula are derived independently (the
    /// former from the symmetry ansatz, the latter from the initial state).
    /// Also, by symmetry, x = 0 and ẏ = 0 at mid-step.
    #[test]
    fn one_step_from_start_lands_on_end() {
        let lip = case_one();
        let step = lip_periodic_step(&lip, 0.3, 0.15, 0.5).unwrap();
        let end = lip_closed_form(&lip, &step.start, [0.0, 0.0], 0.5).state;
        for (a, b) in end.iter().zip(step.end) {
            assert!((a - b).abs() < 1e-14, "{end:?} vs {:?}", step.end);
        }
        let mid = lip_closed_form(&lip, &step.start, [0.0, 0.0], 0.25).state;
        assert!(mid[0].abs() < 1e-15 && mid[3].abs() < 1e-15, "{mid:?}");
        // The support exchange closes the cycle: end -> start.
        assert_eq!(lip_support_exchange(&step.end, 0.3, 0.15), step.start);
    }

    /// At t = 0 the closed form returns the initial state, and its
    /// acceleration is ω²(x - p) as eqs. 19-20 state.
    #[test]
    fn closed_form_at_zero_is_initial_state() {
        let lip = case_one();
        let x0 = [0.1, -0.05, 0.3, 0.2];
        let s = lip_closed_form(&lip, &x0, [0.02, 0.01], 0.0);
        assert_eq!(s.state, x0);
        let w2 = 9.81 / 0.65;
        assert!((s.acceleration[0] - w2 * 0.08).abs() < 1e-14);
        assert!((s.acceleration[1] - w2 * -0.06).abs() < 1e-14);
        assert_eq!(lip_rhs(&x0, [0.02, 0.01], &lip)[..2], [0.3, 0.2]);
    }

    /// Bad parameters are typed errors with the value.
    #[test]
    fn bad_parameters_are_rejected() {
        assert_eq!(
            LipParameters::new(0.0, 9.81),
            Err(LipError::NonPositive { name: "com_height", value: 0.0 })
        );
        assert!(matches!(
            LipParameters::new(0.65, f64::NAN),
            Err(LipError::NonFinite { name: "gravity", .. })
        ));
        assert_eq!(
            lip_periodic_step(&case_one(), 0.3, 0.15, -0.5),
            Err(LipError::NonPositive { name: "step_duration", value: -0.5 })
        );
        assert!(matches!(
            lip_periodic_step(&case_one(), f64::INFINITY, 0.15, 0.5),
            Err(LipError::NonFinite { name: "step_length", .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// The closed form satisfies the ODE: central differences (step δ)
        /// of the closed-form state equal lip_rhs at that state. For one
        /// axis with e = x0 - p, |x'''| = ω²|v| <= ω²(ω|e| + |v0|) cosh(ωt') and
        /// |v'''| = ω⁴|x - p| <= ω³(ω|e| + |v0|) cosh(ωt') (t' = |t| + δ), so the
        /// difference errs by <= M3 δ²/6 plus rounding ~eps X/δ, X the
        /// magnitude of the values; the check allows twice that sum.
        #[test]
        fn closed_form_satisfies_the_ode(
            x0 in prop::array::uniform4(-1.0..1.0f64),
            zmp in prop::array::uniform2(-0.2..0.2f64),
            z in 0.3..1.5f64,
            t in -1.0..1.0f64,
        ) {
            let lip = LipParameters::new(z, 9.81).unwrap();
            let w = lip.omega();
            let delta = 1e-5;
            let at = |t: f64| lip_closed_form(&lip, &x0, zmp, t).state;
            let (sp, sm) = (t + delta, t - delta);
            let (fp, fm) = (at(sp), at(sm));
            let here = lip_closed_form(&lip, &x0, zmp, t);
            let rhs = lip_rhs(&here.state, zmp, &lip);
            let growth = (w * (t.abs() + delta)).cosh();
            for axis in 0..2 {
                let amp = (w * (x0[axis] - zmp[axis]).abs() + x0[axis + 2].abs()) * growth;
                let magnitude = zmp[axis].abs() + amp / w + amp;
                let rounding = 4.0 * f64::EPSILON * magnitude / delta;
                for (k, m3) in [(axis, w * w * amp), (axis + 2, w * w * w * amp)] {
                    let fd = (fp[k] - fm[k]) / (sp - sm);
                    let bound = 2.0 * (m3 * delta * delta / 6.0 + rounding);
                    prop_assert!((fd - rhs[k]).abs() <= bound, "component {}: fd {} rhs {}", k, fd, rhs[k]);
                }
            }
            // The returned acceleration is the rhs's velocity derivative.
            prop_assert_eq!(here.acceleration, [rhs[2], rhs[3]]);
        }

        /// The closed form is a flow: going t1 then t2 equals going t1 + t2
        /// (a property of the true solution, not of the formula's shape).
        #[test]
        fn closed_form_is_a_flow(
            x0 in prop::array::uniform4(-1.0..1.0f64),
            zmp in prop::array::uniform2(-0.2..0.2f64),
            t1 in -0.5..0.5f64,
            t2 in -0.5..0.5f64,
        ) {
            let lip = case_one();
            let mid = lip_closed_form(&lip, &x0, zmp, t1).state;
            let two = lip_closed_form(&lip, &mid, zmp, t2).state;
            let one = lip_closed_form(&lip, &x0, zmp, t1 + t2).state;
            for (a, b) in two.iter().zip(one) {
                prop_assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{:?} vs {:?}", two, one);
            }
        }
    }
}
