//! The output folder of `egait run` (`--out DIR`): which folders it may replace, the staging
//! folder made before the solve, and the swap that puts the finished output in place.
//!
//! `DIR` is accepted when it is missing, an empty folder, a folder holding the marker file
//! [`MARKER`] (egait writes it into every output folder), or a folder whose every entry is a
//! regular file with one of egait's output names ([`names::ALL`]) and that holds a
//! `summary.json` egait wrote (outputs of egait versions that wrote no marker; the names
//! alone are too common). Anything else is refused ([`Refusal`]) before the solve: a
//! non-empty folder of other files (named in the message), a regular file, a path with no
//! final name (`/`, `.`, `..`, `foo/.`), a name longer than the file system allows, a folder that
//! contains the current folder or the spec being run, a parent that cannot be created or
//! written. Everything inside an accepted folder is replaced, files added to it included.
//!
//! [`OutputFolder::prepare`] checks all that and creates the run's staging folder
//! `.egait-tmp-<pid>-<n>` beside `DIR` (which proves the parent writable) and writes the
//! marker into it; the writers fill it; [`OutputFolder::commit`] swaps it in:
//! - on Linux, with `renameat2`: `RENAME_NOREPLACE` for a first output, `RENAME_EXCHANGE` to
//!   swap a new output with the previous one in one step (a process that looks at `DIR`
//!   always sees one complete output, old or new), then the previous one is removed. When
//!   two runs race, the loser of `NOREPLACE` exchanges instead: one complete output stays,
//!   every other folder is removed. A file system without `renameat2` support falls back to
//!   the following.
//! - elsewhere, the previous output is renamed aside, the new one renamed in, the old one
//!   removed: `DIR` is missing for the moment between the two renames, and a failure of the
//!   second puts the old folder back.
//!
//! Both check the previous folder again once it is moved (it may have been filled with the
//! user's files since the check) and put it back if it is not egait's; if putting it back
//! fails, it is never removed: the error says where it now is.
//!
//! A run that fails or is interrupted (Ctrl-C, SIGTERM: `interrupt.rs`) removes its staging
//! folder. Staging and set-aside folders left by killed runs (their names carry the pid,
//! [`leftover_pid`]) are removed by the next run into the same parent once that process no
//! longer runs (on Unix, `kill(pid, 0)`; elsewhere, when older than a day), and only when
//! their content is egait's ([`replaceable`]).

use super::{OutputError, interrupt, names, write_text};
use std::ffi::OsStr;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The marker file in every output folder egait writes: a folder holding it may be
/// replaced by a later run.
pub const MARKER: &str = ".egait-output";

/// Name prefix of a run's staging folder beside the output folder: `.egait-tmp-<pid>-<n>`.
const STAGING: &str = ".egait-tmp-";
/// Name prefix of a previous output renamed aside (the portable swap): `.egait-old-<pid>-<n>`.
const ASIDE: &str = ".egait-old-";

/// Why a path cannot be the output folder. Found before the solve, so nothing was computed
/// in vain and nothing was touched.
#[derive(Debug, thiserror::Error)]
#[error("`{}` cannot be the output folder: {reason}", .path.display())]
pub struct Refusal {
    /// The folder as it was asked for.
    pub path: PathBuf,
    /// Why, and what to do instead.
    pub reason: RefusalReason,
}

