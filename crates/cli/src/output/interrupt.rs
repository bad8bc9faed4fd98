//! Ctrl-C (SIGINT) and SIGTERM during `egait run`: the run's unfinished staging folder is
//! removed, a line says so, and the process then dies of that signal (its default action
//! is restored and the signal raised again), so a shell sees a death by signal (status 130,
//! 143) and a loop around egait stops as it would for any program.
//!
//! The staging folders of the running process are kept in a list. A dedicated thread
//! (`signal-hook`'s iterator: the handler itself only wakes it, so no allocation or lock
//! happens inside the signal handler) removes them and dies. The swap of a finished output
//! into place holds the list's lock from its first rename to its last ([`hold`]), so a
//! signal never lands between two renames: it is handled before the swap (the previous
//! output stays) or after it (the new one is in place). The previous output is removed
//! after the lock is released (it stays on the list, so a signal meanwhile removes it too).
//!
//! SIGHUP is left alone (a run under `nohup` must survive a closed terminal), and so is a
//! SIGINT the process inherited as ignored (a shell's background job: Ctrl-C in the
//! terminal is not meant for it). On non-Unix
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
            let wanted: Vec<i32> = [SIGINT, SIGTERM].into_iter().filter(|&s| !inherited_ignored(s)).collect();
            let Ok(mut signals) = signal_hook::iterator::Signals::new(&wanted) else {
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
                    // The lock stays held: no swap can start while the process ends. The
                    // default action is restored and the signal raised: the process dies of it.
                    let _ = signal_hook::low_level::emulate_default_handler(signal);
                    // Not reached unless raising failed: the shell's code for that signal.
                    std::process::exit(128 + signal);
                }
            });
            drop(spawned);
        });
    }
}

/// Whether `signal` is ignored as the process started (inherited from the shell: a
/// background job's SIGINT). Such a signal keeps being ignored.
#[cfg(unix)]
fn inherited_ignored(signal: i32) -> bool {
    let mut current = std::mem::MaybeUninit::<libc::sigaction>::zeroed();
    // SAFETY: a query only (no new action is given); `current` is a valid, writable
    // `sigaction` that the call fills in.
    let queried = unsafe { libc::sigaction(signal, std::ptr::null(), current.as_mut_ptr()) } == 0;
    // SAFETY: zero-initialised, and filled in by the call when it succeeded.
    queried && unsafe { current.assume_init() }.sa_sigaction == libc::SIG_IGN
}

/// Removes a folder, retrying a few times: the main thread may still be creating a file in
/// it while it is being emptied. Whether it is gone.
pub(crate) fn remove_folder(path: &Path) -> bool {
    for _ in 0..5 {
        match std::fs::remove_dir_all(path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => continue,
            _ => return true,
        }
    }
    false
}
