//! From a gait problem to a periodic orbit: the steps of the cycle, the LIP seed, the
//! mirror search and its two-step refinement on the real models.

use crate::plan::{StanceStep, desired_zmp_path};
use crate::problem::{GaitProblem, ImpactModel, SearchMethod, SymmetryMethod};
use crate::result::Stance;
use crate::shooting::{Budget, CycleClosure, PeriodicShooting, SearchError, Solved};
use crate::symmetry::mirror_state;
use egait_essential::lip::{LipError, LipParameters, lip_periodic_step, lip_rhs};
use egait_essential::ode::{OdeError, Options, Solution, integrate};
use egait_essential::trajectory::TrajectoryError;
use egait_essential::{Abscissa, ZmpPath};
use std::convert::Infallible;

/// The cycle's step definitions: `(first stance, steps[0])`, then `(other stance, steps[1]
/// or the mirror image of steps[0])`.
#[must_use]
pub fn step_defs(problem: &GaitProblem) -> [StanceStep; 2] {
    let robot = problem.robot();
    let model = robot.left.task.model();
    let (steps, first, phase) = (problem.steps(), problem.first_stance(), problem.phase());
    let second = steps.get(1).unwrap_or(&steps[0]);
    [
        StanceStep::resolve(&steps[0], first, phase, &robot.mirror, model),
        StanceStep::resolve(second, first.other(), phase, &robot.mirror, model),
    ]
}

/// The 3D LIP periodic step of `def` (ZMP at the stance origin), in its stance's Sigma0:
/// `(start, end)`.
pub fn lip_periodic(
    def: &StanceStep,
    gravity: f64,
) -> Result<([f64; 4], [f64; 4]), egait_essential::lip::LipError> {
    let lip = LipParameters::new(def.com_height, gravity)?;
    let p = lip_periodic_step(&lip, def.landing[0], def.landing[1].abs(), def.duration)?;
    Ok(match def.stance {
        Stance::Right => (p.start, p.end),
        Stance::Left => (mirror_state(p.start), mirror_state(p.end)),
    })
}

/// The 3D LIP's periodic step for `def`'s ZMP path (fixed or moving), through the same
/// exchange as a straight step (`x+ = x- - S`, `xdot+ = xdot-`, `y+ = D - y-`,
/// `ydot+ = -ydot-`, D signed by the stance): the LIP is linear, so its periodic state
/// solves two 2 x 2 systems built from the homogeneous solution and one particular solution
/// (integrated with the ZMP path). Returns the periodic step's dense solution from t = 0.
pub fn lip_orbit(def: &StanceStep, gravity: f64, ode: &Options) -> Result<Solution<4>, SeedError> {
    let lip = LipParameters::new(def.com_height, gravity)?;
    // The seed uses time even for virtual constraints.
    let zmp: ZmpPath = desired_zmp_path(&def.zmp, 0.0, def.duration, Abscissa::External(0))?;
    let rhs = |t: f64, s: &[f64; 4]| Ok::<_, Infallible>(lip_rhs(s, zmp.at(&[s[0], s[1], t]), &lip));
    let t1 = def.duration;
    let particular = integrate(rhs, 0.0, [0.0; 4], t1, ode)?.final_state();
    let w = lip.omega();
    let (c, sh) = ((w * t1).cosh(), (w * t1).sinh());
    let solve2 = |a: [[f64; 2]; 2], b: [f64; 2]| {
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        [(b[0] * a[1][1] - a[0][1] * b[1]) / det, (a[0][0] * b[1] - a[1][0] * b[0]) / det]
    };
    let [x0, v0] =
        solve2([[c - 1.0, sh / w], [w * sh, c - 1.0]], [def.landing[0] - particular[0], -particular[2]]);
    let [y0, u0] =
        solve2([[1.0 + c, sh / w], [w * sh, 1.0 + c]], [def.landing[1] - particular[1], -particular[3]]);
    Ok(integrate(rhs, 0.0, [x0, y0, v0, u0], t1, ode)?)
}

