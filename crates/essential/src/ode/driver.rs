//! The adaptive integration loop: step, accept or reject, record the dense
//! output, watch the event function, stop exactly at `t_end`.

use super::OdeError;
use super::control::{StepController, error_norm, euler_probe_step, initial_step};
use super::dopri5::{DenseStep, StageFailure, trial_step};
use super::event::{Event, brent};
use super::options::Options;
use super::solution::{Solution, Stats, Termination};

/// When the proposed step covers all but 1 % of the remaining span, it is
/// stretched to land on `t_end`, so no sliver of a step is left (as in
/// Hairer's DOPRI5).
const LAST_STEP_STRETCH: f64 = 1.01;

/// A step shorter than this many ulps of `t` makes no progress in `t + h`.
const UNDERFLOW_ULPS: f64 = 10.0;

/// Integrates `y' = rhs(t, y)` from `(t0, y0)` to exactly `t_end` with the
/// adaptive Dormand-Prince 5(4) method, keeping the dense output of every
/// accepted step.
///
/// `rhs` may fail: its error aborts the integration and is returned as
/// [`OdeError::Rhs`] with the stage time and state where it happened.
pub fn integrate<const N: usize, E, F>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    options: &Options,
) -> Result<Solution<N>, OdeError<E>>
where
    F: FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
{
    drive::<N, E, F, fn(f64, &[f64; N]) -> f64>(rhs, t0, y0, t_end, None, options)
}

/// Like [`integrate`], but stops earlier at the first crossing of the event
/// function in the event's direction, located on the dense output to
/// `options.event_tolerance` in time. The solution then ends at the event
/// time ([`Termination::Event`]) with the interpolated state there; if no
/// crossing happens it ends at `t_end` ([`Termination::ReachedEnd`]).
/// A zero of the event function at `t0` itself is not an event.
pub fn integrate_until_event<const N: usize, E, F, G>(
    rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    event: Event<G>,
    options: &Options,
) -> Result<Solution<N>, OdeError<E>>
where
    F: FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    G: FnMut(f64, &[f64; N]) -> f64,
{
    drive(rhs, t0, y0, t_end, Some(event), options)
}

fn all_finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn eval_rhs<const N: usize, E, F>(
    rhs: &mut F,
    t: f64,
    y: &[f64; N],
    evaluations: &mut usize,
) -> Result<[f64; N], OdeError<E>>
where
    F: FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
{
    *evaluations += 1;
    rhs(t, y).map_err(|source| OdeError::Rhs { t, state: y.to_vec(), source })
}

fn eval_event<const N: usize, E, G>(g: &mut G, t: f64, y: &[f64; N]) -> Result<f64, OdeError<E>>
where
    G: FnMut(f64, &[f64; N]) -> f64,
{
    let value = g(t, y);
    if value.is_finite() { Ok(value) } else { Err(OdeError::NonFiniteEvent { t, value }) }
}