/// The reasons of a [`Refusal`], each with what to do instead.
#[derive(Debug, thiserror::Error)]
pub enum RefusalReason {
    /// `/`, `.`, `..`, an empty path, a path ending in `.` or `..`.
    #[error("the path has no final folder name; name the folder itself, e.g. `--out out/my_gait`")]
    NoFolderName,
    /// It exists and is not a folder.
    #[error("it is {kind}, not a folder; choose another --out path")]
    NotAFolder {
        /// "a regular file", "a FIFO", ...
        kind: &'static str,
    },
    /// A part of the path above the folder is not a folder.
    #[error("`{}` is {kind}, not a folder; choose another --out path", .ancestor.display())]
    AncestorNotAFolder {
        /// The offending part of the path.
        ancestor: PathBuf,
        /// What it is.
        kind: &'static str,
    },
    /// A symbolic link to nothing.
    #[error("it is a symbolic link to `{}`, which does not exist; remove the link or choose another --out path", .target.display())]
    DanglingLink {
        /// Where the link points.
        target: PathBuf,
    },
    /// A symbolic link that cannot be followed (a loop, a folder without permission).
    #[error("it is a symbolic link to `{}`, which cannot be followed: {source}; fix the link or choose another --out path", .target.display())]
    Unresolvable {
        /// Where the link points.
        target: PathBuf,
        /// Why it cannot be followed (ELOOP, EACCES, ...).
        source: std::io::Error,
    },
    /// A folder egait did not write.
    #[error(
        "it holds {} that egait did not write ({}); egait replaces only a folder it wrote \
         itself (one with a `{MARKER}` file): choose another --out folder, or empty this one",
        if *.total == 1 { "an entry" } else { "entries" },
        list(.examples, *.total)
    )]
    Foreign {
        /// One or two of the foreign entries (folders end with `/`).
        examples: Vec<String>,
        /// How many entries are foreign.
        total: usize,
    },
    /// Only files with egait's output names, but no marker and no `summary.json` egait wrote.
    #[error(
        "it holds only files named like egait's outputs, but no `{MARKER}` file and no \
         `summary.json` written by egait, so they may be yours: choose another --out folder, or empty this one"
    )]
    NoEgaitSummary,
    /// A folder egait did not write was found at the swap and could not be put back.
    #[error(
        "it was filled with other files during the run ({foreign}); putting it back failed ({source}): \
         your folder is now at `{}`, move it back by hand", .kept_at.display()
    )]
    NotPutBack {
        /// Why the folder is not egait's.
        foreign: Box<RefusalReason>,
        /// Where the folder is now (egait leaves it there).
        kept_at: PathBuf,
        /// Why it could not be put back.
        source: std::io::Error,
    },
    /// The current folder is the output folder or inside it.
    #[error("the current folder is inside it; run egait from another folder or choose another --out folder")]
    HoldsWorkingDir,
    /// The spec being run is inside it.
    #[error("it contains the spec being run (`{}`); move the spec or choose another --out folder", .spec.display())]
    HoldsSpec {
        /// The spec file.
        spec: PathBuf,
    },
    /// The final name does not fit the file system.
    #[error(
        "its name is {len} bytes long, more than the {max} this file system allows; choose a shorter name"
    )]
    NameTooLong {
        /// Length of the name in bytes.
        len: usize,
        /// The file system's limit.
        max: u64,
    },
    /// It cannot be listed.
    #[error("cannot look into it: {source}; choose another --out folder")]
    Unreadable {
        /// The underlying error.
        source: std::io::Error,
    },
    /// The parent folder cannot be created or written.
    #[error("cannot {action} `{}`: {source}; choose a folder where you can write", .parent.display())]
    Parent {
        /// The parent folder.
        parent: PathBuf,
        /// What failed ("create the folder", "create a folder in").
        action: &'static str,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// "`a`, `b/` and 3 more".
fn list(examples: &[String], total: usize) -> String {
    let named: Vec<String> = examples.iter().map(|e| format!("`{e}`")).collect();
    let mut s = named.join(", ");
    if total > examples.len() {
        s.push_str(&format!(" and {} more", total - examples.len()));
    }
    s
}

/// An output folder being made: the checked target and this run's staging folder.
///
/// Dropped without [`commit`](OutputFolder::commit) (a failed or abandoned run), it removes
/// the staging folder and the parent folders it created.
#[derive(Debug)]
pub struct OutputFolder {
    /// The folder as it was asked for (messages, the paths returned to the caller).
    shown: PathBuf,
    /// The directory entry that is replaced (a symbolic link resolved to its target).
    target: PathBuf,
    /// The staging folder, beside `target`.
    staging: PathBuf,
    /// Written into the marker.
    spec_name: String,
    /// Parent folders created by `prepare`, innermost first.
    created: Vec<PathBuf>,
    committed: bool,
}

impl OutputFolder {
    /// Checks that `dir` may receive the output (see the module doc), creates its missing
    /// parents, removes the leftovers of killed runs beside it and creates this run's
    /// staging folder. `protect` are files that must not be inside `dir` (the spec being
    /// run).
    pub fn prepare(dir: &Path, spec_name: &str, protect: &[&Path]) -> Result<OutputFolder, Refusal> {
        let refuse = |reason| Refusal { path: dir.to_owned(), reason };
        if dir.file_name().is_none() || ends_in_dot(dir) {
            return Err(refuse(RefusalReason::NoFolderName));
        }
        let target = resolve_link(dir).map_err(refuse)?;
        let name = target.file_name().ok_or_else(|| refuse(RefusalReason::NoFolderName))?.to_owned();
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
            _ => PathBuf::from("."),
        };
        let max = name_max(&parent);
        if name.len() as u64 > max {
            return Err(refuse(RefusalReason::NameTooLong { len: name.len(), max }));
        }
        let exists = inspect(&target).map_err(refuse)?;
        if exists {
            check_not_in_use(&target, protect).map_err(refuse)?;
        }
        let created = create_parents(&parent).map_err(refuse)?;
        remove_leftovers(&parent, &name.to_string_lossy());
        let staging = fresh_staging(&parent).map_err(|source| {
            remove_created(&created);
            refuse(RefusalReason::Parent { parent, action: "create a folder in", source })
        })?;
        let folder = OutputFolder {
            shown: dir.to_owned(),
            target,
            staging,
            spec_name: spec_name.to_owned(),
            created,
            committed: false,
        };
        // Marked at once: a staging folder left by a killed run is then recognisably egait's.
        if let Err(e) = write_text(&folder.staging.join(MARKER), &marker_text(spec_name)) {
            let source = match e {
                OutputError::Io { source, .. } => source,
                other => std::io::Error::other(other.to_string()),
            };
            let parent = folder.staging.parent().map(Path::to_owned).unwrap_or_default();
            return Err(refuse(RefusalReason::Parent { parent, action: "write a file in", source }));
        }
        Ok(folder)
    }

    /// The folder the files are written into until [`commit`](OutputFolder::commit).
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The output folder as it was asked for.
    pub fn path(&self) -> &Path {
        &self.shown
    }

    /// The spec name written into the marker.
    pub fn spec_name(&self) -> &str {
        &self.spec_name
    }

    /// Puts the staging folder (marked since `prepare`) in place of the output folder (see
    /// the module doc) and removes the previous output. The folder is checked again first:
    /// if it was filled with other files during the solve, it is refused and left as it is.
    /// `Ok(Some(path))`: the new output is in place but the previous one could not be removed
    /// entirely; what is left of it is at `path` (for a warning).
    pub fn commit(mut self) -> Result<Option<PathBuf>, OutputError> {
        let mut pending = interrupt::hold();
        let swapped = swap_into_place(&self.staging, &self.target, &self.shown, &mut pending);
        // The staging path is this run's to remove only while it is pending: a user's folder
        // that could not be put back is taken off the list (and must survive the drop).
        self.committed = swapped.is_ok() || !pending.contains(&self.staging);
        drop(pending);
        if let Some(parent) = self.target.parent() {
            sync_folder(parent);
        }
        // The previous output is removed without the lock: a signal meanwhile removes it too.
        let Some(old) = swapped? else { return Ok(None) };
        empty_in_parallel(&old);
        let removed = interrupt::remove_folder(&old);
        interrupt::forget(&mut interrupt::hold(), &old);
        Ok((!removed).then_some(old))
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        interrupt::remove_folder(&self.staging);
        interrupt::forget(&mut interrupt::hold(), &self.staging);
        remove_created(&self.created);
    }
}

