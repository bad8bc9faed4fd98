//! `egait run`: spec -> periodic gait -> files.

use crate::exit::CliError;
use crate::output::{OutputFolder, interrupt, write_into};
use crate::progress::Progress;
use egait_gait::GaitResult;
use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec, load_spec_str};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Runs the spec at `spec` (default: the embedded Case I) and writes its outputs to `out`
/// (default: `out/<spec name>`); returns the report to print.
///
/// The output folder is checked, and the run's staging folder created beside it, before the
/// solve: a folder egait may not replace is refused at once (`output/folder.rs`).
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
    progress.stage("finding the periodic gait and sampling it on the complete model");
    let problem = spec.to_problem(&robot).map_err(|source| {
        progress.finish();
        CliError::Problem { spec: name.clone(), source: Box::new(source) }
    })?;
    let result = egait_gait::run::generate(&problem).map_err(|source| {
        progress.finish();
        CliError::Gait { spec: name.clone(), source: Box::new(source) }
    })?;
    progress.stage("writing the outputs");
    let files = write_into(folder, &result, &spec.draw).inspect_err(|_| progress.finish())?;
    progress.finish();
    Ok(if quiet { String::new() } else { report(&name, &result, &dir, &files) })
}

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
        let _ = writeln!(
            s,
            "walk: {} phases, {} ({:.2e} rest residual after {} iterations)",
            w.phases.len(),
            if w.converged { "from rest to rest" } else { "NOT converged" },
            w.rest_residual,
            w.iterations
        );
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
