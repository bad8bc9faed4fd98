//! One essential-model right-hand side on ROMEO (Case I), warm IK included: the cost of one
//! stage of the integrator. Run: `cargo bench -p egait-essential`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};
use egait_essential::{External, StepEnd, ZmpPath, essential_rhs, integrate_step};
use std::hint::black_box;

fn bench_rhs(c: &mut Criterion) {
    let model = case1_model(ZmpPath::fixed(0.0, 0.0));
    let mut data = model.data(&romeo_walking_guess(model.task()));
    let external = External::time();
    let options = step_options();
    // States 1 ms apart along the step, swept back and forth so each IK starts from the
    // previous sample, as inside the integrator.
    let forward = case1_step_states(&model, &mut data, 500);
    let samples: Vec<_> = forward.iter().chain(forward.iter().rev()).copied().collect();
    let mut k = 0;
    c.bench_function("essential_rhs/romeo", |b| {
        b.iter(|| {
            let (t, s) = samples[k % samples.len()];
            k += 1;
            black_box(essential_rhs(&model, &mut data, &external, black_box(t), black_box(&s)).unwrap())
        })
    });
    c.bench_function("essential_step/romeo_case1", |b| {
        b.iter(|| {
            let mut data = model.data(&romeo_walking_guess(model.task()));
            black_box(
                integrate_step(
                    &model,
                    &mut data,
                    &external,
                    0.0,
                    exchange(PAPER_CASE1_END),
                    StepEnd::Time(T),
                    &options,
                )
                .unwrap()
                .end_state(),
            )
        })
    });
}

criterion_group!(benches, bench_rhs);
criterion_main!(benches);
