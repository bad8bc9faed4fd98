//! The output folder of `egait run` (`--out DIR`): which folders it may replace, the staging
//! folder made before the solve, and the swap that puts the finished output in place.
//!
//! `DIR` is accepted when it is missing, an empty folder, a folder holding the marker file
//! [`MARKER`] (egait writes it into every output folder), or a folder whose every entry is a
//! regular file with one of egait's output names ([`names::ALL`]: outputs of egait versions
//! that wrote no marker). Anything else is refused ([`Refusal`]) before the solve: a
//! non-empty folder of other files (named in the message), a regular file, a path with no
//! final name (`/`, `.`, `..`), a name longer than the file system allows, a folder that
//! contains the current folder or the spec being run, a parent that cannot be created or
//! written. Everything inside an accepted folder is replaced, files added to it included.
//!
//! [`OutputFolder::prepare`] checks all that and creates the run's staging folder
//! `.egait-tmp-<pid>-<n>` beside `DIR` (which proves the parent writable); the writers fill
//! it; [`OutputFolder::commit`] writes the marker and swaps it in:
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
//! A run that fails or is interrupted (Ctrl-C, SIGTERM: `interrupt.rs`) removes its staging
//! folder. Staging and set-aside folders left by killed runs (their names carry the pid) are
//! removed by the next run into the same parent once that process no longer runs (on Unix,
//! `kill(pid, 0)`; elsewhere, when older than a day).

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
    /// `/`, `.`, `..`, an empty path, a path ending in `..`.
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
        if dir.file_name().is_none() {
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
        remove_leftovers(&parent);
        let staging = fresh_staging(&parent).map_err(|source| {
            remove_created(&created);
            refuse(RefusalReason::Parent { parent, action: "create a folder in", source })
        })?;
        Ok(OutputFolder {
            shown: dir.to_owned(),
            target,
            staging,
            spec_name: spec_name.to_owned(),
            created,
            committed: false,
        })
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

    /// Writes the marker into the staging folder and puts it in place of the output folder
    /// (see the module doc); the previous output is removed. The folder is checked again
    /// first: if it was filled with other files during the solve, it is refused and left
    /// as it is.
    pub fn commit(mut self) -> Result<(), OutputError> {
        let marker = self.staging.join(MARKER);
        let text = format!(
            "egait output folder, written by egait {} for the spec `{}`.\n\
             egait replaces this folder, with everything in it, when it is run again with this --out.\n\
             A folder without this file is replaced only if it holds nothing but egait's output files.\n",
            env!("CARGO_PKG_VERSION"),
            self.spec_name
        );
        write_text(&marker, &text).map_err(|e| e.relocated(&self.staging, &self.shown))?;
        let mut pending = interrupt::hold();
        let swapped = swap_into_place(&self.staging, &self.target, &self.shown);
        if swapped.is_ok() {
            self.committed = true;
            interrupt::forget(&mut pending, &self.staging);
        }
        drop(pending);
        if let Some(parent) = self.target.parent() {
            sync_folder(parent);
        }
        swapped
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

/// `dir`, or the folder it links to when it is a symbolic link (the link is kept; the
/// folder it points to is replaced).
fn resolve_link(dir: &Path) -> Result<PathBuf, RefusalReason> {
    match std::fs::symlink_metadata(dir) {
        Ok(m) if m.file_type().is_symlink() => std::fs::canonicalize(dir)
            .map_err(|_| RefusalReason::DanglingLink { target: std::fs::read_link(dir).unwrap_or_default() }),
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
/// files (regular files with their names).
pub fn replaceable(dir: &Path) -> Result<(), RefusalReason> {
    let entries = std::fs::read_dir(dir).map_err(|source| RefusalReason::Unreadable { source })?;
    let mut foreign = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| RefusalReason::Unreadable { source })?;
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
        return Ok(());
    }
    foreign.sort();
    let total = foreign.len();
    foreign.truncate(2);
    Err(RefusalReason::Foreign { examples: foreign, total })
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

/// The pid in the name of a leftover of a run: `.egait-tmp-<pid>-<n>`, `.egait-old-<pid>-<n>`,
/// or egait 0.1.0's `.<name>.tmp-<pid>-<nanos>-<n>` and `.<name>.old-<pid>-<nanos>-<n>`.
pub fn leftover_pid(name: &str) -> Option<u32> {
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    for prefix in [STAGING, ASIDE] {
        if let Some(rest) = name.strip_prefix(prefix) {
            let (pid, n) = rest.split_once('-')?;
            return (digits(pid) && digits(n)).then(|| pid.parse().ok())?;
        }
    }
    if !name.starts_with('.') {
        return None;
    }
    let (_, tail) = name.rsplit_once(".tmp-").or_else(|| name.rsplit_once(".old-"))?;
    let parts: Vec<&str> = tail.split('-').collect();
    (parts.len() == 3 && parts.iter().all(|p| digits(p))).then(|| parts[0].parse().ok())?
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

/// Removes the staging and set-aside folders that killed runs left in `parent`.
pub fn remove_leftovers(parent: &Path) {
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(leftover_pid) else { continue };
        if entry.file_type().is_ok_and(|t| t.is_dir()) && abandoned(pid, &entry) {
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

/// Puts the complete folder `staging` at `target`, removing what was there.
fn swap_into_place(staging: &Path, target: &Path, shown: &Path) -> Result<(), OutputError> {
    #[cfg(any(target_os = "linux", target_os = "android"))]
    if let Some(done) = exchange_into_place(staging, target, shown) {
        return done;
    }
    aside_into_place(staging, target, shown)
}

/// The Linux swap; `None` when the file system does not support `renameat2`'s flags.
#[cfg(any(target_os = "linux", target_os = "android"))]
fn exchange_into_place(staging: &Path, target: &Path, shown: &Path) -> Option<Result<(), OutputError>> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    use rustix::io::Errno;
    let unsupported = |e: Errno| matches!(e, Errno::INVAL | Errno::NOSYS | Errno::OPNOTSUPP);
    let fail = |e: Errno| Some(Err(io_error(shown, "move the new output into place", e.into())));
    // A few rounds: another run may put or take a folder at `target` between two calls.
    for _ in 0..8 {
        match renameat_with(CWD, staging, CWD, target, RenameFlags::NOREPLACE) {
            Ok(()) => return Some(Ok(())),
            Err(e) if unsupported(e) => return None,
            Err(Errno::EXIST | Errno::NOTEMPTY) => {}
            Err(e) => return fail(e),
        }
        if let Err(e) = still_replaceable(target, shown) {
            return Some(Err(e));
        }
        match renameat_with(CWD, staging, CWD, target, RenameFlags::EXCHANGE) {
            Ok(()) => {}
            Err(Errno::NOENT) => continue,
            Err(e) if unsupported(e) => return None,
            Err(e) => return fail(e),
        }
        // `staging` now holds the previous output. Make sure it is one egait may remove
        // (it could have changed since the check); if not, put it back.
        if let Err(reason) = replaceable(staging) {
            let _ = renameat_with(CWD, staging, CWD, target, RenameFlags::EXCHANGE);
            return Some(Err(OutputError::Refused(Refusal { path: shown.to_owned(), reason })));
        }
        interrupt::remove_folder(staging);
        return Some(Ok(()));
    }
    fail(Errno::BUSY)
}

/// The portable swap: rename the previous output aside, the new one in, remove the old one
/// (public for its test: on Linux it runs only on file systems without `renameat2` flags).
pub fn aside_into_place(staging: &Path, target: &Path, shown: &Path) -> Result<(), OutputError> {
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    let mut last = None;
    for _ in 0..8 {
        if std::fs::symlink_metadata(target).is_err() {
            match std::fs::rename(staging, target) {
                Ok(()) => return Ok(()),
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
        let aside = fresh_name(&parent, ASIDE);
        match std::fs::rename(target, &aside) {
            Ok(()) => {}
            Err(e) if e.kind() == ErrorKind::NotFound => continue,
            Err(e) => return Err(io_error(shown, "move the previous output aside", e)),
        }
        match std::fs::rename(staging, target) {
            Ok(()) => {
                interrupt::remove_folder(&aside);
                return Ok(());
            }
            Err(e) => {
                if std::fs::rename(&aside, target).is_err() {
                    // Another run's output took the place: ours is no longer the newest.
                    interrupt::remove_folder(&aside);
                }
                last = Some(e);
            }
        }
    }
    Err(io_error(shown, "move the new output into place", last.unwrap_or_else(|| ErrorKind::Other.into())))
}

/// Flushes a folder's entries to disk (best effort: renames survive a power cut).
fn sync_folder(dir: &Path) {
    #[cfg(unix)]
    if let Ok(f) = std::fs::File::open(if dir.as_os_str().is_empty() { Path::new(".") } else { dir }) {
        let _ = f.sync_all();
    }
    let _ = dir;
}
