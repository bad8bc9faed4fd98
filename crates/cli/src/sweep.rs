//! `egait sweep`: a spec's `sweep` block (a grid of one or two of its step's numbers) ->
//! every point's periodic gait solved and checked, in parallel -> `sweep.csv`, `sweep.svg`
//! and a `summary.json`, written into the output folder as `egait run` writes its own.

use crate::exit::CliError;
use crate::output::sweep::{SweepRobot, fastest_feasible, write_sweep_into};
use crate::output::{OutputFolder, interrupt};
use crate::progress::Progress;
use egait_gait::optimize::{SweepPoint, SweepReport, sweep_observed};
use egait_gait::spec::load_spec;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs the sweep of the spec at `spec` and writes its files to `out` (default:
/// `out/<spec name>_sweep`); returns the report to print.
///
/// The output folder is checked before the points are solved, as `egait run` does.
pub fn sweep(spec_path: &Path, out: Option<&Path>, quiet: bool) -> Result<String, CliError> {
    interrupt::install();
    let progress = Progress::new(quiet);
    progress.stage("reading the spec");
    let (spec, robot, warnings) = load_spec(spec_path)?;
    let name = spec.name.clone().unwrap_or_else(|| "gait".to_owned());
    if !quiet {
        for w in &warnings {
            progress.finish();
            eprintln!("{w}");
        }
    }
    let unsupported = |message: &str| {
        progress.finish();
        CliError::Unsupported { spec: name.clone(), message: message.to_owned() }
    };
    if spec.sweep.is_none() {
        return Err(unsupported(
            "the spec has no `sweep` block: add one (e.g. `sweep: (axes: [(place: \"length\", from: 0.1, to: \
             0.3, count: 5)])`; specs/README.md) or run it with `egait run`",
        ));
    }
    let problem_error = |source| {
        progress.finish();
        CliError::Problem { spec: name.clone(), source: Box::new(source) }
    };
    let problem = spec.to_run(&robot).map_err(problem_error)?;
    let Some(sweep) = spec.sweep_of(&problem).map_err(problem_error)? else {
        unreachable!("the spec has a sweep block")
    };
    let dir = out.map_or_else(|| PathBuf::from("out").join(format!("{name}_sweep")), Path::to_owned);
    let folder = OutputFolder::prepare(&dir, &name, &[spec_path]).inspect_err(|_| progress.finish())?;
    let total: usize = sweep.axes().iter().map(|a| a.values.len()).product();
    let done = AtomicUsize::new(0);
    let feasible = AtomicUsize::new(0);
    progress.stage(&format!("sweeping: 0 of {total} points"));
    let on_point = |p: &SweepPoint| {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        let f = feasible.fetch_add(usize::from(p.feasible), Ordering::Relaxed) + usize::from(p.feasible);
        progress.stage(&format!("sweeping: {n} of {total} points solved, {f} feasible"));
    };
    let report = sweep_observed(&sweep, &on_point);
    progress.stage("writing the outputs");
    let robot = sweep.subject().robot();
    let model = robot.left.task.model();
    let who = SweepRobot { name: &robot.name, dof: model.joint_names().count(), mass: model.total_mass() };
    let files = write_sweep_into(folder, &report, who).inspect_err(|_| progress.finish())?;
    progress.finish();
    Ok(if quiet { String::new() } else { text_report(&name, &report, &dir, &files) })
}

/// What `egait sweep` prints.
fn text_report(name: &str, r: &SweepReport, dir: &Path, files: &[PathBuf]) -> String {
    let mut s = String::new();
    let axes: Vec<String> = r
        .axes
        .iter()
        .map(|a| {
            let (lo, hi) =
                (a.values.first().copied().unwrap_or(0.0), a.values.last().copied().unwrap_or(0.0));
            format!("{} {lo}..{hi} {} ({} values)", a.place, a.place.unit(), a.values.len())
        })
        .collect();
    let feasible = r.points.iter().filter(|p| p.feasible).count();
    let failed = r.points.iter().filter(|p| p.error.is_some()).count();
    let _ = writeln!(
        s,
        "{name}: sweep of {}: {} points, {feasible} feasible, {failed} did not solve, in {:.2} s",
        axes.join(" x "),
        r.points.len(),
        r.seconds
    );
    if let Some(p) = fastest_feasible(r) {
        let at: Vec<String> =
            r.axes.iter().zip(&p.values).map(|(a, v)| format!("{} = {v}", a.place)).collect();
        let _ = writeln!(
            s,
            "  fastest feasible: {} m/s at {} (worst ratio {:.3}, {})",
            format_args!("{:.4}", p.speed),
            at.join(", "),
            p.worst_ratio.unwrap_or(f64::NAN),
            p.worst_limit
        );
    }
    let _ = writeln!(s, "wrote {} files to {}", files.len(), dir.display());
    s
}
