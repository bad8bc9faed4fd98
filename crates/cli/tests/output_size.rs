//! The plots and the animation stay small whatever the sample count (issue 9, section 2):
//! 20k+ samples in one long step, and in 10,000 short steps (the most `output_steps`
//! allows), give SVGs under 1 MB and a page under 2.5 MB, while the decimation keeps a
//! one-sample peak visible. (Before the bound, 1,000 steps of 21 samples made a 10 MB
//! `torques.svg`, and the page grew with the body count.)

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;
#[allow(dead_code)] // each test uses some of the synthetic results
#[path = "support/synthetic.rs"]
mod synthetic;

use egait_gait::spec::Draw;
use egait_test_support::files::scratch_path;
use output::animation::frame_budget;
use output::write_outputs;
use std::path::PathBuf;

/// The largest SVG accepted [bytes].
const MAX_SVG: u64 = 1_000_000;
/// The largest animation page accepted [bytes].
const MAX_PAGE: u64 = 2_500_000;

fn scratch(tag: &str) -> PathBuf {
    scratch_path("egait-output-size", tag)
}

/// Writes the outputs of `r` and returns (file name, size) of the plots and the page.
fn sizes(r: &egait_gait::GaitResult, tag: &str) -> Vec<(String, u64)> {
    let base = scratch(tag);
    let files = write_outputs(r, tag, &Draw::default(), &base.join("out")).unwrap();
    let out = files
        .iter()
        .filter(|f| !f.ends_with("trajectory.csv") && !f.ends_with("summary.json"))
        .map(|f| {
            let len = std::fs::metadata(f).unwrap().len();
            eprintln!("{tag}: {len:>9} bytes  {}", f.file_name().unwrap().to_string_lossy());
            (f.file_name().unwrap().to_string_lossy().into_owned(), len)
        })
        .collect();
    std::fs::remove_dir_all(&base).unwrap();
    out
}

fn assert_small(sizes: &[(String, u64)], tag: &str) {
    assert_eq!(sizes.len(), 5, "{tag}: four plots and the page");
    for (name, len) in sizes {
        let max = if name.ends_with(".svg") { MAX_SVG } else { MAX_PAGE };
        assert!(*len < max, "{tag}: {name} is {len} bytes (at most {max})");
    }
}

/// One step of 20 s at 1 ms: 20,001 samples, one polyline per series.
#[test]
fn twenty_thousand_samples_in_one_step_make_small_files() {
    let r = synthetic::walk(1, 20.0, 0.001);
    assert_eq!(r.samples.len(), 20_001);
    assert_small(&sizes(&r, "one_step"), "one step");
}

/// 10,000 steps of 2 ms at 1 ms: 30,000 samples, more steps than pixels.
#[test]
fn ten_thousand_short_steps_make_small_files() {
    let r = synthetic::walk(10_000, 0.002, 0.001);
    assert_eq!(r.samples.len(), 30_000);
    assert_small(&sizes(&r, "many_steps"), "10,000 steps");
}

/// A walk of 1,000 steps from standing to standing (2,001 phases, 1,002 footprints): its
/// double supports, footprints and foot CoPs do not grow the files past the bounds either.
#[test]
fn a_thousand_step_walk_makes_small_files() {
    let r = synthetic::standing_walk(1000, 0.01);
    assert_eq!(r.walk.as_ref().unwrap().phases.len(), 2001);
    assert_small(&sizes(&r, "long_walk"), "1,000-step walk");
}

/// A one-sample torque spike among 20k samples survives the decimation: the torque axis
/// reaches 1000 N m (the synthetic gait's torques stay under 100 N m). Tick labels are SVG
/// text elements with the label on a line of its own.
#[test]
fn a_one_sample_peak_survives_the_decimation() {
    let mut r = synthetic::walk(1, 20.0, 0.001);
    let tick = ">\n1000\n<";
    let base = scratch("peak");
    let plain = write_outputs(&r, "peak", &Draw::default(), &base).unwrap();
    let torques = plain.iter().find(|f| f.ends_with("torques.svg")).unwrap();
    assert!(!std::fs::read_to_string(torques).unwrap().contains(tick), "no 1000 N m tick without the spike");
    let knee = r.joint_names.iter().position(|n| n == "RKneePitch").unwrap();
    r.samples[12_345].tau[knee] = 1000.0;
    write_outputs(&r, "peak", &Draw::default(), &base).unwrap();
    let svg = std::fs::read_to_string(base.join("torques.svg")).unwrap();
    assert!(svg.contains(tick), "the spike sets the axis; tick labels: {:?}", numbers_in_text(&svg));
    std::fs::remove_dir_all(&base).unwrap();
}

/// The page's frames are capped by time (120 per second of motion), by count and by the
/// number of body positions.
#[test]
fn the_animation_frames_are_capped() {
    let r = synthetic::walk(12, 0.5, 0.001);
    assert_eq!(frame_budget(&r), 721, "6 s at 120 frames per second, both ends");
    let long = synthetic::walk(1, 30.0, 0.01);
    assert_eq!(frame_budget(&long), 2000);
    let mut many_bodies = synthetic::walk(1, 0.5, 0.001);
    many_bodies.body_parents = vec![0; 7000];
    assert_eq!(frame_budget(&many_bodies), 9, "64 000 body positions / 7000 bodies");
    many_bodies.body_parents = vec![0; 40_000];
    assert_eq!(frame_budget(&many_bodies), 2, "never fewer than the two ends");
}

/// The numbers written as SVG text (tick labels), for a failure message.
fn numbers_in_text(svg: &str) -> Vec<&str> {
    svg.split('>')
        .filter_map(|s| s.split('<').next().map(str::trim))
        .filter(|t| !t.is_empty() && t.parse::<f64>().is_ok())
        .collect()
}
