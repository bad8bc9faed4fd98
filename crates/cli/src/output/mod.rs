//! The files of `egait run` (DESIGN.md, "Output files"): `trajectory.csv`, `summary.json`,
//! the SVG plots and `animation.html`, written from a [`GaitResult`].
//!
//! Everything goes to a fresh staging folder beside the output folder, which is swapped
//! into place only once every file is complete: a failed or interrupted run leaves the
//! previous output (or nothing) where it was, never a half-written folder. Only a folder
//! egait wrote is ever replaced ([`folder`]: the rules, the swap, the clean-up).
//!
//! The writers are tested in `crates/cli/tests/` against synthetic results
//! (`tests/support/synthetic.rs`: ROMEO walking, with real kinematics and dynamics).

pub mod animation;
pub mod csv;
pub mod feet;
pub mod folder;
pub mod interrupt;
pub mod number;
pub mod plots;
pub mod summary;

use egait_gait::GaitResult;
use egait_gait::spec::Draw;
use std::path::{Path, PathBuf};

pub use animation::write_animation;
pub use csv::write_trajectory_csv;
pub use folder::{OutputFolder, Refusal};
pub use plots::{write_com_velocity, write_ground_forces, write_top_view, write_torques};
pub use summary::write_summary;

/// File names inside the output folder.
pub mod names {
    /// The sampled trajectory.
    pub const TRAJECTORY: &str = "trajectory.csv";
    /// The summary figures.
    pub const SUMMARY: &str = "summary.json";
    /// Footprints, CoM and ZMP seen from above.
    pub const TOP_VIEW: &str = "top_view.svg";
    /// CoM velocity against time.
    pub const COM_VELOCITY: &str = "com_velocity.svg";
    /// Ground reaction forces and the friction limit against time.
    pub const GROUND_FORCES: &str = "ground_forces.svg";
    /// Joint torques against time.
    pub const TORQUES: &str = "torques.svg";
    /// The self-contained animation page.
    pub const ANIMATION: &str = "animation.html";
    /// Every file egait writes into an output folder, but the marker
    /// ([`folder::MARKER`](super::folder::MARKER)).
    pub const ALL: [&str; 7] =
        [TRAJECTORY, SUMMARY, TOP_VIEW, COM_VELOCITY, GROUND_FORCES, TORQUES, ANIMATION];
}

/// Why the output files could not be written. Every variant names the path concerned.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file-system operation failed.
    #[error("{}: cannot {action}: {source}", .path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What was being done (`"create the folder"`, `"write"`, ...).
        action: &'static str,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The summary could not be serialised.
    #[error("{}: cannot write the JSON summary: {source}", .path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: serde_json::Error,
    },
    /// A plot could not be drawn.
    #[error("{}: cannot draw the plot: {message}", .path.display())]
    Plot {
        /// The file.
        path: PathBuf,
        /// What the plotting library said.
        message: String,
    },
    /// The result is not self-consistent (e.g. a sample with the wrong number of joints).
    #[error("{}: the gait result is inconsistent: {message}", .path.display())]
    Inconsistent {
        /// The file being written.
        path: PathBuf,
        /// What does not fit.
        message: String,
    },
    /// The output folder may not be used (found before the solve, or again at the swap).
    #[error(transparent)]
    Refused(#[from] Refusal),
}

impl OutputError {
    /// The same error about the file's final place: `from/x` becomes `to/x` (errors in the
    /// temporary folder are reported where the user will look).
    fn relocated(mut self, from: &Path, to: &Path) -> OutputError {
        let (OutputError::Io { path, .. }
        | OutputError::Json { path, .. }
        | OutputError::Plot { path, .. }
        | OutputError::Inconsistent { path, .. }
        | OutputError::Refused(Refusal { path, .. })) = &mut self;
        if let Ok(rest) = path.strip_prefix(from) {
            *path = to.join(rest);
        }
        self
    }