/// The text of the marker file.
fn marker_text(spec_name: &str) -> String {
    format!(
        "egait output folder, written by egait {} for the spec `{spec_name}`.\n\
         egait replaces this folder, with everything in it, when it is run again with this --out.\n\
         A folder without this file is replaced only if it holds nothing but egait's output files.\n",
        env!("CARGO_PKG_VERSION"),
    )
}

/// Removes the parent folders `prepare` created (innermost first), as long as they are empty.
fn remove_created(created: &[PathBuf]) {
    for p in created {
        if std::fs::remove_dir(p).is_err() {
            break;
        }
    }
}

/// What a file-system entry is, for messages.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_block_device() || t.is_char_device() {
            return "a device";
        }
    }
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// Whether the path as written ends in a `.` or `..` component (`foo/.`, `foo/..`, `./`):
/// `Path::file_name` reads `foo/.` as `foo`, but no folder can be renamed onto `foo/.`.
fn ends_in_dot(dir: &Path) -> bool {
    let raw = dir.as_os_str().as_encoded_bytes();
    let trimmed =
        raw.iter().rposition(|&b| !std::path::is_separator(b as char)).map_or(&raw[..0], |i| &raw[..=i]);
    let last = trimmed.rsplit(|&b| std::path::is_separator(b as char)).next().unwrap_or(trimmed);
    last == b"." || last == b".."
}

