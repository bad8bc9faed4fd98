//! The paper's Case I as a `GaitProblem` built in code (no RON), on the embedded ROMEO:
//! finds the periodic orbit, samples four steps on the complete model and prints x-* next to
//! the paper's, with the ZMP error of an independent RNEA.
//!
//! Run: `cargo run --release -p egait-gait --example periodic_in_code`

use egait_gait::problem::{GaitProblem, JointTarget, Sampling, Step};
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::run::generate;
use egait_rbd::robots::ROMEO_URDF;
use egait_rbd::urdf::UrdfRobot;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // ROMEO: pelvis `body`, soles `l_sole` / `r_sole`, standard gravity.
    let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
    let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;

    // Table 1: S = 0.3 m, D = 0.15 m, T = 0.5 s, z0 = 0.65 m, hz = 0.05 m; cycloids, the ZMP
    // at the stance ankle. Table 2, Case I: the arms held forward.
    let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
    for (joint, q) in [
        ("RShoulderPitch", 1.7),
        ("RShoulderYaw", 0.2),
        ("RElbowYaw", 0.05),
        ("LShoulderPitch", 1.7),
        ("LShoulderYaw", -0.2),
        ("LElbowYaw", -0.05),
    ] {
        step = step.with_joint(joint, JointTarget::Constant(q));
    }
    let problem =
        GaitProblem::builder(robot).step(step).sampling(Sampling { period: 1e-3, steps: 4 }).build()?;

    let gait = generate(&problem)?;
    let p = gait.periodic.as_ref().expect("a periodic gait");
    let x = p.end_state.to_array();
    let paper = [0.147532, 0.075440, 0.663698, 0.189616];
    println!(
        "Case I on {} ({} DoF, {:.2} kg), {}",
        gait.robot,
        gait.joint_names.len(),
        gait.mass,
        p.method_description()
    );
    println!("  x-*  egait  [{:.6}, {:.6}, {:.6}, {:.6}]", x[0], x[1], x[2], x[3]);
    println!("       paper  [{:.6}, {:.6}, {:.6}, {:.6}]", paper[0], paper[1], paper[2], paper[3]);
    println!(
        "  residual {:.1e} after {} iterations; ZMP max error {:.1e} m over {} samples; solved in {:.2} s",
        p.residual,
        p.iterations,
        gait.feasibility.zmp_max_error,
        gait.samples.len(),
        gait.solve_seconds
    );
    Ok(())
}
