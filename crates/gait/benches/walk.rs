//! Criterion benchmarks of walks from standing to standing on ROMEO.
//!
//! `walk/romeo_10`: `solve_walk` of `specs/romeo_walk.ron` (10 footsteps: 9 Case I steps of
//! 0.3 m and the closing step, 0.1 s double supports, 1 s at rest at both ends, 21 phases,
//! 7.9 s of walking), loaded from the shipped spec. `walk/romeo_40`: the same walk made 40
//! footsteps long (39 steps of 0.3 m and the closing step, 81 phases, 28.9 s). Targets: the
//! 10-step walk under 1 s, the 40-step one at most 4.5 times as long (the cost of the
//! block-banded solve grows linearly with the steps). The walking robot is built outside the
//! timed loop; the solve includes the LIP seed, every Jacobian and every Newton iteration.
//!
//! Run: `cargo bench -p egait-gait --bench walk -- --warm-up-time 1 --measurement-time 20`.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use egait_gait::footsteps::{FootstepPlan, StepLimits};
use egait_gait::problem::WalkProblem;
use egait_gait::spec::{SpecProblem, load_spec};
use egait_gait::walking::solve_walk;
use egait_gait::{GroundPose, Stance};
use std::hint::black_box;
use std::path::Path;

/// The shipped 10-footstep walk, and the same with 40 footsteps.
fn walks() -> (WalkProblem, WalkProblem) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs/romeo_walk.ron");
    let (spec, urdf, _) = load_spec(&path).expect("the shipped walk loads");
    let Ok(SpecProblem::Walk(ten)) = spec.to_run(&urdf) else { panic!("romeo_walk.ron is a walk") };
    let limits = StepLimits { max_length: 0.3, width: 0.15, max_turn: 0.3, first_foot: Stance::Left };
    let plan = FootstepPlan::straight(GroundPose::default(), 39.0 * 0.3, &limits).expect("a straight plan");
    let forty = WalkProblem::builder(ten.shared_robot().clone(), plan, ten.steps()[0].step.clone())
        .double_support(ten.steps()[0].double_support)
        .start_double_support(ten.start_double_support())
        .end_double_support(ten.end_double_support())
        .solver(ten.solver().clone())
        .contact(ten.contact().clone())
        .build()
        .expect("the 40-footstep walk is a valid problem");
    assert_eq!((ten.steps().len(), forty.steps().len()), (10, 40));
    (ten, forty)
}

fn benches(c: &mut Criterion) {
    let (ten, forty) = walks();
    let mut group = c.benchmark_group("walk");
    // Each iteration takes about a second or more: ten samples of equal iteration counts.
    group.sample_size(10).sampling_mode(SamplingMode::Flat);
    group.bench_function("romeo_10", |b| {
        b.iter(|| solve_walk(black_box(&ten)).expect("the 10-step walk solves"))
    });
    group.bench_function("romeo_40", |b| {
        b.iter(|| solve_walk(black_box(&forty)).expect("the 40-step walk solves"))
    });
    group.finish();
}

criterion_group!(walk, benches);
criterion_main!(walk);
