//! `egait init URDF [-o SPEC.ron]`: a commented starter spec for a robot, derived from its
//! URDF at the zero pose (`egait_gait::setup`), checked by loading it back, then printed or
//! written atomically.

mod spec_text;

use egait_gait::setup::starter::starter_gait;
use egait_gait::setup::{SetupError, analyse};
use egait_gait::spec::SpecError;
use egait_rbd::RbdError;
use egait_rbd::urdf::UrdfRobot;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

/// Why `egait init` failed.
#[derive(Debug, thiserror::Error)]
pub enum InitError {
    /// The URDF could not be read.
    #[error("{source} (in {})", .path.display())]
    Robot {
        /// The URDF.
        path: PathBuf,
        /// Why.
        source: RbdError,
    },
    /// The robot does not give what a gait needs.
    #[error("{}: {source}", .path.display())]
    Setup {
        /// The URDF.
        path: PathBuf,
        /// Why.
        source: SetupError,
    },
    /// The output exists and `--force` was not given.
    #[error("{}: exists; egait init does not overwrite a file unless given --force", .path.display())]
    Exists {
        /// The output.
        path: PathBuf,
    },
    /// The output path cannot be a spec file.
    #[error("{}: {reason}", .path.display())]
    BadOutput {
        /// The output.
        path: PathBuf,
        /// Why.
        reason: &'static str,
    },
    /// Writing failed.
    #[error("{}: cannot {action}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done.
        action: &'static str,
        /// Why.
        source: std::io::Error,
    },
    /// The starter spec does not load back: a bug of `egait init`, reported rather than
    /// written.
    #[error("the starter spec for {} does not validate (an egait bug, please report it): {source}", .urdf.display())]
    Invalid {
        /// The URDF.
        urdf: PathBuf,
        /// What the spec loader said.
        source: Box<SpecError>,
    },
}

impl InitError {
    /// Exit code: 2 for bad input (the URDF, the output path), 1 for a failure to write.
    pub fn exit_code(&self) -> u8 {
        match self {
            InitError::Io { .. } | InitError::Invalid { .. } => 1,
            _ => 2,
        }
    }
}

/// `path` made absolute against the current folder, `.` and `..` resolved lexically.
fn absolute(path: &Path) -> Result<PathBuf, InitError> {
    let abs = std::path::absolute(path).map_err(|source| InitError::Io {
        path: path.to_owned(),
        action: "resolve the path",
        source,
    })?;
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    Ok(out)
}

/// `target` relative to the folder `base` (both absolute), with `/` separators as a spec
/// writes them.
fn relative_to(target: &Path, base: &Path) -> String {
    let t: Vec<Component> = target.components().collect();
    let b: Vec<Component> = base.components().collect();
    let common = t.iter().zip(&b).take_while(|(x, y)| x == y).count();
    // Nothing in common but the file-system root: the absolute path reads better.
    let only_root = common == 1 && matches!(t[0], Component::RootDir);
    if common == 0 || only_root {
        return target.to_string_lossy().into_owned();
    }
    let mut parts: Vec<String> = vec!["..".into(); b.len() - common];
    parts.extend(t[common..].iter().map(|c| c.as_os_str().to_string_lossy().into_owned()));
    parts.join("/")
}

/// Resolves symbolic links where they exist, so that a relative path crosses the real
/// folders (the spec loader resolves `Urdf(p)` against the spec file's real folder).
fn canonical_or_absolute(path: &Path) -> Result<PathBuf, InitError> {
    match path.canonicalize() {
        Ok(p) => Ok(p),
        Err(_) => absolute(path),
    }
}

