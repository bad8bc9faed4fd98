//! Robot descriptions shipped with egait.

/// ROMEO (31 DoF, 40.53 kg), BSD-licensed, from example-robot-data (see
/// `assets/romeo/NOTICE.md`). Soles: `l_sole`, `r_sole`; pelvis link: `body`.
// `robots/romeo` is a symlink to the repository's `assets/romeo` (the home of the robot
// files), inside the crate so that `cargo package` ships the URDF with its notice.
pub const ROMEO_URDF: &str = include_str!("../robots/romeo/romeo_small.urdf");
