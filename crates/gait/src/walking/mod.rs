//! Walks from standing to standing (DESIGN, "Walks"): the boundary-value problem (rest, the
//! footsteps, rest) on the complete model by multiple shooting.
//!
//! Each phase (double support, single support) is integrated with the essential model on
//! its own rooting: a double support holds every controlled variable but the CoM where it
//! stands (the other sole stays flat and still), so the essential model holds as it is on
//! the total ground wrench. The desired ZMP of each single support is the step's path
//! shifted by corrections that move from a start shift to an end shift; a double support's
//! goes straight from where the previous single support's ended to where the next one's
//! starts (from and to the rest points at the ends). The corrections are the free
//! coefficients the solver shapes so that the walk ends at rest: four per single support,
//! against four rest conditions in all, so the solver takes the least-norm solution (the
//! walk closest to the plan's ZMP).
//!
//! Unknowns and residuals: see [`shooting::WalkLayout`]; the seed is the LIP's walk
//! ([`seed`]); the steps are least-norm Gauss-Newton steps ([`min_norm`]).

mod error;
mod min_norm;
pub(crate) mod phases;
mod seed;
mod shooting;
mod support;

pub use error::WalkSolveError;
pub use shooting::EvaluatedPhase;

use crate::problem::{ImpactModel, WalkProblem};
use crate::shooting::Budget;
use egait_essential::ode::Options;
use min_norm::{LeastNormStep, max_norm};
use phases::{WalkPhaseDef, resolve_phases, rest_points};
use shooting::{JacobianStop, WalkShooting};

/// Trials per iteration: the step is halved until the residual drops.
const TRIALS_PER_ITERATION: usize = 10;
/// Rounds of holding the double supports' ZMP inside the support hull ([`support`]).
const MAX_HOLD_ROUNDS: usize = 4;
/// The chord method keeps its Jacobian while each step divides the residual by at least
/// this much.
const CHORD_CONTRACTION: f64 = 0.1;

/// A solved walk.
#[derive(Clone, Debug)]
pub struct SolvedWalk {
    /// Every phase evaluated at the solution, in order.
    pub phases: Vec<EvaluatedPhase>,
    /// The unknowns at the solution.
    pub unknowns: Vec<f64>,
    /// Final residual (max norm).
    pub residual: f64,
    /// Max norm of the rest conditions at the end.
    pub rest_residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Jacobians computed (the chord method reuses one while it contracts fast).
    pub jacobians: usize,
    /// Points of the double supports' ZMP paths held on the support hull's edge (0 when
    /// every path stayed inside by itself).
    pub held_points: usize,
    /// Residual after each iteration (the first is the seed's).
    pub residual_history: Vec<f64>,
    pub(crate) defs: Vec<WalkPhaseDef>,
    /// The rest points, world, start and end.
    pub rest: [[f64; 2]; 2],
}

impl SolvedWalk {
    /// The largest correction of a double support's ZMP transfer path (distance of its
    /// mid-phase point from the straight line's) \[m\].
    pub fn zmp_max_shift(&self, first_correction: usize) -> f64 {
        self.unknowns[first_correction..].chunks(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max)
    }
}

