//! What a run will cost before it starts: the sample count, the memory the samples take and
//! the size of `trajectory.csv`, and the cap that keeps a run from running out of memory.

use super::error::SpecError;
#[cfg(doc)]
use super::structure::RobotFacts;
use super::types::GaitSpec;
use super::validate::{Check, num};
use crate::result::Sample;

/// Most samples a run may hold (all output steps together): about 0.45 GB on ROMEO.
pub const MAX_SAMPLES: usize = 200_000;
/// Most memory the samples of a run may take, for robots with many joints \[bytes\].
pub const MAX_SAMPLE_MEMORY: f64 = 1e9;
/// CSV columns besides the four per joint (DESIGN.md: t, step, stance, sole 3, base 7, CoM 3,
/// ZMP 4, wrench 6, each foot's wrench 12).
pub const CSV_FIXED_COLUMNS: usize = 38;
/// Bytes a CSV number takes, comma included: 12 on Case I (a still upper body writes many
/// zeros), 20 on Case III (every joint moves); the estimate takes the larger.
pub const CSV_BYTES_PER_NUMBER: f64 = 20.0;
/// The allocator's bookkeeping for each of a sample's five vectors \[bytes\].
const ALLOCATION_OVERHEAD: usize = 16;

/// What a run will write and hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputEstimate {
    /// Samples over all output steps (both ends of every step).
    pub samples: usize,
    /// Memory the samples take \[bytes\].
    pub memory_bytes: f64,
    /// Columns of `trajectory.csv`.
    pub csv_columns: usize,
    /// Size of `trajectory.csv` \[bytes\].
    pub csv_bytes: f64,
    /// The most samples this robot may have in one run.
    pub max_samples: usize,
}

/// Samples of one step: both ends included, as the sampler takes them.
fn step_samples(duration: f64, period: f64) -> usize {
    let m = (duration / period).round();
    if m.is_finite() && m < 1e15 { m.max(1.0) as usize + 1 } else { usize::MAX / 4 }
}

/// The estimate for `spec` on a robot with `joints` moving joints and `bodies` bodies.
///
/// ```
/// use egait_gait::spec::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str, output_estimate};
///
/// let (spec, _, _) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?;
/// let e = output_estimate(&spec, 31, 32);
/// assert_eq!(e.samples, 4 * 501);
/// assert_eq!(e.csv_columns, 38 + 4 * 31);
/// # Ok::<(), egait_gait::spec::SpecError>(())
/// ```
pub fn output_estimate(spec: &GaitSpec, joints: usize, bodies: usize) -> OutputEstimate {
    let per_step: Vec<usize> =
        spec.steps.iter().map(|s| step_samples(s.duration, spec.sample_period)).collect();
    let samples = if per_step.is_empty() {
        0
    } else {
        (0..spec.output_steps.min(1 << 20))
            .fold(0usize, |n, i| n.saturating_add(per_step[i % per_step.len()]))
    };
    let per_sample = per_sample_bytes(joints, bodies);
    let csv_columns = CSV_FIXED_COLUMNS + 4 * joints;
    let max_samples = MAX_SAMPLES.min((MAX_SAMPLE_MEMORY / per_sample) as usize).max(1);
    OutputEstimate {
        samples,
        memory_bytes: samples as f64 * per_sample,
        csv_columns,
        csv_bytes: samples as f64 * csv_columns as f64 * CSV_BYTES_PER_NUMBER,
        max_samples,
    }
}

/// A sample in memory: the struct, q, dq, ddq and tau, one position per body, and the
/// allocator's share (2.3 KB on ROMEO; a run measured 2.2 KB a sample).
fn per_sample_bytes(joints: usize, bodies: usize) -> f64 {
    (std::mem::size_of::<Sample>() + 4 * 8 * joints + 24 * bodies + 5 * ALLOCATION_OVERHEAD) as f64
}

/// `1.5 MB`, `12.0 GB`.
pub fn human_bytes(bytes: f64) -> String {
    const UNITS: [&str; 5] = ["B", "kB", "MB", "GB", "TB"];
    let mut v = bytes;
    let mut unit = 0;
    while v >= 1000.0 && unit + 1 < UNITS.len() {
        v /= 1000.0;
        unit += 1;
    }
    if unit == 0 { format!("{v:.0} B") } else { format!("{v:.1} {}", UNITS[unit]) }
}

impl Check<'_> {
    /// Refuses a run whose samples would not fit the cap, on the field that makes them many.
    /// `joints` moving joints and `bodies` bodies ([`RobotFacts`] has both).
    pub(super) fn cost(&self, spec: &GaitSpec, joints: usize, bodies: usize) -> Result<(), SpecError> {
        let e = output_estimate(spec, joints, bodies);
        if e.samples <= e.max_samples {
            return Ok(());
        }
        let longest = spec.steps.iter().map(|s| s.duration).fold(0.0, f64::max);
        let shortest = spec.steps.iter().map(|s| s.duration).fold(f64::INFINITY, f64::min);
        let per_step = step_samples(longest, spec.sample_period);
        let steps_fit = e.max_samples / per_step.max(1);
        // The period that fits `output_steps` steps, rounded up to 4 significant digits.
        let needed = spec.output_steps as f64 * longest / (e.max_samples as f64 - spec.output_steps as f64);
        let needed = if needed > 0.0 && needed.is_finite() {
            // Divide by an exact power of ten so the figure prints as written (0.02632).
            let inverse = 10f64.powi(3 - needed.log10().floor() as i32);
            (needed * inverse).ceil() / inverse
        } else {
            f64::INFINITY
        };
        let mut options = Vec::new();
        if steps_fit >= 1 {
            options
                .push(format!("output_steps <= {steps_fit} at sample_period {} s", num(spec.sample_period)));
        }
        if needed.is_finite() && needed <= shortest {
            options.push(format!(
                "sample_period >= {} s for {} output steps",
                num(needed),
                spec.output_steps
            ));
        }
        if options.is_empty() {
            options.push("fewer output_steps and a longer sample_period".to_owned());
        }
        // Blame the field that strays further from its default (4 steps, 1 ms).
        let steps_ratio = spec.output_steps as f64 / super::types::defaults::output_steps() as f64;
        let period_ratio = super::types::defaults::sample_period() / spec.sample_period;
        let (field, value) = if steps_ratio >= period_ratio {
            ("output_steps", spec.output_steps.to_string())
        } else {
            ("sample_period", num(spec.sample_period))
        };
        Err(self.error(
            field,
            value,
            format!(
                "{} output steps at {} s make {} samples, about {} of memory and a {} trajectory.csv; a run holds at most {} samples on this robot",
                spec.output_steps,
                num(spec.sample_period),
                e.samples,
                human_bytes(e.memory_bytes),
                human_bytes(e.csv_bytes),
                e.max_samples
            ),
            options.join(", or "),
        ))
    }
}
