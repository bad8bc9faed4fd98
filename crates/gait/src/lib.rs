//! Periodic walking gaits with the essential model: support exchange (the left/right
//! relabeling E of eq. 3 and the rigid impact map of eq. 4), the step map, the periodic-orbit
//! search, contact feasibility, and the gait spec.

pub mod cycle;
pub mod exchange;
pub mod feasibility;
pub mod guess;
pub mod plan;
pub mod result;
pub mod robot;
pub mod run;
pub mod search;
pub mod spec;
pub mod symmetry;
pub mod walk;

pub use result::{
    Feasibility, Footprint, GaitResult, GroundPose, ImpactCheck, PeriodicReport, Sample, Stance,
};
pub use spec::{
    DEFAULT_SPEC, DEFAULT_SPEC_NAME, GaitSpec, SpecError, SpecWarning, load_spec, load_spec_str, parse_spec,
};
pub use symmetry::{Mirror, SymmetryError, mirror_state};
