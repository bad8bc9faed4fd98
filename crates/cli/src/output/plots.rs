//! The SVG plots, drawn with `plotters`' SVG backend (text is written as SVG `<text>`, laid
//! out by the viewer: no font file is read, so this works on a machine without fonts):
//!
//! - `top_view.svg`: footprints with their sole polygons, the CoM path, the ZMP of the
//!   complete model and the desired ZMP, axes at equal scale (the paper's Figs. 8, 11b and
//!   13b); the first two steps again, enlarged, when there are more than two.
//! - `com_velocity.svg`: the CoM velocity in the stance-sole frame Sigma0 against time
//!   (Fig. 7), by finite differences of the sampled CoM within each step.
//! - `ground_forces.svg`: the normal force F_z, the tangential force |F_tan| and the friction
//!   limit mu F_z against time (Fig. 9).
//! - `torques.svg`: the joint torques against time: every leg joint, and the upper-body
//!   joints with the largest peaks.
//!
//! A walk (standing to standing) is drawn with its phases: its double supports shaded on
//! the time plots (with dashed lines at every lift-off and touchdown), each foot's F_z
//! beside the total, and a top view with both footprints of every phase and each foot's
//! centre of pressure (from its own wrench and sole pose) beside the ZMP. A periodic gait's
//! plots are as they were.
//!
//! Lines are drawn per step (the exchange is instantaneous: the values jump between the last
//! sample of a step and the first of the next), decimated for drawing to about two points
//! per pixel of the whole series, whatever the sample and step counts, while keeping each
//! bucket's minimum and maximum. A long walk's plots stay small: with more than
//! [`MAX_EXCHANGE_LINES`] exchanges none is drawn, and its top view draws the footprints
//! and ZMP of at most [`MAX_TOP_VIEW_STEPS`] steps (every k-th, said in the caption); a
//! walk with more than [`MAX_SHADED_DOUBLE_SUPPORTS`] double supports has none shaded, and
//! its top view draws at most [`MAX_WALK_FOOTPRINTS`] footprints and each path in one piece
//! when it would break into more than [`MAX_PATH_PIECES`].

use super::OutputError;
use super::feet::{WalkFootprint, cop_world, double_supports, walk_footprints};
use egait_gait::{GaitResult, PhaseSupport, Sample, Side, Stance, WalkReport};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::path::Path;

pub(super) type PlotResult = Result<(), Box<dyn std::error::Error>>;
pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

pub(super) const FONT: &str = "sans-serif";
pub(super) const WIDTH: u32 = 1200;
pub(super) const LEGEND_WIDTH: u32 = 250;
pub(super) const MARGIN: u32 = 14;
pub(super) const X_LABELS: u32 = 48;
pub(super) const Y_LABELS: u32 = 78;

pub(super) const TAB_BLUE: RGBColor = RGBColor(31, 119, 180);
pub(super) const TAB_ORANGE: RGBColor = RGBColor(255, 127, 14);
pub(super) const TAB_GREEN: RGBColor = RGBColor(44, 160, 44);
pub(super) const TAB_RED: RGBColor = RGBColor(214, 39, 40);
const LEFT: RGBColor = RGBColor(47, 111, 223);
const RIGHT: RGBColor = RGBColor(224, 80, 58);
/// The desired-ZMP green, pale, drawn wide under the computed ZMP.
const GREEN_PALE: RGBColor = RGBColor(139, 203, 139);
const BROWN: RGBColor = RGBColor(140, 86, 75);
pub(super) const GREY: RGBColor = RGBColor(140, 140, 140);
/// The shading of a walk's double supports on the time plots.
const DOUBLE_SUPPORT: RGBColor = RGBColor(120, 130, 150);
/// A walk's total normal force, under each foot's.
const TOTAL_GREY: RGBColor = RGBColor(150, 150, 150);
/// Each foot's CoP on a walk's top view: darker than its footprint, dashed.
const LEFT_COP: RGBColor = RGBColor(20, 60, 150);
const RIGHT_COP: RGBColor = RGBColor(196, 110, 0);
pub(super) const INK: RGBColor = RGBColor(30, 30, 30);
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// A curve: one polyline per step (or per run of finite values).
struct Curve {
    label: String,
    color: RGBColor,
    dashed: bool,
    width: u32,
    segments: Vec<Vec<(f64, f64)>>,
}

/// What a legend entry shows.
pub(super) enum Key {
    Line {
        color: RGBColor,
        dashed: bool,
        width: u32,
    },
    Circle(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    Cross(RGBColor),
    Patch(RGBColor),
}

pub(super) fn plot_error(path: &Path) -> impl FnOnce(Box<dyn std::error::Error>) -> OutputError + use<> {
    let path = path.to_owned();
    move |e| OutputError::Plot { path, message: e.to_string() }
}

/// Draws into an SVG of `size` and writes it to `path`.
pub(super) fn write_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(Area) -> PlotResult,
) -> Result<(), OutputError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| plot_error(path)(e.into()))?;
        draw(root.clone()).map_err(plot_error(path))?;
        root.present().map_err(|e| plot_error(path)(e.into()))?;
    }
    super::write_text(path, &svg.replace(DASH_MARK, DASHED))
}

/// The opacity that marks a curve to be dashed by the SVG itself. plotters draws a dashed
/// line as one SVG element per dash, so a long zigzag (a decimated series of many steps)
/// would make a file of tens of thousands of dashes; instead the curve is drawn as one
/// polyline of this opacity, which `write_svg` turns into a `stroke-dasharray`.
const DASH_ALPHA: f64 = 0.999_51;
/// How plotters writes [`DASH_ALPHA`].
const DASH_MARK: &str = "opacity=\"0.99951\"";
/// What it becomes: 7 px dashes, 4 px gaps.
const DASHED: &str = "opacity=\"1\" stroke-dasharray=\"7 4\"";

/// The tick-label format of an axis spanning `range`: enough decimals for ticks about a
/// tenth of the span apart, no trailing zeros, "0" for values that are zero up to rounding
/// (`-2.8e-17`), scientific notation for a tiny span.
pub(super) fn ticks_for(range: &Range<f64>) -> impl Fn(&f64) -> String + use<> {
    let span = (range.end - range.start).abs();
    let decimals =
        if span > 0.0 { (1.0 - (span / 10.0).log10().floor()).clamp(0.0, 8.0) as usize } else { 3 };
    move |v: &f64| {
        if v.abs() <= 1e-9 * span {
            return "0".to_owned();
        }
        if span < 1e-6 {
            return format!("{v:.2e}");
        }
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
        if s == "-0" { "0".to_owned() } else { s.to_owned() }
    }
}

