//! Why the periodic search fails: a trial point that cannot be evaluated ([`Infeasible`]) and
//! the search's own failure ([`SearchError`]).

use crate::exchange::ExchangeError;
use egait_essential::EssentialError;
use egait_essential::ode::OdeError;
use egait_essential::trajectory::TrajectoryError;

/// Why a trial point of the search cannot be evaluated (the solver backs off from it).
#[derive(Debug, Clone, thiserror::Error)]
pub enum Infeasible {
    /// The configuration at the end of the previous step is out of reach.
    #[error("step {step}: the configuration before the exchange is unreachable: {source}")]
    EndConfiguration {
        /// Cycle step.
        step: usize,
        /// The IK failure.
        source: Box<egait_kinematics::IkError>,
    },
    /// `J_xi` singular at the end configuration.
    #[error("step {step}: J_xi is singular before the exchange: {source}")]
    EndVelocity {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: egait_kinematics::KinematicsError,
    },
    /// The exchange failed.
    #[error("step {step}: exchange: {source}")]
    Exchange {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: ExchangeError,
    },
    /// The step's trajectories cannot be built (e.g. an empty abscissa interval).
    #[error("step {step}: trajectories: {source}")]
    Trajectory {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: TrajectoryError,
    },
    /// The essential model set-up failed.
    #[error("step {step}: {source}")]
    Model {
        /// Cycle step.
        step: usize,
        /// The failure.
        source: Box<EssentialError>,
    },
    /// Integrating a segment failed (typically the IK at some state: which variable, when).
    #[error("step {step}, segment {segment}: {source}")]
    Integration {
        /// Cycle step.
        step: usize,
        /// Segment.
        segment: usize,
        /// The failure.
        source: Box<OdeError<EssentialError>>,
    },
    /// The virtual-constraint step never reached its end abscissa.
    #[error("step {step}: the CoM never reached x = {x_end} (it stopped at {x_reached})")]
    EndNotReached {
        /// Cycle step.
        step: usize,
        /// Target x.
        x_end: f64,
        /// Where it stopped.
        x_reached: f64,
    },
}

/// Why the periodic search failed. Each variant says its own part and chains its cause
/// ([`std::error::Error::source`]), down to the IK's reason (coordinate, residual,
/// near-singular joints).
#[derive(Debug, Clone, thiserror::Error)]
pub enum SearchError {
    /// The LIP seed could not be computed.
    #[error("the LIP seed of the search failed: {0}")]
    Seed(#[source] crate::search::SeedError),
    /// Neither the direct search nor the continuation from the simpler gait found an orbit;
    /// the cause chained is the failure of the stage beyond `reached`.
    #[error(
        "no periodic orbit from the LIP seed ({}); continuation from the same gait with the ZMP at the stance origin, no CoM bump, no landing velocity and no turn reached {:.1}% of the spec's values (lambda {:.4}), then the stage at lambda {:.4} failed",
        .direct.brief(), 100.0 * .reached, .reached, .failed_at
    )]
    Continuation {
        /// Why the direct search failed.
        direct: Box<SearchError>,
        /// The fraction of the refinements reached (the last converged stage).
        reached: f64,
        /// The lambda of the stage that failed last.
        failed_at: f64,
        /// Why that stage failed.
        #[source]
        last: Box<SearchError>,
    },
    /// The search ran out of its time budget (`solver.time_budget`); the cause chained is
    /// the last failure seen before (e.g. why the direct search failed), if any.
    #[error(
        "no periodic orbit within the {budget} s budget (solver.time_budget); {}, {}; raise solver.time_budget to search longer",
        if .best_residual.is_finite() { format!("best residual {:.3e}", .best_residual) } else { "no residual evaluated yet".to_owned() },
        match .reached { Some(l) => format!("reached lambda {l:.4} of the continuation"), None => "in the search from the LIP seed, before any continuation".to_owned() }
    )]
    OutOfTime {
        /// The budget \[s\].
        budget: f64,
        /// The smallest periodicity residual of the search that was running (max norm; NaN
        /// when the budget ran out between continuation stages, before the next one began).
        best_residual: f64,
        /// How far the continuation got (`None`: it had not started).
        reached: Option<f64>,
        /// The failure before the budget ran out.
        #[source]
        cause: Option<Box<SearchError>>,
    },
    /// The seed itself cannot be evaluated.
    #[error("the initial guess (LIP periodic state) cannot be evaluated: {0}")]
    InfeasibleSeed(#[source] Box<Infeasible>),
    /// Newton's method did not reach the tolerance.
    #[error(
        "no periodic orbit: residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e}); residual history: {}{}",
        .history.iter().map(|r| format!("{r:.3e}")).collect::<Vec<_>>().join(", "),
        .last_failure.as_ref().map(|f| format!("; last rejected trial: {f}")).unwrap_or_default()
    )]
    NoConvergence {
        /// Final residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// Tolerance asked.
        tolerance: f64,
        /// Residual after each iteration.
        history: Vec<f64>,
        /// Why the last rejected trial was infeasible, if it was.
        #[source]
        last_failure: Option<Box<Infeasible>>,
    },
}

impl SearchError {
    /// A one-line summary without the causes (for messages that chain the cause elsewhere).
    pub fn brief(&self) -> String {
        match self {
            SearchError::Seed(_) => "the LIP seed failed".into(),
            SearchError::Continuation { reached, .. } => {
                format!("continuation reached lambda {reached:.4}")
            }
            SearchError::OutOfTime { budget, .. } => format!("out of the {budget} s budget"),
            SearchError::InfeasibleSeed(_) => "the LIP seed cannot be evaluated".into(),
            SearchError::NoConvergence { residual, iterations, .. } => {
                format!("residual {residual:.3e} after {iterations} iterations")
            }
        }
    }

    /// The smallest residual this failure reached (NaN when none was evaluated).
    pub fn best_residual(&self) -> f64 {
        match self {
            SearchError::NoConvergence { history, .. } => history.iter().copied().fold(f64::NAN, f64::min),
            SearchError::OutOfTime { best_residual, .. } => *best_residual,
            SearchError::Continuation { last, .. } => last.best_residual(),
            _ => f64::NAN,
        }
    }
}
