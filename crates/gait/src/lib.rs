//! Periodic walking gaits with the essential model: support exchange (the left/right
//! relabeling E of eq. 3 and the rigid impact map of eq. 4), the step map, the periodic-orbit
//! search, contact feasibility, and the gait spec.
//!
//! From a spec to a periodic gait: the paper's Case I on the embedded ROMEO (the shipped
//! default spec), four steps sampled on the complete model.
//!
//! ```
//! use egait_gait::{DEFAULT_SPEC, DEFAULT_SPEC_NAME, load_spec_str, run::generate};
//!
//! let (spec, robot, _warnings) = load_spec_str(DEFAULT_SPEC, DEFAULT_SPEC_NAME)?;
//! let gait = generate(&spec, &robot)?;
//! // The step map closes on itself ...
//! assert!(gait.periodic.converged && gait.periodic.residual < 1e-10);
//! // ... near the paper's x-* = [0.147532, 0.075440, 0.663698, 0.189616] ...
//! let x = gait.periodic.end_state;
//! assert!((x[2] - 0.663698).abs() < 0.01 * 0.663698);
//! // ... and the complete model's ZMP (an independent RNEA) sits on the desired point.
//! assert!(gait.feasibility.zmp_max_error < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod exchange;
pub mod feasibility;
pub mod guess;
pub mod plan;
pub mod result;
pub mod robot;
pub mod run;
pub mod search;
pub mod setup;
pub mod shooting;
pub mod spec;
pub mod symmetry;
mod tree_path;
pub mod walk;

pub use result::{
    Feasibility, Footprint, GaitResult, GroundPose, ImpactCheck, PeriodicReport, Sample, Stance,
};
pub use spec::{
    DEFAULT_SPEC, DEFAULT_SPEC_NAME, GaitSpec, SpecError, SpecWarning, load_spec, load_spec_str, parse_spec,
};
pub use symmetry::{Mirror, SymmetryError, mirror_state};
