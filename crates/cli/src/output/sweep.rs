//! The files of `egait sweep`, written into the output folder as `egait run` writes its own
//! (a staging folder swapped into place once complete: [`super::folder`]):
//!
//! - `sweep.csv`: one header row, then one row per point, the first axis outer. Columns: the
//!   axes' values, headed by their places (`length`, `duration`...), then `converged` (the
//!   gait solved), `feasible` (solved and every constraint met), `worst_ratio` (the largest
//!   of every joint's max |tau| / effort and |q - mid-range| / half its range: <= 1 within
//!   every limit), `worst_limit` (`effort <joint>` or `position <joint>`), `speed` \[m/s\],
//!   `zmp_depth` (the ZMP's smallest depth inside the sole \[m\]), `max_effort_ratio`,
//!   `worst_constraint` and `worst_margin` (the constraint with the smallest dimensionless
//!   margin, < 0: violated), `error` (why the gait did not solve). A point that did not
//!   solve has empty cells for its figures. Numbers are Rust's shortest round-trip form,
//!   text cells are quoted when they hold a comma, a quote or a line break.
//! - `sweep.svg`: [`super::sweep_plot`].
//! - `summary.json`:
//!
//! ```text
//! { "spec", "robot": {"name", "dof", "mass"},
//!   "axes": [{"place", "unit", "values": [...]}, ...],
//!   "points", "feasible", "failed", "seconds",
//!   "fastest_feasible": {"values": [...], "speed", "worst_ratio", "worst_limit"} | null }
//! ```

use super::summary::{Num, Robot, json_text};
use super::{FileSink, OutputError, OutputFolder, names, sweep_plot, write_text};
use egait_gait::optimize::{ConstraintMargin, SweepPoint, SweepReport};
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The robot a sweep ran on, for its summary.
#[derive(Clone, Copy, Debug)]
pub struct SweepRobot<'a> {
    /// Its name.
    pub name: &'a str,
    /// Its joints.
    pub dof: usize,
    /// Its mass \[kg\].
    pub mass: f64,
}

/// Writes the sweep's files into the staging folder of `folder`, then puts it in place;
/// returns the paths of the files written (inside the output folder). On any error the
/// staging folder is removed and the previous output is left as it was.
pub fn write_sweep_into(
    folder: OutputFolder,
    report: &SweepReport,
    robot: SweepRobot,
) -> Result<Vec<PathBuf>, OutputError> {
    let dir = folder.staging().to_owned();
    let name = folder.spec_name().to_owned();
    let written = [names::SWEEP_CSV, names::SWEEP_SVG, names::SUMMARY];
    let write = || -> Result<(), OutputError> {
        write_sweep_csv(report, &dir.join(names::SWEEP_CSV))?;
        sweep_plot::write_sweep_plot(report, &name, &dir.join(names::SWEEP_SVG))?;
        write_sweep_summary(report, &name, robot, &dir.join(names::SUMMARY))
    };
    write().map_err(|e| e.relocated(folder.staging(), folder.path()))?;
    super::commit(folder, &written)
}

/// The constraint with the smallest margin.
pub fn worst_constraint(point: &SweepPoint) -> Option<&ConstraintMargin> {
    point.margins.iter().min_by(|a, b| a.margin.total_cmp(&b.margin))
}

/// The point's largest max |tau| / effort over the joints.
pub fn max_effort_ratio(point: &SweepPoint) -> Option<f64> {
    let m = point.measures.as_ref()?;
    m.effort_ratio.iter().flatten().copied().reduce(f64::max)
}

/// The sweep's CSV text.
pub fn sweep_csv(report: &SweepReport) -> String {
    let mut s = String::new();
    let mut header: Vec<String> = report.axes.iter().map(|a| a.place.to_string()).collect();
    header.extend(
        [
            "converged",
            "feasible",
            "worst_ratio",
            "worst_limit",
            "speed",
            "zmp_depth",
            "max_effort_ratio",
            "worst_constraint",
            "worst_margin",
            "error",
        ]
        .map(str::to_owned),
    );
    let _ = writeln!(s, "{}", header.iter().map(|h| text_cell(h)).collect::<Vec<_>>().join(","));
    let number = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for p in &report.points {
        let worst = worst_constraint(p);
        let mut cells: Vec<String> = p.values.iter().map(|v| v.to_string()).collect();
        let solved = p.error.is_none();
        cells.push(solved.to_string());
        cells.push(p.feasible.to_string());
        cells.push(number(p.worst_ratio));
        cells.push(text_cell(&p.worst_limit));
        cells.push(number(solved.then_some(p.speed)));
        cells.push(number(p.measures.as_ref().map(|m| m.zmp_depth)));
        cells.push(number(max_effort_ratio(p)));
        cells.push(text_cell(worst.map_or("", |c| c.name.as_str())));
        cells.push(number(worst.map(|c| c.margin)));
        cells.push(text_cell(p.error.as_deref().unwrap_or("")));
        let _ = writeln!(s, "{}", cells.join(","));
    }
    s
}

