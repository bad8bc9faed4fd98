//! `egait run`: spec -> gait (a periodic gait, or a walk from standing to standing) ->
//! files. The writers take any [`GaitResult`]: [`write_into`] writes the CSV, the summary
//! (with its `periodic` or `walk` block), the plots and the animation of either.

use crate::exit::CliError;
use crate::optimization::optimization_report;
use crate::optimized_spec::optimized_spec;
use crate::output::{OptimizationFiles, OutputFolder, interrupt, write_into, write_optimized_into};
use crate::progress::Progress;
use egait_gait::optimize::OptimizationReport;
use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, GaitSpec, SpecProblem, load_spec, load_spec_str};
use egait_gait::{GaitResult, PhaseSupport};
use egait_rbd::UrdfRobot;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Runs the spec at `spec` (default: the embedded Case I) and writes its outputs to `out`
/// (default: `out/<spec name>`); returns the report to print.
///
/// The output folder is checked, and the run's staging folder created beside it, before the
/// solve: a folder egait may not replace is refused at once (`output/folder.rs`). A spec
/// with an `optimize` block is optimized first ([`crate::optimization`]); its optimized gait
/// is written as any gait is, with the optimization's own files.
pub fn run(spec: Option<&Path>, out: Option<&Path>, quiet: bool) -> Result<String, CliError> {
    interrupt::install();
    let progress = Progress::new(quiet);
    progress.stage("reading the spec");
    let spec_path = spec;
    let (spec, robot, warnings) = match spec {
        Some(path) => load_spec(path)?,
        None => load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?,
    };
    let name = spec.name.clone().unwrap_or_else(|| "gait".to_owned());
    if !quiet {
        for w in &warnings {
            progress.finish();
            eprintln!("{w}");
        }
    }
    let dir = out.map_or_else(|| PathBuf::from("out").join(&name), Path::to_owned);
    let protect: Vec<&Path> = spec_path.into_iter().collect();
    let folder = OutputFolder::prepare(&dir, &name, &protect).inspect_err(|_| progress.finish())?;
    let solved = solve(&spec, &robot, &name, &progress).inspect_err(|_| progress.finish())?;
    progress.stage("writing the outputs");
    let files = match &solved.optimized {
        None => write_into(folder, &solved.result, &spec.draw),
        Some(report) => {
            let folder_of_spec = spec_path.map(|p| p.parent().unwrap_or(Path::new("")));
            let text = match optimized_spec(&spec, report, folder_of_spec) {
                Ok(text) => Some(text),
                Err(why) => {
                    if !quiet {
                        progress.finish();
                        eprintln!("egait: warning: optimized_spec.ron is not written: {why}");
                    }
                    None
                }
            };
            let files = OptimizationFiles { report, spec: text.as_deref() };
            write_optimized_into(folder, &solved.result, files, &spec.draw)
        }
    }
    .inspect_err(|_| progress.finish())?;
    progress.finish();
    Ok(if quiet {
        String::new()
    } else {
        let mut text = solved.optimized.as_ref().map(optimization_report).unwrap_or_default();
        text.push_str(&report(&name, &solved.result, &dir, &files));
        text
    })
}

/// A solved spec: its gait and, when it was optimized, what the optimization did.
struct Solved {
    result: GaitResult,
    optimized: Option<OptimizationReport>,
}

/// Builds the spec's problem on its robot and solves it (optimizing it first when the spec
/// has an `optimize` block).
///
/// The one place that knows which solver a spec asks for: a walk spec (standing to
/// standing) connects here, its result written by the same [`write_into`].
fn solve(spec: &GaitSpec, robot: &UrdfRobot, name: &str, progress: &Progress) -> Result<Solved, CliError> {
    let problem_error = |source| CliError::Problem { spec: name.to_owned(), source: Box::new(source) };
    let problem = spec.to_run(robot).map_err(problem_error)?;
    if let Some(optimization) = spec.optimization(&problem).map_err(problem_error)? {
        let optimized = crate::optimization::optimize_with_progress(&optimization, progress)
            .map_err(|source| CliError::Optimize { spec: name.to_owned(), source: Box::new(source) })?;
        return Ok(Solved { result: optimized.gait, optimized: Some(optimized.report) });
    }
    let result = match problem {
        SpecProblem::Periodic(p) => {
            progress.stage("finding the periodic gait and sampling it on the complete model");
            egait_gait::run::generate(&p)
        }
        SpecProblem::Walk(p) => {
            progress.stage("solving the walk from standing to standing on the complete model");
            egait_gait::run::generate_walk(&p)
        }
    };
    let result =
        result.map_err(|source| CliError::Gait { spec: name.to_owned(), source: Box::new(source) })?;
    Ok(Solved { result, optimized: None })
}

