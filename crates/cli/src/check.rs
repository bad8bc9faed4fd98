//! `egait check`: parse and validate a spec, and say what would run: a periodic gait's
//! steps and output, or a walk's footstep plan and phases.

use crate::exit::CliError;
use egait_gait::optimize::{Constraints, Objective};
use egait_gait::problem::{JointTarget, Phase, ReducedModel, SwingShape, WalkProblem};
use egait_gait::result::PhaseSupport;
use egait_gait::spec::{
    BuildError, FootstepsSpec, GaitSpec, RobotSource, SpecProblem, StepSpec, ZmpSpec, human_bytes, load_spec,
    output_estimate, robot_facts, walk_output_estimate,
};
use egait_rbd::urdf::UrdfRobot;
use std::fmt::Write;
use std::path::Path;

/// Validates the spec at `path`; returns the description to print.
pub fn check(path: &Path) -> Result<String, CliError> {
    let (spec, robot, warnings) = load_spec(path)?;
    if spec.is_walk() {
        let mut s = check_walk(path, &spec, &robot)?;
        let name = spec.name.clone().unwrap_or_default();
        optimize_and_sweep(&mut s, &spec, &robot)
            .map_err(|source| CliError::Problem { spec: name, source: Box::new(source) })?;
        for w in &warnings {
            let _ = writeln!(s, "{w}");
        }
        return Ok(s);
    }
    let mut s = String::new();
    let name = spec.name.clone().unwrap_or_default();
    let robot_source = match &spec.robot {
        RobotSource::Romeo => "the embedded ROMEO".to_owned(),
        RobotSource::Urdf(p) => p.clone(),
    };
    let dof = robot.joints.iter().filter(|j| j.kind != egait_rbd::urdf::JointType::Fixed).count();
    let _ = writeln!(s, "{}: valid", path.display());
    let _ = writeln!(s, "gait `{name}` on {} ({robot_source}, {dof} DoF)", robot.name);
    let model = match spec.model {
        ReducedModel::Essential => "essential model",
        ReducedModel::Lip => "3D LIP (replayed on the complete model)",
    };
    let phase = match spec.phase {
        Phase::Time => "time-based (theta = x, y, t)",
        Phase::Com => "CoM-based virtual constraints (theta = x, y)",
    };
    let _ = writeln!(
        s,
        "{model}, {phase}, {}",
        if spec.impact { "rigid impact at landing" } else { "no impact" }
    );
    let _ = writeln!(s, "first stance: {}; pelvis `{}`", spec.first_stance.name(), spec.pelvis);
    for (i, st) in spec.steps.iter().enumerate() {
        let (shape, zmp) = (shape(st), zmp(st));
        let _ = writeln!(
            s,
            "step {}: S {} m, D {} m, T {} s, z0 {} m, hz {} m, yaw end {:.4} rad, bump {} m, landing {} m/s, {shape}, ZMP {zmp}",
            i + 1,
            st.length,
            st.width,
            st.duration,
            st.com_height,
            st.swing_height,
            st.foot_yaw_end,
            st.com_bump,
            st.landing_velocity
        );
        upper_body(&mut s, st);
    }
    // The spec passed validation, which built this robot already: this cannot fail.
    let (_, facts) = robot_facts(&spec, &robot).map_err(|e| CliError::Problem {
        spec: name.clone(),
        source: Box::new(egait_gait::spec::BuildError::Robot(e)),
    })?;
    let [lx, ly, _] = facts.left_sole_in_right;
    let _ = writeln!(
        s,
        "robot: CoM {:.3} m above the stance sole with straight legs (zero pose); left sole at ({lx:.3}, {ly:.3}) m from the right one; legs from the pelvis: left {}, right {}",
        facts.straight_leg_com_height,
        facts.legs[0].join(" "),
        facts.legs[1].join(" ")
    );
    let e = output_estimate(&spec, facts.joints, facts.bodies);
    let _ = writeln!(
        s,
        "output: {} steps, {} samples at {} s (at most {} on this robot): about {} of memory, trajectory.csv up to about {} ({} columns)",
        spec.output_steps,
        e.samples,
        spec.sample_period,
        e.max_samples,
        human_bytes(e.memory_bytes),
        human_bytes(e.csv_bytes),
        e.csv_columns
    );
    let _ = writeln!(s, "periodicity by {:?}, tolerance {:e}", spec.solver.symmetry, spec.solver.tolerance);
    optimize_and_sweep(&mut s, &spec, &robot)
        .map_err(|source| CliError::Problem { spec: name.clone(), source: Box::new(source) })?;
    for w in &warnings {
        let _ = writeln!(s, "{w}");
    }
    Ok(s)
}

