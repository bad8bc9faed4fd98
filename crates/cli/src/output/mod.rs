//! The files of `egait run` (DESIGN.md, "Output files"): `trajectory.csv`, `summary.json`,
//! the SVG plots and `animation.html`, written from a [`GaitResult`] (with, for an optimized
//! gait, `optimization.svg` and `optimized_spec.ron`); and those of `egait sweep`
//! (`sweep.csv`, `sweep.svg`, its `summary.json`: [`sweep`]).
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
pub mod optimization;
pub mod optimization_plot;
pub mod plots;
pub mod summary;
pub mod sweep;
pub mod sweep_plot;

use egait_gait::GaitResult;
use egait_gait::optimize::OptimizationReport;
use egait_gait::spec::Draw;
use std::path::{Path, PathBuf};

pub use animation::write_animation;
pub use csv::write_trajectory_csv;
pub use folder::{OutputFolder, Refusal};
pub use plots::{write_com_velocity, write_ground_forces, write_top_view, write_torques};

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
    /// An optimized gait's objective and worst constraint margin per evaluation.
    pub const OPTIMIZATION: &str = "optimization.svg";
    /// The spec with the optimized values in place and no `optimize` block.
    pub const OPTIMIZED_SPEC: &str = "optimized_spec.ron";
    /// A sweep's points.
    pub const SWEEP_CSV: &str = "sweep.csv";
    /// A sweep's map (two axes) or curve (one).
    pub const SWEEP_SVG: &str = "sweep.svg";
    /// Every file egait writes into an output folder, but the marker
    /// ([`folder::MARKER`](super::folder::MARKER)).
    pub const ALL: [&str; 11] = [
        TRAJECTORY,
        SUMMARY,
        TOP_VIEW,
        COM_VELOCITY,
        GROUND_FORCES,
        TORQUES,
        ANIMATION,
        OPTIMIZATION,
        OPTIMIZED_SPEC,
        SWEEP_CSV,
        SWEEP_SVG,
    ];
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
    write_run_into(folder, &RunFiles { result, optimization: None }, draw)
}

/// What an optimized run writes besides its gait.
#[derive(Clone, Copy)]
pub struct OptimizationFiles<'a> {
    /// The optimization's report: `summary.json`'s `optimization` block and
    /// `optimization.svg`.
    pub report: &'a OptimizationReport,
    /// The text of `optimized_spec.ron` (None: not written).
    pub spec: Option<&'a str>,
}

/// What one run's files are written from.
#[derive(Clone, Copy)]
pub struct RunFiles<'a> {
    /// The gait.
    pub result: &'a GaitResult,
    /// The optimization that found it, if one did.
    pub optimization: Option<OptimizationFiles<'a>>,
}

/// [`write_into`] for the gait an optimization found: its files, `summary.json` with the
/// `optimization` block, `optimization.svg` and (when given) `optimized_spec.ron`.
pub fn write_optimized_into(
    folder: OutputFolder,
    result: &GaitResult,
    optimization: OptimizationFiles,
    draw: &Draw,
) -> Result<Vec<PathBuf>, OutputError> {
    write_run_into(folder, &RunFiles { result, optimization: Some(optimization) }, draw)
}

fn write_run_into(folder: OutputFolder, run: &RunFiles, draw: &Draw) -> Result<Vec<PathBuf>, OutputError> {
    let written = write_all(run, folder.spec_name(), draw, folder.staging())
        .map_err(|e| e.relocated(folder.staging(), folder.path()))?;
    commit(folder, &written)
}

/// Puts the staging folder of `folder`, holding the files `written`, in place (warning
/// when the previous output could not be removed entirely); returns the files' paths
/// inside the output folder.
pub(crate) fn commit(folder: OutputFolder, written: &[&str]) -> Result<Vec<PathBuf>, OutputError> {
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
    run: &RunFiles,
    spec_name: &str,
    draw: &Draw,
    dir: &Path,
) -> Result<Vec<&'static str>, OutputError> {
    type Writer = fn(&RunFiles, &str, &Path) -> Result<(), OutputError>;
    let optimized = run.optimization.is_some();
    let spec = run.optimization.is_some_and(|o| o.spec.is_some());
    let writers: [(bool, &'static str, Writer); 9] = [
        (true, names::TRAJECTORY, |r, _, path| write_trajectory_csv(r.result, path)),
        (true, names::SUMMARY, |r, name, path| {
            summary::write_summary_of(r.result, r.optimization.map(|o| o.report), name, path)
        }),
        (draw.top_view, names::TOP_VIEW, |r, name, path| write_top_view(r.result, name, path)),
        (draw.com_velocity, names::COM_VELOCITY, |r, name, path| write_com_velocity(r.result, name, path)),
        (draw.ground_forces, names::GROUND_FORCES, |r, name, path| write_ground_forces(r.result, name, path)),
        (draw.torques, names::TORQUES, |r, name, path| write_torques(r.result, name, path)),
        (draw.animation, names::ANIMATION, |r, name, path| write_animation(r.result, name, path)),
        (optimized, names::OPTIMIZATION, |r, name, path| match r.optimization {
            Some(o) => optimization_plot::write_optimization(o.report, name, path),
            None => Ok(()),
        }),
        (spec, names::OPTIMIZED_SPEC, |r, _, path| match r.optimization.and_then(|o| o.spec) {
            Some(text) => write_text(path, text),
            None => Ok(()),
        }),
    ];
    let enabled: Vec<(&'static str, Writer)> =
        writers.into_iter().filter(|(on, ..)| *on).map(|(_, file, write)| (file, write)).collect();
    std::thread::scope(|scope| {
        let running: Vec<_> = enabled
            .iter()
            .map(|&(file, write)| {
                let job = move || write(run, spec_name, &dir.join(file));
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
