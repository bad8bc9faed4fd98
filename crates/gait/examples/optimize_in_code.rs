//! The paper's Case I step (S = 0.3 m, T = 0.5 s) with its free numbers optimized to bring
//! the worst joint torque down against its URDF effort limit, in code.
//!
//! `cargo run --release -p egait-gait --example optimize_in_code [max_evaluations]`

use egait_gait::optimize::{
    Constraints, Objective, Optimization, OptimizerOptions, Place, Variable, optimize,
};
use egait_gait::problem::{GaitProblem, SolverOptions, SymmetryMethod, paper};
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_rbd::{robots::ROMEO_URDF, urdf::UrdfRobot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let max_evaluations = std::env::args().nth(1).map_or(Ok(60), |s| s.parse())?;
    let robot = WalkingRobot::new(&UrdfRobot::from_str(ROMEO_URDF)?, &RobotSetup::romeo())?;
    let solver = SolverOptions { symmetry: SymmetryMethod::MirrorThenTwoStep, ..SolverOptions::default() };
    let problem = GaitProblem::builder(robot).step(paper::case1_step()).solver(solver).build()?;
    let variables = vec![
        Variable::new(Place::ComHeight, 0.58, 0.68),
        Variable::new(Place::PelvisPitch, -0.2, 0.3),
        Variable::new(Place::ZmpX, -0.03, 0.06),
        Variable::new(Place::SwingHeight, 0.02, 0.06),
        Variable::new(Place::Joint("RShoulderPitch".into()), 0.0, 2.0),
        Variable::new(Place::Joint("LShoulderPitch".into()), 0.0, 2.0),
    ];
    let constraints = Constraints { effort_limits: false, joint_limits: false, ..Constraints::default() };
    let options = OptimizerOptions { max_evaluations, ..OptimizerOptions::default() };
    let optimization =
        Optimization::new(problem, variables, Objective::MaxTorqueRatio, constraints, options)?;
    let optimized = optimize(&optimization)?;
    let r = &optimized.report;
    println!(
        "worst torque ratio {:.3} -> {:.3} in {} evaluations ({} failed), {:.1} s, {}",
        r.start_objective, r.objective_value, r.evaluations, r.failed_evaluations, r.seconds, r.status
    );
    for v in &r.variables {
        println!(
            "  {:<28} {:>9.4} -> {:>9.4}  [{}, {}]",
            v.place.to_string(),
            v.start,
            v.value,
            v.min,
            v.max
        );
    }
    for c in r.constraints.iter().filter(|c| c.margin < 0.5) {
        println!("  {:<28} {:>9.4} (bound {}, margin {:.3})", c.name, c.value, c.bound, c.margin);
    }
    Ok(())
}
