//! What sampling a gait will hold in memory, and the cap that keeps a run from running out
//! of it: the problem's builder refuses a problem over the cap, and the spec's checks place
//! the same refusal on the field that makes the samples many.

use crate::result::Sample;

/// Most samples a run may hold (all output steps together): about 0.45 GB on ROMEO.
pub const MAX_SAMPLES: usize = 200_000;
/// Most memory the samples of a run may take, for robots with many joints \[bytes\].
pub const MAX_SAMPLE_MEMORY: f64 = 1e9;
/// The allocator's bookkeeping for each of a sample's five vectors \[bytes\].
const ALLOCATION_OVERHEAD: usize = 16;

/// Samples of one step: both ends included, as the sampler takes them.
pub(crate) fn step_samples(duration: f64, period: f64) -> usize {
    let m = (duration / period).round();
    if m.is_finite() && m < 1e15 { m.max(1.0) as usize + 1 } else { usize::MAX / 4 }
}

/// Samples over `output_steps` steps, step `i` lasting `durations[i % len]`.
pub(crate) fn sample_count(durations: &[f64], period: f64, output_steps: usize) -> usize {
    if durations.is_empty() {
        return 0;
    }
    let per_step: Vec<usize> = durations.iter().map(|&d| step_samples(d, period)).collect();
    (0..output_steps.min(1 << 20)).fold(0usize, |n, i| n.saturating_add(per_step[i % per_step.len()]))
}

/// A sample in memory: the struct, q, dq, ddq and tau, one position per body, and the
/// allocator's share (2.3 KB on ROMEO; a run measured 2.2 KB a sample).
pub(crate) fn per_sample_bytes(joints: usize, bodies: usize) -> f64 {
    (std::mem::size_of::<Sample>() + 4 * 8 * joints + 24 * bodies + 5 * ALLOCATION_OVERHEAD) as f64
}

/// The most samples a run of a robot with `joints` moving joints and `bodies` bodies may hold.
pub(crate) fn max_samples(joints: usize, bodies: usize) -> usize {
    MAX_SAMPLES.min((MAX_SAMPLE_MEMORY / per_sample_bytes(joints, bodies)) as usize).max(1)
}
