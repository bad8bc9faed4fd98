//! Prints the joint-space inertia matrix of a URDF rooted (fixed) at a link, at a fixed
//! joint state, as JSON (`joints`: names in `q` order, `q`, `mass_matrix`: rows), so that
//! another library can be checked against it on the same tree:
//! `cargo run --release -p egait-rbd --example mass_matrix -- ROBOT.urdf ROOT_LINK`.
//!
//! The state is `q_j = 0.8 sin(1.7 j + 0.4)`, the same for every rooting (one joint vector
//! drives them all), so a second program can rebuild it from the names alone.
use egait_rbd::{Data, Model, Rooting, crba};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(path), Some(root)) = (args.next(), args.next()) else {
        return Err("usage: mass_matrix ROBOT.urdf ROOT_LINK".into());
    };
    let model = Model::from_urdf_file(&path, &Rooting::fixed(&root))?;
    let q: Vec<f64> = (0..model.nq()).map(|j| 0.8 * (1.7 * j as f64 + 0.4).sin()).collect();
    let mut data = Data::new(&model);
    let a = crba(&model, &mut data, &q);
    let names: Vec<String> = model.joints().iter().map(|j| json_string(&j.name)).collect();
    let numbers =
        |v: &mut dyn Iterator<Item = f64>| v.map(|x| format!("{x:e}")).collect::<Vec<_>>().join(", ");
    let rows: Vec<String> =
        (0..a.nrows()).map(|r| format!("[{}]", numbers(&mut (0..a.ncols()).map(|c| a[(r, c)])))).collect();
    println!(
        "{{\"joints\": [{}], \"q\": [{}], \"mass_matrix\": [{}]}}",
        names.join(", "),
        numbers(&mut q.iter().copied()),
        rows.join(", ")
    );
    Ok(())
}

/// `text` as a JSON string: quoted, with quotes, backslashes and control characters escaped.
fn json_string(text: &str) -> String {
    let mut out = String::from("\"");
    for ch in text.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if u32::from(c) < 0x20 => out.push_str(&format!("\\u{:04x}", u32::from(c))),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
