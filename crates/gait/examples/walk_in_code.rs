//! A walk from standing to standing on the embedded ROMEO, built in code: a straight
//! footstep plan, the Case I step as every footstep's template with the ZMP rolling from heel
//! to toe, 0.1 s double supports between the steps, 1 s at rest at both ends (the walk of
//! `specs/romeo_walk.ron` for the default arguments).
//!
//! `cargo run --release -p egait-gait --example walk_in_code [distance] [max_length]`
//! (defaults 2.7 m and 0.3 m: 9 steps of 0.3 m and the closing step).

use egait_gait::footsteps::{FootstepPlan, StepLimits};
use egait_gait::problem::{DesiredZmp, JointTarget, Step, WalkProblem};
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::{GroundPose, Stance};
use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let distance = args.first().copied().unwrap_or(2.7);
    let max_length = args.get(1).copied().unwrap_or(0.3);
    let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
    let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;
    let limits = StepLimits { max_length, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let plan = FootstepPlan::straight(GroundPose::default(), distance, &limits)?;
    // Case I's step (S, D, T, z0, hz and the arms of Table 2); the plan gives each footstep's
    // length, width and turn.
    let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05)
        .with_zmp(DesiredZmp::Path { x: [-0.02, 0.05], y: [0.0, 0.0, 0.0] });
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
    let problem = WalkProblem::builder(robot, plan, step).double_support(0.1).build()?;
    println!(
        "{} footsteps, {} phases, {:.2} s from rest to rest",
        problem.steps().len(),
        problem.phases().len(),
        problem.duration()
    );
    let gait = egait_gait::run::generate_walk(&problem)?;
    let walk = gait.walk.as_ref().expect("a walk");
    let f = &gait.feasibility;
    println!(
        "solved and sampled in {:.3} s: {} Newton iterations, residual {:.1e}, rest residual {:.1e}",
        gait.solve_seconds, walk.iterations, walk.residual, walk.rest_residual
    );
    println!(
        "{} samples: ZMP error {:.1e} m (independent RNEA), ZMP margin {:.4} m; left foot: CoP margin {:.4} m, Fz >= {:.1} N; right foot: CoP margin {:.4} m, Fz >= {:.1} N",
        gait.samples.len(),
        f.zmp_max_error,
        f.zmp_min_margin,
        f.feet.left.cop_min_margin,
        f.feet.left.fz_min,
        f.feet.right.cop_min_margin,
        f.feet.right.fz_min,
    );
    Ok(())
}
