//! Spatial algebra on small fixed-size types (Featherstone's notation, motion vectors
//! ordered `[angular; linear]`).

mod force;
mod inertia;
mod mat3;
mod motion;
pub mod rotation;
mod se3;
mod vec3;

pub use force::Force;
pub use inertia::Inertia;
pub use mat3::Mat3;
pub use motion::Motion;
pub use se3::Se3;
pub use vec3::Vec3;
