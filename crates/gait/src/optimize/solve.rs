//! The optimization itself: COBYLA over the variables, each evaluation a trial (one cycle of
//! the periodic gait from the previous trial's orbit), the best trial kept (the best
//! feasible one; if none is, the least infeasible), and its gait generated again as the
//! problem samples it for output.

use super::constraint::{self, ConstraintMargin};
use super::error::{OptimizeError, start_value};
use super::evaluate::{Subject, Trial};
use super::measure::Measures;
use super::place::Place;
use super::{Objective, Optimization};
use crate::result::GaitResult;
use cobyla::{RhoBeg, StopTols, minimize};
use std::cell::RefCell;
use std::time::Instant;

/// A variable's start and optimized values.
#[derive(Clone, Debug, PartialEq)]
pub struct VariableValue {
    /// Where it is.
    pub place: Place,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// The problem's value.
    pub start: f64,
    /// The optimized value.
    pub value: f64,
}

/// One evaluation of the optimization.
#[derive(Clone, Debug, PartialEq)]
pub struct EvaluationRecord {
    /// The variables' values, in the order of the variables.
    pub values: Vec<f64>,
    /// The objective in its own sense (None: the gait did not solve).
    pub objective: Option<f64>,
    /// The smallest constraint margin (dimensionless; < 0: violated; -1 when the gait did
    /// not solve).
    pub worst_margin: f64,
    /// The constraint with that margin (empty when unconstrained or unsolved).
    pub worst_constraint: String,
    /// Why the gait did not solve.
    pub error: Option<String>,
}

impl EvaluationRecord {
    /// Whether the gait solved and met every constraint.
    #[must_use]
    pub fn feasible(&self) -> bool {
        self.objective.is_some() && self.worst_margin >= 0.0
    }
}

/// What an optimization did and found.
#[derive(Clone, Debug, PartialEq)]
pub struct OptimizationReport {
    /// The objective.
    pub objective: Objective,
    /// Every variable, start and optimized.
    pub variables: Vec<VariableValue>,
    /// The objective at the start.
    pub start_objective: f64,
    /// The objective of the optimized gait.
    pub objective_value: f64,
    /// Every constraint on the optimized gait (as written for output).
    pub constraints: Vec<ConstraintMargin>,
    /// Whether the optimized gait meets every constraint.
    pub feasible: bool,
    /// Whether the start met every constraint.
    pub start_feasible: bool,
    /// COBYLA's evaluations (each one trial gait).
    pub iterations: usize,
    /// Gaits generated: every trial and the optimized gait's output.
    pub evaluations: usize,
    /// Trials whose gait did not solve.
    pub failed_evaluations: usize,
    /// How COBYLA stopped.
    pub status: String,
    /// Every trial, in order (the first is the start).
    pub history: Vec<EvaluationRecord>,
    /// Wall time \[s\].
    pub seconds: f64,
}

/// The optimized gait, its problem and the report.
#[derive(Clone, Debug)]
pub struct Optimized {
    /// The optimized gait, sampled and checked as the problem says.
    pub gait: GaitResult,
    /// The problem with the optimized values.
    pub problem: Subject,
    /// What the optimization did.
    pub report: OptimizationReport,
}

/// Optimizes `optimization`'s variables (see the module's documentation).
pub fn optimize(optimization: &Optimization) -> Result<Optimized, OptimizeError> {
    optimize_observed(optimization, &mut |_| {})
}