/// `dir`, or the folder it links to when it is a symbolic link (the link is kept; the
/// folder it points to is replaced).
fn resolve_link(dir: &Path) -> Result<PathBuf, RefusalReason> {
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(dir).map_err(|source| {
            let target = std::fs::read_link(dir).unwrap_or_default();
            if source.kind() == ErrorKind::NotFound {
                RefusalReason::DanglingLink { target }
            } else {
                RefusalReason::Unresolvable { target, source }
            }
        }),
        _ => Ok(dir.to_owned()),
    }
}

/// Whether `target` exists (Ok(false): missing) and may be replaced.
fn inspect(target: &Path) -> Result<bool, RefusalReason> {
    match std::fs::symlink_metadata(target) {
        Ok(m) if m.is_dir() => replaceable(target).map(|()| true),
        Ok(m) => Err(RefusalReason::NotAFolder { kind: kind_of(m.file_type()) }),
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(false),
        Err(e) => Err(match non_folder_ancestor(target) {
            Some((ancestor, kind)) => RefusalReason::AncestorNotAFolder { ancestor, kind },
            None => RefusalReason::Unreadable { source: e },
        }),
    }
}

/// The nearest existing ancestor of `path` when it is not a folder.
fn non_folder_ancestor(path: &Path) -> Option<(PathBuf, &'static str)> {
    for a in path.ancestors().skip(1).filter(|a| !a.as_os_str().is_empty()) {
        if let Ok(m) = std::fs::symlink_metadata(a) {
            let m = if m.file_type().is_symlink() { std::fs::metadata(a).ok()? } else { m };
            return (!m.is_dir()).then(|| (a.to_owned(), kind_of(m.file_type())));
        }
    }
    None
}

