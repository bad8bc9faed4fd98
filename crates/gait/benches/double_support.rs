//! Criterion benchmark of the double-support wrench split.
//!
//! `double_support/split`: one [`WrenchSplitter::split`] of ROMEO's double support (the right
//! sole trailing 0.3 m behind and 0.15 m to the right of the left one, turned by 0.1 rad),
//! cycling through 64 samples of a load transfer: the total ZMP going from the trailing sole
//! to the leading one while the share goes from 1 to 0 (the samples in between take the
//! conic program). The splitter, built once outside the timed loop, is what a walk keeps per
//! double support.
//!
//! Run: `cargo bench -p egait-gait --bench double_support -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use egait_gait::double_support::{DoubleSupport, WrenchSplitter};
use egait_gait::problem::Contact;
use egait_gait::{GroundPose, Stance, Wrench};
use std::hint::black_box;

/// The totals and shares of a load transfer: 400 N, a little tangential force and yaw
/// moment, the ZMP on the segment from the trailing sole's CoP area to the leading one's.
fn transfer(trailing: GroundPose, samples: usize) -> Vec<(Wrench, f64)> {
    let (start, end) = (trailing.to_world([0.04, 0.0]), [0.04, 0.0]);
    (0..samples)
        .map(|i| {
            let t = i as f64 / (samples - 1) as f64;
            let zmp = [start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1])];
            let fz = 400.0;
            let total = Wrench { force: [8.0, -3.0, fz], moment: [zmp[1] * fz, -zmp[0] * fz, 1.5] };
            (total, 1.0 - t)
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let trailing = GroundPose { x: -0.3, y: -0.15, yaw: 0.1 };
    let contact = Contact { zmp_margin: 0.005, ..Contact::default() };
    let feet = DoubleSupport::from_contact(&contact, Stance::Right, trailing, GroundPose::default());
    let mut splitter = WrenchSplitter::new(&feet).expect("ROMEO's double support");
    let samples = transfer(trailing, 64);
    for (total, share) in &samples {
        splitter.split(total, *share).expect("every sample of the transfer splits");
    }
    let mut group = c.benchmark_group("double_support");
    let mut next = 0;
    group.bench_function("split", |b| {
        b.iter(|| {
            let (total, share) = &samples[next % samples.len()];
            next += 1;
            black_box(splitter.split(black_box(total), *share).expect("splits"))
        })
    });
    group.finish();
}

criterion_group!(double_support, benches);
criterion_main!(double_support);
