//! `egait check`: parse and validate a spec, and say what would run.

use crate::exit::CliError;
use egait_gait::spec::{JointTarget, ModelKind, Phase, RobotSource, SwingShape, ZmpSpec, load_spec};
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
        ModelKind::Essential => "essential model",
        ModelKind::Lip => "3D LIP (replayed on the complete model)",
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
    let samples_per_step = spec
        .steps
        .iter()
        .map(|st| (st.duration / spec.sample_period).round() as usize + 1)
        .max()
        .unwrap_or(0);
    let _ = writeln!(
        s,
        "output: {} steps, about {} samples at {} s; periodicity by {:?}, tolerance {:e}",
        spec.output_steps,
        samples_per_step * spec.output_steps,
        spec.sample_period,
        spec.solver.symmetry,
        spec.solver.tolerance
    );
    for w in &warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    Ok(s)
}
