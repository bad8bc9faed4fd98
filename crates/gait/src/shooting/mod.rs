//! The periodic-orbit search (section 5): Newton's method on the step map, by multiple
//! shooting.
//!
//! The step map is strongly unstable (eigenvalues about +-6 for Case I) and the CoM range
//! the legs reach at the end of a step is narrow, so single shooting from the LIP state runs
//! the CoM ahead until a knee straightens. Each step is therefore cut into `K` segments whose
//! start states are unknowns too, seeded with the LIP periodic trajectory at their nodes.
//!
//! Unknowns, per step `k` of the cycle: its end state `e_k` (just before the exchange, its
//! own Sigma0) and the CoM states `n_{k,j}` at the interior nodes `t_j = j T / K`. Residuals:
//! continuity at each node and, at the end, `e_k` (time phase) or, for virtual constraints
//! (the step ends at x = x_e), `(y, xdot, ydot)` at the end and the duration against T.
//! The start of step `k` is the exchange of the previous step's end: a real step of the
//! other stance (two-step cycle) or the mirror image of this step (mirror cycle).
//!
//! The parts: the unknowns' layout (`layout`), the steps (`step`: as they start and as
//! evaluated), the cycle's residual and warm starts (`periodic`) and its structured
//! finite-difference Jacobian (`periodic::jacobian`), a damped Newton solver independent of
//! gaits (`newton`, dense; `sparse_newton`, its sparse path for block-banded Jacobians), the
//! time [`Budget`], and the errors.

mod budget;
mod error;
mod layout;
pub(crate) mod newton;
mod periodic;
// The sparse path waits for its user, the walk solver (issue 11); until then only its tests
// call it.
#[cfg(test)]
mod pendulum_chain;
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) mod sparse_newton;
mod step;

pub use budget::Budget;
pub use error::{Infeasible, SearchError};
pub use periodic::Solved;
pub(crate) use periodic::{CycleClosure, PeriodicShooting};
pub use step::EvaluatedStep;
