//! A damped Newton solver for square nonlinear systems `F(u) = 0`, independent of gaits.
//!
//! The problem supplies its residual through [`Residual`] and, when it knows its structure,
//! its own Jacobian (the default is plain forward differences, one residual per column); the
//! solver does the rest: the Newton step, its halving when a trial point cannot be evaluated
//! or does not lower the residual, the stall test, the time budget and the residual history.
//!
//! The Jacobian here is a dense matrix and the step a dense LU (the periodic search, whose
//! Jacobian is small); `super::sparse_newton` runs the same iterations ([`solve_with`]) on a
//! Jacobian with a fixed sparsity pattern and a sparse LU, for block-banded systems.

use super::budget::Budget;
use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, Solve};

/// Trial points per iteration: the full Newton step, then halved up to 7 times.
const TRIALS_PER_ITERATION: usize = 8;
/// Newton stops as stalled after this many iterations in a row each gaining too little ...
const STALL_ITERATIONS: usize = 3;
/// ... that is, each leaving more than this fraction of the previous residual (a gain < 10%).
const STALL_RATIO: f64 = 0.9;
/// The chord method ([`NewtonOptions::chord`]) keeps a Jacobian while each full step it gives
/// leaves at most this fraction of the residual before it (divides it by 10 or more).
const CHORD_CONTRACTION: f64 = 0.1;

/// The forward-difference step for an unknown of value `u`: relative to `|u|`, absolute
/// (1e-7) below 1, so that small unknowns are not perturbed in their rounding noise.
pub(crate) fn difference_step(u: f64) -> f64 {
    1e-7 * u.abs().max(1.0)
}

/// Why a Jacobian evaluation stopped before its end.
pub(crate) enum Interrupt<E> {
    /// A perturbed point cannot be evaluated.
    Infeasible(E),
    /// The budget ran out (checked between columns).
    OutOfTime,
}

impl<E> From<E> for Interrupt<E> {
    fn from(e: E) -> Self {
        Interrupt::Infeasible(e)
    }
}

/// A square system `F(u) = 0` for [`solve`].
pub(crate) trait Residual {
    /// What an evaluation produces besides the residual (e.g. the integrated segments), kept
    /// for the Jacobian at that point and returned with the solution.
    type Evaluation;
    /// Why a point cannot be evaluated (the solver backs off from it).
    type Error: std::error::Error + 'static;

    /// Number of unknowns (and of residuals).
    fn n_unknowns(&self) -> usize;

    /// Writes `F(unknowns)` into `out` (every entry; `out` comes zeroed).
    fn residual(&mut self, unknowns: &[f64], out: &mut [f64]) -> Result<Self::Evaluation, Self::Error>;

    /// Newton accepted `evaluation`'s point (the seed, then each accepted trial): a problem
    /// may keep what helps the next evaluations (e.g. warm starts).
    fn accept(&mut self, _evaluation: &Self::Evaluation) {}

    /// The Jacobian `dF/du` at `unknowns`, where `F` is `residual` and the evaluation was
    /// `evaluation`, into `jac` (zeroed, every entry to write), with `budget` checked between
    /// columns. The default is [`forward_difference_jacobian`]; a problem overrides it to use
    /// its structure (which residuals a column moves).
    fn jacobian(
        &mut self,
        unknowns: &[f64],
        residual: &[f64],
        _evaluation: &Self::Evaluation,
        budget: &Budget,
        jac: &mut Mat<f64>,
    ) -> Result<(), Interrupt<Self::Error>> {
        forward_difference_jacobian(self, unknowns, residual, budget, jac)
    }
}