/// Solves the walk of `problem` (within its solver's time budget).
pub fn solve_walk(problem: &WalkProblem) -> Result<(SolvedWalk, usize), WalkSolveError> {
    let solver = problem.solver();
    let budget = Budget::new(solver.time_budget);
    let ode = Options::with_tolerances(solver.rtol, solver.atol);
    let defs = resolve_phases(problem);
    let rest = rest_points(problem.footsteps());
    let impact = problem.impact() == ImpactModel::Rigid;
    let mut shooting = WalkShooting::new(problem.robot(), defs.clone(), rest, impact, ode)
        .map_err(|e| WalkSolveError::InfeasibleSeed(Box::new(e)))?;
    let first_correction = shooting.layout.n_states();
    let objective = shooting.objective();
    let mut unknowns =
        seed::lip_seed(&shooting.phases, &shooting.layout, rest, problem.gravity(), &objective);
    let mut m = shooting.n_rows();
    let mut residual = vec![0.0; m];
    let mut evaluated = shooting
        .residual(&unknowns, &mut residual)
        .map_err(|e| WalkSolveError::InfeasibleSeed(Box::new(e)))?;
    shooting.accept(&evaluated);
    let mut history = vec![max_norm(&residual)];
    let mut last_failure = None;
    let out_of_time = |history: &[f64]| WalkSolveError::OutOfTime {
        budget: budget.seconds(),
        best_residual: history.iter().copied().fold(f64::INFINITY, f64::min),
    };
    let mut trial_residual = vec![0.0; m];
    // The chord method: the factorized KKT matrix is kept while its steps contract the
    // residual fast, and rebuilt at the current point when they do not.
    let mut factor: Option<LeastNormStep> = None;
    let mut jacobians = 0;
    let mut fresh = false;
    let mut rounds = 0;
    loop {
        for _ in 0..solver.max_iterations {
            if max_norm(&residual) <= solver.tolerance {
                break;
            }
            if budget.is_spent() {
                return Err(out_of_time(&history));
            }
            if factor.is_none() {
                let entries = match shooting.jacobian(&unknowns, &residual, &evaluated, &budget) {
                    Ok(e) => e,
                    Err(JacobianStop::OutOfTime) => return Err(out_of_time(&history)),
                    Err(JacobianStop::Infeasible(e)) => {
                        last_failure = Some(Box::new(e));
                        break;
                    }
                };
                jacobians += 1;
                factor = LeastNormStep::new(&entries, m, &objective);
                fresh = true;
            }
            let Some(step) = factor.as_ref().and_then(|f| f.step(&residual, &unknowns)) else { break };
            let before = max_norm(&residual);
            let mut lambda = 1.0;
            let mut accepted = false;
            for _ in 0..TRIALS_PER_ITERATION {
                if budget.is_spent() {
                    return Err(out_of_time(&history));
                }
                let trial: Vec<f64> = unknowns.iter().zip(&step).map(|(u, d)| u + lambda * d).collect();
                trial_residual.fill(0.0);
                match shooting.residual(&trial, &mut trial_residual) {
                    Ok(e) if max_norm(&trial_residual) < before => {
                        unknowns = trial;
                        std::mem::swap(&mut residual, &mut trial_residual);
                        evaluated = e;
                        shooting.accept(&evaluated);
                        accepted = true;
                        break;
                    }
                    Ok(_) => {}
                    Err(e) => last_failure = Some(Box::new(e)),
                }
                // A stale Jacobian gets one full step only: rebuilt before any halving.
                if !fresh {
                    break;
                }
                lambda *= 0.5;
            }
            history.push(max_norm(&residual));
            let contracted = accepted && lambda == 1.0 && max_norm(&residual) <= CHORD_CONTRACTION * before;
            if !contracted {
                if !accepted && fresh {
                    break;
                }
                factor = None;
            }
            fresh = false;
        }
        // Converged: hold every double support's ZMP that left the support hull on its edge, and
        // solve again from here.
        if max_norm(&residual) > solver.tolerance || rounds == MAX_HOLD_ROUNDS {
            break;
        }
        let zmp = shooting.zmp_paths(&unknowns);
        let contact = problem.contact();
        let held = support::violated_points(
            &shooting.phases,
            &zmp,
            &unknowns,
            first_correction,
            &contact.sole_polygon,
            contact.zmp_margin,
        );
        if held.is_empty() {
            break;
        }
        rounds += 1;
        shooting.hold(held);
        m = shooting.n_rows();
        residual = vec![0.0; m];
        trial_residual = vec![0.0; m];
        evaluated = shooting
            .residual(&unknowns, &mut residual)
            .map_err(|e| WalkSolveError::InfeasibleSeed(Box::new(e)))?;
        history.push(max_norm(&residual));
        factor = None;
    }
    let final_residual = max_norm(&residual);
    if final_residual > solver.tolerance {
        return Err(WalkSolveError::NoConvergence {
            residual: final_residual,
            iterations: history.len() - 1,
            tolerance: solver.tolerance,
            history,
            last_failure,
        });
    }
    let last = shooting.layout.rest_rows();
    let rest_residual = max_norm(&residual[last]);
    Ok((
        SolvedWalk {
            phases: evaluated,
            unknowns,
            residual: final_residual,
            rest_residual,
            iterations: history.len() - 1,
            jacobians,
            held_points: shooting.n_rows() - shooting.layout.n_rows(),
            residual_history: history,
            defs,
            rest,
        },
        first_correction,
    ))
}
