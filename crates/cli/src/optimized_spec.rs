//! `optimized_spec.ron`: the spec of an optimized run with the optimized values in its
//! steps and no `optimize` block, so that `egait run optimized_spec.ron` generates the
//! optimized gait without optimizing again. Named `<name>_optimized` (its default output
//! folder is not the one it is written into); a relative URDF path is made absolute (the
//! file lives in the output folder, not beside the URDF).

use egait_gait::optimize::{OptimizationReport, Place};
use egait_gait::problem::JointTarget;
use egait_gait::spec::{GaitSpec, RobotSource, StepSpec, ZmpSpec, parse_spec};
use std::path::Path;

/// The text of `optimized_spec.ron` for `spec` (whose file is in `spec_folder`; `None`: the
/// embedded default) optimized as `report` says; the error says why it cannot be written
/// (a place the spec's steps do not have in that form, a text that does not read back as
/// the same spec).
pub fn optimized_spec(
    spec: &GaitSpec,
    report: &OptimizationReport,
    spec_folder: Option<&Path>,
) -> Result<String, String> {
    let mut optimized = spec.clone();
    optimized.optimize = None;
    let name = spec.name.as_deref().unwrap_or("gait");
    optimized.name = Some(format!("{name}_optimized"));
    if let (RobotSource::Urdf(path), Some(folder)) = (&spec.robot, spec_folder)
        && Path::new(path).is_relative()
    {
        let joined = folder.join(path);
        let absolute = std::fs::canonicalize(&joined).unwrap_or(joined);
        optimized.robot = RobotSource::Urdf(absolute.to_string_lossy().into_owned());
    }
    for v in &report.variables {
        for step in &mut optimized.steps {
            set(step, &v.place, v.value)?;
        }
    }
    let pretty = ron::ser::PrettyConfig::new().struct_names(true);
    let body = ron::ser::to_string_pretty(&optimized, pretty).map_err(|e| e.to_string())?;
    let variables: Vec<String> =
        report.variables.iter().map(|v| format!("{} = {}", v.place, v.value)).collect();
    let text = format!(
        "// {name} with the values `egait run` optimized ({} {}: {} -> {}), without its\n\
         // `optimize` block: `egait run` on this file generates the optimized gait again.\n\
         // {}\n{body}\n",
        if report.objective.maximized() { "maximizing" } else { "minimizing" },
        report.objective.name(),
        report.start_objective,
        report.objective_value,
        variables.join(", ")
    );
    let read_back = parse_spec(&text, Path::new("optimized_spec.ron")).map_err(|e| e.to_string())?;
    if read_back != optimized {
        return Err("its text does not read back as the same spec".to_owned());
    }
    Ok(text)
}

/// Sets `place` to `value` in a spec step, as [`Place::set`] does in the problem's step
/// (the spec's step is the problem's, field for field).
fn set(step: &mut StepSpec, place: &Place, value: f64) -> Result<(), String> {
    let form = |needs: &str| Err(format!("{place} needs a {needs} desired ZMP in every step"));
    match place {
        Place::Length => step.length = value,
        Place::Width => step.width = value,
        Place::Duration => step.duration = value,
        Place::ComHeight => step.com_height = value,
        Place::ComBump => step.com_bump = value,
        Place::SwingHeight => step.swing_height = value,
        Place::PelvisRoll => step.pelvis_end.0 = value,
        Place::PelvisPitch => step.pelvis_end.1 = value,
        Place::ZmpX | Place::ZmpY => match &mut step.zmp {
            ZmpSpec::Fixed(x, y) => *(if *place == Place::ZmpX { x } else { y }) = value,
            ZmpSpec::Path { .. } => return form("fixed"),
        },
        Place::ZmpPathX(i) => match (&mut step.zmp, i) {
            (ZmpSpec::Path { x, .. }, 0) => x.0 = value,
            (ZmpSpec::Path { x, .. }, 1) => x.1 = value,
            _ => return form("path"),
        },
        Place::ZmpPathY(i) => match (&mut step.zmp, i) {
            (ZmpSpec::Path { y, .. }, 0) => y.0 = value,
            (ZmpSpec::Path { y, .. }, 1) => y.1 = value,
            (ZmpSpec::Path { y, .. }, 2) => y.2 = value,
            _ => return form("path"),
        },
        Place::Joint(name) => match step.upper_body.iter_mut().find(|(n, _)| n == name) {
            Some((_, JointTarget::Constant(v) | JointTarget::Ramp(_, v))) => *v = value,
            None => step.upper_body.push((name.clone(), JointTarget::Constant(value))),
        },
    }
    Ok(())
}
