//! Writes the tree egait builds for a rooting as a URDF of its own, rooted at the chosen link
//! (`Model::to_urdf`):
//! `cargo run --release -p egait-rbd --example rooted_urdf -- ROBOT.urdf ROOT_LINK > rooted.urdf`.
//!
//! Another library loads it as the same tree with the same bodies in the same order, so that
//! both can be timed and compared on one tree: Pinocchio roots a model at the URDF's root link
//! only, and egait's gaits root the robot at its stance sole (`crates/rbd/benches/pinocchio`).
use egait_rbd::{Model, Rooting};

fn main() -> std::process::ExitCode {
    // The error as a sentence (file, line, what is accepted), not as its Debug form.
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rooted_urdf: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(root)) = (args.next(), args.next()) else {
        return Err("usage: rooted_urdf ROBOT.urdf ROOT_LINK".into());
    };
    let model = Model::from_urdf_file(&path, &Rooting::fixed(&root))?;
    print!("{}", model.to_urdf());
    Ok(())
}