/// Ok if the existing folder `dir` is empty, holds the marker, or holds only egait's output
/// files (regular files with their names) including a `summary.json` that egait wrote (see
/// [`is_egaits_summary`]): `summary.json` and `trajectory.csv` are common names, so the
/// names alone do not make a folder egait's.
pub fn replaceable(dir: &Path) -> Result<(), RefusalReason> {
    let entries = std::fs::read_dir(dir).map_err(|source| RefusalReason::Unreadable { source })?;
    let mut foreign = Vec::new();
    let mut any = false;
    for entry in entries {
        let entry = entry.map_err(|source| RefusalReason::Unreadable { source })?;
        any = true;
        let name = entry.file_name();
        let file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if file && name == MARKER {
            return Ok(());
        }
        if !(file && names::ALL.iter().any(|n| name == OsStr::new(n))) {
            let dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
            foreign.push(format!("{}{}", name.to_string_lossy(), if dir { "/" } else { "" }));
        }
    }
    if foreign.is_empty() {
        return if !any || is_egaits_summary(&dir.join(names::SUMMARY)) {
            Ok(())
        } else {
            Err(RefusalReason::NoEgaitSummary)
        };
    }
    foreign.sort();
    let total = foreign.len();
    foreign.truncate(2);
    Err(RefusalReason::Foreign { examples: foreign, total })
}

/// Whether `path` is a `summary.json` egait wrote: a JSON object with its `spec`,
/// `robot.dof` and `zmp_max_error` fields (files larger than any summary are not read).
fn is_egaits_summary(path: &Path) -> bool {
    const MAX_SUMMARY_BYTES: u64 = 1 << 20;
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() <= MAX_SUMMARY_BYTES) {
        return false;
    }
    let Ok(text) = std::fs::read_to_string(path) else { return false };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else { return false };
    value.get("spec").is_some_and(serde_json::Value::is_string)
        && value.get("robot").and_then(|r| r.get("dof")).is_some_and(serde_json::Value::is_u64)
        && value.get("zmp_max_error").is_some()
}

/// Refuses an existing `target` that holds the current folder or one of `protect`.
fn check_not_in_use(target: &Path, protect: &[&Path]) -> Result<(), RefusalReason> {
    let Ok(canonical) = std::fs::canonicalize(target) else { return Ok(()) };
    if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize)
        && cwd.starts_with(&canonical)
    {
        return Err(RefusalReason::HoldsWorkingDir);
    }
    for p in protect {
        if let Ok(c) = std::fs::canonicalize(p)
            && c.starts_with(&canonical)
        {
            return Err(RefusalReason::HoldsSpec { spec: p.to_path_buf() });
        }
    }
    Ok(())
}

/// The longest file name the file system of `parent` (or of its nearest existing ancestor)
/// takes, in bytes.
fn name_max(parent: &Path) -> u64 {
    #[cfg(unix)]
    for a in parent.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if let Ok(s) = rustix::fs::statvfs(a) {
            if s.f_namemax > 0 {
                return s.f_namemax;
            }
            break;
        }
    }
    let _ = parent;
    255
}

/// Creates `parent` and its missing ancestors; returns those created, innermost first.
fn create_parents(parent: &Path) -> Result<Vec<PathBuf>, RefusalReason> {
    let missing: Vec<PathBuf> = parent
        .ancestors()
        .filter(|a| !a.as_os_str().is_empty())
        .take_while(|a| std::fs::symlink_metadata(a).is_err_and(|e| e.kind() == ErrorKind::NotFound))
        .map(Path::to_owned)
        .collect();
    match std::fs::create_dir_all(parent) {
        Ok(()) => {}
        Err(source) => {
            remove_created(&missing);
            return Err(match std::fs::metadata(parent) {
                Ok(m) if !m.is_dir() => RefusalReason::AncestorNotAFolder {
                    ancestor: parent.to_owned(),
                    kind: kind_of(m.file_type()),
                },
                _ => match non_folder_ancestor(parent) {
                    Some((ancestor, kind)) => RefusalReason::AncestorNotAFolder { ancestor, kind },
                    None => RefusalReason::Parent {
                        parent: parent.to_owned(),
                        action: "create the folder",
                        source,
                    },
                },
            });
        }
    }
    if !std::fs::metadata(parent).is_ok_and(|m| m.is_dir()) {
        return Err(RefusalReason::AncestorNotAFolder { ancestor: parent.to_owned(), kind: "not a folder" });
    }
    Ok(missing)
}

