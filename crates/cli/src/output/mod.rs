//! The files of `egait run` (DESIGN.md, "Output files"): `trajectory.csv`, `summary.json`,
//! the SVG plots and `animation.html`, written from a [`GaitResult`].
//!
//! Everything goes to a fresh temporary folder beside the output folder, which is renamed
//! into place only once every file is complete: a failed run leaves the previous output (or
//! nothing) where it was, never a half-written folder.
//!
//! The writers are tested in `crates/cli/tests/` against synthetic results
//! (`tests/support/synthetic.rs`: ROMEO walking, with real kinematics and dynamics).

pub mod animation;
pub mod csv;
pub mod plots;
pub mod sides;
pub mod summary;

use egait_gait::GaitResult;
use egait_gait::spec::Draw;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{SystemTime, UNIX_EPOCH};

pub use animation::write_animation;
pub use csv::write_trajectory_csv;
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
    /// The output path cannot be used as a folder.
    #[error("{}: cannot be used as the output folder: {reason}", .path.display())]
    BadOutputDir {
        /// The requested folder.
        path: PathBuf,
        /// Why not.
        reason: &'static str,
    },
}

impl OutputError {
    /// The same error about the file's final place: `from/x` becomes `to/x` (errors in the
    /// temporary folder are reported where the user will look).
    fn relocated(mut self, from: &Path, to: &Path) -> OutputError {
        let (OutputError::Io { path, .. }
        | OutputError::Json { path, .. }
        | OutputError::Plot { path, .. }
        | OutputError::Inconsistent { path, .. }
        | OutputError::BadOutputDir { path, .. }) = &mut self;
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

/// Writes every output of a run into `dir`, replacing it if it exists, and returns the
/// paths of the files written (inside `dir`).
///
/// The files are first written into a temporary folder beside `dir` (same parent, so the
/// final rename stays on one file system); `dir` is replaced only once all of them are
/// complete (old `dir` renamed away, new one renamed in, old one removed). On any error the
/// temporary folder is removed and `dir` is left as it was. The parent of `dir` is created
/// if missing. `dir` must not be an existing regular file.
///
/// `spec_name` is written into the summary and the page titles; `draw` says which plots and
/// whether the animation are written (the CSV and the JSON summary always are).
pub fn write_outputs(
    result: &GaitResult,
    spec_name: &str,
    draw: &Draw,
    dir: &Path,
) -> Result<Vec<PathBuf>, OutputError> {
    let name = dir
        .file_name()
        .ok_or(OutputError::BadOutputDir { path: dir.to_owned(), reason: "it has no final folder name" })?;
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    if dir.exists() && !dir.is_dir() {
        return Err(OutputError::BadOutputDir {
            path: dir.to_owned(),
            reason: "it exists and is not a folder",
        });
    }
    std::fs::create_dir_all(&parent).map_err(OutputError::io(&parent, "create the folder"))?;
    let staging = fresh_sibling(&parent, name, "tmp")?;
    let written = match write_all(result, spec_name, draw, &staging) {
        Ok(files) => files,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            return Err(e.relocated(&staging, dir));
        }
    };
    if let Err(e) = swap_into_place(&staging, dir, &parent, name) {
        let _ = std::fs::remove_dir_all(&staging);
        return Err(e);
    }
    Ok(written.iter().map(|f| dir.join(f)).collect())
}

/// Writes every enabled file into `dir` (an existing, empty folder); returns their names.
fn write_all(
    result: &GaitResult,
    spec_name: &str,
    draw: &Draw,
    dir: &Path,
) -> Result<Vec<&'static str>, OutputError> {
    let mut files = Vec::new();
    write_trajectory_csv(result, &dir.join(names::TRAJECTORY))?;
    files.push(names::TRAJECTORY);
    write_summary(result, spec_name, &dir.join(names::SUMMARY))?;
    files.push(names::SUMMARY);
    type Writer = fn(&GaitResult, &str, &Path) -> Result<(), OutputError>;
    let optional: [(bool, &'static str, Writer); 5] = [
        (draw.top_view, names::TOP_VIEW, write_top_view),
        (draw.com_velocity, names::COM_VELOCITY, write_com_velocity),
        (draw.ground_forces, names::GROUND_FORCES, write_ground_forces),
        (draw.torques, names::TORQUES, write_torques),
        (draw.animation, names::ANIMATION, write_animation),
    ];
    for (enabled, file, write) in optional {
        if enabled {
            write(result, spec_name, &dir.join(file))?;
            files.push(file);
        }
    }
    Ok(files)
}

/// Creates a new, empty folder `parent/.<name>.<tag>-<pid>-<nanos>-<n>` that did not exist.
fn fresh_sibling(parent: &Path, name: &std::ffi::OsStr, tag: &str) -> Result<PathBuf, OutputError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let nanos = SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_nanos()).unwrap_or(0);
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut leaf = std::ffi::OsString::from(".");
        leaf.push(name);
        leaf.push(format!(".{tag}-{}-{nanos}-{n}", std::process::id()));
        let path = parent.join(leaf);
        match std::fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(OutputError::Io { path, action: "create the temporary folder", source: e }),
        }
    }
}

/// Puts the complete folder `staging` at `dir`: if `dir` exists it is renamed away first,
/// then `staging` renamed in, then the old folder removed. If the second rename fails the
/// old folder is put back.
fn swap_into_place(
    staging: &Path,
    dir: &Path,
    parent: &Path,
    name: &std::ffi::OsStr,
) -> Result<(), OutputError> {
    if !dir.exists() {
        return std::fs::rename(staging, dir).map_err(OutputError::io(dir, "move the new output into place"));
    }
    // A path that does not exist yet, for the old folder: reserve a name, then free it.
    let old = fresh_sibling(parent, name, "old")?;
    std::fs::remove_dir(&old).map_err(OutputError::io(&old, "prepare the old output's new name"))?;
    std::fs::rename(dir, &old).map_err(OutputError::io(dir, "move the previous output aside"))?;
    if let Err(source) = std::fs::rename(staging, dir) {
        let _ = std::fs::rename(&old, dir);
        return Err(OutputError::Io {
            path: dir.to_owned(),
            action: "move the new output into place",
            source,
        });
    }
    // The new output is in place; a leftover old folder is only clutter.
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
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