/// Font sizes (plotters' sizes: the SVG gets them divided by 1.24).
pub(super) const TITLE: u32 = 27;
pub(super) const CAPTION: u32 = 20;
pub(super) const AXIS: u32 = 18;
pub(super) const TICKS: u32 = 16;
pub(super) const LEGEND: u32 = 17;

/// A tick label's text.
pub(super) type Ticks<'a> = &'a dyn Fn(&f64) -> String;

/// The bold grid lines of time and trial plots.
pub(super) const GRID: RGBColor = RGBColor(215, 215, 215);
/// The bold grid lines of top views (a shade lighter under the footprints).
const TOP_VIEW_GRID: RGBColor = RGBColor(218, 218, 218);

/// A chart's grid and axes in the house style (light grid lines, `bold` ones, the tick and
/// axis fonts): the axes' descriptions, how many labels on each, and their texts.
pub(super) fn draw_mesh(
    chart: &mut Chart,
    (x_desc, y_desc): (&str, &str),
    (x_labels, y_labels): (usize, usize),
    (x_ticks, y_ticks): (Ticks, Ticks),
    bold: RGBColor,
) -> PlotResult {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(font(TICKS))
        .axis_desc_style(font(AXIS))
        .light_line_style(RGBColor(246, 246, 246))
        .bold_line_style(bold)
        .x_labels(x_labels)
        .y_labels(y_labels)
        .x_label_formatter(x_ticks)
        .y_label_formatter(y_ticks)
        .draw()?;
    Ok(())
}

/// Trials or sweep points as markers: `(x, y, feasible)` filled when feasible, hollow when
/// not, of `radius`; a cross at the foot of the `y` range at each x of `failed` (no value to
/// place it at).
pub(super) fn draw_feasibility_markers(
    chart: &mut Chart,
    points: &[(f64, f64, bool)],
    radius: i32,
    failed: impl Iterator<Item = f64>,
    y: &Range<f64>,
) -> PlotResult {
    chart.draw_series(points.iter().map(|&(x, v, feasible)| {
        if feasible {
            Circle::new((x, v), radius, TAB_BLUE.filled())
        } else {
            Circle::new((x, v), radius, TAB_ORANGE.stroke_width(2))
        }
    }))?;
    let foot = y.start + 0.04 * (y.end - y.start);
    chart.draw_series(failed.map(|x| Cross::new((x, foot), 6, TAB_RED.stroke_width(2))))?;
    Ok(())
}

pub(super) fn font(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&INK)
}

/// The index ranges of the samples of each step (consecutive samples with one step number).
fn step_ranges(samples: &[Sample]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..=samples.len() {
        if k == samples.len() || samples[k].step != samples[start].step {
            out.push(start..k);
            start = k;
        }
    }
    out
}

