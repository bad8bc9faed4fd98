//! `sweep.svg`: where the robot can walk.
//!
//! - Two axes: a map, the first axis across and the second up, each point a cell coloured
//!   by its worst limit ratio (blue well within the limits, pale yellow at 1.0 — a limit
//!   reached — red beyond; the scale beside it), the ratio printed in the cell when it fits,
//!   feasible cells (solved, every constraint met) outlined in black, cells whose gait did
//!   not solve grey and hatched.
//! - One axis: the worst ratio against the axis, with the 1.0 line; feasible points filled,
//!   infeasible ones hollow, unsolved ones red crosses at the foot.

use super::OutputError;
use super::plots::{
    AXIS, Area, CAPTION, GRID, INK, Key, LEGEND, MARGIN, PlotResult, TAB_BLUE, TAB_ORANGE, TAB_RED, TICKS,
    TITLE, WIDTH, X_LABELS, Y_LABELS, draw_feasibility_markers, draw_legend, draw_mesh, font, padded,
    ticks_for, with_legend, write_svg,
};
use egait_gait::optimize::{SweepAxis, SweepReport};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

/// The colour of ratio 0 (and below), of 1.0 (a limit reached) and of the scale's top.
const LOW: (f64, f64, f64) = (49.0, 104.0, 176.0);
const AT_LIMIT: (f64, f64, f64) = (255.0, 245.0, 190.0);
const HIGH: (f64, f64, f64) = (190.0, 30.0, 38.0);
/// An unsolved cell.
const FAILED: RGBColor = RGBColor(200, 200, 200);
/// Smallest cell, in pixels, that gets its ratio printed.
const TEXT_CELL: (u32, u32) = (46, 18);

/// Writes `sweep.svg` for `report`.
pub fn write_sweep_plot(report: &SweepReport, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    let feasible = report.points.iter().filter(|p| p.feasible).count();
    let title = format!(
        "{spec_name}: sweep of {}, {feasible} of {} points feasible",
        report.axes.iter().map(|a| a.place.to_string()).collect::<Vec<_>>().join(" x "),
        report.points.len()
    );
    let height = if report.axes.len() == 2 { 900 } else { 600 };
    write_svg(path, (WIDTH, height), |root| {
        let body = root.titled(&title, font(TITLE))?;
        let (plot, legend) = with_legend(&body);
        match report.axes.as_slice() {
            [x, y] => map(&plot, &legend, report, x, y),
            _ => curve(&plot, &legend, report),
        }
    })
}

/// The colour of a worst ratio `r` on a scale that tops at `top` (>= 1).
fn ratio_color(r: f64, top: f64) -> RGBColor {
    let mix = |a: (f64, f64, f64), b: (f64, f64, f64), t: f64| {
        let t = t.clamp(0.0, 1.0);
        let c = |x: f64, y: f64| (x + (y - x) * t).round() as u8;
        RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
    };
    if r <= 1.0 { mix(LOW, AT_LIMIT, r) } else { mix(AT_LIMIT, HIGH, (r - 1.0) / (top - 1.0).max(1e-9)) }
}

/// The top of the colour scale: the largest ratio, at least 1.5 (so that 1.0 sits inside).
fn scale_top(report: &SweepReport) -> f64 {
    report.points.iter().filter_map(|p| p.worst_ratio).filter(|r| r.is_finite()).fold(1.5, f64::max)
}

/// The cell edges of an axis's values: midway between neighbours, the outer ones as far
/// out as the neighbouring half-gap (a single value gets a cell of its own size).
fn edges(axis: &SweepAxis) -> Vec<f64> {
    let v = &axis.values;
    if v.len() == 1 {
        let half = (0.05 * v[0].abs()).max(0.01);
        return vec![v[0] - half, v[0] + half];
    }
    let mut e = Vec::with_capacity(v.len() + 1);
    e.push(v[0] - 0.5 * (v[1] - v[0]));
    e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(v[v.len() - 1] + 0.5 * (v[v.len() - 1] - v[v.len() - 2]));
    e
}

