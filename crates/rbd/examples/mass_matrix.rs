//! Prints the joint-space inertia matrix of a URDF rooted (fixed) at a link, at a fixed
//! joint state, as JSON (`joints`: names in `q` order, `q`, `mass_matrix`: rows), so that
//! another library can be checked against it on the same tree:
//! `cargo run --release -p egait-rbd --example mass_matrix -- ROBOT.urdf ROOT_LINK`.
//!
//! The state is `q_j = 0.8 sin(1.7 j + 0.4)`, the same for every rooting (one joint vector
//! drives them all), so a second program can rebuild it from the names alone.
use egait_rbd::{Data, Model, Rooting, crba};

fn main() -> std::process::ExitCode {
    // The error as a sentence (file, line, what is accepted), not as its Debug form.
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mass_matrix: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(root)) = (args.next(), args.next()) else {
        return Err("usage: mass_matrix ROBOT.urdf ROOT_LINK".into());
    };
    let model = Model::from_urdf_file(&path, &Rooting::fixed(&root))?;
    let q: Vec<f64> = (0..model.nq()).map(|j| 0.8 * (1.7 * j as f64 + 0.4).sin()).collect();
    let mut data = Data::new(&model);
    let a = crba(&model, &mut data, &q);
    let rows: Vec<Vec<f64>> = (0..a.nrows()).map(|r| (0..a.ncols()).map(|c| a[(r, c)]).collect()).collect();
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    println!("{}", serde_json::json!({ "joints": names, "q": q, "mass_matrix": rows }));
    Ok(())
}