/// [`optimize`], calling `on_evaluation` with each trial's record as soon as it is made
/// (the start's first): a command's progress line.
pub fn optimize_observed(
    optimization: &Optimization,
    on_evaluation: &mut dyn FnMut(&EvaluationRecord),
) -> Result<Optimized, OptimizeError> {
    let started = Instant::now();
    let base = optimization.subject();
    let variables = optimization.variables();
    let start: Vec<f64> = variables.iter().map(|v| start_value(base, &v.place)).collect::<Result<_, _>>()?;
    let mut search = Search::new(optimization, on_evaluation);
    search.first(&start)?;
    let n_constraints = search.constraint_names.len();
    let search = RefCell::new(search);
    let objective = |x: &[f64], s: &mut &RefCell<Search>| s.borrow_mut().at(x).0;
    // One closure type for every constraint (COBYLA takes a slice of one type).
    let constraint = |i: usize| move |x: &[f64], s: &mut &RefCell<Search>| s.borrow_mut().at(x).1[i];
    let constraints: Vec<_> = (0..n_constraints).map(constraint).collect();
    let bounds: Vec<(f64, f64)> = variables.iter().map(|v| (v.min, v.max)).collect();
    let options = optimization.options();
    let range = |f: f64| variables.iter().map(|v| f * (v.max - v.min)).collect::<Vec<_>>();
    // COBYLA shrinks its trust region as it goes and stops once it is small; started again
    // from the best trial with its first steps, it often climbs further along a ridge of
    // active constraints. Rounds go on while they improve the best trial and evaluations
    // remain.
    let mut status = String::new();
    let mut from = start.clone();
    for round in 0..=options.restarts {
        let used = search.borrow().history.len();
        let remaining = options.max_evaluations.saturating_sub(used.saturating_sub(1));
        // A restart needs at least its first simplex (n + 1 trials) and one step.
        if remaining == 0 || (round > 0 && remaining < variables.len() + 2) {
            break;
        }
        let before = search.borrow().best_rank();
        let stop = StopTols { xtol_abs: range(options.tolerance), ..StopTols::default() };
        let outcome = minimize(
            objective,
            &from,
            &bounds,
            &constraints,
            &search,
            remaining,
            RhoBeg::Set(range(options.initial_step)),
            Some(stop),
        );
        let round_status = match outcome {
            Ok((status, ..)) => format!("{status:?}"),
            Err((status, ..)) => format!("{status:?}"),
        };
        status = if round == 0 { round_status } else { format!("{round_status} (round {})", round + 1) };
        let after = search.borrow().best_rank();
        if !improves(after, before) {
            break;
        }
        from = search.borrow().best.as_ref().expect("the start is a trial").values.clone();
    }
    let search = search.into_inner();
    search.finish(optimization, start, status, started)
}

/// COBYLA's view of the trials: the last one cached (COBYLA asks the objective, then each
/// constraint, at the same point), every one recorded, the best one kept.
struct Search<'a> {
    optimization: &'a Optimization,
    places: Vec<&'a Place>,
    constraint_names: Vec<String>,
    /// The robot's weight \[N\]: the normal force's scale.
    weight: f64,
    /// What COBYLA sees of a trial that did not solve: worse than the start.
    failure_objective: f64,
    last: Option<(Vec<f64>, f64, Vec<f64>)>,
    /// The most negative margin COBYLA has seen (0 before any).
    worst_seen: f64,
    seed: Option<Vec<f64>>,
    history: Vec<EvaluationRecord>,
    best: Option<Best>,
    on_evaluation: &'a mut dyn FnMut(&EvaluationRecord),
}

/// The best trial so far.
struct Best {
    values: Vec<f64>,
    unknowns: Vec<f64>,
    /// Feasible trials rank first, then by objective (minimized); infeasible ones by their
    /// worst margin.
    rank: (bool, f64),
    /// What COBYLA saw of it (a restart begins there).
    seen: (f64, Vec<f64>),
}