/// A name `parent/<prefix><pid>-<n>` that this process has not used.
fn fresh_name(parent: &Path, prefix: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent.join(format!("{prefix}{}-{n}", std::process::id()))
}

/// Creates this run's empty staging folder in `parent` (registered for removal on a
/// signal before it exists).
fn fresh_staging(parent: &Path) -> std::io::Result<PathBuf> {
    loop {
        let path = fresh_name(parent, STAGING);
        interrupt::register(&path);
        match std::fs::create_dir(&path) {
            Ok(()) => return Ok(path),
            Err(e) => {
                interrupt::forget(&mut interrupt::hold(), &path);
                if e.kind() != ErrorKind::AlreadyExists {
                    return Err(e);
                }
            }
        }
    }
}

/// The pid in the name of a leftover of a run into the output folder `target_name`:
/// `.egait-tmp-<pid>-<n>`, `.egait-old-<pid>-<n>`, or egait 0.1.0's
/// `.<target_name>.tmp-<pid>-<nanos>-<n>` and `.<target_name>.old-<pid>-<nanos>-<n>` (nanos:
/// a time stamp of at least 16 digits). Nothing looser: a user's `.config.old-2024-05-17`
/// is not a leftover.
pub fn leftover_pid(name: &str, target_name: &str) -> Option<u32> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    for prefix in [STAGING, ASIDE] {
        if let Some(rest) = name.strip_prefix(prefix) {
            let (pid, n) = rest.split_once('-')?;
            return (digits(pid) && digits(n)).then(|| pid.parse().ok())?;
        }
    }
    let own = name.strip_prefix('.')?.strip_prefix(target_name)?;
    let tail = own.strip_prefix(".tmp-").or_else(|| own.strip_prefix(".old-"))?;
    let parts: Vec<&str> = tail.split('-').collect();
    let well_formed = parts.len() == 3
        && parts.iter().all(|p| digits(p))
        && parts[1].len() >= 16
        && !target_name.is_empty();
    well_formed.then(|| parts[0].parse().ok())?
}

/// Whether the process `pid` that left `entry` is gone.
fn abandoned(pid: u32, entry: &std::fs::DirEntry) -> bool {
    if pid == std::process::id() {
        return false;
    }
    #[cfg(unix)]
    {
        let _ = entry;
        match i32::try_from(pid).ok().and_then(rustix::process::Pid::from_raw) {
            Some(p) => rustix::process::test_kill_process(p) == Err(rustix::io::Errno::SRCH),
            None => false,
        }
    }
    #[cfg(not(unix))]
    {
        let day = std::time::Duration::from_secs(24 * 3600);
        entry
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age > day)
    }
}

/// Removes the staging and set-aside folders that killed runs into `target_name` left in
/// `parent`: only folders named as such ([`leftover_pid`]), whose process is gone, and whose
/// content is egait's ([`replaceable`]: a user's folder that happens to match the name stays).
pub fn remove_leftovers(parent: &Path, target_name: &str) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|n| leftover_pid(n, target_name)) else { continue };
        if entry.file_type().is_ok_and(|t| t.is_dir())
            && abandoned(pid, &entry)
            && replaceable(&entry.path()).is_ok()
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

fn io_error(path: &Path, action: &'static str, source: std::io::Error) -> OutputError {
    OutputError::Io { path: path.to_owned(), action, source }
}

/// The folder at `target` may be replaced now (checked again at the swap).
fn still_replaceable(target: &Path, shown: &Path) -> Result<(), OutputError> {
    inspect(target)
        .map(drop)
        .map_err(|reason| OutputError::Refused(Refusal { path: shown.to_owned(), reason }))
}

/// Puts the complete folder `staging` at `target`. `Ok(Some(old))`: the previous output,
/// now at `old` (still in `pending`), for the caller to remove once the lock is released.
/// `pending` is the locked list of folders a signal removes.
fn swap_into_place(
    staging: &Path,
    target: &Path,
    shown: &Path,
    pending: &mut Vec<PathBuf>,
) -> Result<Option<PathBuf>, OutputError> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    if let Some(done) = exchange_into_place(staging, target, shown, pending) {
        return done;
    }
    aside_into_place(staging, target, shown, pending)
}