/// Splits a polyline at non-finite points.
fn finite_runs(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for p in points {
        if p.0.is_finite() && p.1.is_finite() {
            runs.last_mut().unwrap().push(p);
        } else if !runs.last().unwrap().is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Keeps at most about `max` points of a time series: per bucket the first, lowest,
/// highest and last points, in order, so peaks survive.
fn decimate(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let bucket = points.len().div_ceil(max.max(4) / 4).max(1);
    if points.len() <= max || bucket <= 4 {
        return points.to_vec();
    }
    let mut out = Vec::with_capacity(max + 4);
    for chunk in points.chunks(bucket) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let mut keep = [0, lo.min(hi), lo.max(hi), chunk.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for i in keep {
            if i != last {
                out.push(chunk[i]);
                last = i;
            }
        }
    }
    out
}

/// The most points a time series is drawn with, per pixel of plot width, all its steps
/// together: the SVG's size does not grow with the sample count.
const POINTS_PER_PIXEL: usize = 2;

/// A time series, `f` of each sample, decimated for `px` pixels of width to at most about
/// `POINTS_PER_PIXEL * px` points (x 1.5 for the ends of the pieces) whatever the sample
/// count, each bucket keeping its first, lowest, highest and last points so that peaks stay
/// visible. One polyline per step (the exchange is a jump), unless there are more steps than
/// the plot can draw apart: then one polyline for the whole run, whose jumps at the
/// exchanges are vertical strokes. Non-finite values break the line; when they break it too
/// often to draw, they are skipped.
fn time_series(result: &GaitResult, px: u32, f: impl Fn(usize, &Sample) -> f64) -> Vec<Vec<(f64, f64)>> {
    let budget = POINTS_PER_PIXEL * px as usize;
    let max_pieces = budget / 16;
    let samples = &result.samples;
    let steps = step_ranges(samples);
    let whole: Range<usize> = 0..samples.len();
    let pieces = if steps.len() <= max_pieces { steps } else { std::iter::once(whole).collect() };
    let point = |k: usize| (samples[k].t, f(k, &samples[k]));
    let mut runs: Vec<Vec<(f64, f64)>> =
        pieces.iter().flat_map(|r| finite_runs(r.clone().map(point))).collect();
    if runs.len() > max_pieces {
        runs = pieces
            .iter()
            .map(|r| r.clone().map(point).filter(|p| p.0.is_finite() && p.1.is_finite()).collect::<Vec<_>>())
            .filter(|r| !r.is_empty())
            .collect();
    }
    let total = runs.iter().map(Vec::len).sum::<usize>().max(1);
    runs.iter().map(|run| decimate(run, (budget * run.len() / total).max(8))).collect()
}

/// The most support exchanges drawn as dashed lines on a time plot; with more, the lines
/// would fill the plot (and the file), so none are drawn.
const MAX_EXCHANGE_LINES: usize = 60;

/// Whether the support exchanges are drawn on the time plots.
fn exchanges_drawn(result: &GaitResult) -> bool {
    match &result.walk {
        None => step_ranges(&result.samples).len() <= MAX_EXCHANGE_LINES + 1,
        Some(w) => w.phases.len() <= MAX_EXCHANGE_LINES + 1,
    }
}

/// The times of the support exchanges: the start of every step but the first for a
/// periodic gait; for a walk every phase change (a lift-off or a touchdown).
fn exchange_times(result: &GaitResult) -> Vec<f64> {
    match &result.walk {
        None => boundaries(result),
        Some(w) => w.phases.iter().skip(1).map(|p| p.t0).filter(|t| t.is_finite()).collect(),
    }
}

/// The legend entries of what the time plots draw behind the curves: the exchange lines
/// (when drawn) and, for a walk with double supports of finite duration, their shading.
fn phase_keys(result: &GaitResult) -> Vec<(Key, String)> {
    let mut keys = Vec::new();
    if exchanges_drawn(result) {
        let label = if result.walk.is_some() { "lift-off / touchdown" } else { "support exchange" };
        keys.push((Key::Line { color: GREY, dashed: true, width: 1 }, label.into()));
    }
    if !shaded_double_supports(result).is_empty() {
        keys.push((Key::Patch(DOUBLE_SUPPORT), "double support".into()));
    }
    keys
}

/// The most double supports shaded on a time plot: with more, each would be narrower than
/// a pixel or two and together they would only grow the file, so none is shaded.
const MAX_SHADED_DOUBLE_SUPPORTS: usize = 300;

/// The double supports of finite duration shaded on the time plots (none past
/// [`MAX_SHADED_DOUBLE_SUPPORTS`]).
fn shaded_double_supports(result: &GaitResult) -> Vec<(f64, f64)> {
    let mut shaded: Vec<(f64, f64)> =
        double_supports(result).into_iter().filter(|(t0, t1)| t1 > t0).collect();
    if shaded.len() > MAX_SHADED_DOUBLE_SUPPORTS {
        shaded.clear();
    }
    shaded
}

/// A padded range of the finite values in `values`.
pub(super) fn padded(values: impl IntoIterator<Item = f64>, include_zero: bool) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 { 0.06 * span } else { 0.1 * lo.abs().max(1e-3) };
    (lo - pad)..(hi + pad)
}

fn time_range(result: &GaitResult) -> Range<f64> {
    let t0 = result.samples.first().map_or(0.0, |s| s.t);
    let t1 = result.samples.last().map_or(1.0, |s| s.t);
    if t1 > t0 { t0..t1 } else { t0..t0 + 1.0 }
}

/// Start times of every step but the first.
fn boundaries(result: &GaitResult) -> Vec<f64> {
    step_ranges(&result.samples).iter().skip(1).map(|r| result.samples[r.start].t).collect()
}

fn draw_curve(chart: &mut Chart, c: &Curve) -> PlotResult {
    let style = c.color.stroke_width(c.width);
    for seg in &c.segments {
        if c.dashed {
            chart.draw_series(LineSeries::new(
                seg.iter().copied(),
                c.color.mix(DASH_ALPHA).stroke_width(c.width),
            ))?;
        } else {
            chart.draw_series(LineSeries::new(seg.iter().copied(), style))?;
        }
    }
    Ok(())
}

/// A legend in its own strip, entries top to bottom.
pub(super) fn draw_legend(area: &Area, heading: Option<&str>, entries: &[(Key, String)]) -> PlotResult {
    let mut y = 24;
    if let Some(h) = heading {
        area.draw(&Text::new(h.to_owned(), (12, y), font(LEGEND).pos(Pos::new(HPos::Left, VPos::Center))))?;
        y += 26;
    }
    for (key, label) in entries {
        let (x0, x1) = (14, 50);
        match *key {
            Key::Line { color, dashed, width } => {
                let style = color.stroke_width(width);
                if dashed {
                    for s in [x0, x0 + 13, x0 + 26] {
                        area.draw(&PathElement::new(vec![(s, y), ((s + 8).min(x1), y)], style))?;
                    }
                } else {
                    area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?;
                }
            }
            Key::Circle(c) => area.draw(&Circle::new(((x0 + x1) / 2, y), 5, c.stroke_width(2)))?,
            Key::Dot(c) => area.draw(&Circle::new(((x0 + x1) / 2, y), 5, c.filled()))?,
            Key::Cross(c) => area.draw(&Cross::new(((x0 + x1) / 2, y), 5, c.stroke_width(2)))?,
            Key::Patch(c) => {
                area.draw(&Rectangle::new([(x0 + 4, y - 7), (x1 - 4, y + 7)], c.mix(0.18).filled()))?;
                area.draw(&Rectangle::new([(x0 + 4, y - 7), (x1 - 4, y + 7)], c.stroke_width(1)))?;
            }
        }
        area.draw(&Text::new(
            label.clone(),
            (x1 + 10, y),
            font(LEGEND).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        y += 25;
    }
    Ok(())
}

/// One time plot: curves against t with dashed grey lines at the step exchanges (and a
/// walk's double supports shaded).
fn time_panel(
    area: &Area,
    caption: &str,
    y_desc: &str,
    result: &GaitResult,
    curves: &[Curve],
    include_zero: bool,
) -> PlotResult {
    let t = time_range(result);
    let y = padded(curves.iter().flat_map(|c| c.segments.iter().flatten().map(|p| p.1)), include_zero);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, font(CAPTION))
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(t.clone(), y.clone())?;
    draw_mesh(&mut chart, ("t [s]", y_desc), (12, 8), (&ticks_for(&t), &ticks_for(&y)), GRID)?;
    for (t0, t1) in shaded_double_supports(result) {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(t0, y.start), (t1, y.end)],
            DOUBLE_SUPPORT.mix(0.14).filled(),
        )))?;
    }
    let exchanges = if exchanges_drawn(result) { exchange_times(result) } else { Vec::new() };
    for b in exchanges {
        chart.draw_series(DashedLineSeries::new(
            [(b, y.start), (b, y.end)],
            5,
            5,
            GREY.mix(0.6).stroke_width(1),
        ))?;
    }
    if include_zero && y.start < 0.0 && y.end > 0.0 {
        chart.draw_series(LineSeries::new(
            [(t.start, 0.0), (t.end, 0.0)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))?;
    }
    for c in curves {
        draw_curve(&mut chart, c)?;
    }
    Ok(())
}

fn legend_of(curves: &[Curve]) -> Vec<(Key, String)> {
    curves
        .iter()
        .map(|c| (Key::Line { color: c.color, dashed: c.dashed, width: c.width.max(2) }, c.label.clone()))
        .collect()
}

