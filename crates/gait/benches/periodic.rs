//! Criterion benchmark of the periodic-orbit search on ROMEO.
//!
//! `periodic_search/romeo_case1`: `find_orbit` of the paper's Case I end to end (the LIP
//! seed, the mirror search by multiple shooting, then the two-step refinement on the real
//! left and right models), the walking robot built once outside the timed loop. Target: well
//! under 1 s.
//!
//! Run: `cargo bench -p egait-gait -- --warm-up-time 1 --measurement-time 10`.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use egait_gait::robot::WalkingRobot;
use egait_gait::search::find_orbit;
use egait_gait::spec::GaitSpec;
use egait_rbd::urdf::UrdfRobot;
use std::hint::black_box;

/// The paper's Case I (section 6.1, Tables 1-2).
const CASE1: &str = r#"(
    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05,
        upper_body: [("RShoulderPitch", Constant(1.7)), ("RShoulderYaw", Constant(0.2)),
            ("RElbowYaw", Constant(0.05)), ("LShoulderPitch", Constant(1.7)),
            ("LShoulderYaw", Constant(-0.2)), ("LElbowYaw", Constant(-0.05))])],
)"#;

fn benches(c: &mut Criterion) {
    let urdf = UrdfRobot::from_str(egait_rbd::robots::ROMEO_URDF).expect("ROMEO");
    let spec: GaitSpec = ron::from_str(CASE1).expect("Case I");
    let robot = WalkingRobot::new(&urdf, &spec).expect("ROMEO walks");
    let mut group = c.benchmark_group("periodic_search");
    // Each iteration takes a few tenths of a second: ten samples of equal iteration counts
    // (flat sampling) fit the measurement time, where the default linear ramp needs 55.
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.bench_function("romeo_case1", |b| {
        b.iter(|| find_orbit(black_box(&spec), black_box(&robot)).expect("Case I has an orbit"))
    });
    group.finish();
}

criterion_group!(periodic, benches);
criterion_main!(periodic);
