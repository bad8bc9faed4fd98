//! Helpers shared by the tests of the egait crates (never a dependency of a library):
//!
//! - [`property`]: a proptest runner that records and prints the worst value of every check;
//! - [`errors`]: the error measures the tests compare vectors with;
//! - [`robots`]: ROMEO parsed once, ROMEO with its pelvis axes turned, ROMEO's task model;
//! - [`files`]: scratch folders, folder listings and the workspace's own folders.

#![warn(missing_docs)]

pub mod errors;
pub mod files;
pub mod property;
pub mod robots;

pub use errors::{abs_err, max_abs, rel_err};
pub use property::{Worst, deterministic_runner, run_property, runner};
pub use robots::{massless_legs_urdf, romeo, romeo_task, romeo_with_backward_pelvis};