/// Splits `area` into a plot and a legend strip on the right.
pub(super) fn with_legend<'a>(area: &Area<'a>) -> (Area<'a>, Area<'a>) {
    let (w, _) = area.dim_in_pixel();
    area.split_horizontally(w.saturating_sub(LEGEND_WIDTH))
}

// ---------------------------------------------------------------------------------------
// com_velocity.svg

/// Writes `com_velocity.svg`: xdot and ydot in Sigma0 against time (the paper's Fig. 7).
pub fn write_com_velocity(result: &GaitResult, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    let px = WIDTH - LEGEND_WIDTH - Y_LABELS;
    let curve = |c: usize, label: &str, color| Curve {
        label: label.to_owned(),
        color,
        dashed: false,
        width: 2,
        segments: time_series(result, px, |_, s| s.com_state.velocity[c]),
    };
    let xdot = [curve(0, "ẋ (forward)", TAB_BLUE)];
    let ydot = [curve(1, "ẏ (lateral)", TAB_ORANGE)];
    write_svg(path, (WIDTH, 760), |root| {
        let body =
            root.titled(&format!("{spec_name}: CoM velocity in the stance-sole frame Σ0"), font(TITLE))?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let (plot, legend) = with_legend(&top);
        time_panel(&plot, "forward", "ẋ [m/s]", result, &xdot, false)?;
        let mut keys = legend_of(&xdot);
        keys.extend(phase_keys(result));
        draw_legend(&legend, None, &keys)?;
        let (plot, legend) = with_legend(&bottom);
        time_panel(&plot, "lateral", "ẏ [m/s]", result, &ydot, true)?;
        draw_legend(&legend, None, &legend_of(&ydot))?;
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// ground_forces.svg

/// Writes `ground_forces.svg`: F_z with the weight, and |F_tan| with the friction limit
/// mu F_z, against time (the paper's Fig. 9).
pub fn write_ground_forces(result: &GaitResult, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    let mu = result.feasibility.friction;
    let px = WIDTH - LEGEND_WIDTH - Y_LABELS;
    let curve = |label: String, color, dashed, f: &dyn Fn(&Sample) -> f64| Curve {
        label,
        color,
        dashed,
        width: 2,
        segments: time_series(result, px, |_, s| f(s)),
    };
    let weight = result.mass * 9.81;
    let t = time_range(result);
    let walk = result.walk.is_some();
    // A walk's total is drawn wide and grey under each foot's share, in the foot's colour.
    let total = if walk {
        Curve {
            color: TOTAL_GREY,
            width: 4,
            ..curve("normal force F_z (both feet)".into(), TAB_BLUE, false, &|s| s.wrench.normal())
        }
    } else {
        curve("normal force F_z".into(), TAB_BLUE, false, &|s| s.wrench.normal())
    };
    let mut normal = vec![
        total,
        Curve {
            label: format!("weight m g = {weight:.1} N"),
            color: BROWN,
            dashed: true,
            width: 1,
            segments: if weight.is_finite() {
                vec![vec![(t.start, weight), (t.end, weight)]]
            } else {
                vec![]
            },
        },
    ];
    if walk {
        // Each foot's share (zero in the air): the load passing from one foot to the other.
        normal.push(curve("left foot F_z".into(), LEFT, false, &|s| s.foot_wrenches.left.normal()));
        normal.push(curve("right foot F_z".into(), RIGHT, true, &|s| s.foot_wrenches.right.normal()));
    }
    let tangential = [
        curve("tangential |F_tan|".into(), TAB_GREEN, false, &|s| s.wrench.tangential()),
        curve(format!("friction limit μ F_z (μ = {mu})"), TAB_RED, true, &|s| mu * s.wrench.normal()),
    ];
    write_svg(path, (WIDTH, 760), |root| {
        let what = if walk {
            "ground reaction forces (both feet)"
        } else {
            "ground reaction force on the stance foot"
        };
        let body = root.titled(&format!("{spec_name}: {what}"), font(TITLE))?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let (plot, legend) = with_legend(&top);
        time_panel(&plot, "normal", "F_z [N]", result, &normal, true)?;
        let mut keys = legend_of(&normal);
        keys.extend(phase_keys(result));
        draw_legend(&legend, None, &keys)?;
        let (plot, legend) = with_legend(&bottom);
        time_panel(&plot, "tangential, and the friction cone", "force [N]", result, &tangential, true)?;
        draw_legend(&legend, None, &legend_of(&tangential))?;
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// torques.svg

/// How many upper-body joints `torques.svg` shows (those with the largest peaks).
pub const UPPER_BODY_SHOWN: usize = 8;

/// The panels of `torques.svg`, each a caption and joints in URDF order: the left leg, the
/// right leg (the leg joints and their sides as the solver reports them, from the task
/// coordinates and the mirror E), then the other joints with the largest peaks (at most
/// [`UPPER_BODY_SHOWN`]).
pub fn torque_panels(result: &GaitResult) -> Vec<(String, Vec<usize>)> {
    let n = result.joint_names.len();
    let peak: Vec<f64> = (0..n)
        .map(|j| {
            result
                .samples
                .iter()
                .filter_map(|s| s.tau.get(j))
                .map(|v| v.abs())
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max)
        })
        .collect();
    let sides = &result.joint_sides;
    let leg_on =
        |side: Side| -> Vec<usize> { (0..n).filter(|&j| sides[j].leg && sides[j].side == side).collect() };
    let mut panels = Vec::new();
    for (name, side) in [("left", Side::Left), ("right", Side::Right)] {
        let joints = leg_on(side);
        if !joints.is_empty() {
            panels.push((format!("{name} leg ({} joints)", joints.len()), joints));
        }
    }
    let mut rest: Vec<usize> = (0..n).filter(|&j| !sides[j].leg).collect();
    let total = rest.len();
    rest.sort_by(|&a, &b| peak[b].total_cmp(&peak[a]));
    rest.truncate(UPPER_BODY_SHOWN);
    rest.sort_unstable();
    if !rest.is_empty() {
        let caption = if rest.len() < total {
            format!("upper body: the {} largest of {total} joints (right dashed)", rest.len())
        } else {
            format!("upper body ({total} joints, right dashed)")
        };
        panels.push((caption, rest));
    }
    panels
}

/// Curves for joints, coloured by joint kind (a joint and its mirror twin share a colour);
/// the right one dashed when `dash_right`.
fn joint_curves(
    result: &GaitResult,
    joints: &[usize],
    kinds: &mut Vec<usize>,
    dash_right: bool,
    px: u32,
) -> Vec<Curve> {
    joints
        .iter()
        .map(|&j| {
            let side = result.joint_sides[j];
            let kind = j.min(side.twin);
            let colour = match kinds.iter().position(|&k| k == kind) {
                Some(i) => i,
                None => {
                    kinds.push(kind);
                    kinds.len() - 1
                }
            };
            Curve {
                label: result.joint_names[j].clone(),
                color: PALETTE[colour % PALETTE.len()],
                dashed: dash_right && side.side == Side::Right,
                width: 2,
                segments: time_series(result, px, |_, s| s.tau[j]),
            }
        })
        .collect()
}

/// Writes `torques.svg`: joint torques against time, a panel per leg and one for the
/// busiest upper-body joints, each with its legend (one colour per joint kind).
pub fn write_torques(result: &GaitResult, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    let n = result.joint_names.len();
    if let Some((k, _)) = result.samples.iter().enumerate().find(|(_, s)| s.tau.len() != n) {
        return Err(OutputError::Inconsistent {
            path: path.to_owned(),
            message: format!(
                "sample {k} has {} torques, expected {n} (one per joint)",
                result.samples[k].tau.len()
            ),
        });
    }
    let panels = torque_panels(result);
    let px = WIDTH - LEGEND_WIDTH - Y_LABELS;
    let mut kinds = Vec::new();
    let last = panels.len().saturating_sub(1);
    let curves: Vec<Vec<Curve>> = panels
        .iter()
        .enumerate()
        .map(|(i, (caption, joints))| {
            let upper = i == last && caption.starts_with("upper");
            joint_curves(result, joints, &mut kinds, upper, px)
        })
        .collect();
    let heights: Vec<u32> = panels.iter().map(|(_, j)| (j.len() as u32 * 25 + 70).max(320)).collect();
    write_svg(path, (WIDTH, 48 + heights.iter().sum::<u32>()), |root| {
        let mut area = root.titled(&format!("{spec_name}: joint torques (inverse dynamics)"), font(TITLE))?;
        for (((caption, _), curves), h) in panels.iter().zip(&curves).zip(&heights) {
            let (panel, rest) = area.split_vertically(*h);
            let (plot, legend) = with_legend(&panel);
            time_panel(&plot, caption, "τ [N m]", result, curves, true)?;
            draw_legend(&legend, None, &legend_of(curves))?;
            area = rest;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// top_view.svg

/// The box holding the footprints of `steps` and the CoM and ZMP paths of their samples.
fn extent(result: &GaitResult, steps: Range<usize>) -> (Range<f64>, Range<f64>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for f in result.footprints.iter().filter(|f| steps.contains(&f.step)) {
        for p in &f.polygon {
            xs.push(p[0]);
            ys.push(p[1]);
        }
    }
    for s in result.samples.iter().filter(|s| steps.contains(&s.step)) {
        for p in [[s.com[0], s.com[1]], s.zmp, s.zmp_desired] {
            xs.push(p[0]);
            ys.push(p[1]);
        }
    }
    let span = |v: &[f64]| {
        let lo = v.iter().copied().filter(|x| x.is_finite()).fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().filter(|x| x.is_finite()).fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() { (lo - 0.04)..(hi + 0.04) } else { -0.5..0.5 }
    };
    (span(&xs), span(&ys))
}

/// Height in pixels of a top-view panel for a data box, the plot being `plot_w` pixels wide.
fn panel_height(x: &Range<f64>, y: &Range<f64>, plot_w: u32) -> u32 {
    let plot_h = plot_w as f64 * (y.end - y.start) / (x.end - x.start);
    (plot_h.clamp(170.0, 560.0) as u32) + 2 * MARGIN + X_LABELS + 30
}

/// Ranges that contain `x` and `y` and give both axes the same scale on `area`.
fn equal_scale(
    area: &Area,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<(Range<f64>, Range<f64>), Box<dyn std::error::Error>> {
    let probe = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let (pw, ph) = probe.plotting_area().dim_in_pixel();
    let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
    let scale = (pw / (x.end - x.start)).min(ph / (y.end - y.start));
    let (cx, cy) = ((x.start + x.end) / 2.0, (y.start + y.end) / 2.0);
    let (hx, hy) = (pw / scale / 2.0, ph / scale / 2.0);
    Ok(((cx - hx)..(cx + hx), (cy - hy)..(cy + hy)))
}

/// The most steps whose footprints and ZMP paths a top-view panel draws; a longer walk has
/// every k-th step drawn (the caption says which), the CoM path whole.
const MAX_TOP_VIEW_STEPS: usize = 100;

/// The stride between the steps a top-view panel draws, for a walk of `n_steps`.
fn top_view_stride(n_steps: usize) -> usize {
    n_steps.div_ceil(MAX_TOP_VIEW_STEPS).max(1)
}

/// A point budget shared among paths in proportion to their lengths (at least 16 each).
fn shares(budget: usize, runs: &[Vec<(f64, f64)>]) -> Vec<usize> {
    let total = runs.iter().map(Vec::len).sum::<usize>().max(1);
    runs.iter().map(|r| (budget * r.len() / total).max(16)).collect()
}

/// A top view's chart and the spans it shows.
type TopView<'a, 'b> = (Chart<'a, 'b>, Range<f64>, Range<f64>);

/// A top view's chart on `area`: the spans `x`, `y` widened to equal scale, with the world
/// axes' mesh; returns the chart and the spans it shows.
fn top_view_chart<'a, 'b>(
    area: &'a Area<'b>,
    x: Range<f64>,
    y: Range<f64>,
) -> Result<TopView<'a, 'b>, Box<dyn std::error::Error>> {
    let (x, y) = equal_scale(area, x, y)?;
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    draw_mesh(
        &mut chart,
        ("x [m] (world)", "y [m]"),
        (14, 10),
        (&ticks_for(&x), &ticks_for(&y)),
        TOP_VIEW_GRID,
    )?;
    Ok((chart, x, y))
}

/// One top-view panel: the footprints and ZMP paths of `steps` (every `stride`-th one) and
/// the CoM path of all of them, at equal scale.
fn top_panel(
    area: &Area,
    caption: &str,
    result: &GaitResult,
    steps: Range<usize>,
    stride: usize,
) -> PlotResult {
    let drawn = |step: usize| step >= steps.start && (step - steps.start).is_multiple_of(stride);
    let (x, y) = extent(result, steps.clone());
    let area = area.titled(caption, font(CAPTION))?;
    let (mut chart, x, y) = top_view_chart(&area, x, y)?;
    let inside = |p: &[f64; 2]| x.contains(&p[0]) && y.contains(&p[1]);
    // `steps` ends before `steps.end`: the footprint of step `steps.end` is the one after the
    // last drawn step (where that step lands), and no further one.
    let footprint_drawn = |step: usize| step <= steps.end && drawn(step);
    for f in result
        .footprints
        .iter()
        .filter(|f| footprint_drawn(f.step) && f.polygon.iter().all(inside) && !f.polygon.is_empty())
    {
        let c = if f.stance == egait_gait::Stance::Left { LEFT } else { RIGHT };
        let pts: Vec<(f64, f64)> = f.polygon.iter().map(|p| (p[0], p[1])).collect();
        chart.draw_series(std::iter::once(Polygon::new(pts.clone(), c.mix(0.13).filled())))?;
        let mut closed = pts;
        closed.push(closed[0]);
        chart.draw_series(LineSeries::new(closed, c.stroke_width(1)))?;
        let origin = (f.sole.x, f.sole.y);
        chart.draw_series(std::iter::once(Cross::new(origin, 4, c.stroke_width(1))))?;
        // The step number beside the sole, on its outer side.
        let (lo, hi) = f
            .polygon
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
        let (at, v) = if f.stance == egait_gait::Stance::Left { (hi, VPos::Bottom) } else { (lo, VPos::Top) };
        chart.draw_series(std::iter::once(Text::new(
            format!("{}", f.step),
            (f.sole.x, at),
            (FONT, 14).into_font().color(&c).pos(Pos::new(HPos::Center, v)),
        )))?;
    }
    let (plot_w, _) = chart.plotting_area().dim_in_pixel();
    let budget = 4 * plot_w as usize;
    let ranges: Vec<Range<usize>> = step_ranges(&result.samples)
        .into_iter()
        .filter(|r| {
            let step = result.samples[r.start].step;
            steps.contains(&step) && drawn(step)
        })
        .collect();
    let step_budget = (budget / ranges.len().max(1)).max(16);
    // Desired ZMP under the computed one, per step.
    for r in ranges {
        let step = &result.samples[r.clone()];
        for run in finite_runs(step.iter().map(|s| (s.zmp_desired[0], s.zmp_desired[1]))) {
            // A dot too: a constant desired ZMP is a path of zero length.
            chart.draw_series(std::iter::once(Circle::new(run[0], 3, GREEN_PALE.filled())))?;
            chart
                .draw_series(LineSeries::new(decimate_path(&run, step_budget), GREEN_PALE.stroke_width(5)))?;
        }
        for run in finite_runs(step.iter().map(|s| (s.zmp[0], s.zmp[1]))) {
            chart.draw_series(LineSeries::new(decimate_path(&run, step_budget), TAB_RED.stroke_width(1)))?;
        }
        let (first, last) = (&step[0], &step[step.len() - 1]);
        if first.zmp.iter().all(|v| v.is_finite()) {
            chart.draw_series(std::iter::once(Circle::new(
                (first.zmp[0], first.zmp[1]),
                5,
                TAB_RED.stroke_width(1),
            )))?;
        }
        if last.zmp.iter().all(|v| v.is_finite()) {
            chart.draw_series(std::iter::once(Cross::new(
                (last.zmp[0], last.zmp[1]),
                5,
                TAB_RED.stroke_width(1),
            )))?;
        }
    }
    let com = result.samples.iter().filter(|s| steps.contains(&s.step)).map(|s| (s.com[0], s.com[1]));
    let runs = finite_runs(com);
    for (run, max) in runs.iter().zip(shares(budget, &runs)) {
        chart.draw_series(LineSeries::new(decimate_path(run, max), TAB_BLUE.stroke_width(2)))?;
    }
    Ok(())
}

/// Keeps every k-th point of a path (and its last) so that it has at most about `max`.
fn decimate_path(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let k = points.len().div_ceil(max.max(2)).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(k).copied().collect();
    if !(points.len() - 1).is_multiple_of(k) {
        out.push(points[points.len() - 1]);
    }
    out
}

/// Writes `top_view.svg`: footprints and sole polygons, CoM path, ZMP and desired ZMP seen
/// from above at equal scale, the whole walk and, when it has more than two steps, its
/// first two steps enlarged (the paper's Figs. 8, 11b, 13b).
pub fn write_top_view(result: &GaitResult, spec_name: &str, path: &Path) -> Result<(), OutputError> {
    if let Some(walk) = &result.walk {
        return write_walk_top_view(result, walk, spec_name, path);
    }
    let n_steps = result.samples.last().map_or(0, |s| s.step + 1).max(result.footprints.len());
    let plot_w = WIDTH - LEGEND_WIDTH - Y_LABELS - 2 * MARGIN;
    let (x, y) = extent(result, 0..usize::MAX);
    let h_all = panel_height(&x, &y, plot_w);
    let zoom = n_steps > 2;
    let h_zoom = if zoom {
        let (x, y) = extent(result, 0..2);
        panel_height(&x, &y, plot_w)
    } else {
        0
    };
    let keys = [
        (Key::Patch(LEFT), "left footprint".to_owned()),
        (Key::Patch(RIGHT), "right footprint".to_owned()),
        (Key::Cross(GREY), "sole origin, step number".to_owned()),
        (Key::Line { color: TAB_BLUE, dashed: false, width: 2 }, "CoM".to_owned()),
        (Key::Line { color: GREEN_PALE, dashed: false, width: 5 }, "ZMP desired".to_owned()),
        (Key::Line { color: TAB_RED, dashed: false, width: 1 }, "ZMP (complete model)".to_owned()),
        (Key::Circle(TAB_RED), "ZMP at a step's start".to_owned()),
        (Key::Cross(TAB_RED), "ZMP at a step's end".to_owned()),
    ];
    write_svg(path, (WIDTH, 48 + h_all + h_zoom), |root| {
        let body = root.titled(&format!("{spec_name}: top view (equal axes)"), font(TITLE))?;
        let (left, legend) = with_legend(&body);
        draw_legend(&legend, None, &keys)?;
        let (all, rest) = left.split_vertically(h_all);
        let stride = top_view_stride(n_steps);
        let caption = if stride > 1 {
            format!("the whole walk: {n_steps} steps (footprints and ZMP of every {stride}th step)")
        } else {
            format!("the whole walk: {n_steps} steps")
        };
        top_panel(&all, &caption, result, 0..usize::MAX, stride)?;
        if zoom {
            top_panel(&rest, "the first two steps", result, 0..2, 1)?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------
// top_view.svg of a walk

/// The most footprints a walk's top-view panel draws; a longer walk has every k-th drawn
/// (the caption says so), its paths whole.
const MAX_WALK_FOOTPRINTS: usize = 2 * MAX_TOP_VIEW_STEPS;

/// The most pieces a path of a walk's top view is drawn in: a longer walk's path (a
/// thousand steps whose ZMP jumps at every instantaneous exchange) is drawn as one polyline,
/// its jumps as straight strokes, so that the file stays small.
const MAX_PATH_PIECES: usize = 120;

/// The samples of `window` (times), each path broken where it jumps (both ends of an
/// instantaneous exchange are samples at one time, with two values) and at non-finite
/// points; in one piece when it would have more than [`MAX_PATH_PIECES`].
fn walk_runs(
    result: &GaitResult,
    window: &Range<f64>,
    f: impl Fn(&Sample) -> Option<[f64; 2]>,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut last_t = f64::NAN;
    for s in result.samples.iter().filter(|s| s.t >= window.start && s.t <= window.end) {
        let point = f(s).filter(|p| p[0].is_finite() && p[1].is_finite());
        let repeated = s.t == last_t;
        last_t = s.t;
        match point {
            Some(p) => {
                let run = runs.last_mut().unwrap();
                let jump = repeated && run.last().is_some_and(|&q| q != (p[0], p[1]));
                if jump {
                    runs.push(Vec::new());
                }
                runs.last_mut().unwrap().push((p[0], p[1]));
            }
            None if !runs.last().unwrap().is_empty() => runs.push(Vec::new()),
            None => {}
        }
    }
    runs.retain(|r| !r.is_empty());
    if runs.len() > MAX_PATH_PIECES {
        runs = vec![runs.concat()];
    }
    runs
}

/// The box holding `footprints` and the CoM and ZMP paths of the samples in `window`.
fn walk_extent(
    result: &GaitResult,
    footprints: &[&WalkFootprint],
    window: &Range<f64>,
) -> (Range<f64>, Range<f64>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for p in footprints.iter().flat_map(|f| &f.polygon) {
        xs.push(p[0]);
        ys.push(p[1]);
    }
    for s in result.samples.iter().filter(|s| s.t >= window.start && s.t <= window.end) {
        for p in [[s.com[0], s.com[1]], s.zmp, s.zmp_desired] {
            xs.push(p[0]);
            ys.push(p[1]);
        }
    }
    let span = |v: &[f64]| {
        let lo = v.iter().copied().filter(|x| x.is_finite()).fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().filter(|x| x.is_finite()).fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() { (lo - 0.04)..(hi + 0.04) } else { -0.5..0.5 }
    };
    (span(&xs), span(&ys))
}

/// The footprints of `numbered`, without their numbers.
fn shown<'a>(numbered: &[(usize, &'a WalkFootprint)]) -> Vec<&'a WalkFootprint> {
    numbered.iter().map(|(_, f)| *f).collect()
}

/// The footprints of a walk standing during `window`, numbered in the order they are first
/// stood on, every `stride`-th.
fn footprints_in<'a>(
    all: &'a [WalkFootprint],
    window: &Range<f64>,
    stride: usize,
) -> Vec<(usize, &'a WalkFootprint)> {
    all.iter()
        .enumerate()
        .filter(|(i, f)| i.is_multiple_of(stride) && f.t_on <= window.end && f.t_off >= window.start)
        .collect()
}

/// One top-view panel of a walk: the footprints standing during `window` (both feet of
/// every phase), the desired and computed ZMP, each foot's CoP and the CoM path of its
/// samples, at equal scale.
fn walk_top_panel(
    area: &Area,
    caption: &str,
    result: &GaitResult,
    footprints: &[(usize, &WalkFootprint)],
    window: Range<f64>,
) -> PlotResult {
    let (x, y) = walk_extent(result, &shown(footprints), &window);
    let area = area.titled(caption, font(CAPTION))?;
    let (mut chart, _, _) = top_view_chart(&area, x, y)?;
    let finite = |f: &WalkFootprint| {
        f.polygon.len() >= 3
            && f.polygon.iter().flatten().chain([&f.sole.x, &f.sole.y]).all(|v| v.is_finite())
    };
    for (number, f) in footprints.iter().filter(|(_, f)| finite(f)) {
        let c = if f.foot == Stance::Left { LEFT } else { RIGHT };
        let pts: Vec<(f64, f64)> = f.polygon.iter().map(|p| (p[0], p[1])).collect();
        chart.draw_series(std::iter::once(Polygon::new(pts.clone(), c.mix(0.13).filled())))?;
        let mut closed = pts;
        closed.push(closed[0]);
        chart.draw_series(LineSeries::new(closed, c.stroke_width(1)))?;
        chart.draw_series(std::iter::once(Cross::new((f.sole.x, f.sole.y), 4, c.stroke_width(1))))?;
        // The footstep number beside the sole, on its outer side.
        let (lo, hi) = f
            .polygon
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
        let (at, v) = if f.foot == Stance::Left { (hi, VPos::Bottom) } else { (lo, VPos::Top) };
        chart.draw_series(std::iter::once(Text::new(
            format!("{number}"),
            (f.sole.x, at),
            (FONT, 14).into_font().color(&c).pos(Pos::new(HPos::Center, v)),
        )))?;
    }
    let (plot_w, _) = chart.plotting_area().dim_in_pixel();
    let budget = 4 * plot_w as usize;
    let desired = walk_runs(result, &window, |s| Some(s.zmp_desired));
    for (run, max) in desired.iter().zip(shares(budget, &desired)) {
        // A dot too: a constant desired ZMP (standing) is a path of zero length.
        chart.draw_series(std::iter::once(Circle::new(run[0], 3, GREEN_PALE.filled())))?;
        chart.draw_series(LineSeries::new(decimate_path(run, max), GREEN_PALE.stroke_width(5)))?;
    }
    let zmp = walk_runs(result, &window, |s| Some(s.zmp));
    for (run, max) in zmp.iter().zip(shares(budget, &zmp)) {
        chart.draw_series(LineSeries::new(decimate_path(run, max), TAB_RED.stroke_width(1)))?;
    }
    for (foot, color) in [(Stance::Left, LEFT_COP), (Stance::Right, RIGHT_COP)] {
        let cop = walk_runs(result, &window, |s| cop_world(s, foot));
        for (run, max) in cop.iter().zip(shares(budget, &cop)) {
            chart.draw_series(std::iter::once(Circle::new(run[0], 2, color.filled())))?;
            chart.draw_series(LineSeries::new(
                decimate_path(run, max),
                color.mix(DASH_ALPHA).stroke_width(2),
            ))?;
        }
    }
    let com = walk_runs(result, &window, |s| Some([s.com[0], s.com[1]]));
    for (run, max) in com.iter().zip(shares(budget, &com)) {
        chart.draw_series(LineSeries::new(decimate_path(run, max), TAB_BLUE.stroke_width(2)))?;
    }
    let (first, last) = (result.samples.first(), result.samples.last());
    for (s, start) in [(first, true), (last, false)] {
        let Some(s) = s.filter(|s| s.t >= window.start && s.t <= window.end) else { continue };
        let p = (s.com[0], s.com[1]);
        if !(p.0.is_finite() && p.1.is_finite()) {
            continue;
        }
        if start {
            chart.draw_series(std::iter::once(Circle::new(p, 6, TAB_BLUE.stroke_width(2))))?;
        } else {
            chart.draw_series(std::iter::once(Cross::new(p, 6, TAB_BLUE.stroke_width(2))))?;
        }
    }
    Ok(())
}

/// The time window of the start of a walk: standing, then its first two steps and the
/// double support after them (the whole walk when it has at most two steps).
fn walk_start_window(walk: &WalkReport) -> Range<f64> {
    let t0 = walk.phases.first().map_or(0.0, |p| p.t0);
    let singles: Vec<usize> = walk
        .phases
        .iter()
        .enumerate()
        .filter(|(_, p)| matches!(p.support, PhaseSupport::Single(_)))
        .map(|(i, _)| i)
        .collect();
    let end = match singles.get(1) {
        Some(&i) => {
            let next = walk.phases.get(i + 1).filter(|p| p.support == PhaseSupport::Double);
            next.unwrap_or(&walk.phases[i]).t1
        }
        None => walk.phases.last().map_or(t0, |p| p.t1),
    };
    t0..end
}

/// Writes the `top_view.svg` of a walk: both footprints of every phase with their sole
/// polygons, the CoM path, the desired and computed ZMP and each foot's CoP, seen from above
/// at equal scale; the whole walk and, when it has more than two steps, its start (standing,
/// the first two steps) enlarged.
fn write_walk_top_view(
    result: &GaitResult,
    walk: &WalkReport,
    spec_name: &str,
    path: &Path,
) -> Result<(), OutputError> {
    let n_steps = walk.phases.iter().filter(|p| matches!(p.support, PhaseSupport::Single(_))).count();
    let footprints = walk_footprints(result, walk);
    let all = time_range(result);
    let all = all.start.min(walk.phases.first().map_or(all.start, |p| p.t0))
        ..all.end.max(walk.phases.last().map_or(all.end, |p| p.t1));
    let stride = footprints.len().div_ceil(MAX_WALK_FOOTPRINTS).max(1);
    let whole = footprints_in(&footprints, &all, stride);
    let zoom = n_steps > 2;
    let start = walk_start_window(walk);
    let first = footprints_in(&footprints, &start, 1);
    let plot_w = WIDTH - LEGEND_WIDTH - Y_LABELS - 2 * MARGIN;
    let (x, y) = walk_extent(result, &shown(&whole), &all);
    let h_all = panel_height(&x, &y, plot_w);
    let h_zoom = if zoom {
        let (x, y) = walk_extent(result, &shown(&first), &start);
        panel_height(&x, &y, plot_w)
    } else {
        0
    };
    let keys = [
        (Key::Patch(LEFT), "left footprint".to_owned()),
        (Key::Patch(RIGHT), "right footprint".to_owned()),
        (Key::Cross(GREY), "sole origin, footstep number".to_owned()),
        (Key::Line { color: TAB_BLUE, dashed: false, width: 2 }, "CoM".to_owned()),
        (Key::Circle(TAB_BLUE), "CoM standing at the start".to_owned()),
        (Key::Cross(TAB_BLUE), "CoM standing at the end".to_owned()),
        (Key::Line { color: GREEN_PALE, dashed: false, width: 5 }, "ZMP desired".to_owned()),
        (Key::Line { color: TAB_RED, dashed: false, width: 1 }, "ZMP (complete model)".to_owned()),
        (Key::Line { color: LEFT_COP, dashed: true, width: 2 }, "left foot CoP".to_owned()),
        (Key::Line { color: RIGHT_COP, dashed: true, width: 2 }, "right foot CoP".to_owned()),
    ];
    write_svg(path, (WIDTH, 48 + h_all + h_zoom), |root| {
        let body = root.titled(&format!("{spec_name}: top view (equal axes)"), font(TITLE))?;
        let (left, legend) = with_legend(&body);
        draw_legend(&legend, None, &keys)?;
        let (top, rest) = left.split_vertically(h_all);
        let phases = walk.phases.len();
        let caption = if stride > 1 {
            format!(
                "the whole walk, standing to standing: {n_steps} steps, {phases} phases (every {stride}th footprint)"
            )
        } else {
            format!("the whole walk, standing to standing: {n_steps} steps, {phases} phases")
        };
        walk_top_panel(&top, &caption, result, &whole, all.clone())?;
        if zoom {
            walk_top_panel(&rest, "the start: standing, the first two steps", result, &first, start.clone())?;
        }
        Ok(())
    })
}
