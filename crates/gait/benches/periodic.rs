//! Criterion benchmark of the periodic-orbit search on ROMEO.
//!
//! `periodic_search/romeo_case1`: `find_orbit` of the paper's Case I end to end (the LIP
//! seed, the mirror search by multiple shooting, then the two-step refinement on the real
//! left and right models), the walking robot built once outside the timed loop. Target: well
//! under 1 s.
//!
//! Run: `cargo bench -p egait-gait -- --warm-up-time 1 --measurement-time 10`.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use egait_gait::problem::{GaitProblem, paper};
use egait_gait::robot::{RobotSetup, WalkingRobot};
use egait_gait::search::find_orbit;
use egait_rbd::urdf::UrdfRobot;
use std::hint::black_box;

/// The paper's Case I (section 6.1, Tables 1-2), built in code.
fn case1(robot: WalkingRobot) -> GaitProblem {
    GaitProblem::builder(robot).step(paper::case1_step()).build().expect("Case I is a valid problem")
}

fn benches(c: &mut Criterion) {
    let urdf = UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).expect("ROMEO");
    let robot = WalkingRobot::new(&urdf, &RobotSetup::romeo()).expect("ROMEO walks");
    let problem = case1(robot);
    let mut group = c.benchmark_group("periodic_search");
    // Each iteration takes a few tenths of a second: ten samples of equal iteration counts
    // (flat sampling) fit the measurement time, where the default linear ramp needs 55.
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.bench_function("romeo_case1", |b| {
        b.iter(|| find_orbit(black_box(&problem)).expect("Case I has an orbit"))
    });
    group.finish();
}

criterion_group!(periodic, benches);
criterion_main!(periodic);
