//! Errors of the command and their exit codes (DESIGN.md: 2 for bad input, 1 for a solve
//! that fails).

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
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Robot { .. } => 2,
        }
    }
}