fn drive<const N: usize, E, F, G>(
    mut rhs: F,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    mut event: Option<Event<G>>,
    options: &Options,
) -> Result<Solution<N>, OdeError<E>>
where
    F: FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    G: FnMut(f64, &[f64; N]) -> f64,
{
    options.validate().map_err(|e| OdeError::InvalidOptions { name: e.name, value: e.value })?;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(OdeError::InvalidSpan { t0, t_end });
    }
    let non_finite = |t: f64, y: &[f64; N]| OdeError::NonFiniteState { t, state: y.to_vec() };
    if !all_finite(&y0) {
        return Err(non_finite(t0, &y0));
    }

    let mut stats = Stats::default();
    let mut f = eval_rhs(&mut rhs, t0, &y0, &mut stats.rhs_evaluations)?;
    if !all_finite(&f) {
        return Err(non_finite(t0, &y0));
    }

    let limit = options.max_step.min(t_end - t0);
    let mut h = match options.initial_step {
        Some(h) => h.min(limit),
        None => {
            let h0 = euler_probe_step(&y0, &f, options, limit);
            let mut probe = y0;
            for (p, d) in probe.iter_mut().zip(&f) {
                *p += h0 * d;
            }
            let f1 = eval_rhs(&mut rhs, t0 + h0, &probe, &mut stats.rhs_evaluations)?;
            initial_step(&y0, &f, h0, &f1, options, limit)
        }
    };

    let mut g_old = match &mut event {
        Some(ev) => eval_event(&mut ev.function, t0, &y0)?,
        None => 0.0,
    };

    let mut solution = Solution::new(t0, y0);
    let mut controller = StepController::new();
    let (mut t, mut y) = (t0, y0);
    let mut after_rejection = false;
    let mut rejected_as_non_finite = false;
    let mut attempts = 0_usize;

    loop {
        if attempts >= options.max_steps {
            return Err(OdeError::TooManySteps { t, max_steps: options.max_steps });
        }
        attempts += 1;

        let remaining = t_end - t;
        let last = LAST_STEP_STRETCH * h >= remaining && remaining <= options.max_step;
        if last {
            h = remaining;
        } else if h < options.min_step || h <= UNDERFLOW_ULPS * f64::EPSILON * t.abs() || h <= 0.0 {
            return Err(if rejected_as_non_finite {
                non_finite(t, &y)
            } else {
                OdeError::StepSizeUnderflow { t, h }
            });
        }
        // The last step lands on t_end exactly, not on the rounded t + h.
        let t_new = if last { t_end } else { t + h };

        let trial = trial_step(&mut rhs, t, &y, &f, h, t_new, &mut stats.rhs_evaluations).map_err(
            |StageFailure { t, state, source }| OdeError::Rhs { t, state: state.to_vec(), source },
        )?;
        let err = error_norm(&trial.error, &y, &trial.y_new, options);
        // An infinite y_new would get an infinite error weight and pass the
        // norm, so finiteness is checked on its own.
        let finite = err.is_finite() && all_finite(&trial.y_new) && all_finite(&trial.f_new);

        if !(finite && err <= 1.0) {
            stats.rejected_steps += 1;
            h = controller.rejected(h, if finite { err } else { f64::NAN }, options);
            after_rejection = true;
            rejected_as_non_finite = !finite;
            continue;
        }

        stats.accepted_steps += 1;
        let dense = DenseStep::new(t, h, &y, &trial);

        if let Some(ev) = &mut event {
            let g_new = eval_event(&mut ev.function, t_new, &trial.y_new)?;
            if ev.direction.crosses(g_old, g_new) {
                let t_event = if g_new == 0.0 {
                    t_new
                } else {
                    let g = &mut ev.function;
                    brent(|s| g(s, &dense.state(s)), t, t_new, g_old, g_new, options.event_tolerance)
                        .map_err(|(t, value)| OdeError::NonFiniteEvent { t, value })?
                };
                let state = if t_event == t_new { trial.y_new } else { dense.state(t_event) };
                solution.push(dense);
                solution.finish(t_event, state, Termination::Event, stats);
                return Ok(solution);
            }
            g_old = g_new;
        }

        solution.push(dense);
        if last {
            solution.finish(t_end, trial.y_new, Termination::ReachedEnd, stats);
            return Ok(solution);
        }
        h = controller.accepted(h, err, after_rejection, options).min(options.max_step);
        t = t_new;
        y = trial.y_new;
        f = trial.f_new;
        after_rejection = false;
        rejected_as_non_finite = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lip::{LipParameters, lip_closed_form, lip_periodic_step, lip_rhs};
    use crate::ode::Direction;
    use proptest::prelude::*;
    use std::cell::Cell;
    use std::convert::Infallible;
    use std::f64::consts::PI;

    type Never = Infallible;

    fn tight() -> Options {
        Options::with_tolerances(1e-13, 1e-13)
    }

    fn decay(t_end: f64, options: &Options) -> Solution<1> {
        integrate(|_, y: &[f64; 1]| Ok::<_, Never>([-2.0 * y[0]]), 0.0, [1.0], t_end, options).unwrap()
    }

    /// Harmonic oscillator x'' = -(2π)² x, x(0) = 1, x'(0) = 0, whose exact
    /// solution is (cos 2πt, -2π sin 2πt).
    fn oscillator(t_end: f64, options: &Options) -> Solution<2> {
        let w = 2.0 * PI;
        integrate(
            move |_, y: &[f64; 2]| Ok::<_, Never>([y[1], -w * w * y[0]]),
            0.0,
            [1.0, 0.0],
            t_end,
            options,
        )
        .unwrap()
    }

    fn oscillator_exact(t: f64) -> [f64; 2] {
        let w = 2.0 * PI;
        [(w * t).cos(), -w * (w * t).sin()]
    }

    /// y' = -2y from 1 over [0, 3]: y(3) = e^-6. With rtol = 1e-10 the
    /// global relative error must be of the order of the tolerance (the
    /// controller bounds each local error by ~tol, and errors of a
    /// contracting problem do not accumulate beyond a few times that).
    #[test]
    fn exponential_decay_matches_exp() {
        let s = decay(3.0, &Options::with_tolerances(1e-10, 1e-14));
        let exact = (-6.0f64).exp();
        let rel = (s.final_state()[0] - exact).abs() / exact;
        assert!(rel < 1e-9, "relative error {rel:e}");
        assert_eq!(s.termination(), Termination::ReachedEnd);
    }

    /// Ten periods of the oscillator: final position and velocity, the phase
    /// (atan2 of the scaled state) and the energy at every step end all stay
    /// within ~tolerance-proportional bounds of the exact solution.
    #[test]
    fn harmonic_oscillator_keeps_phase_and_energy() {
        let w = 2.0 * PI;
        let s = oscillator(10.0, &Options::with_tolerances(1e-11, 1e-11));
        let [x, v] = s.final_state();
        let [xe, ve] = oscillator_exact(10.0);
        assert!((x - xe).abs() < 2e-9 && (v - ve).abs() < 2e-9, "{x} {v}");
        let phase = (-v / w).atan2(x); // exact phase at t = 10 is 20π ≡ 0
        assert!(phase.abs() < 1e-10, "phase error {phase:e}");
        for t in s.step_times() {
            let [x, v] = s.state_at(t).unwrap();
            let energy = x * x + (v / w) * (v / w);
            assert!((energy - 1.0).abs() < 3e-9, "energy {energy} at t = {t}");
        }
    }

    /// The 4-state LIP integrated with tight tolerances matches the
    /// closed-form solution (eqs. 19-20) to 1e-10, at the end and, through
    /// the dense output, between steps.
    #[test]
    fn lip_step_matches_closed_form() {
        let lip = LipParameters::new(0.65, 9.81).unwrap();
        let (x0, zmp) = ([-0.12, 0.06, 0.7, -0.25], [0.02, -0.01]);
        let s = integrate(|_, x: &[f64; 4]| Ok::<_, Never>(lip_rhs(x, zmp, &lip)), 0.0, x0, 0.5, &tight())
            .unwrap();
        for i in 0..=50 {
            let t = 0.5 * f64::from(i) / 50.0;
            let got = s.state_at(t).unwrap();
            let want = lip_closed_form(&lip, &x0, zmp, t);
            for k in 0..4 {
                assert!((got[k] - want.state[k]).abs() < 1e-10, "t = {t}: {got:?} vs {want:?}");
            }
            let d = s.derivative_at(t).unwrap();
            let (vel, acc) = ([want.state[2], want.state[3]], want.acceleration);
            let want_d = [vel[0], vel[1], acc[0], acc[1]];
            for k in 0..4 {
                assert!((d[k] - want_d[k]).abs() < 1e-9, "t = {t}: {d:?} vs {want_d:?}");
            }
        }
        // The periodic state of Case I is reproduced by the integrator too.
        let step = lip_periodic_step(&lip, 0.3, 0.15, 0.5).unwrap();
        let s = integrate(
            |_, x: &[f64; 4]| Ok::<_, Never>(lip_rhs(x, [0.0, 0.0], &lip)),
            0.0,
            step.start,
            0.5,
            &tight(),
        )
        .unwrap();
        for (a, b) in s.final_state().iter().zip(step.end) {
            assert!((a - b).abs() < 1e-10);
        }
    }

    /// Tolerance proportionality: dividing the tolerance by 100 divides the
    /// global error by ~100. With local extrapolation the propagated 5th-order
    /// solution has a local error ~h^6 ~ tol^(6/5) while the step count grows
    /// like tol^(-1/5), so the global error is proportional to tol. Accepted:
    /// ratios in [30, 300] and errors below 20x the tolerance (observed ~4x);
    /// a wrong weight or error coefficient breaks one or the other.
    #[test]
    fn error_scales_with_tolerance() {
        let errors: Vec<f64> = [1e-4, 1e-6, 1e-8, 1e-10]
            .iter()
            .map(|&tol| {
                let s = oscillator(3.0, &Options::with_tolerances(tol, tol));
                let [x, v] = s.final_state();
                let [xe, ve] = oscillator_exact(3.0);
                let err = (x - xe).abs().max((v - ve).abs() / (2.0 * PI));
                assert!(err < 20.0 * tol, "tol {tol:e}: error {err:e}");
                err
            })
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((30.0..300.0).contains(&ratio), "errors {errors:?}");
        }
    }

    /// Between steps the dense output (4th order) follows the exact
    /// solution to within a small multiple of the tolerance, and its
    /// derivative follows the exact derivative; a plain linear interpolation
    /// of the step ends would be off by ~h²/8 |x''| ~ 1e-3 here.
    #[test]
    fn dense_output_between_steps_matches_exact() {
        let tol = 1e-8;
        let s = oscillator(2.0, &Options::with_tolerances(tol, tol));
        let times: Vec<f64> = s.step_times().collect();
        assert!(times.len() > 10, "needs several steps to be meaningful");
        let mut worst = 0.0_f64;
        for pair in times.windows(2) {
            for frac in [0.1, 0.25, 0.5, 0.75, 0.9] {
                let t = pair[0] + frac * (pair[1] - pair[0]);
                let [x, v] = s.state_at(t).unwrap();
                let [xe, ve] = oscillator_exact(t);
                worst = worst.max((x - xe).abs()).max((v - ve).abs() / (2.0 * PI));
                let [dx, dv] = s.derivative_at(t).unwrap();
                let w2 = 4.0 * PI * PI;
                assert!((dx - ve).abs() < 5e-6 && (dv + w2 * xe).abs() < 3e-5, "t = {t}");
            }
        }
        assert!(worst < 20.0 * tol, "dense output error {worst:e}");
        // Out of the span is an error, not an extrapolation.
        assert!(s.state_at(2.0 + 1e-9).is_err() && s.state_at(-1e-9).is_err());
    }

    /// A ball dropped from 10 m (y = [height, velocity], y' = [v, -g]) hits
    /// the ground at sqrt(2h/g); the falling event on the height finds it to
    /// 1e-10 and the state there is (0, -g t*).
    #[test]
    fn falling_ball_event_time() {
        let (g, h0) = (9.81, 10.0);
        let s = integrate_until_event(
            |_, y: &[f64; 2]| Ok::<_, Never>([y[1], -g]),
            0.0,
            [h0, 0.0],
            10.0,
            Event::new(|_, y: &[f64; 2]| y[0], Direction::Falling),
            &Options::default(),
        )
        .unwrap();
        let t_hit = (2.0 * h0 / g).sqrt();
        assert_eq!(s.termination(), Termination::Event);
        assert!((s.t_final() - t_hit).abs() < 1e-10, "{} vs {t_hit}", s.t_final());
        let [height, velocity] = s.final_state();
        assert!(height.abs() < 1e-9 && (velocity + g * t_hit).abs() < 1e-9);
        // The solution ends at the event: beyond it is out of span.
        assert!(s.state_at(t_hit + 1e-6).is_err());
    }

    /// The virtual-constraint use: stop the LIP step when x reaches x_end
    /// (rising). On the periodic Case I step x(t) = a sinh(ω(t - T/2)) with
    /// a = (S/2)/sinh(ωT/2), so x = S/4 at t* = T/2 + asinh(S/(4a))/ω.
    #[test]
    fn lip_event_on_com_position() {
        let lip = LipParameters::new(0.65, 9.81).unwrap();
        let (s_len, t_step) = (0.3, 0.5);
        let step = lip_periodic_step(&lip, s_len, 0.15, t_step).unwrap();
        let w = lip.omega();
        let a = s_len / 2.0 / (w * t_step / 2.0).sinh();
        let t_star = t_step / 2.0 + (s_len / 4.0 / a).asinh() / w;
        let sol = integrate_until_event(
            |_, x: &[f64; 4]| Ok::<_, Never>(lip_rhs(x, [0.0, 0.0], &lip)),
            0.0,
            step.start,
            1.0,
            Event::new(|_, x: &[f64; 4]| x[0] - s_len / 4.0, Direction::Rising),
            &tight(),
        )
        .unwrap();
        assert!((sol.t_final() - t_star).abs() < 1e-10, "{} vs {t_star}", sol.t_final());
        assert!((sol.final_state()[0] - s_len / 4.0).abs() < 1e-10);
    }

    /// Directions select the right crossing of sin t = 0.5 (at π/6 rising,
    /// 5π/6 falling); with no crossing the integration reaches t_end.
    #[test]
    fn event_directions() {
        let run = |dir: Direction, level: f64| {
            integrate_until_event(
                |t: f64, _: &[f64; 1]| Ok::<_, Never>([t.cos()]),
                0.0,
                [0.0],
                3.0,
                Event::new(move |_, y: &[f64; 1]| y[0] - level, dir),
                &tight(),
            )
            .unwrap()
        };
        assert!((run(Direction::Rising, 0.5).t_final() - PI / 6.0).abs() < 1e-10);
        assert!((run(Direction::Falling, 0.5).t_final() - 5.0 * PI / 6.0).abs() < 1e-10);
        assert!((run(Direction::Either, 0.5).t_final() - PI / 6.0).abs() < 1e-10);
        let none = run(Direction::Rising, 2.0);
        assert_eq!((none.termination(), none.t_final()), (Termination::ReachedEnd, 3.0));
    }

    #[derive(Debug, Clone, PartialEq, thiserror::Error)]
    #[error("inverse kinematics failed")]
    struct IkFailure;

    /// A RHS error aborts the integration and comes back with the time and
    /// state the RHS was called with, and as the error's `source()`.
    #[test]
    fn rhs_error_propagates_with_time_and_state() {
        let last_input = Cell::new((0.0, [0.0; 2]));
        let result = integrate(
            |t, y: &[f64; 2]| {
                last_input.set((t, *y));
                if t > 0.3 { Err(IkFailure) } else { Ok([y[1], -y[0]]) }
            },
            0.0,
            [1.0, 0.0],
            1.0,
            &Options::default(),
        );
        let err = result.unwrap_err();
        let (t_seen, y_seen) = last_input.get();
        match &err {
            OdeError::Rhs { t, state, source } => {
                assert!(*t > 0.3 && *t == t_seen, "t = {t}");
                assert_eq!(state.as_slice(), &y_seen);
                assert_eq!(*source, IkFailure);
            }
            other => panic!("unexpected {other:?}"),
        }
        let source = std::error::Error::source(&err).expect("source is exposed");
        assert_eq!(source.to_string(), "inverse kinematics failed");
        assert_eq!(err.to_string(), format!("right-hand side failed at t = {t_seen}"));
    }

    /// Each failure mode is its own typed error with the offending values.
    #[test]
    fn failure_modes_are_typed_errors() {
        let ok = |_: f64, y: &[f64; 1]| Ok::<_, Never>([-y[0]]);
        let d = Options::default();
        assert!(matches!(
            integrate(ok, 1.0, [1.0], 1.0, &d),
            Err(OdeError::InvalidSpan { t0: 1.0, t_end: 1.0 })
        ));
        assert!(matches!(integrate(ok, 1.0, [1.0], 0.0, &d), Err(OdeError::InvalidSpan { .. })));
        assert!(matches!(integrate(ok, 0.0, [1.0], f64::NAN, &d), Err(OdeError::InvalidSpan { .. })));
        assert!(matches!(
            integrate(ok, 0.0, [1.0], 1.0, &Options { rtol: -1.0, ..d }),
            Err(OdeError::InvalidOptions { name: "rtol", value: -1.0 })
        ));
        assert!(matches!(
            integrate(ok, 0.0, [f64::NAN], 1.0, &d),
            Err(OdeError::NonFiniteState { t: 0.0, .. })
        ));
        assert!(matches!(
            integrate(ok, 0.0, [1.0], 1000.0, &Options { max_steps: 5, ..d }),
            Err(OdeError::TooManySteps { max_steps: 5, .. })
        ));
        // A stiff problem needs h < ~3e-5 for stability; min_step = 1e-3 cannot.
        let stiff = |t: f64, y: &[f64; 1]| Ok::<_, Never>([-1e5 * (y[0] - t.cos())]);
        let r = integrate(stiff, 0.0, [0.0], 1.0, &Options { min_step: 1e-3, ..d });
        assert!(matches!(r, Err(OdeError::StepSizeUnderflow { h, .. }) if h < 1e-3), "{r:?}");
        // The RHS turns NaN beyond t = 0.5: reported with the last good state.
        let blows_up = |t: f64, y: &[f64; 1]| Ok::<_, Never>([if t > 0.5 { f64::NAN } else { -y[0] }]);
        match integrate(blows_up, 0.0, [1.0], 1.0, &d) {
            Err(OdeError::NonFiniteState { t, state }) => {
                assert!(t <= 0.5 && t > 0.49, "t = {t}");
                assert!((state[0] - (-t).exp()).abs() < 1e-6);
            }
            other => panic!("unexpected {other:?}"),
        }
        let nan_event =
            Event::new(|t: f64, _: &[f64; 1]| if t > 0.2 { f64::NAN } else { 1.0 }, Direction::Either);
        assert!(matches!(
            integrate_until_event(ok, 0.0, [1.0], 1.0, nan_event, &d),
            Err(OdeError::NonFiniteEvent { .. })
        ));
    }

    /// FSAL: the RHS is called once at t0, once for the initial-step probe,
    /// and 6 times per attempted step (not 7); the counters agree with an
    /// independent count kept by the closure.
    #[test]
    fn fsal_uses_six_evaluations_per_step() {
        let calls = Cell::new(0_usize);
        let s = integrate(
            |_, y: &[f64; 2]| {
                calls.set(calls.get() + 1);
                Ok::<_, Never>([y[1], -y[0]])
            },
            0.0,
            [1.0, 0.0],
            20.0,
            &Options::with_tolerances(1e-9, 1e-9),
        )
        .unwrap();
        let st = s.stats();
        assert!(st.accepted_steps > 20);
        assert_eq!(calls.get(), st.rhs_evaluations);
        assert_eq!(calls.get(), 2 + 6 * (st.accepted_steps + st.rejected_steps));
    }

    /// The end time is hit exactly (not t0 + sum of rounded steps), steps
    /// never exceed max_step, and the dense output at t_end is the final state.
    #[test]
    fn stops_exactly_at_t_end_and_respects_max_step() {
        let t_end = 0.7;
        let options = Options { max_step: 0.03, ..Options::default() };
        let s = decay(t_end, &options);
        assert_eq!(s.t_final(), t_end);
        let times: Vec<f64> = s.step_times().collect();
        assert_eq!(*times.last().unwrap(), t_end);
        assert!(times.windows(2).all(|w| w[1] - w[0] <= 0.03 + 1e-15 && w[1] > w[0]));
        assert_eq!(s.state_at(t_end).unwrap(), s.final_state());
        // A given initial step is used (no probe evaluation: 1 + 6 per step).
        let s = decay(t_end, &Options { initial_step: Some(1e-3), ..Options::default() });
        let st = s.stats();
        assert_eq!(st.rhs_evaluations, 1 + 6 * (st.accepted_steps + st.rejected_steps));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// Random LIP states, ZMPs and heights: integration with tight
        /// tolerances agrees with the closed form at the end and at a random
        /// interior time (dense output) to 1e-9 (states of order 1, growth
        /// e^(ωT) <= ~6, tolerance 1e-13).
        #[test]
        fn lip_integration_matches_closed_form(
            x0 in prop::array::uniform4(-1.0..1.0f64),
            zmp in prop::array::uniform2(-0.1..0.1f64),
            z in 0.4..1.2f64,
            frac in 0.0..1.0f64,
        ) {
            let lip = LipParameters::new(z, 9.81).unwrap();
            let t_end = 0.5;
            let s = integrate(
                |_, x: &[f64; 4]| Ok::<_, Never>(lip_rhs(x, zmp, &lip)),
                0.0, x0, t_end, &tight(),
            ).unwrap();
            for t in [t_end, frac * t_end] {
                let got = s.state_at(t).unwrap();
                let want = lip_closed_form(&lip, &x0, zmp, t).state;
                for k in 0..4 {
                    prop_assert!((got[k] - want[k]).abs() < 1e-9, "t = {}: {:?} vs {:?}", t, got, want);
                }
            }
        }
    }
}
