//! The pieces of the output-folder swap that the end-to-end tests (`out_dir.rs`) cannot
//! reach on Linux: the portable rename-aside swap (used where `renameat2` is missing), the
//! rules of `replaceable`, the names of leftovers the next run may remove, and the swap's
//! failure paths (a folder filled with the user's files between the check and the swap,
//! a put-back that fails), reached through the test-only faults of `folder.rs`.

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;

use egait_test_support::files::{scratch_dir, sorted_names as names};
use output::folder::{
    MARKER, OutputFolder, aside_into_place, faults, leftover_pid, remove_leftovers, replaceable,
};
use std::path::{Path, PathBuf};

fn scratch(tag: &str) -> PathBuf {
    scratch_dir("egait-out-swap", tag)
}

/// A summary.json as egait writes it (the fields the legacy rule looks for).
const EGAIT_SUMMARY: &str =
    r#"{"spec": "case1", "robot": {"name": "ROMEO", "dof": 31, "mass": 40.5}, "zmp_max_error": 0.0001}"#;

/// The portable swap with the lock held, as `commit` calls it; the previous output it hands
/// back is removed here, as `commit` does.
fn aside(staging: &Path, target: &Path) -> Result<(), output::OutputError> {
    let old = aside_into_place(staging, target, target, &mut output::interrupt::hold())?;
    if let Some(old) = old {
        assert!(output::interrupt::remove_folder(&old));
        output::interrupt::forget(&mut output::interrupt::hold(), &old);
    }
    Ok(())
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
    aside(&staged(&base, ".egait-tmp-1-0", "first"), &target).unwrap();
    assert_eq!(std::fs::read_to_string(target.join("summary.json")).unwrap(), "first");
    aside(&staged(&base, ".egait-tmp-1-1", "second"), &target).unwrap();
    assert_eq!(std::fs::read_to_string(target.join("summary.json")).unwrap(), "second");
    assert_eq!(names(&base), ["res"], "no staging or set-aside folder left");
    let mine = base.join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "keep").unwrap();
    let staging = staged(&base, ".egait-tmp-1-2", "third");
    let err = aside(&staging, &mine).unwrap_err().to_string();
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
    for f in ["trajectory.csv", "torques.svg"] {
        std::fs::write(legacy.join(f), "").unwrap();
    }
    let err = replaceable(&legacy).unwrap_err().to_string();
    assert!(err.contains("no `summary.json` written by egait"), "egait's names alone are not enough: {err}");
    std::fs::write(legacy.join("summary.json"), EGAIT_SUMMARY).unwrap();
    assert!(replaceable(&legacy).is_ok(), "egait's names and egait's summary: an old egait output");
    std::fs::create_dir(legacy.join("top_view.svg")).unwrap();
    let err = replaceable(&legacy).unwrap_err().to_string();
    assert!(err.contains("`top_view.svg/`"), "{err}");
    // A user's results: only a summary.json and a trajectory.csv of their own (generic names).
    for (tag, text) in [
        ("user-other-keys", r#"{"total": 3, "robot": "mine"}"#),
        ("user-not-json", "spec: mine"),
        ("user-no-dof", r#"{"spec": "x", "robot": {"name": "r"}, "zmp_max_error": 1}"#),
        ("user-empty", ""),
    ] {
        let user = d(tag);
        std::fs::write(user.join("summary.json"), text).unwrap();
        std::fs::write(user.join("trajectory.csv"), "t,x\n").unwrap();
        assert!(replaceable(&user).is_err(), "{tag}: a summary.json egait did not write");
    }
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

/// Leftover names carry the pid; the old 0.1.0 pattern is taken only for the run's own
/// target name with a nanosecond time stamp; other names (a user's dotfiles, date-named
/// backups) are never taken for one.
#[test]
fn leftover_names() {
    assert_eq!(leftover_pid(".egait-tmp-1234-0", "case1"), Some(1234));
    assert_eq!(leftover_pid(".egait-old-99-12", "case1"), Some(99));
    assert_eq!(leftover_pid(".case1.tmp-4321-1765000000000000000-3", "case1"), Some(4321));
    assert_eq!(leftover_pid(".case1.old-7-1765000000000000000-0", "case1"), Some(7));
    for other in [
        ".egait-output",
        ".egait-tmp-x-0",
        ".egait-tmp-12",
        "egait-tmp-1-0",
        ".notes.tmp-1-2",
        ".git",
        ".case1.old-7-1-0",
        ".config.old-2024-05-17",
        ".case1.old-2024-05-17",
        ".backup.tmp-2023-12-31",
        ".photos.old-2024-05-17-1",
        ".other.tmp-4321-1765000000000000000-3",
        ".xcase1.tmp-4321-1765000000000000000-3",
    ] {
        assert_eq!(leftover_pid(other, "case1"), None, "{other}");
    }
}

/// A pid that no longer runs.
fn dead_pid() -> u32 {
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let pid = gone.id();
    gone.wait().unwrap();
    pid
}

/// The clean-up removes only leftovers whose content is egait's: a user's folder that
/// happens to have a leftover's name (and a dead pid) stays, and so do date-named dot-folders.
#[test]
fn the_clean_up_removes_only_egaits_leftovers() {
    let base = scratch("clean");
    let dead = dead_pid();
    let stamp = "1765000000000000000";
    let make = |name: &str, files: &[(&str, &str)]| {
        std::fs::create_dir(base.join(name)).unwrap();
        for (f, text) in files {
            std::fs::write(base.join(name).join(f), text).unwrap();
        }
        name.to_owned()
    };
    let removed = [
        make(&format!(".egait-tmp-{dead}-0"), &[(MARKER, "egait"), ("trajectory.csv", "partial")]),
        make(&format!(".egait-old-{dead}-1"), &[]),
        make(&format!(".res.old-{dead}-{stamp}-0"), &[("summary.json", EGAIT_SUMMARY), ("torques.svg", "")]),
    ];
    let kept = [
        make(".config.old-2024-05-17", &[("settings", "mine")]),
        make(".config.old-2024-05-18", &[]),
        make(&format!(".egait-tmp-{dead}-2"), &[("notes.txt", "mine")]),
        make(&format!(".res.tmp-{dead}-{stamp}-1"), &[("summary.json", r#"{"mine": 1}"#)]),
        make(&format!(".other.tmp-{dead}-{stamp}-0"), &[]),
    ];
    remove_leftovers(&base, "res");
    let mut expected = kept.to_vec();
    expected.sort();
    assert_eq!(names(&base), expected, "removed: {removed:?}");
    std::fs::remove_dir_all(&base).unwrap();
}

/// A folder of egait's outputs without the marker, turned into a user's folder (a file
/// added) between the last check and the swap: it is put back untouched at its place, and
/// the run is refused.
#[test]
fn a_folder_filled_during_the_swap_is_put_back() {
    let base = scratch("put-back");
    let res = legacy_output(&base);
    let folder = OutputFolder::prepare(&res, "case1", &[]).unwrap();
    let added = res.join("notes.txt");
    faults::BEFORE_SWAP
        .with(|h| *h.borrow_mut() = Some(Box::new(move || std::fs::write(added, "mine").unwrap())));
    let err = folder.commit().unwrap_err().to_string();
    assert!(err.contains("`notes.txt`"), "{err}");
    assert_eq!(names(&res), ["notes.txt", "summary.json", "trajectory.csv"]);
    assert_eq!(names(&base), ["res"], "no staging left");
    std::fs::remove_dir_all(&base).unwrap();
}

/// The same, with the put-back failing: the user's folder is not removed (before the fix,
/// the failed run's clean-up deleted it as its staging folder); the error says where it is.
#[test]
fn a_folder_that_cannot_be_put_back_is_kept_and_its_place_reported() {
    let base = scratch("not-put-back");
    let res = legacy_output(&base);
    let folder = OutputFolder::prepare(&res, "case1", &[]).unwrap();
    let added = res.join("notes.txt");
    faults::BEFORE_SWAP
        .with(|h| *h.borrow_mut() = Some(Box::new(move || std::fs::write(added, "mine").unwrap())));
    faults::FAIL_PUT_BACK.with(|f| f.set(true));
    let err = folder.commit().unwrap_err();
    faults::FAIL_PUT_BACK.with(|f| f.set(false));
    let output::OutputError::Refused(output::folder::Refusal {
        reason: output::folder::RefusalReason::NotPutBack { kept_at, .. },
        ..
    }) = &err
    else {
        panic!("not a put-back failure: {err}");
    };
    let text = err.to_string();
    assert!(text.contains(&format!("your folder is now at `{}`", kept_at.display())), "{text}");
    assert_eq!(std::fs::read_to_string(kept_at.join("notes.txt")).unwrap(), "mine", "{text}");
    assert_eq!(std::fs::read_to_string(kept_at.join("summary.json")).unwrap(), EGAIT_SUMMARY);
    std::fs::remove_dir_all(&base).unwrap();
}

/// The portable swap whose new output cannot be moved in and whose previous output cannot
/// be put back: the previous output is kept where it was set aside, and the error says where.
#[test]
fn the_portable_swap_keeps_a_previous_output_it_cannot_put_back() {
    let base = scratch("aside-kept");
    let res = legacy_output(&base);
    let staging = staged(&base, ".egait-tmp-1-0", "new");
    let gone = staging.clone();
    // The new output disappears: moving it in fails, and then the put-back fails too.
    faults::BEFORE_SWAP
        .with(|h| *h.borrow_mut() = Some(Box::new(move || std::fs::remove_dir_all(gone).unwrap())));
    faults::FAIL_PUT_BACK.with(|f| f.set(true));
    let err = aside(&staging, &res).unwrap_err();
    faults::FAIL_PUT_BACK.with(|f| f.set(false));
    let output::OutputError::Io { path, .. } = &err else { panic!("{err}") };
    assert!(err.to_string().contains("it stays here"), "{err}");
    assert_eq!(std::fs::read_to_string(path.join("summary.json")).unwrap(), EGAIT_SUMMARY, "{err}");
    std::fs::remove_dir_all(&base).unwrap();
}

/// `base/res`: an output of an egait that wrote no marker (egait's names and summary).
fn legacy_output(base: &Path) -> PathBuf {
    let res = base.join("res");
    std::fs::create_dir(&res).unwrap();
    std::fs::write(res.join("summary.json"), EGAIT_SUMMARY).unwrap();
    std::fs::write(res.join("trajectory.csv"), "t\n0\n").unwrap();
    res
}

/// The portable swap checks the folder it set aside: one filled with the user's files since
/// the last check is put back untouched, and the run refused (before, it was removed).
#[test]
fn the_portable_swap_puts_back_a_folder_filled_since_the_check() {
    let base = scratch("aside-filled");
    let res = legacy_output(&base);
    let staging = staged(&base, ".egait-tmp-1-0", "new");
    let added = res.join("notes.txt");
    faults::BEFORE_SWAP
        .with(|h| *h.borrow_mut() = Some(Box::new(move || std::fs::write(added, "mine").unwrap())));
    let err = aside(&staging, &res).unwrap_err().to_string();
    assert!(err.contains("`notes.txt`"), "{err}");
    assert_eq!(names(&res), ["notes.txt", "summary.json", "trajectory.csv"]);
    assert_eq!(names(&base), [".egait-tmp-1-0", "res"], "nothing set aside; the staging is the caller's");
    std::fs::remove_dir_all(&base).unwrap();
}
