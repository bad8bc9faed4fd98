//! `egait`: walking gaits for humanoid robots with the essential model.

#![warn(missing_docs)]

mod check;
mod exit;
mod init;
mod model_summary;
mod optimization;
mod optimized_spec;
mod output;
mod progress;
mod run;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Walking gaits for humanoid robots with the essential model: a 4-state reduced model built
/// on the complete multibody dynamics, so the ZMP stays exactly where it was asked.
///
/// Start with `egait run` (the paper's Case I on the embedded ROMEO), then look at
/// out/romeo_case1/: trajectory.csv, summary.json, the SVG plots and animation.html.
/// Gait specs are RON files; specs/README.md documents every field.
#[derive(Parser, Debug)]
#[command(name = "egait", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Find the periodic gait a spec describes and write its trajectory, summary, plots and
    /// animation.
    ///
    /// Without SPEC, runs the shipped default gait (specs/romeo_case1.ron, embedded) on the
    /// embedded ROMEO. A spec with an `optimize` block is optimized first: the optimized gait
    /// is written, with the optimization in summary.json, optimization.svg and
    /// optimized_spec.ron. Exit codes: 0 success, 2 bad input (spec, robot), 1 the solve
    /// failed (no periodic orbit, a pose out of reach, a violated constraint the spec
    /// enforces, an optimization whose start gait does not solve).
    Run {
        /// The gait spec (RON). Default: the embedded romeo_case1.ron.
        spec: Option<PathBuf>,
        /// Output folder (default: `out/<spec name>`). Only a folder egait wrote is replaced.
        #[arg(long, short)]
        out: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Solve a spec's periodic gait at every point of its `sweep` block's grid (one or two of
    /// its step's numbers) and write sweep.csv, sweep.svg and summary.json.
    ///
    /// Exit codes: 0 success (whatever the points found), 2 bad input (the spec, its robot,
    /// no `sweep` block), 1 a failure to write.
    Sweep {
        /// The gait spec (RON), with a `sweep` block.
        spec: PathBuf,
        /// Output folder (default: `out/<spec name>_sweep`). Only a folder egait wrote is
        /// replaced.
        #[arg(long, short, visible_alias = "output")]
        out: Option<PathBuf>,
        /// Print nothing but errors.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Parse and validate a spec, and print what `egait run` would do with it.
    Check {
        /// The gait spec (RON).
        spec: PathBuf,
    },
    /// Write a commented starter gait spec for a robot, derived from its URDF.
    ///
    /// The soles, pelvis, sole polygon, CoM height, step width and joint targets come from
    /// the robot at its zero pose (`egait model URDF` prints that analysis); `egait run` on
    /// the result should converge as written. Exit codes: 0 written, 2 bad input (the URDF,
    /// an existing output without --force), 1 a failure to write.
    Init {
        /// The robot's URDF.
        urdf: PathBuf,
        /// Write the spec here (its `Urdf(...)` path relative to this file's folder) instead
        /// of printing it; refuses to replace an existing file unless --force.
        #[arg(long, short)]
        out: Option<PathBuf>,
        /// Replace the output file if it exists.
        #[arg(long)]
        force: bool,
    },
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
        Command::Run { spec, out, quiet } => run::run(spec.as_deref(), out.as_deref(), quiet),
        Command::Sweep { spec, out, quiet } => sweep::sweep(&spec, out.as_deref(), quiet),
        Command::Check { spec } => check::check(&spec),
        Command::Model { urdf } => model_summary::run(urdf.as_deref()),
        Command::Init { urdf, out, force } => init::run(&urdf, out.as_deref(), force).map_err(Into::into),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            let mut message = e.to_string();
            eprintln!("error: {message}");
            // Causes that the message does not already quote.
            let mut cause = std::error::Error::source(&e);
            while let Some(c) = cause {
                let text = c.to_string();
                if !message.contains(&text) {
                    eprintln!("  caused by: {text}");
                    message = text;
                }
                cause = c.source();
            }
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