/// Runs `egait init`: the spec text (without `out`) or a line saying what was written.
pub fn run(urdf: &Path, out: Option<&Path>, force: bool) -> Result<String, InitError> {
    let robot =
        UrdfRobot::from_file(urdf).map_err(|source| InitError::Robot { path: urdf.to_owned(), source })?;
    let setup = analyse(&robot).map_err(|source| InitError::Setup { path: urdf.to_owned(), source })?;
    let gait = starter_gait(&setup, spec_text::GRAVITY)
        .map_err(|source| InitError::Setup { path: urdf.to_owned(), source })?;
    let dof = setup.mirror.twin.len();

    let urdf_abs = canonical_or_absolute(urdf)?;
    let (folder, target) = match out {
        Some(path) => {
            if path.file_name().is_none() || path.as_os_str().to_string_lossy().ends_with('/') {
                return Err(InitError::BadOutput { path: path.to_owned(), reason: "not a file name" });
            }
            if path.is_dir() {
                return Err(InitError::BadOutput {
                    path: path.to_owned(),
                    reason: "is a folder; give a file name, e.g. spec.ron",
                });
            }
            if !force && path.symlink_metadata().is_ok() {
                return Err(InitError::Exists { path: path.to_owned() });
            }
            let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            (canonical_or_absolute(parent)?, Some(path))
        }
        None => (canonical_or_absolute(Path::new("."))?, None),
    };
    // Written to a file, the URDF path is relative to its folder (the spec loader resolves
    // it there); printed, the spec has no folder yet: an absolute path works wherever it
    // is saved.
    let urdf_path = match target {
        Some(_) => spec_text::UrdfPath::Relative(relative_to(&urdf_abs, &folder)),
        None => spec_text::UrdfPath::Absolute(urdf_abs.to_string_lossy().into_owned()),
    };
    let text = spec_text::render(&setup, &gait, &robot.name, dof, &urdf_path, &urdf.display().to_string());

    // The spec must load back, as written, from where it will be.
    let name_for_errors = match target {
        Some(p) => folder.join(p.file_name().unwrap_or_default()),
        None => folder.join("spec.ron"),
    };
    egait_gait::spec::load_spec_str(&text, &name_for_errors.to_string_lossy())
        .map_err(|e| InitError::Invalid { urdf: urdf.to_owned(), source: Box::new(e) })?;

    let Some(path) = target else { return Ok(text) };
    write_atomically(path, &folder, text.as_bytes(), force)?;
    Ok(format!(
        "wrote {}: a starter gait for {} (z0 {} m, S {} m, D {} m, T {} s); run it with: egait run {}\n",
        path.display(),
        robot.name,
        spec_text::num(gait.com_height),
        spec_text::num(gait.length),
        spec_text::num(gait.width),
        spec_text::num(gait.duration),
        path.display()
    ))
}

/// Writes `bytes` to a temporary file beside `path`, then moves it onto `path`: a reader
/// sees the old file or the whole new one, never half of it. With `force` the move is a
/// rename over `path`; without, a hard link, which fails if `path` exists (a file created
/// since the first check is never replaced: the check and the move are one step).
fn write_atomically(path: &Path, folder: &Path, bytes: &[u8], force: bool) -> Result<(), InitError> {
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = folder.join(format!(".{name}.egait-init-{}.tmp", std::process::id()));
    let io = |action, source| InitError::Io { path: tmp.clone(), action, source };
    let result = (|| {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(|e| io("create", e))?;
        f.write_all(bytes).map_err(|e| io("write", e))?;
        f.sync_all().map_err(|e| io("sync", e))?;
        drop(f);
        if force {
            return std::fs::rename(&tmp, path).map_err(|source| InitError::Io {
                path: path.to_owned(),
                action: "rename the temporary file onto",
                source,
            });
        }
        move_without_replacing(&tmp, path)
    })();
    // The temporary file goes in every case (after a hard link, `path` holds the data).
    let _ = std::fs::remove_file(&tmp);
    result
}

/// Links `tmp` at `path` unless `path` exists, atomically. On a file system without hard
/// links (FAT, some network mounts) it falls back to a check then a rename, which a file
/// created in between could lose to; the message of the check says so if it fires.
fn move_without_replacing(tmp: &Path, path: &Path) -> Result<(), InitError> {
    match std::fs::hard_link(tmp, path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            Err(InitError::Exists { path: path.to_owned() })
        }
        Err(_) if path.symlink_metadata().is_ok() => Err(InitError::Exists { path: path.to_owned() }),
        Err(_) => std::fs::rename(tmp, path).map_err(|source| InitError::Io {
            path: path.to_owned(),
            action: "rename the temporary file onto",
            source,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_to_the_common_folder() {
        // Proves the URDF path written in a spec is relative to the spec's folder.
        let rel = relative_to(Path::new("/a/b/robots/r.urdf"), Path::new("/a/c/d"));
        assert_eq!(rel, "../../b/robots/r.urdf");
        assert_eq!(relative_to(Path::new("/a/r.urdf"), Path::new("/a")), "r.urdf");
        assert_eq!(relative_to(Path::new("/work/r.urdf"), Path::new("/tmp/x")), "/work/r.urdf");
    }

    #[test]
    fn without_force_an_existing_target_is_never_replaced() {
        // Proves the last step is a no-replace move: a file created after the early
        // existence check (here: before the write) is kept, the error is `Exists`, and no
        // temporary file is left; with `force` the same call replaces it.
        let dir = std::env::temp_dir().join(format!("egait-init-noreplace-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("spec.ron");
        std::fs::write(&target, "theirs").unwrap();
        let e = write_atomically(&target, &dir, b"ours", false).unwrap_err();
        assert!(matches!(e, InitError::Exists { .. }), "{e}");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "theirs");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
        write_atomically(&target, &dir, b"ours", true).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "ours");
        std::fs::remove_file(&target).unwrap();
        write_atomically(&target, &dir, b"new", false).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
        std::fs::remove_dir_all(&dir).ok();
    }
}