    fn io(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> OutputError + use<> {
        let path = path.to_owned();
        move |source| OutputError::Io { path, action, source }
    }
}

/// Writes every output of a run into `dir`, replacing it if egait may (see
/// [`folder`]), and returns the paths of the files written (inside `dir`).
///
/// [`OutputFolder::prepare`] then [`write_into`]: a run that solves first calls the two
/// apart, so that a bad `dir` is refused before the solve.
#[allow(dead_code)] // the one-call form, for the writers' tests; `egait run` calls the two apart
pub fn write_outputs(
    result: &GaitResult,
    spec_name: &str,
    draw: &Draw,
    dir: &Path,
) -> Result<Vec<PathBuf>, OutputError> {
    let folder = OutputFolder::prepare(dir, spec_name, &[])?;
    write_into(folder, result, draw)
}

/// Writes every output of a run into the staging folder of `folder`, then puts it in place;
/// returns the paths of the files written (inside the output folder). On any error the
/// staging folder is removed and the previous output is left as it was.
///
/// `draw` says which plots and whether the animation are written (the CSV and the JSON
/// summary always are).
pub fn write_into(
    folder: OutputFolder,
    result: &GaitResult,
    draw: &Draw,
) -> Result<Vec<PathBuf>, OutputError> {
    let written = write_all(result, folder.spec_name(), draw, folder.staging())
        .map_err(|e| e.relocated(folder.staging(), folder.path()))?;
    let dir = folder.path().to_owned();
    if let Some(left) = folder.commit()? {
        eprintln!(
            "egait: warning: the new output is in place, but the previous one could not be removed entirely: \
             what is left of it is in `{}`; remove it by hand",
            left.display()
        );
    }
    Ok(written.iter().map(|f| dir.join(f)).collect())
}

/// Writes every enabled file into `dir` (an existing, empty folder); returns their names.
///
/// Each file is written (and synced) on a thread of its own: they only read the result, and
/// the syncs wait on the disk together. An error is the first file's in the order of
/// [`names::ALL`].
fn write_all(
    result: &GaitResult,
    spec_name: &str,
    draw: &Draw,
    dir: &Path,
) -> Result<Vec<&'static str>, OutputError> {
    type Writer = fn(&GaitResult, &str, &Path) -> Result<(), OutputError>;
    let writers: [(bool, &'static str, Writer); 7] = [
        (true, names::TRAJECTORY, |r, _, path| write_trajectory_csv(r, path)),
        (true, names::SUMMARY, write_summary),
        (draw.top_view, names::TOP_VIEW, write_top_view),
        (draw.com_velocity, names::COM_VELOCITY, write_com_velocity),
        (draw.ground_forces, names::GROUND_FORCES, write_ground_forces),
        (draw.torques, names::TORQUES, write_torques),
        (draw.animation, names::ANIMATION, write_animation),
    ];
    let enabled: Vec<(&'static str, Writer)> =
        writers.into_iter().filter(|(on, ..)| *on).map(|(_, file, write)| (file, write)).collect();
    std::thread::scope(|scope| {
        let running: Vec<_> = enabled
            .iter()
            .map(|&(file, write)| {
                let job = move || write(result, spec_name, &dir.join(file));
                std::thread::Builder::new().spawn_scoped(scope, job).map_err(|_| job)
            })
            .collect();
        for thread in running {
            match thread {
                Ok(thread) => thread.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))?,
                // No thread to be had: the file is written here.
                Err(job) => job()?,
            }
        }
        Ok::<(), OutputError>(())
    })?;
    Ok(enabled.into_iter().map(|(file, _)| file).collect())
}

/// A writer that buffers into a file, with errors that name the path.
pub(crate) struct FileSink {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
}

impl FileSink {
    pub(crate) fn create(path: &Path) -> Result<FileSink, OutputError> {
        let file = std::fs::File::create(path).map_err(OutputError::io(path, "create"))?;
        Ok(FileSink { path: path.to_owned(), out: std::io::BufWriter::with_capacity(1 << 16, file) })
    }
    pub(crate) fn writer(&mut self) -> &mut std::io::BufWriter<std::fs::File> {
        &mut self.out
    }
    pub(crate) fn error(&self) -> impl FnOnce(std::io::Error) -> OutputError + use<> {
        OutputError::io(&self.path, "write")
    }
    /// Flushes and syncs the file.
    pub(crate) fn finish(self) -> Result<(), OutputError> {
        let FileSink { path, out } = self;
        let file = out.into_inner().map_err(|e| OutputError::Io {
            path: path.clone(),
            action: "write",
            source: e.into_error(),
        })?;
        file.sync_all().map_err(OutputError::io(&path, "write"))
    }
}

/// Writes a whole text file (through [`FileSink`], so flushed and synced like the others).
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    let mut sink = FileSink::create(path)?;
    std::io::Write::write_all(sink.writer(), text.as_bytes()).map_err(sink.error())?;
    sink.finish()
}