impl<'a> Search<'a> {
    fn new(
        optimization: &'a Optimization,
        on_evaluation: &'a mut dyn FnMut(&EvaluationRecord),
    ) -> Search<'a> {
        let robot = optimization.subject().robot();
        Search {
            optimization,
            places: optimization.variables().iter().map(|v| &v.place).collect(),
            constraint_names: constraint::names(optimization.constraints(), optimization.limits()),
            weight: robot.left.task.model().total_mass() * robot.gravity(),
            failure_objective: f64::INFINITY,
            last: None,
            worst_seen: 0.0,
            seed: None,
            history: Vec::new(),
            best: None,
            on_evaluation,
        }
    }

    /// The start's trial: it must solve (there is nothing to improve on otherwise), and it
    /// sets what a failed trial costs.
    fn first(&mut self, start: &[f64]) -> Result<(), OptimizeError> {
        let subject = self
            .optimization
            .subject()
            .at(&self.places, start, true)
            .map_err(|reason| OptimizeError::Trial { values: start.to_vec(), reason })?;
        let (_, trial) =
            subject.run(None, self.optimization.limits()).map_err(|e| OptimizeError::Start(Box::new(e)))?;
        let f = self.record(start, Ok(trial));
        self.failure_objective = finite_objective(f + f.abs() + 1.0);
        Ok(())
    }

    /// COBYLA's objective (minimized) and constraint margins at `x`.
    fn at(&mut self, x: &[f64]) -> (f64, Vec<f64>) {
        if let Some((last_x, f, c)) = &self.last
            && same_point(last_x, x)
        {
            return (*f, c.clone());
        }
        if let Some(best) = &self.best
            && same_point(&best.values, x)
        {
            return best.seen.clone();
        }
        let trial = self.optimization.subject().at(&self.places, x, true).and_then(|subject| {
            let run = subject.run(self.seed.as_deref(), self.optimization.limits());
            run.map(|(_, trial)| trial).map_err(|e| e.to_string())
        });
        self.record(x, trial);
        let (_, f, c) = self.last.as_ref().expect("just recorded");
        (*f, c.clone())
    }

    /// Records the trial at `x`, caches what COBYLA sees of it, keeps it if best; returns
    /// the minimized objective.
    fn record(&mut self, x: &[f64], trial: Result<Trial, String>) -> f64 {
        let objective = self.optimization.objective();
        let (record, f, margins) = match trial {
            Ok(trial) => {
                let margins = self.margins(&trial.measures);
                let value = objective.value(&trial.measures);
                let f = objective.minimized(value);
                let (worst_margin, worst_constraint) = worst(&margins);
                let record = EvaluationRecord {
                    values: x.to_vec(),
                    objective: Some(value),
                    worst_margin,
                    worst_constraint,
                    error: None,
                };
                let rank = (record.feasible(), if record.feasible() { f } else { -worst_margin });
                let seen: Vec<f64> = margins.iter().map(|m| finite_margin(m.margin)).collect();
                self.worst_seen = seen.iter().copied().fold(self.worst_seen, f64::min);
                let f = finite_objective(f);
                if self.best.as_ref().is_none_or(|b| better(rank, b.rank)) {
                    let unknowns = trial.unknowns.clone();
                    self.best = Some(Best { values: x.to_vec(), unknowns, rank, seen: (f, seen.clone()) });
                }
                self.seed = Some(trial.unknowns);
                (record, f, seen)
            }
            Err(error) => {
                let record = EvaluationRecord {
                    values: x.to_vec(),
                    objective: None,
                    worst_margin: -1.0,
                    worst_constraint: String::new(),
                    error: Some(error),
                };
                // COBYLA weighs the worst violation: a trial that did not solve must look worse
                // than every infeasible one seen, or its merit would draw the search there.
                let margin = (2.0 * self.worst_seen).min(-1.0);
                (record, self.failure_objective, vec![margin; self.constraint_names.len()])
            }
        };
        (self.on_evaluation)(&record);
        self.history.push(record);
        self.last = Some((x.to_vec(), f, margins));
        f
    }

    fn margins(&self, measures: &Measures) -> Vec<ConstraintMargin> {
        let o = self.optimization;
        constraint::margins(
            o.constraints(),
            o.limits(),
            measures,
            self.weight,
            o.subject().contact().friction,
        )
    }

    /// The best trial's gait generated for output, and the report.
    fn finish(
        self,
        optimization: &Optimization,
        start: Vec<f64>,
        status: String,
        started: Instant,
    ) -> Result<Optimized, OptimizeError> {
        let best = self.best.as_ref().expect("the start is a trial");
        let problem = optimization
            .subject()
            .at(&self.places, &best.values, false)
            .map_err(|reason| OptimizeError::Trial { values: best.values.clone(), reason })?;
        let (gait, output) = problem
            .run(Some(&best.unknowns), optimization.limits())
            .map_err(|e| OptimizeError::Final(Box::new(e)))?;
        let measures = output.measures;
        let constraints = self.margins(&measures);
        let objective = optimization.objective();
        let variables = optimization
            .variables()
            .iter()
            .zip(start.iter().zip(&best.values))
            .map(|(v, (&start, &value))| VariableValue {
                place: v.place.clone(),
                min: v.min,
                max: v.max,
                start,
                value,
            })
            .collect();
        let first = &self.history[0];
        let iterations = self.history.len();
        Ok(Optimized {
            report: OptimizationReport {
                objective,
                variables,
                start_objective: first.objective.expect("the start solved"),
                objective_value: objective.value(&measures),
                feasible: constraints.iter().all(ConstraintMargin::satisfied),
                constraints,
                start_feasible: first.feasible(),
                iterations,
                evaluations: iterations + 1,
                failed_evaluations: self.history.iter().filter(|r| r.objective.is_none()).count(),
                status,
                history: self.history,
                seconds: started.elapsed().as_secs_f64(),
            },
            gait,
            problem,
        })
    }
}

