//! `egait check`: parse and validate a spec, and say what would run.

use crate::exit::CliError;
use egait_gait::problem::{JointTarget, Phase, ReducedModel, SwingShape};
use egait_gait::spec::{RobotSource, ZmpSpec, human_bytes, load_spec, output_estimate, robot_facts};
use std::fmt::Write;
use std::path::Path;

/// Validates the spec at `path`; returns the description to print.
pub fn check(path: &Path) -> Result<String, CliError> {
    let (spec, robot, warnings) = load_spec(path)?;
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
        let shape = match st.swing {
            SwingShape::Cycloid => "cycloid",
            SwingShape::Polynomial => "polynomial",
        };
        let zmp = match &st.zmp {
            ZmpSpec::Fixed(x, y) => format!("fixed ({x}, {y})"),
            ZmpSpec::Path { x, y } => format!("path x {:?}, y {:?}", x, y),
        };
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
    for w in &warnings {
        let _ = writeln!(s, "{w}");
    }
    Ok(s)
}