fn span(e: &[f64]) -> Range<f64> {
    let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    lo..hi
}

fn axis_desc(axis: &SweepAxis) -> String {
    format!("{} [{}]", axis.place, axis.place.unit())
}

/// The two-axis map.
fn map(area: &Area, legend: &Area, report: &SweepReport, xa: &SweepAxis, ya: &SweepAxis) -> PlotResult {
    let (ex, ey) = (edges(xa), edges(ya));
    let (x, y) = (span(&ex), span(&ey));
    let mut chart = ChartBuilder::on(area)
        .caption("worst limit ratio (max |τ|/effort, |q - mid|/half range)", font(CAPTION))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(axis_desc(xa))
        .y_desc(axis_desc(ya))
        .label_style(font(TICKS))
        .axis_desc_style(font(AXIS))
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&ticks_for(&x))
        .y_label_formatter(&ticks_for(&y))
        .draw()?;
    let (w, h) = chart.plotting_area().dim_in_pixel();
    let cell_px = (w / xa.values.len().max(1) as u32, h / ya.values.len().max(1) as u32);
    let top = scale_top(report);
    let ny = ya.values.len();
    for (k, p) in report.points.iter().enumerate() {
        let (i, j) = (k / ny, k % ny);
        let (x0, x1, y0, y1) = (ex[i], ex[i + 1], ey[j], ey[j + 1]);
        let Some(r) = p.worst_ratio.filter(|r| r.is_finite()) else {
            chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], FAILED.filled())))?;
            let (dx, dy) = (x1 - x0, y1 - y0);
            for s in [0.0, 1.0 / 3.0, 2.0 / 3.0] {
                let up = [(x0 + s * dx, y0), (x0, y0 + s * dy)];
                let down = [(x1, y0 + s * dy), (x0 + s * dx, y1)];
                for line in [up, down] {
                    chart.draw_series(LineSeries::new(line, RGBColor(120, 120, 120).stroke_width(1)))?;
                }
            }
            continue;
        };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x0, y0), (x1, y1)],
            ratio_color(r, top).filled(),
        )))?;
        if p.feasible {
            // Inset so that neighbouring outlines do not merge.
            let (ix, iy) = (0.06 * (x1 - x0), 0.06 * (y1 - y0));
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0 + ix, y0 + iy), (x1 - ix, y1 - iy)],
                INK.stroke_width(2),
            )))?;
        }
        if cell_px.0 >= TEXT_CELL.0 && cell_px.1 >= TEXT_CELL.1 {
            let style = font(TICKS).pos(Pos::new(HPos::Center, VPos::Center));
            chart.draw_series(std::iter::once(Text::new(
                format!("{r:.2}"),
                (xa.values[i], ya.values[j]),
                style,
            )))?;
        }
    }
    color_scale(legend, top)
}

