//! Why a walk cannot be solved.

use crate::shooting::Infeasible;

/// Why the walk's boundary-value problem has no solution from its seed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum WalkSolveError {
    /// The standing posture at the start, or the seed, cannot be evaluated (in the cause, a
    /// "step" is a phase of the walk, from 0: the initial double support).
    #[error("the walk's seed cannot be evaluated on the complete model")]
    InfeasibleSeed(#[source] Box<Infeasible>),
    /// Neither from the LIP's walk nor by continuation in the step lengths.
    #[error(
        "the walk did not converge from the LIP's walk ({}); by continuation in the step lengths it reached {reached:.3} of them",
        chain(direct.as_ref())
    )]
    Continuation {
        /// The largest step-length scale solved (0: none).
        reached: f64,
        /// Why the direct solve failed.
        direct: Box<WalkSolveError>,
        /// Why the last stage failed.
        #[source]
        last: Box<WalkSolveError>,
    },
    /// Newton's method did not reach the tolerance.
    #[error(
        "the walk did not converge: residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e}); residuals {history:?}{}",
        .last_failure.as_ref().map(|e| format!("; last rejected trial: {e}")).unwrap_or_default()
    )]
    NoConvergence {
        /// Final residual (max norm).
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// Tolerance asked.
        tolerance: f64,
        /// Residual after each iteration.
        history: Vec<f64>,
        /// Why the last rejected trial could not be evaluated, if so.
        last_failure: Option<Box<Infeasible>>,
    },
    /// The time budget ran out.
    #[error("the walk's solve ran out of its {budget} s budget; best residual {best_residual:.3e}")]
    OutOfTime {
        /// The budget \[s\].
        budget: f64,
        /// The smallest residual reached.
        best_residual: f64,
    },
}

/// An error and its causes, joined.
fn chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(e) = cause {
        text.push_str(": ");
        text.push_str(&e.to_string());
        cause = e.source();
    }
    text
}
