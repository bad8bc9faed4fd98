//! The algorithms, each a free function over `(&Model, &mut Data, inputs)` leaving its
//! results in `Data` (one job per file).

pub mod com;
pub mod crba;
pub mod frames;
pub mod kinematics;
pub mod momentum;
pub mod rnea;
pub mod zmp;
