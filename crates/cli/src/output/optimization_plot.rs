//! `optimization.svg`: an optimization's course, one point per evaluation (trial) in the
//! order COBYLA made them. The top panel is the objective (feasible trials filled,
//! infeasible ones hollow), the bottom one the worst constraint margin with its 0 line (>= 0:
//! every constraint met). Trials whose gait did not solve are red crosses at the foot of
//! both panels; the trial the optimization kept is ringed on both.

use super::OutputError;
use super::plots::{
    Area, CAPTION, GREY, GRID, INK, Key, MARGIN, PlotResult, TAB_BLUE, TAB_GREEN, TAB_ORANGE, TAB_RED, TITLE,
    WIDTH, X_LABELS, Y_LABELS, draw_feasibility_markers, draw_legend, draw_mesh, font, padded, ticks_for,
    with_legend, write_svg,
};
use egait_gait::optimize::{EvaluationRecord, OptimizationReport};
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

/// Writes `optimization.svg` for `report`.
pub fn write_optimization(
    report: &OptimizationReport,
    spec_name: &str,
    path: &Path,
) -> Result<(), OutputError> {
    let best = kept_trial(report);
    let sense = if report.objective.maximized() { "maximized" } else { "minimized" };
    let title = format!(
        "{spec_name}: optimization of {} ({sense}), {} trials, {}",
        report.objective.name(),
        report.history.len(),
        if report.feasible { "feasible" } else { "NOT feasible" }
    );
    write_svg(path, (WIDTH, 820), |root| {
        let body = root.titled(&title, font(TITLE))?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let (plot, legend) = with_legend(&top);
        let objective = |e: &EvaluationRecord| e.objective;
        let caption =
            format!("objective: {} -> {}", short(report.start_objective), short(report.objective_value));
        trial_panel(&plot, &caption, report.objective.name(), &report.history, best, objective, false)?;
        draw_legend(
            &legend,
            None,
            &[
                (Key::Dot(TAB_BLUE), "feasible trial".into()),
                (Key::Circle(TAB_ORANGE), "infeasible trial".into()),
                (Key::Cross(TAB_RED), "gait did not solve".into()),
                (Key::Circle(TAB_GREEN), "kept (ringed)".into()),
            ],
        )?;
        let (plot, legend) = with_legend(&bottom);
        let margin = |e: &EvaluationRecord| e.objective.and(Some(e.worst_margin)).filter(|m| m.is_finite());
        trial_panel(
            &plot,
            "worst constraint margin",
            "margin (>= 0: met)",
            &report.history,
            best,
            margin,
            true,
        )?;
        draw_legend(
            &legend,
            None,
            &[(Key::Line { color: GREY, dashed: false, width: 2 }, "0: the bound".into())],
        )?;
        Ok(())
    })
}

/// The index of the trial the optimization kept: the one at the optimized values.
fn kept_trial(report: &OptimizationReport) -> Option<usize> {
    let values: Vec<f64> = report.variables.iter().map(|v| v.value).collect();
    report.history.iter().position(|e| e.objective.is_some() && e.values == values)
}

/// A number for a caption: four significant figures.
fn short(v: f64) -> String {
    if v.is_finite() { format!("{v:.4}") } else { "-".into() }
}

/// One panel: `value` of each trial against its number; failed trials (no value because
/// the gait did not solve) as crosses at the panel's foot.
fn trial_panel(
    area: &Area,
    caption: &str,
    y_desc: &str,
    history: &[EvaluationRecord],
    best: Option<usize>,
    value: impl Fn(&EvaluationRecord) -> Option<f64>,
    zero_line: bool,
) -> PlotResult {
    let n = history.len().max(1) as f64;
    let x: Range<f64> = 0.5..n + 0.5;
    let y = padded(history.iter().filter_map(&value), zero_line);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, font(CAPTION))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let trial_ticks = |v: &f64| format!("{}", v.round());
    let labels = (history.len().clamp(2, 12), 8);
    draw_mesh(&mut chart, ("trial", y_desc), labels, (&trial_ticks, &ticks_for(&y)), GRID)?;
    if zero_line && y.start < 0.0 && y.end > 0.0 {
        chart.draw_series(LineSeries::new([(x.start, 0.0), (x.end, 0.0)], GREY.stroke_width(2)))?;
    }
    let points: Vec<(f64, f64, bool)> = history
        .iter()
        .enumerate()
        .filter_map(|(i, e)| value(e).map(|v| ((i + 1) as f64, v, e.feasible())))
        .collect();
    chart.draw_series(LineSeries::new(points.iter().map(|p| (p.0, p.1)), INK.mix(0.25).stroke_width(1)))?;
    let failed =
        history.iter().enumerate().filter(|(_, e)| e.objective.is_none()).map(|(i, _)| (i + 1) as f64);
    draw_feasibility_markers(&mut chart, &points, 4, failed, &y)?;
    if let Some(b) = best
        && let Some(v) = value(&history[b])
    {
        chart.draw_series(std::iter::once(Circle::new(((b + 1) as f64, v), 9, TAB_GREEN.stroke_width(3))))?;
    }
    Ok(())
}