/// What `egait run` prints: the model, the orbit or the walk, the contact figures (each
/// foot's too) and where the files went.
fn report(name: &str, r: &GaitResult, dir: &Path, files: &[PathBuf]) -> String {
    let mut s = String::new();
    let f = &r.feasibility;
    let v = |x: &[f64; 4]| format!("[{:.6}, {:.6}, {:.6}, {:.6}]", x[0], x[1], x[2], x[3]);
    let _ = writeln!(
        s,
        "{name}: {} model, {} phase, {} ({} DoF, {:.3} kg)",
        r.model.name(),
        r.phase.name(),
        r.robot,
        r.joint_names.len(),
        r.mass
    );
    if let Some(p) = &r.periodic {
        let _ = writeln!(
            s,
            "periodic orbit: {} ({}), residual {:.2e} after {} iterations",
            if p.converged { "converged" } else { "NOT converged" },
            p.method_description(),
            p.residual,
            p.iterations
        );
        let _ = writeln!(s, "  x-* (end of step, Sigma0)  {}", v(&p.end_state.to_array()));
        let _ = writeln!(s, "  x+* (after the exchange)   {}", v(&p.start_state.to_array()));
    }
    if let Some(lip) = &r.lip_end_state {
        let _ = writeln!(s, "  3D LIP x-* (same step)     {}", v(&lip.to_array()));
    }
    if let Some(w) = &r.walk {
        let singles = w.phases.iter().filter(|p| matches!(p.support, PhaseSupport::Single(_))).count();
        let duration = match (w.phases.first(), w.phases.last()) {
            (Some(a), Some(b)) => b.t1 - a.t0,
            _ => 0.0,
        };
        let _ = writeln!(
            s,
            "walk: {} phases ({singles} steps, {} double supports) over {duration:.3} s, {}: \
             rest residual {:.2e}, residual {:.2e} after {} iterations",
            w.phases.len(),
            w.phases.len() - singles,
            if w.converged { "standing to standing" } else { "NOT converged" },
            w.rest_residual,
            w.residual,
            w.iterations
        );
        let _ = writeln!(s, "  CoM at the start (world)   {}", v(&w.start_state.to_array()));
        let _ = writeln!(s, "  CoM at the end (world)     {}", v(&w.end_state.to_array()));
    }
    let _ = writeln!(
        s,
        "ZMP: max |complete model - desired| = {:.2e} m, min margin in the sole {:.4} m",
        f.zmp_max_error, f.zmp_min_margin
    );
    let _ = writeln!(
        s,
        "contact: Fz >= {:.1} N, |F_tan|/Fz <= {:.3} (mu = {}), swing sole >= {:.4} m",
        f.fz_min, f.friction_ratio_max, f.friction, f.swing_min_height
    );
    for (name, foot) in [("left", &f.feet.left), ("right", &f.feet.right)] {
        if foot.samples > 0 {
            let _ = writeln!(
                s,
                "  {name} foot: {} samples on the ground, CoP margin >= {:.4} m, Fz >= {:.1} N, |F_tan|/Fz <= {:.3}",
                foot.samples, foot.cop_min_margin, foot.fz_min, foot.friction_ratio_max
            );
        }
    }
    if !f.impacts.is_empty() {
        let worst = f.impacts.iter().map(|i| i.normal_impulse).fold(f64::INFINITY, f64::min);
        let _ = writeln!(s, "impacts: {}, min normal impulse {:.4} N s", f.impacts.len(), worst);
    }
    if !f.torque_over_limit.is_empty() {
        let list: Vec<String> =
            f.torque_over_limit.iter().map(|(n, t, l)| format!("{n} {t:.1}/{l}")).collect();
        let _ = writeln!(s, "torques over the URDF effort limits (N m): {}", list.join(", "));
    }
    if !f.joint_limit_excursions.is_empty() {
        let list: Vec<String> =
            f.joint_limit_excursions.iter().map(|(n, e)| format!("{n} {e:+.3}")).collect();
        let _ = writeln!(s, "joints past their URDF limits (rad): {}", list.join(", "));
    }
    let _ = writeln!(
        s,
        "{} steps, {} samples, solved in {:.2} s; wrote {} files to {}",
        r.steps,
        r.samples.len(),
        r.solve_seconds,
        files.len(),
        dir.display()
    );
    s
}

/// The synthetic results of the writers' tests (ROMEO, real kinematics and dynamics).
#[cfg(test)]
#[allow(dead_code)]
#[path = "../tests/support/synthetic.rs"]
mod synthetic;

#[cfg(test)]
mod tests {
    use super::{report, synthetic};
    use std::path::{Path, PathBuf};

    fn files() -> Vec<PathBuf> {
        vec![PathBuf::from("out/x/trajectory.csv"); 7]
    }

    #[test]
    fn a_walk_report_gives_its_phases_duration_rest_and_each_foot() {
        let r = synthetic::standing_walk(3, 0.01);
        let text = report("romeo_walk", &r, Path::new("out/romeo_walk"), &files());
        let line = |start: &str| {
            text.lines()
                .find(|l| l.trim_start().starts_with(start))
                .unwrap_or_else(|| panic!("{start}: {text}"))
        };
        assert_eq!(
            line("walk:"),
            "walk: 7 phases (3 steps, 4 double supports) over 2.500 s, standing to standing: \
             rest residual 2.50e-13, residual 4.10e-12 after 5 iterations"
        );
        assert!(line("CoM at the start (world)").ends_with(", 0.000000, 0.000000]"), "{text}");
        let f = &r.feasibility.feet;
        for (name, foot) in [("left", &f.left), ("right", &f.right)] {
            let expected = format!(
                "{name} foot: {} samples on the ground, CoP margin >= {:.4} m, Fz >= {:.1} N, |F_tan|/Fz <= {:.3}",
                foot.samples, foot.cop_min_margin, foot.fz_min, foot.friction_ratio_max
            );
            assert_eq!(line(&format!("{name} foot:")).trim_start(), expected);
        }
        assert!(!text.contains("periodic orbit") && !text.contains("3D LIP"), "{text}");
        assert!(text.contains("3 steps, "), "{text}");
    }

    #[test]
    fn a_periodic_report_is_unchanged_by_walks() {
        let r = synthetic::walk(2, 0.5, 0.05);
        let text = report("case1", &r, Path::new("out/case1"), &files());
        assert!(
            text.contains("periodic orbit: converged (mirror), residual 3.20e-12 after 4 iterations"),
            "{text}"
        );
        // Its feet report no samples of their own: no per-foot lines.
        assert!(!text.contains("walk:") && !text.contains(" foot: "), "{text}");
    }
}
