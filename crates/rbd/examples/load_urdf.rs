//! Loads a URDF and roots it at its root link, printing the times taken:
//! `cargo run --release -p egait-rbd --example load_urdf -- ROBOT.urdf`.
use egait_rbd::{Model, Rooting, UrdfRobot};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args().nth(1).ok_or("usage: load_urdf ROBOT.urdf [ROOT_LINK]")?;
    let t = Instant::now();
    let robot = UrdfRobot::from_file(&path)?;
    let parsed = t.elapsed();
    let root = std::env::args().nth(2).unwrap_or_else(|| robot.links[robot.root_link].name.clone());
    let t = Instant::now();
    let model = Model::new(&robot, &Rooting::fixed(&root))?;
    let rooted = t.elapsed();
    println!(
        "{path}: {} links, {} joints, {} moving; mass {:.3} kg; {} warnings; read {parsed:.3?}, rooted at `{root}` {rooted:.3?}",
        robot.links.len(),
        robot.joints.len(),
        model.nq(),
        model.total_mass(),
        robot.warnings.len()
    );
    for w in &robot.warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
