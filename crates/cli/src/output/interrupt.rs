//! Ctrl-C (SIGINT) and SIGTERM during `egait run`: the run's unfinished staging folder is
//! removed, a line says so, and the process exits with 128 + the signal number (130, 143),
//! as a shell reports a process killed by that signal.
//!
//! The staging folders of the running process are kept in a list. A dedicated thread
//! (`signal-hook`'s iterator: the handler itself only wakes it, so no allocation or lock
//! happens inside the signal handler) removes them and exits. The swap of a finished output
//! into place holds the list's lock from start to end ([`hold`]), so a signal never lands
//! between two renames: it is handled before the swap (the previous output stays) or after
//! it (the new one is in place).
//!
//! SIGHUP is left alone (a run under `nohup` must survive a closed terminal). On non-Unix
//! systems no handler is installed: a killed run's staging folder is removed by the next
//! run into the same parent (see `folder.rs`).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The staging folders of this process that a signal must remove.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The list of pending folders, locked (a panic elsewhere does not make it unusable).
pub(crate) fn hold() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Adds a folder to remove on a signal (call before creating it).
pub(crate) fn register(path: &Path) {
    hold().push(path.to_owned());
}

/// Forgets a folder (it was moved into place or removed).
pub(crate) fn forget(pending: &mut Vec<PathBuf>, path: &Path) {
    pending.retain(|p| p != path);
}

/// Installs the SIGINT and SIGTERM handling, once per process. Without it (a library use,
/// a failure to install) a signal kills the process as usual.
pub fn install() {
    #[cfg(unix)]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            use signal_hook::consts::{SIGINT, SIGTERM};
            let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
                return;
            };
            let spawned = std::thread::Builder::new().name("egait-signals".into()).spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    let pending = hold();
                    for path in pending.iter() {
                        remove_folder(path);
                    }
                    let name = if signal == SIGINT { "Ctrl-C (SIGINT)" } else { "SIGTERM" };
                    let what = if pending.is_empty() {
                        String::new()
                    } else {
                        "; its unfinished output was removed, the output folder is as it was".to_owned()
                    };
                    eprintln!("\negait: stopped by {name}{what}");
                    // The lock stays held: no swap can start while the process ends.
                    std::process::exit(128 + signal);
                }
            });
            drop(spawned);
        });
    }
}

/// Removes a folder, retrying a few times: the main thread may still be creating a file in
/// it while it is being emptied.
pub(crate) fn remove_folder(path: &Path) {
    for _ in 0..5 {
        match std::fs::remove_dir_all(path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => continue,
            _ => return,
        }
    }
}
