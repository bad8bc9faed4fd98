//! What a run will cost before it starts: the sample count, the memory the samples take and
//! the size of `trajectory.csv`, and the cap that keeps a run from running out of memory.

use super::error::SpecError;
#[cfg(doc)]
use super::structure::RobotFacts;
use super::types::GaitSpec;
use super::validate::{Check, num};
use crate::problem::WalkProblem;
pub use crate::problem::cost::{MAX_SAMPLE_MEMORY, MAX_SAMPLES};
use crate::problem::cost::{max_samples, per_sample_bytes, sample_count, step_samples};
/// CSV columns besides the four per joint (DESIGN.md: t, step, stance, sole 3, base 7, CoM 3,
/// ZMP 4, wrench 6, each foot's wrench 12).
pub const CSV_FIXED_COLUMNS: usize = 38;
/// Bytes a CSV number takes, comma included: 12 on Case I (a still upper body writes many
/// zeros), 20 on Case III (every joint moves); the estimate takes the larger.
pub const CSV_BYTES_PER_NUMBER: f64 = 20.0;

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
    let durations: Vec<f64> = spec.steps.iter().map(|s| s.duration).collect();
    let samples = sample_count(&durations, spec.sample_period, spec.output_steps);
    let per_sample = per_sample_bytes(joints, bodies);
    let csv_columns = CSV_FIXED_COLUMNS + 4 * joints;
    let max_samples = max_samples(joints, bodies);
    OutputEstimate {
        samples,
        memory_bytes: samples as f64 * per_sample,
        csv_columns,
        csv_bytes: samples as f64 * csv_columns as f64 * CSV_BYTES_PER_NUMBER,
        max_samples,
    }
}

/// The estimate for a walk: every phase's samples (both ends of each), on its robot.
///
/// ```
/// use egait_gait::spec::{SpecProblem, load_spec, walk_output_estimate};
///
/// let specs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
/// let (spec, urdf, _) = load_spec(&specs.join("romeo_walk.ron"))?;
/// let SpecProblem::Walk(walk) = spec.to_run(&urdf)? else { panic!("a walk") };
/// // 21 phases: 2 of 1 s, 10 of 0.5 s and 9 of 0.1 s at 1 ms, both ends of each.
/// assert_eq!(walk_output_estimate(&walk).samples, 2 * 1001 + 10 * 501 + 9 * 101);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn walk_output_estimate(walk: &WalkProblem) -> OutputEstimate {
    let period = walk.sample_period();
    let samples =
        walk.phases().iter().fold(0usize, |n, p| n.saturating_add(step_samples(p.duration, period)));
    let model = walk.robot().left.task.model();
    let (joints, bodies) = (model.nq(), model.n_bodies());
    let csv_columns = CSV_FIXED_COLUMNS + 4 * joints;
    OutputEstimate {
        samples,
        memory_bytes: samples as f64 * per_sample_bytes(joints, bodies),
        csv_columns,
        csv_bytes: samples as f64 * csv_columns as f64 * CSV_BYTES_PER_NUMBER,
        max_samples: max_samples(joints, bodies),
    }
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
