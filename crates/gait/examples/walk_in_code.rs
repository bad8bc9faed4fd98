//! A walk from standing to standing on the embedded ROMEO, built in code: a straight
//! footstep plan, the Case I step as the template, double supports between the steps.
//!
//! `cargo run --release -p egait-gait --example walk_in_code [distance] [max_length]`

use egait_gait::footsteps::{FootstepPlan, StepLimits};
use egait_gait::problem::{JointTarget, Step, WalkProblem};
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::walking::solve_walk;
use egait_gait::{GroundPose, Stance};
use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let distance = args.first().copied().unwrap_or(0.6);
    let max_length = args.get(1).copied().unwrap_or(0.3);
    let urdf = UrdfRobot::from_str(ROMEO_URDF)?;
    let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo())?;
    let limits = StepLimits { max_length, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let plan = FootstepPlan::straight(GroundPose::default(), distance, &limits)?;
    if std::env::var_os("EGAIT_WALK_DEBUG").is_some() {
        for r in plan.relative_steps() {
            eprintln!("{r:?}");
        }
    }
    let mut step = Step::new(0.3, 0.15, 0.5, 0.65, 0.05);
    if let Ok(x) = std::env::var("ZMPX") {
        let x: Vec<f64> = x.split(',').map(|v| v.parse()).collect::<Result<_, _>>()?;
        step = step.with_zmp(egait_gait::problem::DesiredZmp::Path { x: [x[0], x[1]], y: [0.0; 3] });
    }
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
    let mut solver = egait_gait::problem::SolverOptions::walk();
    if let Ok(k) = std::env::var("SEGMENTS") {
        solver.segments = k.parse()?;
    }
    if let Some(rtol) = args.get(2) {
        solver.rtol = *rtol;
        solver.atol = rtol / 10.0;
        solver.tolerance = rtol * 10.0;
    }
    let mut contact = egait_gait::problem::Contact::default();
    if let Ok(m) = std::env::var("MARGIN") {
        contact.zmp_margin = m.parse()?;
    }
    let problem = WalkProblem::builder(robot, plan, step)
        .contact(contact)
        .double_support(std::env::var("DS").ok().and_then(|v| v.parse().ok()).unwrap_or(0.2))
        .solver(solver)
        .build()?;
    println!(
        "{} footsteps, {} phases, {:.2} s",
        problem.steps().len(),
        problem.phases().len(),
        problem.duration()
    );
    let started = Instant::now();
    let (walk, first) = solve_walk(&problem)?;
    println!(
        "solved in {:.3} s: {} iterations ({} Jacobians, {} held ZMP points), residual {:.2e}, rest {:.2e}, history {:?}, max ZMP shift {:.4} m",
        started.elapsed().as_secs_f64(),
        walk.iterations,
        walk.jacobians,
        walk.held_points,
        walk.residual,
        walk.rest_residual,
        walk.residual_history,
        walk.zmp_max_shift(first)
    );
    let gait = egait_gait::run::generate_walk(&problem)?;
    let f = &gait.feasibility;
    println!(
        "generated in {:.3} s: {} samples, ZMP error {:.2e} m, ZMP margin {:.4} m, feet CoP margins {:.4} / {:.4} m, Fz min {:.1} / {:.1} N, friction {:.3}",
        gait.solve_seconds,
        gait.samples.len(),
        f.zmp_max_error,
        f.zmp_min_margin,
        f.feet.left.cop_min_margin,
        f.feet.right.cop_min_margin,
        f.feet.left.fz_min,
        f.feet.right.fz_min,
        f.friction_ratio_max
    );
    let worst = f.torque_max_abs.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    println!("worst torque {} {:.1} N m; over limit: {:?}", worst.0, worst.1, f.torque_over_limit);
    Ok(())
}