/// The refusal of a folder found foreign after it was moved to `moved_to`, once
/// `put_back` tried to return it to its place. If that failed, the folder stays where it is
/// (off `pending`: nothing removes it) and the error says where.
fn put_back_foreign(
    reason: RefusalReason,
    moved_to: &Path,
    shown: &Path,
    pending: &mut Vec<PathBuf>,
    put_back: impl FnOnce() -> std::io::Result<()>,
) -> OutputError {
    let put_back =
        if faults::fail_put_back() { Err(std::io::Error::other("injected failure")) } else { put_back() };
    let reason = match put_back {
        Ok(()) => reason,
        Err(source) => {
            interrupt::forget(pending, moved_to);
            RefusalReason::NotPutBack { foreign: Box::new(reason), kept_at: moved_to.to_owned(), source }
        }
    };
    OutputError::Refused(Refusal { path: shown.to_owned(), reason })
}

/// The Linux swap; `None` when the file system does not support `renameat2`'s flags.
#[cfg(any(target_os = "linux", target_os = "android"))]
fn exchange_into_place(
    staging: &Path,
    target: &Path,
    shown: &Path,
    pending: &mut Vec<PathBuf>,
) -> Option<Result<Option<PathBuf>, OutputError>> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    use rustix::io::Errno;
    let unsupported = |e: Errno| matches!(e, Errno::INVAL | Errno::NOSYS | Errno::OPNOTSUPP);
    let fail = |e: Errno| Some(Err(io_error(shown, "move the new output into place", e.into())));
    // A few rounds: another run may put or take a folder at `target` between two calls.
    for _ in 0..8 {
        match renameat_with(CWD, staging, CWD, target, RenameFlags::NOREPLACE) {
            Ok(()) => return Some(Ok(None)),
            Err(e) if unsupported(e) => return None,
            Err(Errno::EXIST | Errno::NOTEMPTY) => {}
            Err(e) => return fail(e),
        }
        if let Err(e) = still_replaceable(target, shown) {
            return Some(Err(e));
        }
        faults::before_swap();
        match renameat_with(CWD, staging, CWD, target, RenameFlags::EXCHANGE) {
            Ok(()) => {}
            Err(Errno::NOENT) => continue,
            Err(e) if unsupported(e) => return None,
            Err(e) => return fail(e),
        }
        // `staging` now holds the previous output. Make sure it is one egait may remove
        // (it could have changed since the check); if not, put it back.
        if let Err(reason) = replaceable(staging) {
            let back = || renameat_with(CWD, staging, CWD, target, RenameFlags::EXCHANGE).map_err(Into::into);
            return Some(Err(put_back_foreign(reason, staging, shown, pending, back)));
        }
        return Some(Ok(Some(staging.to_owned())));
    }
    fail(Errno::BUSY)
}