/// Why the LIP seed could not be computed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SeedError {
    /// Bad LIP parameters.
    #[error(transparent)]
    Lip(#[from] LipError),
    /// The LIP integration failed.
    #[error(transparent)]
    Ode(#[from] OdeError<Infallible>),
    /// The desired ZMP path could not be built.
    #[error(transparent)]
    Zmp(#[from] TrajectoryError),
}

/// What the search found, and how.
#[derive(Debug, Clone)]
pub struct Orbit {
    /// The converged cycle: one step (mirror) or two.
    pub solved: Solved,
    /// The step definitions of the cycle.
    pub defs: Vec<StanceStep>,
    /// How periodicity was imposed.
    pub method: SearchMethod,
    /// Iterations over both searches.
    pub iterations: usize,
    /// Residual history over both searches.
    pub history: Vec<f64>,
    /// Right-hand-side evaluations of the essential model over the same searches as
    /// `iterations`.
    pub rhs_evaluations: usize,
    /// The lambdas of the converged continuation stages, in order (empty when the direct
    /// search from the LIP seed converged); the last is 1.
    pub continuation: Vec<f64>,
}

impl Orbit {
    /// The orbit of one search, its iterations and history taken from it.
    fn new(solved: Solved, defs: Vec<StanceStep>, method: SearchMethod) -> Orbit {
        let (iterations, history) = (solved.iterations, solved.residual_history.clone());
        let rhs_evaluations = solved.rhs_evaluations;
        Orbit { solved, defs, method, iterations, history, rhs_evaluations, continuation: Vec::new() }
    }
}

/// The unknowns of a two-step cycle whose second step is the mirror image of the first
/// (mirror-cycle unknowns `z`, followed by their mirror images).
#[must_use]
pub fn with_mirrored_step(z: &[f64]) -> Vec<f64> {
    let mut out = z.to_vec();
    out.extend(z.chunks(4).flat_map(|b| mirror_state([b[0], b[1], b[2], b[3]])));
    out
}

/// Finds the periodic orbit of the problem: directly from the LIP seed and, when that
/// fails, by continuation from the same gait without its refinements; the whole within
/// the problem's `solver.time_budget` seconds.
pub fn find_orbit(problem: &GaitProblem) -> Result<Orbit, SearchError> {
    find_orbit_within(problem, Budget::new(problem.solver().time_budget))
}

/// [`find_orbit`] within `budget`.
pub fn find_orbit_within(problem: &GaitProblem, budget: Budget) -> Result<Orbit, SearchError> {
    let direct = match find_orbit_from(problem, None, budget) {
        Ok(orbit) => return Ok(orbit),
        // Out of time already: the continuation has not started.
        Err(e @ SearchError::OutOfTime { .. }) => return Err(e),
        Err(e) => e,
    };
    continuation(problem, budget, &direct).map_err(|failure| match failure {
        Stop::OutOfTime { reached, best_residual, last } => SearchError::OutOfTime {
            budget: budget.seconds(),
            best_residual,
            reached: Some(reached),
            cause: Some(Box::new(last.unwrap_or(direct))),
        },
        Stop::Failed { reached, failed_at, last } => {
            SearchError::Continuation { direct: Box::new(direct), reached, failed_at, last: Box::new(last) }
        }
    })
}

/// The lambdas of the continuation: from 0, each converged stage lengthens the increment
/// (x1.5, at most 0.5), each failed one halves the step that failed and retries from the
/// last converged lambda; never beyond 1, and the gait is accepted only at exactly 1.
///
/// ```
/// use egait_gait::search::LambdaSchedule;
/// let mut s = LambdaSchedule::new();
/// assert_eq!(s.current(), 0.0);
/// assert_eq!(s.converged(), Some(0.375)); // from 0
/// assert_eq!(s.converged(), Some(0.875)); // from 0.375
/// assert_eq!(s.current(), 0.875);
/// assert_eq!(s.converged(), Some(1.0)); // 0.875 + 0.5, capped at 1
/// assert_eq!(s.failed(), Some(0.9375)); // half of the step to 1 that failed
/// assert_eq!(s.converged(), Some(1.0));
/// assert_eq!(s.converged(), None); // 1 converged: done
/// ```
#[derive(Clone, Debug)]
pub struct LambdaSchedule {
    done: f64,
    increment: f64,
    current: f64,
    converged_once: bool,
}

impl Default for LambdaSchedule {
    fn default() -> Self {
        LambdaSchedule::new()
    }
}

impl LambdaSchedule {
    /// Smallest increment tried before giving up.
    pub const MIN_INCREMENT: f64 = 1.0 / 64.0;

    /// The schedule at lambda = 0.
    pub fn new() -> LambdaSchedule {
        LambdaSchedule { done: 0.0, increment: 0.25, current: 0.0, converged_once: false }
    }
    /// The lambda to solve at now.
    pub fn current(&self) -> f64 {
        self.current
    }
    /// The last converged lambda (0 before any).
    pub fn reached(&self) -> f64 {
        self.done
    }
    /// Whether any stage converged yet.
    pub fn started(&self) -> bool {
        self.converged_once
    }
    /// The current stage converged: the next lambda, or `None` when it was 1.
    pub fn converged(&mut self) -> Option<f64> {
        self.converged_once = true;
        self.done = self.current;
        if self.current >= 1.0 {
            return None;
        }
        self.increment = (self.increment * 1.5).min(0.5);
        self.current = (self.done + self.increment).min(1.0);
        Some(self.current)
    }
    /// The current stage failed: the next lambda to try (a shorter step from the last
    /// converged one), or `None` when the increment is exhausted.
    pub fn failed(&mut self) -> Option<f64> {
        // Half the step that failed (which the cap at 1 may have shortened), so the next
        // lambda lies strictly between the last converged one and the one that failed.
        self.increment = 0.5 * (self.current - self.done);
        if self.increment < Self::MIN_INCREMENT {
            return None;
        }
        self.current = (self.done + self.increment).min(1.0);
        Some(self.current)
    }
}

/// Why the continuation stopped without an orbit at lambda = 1.
enum Stop {
    /// A stage failed and the increment is exhausted (or the problem at lambda 0 failed).
    Failed { reached: f64, failed_at: f64, last: SearchError },
    /// The budget ran out.
    OutOfTime { reached: f64, best_residual: f64, last: Option<SearchError> },
}

/// Continuation in `lambda` from 0 to 1 (the problem with its refinements scaled by
/// lambda, [`LambdaSchedule`]), each solution seeding the next, within `budget`.
fn continuation(problem: &GaitProblem, budget: Budget, direct: &SearchError) -> Result<Orbit, Stop> {
    let mut seed = None;
    let mut schedule = LambdaSchedule::new();
    let (mut iterations, mut history, mut lambdas) = (0, Vec::new(), Vec::new());
    let mut rhs_evaluations = 0;
    let mut last_failure: Option<SearchError> = None;
    loop {
        let lambda = schedule.current();
        if budget.is_spent() {
            // Between stages: the best residual of the last failure beyond the converged
            // lambda, if there was one.
            let best = if schedule.started() {
                last_failure.as_ref().map_or(f64::NAN, SearchError::best_residual)
            } else {
                direct.best_residual()
            };
            return Err(Stop::OutOfTime {
                reached: schedule.reached(),
                best_residual: best,
                last: last_failure,
            });
        }
        match find_orbit_from(&problem.with_refinements_scaled(lambda), seed.clone(), budget) {
            Ok(orbit) => {
                iterations += orbit.iterations;
                rhs_evaluations += orbit.rhs_evaluations;
                history.extend(&orbit.history);
                lambdas.push(lambda);
                if schedule.converged().is_none() {
                    return Ok(Orbit {
                        iterations,
                        history,
                        rhs_evaluations,
                        continuation: lambdas,
                        ..orbit
                    });
                }
                seed = Some(orbit.solved.unknowns);
            }
            Err(SearchError::OutOfTime { best_residual, cause, .. }) => {
                let last = cause.map(|c| *c).or(last_failure);
                return Err(Stop::OutOfTime { reached: schedule.reached(), best_residual, last });
            }
            Err(e) => {
                if !schedule.started() || schedule.failed().is_none() {
                    return Err(Stop::Failed { reached: schedule.reached(), failed_at: lambda, last: e });
                }
                last_failure = Some(e);
            }
        }
    }
}

/// One search at the problem's parameters, from `seed` (unknowns of the final cycle) or
/// the LIP.
pub fn find_orbit_from(
    problem: &GaitProblem,
    seed: Option<Vec<f64>>,
    budget: Budget,
) -> Result<Orbit, SearchError> {
    let robot = problem.robot();
    let [first, second] = step_defs(problem);
    let solver = problem.solver();
    let ode = Options::with_tolerances(solver.rtol, solver.atol);
    let g = problem.gravity();
    let impact = problem.impact() == ImpactModel::Rigid;
    let seed_of = |def: &StanceStep| lip_orbit(def, g, &ode).map_err(SearchError::Seed);
    let seeds = [seed_of(&first)?, seed_of(&second)?];
    let lip_state = |k: usize, t: f64| seeds[k].state_at(t).unwrap_or_else(|_| seeds[k].final_state());
    let (tol, max_it, k) = (solver.tolerance, solver.max_iterations, solver.segments);
    let two_steps = problem.steps().len() == 2;
    let method = if two_steps { SymmetryMethod::TwoStep } else { solver.symmetry };
    let two_step = |seed: Option<Vec<f64>>| -> Result<Solved, SearchError> {
        let mut cycle = PeriodicShooting::new(
            robot,
            vec![first.clone(), second.clone()],
            CycleClosure::Sequence,
            impact,
            k,
            ode,
        )
        .with_budget(budget);
        let seed = seed.unwrap_or_else(|| cycle.lip_seed(lip_state));
        cycle.solve(seed, tol, max_it)
    };
    let two_step_len = 2 * 4 * k;
    match (method, seed) {
        (SymmetryMethod::TwoStep, seed) => {
            Ok(Orbit::new(two_step(seed)?, vec![first, second], SearchMethod::TwoStep))
        }
        (SymmetryMethod::MirrorThenTwoStep, Some(seed)) if seed.len() == two_step_len => {
            Ok(Orbit::new(two_step(Some(seed))?, vec![first, second], SearchMethod::MirrorThenTwoStep))
        }
        (SymmetryMethod::Mirror | SymmetryMethod::MirrorThenTwoStep, seed) => {
            let mut cycle = PeriodicShooting::new(
                robot,
                vec![first.clone()],
                CycleClosure::Mirror(second.clone()),
                impact,
                k,
                ode,
            )
            .with_budget(budget);
            let seed = seed.unwrap_or_else(|| cycle.lip_seed(|_, t| lip_state(0, t)));
            let mirror = cycle.solve(seed, tol, max_it)?;
            if method == SymmetryMethod::Mirror {
                return Ok(Orbit::new(mirror, vec![first], SearchMethod::Mirror));
            }
            let solved = two_step(Some(with_mirrored_step(&mirror.unknowns)))?;
            let mut orbit = Orbit::new(solved, vec![first, second], SearchMethod::MirrorThenTwoStep);
            orbit.iterations += mirror.iterations;
            orbit.rhs_evaluations += mirror.rhs_evaluations;
            orbit.history.splice(0..0, mirror.residual_history.iter().copied());
            Ok(orbit)
        }
    }
}
