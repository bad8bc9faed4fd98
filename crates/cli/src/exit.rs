//! Errors of the command and their exit codes (DESIGN.md: 2 for bad input, 1 for a solve
//! that fails).

use crate::output::{OutputError, Refusal};
use egait_gait::run::GaitError;
use egait_gait::spec::SpecError;

/// A failure of the `egait` command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The robot description could not be loaded.
    #[error("{source}{}", .path.as_ref().map(|p| format!(" (in {})", p.display())).unwrap_or_default())]
    Robot {
        /// The URDF file, when one was given.
        path: Option<std::path::PathBuf>,
        /// What went wrong.
        source: egait_rbd::RbdError,
    },
    /// The gait spec is invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The spec does not make a gait problem on its robot (the robot does not suit walking
    /// as the spec sets it up).
    #[error("{spec}: {source}")]
    Problem {
        /// The spec's name.
        spec: String,
        /// Why.
        source: Box<egait_gait::spec::BuildError>,
    },
    /// The spec lacks the block a command needs (`egait sweep` without `sweep`), or has one
    /// its gait cannot take (an `optimize` or `sweep` block in a walk spec).
    #[error("{spec}: {message}")]
    Unsupported {
        /// The spec's name.
        spec: String,
        /// What is missing or does not fit, and what to do.
        message: String,
    },
    /// The optimization could not run: its start gait or its optimized gait did not solve.
    #[error("{spec}: {source}")]
    Optimize {
        /// The spec's name.
        spec: String,
        /// Why.
        source: Box<egait_gait::optimize::OptimizeError>,
    },
    /// The gait could not be generated.
    #[error("{spec}: {source}")]
    Gait {
        /// The spec's name.
        spec: String,
        /// Why.
        source: Box<GaitError>,
    },
    /// The output folder may not be used (`--out` names a folder egait did not write, a
    /// file, `/`, ...): refused before the solve.
    #[error(transparent)]
    OutputRefused(#[from] Refusal),
    /// The outputs could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// `egait init` failed.
    #[error(transparent)]
    Init(#[from] crate::init::InitError),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Robot { .. } | CliError::Spec(_) | CliError::OutputRefused(_) => 2,
            // Refused at the swap: the folder was filled with other files during the solve.
            CliError::Output(OutputError::Refused(_)) => 2,
            // A robot that does not suit the spec (legs, frames) is bad input too.
            CliError::Problem { .. } | CliError::Unsupported { .. } => 2,
            CliError::Gait { .. } | CliError::Optimize { .. } | CliError::Output(_) => 1,
            CliError::Init(e) => e.exit_code(),
        }
    }
}