/// A text cell, quoted (RFC 4180) when it needs to be.
fn text_cell(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// Writes `sweep.csv` at `path`.
pub fn write_sweep_csv(report: &SweepReport, path: &Path) -> Result<(), OutputError> {
    let mut sink = FileSink::create(path)?;
    sink.writer().write_all(sweep_csv(report).as_bytes()).map_err(sink.error())?;
    sink.finish()
}

#[derive(Serialize)]
struct Summary<'a> {
    spec: &'a str,
    robot: Robot<'a>,
    axes: Vec<Axis>,
    points: usize,
    feasible: usize,
    failed: usize,
    seconds: Num,
    fastest_feasible: Option<Fastest<'a>>,
}

#[derive(Serialize)]
struct Axis {
    place: String,
    unit: &'static str,
    values: Vec<Num>,
}

#[derive(Serialize)]
struct Fastest<'a> {
    values: Vec<Num>,
    speed: Num,
    worst_ratio: Option<Num>,
    worst_limit: &'a str,
}

/// The feasible point of the highest speed (the first of equals).
pub fn fastest_feasible(report: &SweepReport) -> Option<&SweepPoint> {
    report.points.iter().filter(|p| p.feasible).reduce(|a, b| if b.speed > a.speed { b } else { a })
}

/// The sweep's summary as JSON text.
pub fn sweep_summary_json(
    report: &SweepReport,
    spec_name: &str,
    robot: SweepRobot,
) -> Result<String, serde_json::Error> {
    let summary = Summary {
        spec: spec_name,
        robot: Robot { name: robot.name, dof: robot.dof, mass: Num(robot.mass) },
        axes: report
            .axes
            .iter()
            .map(|a| Axis {
                place: a.place.to_string(),
                unit: a.place.unit(),
                values: a.values.iter().copied().map(Num).collect(),
            })
            .collect(),
        points: report.points.len(),
        feasible: report.points.iter().filter(|p| p.feasible).count(),
        failed: report.points.iter().filter(|p| p.error.is_some()).count(),
        seconds: Num(report.seconds),
        fastest_feasible: fastest_feasible(report).map(|p| Fastest {
            values: p.values.iter().copied().map(Num).collect(),
            speed: Num(p.speed),
            worst_ratio: p.worst_ratio.map(Num),
            worst_limit: &p.worst_limit,
        }),
    };
    json_text(&summary)
}

fn write_sweep_summary(
    report: &SweepReport,
    spec_name: &str,
    robot: SweepRobot,
    path: &Path,
) -> Result<(), OutputError> {
    let text = sweep_summary_json(report, spec_name, robot)
        .map_err(|source| OutputError::Json { path: path.to_owned(), source })?;
    write_text(path, &text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_gait::optimize::{Place, SweepAxis};

    /// A point that did not solve has empty figures and its error, quoted when it must be;
    /// a solved one has every figure.
    #[test]
    fn a_failed_point_has_empty_figures_and_its_quoted_error() {
        let solved = SweepPoint {
            values: vec![0.1],
            error: None,
            worst_ratio: Some(0.75),
            worst_limit: "effort LKneePitch".into(),
            margins: vec![
                ConstraintMargin { name: "zmp_margin".into(), value: 0.03, bound: 0.02, margin: 1.0 },
                ConstraintMargin { name: "effort LKneePitch".into(), value: 0.75, bound: 1.0, margin: 0.25 },
            ],
            feasible: true,
            speed: 0.2,
            measures: Some(egait_gait::optimize::Measures {
                effort_ratio: vec![Some(0.5), None, Some(0.75)],
                position_margin: vec![Some(0.1), None, None],
                rms_torque: 3.0,
                energy_per_metre: 40.0,
                speed: 0.2,
                zmp_depth: 0.03,
                friction_ratio: 0.3,
                fz_min: 390.0,
                swing_min_height: 0.0,
            }),
        };
        let failed = SweepPoint::failed(vec![0.2], "no orbit, \"diverged\"".into());
        let report = SweepReport {
            axes: vec![SweepAxis { place: Place::Length, values: vec![0.1, 0.2] }],
            points: vec![solved, failed],
            seconds: 1.0,
        };
        assert_eq!(
            sweep_csv(&report),
            "length,converged,feasible,worst_ratio,worst_limit,speed,zmp_depth,max_effort_ratio,\
             worst_constraint,worst_margin,error\n\
             0.1,true,true,0.75,effort LKneePitch,0.2,0.03,0.75,effort LKneePitch,0.25,\n\
             0.2,false,false,,,,,,,,\"no orbit, \"\"diverged\"\"\"\n"
        );
        assert_eq!(fastest_feasible(&report).map(|p| p.values[0]), Some(0.1));
    }
}
