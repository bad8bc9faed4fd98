//! `optimized_spec.ron`: the spec of an optimized run with the optimized values in its
//! steps and no `optimize` block, so that `egait run optimized_spec.ron` generates the
//! optimized gait without optimizing again. Named `<name>_optimized` (its default output
//! folder is not the one it is written into); a relative URDF path is made absolute (the
//! file lives in the output folder, not beside the URDF).

use egait_gait::optimize::{OptimizationReport, Place};
use egait_gait::spec::{GaitSpec, RobotSource, parse_spec};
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
        // A walk's footstep overrides that set the place carry the optimized value too: the
        // optimization set it in every footstep.
        if let Some(walk) = optimized.walk.as_mut() {
            for over in &mut walk.overrides {
                over.set_place(&v.place, v.value);
            }
        }
        if v.place == Place::DoubleSupport {
            let walk =
                optimized.walk.as_mut().ok_or("double_support is a walk's, and this spec is not one")?;
            walk.double_support = v.value;
            continue;
        }
        for step in &mut optimized.steps {
            step.set_place(&v.place, v.value).map_err(|e| e.to_string())?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use egait_gait::optimize::{Objective, VariableValue};
    use egait_gait::problem::JointTarget;
    use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, OverrideSpec, ZmpSpec, load_spec_str};

    /// A report that moved `places` to `values`.
    fn report(places: &[Place], values: &[f64]) -> OptimizationReport {
        OptimizationReport {
            objective: Objective::MaxTorqueRatio,
            variables: places
                .iter()
                .zip(values)
                .map(|(p, &value)| VariableValue {
                    place: p.clone(),
                    min: -10.0,
                    max: 10.0,
                    start: 0.0,
                    value,
                })
                .collect(),
            start_objective: 1.5,
            objective_value: 1.25,
            constraints: Vec::new(),
            feasible: true,
            start_feasible: true,
            iterations: 3,
            evaluations: 4,
            failed_evaluations: 0,
            status: "MaxEvalReached".into(),
            history: Vec::new(),
            seconds: 0.5,
        }
    }

    /// Every place set in the spec's step reads back from the problem the spec builds: the
    /// spec's step and the problem's are the same numbers.
    #[test]
    fn a_place_set_in_the_spec_is_the_place_in_its_problem() {
        let (spec, robot, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME).unwrap();
        let fixed = [
            (Place::Length, 0.25),
            (Place::Width, 0.16),
            (Place::Duration, 0.55),
            (Place::ComHeight, 0.64),
            (Place::ComBump, 0.01),
            (Place::SwingHeight, 0.04),
            (Place::PelvisRoll, 0.01),
            (Place::PelvisPitch, 0.02),
            (Place::ZmpX, 0.01),
            (Place::ZmpY, -0.005),
            (Place::Joint("RShoulderPitch".into()), 1.6),
            (Place::Joint("NeckYaw".into()), 0.1),
        ];
        let mut path = spec.clone();
        path.steps[0].zmp = ZmpSpec::Path { x: (0.0, 0.02), y: (0.0, 0.01, 0.0) };
        let paths = [
            (Place::ZmpPathX(0), -0.01),
            (Place::ZmpPathX(1), 0.03),
            (Place::ZmpPathY(0), 0.002),
            (Place::ZmpPathY(1), 0.015),
            (Place::ZmpPathY(2), -0.002),
        ];
        for (base, cases) in [(&spec, &fixed[..]), (&path, &paths[..])] {
            for (place, value) in cases {
                let mut s = base.clone();
                s.steps[0].set_place(place, *value).unwrap();
                let problem = s.to_problem(&robot).unwrap();
                assert_eq!(place.read(&problem.steps()[0]), Ok(*value), "{place}");
            }
        }
        // A path's place in a fixed ZMP (and the other way round) is refused.
        assert!(spec.clone().steps[0].set_place(&Place::ZmpPathY(1), 0.0).is_err());
        assert!(path.clone().steps[0].set_place(&Place::ZmpX, 0.0).is_err());
    }

    /// A walk's footstep overrides that set an optimized place carry its value (the
    /// optimization set it in every footstep); those that leave it out keep leaving it out.
    #[test]
    fn a_walk_override_takes_the_optimized_value() {
        let text = std::fs::read_to_string(egait_test_support::files::shipped_spec("romeo_walk")).unwrap();
        let (mut spec, _, _) = load_spec_str(&text, "romeo_walk.ron").unwrap();
        let walk = spec.walk.as_mut().unwrap();
        walk.overrides = vec![
            OverrideSpec {
                footstep: 0,
                com_height: Some(0.65),
                double_support: Some(0.1),
                ..OverrideSpec::default()
            },
            OverrideSpec { footstep: 1, duration: Some(0.5), ..OverrideSpec::default() },
        ];
        let places = [Place::ComHeight, Place::DoubleSupport];
        let text = optimized_spec(&spec, &report(&places, &[0.64, 0.12]), None).unwrap();
        let back = parse_spec(&text, Path::new("optimized_spec.ron")).unwrap();
        let walk = back.walk.unwrap();
        assert_eq!(
            (walk.overrides[0].com_height, walk.overrides[0].double_support),
            (Some(0.64), Some(0.12))
        );
        assert_eq!((walk.overrides[1].com_height, walk.overrides[1].duration), (None, Some(0.5)));
        assert_eq!((back.steps[0].com_height, walk.double_support), (0.64, 0.12));
    }

    /// The text reads back as the spec with the optimized values, renamed, without its
    /// `optimize` block.
    #[test]
    fn the_text_reads_back_with_the_values_and_no_optimize_block() {
        let (spec, _, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME).unwrap();
        let places = [Place::PelvisPitch, Place::Joint("LShoulderPitch".into())];
        let values = [0.1 + 0.2, 1.0 / 3.0];
        let text = optimized_spec(&spec, &report(&places, &values), None).unwrap();
        let back = parse_spec(&text, Path::new("optimized_spec.ron")).unwrap();
        assert_eq!(back.name.as_deref(), Some("romeo_case1_optimized"));
        assert!(back.optimize.is_none());
        // Exactly the optimized numbers (the text keeps every digit).
        assert_eq!(back.steps[0].pelvis_end.1, 0.1 + 0.2);
        let shoulder = back.steps[0].upper_body.iter().find(|(n, _)| n == "LShoulderPitch").unwrap();
        assert_eq!(shoulder.1, JointTarget::Constant(1.0 / 3.0));
        let mut expected = spec.clone();
        expected.name = back.name.clone();
        expected.steps[0].pelvis_end.1 = 0.1 + 0.2;
        expected.steps[0].set_place(&places[1], 1.0 / 3.0).unwrap();
        assert_eq!(back, expected);
        assert!(
            text.starts_with(
                "// romeo_case1 with the values `egait run` optimized (minimizing MaxTorqueRatio"
            )
        );
    }

    /// A URDF named relative to the spec is named absolutely: the file is in another folder.
    #[test]
    fn a_relative_urdf_becomes_absolute() {
        let (mut spec, _, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME).unwrap();
        spec.robot = RobotSource::Urdf("robots/r.urdf".into());
        let folder = std::env::temp_dir().join("egait-no-such-folder");
        let text = optimized_spec(&spec, &report(&[Place::Length], &[0.2]), Some(&folder)).unwrap();
        let back = parse_spec(&text, Path::new("x.ron")).unwrap();
        assert_eq!(
            back.robot,
            RobotSource::Urdf(folder.join("robots/r.urdf").to_string_lossy().into_owned())
        );
    }
}