/// The `optimize` block (variables with their start and bounds, objective, constraints,
/// options) and the `sweep` block (axes with their values, the points), as they will run.
fn optimize_and_sweep(s: &mut String, spec: &GaitSpec, robot: &UrdfRobot) -> Result<(), BuildError> {
    if spec.optimize.is_none() && spec.sweep.is_none() {
        return Ok(());
    }
    // The spec passed validation, which built both already: this cannot fail.
    let problem = spec.to_run(robot)?;
    if let Some(o) = spec.optimization(&problem)? {
        let objective = o.objective();
        let sense = if objective.maximized() { "maximized" } else { "minimized" };
        let _ = writeln!(
            s,
            "optimize (egait run): {} {sense}, {} variable(s), at most {} evaluations, first steps {} and tolerance {} of each range, at most {} restarts",
            objective_text(objective),
            o.variables().len(),
            o.options().max_evaluations,
            o.options().initial_step,
            o.options().tolerance,
            o.options().restarts
        );
        for v in o.variables() {
            let start = o.subject().read(&v.place).unwrap_or(f64::NAN);
            let unit = v.place.unit();
            let _ = writeln!(s, "  {}: start {start} {unit}, within [{}, {}] {unit}", v.place, v.min, v.max);
        }
        let _ = writeln!(s, "  constraints: {}", constraints_text(o.constraints()));
    }
    if let Some(w) = spec.sweep_of(&problem)? {
        let points: usize = w.axes().iter().map(|a| a.values.len()).product();
        let axes = if w.axes().len() == 1 { "1 axis" } else { "2 axes" };
        let _ = writeln!(s, "sweep (egait sweep): {axes}, {points} points");
        for a in w.axes() {
            let values: Vec<String> = a.values.iter().map(|&v| short(v)).collect();
            let shown = if values.len() > 12 {
                format!("{}, ..., {}", values[..6].join(", "), values[values.len() - 3..].join(", "))
            } else {
                values.join(", ")
            };
            let _ = writeln!(s, "  {}: {} values [{}]: {shown}", a.place, a.values.len(), a.place.unit());
        }
        let _ = writeln!(s, "  constraints: {}", constraints_text(w.constraints()));
    }
    Ok(())
}

/// A grid value to 9 decimals, without trailing zeros (`0.15`, not `0.15000000000000002`).
fn short(v: f64) -> String {
    let text = format!("{v:.9}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_owned() } else { text.to_owned() }
}

/// What an objective measures, in words.
fn objective_text(objective: Objective) -> String {
    let what = match objective {
        Objective::MaxTorqueRatio => "the largest max |tau| / effort over the joints",
        Objective::RmsTorque => "the RMS joint torque [N m]",
        Objective::Energy => "the joints' |work| per metre [J/m]",
        Objective::Speed => "the mean forward speed [m/s]",
    };
    format!("{} ({what})", objective.name())
}

/// The constraints a gait is held to, in words.
fn constraints_text(c: &Constraints) -> String {
    let mut parts = Vec::new();
    if c.joint_limits {
        parts.push("joint position limits".to_owned());
    }
    if c.effort_limits {
        parts.push("effort limits".to_owned());
    }
    if let Some(m) = c.zmp_margin {
        parts.push(format!("ZMP at least {m} m inside the sole"));
    }
    if c.friction {
        parts.push("friction cone and Fz > 0".to_owned());
    }
    if let Some(h) = c.swing_clearance {
        parts.push(format!("swing sole at least {h} m high"));
    }
    for o in &c.joints {
        let mut limits = Vec::new();
        if let Some(v) = o.lower {
            limits.push(format!("lower {v} rad"));
        }
        if let Some(v) = o.upper {
            limits.push(format!("upper {v} rad"));
        }
        if let Some(v) = o.effort {
            limits.push(format!("effort {v} N m"));
        }
        let set = if limits.is_empty() { "the URDF's".to_owned() } else { limits.join(", ") };
        parts.push(format!("{}: {set}", o.joint));
    }
    if parts.is_empty() { "none".to_owned() } else { parts.join("; ") }
}

fn shape(st: &StepSpec) -> &'static str {
    match st.swing {
        SwingShape::Cycloid => "cycloid",
        SwingShape::Polynomial => "polynomial",
    }
}

