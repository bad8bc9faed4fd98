//! `summary.json`'s `optimization` block: what the optimization of an `optimize` spec did.
//!
//! ```text
//! "optimization": {
//!   "objective": "MaxTorqueRatio" | "RmsTorque" | "Energy" | "Speed", "maximized",
//!   "start_objective", "objective_value",            // in the objective's own sense
//!   "feasible", "start_feasible",
//!   "variables": [{"place", "unit", "min", "max", "start", "value"}, ...],
//!   "constraints": [{"name", "value", "bound", "margin", "satisfied"}, ...],   // the optimized gait's
//!   "iterations", "evaluations", "failed_evaluations", "status", "seconds",
//!   "history": [{"values": [...], "objective", "worst_margin", "worst_constraint", "error"}, ...] }
//! ```
//!
//! `iterations` counts the trials (COBYLA's evaluations, the start first), `evaluations`
//! the gaits generated (every trial and the optimized gait's output), `failed_evaluations`
//! the trials whose gait did not solve. A constraint's `margin` is the dimensionless one
//! COBYLA sees (>= 0: `satisfied`); `value` and `bound` are in the constraint's unit (a
//! torque ratio, a distance to a position limit in rad, a depth or height in m, a force in
//! N). In `history`, each trial's `values` are in the order of `variables`; a trial that did
//! not solve has `"objective": null`, `"worst_margin": -1` and its `error`; `worst_margin`
//! is null for a problem without constraints and `worst_constraint` is null when there is
//! none.

use super::summary::Num;
use egait_gait::optimize::{ConstraintMargin, EvaluationRecord, OptimizationReport, VariableValue};
use serde::Serialize;

/// The block, borrowed from the report.
#[derive(Serialize)]
pub(super) struct OptimizationBlock<'a> {
    objective: &'static str,
    maximized: bool,
    start_objective: Num,
    objective_value: Num,
    feasible: bool,
    start_feasible: bool,
    variables: Vec<Variable>,
    constraints: Vec<Constraint<'a>>,
    iterations: usize,
    evaluations: usize,
    failed_evaluations: usize,
    status: &'a str,
    seconds: Num,
    history: Vec<Evaluation<'a>>,
}

#[derive(Serialize)]
struct Variable {
    place: String,
    unit: &'static str,
    min: Num,
    max: Num,
    start: Num,
    value: Num,
}

#[derive(Serialize)]
struct Constraint<'a> {
    name: &'a str,
    value: Num,
    bound: Num,
    margin: Num,
    satisfied: bool,
}

#[derive(Serialize)]
struct Evaluation<'a> {
    values: Vec<Num>,
    objective: Option<Num>,
    worst_margin: Num,
    worst_constraint: Option<&'a str>,
    error: Option<&'a str>,
}

/// The block of `report`.
pub(super) fn optimization_block(report: &OptimizationReport) -> OptimizationBlock<'_> {
    OptimizationBlock {
        objective: report.objective.name(),
        maximized: report.objective.maximized(),
        start_objective: Num(report.start_objective),
        objective_value: Num(report.objective_value),
        feasible: report.feasible,
        start_feasible: report.start_feasible,
        variables: report.variables.iter().map(variable).collect(),
        constraints: report.constraints.iter().map(constraint).collect(),
        iterations: report.iterations,
        evaluations: report.evaluations,
        failed_evaluations: report.failed_evaluations,
        status: &report.status,
        seconds: Num(report.seconds),
        history: report.history.iter().map(evaluation).collect(),
    }
}

fn variable(v: &VariableValue) -> Variable {
    Variable {
        place: v.place.to_string(),
        unit: v.place.unit(),
        min: Num(v.min),
        max: Num(v.max),
        start: Num(v.start),
        value: Num(v.value),
    }
}

fn constraint(c: &ConstraintMargin) -> Constraint<'_> {
    Constraint {
        name: &c.name,
        value: Num(c.value),
        bound: Num(c.bound),
        margin: Num(c.margin),
        satisfied: c.satisfied(),
    }
}

fn evaluation(e: &EvaluationRecord) -> Evaluation<'_> {
    Evaluation {
        values: e.values.iter().copied().map(Num).collect(),
        objective: e.objective.map(Num),
        worst_margin: Num(e.worst_margin),
        worst_constraint: Some(e.worst_constraint.as_str()).filter(|s| !s.is_empty()),
        error: e.error.as_deref(),
    }
}
