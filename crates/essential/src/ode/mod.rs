//! Adaptive Dormand-Prince 5(4) integration of small fixed-size systems
//! `y' = f(t, y)`, `y: [f64; N]`, with dense output and event location.
//!
//! Written for the essential model and the 3D LIP (4 states), whose
//! right-hand side may fail (an inverse-kinematics failure inside it, say):
//! the RHS returns `Result` and its error comes back as [`OdeError::Rhs`]
//! with the time and state where it happened.
//!
//! * [`integrate`] runs to exactly `t_end`; [`integrate_until_event`] stops
//!   earlier at the first zero crossing of an [`Event`] function.
//! * The returned [`Solution`] keeps the 4th-order continuous extension of
//!   every accepted step, so the state and its derivative can be evaluated
//!   anywhere in the span afterwards.
//! * Step-size control: weighted RMS error norm, PI controller with safety
//!   and growth limits (Hairer's DOPRI5 defaults), automatic initial step,
//!   FSAL (6 RHS evaluations per step). See [`Options`].

mod control;
mod dopri5;
mod driver;
mod event;
mod options;
mod solution;

pub use driver::{integrate, integrate_until_event};
pub use event::{Direction, Event};
pub use options::Options;
pub use solution::{OutOfSpan, Solution, Stats, Termination};

/// Why an integration failed. `E` is the right-hand side's own error type
/// (use [`std::convert::Infallible`] for a RHS that cannot fail).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OdeError<E> {
    /// The right-hand side failed at `(t, state)` (a stage of a trial step,
    /// not necessarily an accepted point).
    #[error("right-hand side failed at t = {t}")]
    Rhs {
        /// Time of the failing evaluation.
        t: f64,
        /// State of the failing evaluation.
        state: Vec<f64>,
        /// The right-hand side's error.
        #[source]
        source: E,
    },
    /// The step size needed to meet the tolerances fell below
    /// `Options::min_step` or below what `t` can resolve.
    #[error("step size underflow at t = {t} (h = {h:e})")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The rejected step size.
        h: f64,
    },
    /// `Options::max_steps` attempted steps did not reach the end.
    #[error("{max_steps} steps did not reach the end; stopped at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The limit.
        max_steps: usize,
    },
    /// The state, or the right-hand side at it, is not finite: at the start,
    /// or for every trial step down to the smallest step size.
    #[error("non-finite state or derivative at t = {t}")]
    NonFiniteState {
        /// Time of the last finite state (or `t0`).
        t: f64,
        /// That state (or the non-finite initial state).
        state: Vec<f64>,
    },
    /// The event function returned NaN or an infinity.
    #[error("event function is not finite at t = {t} ({value})")]
    NonFiniteEvent {
        /// Time of the evaluation.
        t: f64,
        /// The value returned.
        value: f64,
    },
    /// An option is outside its valid range.
    #[error("invalid option `{name}` = {value}")]
    InvalidOptions {
        /// Field name in [`Options`].
        name: &'static str,
        /// Its value (`max_steps` converted to `f64`).
        value: f64,
    },
    /// The span must be finite with `t_end > t0`.
    #[error("invalid span: t_end = {t_end} must be finite and after t0 = {t0}")]
    InvalidSpan {
        /// Start time given.
        t0: f64,
        /// End time given.
        t_end: f64,
    },
}