fn zmp(st: &StepSpec) -> String {
    match &st.zmp {
        ZmpSpec::Fixed(x, y) => format!("fixed ({x}, {y})"),
        ZmpSpec::Path { x, y } => format!("path x {:?}, y {:?}", x, y),
    }
}

/// `  upper body: TrunkYaw 0.1, ...` when the step sets any.
fn upper_body(s: &mut String, st: &StepSpec) {
    let targets: Vec<String> = st
        .upper_body
        .iter()
        .map(|(j, t)| match t {
            JointTarget::Constant(v) => format!("{j} {v}"),
            JointTarget::Ramp(a, b) => format!("{j} {a} -> {b}"),
        })
        .collect();
    if !targets.is_empty() {
        let _ = writeln!(s, "  upper body: {}", targets.join(", "));
    }
}

/// The motion of a step, without its geometry (a walk's plan gives that).
fn motion(st: &StepSpec) -> String {
    format!(
        "T {} s, z0 {} m, hz {} m, bump {} m, landing {} m/s, {}, ZMP {}",
        st.duration,
        st.com_height,
        st.swing_height,
        st.com_bump,
        st.landing_velocity,
        shape(st),
        zmp(st)
    )
}

/// How a walk spec's footsteps are made, in words.
fn plan_source(spec: &GaitSpec, walk: &WalkProblem) -> String {
    let Some(w) = &spec.walk else { return String::new() };
    let limits = || {
        let l = w.limits.unwrap_or_default();
        let t = &spec.steps[0];
        format!(
            "; limits: steps of at most {} m, soles {} m apart, turns of at most {} rad, the {} foot first",
            l.max_length.unwrap_or(t.length),
            l.width.unwrap_or(t.width),
            l.max_turn.unwrap_or_else(egait_gait::spec::defaults::max_turn),
            l.first_foot.unwrap_or(egait_gait::Stance::Left).name()
        )
    };
    let [l, r] = walk.footsteps().start();
    let start = format!(
        "standing on the left sole at ({:.3}, {:.3}, yaw {:.4}) and the right at ({:.3}, {:.3}, yaw {:.4})",
        l.x, l.y, l.yaw, r.x, r.y, r.yaw
    );
    match &w.footsteps {
        FootstepsSpec::Explicit { .. } => format!("explicit, from {start}"),
        FootstepsSpec::Straight { distance } => format!("straight ahead {distance} m{}", limits()),
        FootstepsSpec::Arc { radius, angle } => {
            format!("an arc of radius {radius} m through {angle} rad{}", limits())
        }
        FootstepsSpec::TurnInPlace { angle } => format!("turning on the spot by {angle} rad{}", limits()),
        FootstepsSpec::Waypoints(points) => format!("along {} waypoints{}", points.len(), limits()),
    }
}

