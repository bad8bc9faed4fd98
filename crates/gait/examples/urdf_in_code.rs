//! A periodic gait of a robot loaded from a URDF path, set up in code: Unitree G1, whose URDF
//! has no sole frame, so each sole is its ankle roll link with a fixed offset (35 mm down, to
//! the bottom of its contact spheres); the support polygon is their hull. Prints x-*, the
//! ZMP error and the worst torque against its URDF limit.
//!
//! Run: `cargo run --release -p egait-gait --example urdf_in_code [-- path/to/robot.urdf]`
//! (default: the G1 of `tests/robots/g1`, BSD-3, from example-robot-data). Another robot
//! needs its own pelvis, soles and polygon: `egait init robot.urdf` measures them.

use egait_gait::problem::{Contact, GaitProblem, SolverOptions, Step};
use egait_gait::robot::{RobotSetup, SoleFrame, WalkingRobot};
use egait_gait::run::generate;
use egait_rbd::urdf::UrdfRobot;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args_os().nth(1).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/robots/g1/g1_29dof_rev_1_0.urdf")
    });
    let urdf = UrdfRobot::from_file(&path)?;
    let sole = |link: &str| SoleFrame::Offset { link: link.to_owned(), xyz: [0.0, 0.0, -0.035] };
    let setup = RobotSetup::new("pelvis", sole("left_ankle_roll_link"), sole("right_ankle_roll_link"));
    let robot = WalkingRobot::new(&urdf, &setup)?;

    // What `egait init` proposes for G1: 14 cm steps of 0.65 s, the feet 0.237 m apart, the
    // CoM at 93% of its straight-leg height.
    let step = Step::new(0.14, 0.237, 0.65, 0.653, 0.04);
    let contact = Contact {
        sole_polygon: vec![[-0.05, -0.025], [0.12, -0.03], [0.12, 0.03], [-0.05, 0.025]],
        ..Contact::default()
    };
    let solver = SolverOptions { time_budget: 60.0, ..SolverOptions::default() };
    let problem = GaitProblem::builder(robot).step(step).contact(contact).solver(solver).build()?;

    let gait = generate(&problem)?;
    let p = gait.periodic.as_ref().expect("a periodic gait");
    let x = p.end_state.to_array();
    println!(
        "{} from {} ({} DoF, {:.2} kg), {}",
        gait.robot,
        path.display(),
        gait.joint_names.len(),
        gait.mass,
        p.method_description()
    );
    println!("  x-* [{:.6}, {:.6}, {:.6}, {:.6}], residual {:.1e}", x[0], x[1], x[2], x[3], p.residual);
    println!(
        "  ZMP max error {:.1e} m, min margin in the sole {:.4} m",
        gait.feasibility.zmp_max_error, gait.feasibility.zmp_min_margin
    );
    // The URDF effort limit of each joint, in q order (the order of every joint vector).
    let model = problem.robot().left.task.model();
    let limits: Vec<Option<f64>> = model.joints().iter().map(|j| j.limits.map(|l| l.effort)).collect();
    let worst = gait
        .feasibility
        .torque_max_abs
        .iter()
        .zip(&limits)
        .filter_map(|((name, tau), limit)| limit.filter(|l| *l > 0.0).map(|l| (name, tau / l)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((name, ratio)) = worst {
        println!("  worst torque: {name} at {ratio:.2} of its URDF effort limit");
    }
    Ok(())
}