/// The colour scale in the legend strip, with the map's keys under it.
fn color_scale(area: &Area, top: f64) -> PlotResult {
    let (x0, x1, y0, y1) = (24, 54, 40, 440);
    area.draw(&Text::new("worst ratio", (12, 18), font(LEGEND).pos(Pos::new(HPos::Left, VPos::Center))))?;
    let steps = 100;
    for k in 0..steps {
        let r = top * (k as f64 + 0.5) / steps as f64;
        let ya = y1 - (y1 - y0) * (k + 1) / steps;
        let yb = y1 - (y1 - y0) * k / steps;
        area.draw(&Rectangle::new([(x0, ya), (x1, yb)], ratio_color(r, top).filled()))?;
    }
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], INK.stroke_width(1)))?;
    let at = |r: f64| y1 - ((y1 - y0) as f64 * r / top).round() as i32;
    // 0, 1 and about six ticks between, at a multiple of 0.5.
    let step = 0.5 * (top / 3.0).ceil().max(1.0);
    let mut ticks: Vec<f64> = (0..).map(|k| step * k as f64).take_while(|&r| r <= top + 1e-9).collect();
    if !ticks.contains(&1.0) {
        ticks.push(1.0);
    }
    for r in ticks {
        let yy = at(r);
        let style = if r == 1.0 { INK.stroke_width(3) } else { INK.stroke_width(1) };
        area.draw(&PathElement::new(vec![(x1, yy), (x1 + 6, yy)], style))?;
        let label = if r == 1.0 { "1.0 (limit)".to_owned() } else { format!("{r:.1}") };
        area.draw(&Text::new(label, (x1 + 10, yy), font(TICKS).pos(Pos::new(HPos::Left, VPos::Center))))?;
    }
    // The map's keys: a feasible cell's outline, an unsolved cell's hatching.
    let (kx0, kx1) = (14, 50);
    let ky = y1 + 40;
    area.draw(&Rectangle::new([(kx0, ky - 9), (kx1, ky + 9)], ratio_color(0.8, top).filled()))?;
    area.draw(&Rectangle::new([(kx0 + 3, ky - 6), (kx1 - 3, ky + 6)], INK.stroke_width(2)))?;
    let ky2 = ky + 30;
    area.draw(&Rectangle::new([(kx0, ky2 - 9), (kx1, ky2 + 9)], FAILED.filled()))?;
    for dx in [0, 12, 24] {
        let line = vec![(kx0 + dx, ky2 + 9), (kx0 + dx + 12, ky2 - 9)];
        area.draw(&PathElement::new(line, RGBColor(120, 120, 120).stroke_width(1)))?;
    }
    let label = |text: &str, y: i32| {
        Text::new(text.to_owned(), (kx1 + 10, y), font(LEGEND).pos(Pos::new(HPos::Left, VPos::Center)))
    };
    area.draw(&label("feasible (outlined)", ky))?;
    area.draw(&label("did not solve (hatched)", ky2))?;
    Ok(())
}

/// The one-axis curve.
fn curve(area: &Area, legend: &Area, report: &SweepReport) -> PlotResult {
    let axis = &report.axes[0];
    let x = span(&edges(axis));
    let y = padded(report.points.iter().filter_map(|p| p.worst_ratio).chain([0.0, 1.0]), true);
    let mut chart = ChartBuilder::on(area)
        .caption("worst limit ratio (max |τ|/effort, |q - mid|/half range)", font(CAPTION))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let desc = axis_desc(axis);
    draw_mesh(&mut chart, (&desc, "worst ratio"), (12, 8), (&ticks_for(&x), &ticks_for(&y)), GRID)?;
    chart.draw_series(DashedLineSeries::new(
        [(x.start, 1.0), (x.end, 1.0)],
        8,
        5,
        TAB_RED.stroke_width(2),
    ))?;
    let solved: Vec<(f64, f64, bool)> = report
        .points
        .iter()
        .filter_map(|p| p.worst_ratio.filter(|r| r.is_finite()).map(|r| (p.values[0], r, p.feasible)))
        .collect();
    chart.draw_series(LineSeries::new(solved.iter().map(|p| (p.0, p.1)), TAB_BLUE.stroke_width(2)))?;
    let failed = report.points.iter().filter(|p| p.error.is_some()).map(|p| p.values[0]);
    draw_feasibility_markers(&mut chart, &solved, 5, failed, &y)?;
    draw_legend(
        legend,
        None,
        &[
            (Key::Line { color: TAB_BLUE, dashed: false, width: 2 }, "worst ratio".into()),
            (Key::Line { color: TAB_RED, dashed: true, width: 2 }, "1.0: a limit reached".into()),
            (Key::Dot(TAB_BLUE), "feasible (filled)".into()),
            (Key::Circle(TAB_ORANGE), "infeasible".into()),
            (Key::Cross(TAB_RED), "did not solve".into()),
        ],
    )
}
