//! The result of an integration: every accepted step's interpolant, so the
//! state and its derivative can be evaluated anywhere in the span afterwards
//! (e.g. to write uniformly spaced samples).

use super::dopri5::DenseStep;

/// Why the integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// `t_end` was reached exactly.
    ReachedEnd,
    /// The event function crossed zero; [`Solution::t_final`] is the
    /// located crossing time.
    Event,
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Right-hand side evaluations (including the initial-step probe).
    pub rhs_evaluations: usize,
    /// Accepted steps.
    pub accepted_steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
}

/// A time outside the integrated span was requested.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("t = {t} is outside the solution span [{start}, {end}]")]
pub struct OutOfSpan {
    /// The requested time.
    pub t: f64,
    /// Start of the span.
    pub start: f64,
    /// End of the span (`t_end` or the event time).
    pub end: f64,
}

/// Dense solution of one integration on `[t_start, t_final]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution<const N: usize> {
    steps: Vec<DenseStep<N>>,
    t_start: f64,
    initial_state: [f64; N],
    t_final: f64,
    final_state: [f64; N],
    termination: Termination,
    stats: Stats,
}

impl<const N: usize> Solution<N> {
    pub(crate) fn new(t_start: f64, initial_state: [f64; N]) -> Self {
        Self {
            steps: Vec::new(),
            t_start,
            initial_state,
            t_final: t_start,
            final_state: initial_state,
            termination: Termination::ReachedEnd,
            stats: Stats::default(),
        }
    }

    pub(crate) fn push(&mut self, step: DenseStep<N>) {
        self.steps.push(step);
    }

    pub(crate) fn finish(&mut self, t: f64, state: [f64; N], termination: Termination, stats: Stats) {
        self.t_final = t;
        self.final_state = state;
        self.termination = termination;
        self.stats = stats;
    }

    /// Start time `t0`.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// The state at `t0`.
    pub fn initial_state(&self) -> [f64; N] {
        self.initial_state
    }

    /// End time: exactly `t_end`, or the event time.
    pub fn t_final(&self) -> f64 {
        self.t_final
    }

    /// The state at [`t_final`](Self::t_final): the last step's end point,
    /// or the dense output at the event time.
    pub fn final_state(&self) -> [f64; N] {
        self.final_state
    }

    /// Why the integration stopped.
    pub fn termination(&self) -> Termination {
        self.termination
    }

    /// Work counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Times of the accepted steps' starts followed by the last step's end
    /// (the event time when an event stopped the integration).
    pub fn step_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.steps.iter().map(|s| s.t0).chain(std::iter::once(self.t_final))
    }

    fn step_at(&self, t: f64) -> Result<&DenseStep<N>, OutOfSpan> {
        // `!(a <= t && t <= b)` also rejects NaN.
        if !(self.t_start <= t && t <= self.t_final) {
            return Err(OutOfSpan { t, start: self.t_start, end: self.t_final });
        }
        let index = self.steps.partition_point(|s| s.t0 <= t).saturating_sub(1);
        // Non-empty: a finished solution has at least one accepted step.
        self.steps.get(index).ok_or(OutOfSpan { t, start: self.t_start, end: self.t_final })
    }

    /// State at any `t` in `[t_start, t_final]`, from the 4th-order
    /// continuous extension of the step containing `t` (exactly the step
    /// values at the step ends, up to rounding).
    pub fn state_at(&self, t: f64) -> Result<[f64; N], OutOfSpan> {
        if t == self.t_final {
            return Ok(self.final_state);
        }
        self.step_at(t).map(|s| s.state(t))
    }

    /// Time derivative of the state at any `t` in the span: the derivative
    /// of the interpolant, which equals the right-hand side at every step
    /// end and is continuous across steps.
    pub fn derivative_at(&self, t: f64) -> Result<[f64; N], OutOfSpan> {
        self.step_at(t).map(|s| s.derivative(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solution with no steps (never returned by the integrator) still
    /// answers with a typed error, and out-of-span or NaN times are errors.
    #[test]
    fn out_of_span_requests_are_errors() {
        let s = Solution::<1>::new(0.0, [1.0]);
        assert_eq!(s.state_at(0.0), Ok([1.0]));
        assert!(s.derivative_at(0.0).is_err());
        let e = s.state_at(0.5).unwrap_err();
        assert_eq!(e, OutOfSpan { t: 0.5, start: 0.0, end: 0.0 });
        assert!(s.state_at(f64::NAN).is_err());
    }
}