/// The plain forward-difference Jacobian: one whole residual per column, the step
/// [`difference_step`].
pub(crate) fn forward_difference_jacobian<R: Residual + ?Sized>(
    problem: &mut R,
    unknowns: &[f64],
    residual: &[f64],
    budget: &Budget,
    jac: &mut Mat<f64>,
) -> Result<(), Interrupt<R::Error>> {
    let mut perturbed = unknowns.to_vec();
    let mut moved = vec![0.0; residual.len()];
    for col in 0..unknowns.len() {
        if budget.is_spent() {
            return Err(Interrupt::OutOfTime);
        }
        let h = difference_step(unknowns[col]);
        perturbed[col] = unknowns[col] + h;
        moved.fill(0.0);
        problem.residual(&perturbed, &mut moved)?;
        for (row, (a, b)) in moved.iter().zip(residual).enumerate() {
            jac[(row, col)] = (a - b) / h;
        }
        perturbed[col] = unknowns[col];
    }
    Ok(())
}

/// When to stop.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NewtonOptions {
    /// Converged when the residual's max norm is at most this.
    pub(crate) tolerance: f64,
    /// At most this many iterations (Jacobians, and the chord method's steps).
    pub(crate) max_iterations: usize,
    /// Checked between iterations, trial points and (by the Jacobian) its columns.
    pub(crate) budget: Budget,
    /// The chord method: keep the Jacobian while each of its full steps divides the residual
    /// by 10 or more ([`CHORD_CONTRACTION`]), corrected after each accepted step by
    /// Broyden's update ([`broyden_update`]), and build it again at the current point
    /// otherwise. Near the root a Jacobian then serves several steps, each one residual,
    /// where Newton's method pays a Jacobian (many residuals) per step; the convergence is
    /// superlinear, and at 10x or better per step. A kept Jacobian's step gets one trial (no
    /// halving): if it does not lower the residual, the Jacobian is built again at the same
    /// point. Where the [`StepSolver`] keeps no Jacobian (the sparse path), this changes
    /// nothing.
    pub(crate) chord: bool,
}

/// A converged solve.
#[derive(Debug, Clone)]
pub(crate) struct NewtonSolution<V> {
    /// The root.
    pub(crate) unknowns: Vec<f64>,
    /// The problem's evaluation at the root.
    pub(crate) evaluation: V,
    /// Newton iterations done.
    pub(crate) iterations: usize,
    /// Final residual (max norm).
    pub(crate) residual: f64,
    /// Residual after each iteration (the first is the seed's).
    pub(crate) residual_history: Vec<f64>,
}

/// Why a solve did not converge.
#[derive(Debug, Clone, thiserror::Error)]
pub(crate) enum NewtonFailure<E: std::error::Error + 'static> {
    /// The seed itself cannot be evaluated.
    #[error("the seed cannot be evaluated: {0}")]
    InfeasibleSeed(#[source] E),
    /// The budget ran out.
    #[error("out of time; best residual {best_residual:.3e}")]
    OutOfTime {
        /// The smallest residual reached (max norm).
        best_residual: f64,
    },
    /// The tolerance was not reached: Newton stalled, no trial was accepted, the Jacobian
    /// could not be evaluated (or, on the sparse path, factorized), or the iterations ran
    /// out.
    #[error("residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})")]
    NoConvergence {
        /// Final residual.
        residual: f64,
        /// Iterations done.
        iterations: usize,
        /// Tolerance asked.
        tolerance: f64,
        /// Residual after each iteration.
        residual_history: Vec<f64>,
        /// Why the last rejected trial (or the Jacobian) could not be evaluated, if so.
        #[source]
        last_failure: Option<E>,
    },
}

