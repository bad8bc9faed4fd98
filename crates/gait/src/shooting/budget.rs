//! The wall-clock budget of a search.

use std::time::{Duration, Instant};

/// The wall-clock budget of a search (`solver.time_budget`), checked cheaply (one clock
/// read) between Newton iterations, trial points, Jacobian columns and continuation stages.
/// A residual evaluation (every step's shooting segments integrated) is not interrupted, so
/// a search ends at most one residual evaluation (or one Jacobian column) after its budget.
///
/// ```
/// use egait_gait::shooting::Budget;
/// assert!(!Budget::unlimited().is_spent());
/// assert!(Budget::new(0.0).is_spent());
/// assert_eq!(Budget::new(10.0).seconds(), 10.0);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    seconds: f64,
    deadline: Option<Instant>,
}

impl Budget {
    /// A budget of `seconds` from now (a budget too long for the clock is unlimited).
    pub fn new(seconds: f64) -> Budget {
        let deadline =
            Duration::try_from_secs_f64(seconds.max(0.0)).ok().and_then(|d| Instant::now().checked_add(d));
        Budget { seconds, deadline }
    }
    /// No limit.
    pub fn unlimited() -> Budget {
        Budget { seconds: f64::INFINITY, deadline: None }
    }
    /// The budget's length \[s\].
    pub fn seconds(&self) -> f64 {
        self.seconds
    }
    /// Whether the deadline has passed.
    pub fn is_spent(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}
