//! `egait`: walking gaits for humanoid robots with the essential model.

mod exit;
mod model_summary;

use clap::{Parser, Subcommand};
use exit::CliError;
use std::path::PathBuf;
use std::process::ExitCode;

/// Walking gaits for humanoid robots with the essential model: ZMP exactly where asked, on
/// the complete multibody dynamics.
#[derive(Parser, Debug)]
#[command(name = "egait", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print a robot model summary: DoF, mass, CoM at the zero pose, soles, joints and limits.
    ///
    /// Without URDF, the embedded ROMEO model (31 DoF) is used.
    Model {
        /// A URDF file (default: the embedded ROMEO).
        urdf: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model { urdf } => model_summary::run(urdf.as_deref()),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn command_line_definition_is_consistent() {
        Cli::command().debug_assert();
    }
}

#[allow(dead_code)]
fn _assert_error_is_std_error(e: CliError) -> Box<dyn std::error::Error> {
    Box::new(e)
}
