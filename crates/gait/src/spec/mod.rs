//! The gait spec (RON): types, parsing with positions, validation against the robot, and
//! the one conversion into the typed problem the algorithms take ([`GaitSpec::to_run`]: a
//! [`SpecProblem`], the periodic gait of a spec without a `walk` block or the walk from
//! standing to standing of one with it; [`GaitSpec::to_problem`] for a periodic spec alone).
//! Behind the cargo feature `spec` (on by default), which brings serde and ron; nothing
//! outside this module names a spec type.
//!
//! [`load_spec`] reads a spec file, loads the robot it names and validates them together;
//! [`parse_spec`] and [`validate`] are the two halves. Every error is a [`SpecError`] whose
//! message names the file, line and column, the field, the offending value and what would be
//! accepted (exit code 2); legal but odd settings are [`SpecWarning`]s. Fields, units and
//! defaults: `specs/README.md`.
//!
//! ```
//! use egait_gait::spec::load_spec_str;
//!
//! let text = r#"(
//!     steps: [(length: 0.3, width: 0.15, duration: -0.5, com_height: 0.65, swing_height: 0.05)],
//! )"#;
//! let err = load_spec_str(text, "walk.ron").unwrap_err();
//! assert_eq!(
//!     err.to_string(),
//!     "walk.ron:2:40: `steps[0].duration` = -0.5: must be > 0; accepted: a finite number > 0 [s]"
//! );
//! ```

mod cost;
mod error;
mod fields;
mod load;
mod optimize;
mod optimize_validate;
mod parse;
mod problem;
mod reach;
mod source;
mod structure;
pub mod types;
mod validate;
mod walk;
mod walk_validate;

pub use crate::problem::{MAX_OUTPUT_STEPS, MAX_SEGMENTS};
pub use cost::{
    MAX_SAMPLE_MEMORY, MAX_SAMPLES, OutputEstimate, human_bytes, output_estimate, walk_output_estimate,
};
pub use error::{NameKind, SpecError, SpecWarning};
pub use load::MAX_SPEC_BYTES;
pub use load::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, LoadedSpec, load_robot, load_spec, load_spec_str};
pub use parse::parse_spec;
pub use problem::BuildError;
pub use structure::{LEG_JOINTS, RobotFacts, robot_facts};
pub use types::*;
pub use validate::validate;
pub use walk::SpecProblem;