/// The max norm.
fn max_norm(r: &[f64]) -> f64 {
    r.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// The Newton step `-J^-1 F` from `J`'s dense LU with partial pivoting.
fn newton_step(lu: &PartialPivLu<f64>, residual: &[f64]) -> Vec<f64> {
    let rhs = Mat::<f64>::from_fn(residual.len(), 1, |i, _| -residual[i]);
    let delta = lu.solve(&rhs);
    (0..residual.len()).map(|i| delta[(i, 0)]).collect()
}

/// Broyden's ("good") rank-one update of the Jacobian `J` after the step `s` moved the
/// residual by `y`: `J += (y - J s) s^T / (s^T s)`, the least change (Frobenius norm) of `J`
/// that maps `s` onto `y` (the secant condition). Returns false, `J` untouched, for a zero or
/// non-finite step.
fn broyden_update(jac: &mut Mat<f64>, step: &[f64], change: &[f64]) -> bool {
    let squared: f64 = step.iter().map(|v| v * v).sum();
    if squared == 0.0 || !squared.is_finite() {
        return false;
    }
    let n = step.len();
    for row in 0..n {
        let predicted: f64 = (0..n).map(|col| jac[(row, col)] * step[col]).sum();
        let scale = (change[row] - predicted) / squared;
        for col in 0..n {
            jac[(row, col)] += scale * step[col];
        }
    }
    true
}

/// Whether the last [`STALL_ITERATIONS`] iterations each kept more than [`STALL_RATIO`] of
/// the residual before them.
fn stalled(history: &[f64]) -> bool {
    history.len() > STALL_ITERATIONS
        && history.windows(2).rev().take(STALL_ITERATIONS).all(|w| w[1] > STALL_RATIO * w[0])
}

/// Newton's method from `seed`: each iteration takes the Newton step, halved (up to
/// [`TRIALS_PER_ITERATION`] trials) until the trial point can be evaluated and lowers the
/// residual's max norm; it stops converged at `options.tolerance`, or when no trial is
/// accepted, the Jacobian cannot be evaluated, Newton stalls ([`STALL_ITERATIONS`] gains
/// under 10%), the iterations run out or the budget is spent. The Jacobian is dense
/// ([`Residual::jacobian`]) and the step a dense LU; `sparse_newton::solve_sparse` is the
/// same method on a sparse Jacobian.
pub(crate) fn solve<R: Residual>(
    problem: &mut R,
    seed: Vec<f64>,
    options: &NewtonOptions,
) -> Result<NewtonSolution<R::Evaluation>, NewtonFailure<R::Error>> {
    solve_with(problem, seed, options, &mut DenseStep::default())
}

/// How an iteration gets its Newton step `-J^-1 F` at the current point: the Jacobian's
/// storage and its factorization, the one thing the dense and the sparse path do apart.
pub(crate) trait StepSolver<R: Residual + ?Sized> {
    /// The step at `unknowns` (residual `residual`, evaluation `evaluation`), or `None` when
    /// the Jacobian cannot be factorized; `budget` is for the Jacobian to check.
    fn step(
        &mut self,
        problem: &mut R,
        unknowns: &[f64],
        residual: &[f64],
        evaluation: &R::Evaluation,
        budget: &Budget,
    ) -> Result<Option<Vec<f64>>, Interrupt<R::Error>>;

    /// The step `-J^-1 residual` with the Jacobian of the last [`StepSolver::step`] (the
    /// chord method), updated by [`StepSolver::accepted`] since, or `None` when the solver
    /// keeps no Jacobian.
    fn kept_step(&self, _residual: &[f64]) -> Option<Vec<f64>> {
        None
    }

    /// A step `step` was accepted and moved the residual by `change`: a kept Jacobian may
    /// learn from it (Broyden's update).
    fn accepted(&mut self, _step: &[f64], _change: &[f64]) {}
}

/// The dense path: [`Residual::jacobian`] into a dense matrix, then [`newton_step`]; the
/// matrix and its LU kept for [`StepSolver::kept_step`] and updated by
/// [`StepSolver::accepted`].
#[derive(Default)]
struct DenseStep {
    jac: Option<Mat<f64>>,
    lu: Option<PartialPivLu<f64>>,
}

impl<R: Residual + ?Sized> StepSolver<R> for DenseStep {
    fn step(
        &mut self,
        problem: &mut R,
        unknowns: &[f64],
        residual: &[f64],
        evaluation: &R::Evaluation,
        budget: &Budget,
    ) -> Result<Option<Vec<f64>>, Interrupt<R::Error>> {
        let n = residual.len();
        let mut jac = Mat::<f64>::zeros(n, n);
        problem.jacobian(unknowns, residual, evaluation, budget, &mut jac)?;
        let lu = self.lu.insert(jac.partial_piv_lu());
        self.jac = Some(jac);
        Ok(Some(newton_step(lu, residual)))
    }

    fn kept_step(&self, residual: &[f64]) -> Option<Vec<f64>> {
        self.lu.as_ref().map(|lu| newton_step(lu, residual))
    }

    fn accepted(&mut self, step: &[f64], change: &[f64]) {
        if let Some(jac) = self.jac.as_mut()
            && broyden_update(jac, step, change)
        {
            self.lu = Some(jac.partial_piv_lu());
        }
    }
}

/// [`solve`] with the Newton step from `stepper`.
pub(crate) fn solve_with<R: Residual, S: StepSolver<R>>(
    problem: &mut R,
    seed: Vec<f64>,
    options: &NewtonOptions,
    stepper: &mut S,
) -> Result<NewtonSolution<R::Evaluation>, NewtonFailure<R::Error>> {
    let n = problem.n_unknowns();
    let budget = &options.budget;
    let mut unknowns = seed;
    let mut residual = vec![0.0; n];
    let mut evaluation = problem.residual(&unknowns, &mut residual).map_err(NewtonFailure::InfeasibleSeed)?;
    problem.accept(&evaluation);
    let mut history = vec![max_norm(&residual)];
    let mut last_failure = None;
    let out_of_time = |history: &[f64]| NewtonFailure::OutOfTime {
        best_residual: history.iter().copied().fold(f64::INFINITY, f64::min),
    };
    let mut trial_residual = vec![0.0; n];
    // Whether the last Jacobian's full step contracted the residual enough to be used again.
    let mut keep_jacobian = false;
    for _ in 0..options.max_iterations {
        if max_norm(&residual) <= options.tolerance {
            let residual = max_norm(&residual);
            return Ok(NewtonSolution {
                unknowns,
                evaluation,
                iterations: history.len() - 1,
                residual,
                residual_history: history,
            });
        }
        if budget.is_spent() {
            return Err(out_of_time(&history));
        }
        let kept = if options.chord && keep_jacobian { stepper.kept_step(&residual) } else { None };
        let fresh = kept.is_none();
        let step = match kept
            .map(|s| Ok(Some(s)))
            .unwrap_or_else(|| stepper.step(problem, &unknowns, &residual, &evaluation, budget))
        {
            Ok(Some(step)) => step,
            // The Jacobian cannot be factorized (the sparse path only): no step to try.
            Ok(None) => break,
            Err(Interrupt::OutOfTime) => return Err(out_of_time(&history)),
            Err(Interrupt::Infeasible(e)) => {
                last_failure = Some(e);
                break;
            }
        };
        let before = max_norm(&residual);
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..TRIALS_PER_ITERATION {
            if budget.is_spent() {
                return Err(out_of_time(&history));
            }
            let trial: Vec<f64> = unknowns.iter().zip(&step).map(|(u, d)| u + lambda * d).collect();
            trial_residual.fill(0.0);
            match problem.residual(&trial, &mut trial_residual) {
                Ok(trial_evaluation)
                    if max_norm(&trial_residual).is_finite()
                        && max_norm(&trial_residual) < max_norm(&residual) =>
                {
                    if options.chord {
                        let step: Vec<f64> = step.iter().map(|d| lambda * d).collect();
                        let change: Vec<f64> =
                            trial_residual.iter().zip(&residual).map(|(a, b)| a - b).collect();
                        stepper.accepted(&step, &change);
                    }
                    unknowns = trial;
                    std::mem::swap(&mut residual, &mut trial_residual);
                    evaluation = trial_evaluation;
                    problem.accept(&evaluation);
                    accepted = true;
                    break;
                }
                Ok(_) => {}
                Err(e) => last_failure = Some(e),
            }
            if !fresh {
                break;
            }
            lambda *= 0.5;
        }
        keep_jacobian = accepted && lambda == 1.0 && max_norm(&residual) <= CHORD_CONTRACTION * before;
        if !accepted && !fresh {
            // The kept Jacobian's step failed: no iteration, the Jacobian built again here.
            continue;
        }
        history.push(max_norm(&residual));
        if !accepted || stalled(&history) {
            break;
        }
    }
    let final_residual = max_norm(&residual);
    if final_residual <= options.tolerance {
        let iterations = history.len() - 1;
        return Ok(NewtonSolution {
            unknowns,
            evaluation,
            iterations,
            residual: final_residual,
            residual_history: history,
        });
    }
    Err(NewtonFailure::NoConvergence {
        residual: final_residual,
        iterations: history.len() - 1,
        tolerance: options.tolerance,
        residual_history: history,
        last_failure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The point cannot be evaluated.
    #[derive(Debug, thiserror::Error)]
    #[error("outside the domain at {0}")]
    struct OutsideDomain(f64);

    /// An analytic Jacobian, its entries row after row.
    type RowMajorJacobian = fn(&[f64]) -> Vec<f64>;

    /// A system given by a closure, counting its residual evaluations, with an optional
    /// analytic Jacobian.
    struct System<F> {
        n: usize,
        f: F,
        analytic: Option<RowMajorJacobian>,
        evaluations: usize,
    }

    impl<F: FnMut(&[f64], &mut [f64]) -> Result<(), OutsideDomain>> Residual for System<F> {
        type Evaluation = ();
        type Error = OutsideDomain;
        fn n_unknowns(&self) -> usize {
            self.n
        }
        fn residual(&mut self, unknowns: &[f64], out: &mut [f64]) -> Result<(), OutsideDomain> {
            self.evaluations += 1;
            (self.f)(unknowns, out)
        }
        fn jacobian(
            &mut self,
            unknowns: &[f64],
            residual: &[f64],
            _: &(),
            budget: &Budget,
            jac: &mut Mat<f64>,
        ) -> Result<(), Interrupt<OutsideDomain>> {
            match self.analytic {
                Some(j) => {
                    let entries = j(unknowns);
                    for (i, v) in entries.iter().enumerate() {
                        jac[(i / self.n, i % self.n)] = *v;
                    }
                    Ok(())
                }
                None => forward_difference_jacobian(self, unknowns, residual, budget, jac),
            }
        }
    }

    fn system<F: FnMut(&[f64], &mut [f64]) -> Result<(), OutsideDomain>>(n: usize, f: F) -> System<F> {
        System { n, f, analytic: None, evaluations: 0 }
    }

    fn options(tolerance: f64, max_iterations: usize) -> NewtonOptions {
        NewtonOptions { tolerance, max_iterations, budget: Budget::unlimited(), chord: false }
    }

    /// Rosenbrock's function as a system: `F = (10 (y - x^2), 1 - x)`, root (1, 1).
    fn rosenbrock(u: &[f64], out: &mut [f64]) -> Result<(), OutsideDomain> {
        out[0] = 10.0 * (u[1] - u[0] * u[0]);
        out[1] = 1.0 - u[0];
        Ok(())
    }

    /// The circle `x^2 + y^2 = 4` meets the diagonal at (sqrt 2, sqrt 2).
    fn circle_diagonal(u: &[f64], out: &mut [f64]) -> Result<(), OutsideDomain> {
        out[0] = u[0] * u[0] + u[1] * u[1] - 4.0;
        out[1] = u[0] - u[1];
        Ok(())
    }

    #[test]
    fn finds_the_root_of_rosenbrock() {
        let mut p = system(2, rosenbrock);
        let s = solve(&mut p, vec![0.5, 0.5], &options(1e-12, 50)).unwrap();
        assert!(
            (s.unknowns[0] - 1.0).abs() < 1e-12 && (s.unknowns[1] - 1.0).abs() < 1e-12,
            "{:?}",
            s.unknowns
        );
        assert!(s.residual <= 1e-12 && s.residual == *s.residual_history.last().unwrap());
        assert_eq!(s.residual_history.len(), s.iterations + 1);
        // The seed's residual is max(|10 (0.5 - 0.25)|, |1 - 0.5|) = 2.5; each accepted step
        // lowers it.
        assert_eq!(s.residual_history[0], 2.5);
        assert!(s.residual_history.windows(2).all(|w| w[1] < w[0]), "{:?}", s.residual_history);
    }

    #[test]
    fn stops_when_newton_stalls() {
        // From Rosenbrock's classic start (-1.2, 1) the max-norm test accepts only short
        // steps along the valley: three gains under 10% in a row end the search.
        let mut p = system(2, rosenbrock);
        match solve(&mut p, vec![-1.2, 1.0], &options(1e-12, 50)) {
            Err(NewtonFailure::NoConvergence {
                iterations: 3, residual_history, last_failure: None, ..
            }) => {
                assert!(residual_history.windows(2).all(|w| w[1] < w[0] && w[1] > 0.9 * w[0]));
            }
            other => panic!("expected a stall after 3 iterations, got {other:?}"),
        }
    }

    #[test]
    fn the_default_jacobian_costs_one_residual_per_column_and_an_override_none() {
        // From (1, 2) every full Newton step on the circle and diagonal lowers the residual.
        let mut fd = system(2, circle_diagonal);
        let by_fd = solve(&mut fd, vec![1.0, 2.0], &options(1e-12, 20)).unwrap();
        let mut exact = system(2, circle_diagonal);
        exact.analytic = Some(|u| vec![2.0 * u[0], 2.0 * u[1], 1.0, -1.0]);
        let by_exact = solve(&mut exact, vec![1.0, 2.0], &options(1e-12, 20)).unwrap();
        for s in [&by_fd, &by_exact] {
            let root = 2.0_f64.sqrt();
            assert!((s.unknowns[0] - root).abs() < 1e-12 && (s.unknowns[1] - root).abs() < 1e-12);
        }
        // The seed, one trial per iteration, and (by differences) two columns per Jacobian.
        assert_eq!(exact.evaluations, 1 + by_exact.iterations);
        assert_eq!(fd.evaluations, 1 + 3 * by_fd.iterations);
    }

    /// A mildly nonlinear ring of six unknowns: `F_i = u_i + 0.02 u_i^3 + 0.05 u_{i+1} - 1`.
    fn ring(u: &[f64], out: &mut [f64]) -> Result<(), OutsideDomain> {
        for i in 0..u.len() {
            out[i] = u[i] + 0.02 * u[i].powi(3) + 0.05 * u[(i + 1) % u.len()] - 1.0;
        }
        Ok(())
    }

    #[test]
    fn the_chord_method_keeps_a_jacobian_that_contracts_fast() {
        // Newton pays a Jacobian (six residuals) per iteration; the chord method keeps the
        // seed's (Broyden's updates correcting it), whose steps divide the residual by more
        // than 10, and reaches the same root.
        let mut newton = system(6, ring);
        let by_newton = solve(&mut newton, vec![0.0; 6], &options(1e-13, 20)).unwrap();
        let mut chord = system(6, ring);
        let chord_options = NewtonOptions { chord: true, ..options(1e-13, 20) };
        let by_chord = solve(&mut chord, vec![0.0; 6], &chord_options).unwrap();
        for (a, b) in by_chord.unknowns.iter().zip(&by_newton.unknowns) {
            assert!((a - b).abs() < 1e-12, "{a} against {b}");
        }
        let history = &by_chord.residual_history;
        assert!(history.windows(2).all(|w| w[1] <= CHORD_CONTRACTION * w[0]), "{history:?}");
        // Newton: the seed, then per iteration six columns and one trial. The chord method:
        // the seed, one Jacobian, then one trial per iteration.
        assert_eq!(newton.evaluations, 1 + 7 * by_newton.iterations);
        assert_eq!(chord.evaluations, 1 + 6 + by_chord.iterations);
        assert!(chord.evaluations < newton.evaluations, "{} >= {}", chord.evaluations, newton.evaluations);
    }

    #[test]
    fn halves_the_step_away_from_points_it_cannot_evaluate() {
        // ln x = 1 from x = 10: the full step lands at 10 (2 - ln 10) < 0, outside the domain.
        let rejected = std::cell::Cell::new(0);
        let mut p = system(1, |u: &[f64], out: &mut [f64]| {
            if u[0] <= 0.0 {
                rejected.set(rejected.get() + 1);
                return Err(OutsideDomain(u[0]));
            }
            out[0] = u[0].ln() - 1.0;
            Ok(())
        });
        let s = solve(&mut p, vec![10.0], &options(1e-13, 30)).unwrap();
        assert!((s.unknowns[0] - std::f64::consts::E).abs() < 1e-12, "{:?}", s.unknowns);
        assert!(rejected.get() >= 1);
    }

    #[test]
    fn reports_the_history_when_the_iterations_run_out() {
        let mut p = system(2, rosenbrock);
        match solve(&mut p, vec![-1.2, 1.0], &options(1e-12, 1)) {
            Err(NewtonFailure::NoConvergence {
                iterations: 1,
                residual_history,
                residual,
                tolerance,
                ..
            }) => {
                assert_eq!(residual_history.len(), 2);
                assert_eq!(residual, residual_history[1]);
                assert!(residual < residual_history[0] && tolerance == 1e-12);
            }
            other => panic!("expected NoConvergence after 1 iteration, got {other:?}"),
        }
    }

    #[test]
    fn stops_when_no_trial_lowers_the_residual() {
        // x^2 + 1 has no real root; from 1 Newton reaches its minimum 0, where J = 0.
        let mut p = system(1, |u: &[f64], out: &mut [f64]| {
            out[0] = u[0] * u[0] + 1.0;
            Ok(())
        });
        match solve(&mut p, vec![1.0], &options(1e-12, 50)) {
            Err(NewtonFailure::NoConvergence { residual, residual_history, .. }) => {
                assert!((residual - 1.0).abs() < 1e-12, "{residual}");
                assert!(residual_history.len() < 50, "{residual_history:?}");
            }
            other => panic!("expected NoConvergence, got {other:?}"),
        }
    }

    #[test]
    fn an_infeasible_seed_is_its_own_failure() {
        let mut p = system(1, |u: &[f64], _: &mut [f64]| Err(OutsideDomain(u[0])));
        assert!(matches!(
            solve(&mut p, vec![3.0], &options(1e-12, 5)),
            Err(NewtonFailure::InfeasibleSeed(_))
        ));
    }

    #[test]
    fn a_spent_budget_stops_it_after_the_seed() {
        let mut p = system(2, rosenbrock);
        let spent = NewtonOptions { budget: Budget::new(0.0), ..options(1e-12, 50) };
        match solve(&mut p, vec![-1.2, 1.0], &spent) {
            // The seed's residual: max(|10 (1 - 1.44)|, |1 + 1.2|) = 4.4.
            Err(NewtonFailure::OutOfTime { best_residual }) => assert!((best_residual - 4.4).abs() < 1e-12),
            other => panic!("expected OutOfTime, got {other:?}"),
        }
        assert_eq!(p.evaluations, 1, "only the seed was evaluated");
        // A seed that already is a root converges before the budget is looked at.
        let mut p = system(2, rosenbrock);
        let s = solve(&mut p, vec![1.0, 1.0], &spent).unwrap();
        assert_eq!((s.iterations, s.residual), (0, 0.0));
    }

    #[test]
    fn a_budget_running_out_mid_search_stops_it_between_evaluations() {
        // x^2 = 2 from 1e6: Newton about halves x per iteration, so it needs some 24
        // iterations of two residuals (one Jacobian column, one trial), 2 ms each: ~100 ms.
        // The 40 ms budget stops it after at most 20 residuals (and the one running then),
        // but not before the first iterations lowered the residual.
        let mut p = system(1, |u: &[f64], out: &mut [f64]| {
            std::thread::sleep(std::time::Duration::from_millis(2));
            out[0] = u[0] * u[0] - 2.0;
            Ok(())
        });
        let timed = NewtonOptions { budget: Budget::new(0.04), ..options(1e-12, 100) };
        match solve(&mut p, vec![1e6], &timed) {
            Err(NewtonFailure::OutOfTime { best_residual }) => {
                assert!(best_residual < 1e12 - 2.0 && best_residual > 1e-12, "{best_residual}")
            }
            other => panic!("expected OutOfTime, got {other:?}"),
        }
        assert!(p.evaluations <= 21, "{} evaluations", p.evaluations);
    }
}