impl Search<'_> {
    /// The best trial's rank (None before any trial solved).
    fn best_rank(&self) -> Option<(bool, f64)> {
        self.best.as_ref().map(|b| b.rank)
    }
}

/// Whether a round took the best rank from `before` to a better `after` by more than
/// rounding (a restart from the same point finds the same point).
fn improves(after: Option<(bool, f64)>, before: Option<(bool, f64)>) -> bool {
    match (after, before) {
        (Some(a), Some(b)) => better(a, b) && (a.0 != b.0 || (a.1 - b.1).abs() > 1e-9 * (1.0 + b.1.abs())),
        (Some(_), None) => true,
        _ => false,
    }
}

/// The largest magnitude COBYLA is given: its linear models have no room for infinities (an
/// energy per metre of a gait that walks 0 m, a friction ratio where a foot unloads), and a
/// NaN would send its next trial to NaN.
const LARGEST_SEEN: f64 = 1e6;
/// A constraint margin as COBYLA sees it: at most this far below 0.
const LOWEST_MARGIN: f64 = -1e3;

/// The minimized objective, finite for COBYLA.
fn finite_objective(f: f64) -> f64 {
    if f.is_nan() { LARGEST_SEEN } else { f.clamp(-LARGEST_SEEN, LARGEST_SEEN) }
}

/// A margin, finite for COBYLA.
fn finite_margin(m: f64) -> f64 {
    if m.is_nan() { LOWEST_MARGIN } else { m.clamp(LOWEST_MARGIN, LARGEST_SEEN) }
}

/// Whether COBYLA asks again for the point `a` (it scales the variables and back, which can
/// move the last bits; two distinct trials are at least its final step apart, far more).
fn same_point(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * (1.0 + y.abs()))
}

/// Whether a trial ranked `a` beats one ranked `b`: feasible first, then the smaller value.
fn better(a: (bool, f64), b: (bool, f64)) -> bool {
    match (a.0, b.0) {
        (true, false) => true,
        (false, true) => false,
        _ => a.1 < b.1,
    }
}

/// The smallest margin and its constraint's name (+inf and "" without constraints).
fn worst(margins: &[ConstraintMargin]) -> (f64, String) {
    margins
        .iter()
        .min_by(|a, b| a.margin.total_cmp(&b.margin))
        .map_or((f64::INFINITY, String::new()), |m| (m.margin, m.name.clone()))
}
