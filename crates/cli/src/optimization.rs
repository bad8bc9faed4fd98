//! `egait run` on a spec with an `optimize` block: the optimization with its progress on the
//! spinner (each trial, the best objective so far), and what the run prints of it.

use crate::progress::Progress;
use egait_gait::optimize::{
    EvaluationRecord, Optimization, OptimizationReport, OptimizeError, Optimized, optimize_observed,
};
use std::fmt::Write;

/// Optimizes `optimization`, saying on `progress` how far it is.
pub fn optimize_with_progress(
    optimization: &Optimization,
    progress: &Progress,
) -> Result<Optimized, OptimizeError> {
    let objective = optimization.objective();
    let most = optimization.options().max_evaluations;
    let variables = optimization.variables().len();
    progress.stage(&format!("optimizing {variables} variables for {}: the start", objective.name()));
    let mut trials = 0;
    let mut best: Option<f64> = None;
    let mut on_evaluation = |record: &EvaluationRecord| {
        trials += 1;
        if record.feasible()
            && let Some(value) = record.objective
        {
            let better = |b: f64| if objective.maximized() { value > b } else { value < b };
            if best.is_none_or(better) {
                best = Some(value);
            }
        }
        let best = best.map_or_else(|| "none feasible yet".to_owned(), |b| format!("best feasible {b:.4}"));
        progress.stage(&format!(
            "optimizing {variables} variables for {}: trial {trials} (at most {most}), {best}",
            objective.name()
        ));
    };
    let optimized = optimize_observed(optimization, &mut on_evaluation)?;
    progress.stage("generating the optimized gait");
    Ok(optimized)
}

/// What `egait run` prints of an optimization, before the gait's own report.
pub fn optimization_report(r: &OptimizationReport) -> String {
    let mut s = String::new();
    let sense = if r.objective.maximized() { "maximized" } else { "minimized" };
    let feasible = |f: bool| if f { "feasible" } else { "NOT feasible" };
    let _ = writeln!(
        s,
        "optimization of {} ({sense}): {:.6} ({}) -> {:.6} ({}); {} trials ({} failed), {}, {:.2} s",
        r.objective.name(),
        r.start_objective,
        feasible(r.start_feasible),
        r.objective_value,
        feasible(r.feasible),
        r.iterations,
        r.failed_evaluations,
        r.status,
        r.seconds
    );
    for v in &r.variables {
        let _ = writeln!(
            s,
            "  {:<28} {:>10.6} -> {:>10.6} {} in [{}, {}]",
            v.place.to_string(),
            v.start,
            v.value,
            v.place.unit(),
            v.min,
            v.max
        );
    }
    if let Some(c) = r.constraints.iter().min_by(|a, b| a.margin.total_cmp(&b.margin)) {
        let _ = writeln!(
            s,
            "  tightest constraint: {} = {:.6} (bound {}, margin {:.4}{})",
            c.name,
            c.value,
            c.bound,
            c.margin,
            if c.satisfied() { "" } else { ", VIOLATED" }
        );
    }
    s
}
