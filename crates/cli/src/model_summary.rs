//! `egait model`: what a URDF holds, as the dynamics sees it.

use crate::exit::CliError;
use egait_rbd::urdf::UrdfRobot;
use egait_rbd::{Data, JointKind, Model, Rooting, center_of_mass, frame_pose};
use std::fmt::Write;
use std::path::Path;

/// Loads the URDF (or the embedded ROMEO) and renders its summary.
pub fn run(urdf: Option<&Path>) -> Result<String, CliError> {
    let robot_err = |source| CliError::Robot { path: urdf.map(Path::to_owned), source };
    let (robot, origin) = match urdf {
        Some(path) => (UrdfRobot::from_file(path).map_err(robot_err)?, path.display().to_string()),
        None => (
            UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).map_err(robot_err)?,
            "embedded ROMEO (assets/romeo/romeo_small.urdf)".to_owned(),
        ),
    };
    let root = robot.links[robot.root_link].name.clone();
    let model = Model::new(&robot, &Rooting::fixed(&root)).map_err(robot_err)?;
    Ok(render(&model, &origin))
}

/// Soles: frames whose name says so (`*sole*`), the convention of most humanoid URDFs.
fn sole_frames(model: &Model) -> Vec<usize> {
    (0..model.frames.len()).filter(|&f| model.frames[f].name.to_lowercase().contains("sole")).collect()
}

fn render(model: &Model, origin: &str) -> String {
    let mut data = Data::new(model);
    let q = vec![0.0; model.nq()];
    let com = center_of_mass(model, &mut data, &q);
    let root = &model.frames[model.root_frame].name;
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(w, "robot: {}", model.name);
    let _ = writeln!(w, "source: {origin}");
    let _ = writeln!(w, "dof: {}", model.nq());
    let _ = writeln!(w, "mass: {:.3} kg", model.total_mass());
    let _ = writeln!(w, "root link: {root}");
    let _ =
        writeln!(w, "com at the zero pose, in {root}: [{:.4}, {:.4}, {:.4}] m", com.x(), com.y(), com.z());
    let _ = writeln!(w, "bodies: {} (fixed links merged), frames: {}", model.n_bodies(), model.frames.len());
    let soles = sole_frames(model);
    if soles.is_empty() {
        let _ = writeln!(w, "soles: none named *sole*; give sole frames as link + offset in the gait spec");
    } else {
        let _ = writeln!(w, "soles (position in {root} at the zero pose):");
        for f in soles {
            let p = frame_pose(model, &data, f).trans;
            let body = &model.body_names[model.frames[f].body];
            let _ = writeln!(
                w,
                "  {:<10} on {:<12} [{:.4}, {:.4}, {:.4}] m",
                model.frames[f].name,
                body,
                p.x(),
                p.y(),
                p.z()
            );
        }
    }
    let _ = writeln!(w, "joints ({}), in URDF order (the order of every joint vector):", model.nq());
    let _ = writeln!(
        w,
        "  {:>3}  {:<16} {:<10} {:>9} {:>9} {:>8} {:>8}  parent -> child",
        "#", "name", "type", "lower", "upper", "effort", "velocity"
    );
    for (k, j) in model.joints.iter().enumerate() {
        let kind = match (j.kind, j.continuous) {
            (JointKind::Revolute, true) => "continuous",
            (JointKind::Revolute, false) => "revolute",
            (JointKind::Prismatic, _) => "prismatic",
        };
        let (lo, hi, effort, vel) = match j.limits {
            Some(l) => (
                format!("{:.4}", l.lower),
                format!("{:.4}", l.upper),
                format!("{:.3}", l.effort),
                format!("{:.3}", l.velocity),
            ),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        let _ = writeln!(
            w,
            "  {k:>3}  {:<16} {kind:<10} {lo:>9} {hi:>9} {effort:>8} {vel:>8}  {} -> {}",
            j.name, j.parent_link, j.child_link
        );
    }
    if !model.warnings.is_empty() {
        let _ = writeln!(w, "warnings ({}):", model.warnings.len());
        for warning in &model.warnings {
            let _ = writeln!(w, "  {warning}");
        }
    }
    out
}