/// The portable swap: rename the previous output aside, check it, rename the new one in.
/// `Ok(Some(old))` as for [`swap_into_place`] (public for its test: on Linux it runs only
/// on file systems without `renameat2` flags).
pub fn aside_into_place(
    staging: &Path,
    target: &Path,
    shown: &Path,
    pending: &mut Vec<PathBuf>,
) -> Result<Option<PathBuf>, OutputError> {
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut last = None;
    for _ in 0..8 {
        if std::fs::symlink_metadata(target).is_err() {
            match std::fs::rename(staging, target) {
                Ok(()) => return Ok(None),
                Err(e) => {
                    // Someone else put a folder there meanwhile: swap with it instead.
                    if std::fs::symlink_metadata(target).is_err() {
                        return Err(io_error(shown, "move the new output into place", e));
                    }
                    last = Some(e);
                    continue;
                }
            }
        }
        still_replaceable(target, shown)?;
        faults::before_swap();
        let aside = fresh_name(&parent, ASIDE);
        pending.push(aside.clone());
        match std::fs::rename(target, &aside) {
            Ok(()) => {}
            Err(e) => {
                interrupt::forget(pending, &aside);
                if e.kind() == ErrorKind::NotFound {
                    continue;
                }
                return Err(io_error(shown, "move the previous output aside", e));
            }
        }
        // It could have changed since the check: a foreign folder goes back untouched.
        if let Err(reason) = replaceable(&aside) {
            let err = put_back_foreign(reason, &aside, shown, pending, || std::fs::rename(&aside, target));
            interrupt::forget(pending, &aside);
            return Err(err);
        }
        match std::fs::rename(staging, target) {
            Ok(()) => return Ok(Some(aside)),
            Err(e) => {
                let back = if faults::fail_put_back() {
                    Err(std::io::Error::other("injected failure"))
                } else {
                    std::fs::rename(&aside, target)
                };
                if let Err(source) = back {
                    // The previous output is not put back: it stays where it is, said so.
                    interrupt::forget(pending, &aside);
                    return Err(OutputError::Io {
                        path: aside,
                        action: "put the previous output back (it stays here; the new output \
                                 could not be moved in)",
                        source,
                    });
                }
                interrupt::forget(pending, &aside);
                last = Some(e);
            }
        }
    }
    Err(io_error(shown, "move the new output into place", last.unwrap_or_else(|| ErrorKind::Other.into())))
}

/// The most threads [`empty_in_parallel`] removes entries on.
const REMOVAL_THREADS: usize = 8;

/// Removes what is in `dir` (best effort), its entries shared among a few threads: an
/// unlink can wait a clock tick on the file system's journal (ext4, just after the syncs of
/// a run), and they wait together. The folder itself is left for
/// [`interrupt::remove_folder`].
fn empty_in_parallel(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    let per_thread = paths.len().div_ceil(REMOVAL_THREADS).max(1);
    std::thread::scope(|scope| {
        for chunk in paths.chunks(per_thread) {
            // Without a thread, the entries are left to `remove_folder`.
            let _ = std::thread::Builder::new().spawn_scoped(scope, move || {
                for path in chunk {
                    // A symbolic link is removed, never followed.
                    let _ = match std::fs::symlink_metadata(path) {
                        Ok(m) if m.is_dir() => std::fs::remove_dir_all(path),
                        _ => std::fs::remove_file(path),
                    };
                }
            });
        }
    });
}

/// Flushes a folder's entries to disk (best effort: renames survive a power cut).
fn sync_folder(dir: &Path) {
    #[cfg(unix)]
    if let Ok(f) = std::fs::File::open(if dir.as_os_str().is_empty() { Path::new(".") } else { dir }) {
        let _ = f.sync_all();
    }
    let _ = dir;
}

/// Faults injected by the tests (`out_swap.rs`) into the swap, which no real test can time:
/// a hook run between the last check and the swap, and a failing put-back. Outside tests,
/// both do nothing.
#[cfg(test)]
pub mod faults {
    use std::cell::{Cell, RefCell};
    thread_local! {
        /// Run once, just before the swap.
        pub static BEFORE_SWAP: RefCell<Option<Box<dyn FnOnce()>>> = RefCell::new(None);
        /// Make every put-back fail.
        pub static FAIL_PUT_BACK: Cell<bool> = const { Cell::new(false) };
    }
    pub(super) fn before_swap() {
        if let Some(hook) = BEFORE_SWAP.with(|h| h.borrow_mut().take()) {
            hook();
        }
    }
    pub(super) fn fail_put_back() -> bool {
        FAIL_PUT_BACK.with(Cell::get)
    }
}

#[cfg(not(test))]
mod faults {
    pub(super) fn before_swap() {}
    pub(super) fn fail_put_back() -> bool {
        false
    }
}