/// A walk spec's description: the template step, the footsteps, the phases with their times,
/// the robot and the output.
fn check_walk(path: &Path, spec: &GaitSpec, robot: &UrdfRobot) -> Result<String, CliError> {
    let name = spec.name.clone().unwrap_or_default();
    let problem_error =
        |source: BuildError| CliError::Problem { spec: name.clone(), source: Box::new(source) };
    // The spec passed validation, which built this walk already: this cannot fail.
    let walk = match spec.to_run(robot).map_err(problem_error)? {
        SpecProblem::Walk(walk) => walk,
        SpecProblem::Periodic(_) => unreachable!("a spec with a walk block is a walk"),
    };
    let mut s = String::new();
    let robot_source = match &spec.robot {
        RobotSource::Romeo => "the embedded ROMEO".to_owned(),
        RobotSource::Urdf(p) => p.clone(),
    };
    let dof = robot.joints.iter().filter(|j| j.kind != egait_rbd::urdf::JointType::Fixed).count();
    let _ = writeln!(s, "{}: valid", path.display());
    let _ =
        writeln!(s, "walk `{name}` on {} ({robot_source}, {dof} DoF), from standing to standing", robot.name);
    let _ = writeln!(
        s,
        "essential model, time-based (theta = x, y, t), {}; pelvis `{}`",
        if spec.impact { "rigid impact at landing" } else { "no impact" },
        spec.pelvis
    );
    let template = &spec.steps[0];
    let _ = writeln!(s, "template step: {}", motion(template));
    upper_body(&mut s, template);
    let footsteps = walk.footsteps();
    let _ = writeln!(s, "footsteps: {}, {}", footsteps.len(), plan_source(spec, &walk));
    let overrides = spec.walk.as_ref().map(|w| w.overrides.as_slice()).unwrap_or_default();
    for (k, (footstep, rel)) in footsteps.steps().iter().zip(walk.relative_steps()).enumerate() {
        let p = footstep.pose;
        let _ = writeln!(
            s,
            "  footstep {k}: {} sole to ({:.3}, {:.3}, yaw {:.4}): {:.3} m ahead of the {} sole, {:.3} m beside it, turned {:.4} rad",
            footstep.foot.name(),
            p.x,
            p.y,
            p.yaw,
            rel.length,
            rel.stance.name(),
            rel.width,
            rel.yaw
        );
        if let Some(o) = overrides.iter().find(|o| o.footstep == k) {
            let step = o.applied_to(template);
            let ds = o.double_support.map(|d| format!(", then {d} s of double support")).unwrap_or_default();
            let _ = writeln!(s, "    overridden: {}{ds}", motion(&step));
            if o.upper_body.is_some() {
                upper_body(&mut s, &step);
            }
        }
    }
    let phases = walk.phases();
    let _ = writeln!(s, "phases: {}, {:.3} s in all", phases.len(), walk.duration());
    let mut t = 0.0;
    for (i, phase) in phases.iter().enumerate() {
        let what = match (phase.support, phase.footstep) {
            (PhaseSupport::Double, None) => "double support, from rest".to_owned(),
            (PhaseSupport::Double, Some(k)) if k + 1 == footsteps.len() => {
                format!("double support after footstep {k}, to rest")
            }
            (PhaseSupport::Double, Some(k)) => format!("double support after footstep {k}"),
            (PhaseSupport::Single(stance), Some(k)) => {
                format!("single support on the {} sole, footstep {k}", stance.name())
            }
            (PhaseSupport::Single(stance), None) => format!("single support on the {} sole", stance.name()),
        };
        let _ = writeln!(s, "  {i}: {:.3} -> {:.3} s ({} s): {what}", t, t + phase.duration, phase.duration);
        t += phase.duration;
    }
    let (_, facts) = robot_facts(spec, robot).map_err(|e| problem_error(BuildError::Robot(e)))?;
    let [lx, ly, _] = facts.left_sole_in_right;
    let _ = writeln!(
        s,
        "robot: CoM {:.3} m above the stance sole with straight legs (zero pose); left sole at ({lx:.3}, {ly:.3}) m from the right one; legs from the pelvis: left {}, right {}",
        facts.straight_leg_com_height,
        facts.legs[0].join(" "),
        facts.legs[1].join(" ")
    );
    let e = walk_output_estimate(&walk);
    let _ = writeln!(
        s,
        "output: the whole walk, {} samples at {} s (at most {} on this robot): about {} of memory, trajectory.csv up to about {} ({} columns)",
        e.samples,
        spec.sample_period,
        e.max_samples,
        human_bytes(e.memory_bytes),
        human_bytes(e.csv_bytes),
        e.csv_columns
    );
    let _ = writeln!(s, "rest to rest by Newton on the whole walk, tolerance {:e}", spec.solver.tolerance);
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use egait_test_support::files::specs_dir;

    #[test]
    fn the_optimize_and_sweep_blocks_are_printed() {
        let dir = egait_test_support::files::scratch_dir("egait-check-unit", "optimize");
        let spec = dir.join("optimize.ron");
        std::fs::write(
            &spec,
            r#"(
    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05)],
    optimize: (
        variables: [(place: "com_height", min: 0.6, max: 0.68), (place: "upper_body.RShoulderPitch", min: -0.5, max: 2.0)],
        objective: Speed,
        constraints: (zmp_margin: 0.01, swing_clearance: 0.02, joints: [(joint: "RKneePitch", effort: 80.0)]),
        max_evaluations: 60,
    ),
    sweep: (axes: [(place: "length", from: 0.1, to: 0.3, count: 5), (place: "duration", from: 0.4, to: 0.6, count: 3)]),
)"#,
        )
        .unwrap();
        let text = check(&spec).unwrap();
        for part in [
            "optimize (egait run): Speed (the mean forward speed [m/s]) maximized, 2 variable(s), at most 60 evaluations, first steps 0.2 and tolerance 0.001 of each range, at most 3 restarts",
            "  com_height: start 0.65 m, within [0.6, 0.68] m",
            "  upper_body.RShoulderPitch: start 0 rad, within [-0.5, 2] rad",
            "  constraints: joint position limits; effort limits; ZMP at least 0.01 m inside the sole; friction cone and Fz > 0; swing sole at least 0.02 m high; RKneePitch: effort 80 N m",
            "sweep (egait sweep): 2 axes, 15 points",
            "  length: 5 values [m]: 0.1, 0.15, 0.2, 0.25, 0.3",
            "  duration: 3 values [s]: 0.4, 0.5, 0.6",
            "  constraints: joint position limits; effort limits; ZMP at least 0.02 m inside the sole; friction cone and Fz > 0",
        ] {
            assert!(text.contains(part), "{part:?} missing from:\n{text}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_walk_prints_its_footsteps_and_phases() {
        let text = check(&specs_dir().join("romeo_walk.ron")).unwrap();
        for part in [
            "walk `romeo_walk` on romeo (the embedded ROMEO, 31 DoF), from standing to standing",
            "template step: T 0.5 s, z0 0.65 m, hz 0.05 m, bump 0 m, landing 0 m/s, cycloid, ZMP path x (-0.02, 0.05), y (0.0, 0.0, 0.0)",
            "footsteps: 10, straight ahead 2.7 m; limits: steps of at most 0.3 m, soles 0.15 m apart",
            "  footstep 0: left sole to (0.300, 0.075, yaw 0.0000): 0.300 m ahead of the right sole, 0.150 m beside it",
            "  footstep 9: right sole to (2.700, -0.075, yaw 0.0000): 0.000 m ahead of the left sole",
            "phases: 21, 7.900 s in all",
            "  0: 0.000 -> 1.000 s (1 s): double support, from rest",
            "  1: 1.000 -> 1.500 s (0.5 s): single support on the right sole, footstep 0",
            "  2: 1.500 -> 1.600 s (0.1 s): double support after footstep 0",
            "  20: 6.900 -> 7.900 s (1 s): double support after footstep 9, to rest",
            "output: the whole walk, 7921 samples at 0.001 s",
        ] {
            assert!(text.contains(part), "{part:?} missing from:\n{text}");
        }
        assert!(!text.contains("periodicity"), "{text}");
        assert!(!text.contains("optimize"), "{text}");
        let speeds = check(&specs_dir().join("romeo_walk_speeds.ron")).unwrap();
        assert!(
            speeds.contains(
                "footsteps: 6, explicit, from standing on the left sole at (0.000, 0.075, yaw 0.0000)"
            ),
            "{speeds}"
        );
    }
}
