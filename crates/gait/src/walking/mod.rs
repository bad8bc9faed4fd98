//! Walks from standing to standing (DESIGN, "Walks"): the boundary-value problem (rest, the
//! footsteps, rest) on the complete model by multiple shooting.
//!
//! Each phase (double support, single support) is integrated with the essential model on
//! its own rooting: a double support holds every controlled variable but the CoM where it
//! stands (the other sole stays flat and still), so the essential model holds as it is on
//! the total ground wrench. Each single support keeps its step's desired ZMP exactly; a
//! double support's goes from where the phase before ended to where the next one starts
//! (the rest points at the ends) through a mid-phase point shifted by its correction
//! (`phases`). The corrections are the free coefficients the solver shapes so that the walk
//! ends at rest: two per double support, against four rest conditions in all, so each step
//! is a least-norm one (`min_norm`: the corrections, and the CoM at each landing away from
//! the midpoint between the feet, as small as the conditions allow). A double support's path
//! that leaves the support hull is held on its edge (`support`); a walk that does not
//! converge from the LIP's walk is solved by continuation in its step lengths.
//!
//! Unknowns and residuals: see `shooting::WalkLayout`; the seed is the LIP's walk
//! (`seed`).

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
/// Most stages of the continuation in step length.
const MAX_CONTINUATION_STAGES: usize = 8;
/// Rounds of holding the double supports' ZMP inside the support hull (`support`).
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
    /// Residual after each iteration (the first is the seed's; the last stage's for a
    /// continuation).
    pub residual_history: Vec<f64>,
    /// The step-length scales of the continuation's converged stages (empty when the walk
    /// converged from the LIP's directly); the last is 1.
    pub continuation: Vec<f64>,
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

/// Solves the walk of `problem` (within its solver's time budget); returns it and the index
/// of the first ZMP correction among its unknowns. From the LIP's walk
/// directly, or, when that seed cannot be evaluated on the complete model or Newton does not
/// converge from it, by continuation in the step lengths (`continuation`).
pub fn solve_walk(problem: &WalkProblem) -> Result<(SolvedWalk, usize), WalkSolveError> {
    solve_walk_from(problem, None)
}

/// [`solve_walk`] with Newton started from `seed`, the unknowns of an earlier solution
/// ([`SolvedWalk::unknowns`]) of a walk with the same phases (an optimization's previous
/// trial); when the seed does not fit the walk's unknowns or Newton fails from it, as
/// [`solve_walk`] (the LIP's walk, then the continuation).
pub fn solve_walk_from(
    problem: &WalkProblem,
    seed: Option<&[f64]>,
) -> Result<(SolvedWalk, usize), WalkSolveError> {
    let budget = Budget::new(problem.solver().time_budget);
    if let Some(seed) = seed {
        match solve_from(problem, Some(seed.to_vec()), &budget) {
            Ok(solved) => return Ok(solved),
            Err(e @ WalkSolveError::OutOfTime { .. }) => return Err(e),
            Err(_) => {}
        }
    }
    match solve_from(problem, None, &budget) {
        Ok(solved) => Ok(solved),
        Err(e @ WalkSolveError::OutOfTime { .. }) => Err(e),
        Err(direct) => continuation(problem, &budget).map_err(|(reached, stages)| match stages {
            e @ WalkSolveError::OutOfTime { .. } => e,
            last => WalkSolveError::Continuation { reached, direct: Box::new(direct), last: Box::new(last) },
        }),
    }
}

/// The walk by continuation: the same walk with every footstep's displacement scaled by
/// lambda (shorter steps along the same pattern, [`WalkProblem::with_footsteps_scaled`]),
/// solved for growing lambdas up to 1, each from the last solution (the unknowns keep their
/// meaning: the same phases, segments and corrections). A stage that fails halves the
/// increment.
fn continuation(
    problem: &WalkProblem,
    budget: &Budget,
) -> Result<(SolvedWalk, usize), (f64, WalkSolveError)> {
    let mut done: Option<(f64, Vec<f64>)> = None;
    let mut lambda = 0.5;
    let mut lambdas = Vec::new();
    let mut last_error = None;
    for _ in 0..MAX_CONTINUATION_STAGES {
        let stage = if lambda >= 1.0 { Some(problem.clone()) } else { problem.with_footsteps_scaled(lambda) };
        let result = match stage {
            Some(stage) => solve_from(&stage, done.as_ref().map(|d| d.1.clone()), budget),
            None => Err(WalkSolveError::NoConvergence {
                residual: f64::NAN,
                iterations: 0,
                tolerance: problem.solver().tolerance,
                history: Vec::new(),
                last_failure: None,
            }),
        };
        let from = done.as_ref().map_or(0.0, |d| d.0);
        match result {
            Ok((mut solved, first)) => {
                lambdas.push(lambda);
                if lambda >= 1.0 {
                    solved.continuation = lambdas;
                    return Ok((solved, first));
                }
                let step = lambda - from;
                done = Some((lambda, solved.unknowns));
                lambda = (lambda + 2.0 * step).min(1.0);
            }
            Err(e @ WalkSolveError::OutOfTime { .. }) => return Err((from, e)),
            Err(e) => {
                last_error = Some(e);
                // Halve the increment (or, before any stage converged, the first lambda).
                lambda = from + 0.5 * (lambda - from);
            }
        }
    }
    let reached = done.map_or(0.0, |d| d.0);
    Err((reached, last_error.expect("a stage failed")))
}

/// Newton from `seed` (the LIP's walk when `None`) on `problem`.
fn solve_from(
    problem: &WalkProblem,
    seed: Option<Vec<f64>>,
    budget: &Budget,
) -> Result<(SolvedWalk, usize), WalkSolveError> {
    let budget = *budget;
    let solver = problem.solver();
    let ode = Options::with_tolerances(solver.rtol, solver.atol);
    let defs = resolve_phases(problem);
    let rest = rest_points(problem.footsteps());
    let impact = problem.impact() == ImpactModel::Rigid;
    let mut shooting = WalkShooting::new(problem.robot(), defs.clone(), rest, impact, ode)
        .map_err(|e| WalkSolveError::InfeasibleSeed(Box::new(e)))?;
    let first_correction = shooting.layout.n_states();
    let objective = shooting.objective();
    let mut unknowns = match seed {
        Some(seed) if seed.len() == shooting.layout.n_unknowns() => seed,
        _ => seed::lip_seed(&shooting.phases, &shooting.layout, rest, problem.gravity(), &objective),
    };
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
            problem.sample_period(),
        );
        if shooting.hold(held) == 0 {
            break;
        }
        rounds += 1;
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
            continuation: Vec::new(),
            defs,
            rest,
        },
        first_correction,
    ))
}
