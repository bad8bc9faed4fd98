//! The pieces of the output-folder swap that the end-to-end tests (`out_dir.rs`) cannot
//! reach on Linux: the portable rename-aside swap (used where `renameat2` is missing), the
//! rules of `replaceable`, and the names of leftovers the next run may remove.

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;

use output::folder::{MARKER, aside_into_place, leftover_pid, replaceable};
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("egait-out-swap-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A complete staging folder holding `text` in summary.json, with the marker.
fn staged(base: &Path, name: &str, text: &str) -> PathBuf {
    let s = base.join(name);
    std::fs::create_dir(&s).unwrap();
    std::fs::write(s.join("summary.json"), text).unwrap();
    std::fs::write(s.join(MARKER), "egait").unwrap();
    s
}

/// The portable swap puts a first output in place, replaces a previous one (removing it,
/// leaving nothing aside), and refuses a folder of other files without touching it.
#[test]
fn the_portable_swap_replaces_egaits_folders_and_nothing_else() {
    let base = scratch("aside");
    let target = base.join("res");
    aside_into_place(&staged(&base, ".egait-tmp-1-0", "first"), &target, &target).unwrap();
    assert_eq!(std::fs::read_to_string(target.join("summary.json")).unwrap(), "first");
    aside_into_place(&staged(&base, ".egait-tmp-1-1", "second"), &target, &target).unwrap();
    assert_eq!(std::fs::read_to_string(target.join("summary.json")).unwrap(), "second");
    assert_eq!(names(&base), ["res"], "no staging or set-aside folder left");
    let mine = base.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep").unwrap();
    let staging = staged(&base, ".egait-tmp-1-2", "third");
    let err = aside_into_place(&staging, &mine, &mine).unwrap_err().to_string();
    assert!(err.contains("`notes.txt`"), "{err}");
    assert_eq!(names(&mine), ["notes.txt"]);
    std::fs::remove_dir_all(&base).unwrap();
}

/// Empty, marked, and egait-names-only folders may be replaced; a foreign entry, a folder
/// named like an output file, or a marker that is a folder make it foreign.
#[test]
fn replaceable_folders() {
    let base = scratch("rules");
    let d = |n: &str| {
        let p = base.join(n);
        std::fs::create_dir_all(&p).unwrap();
        p
    };
    assert!(replaceable(&d("empty")).is_ok());
    let marked = d("marked");
    std::fs::write(marked.join(MARKER), "").unwrap();
    std::fs::write(marked.join("anything.txt"), "").unwrap();
    assert!(replaceable(&marked).is_ok(), "a marked folder is egait's, whatever it holds");
    let legacy = d("legacy");
    for f in ["trajectory.csv", "summary.json", "torques.svg"] {
        std::fs::write(legacy.join(f), "").unwrap();
    }
    assert!(replaceable(&legacy).is_ok());
    std::fs::create_dir(legacy.join("top_view.svg")).unwrap();
    let err = replaceable(&legacy).unwrap_err().to_string();
    assert!(err.contains("`top_view.svg/`"), "{err}");
    let fake = d("fake");
    std::fs::create_dir(fake.join(MARKER)).unwrap();
    assert!(replaceable(&fake).is_err());
    let many = d("many");
    for f in ["a", "b", "c", "summary.json"] {
        std::fs::write(many.join(f), "").unwrap();
    }
    let err = replaceable(&many).unwrap_err().to_string();
    assert!(err.contains("(`a`, `b` and 1 more)"), "{err}");
    std::fs::remove_dir_all(&base).unwrap();
}

/// Leftover names carry the pid; other names (a user's dotfiles) are never taken for one.
#[test]
fn leftover_names() {
    assert_eq!(leftover_pid(".egait-tmp-1234-0"), Some(1234));
    assert_eq!(leftover_pid(".egait-old-99-12"), Some(99));
    assert_eq!(leftover_pid(".case1.tmp-4321-1765000000000000000-3"), Some(4321));
    assert_eq!(leftover_pid(".case1.old-7-1-0"), Some(7));
    for other in
        [".egait-output", ".egait-tmp-x-0", ".egait-tmp-12", "egait-tmp-1-0", ".notes.tmp-1-2", ".git"]
    {
        assert_eq!(leftover_pid(other), None, "{other}");
    }
}
