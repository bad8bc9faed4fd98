#![cfg(unix)]
//! `egait run --out DIR` never destroys a user's files (issue 9, section 1), end to end on
//! the built binary: a folder egait did not write is refused with exit 2 before the solve,
//! every unusable path too; egait's own folder is replaced; Ctrl-C and SIGTERM leave the
//! previous output whole and no staging folder; leftovers of killed runs are cleaned; runs
//! racing on one folder end with one complete output and nothing else.
//!
//! The fast spec is the LIP case (`romeo_case1_lip.ron`, no search: well under a second); the
//! slow one, for "before the solve" and for the signals, is the essential-model Case I
//! (`romeo_case1.ron`, seconds of solve).

use egait_test_support::files::{scratch_dir, shipped_spec, sorted_names as names};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

fn spec(name: &str) -> String {
    shipped_spec(name).to_string_lossy().into_owned()
}

fn scratch(name: &str) -> PathBuf {
    scratch_dir("egait-out-dir", name)
}

/// The staging or set-aside folders in `dir` (this version's names and egait 0.1.0's).
fn leftovers(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| n.starts_with(".egait-tmp-") || n.starts_with(".egait-old-") || n.contains(".tmp-"))
        .collect()
}

/// What a complete output folder holds.
const COMPLETE: [&str; 8] = [
    ".egait-output",
    "animation.html",
    "com_velocity.svg",
    "ground_forces.svg",
    "summary.json",
    "top_view.svg",
    "torques.svg",
    "trajectory.csv",
];

/// The output in `dir` is complete: every file, the summary valid JSON, the CSV whole.
fn assert_complete(dir: &Path) {
    assert_eq!(names(dir), COMPLETE, "{}", dir.display());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let samples = summary["samples"].as_u64().unwrap() as usize;
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), samples + 1, "every row of the CSV");
}

/// The modification times of `cwd` and of the folder `out` names its parent, when that is
/// in a scratch folder of these tests (not the shared temporary folder itself, where other
/// tests work): creating (and removing) a staging folder in either changes them.
fn folder_times(cwd: &Path, out: &str) -> Vec<Option<std::time::SystemTime>> {
    let tmp = std::env::temp_dir();
    let parent = cwd.join(out).parent().map(Path::to_owned).filter(|p| p.starts_with(&tmp) && *p != tmp);
    [Some(cwd.to_owned()), parent]
        .into_iter()
        .flatten()
        .map(|d| std::fs::metadata(d).and_then(|m| m.modified()).ok())
        .collect()
}

/// Runs the slow spec into `out` (from `cwd`), expects a refusal before the solve: exit 2,
/// no report, a message with `expected` in it, no staging folder ever made (the folders it
/// would be made in keep their modification time: the checks come before the staging
/// folder, which comes before the solve), and well under the solve's seconds (a generous
/// bound, for a loaded machine).
fn assert_refused(cwd: &Path, out: &str, expected: &str) -> String {
    let times = folder_times(cwd, out);
    let start = Instant::now();
    let o = egait(&["run", &spec("romeo_case1"), "--out", out], cwd);
    let time = start.elapsed();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "--out {out:?}: {err}");
    assert!(o.stdout.is_empty(), "--out {out:?}: no report, the solve did not run");
    assert!(err.contains("cannot be the output folder") && err.contains(expected), "--out {out:?}: {err}");
    assert_eq!(folder_times(cwd, out), times, "--out {out:?}: a staging folder was made and removed");
    assert!(time < Duration::from_secs(20), "--out {out:?}: refused in {time:?}");
    assert!(leftovers(cwd).is_empty(), "{:?}", leftovers(cwd));
    err
}

/// `--out "$PWD"`, `--out specs`: a folder of the user's files is refused, before the
/// solve, naming two of the files and what to do; every file stays as it was.
#[test]
fn a_folder_of_user_files_is_refused_before_the_solve_and_left_intact() {
    let base = scratch("user");
    let dir = base.join("project");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    std::fs::write(dir.join("notes.txt"), "my notes").unwrap();
    std::fs::write(dir.join("summary.json"), "{}").unwrap();
    let err = assert_refused(&base, "project", "`notes.txt`, `src/`");
    assert!(err.contains("choose another --out folder, or empty this one"), "{err}");
    // The same folder given as the absolute current folder.
    let err = assert_refused(&dir, dir.to_str().unwrap(), "did not write");
    assert!(err.contains("notes.txt"), "{err}");
    assert_eq!(names(&dir), ["notes.txt", "src", "summary.json"]);
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).unwrap(), "my notes");
    assert_eq!(std::fs::read_to_string(dir.join("summary.json")).unwrap(), "{}");
    assert!(leftovers(&dir).is_empty());
    std::fs::remove_dir_all(&base).unwrap();
}

/// Every kind of unusable `--out` is refused with exit 2 before the solve, with its reason.
/// (Tests run as root, where permissions do not stop a write: the unwritable parent is
/// one under /proc, and one that is a regular file.)
#[test]
fn every_unusable_out_path_is_refused_before_the_solve() {
    let base = scratch("bad");
    std::fs::write(base.join("file.txt"), "x").unwrap();
    std::os::unix::fs::symlink(base.join("nowhere"), base.join("dangling")).unwrap();
    let long = "n".repeat(256);
    std::fs::create_dir(base.join("real")).unwrap();
    let cases: [(&str, &str); 13] = [
        ("file.txt", "it is a regular file, not a folder"),
        ("/", "no final folder name"),
        (".", "no final folder name"),
        ("..", "no final folder name"),
        ("./", "no final folder name"),
        ("sub/..", "no final folder name"),
        ("real/.", "no final folder name"),
        ("real/./", "no final folder name"),
        ("new/.", "no final folder name"),
        (&long, "its name is 256 bytes long, more than the 255"),
        ("file.txt/out", "`file.txt` is a regular file, not a folder"),
        ("/proc/egait-no-such-folder/out", "cannot create the folder `/proc/egait-no-such-folder`"),
        ("dangling", "symbolic link"),
    ];
    for (out, expected) in cases {
        assert_refused(&base, out, expected);
    }
    assert_eq!(std::fs::read_to_string(base.join("file.txt")).unwrap(), "x");
    assert!(!base.join("sub").exists() && !base.join("new").exists());
    assert!(names(&base.join("real")).is_empty());
    std::fs::remove_dir_all(&base).unwrap();
}

/// A folder that holds the current folder or the spec being run is refused, even when
/// egait wrote it (replacing it would pull the folder from under the shell, or delete the
/// spec).
#[test]
fn a_folder_holding_the_current_folder_or_the_spec_is_refused() {
    let base = scratch("in-use");
    let out = egait(&["run", &spec("romeo_case1_lip"), "--out", "res", "--quiet"], &base);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let res = base.join("res");
    assert_refused(&res, res.to_str().unwrap(), "the current folder is inside it");
    std::fs::copy(spec("romeo_case1"), res.join("mine.ron")).unwrap();
    std::fs::remove_file(res.join("summary.json")).unwrap();
    let o = egait(&["run", "res/mine.ron", "--out", "res"], &base);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("it contains the spec being run"), "{err}");
    assert!(res.join("mine.ron").is_file());
    std::fs::remove_dir_all(&base).unwrap();
}

/// A folder egait wrote (marked) is replaced whole by the next run, files added to it
/// included; one written by an egait without the marker (only egait's file names) is
/// replaced too (egait's file names and egait's summary.json); one of those plus a file of
/// the user's is not, nor a folder holding only a summary.json of the user's.
#[test]
fn egait_replaces_its_own_folders_only() {
    let base = scratch("own");
    let run = |out: &str| egait(&["run", &spec("romeo_case1_lip"), "--out", out, "--quiet"], &base);
    let res = base.join("res");
    assert!(run("res").status.success());
    assert_complete(&res);
    let marker = std::fs::read_to_string(res.join(".egait-output")).unwrap();
    assert!(marker.contains("egait 0.1.0") && marker.contains("`romeo_case1_lip`"), "{marker}");
    std::fs::write(res.join("added.txt"), "x").unwrap();
    std::fs::write(res.join("summary.json"), "old").unwrap();
    assert!(run("res").status.success());
    assert_complete(&res);
    // An output of an egait that wrote no marker.
    std::fs::remove_file(res.join(".egait-output")).unwrap();
    assert!(run("res").status.success(), "a folder of egait's file names only");
    assert_complete(&res);
    std::fs::remove_file(res.join(".egait-output")).unwrap();
    std::fs::write(res.join("mine.txt"), "keep me").unwrap();
    let o = run("res");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`mine.txt`"));
    assert_eq!(std::fs::read_to_string(res.join("mine.txt")).unwrap(), "keep me");
    // A user's results: only a summary.json of their own (a name egait uses too).
    std::fs::create_dir(base.join("results")).unwrap();
    std::fs::write(base.join("results/summary.json"), r#"{"total": 3}"#).unwrap();
    let o = run("results");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("no `summary.json` written by egait"), "{err}");
    assert_eq!(std::fs::read_to_string(base.join("results/summary.json")).unwrap(), r#"{"total": 3}"#);
    // An empty folder and a missing one (with missing parents) are fine.
    std::fs::create_dir(base.join("empty")).unwrap();
    assert!(run("empty").status.success());
    assert_complete(&base.join("empty"));
    assert!(run("a/b/c").status.success());
    assert_complete(&base.join("a/b/c"));
    assert!(leftovers(&base).is_empty() && leftovers(&base.join("a/b")).is_empty());
    std::fs::remove_dir_all(&base).unwrap();
}

/// Starts the slow spec into `base/res` and waits until its staging folder exists (made
/// before the solve).
/// A spec whose run lasts well beyond the half second the signal tests wait (the Case I gait
/// takes 0.15 s): the shipped walk made 40 footsteps long, about 2 s of solving; written
/// into `base`.
fn long_walk_spec(base: &Path) -> PathBuf {
    let walk = std::fs::read_to_string(spec("romeo_walk")).unwrap();
    let long_walk = walk.replace("Straight(distance: 2.7)", "Straight(distance: 11.7)");
    assert_ne!(walk, long_walk, "romeo_walk.ron walks 2.7 m straight");
    let path = base.join("long_walk.ron");
    std::fs::write(&path, long_walk).unwrap();
    path
}

fn start_slow_run(base: &Path) -> std::process::Child {
    let child = Command::new(env!("CARGO_BIN_EXE_egait"))
        .args(["run", long_walk_spec(base).to_str().unwrap(), "--out", "res", "--quiet"])
        .current_dir(base)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !names(base).iter().any(|n| n.starts_with(".egait-tmp-")) {
        assert!(Instant::now() < deadline, "no staging folder appeared");
        std::thread::sleep(Duration::from_millis(5));
    }
    child
}

/// SIGTERM and Ctrl-C (SIGINT) during the solve: the run dies of that signal (a shell sees
/// 143 / 130 and stops a loop), its staging folder is gone, the previous output is whole
/// and unchanged.
#[test]
fn a_signal_during_a_run_leaves_the_previous_output_whole_and_no_staging() {
    use rustix::process::{Pid, Signal, kill_process};
    use std::os::unix::process::ExitStatusExt;
    let base = scratch("signal");
    let out = egait(&["run", &spec("romeo_case1_lip"), "--out", "res", "--quiet"], &base);
    assert!(out.status.success());
    let before = std::fs::read(base.join("res/trajectory.csv")).unwrap();
    for (signal, number) in [(Signal::TERM, 15), (Signal::INT, 2)] {
        let child = start_slow_run(&base);
        kill_process(Pid::from_child(&child), signal).unwrap();
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.signal(), Some(number), "{signal:?}: died of it, {:?}: {err}", o.status);
        assert!(err.contains("its unfinished output was removed"), "{err}");
        assert!(leftovers(&base).is_empty(), "{signal:?}: {:?}", leftovers(&base));
        assert_complete(&base.join("res"));
        assert_eq!(std::fs::read(base.join("res/trajectory.csv")).unwrap(), before);
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// A run started with SIGINT ignored (a shell's background job, `trap '' INT`) keeps
/// ignoring it: Ctrl-C in the terminal does not stop it; SIGTERM still does, cleanly.
#[test]
fn an_inherited_ignored_sigint_stays_ignored() {
    use rustix::process::{Pid, Signal, kill_process};
    use std::os::unix::process::ExitStatusExt;
    let base = scratch("bg");
    let long_spec = long_walk_spec(&base);
    let mut child = Command::new("sh")
        .args(["-c", "trap '' INT; exec \"$0\" run \"$1\" --out res --quiet"])
        .args([env!("CARGO_BIN_EXE_egait"), long_spec.to_str().unwrap()])
        .current_dir(&base)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !names(&base).iter().any(|n| n.starts_with(".egait-tmp-")) {
        assert!(Instant::now() < deadline, "no staging folder appeared");
        std::thread::sleep(Duration::from_millis(5));
    }
    kill_process(Pid::from_child(&child), Signal::INT).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    assert!(child.try_wait().unwrap().is_none(), "SIGINT, inherited as ignored, stopped the run");
    kill_process(Pid::from_child(&child), Signal::TERM).unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.signal(), Some(15), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
    std::fs::remove_dir_all(&base).unwrap();
}

/// The staging and set-aside folders of killed runs (this version's names and egait
/// 0.1.0's) are removed by the next run into the same parent when their process is gone
/// and their content is egait's; one of a live process stays, and so do a user's folders
/// with names like theirs.
#[test]
fn leftovers_of_dead_runs_are_cleaned_by_the_next_run() {
    let base = scratch("stale");
    let mut gone = Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let live = std::process::id();
    let summary = r#"{"spec": "res", "robot": {"name": "ROMEO", "dof": 31}, "zmp_max_error": 0.0}"#;
    let stale = [
        (format!(".egait-tmp-{dead}-0"), ".egait-output"),
        (format!(".egait-old-{dead}-3"), ".egait-output"),
        (format!(".res.tmp-{dead}-1765000000000000000-0"), "summary.json"),
    ];
    for (s, egaits) in &stale {
        std::fs::create_dir(base.join(s)).unwrap();
        std::fs::write(base.join(s).join("trajectory.csv"), "partial").unwrap();
        std::fs::write(base.join(s).join(egaits), summary).unwrap();
    }
    let alive = format!(".egait-tmp-{live}-0");
    std::fs::create_dir(base.join(&alive)).unwrap();
    std::fs::write(base.join("keep.egait-tmp-1-0"), "a user file").unwrap();
    // A user's dated backup (egait 0.1.0's pattern, loosely read, took it for pid 2024) and
    // a user's folder under a leftover's name: their content is not egait's, they stay.
    std::fs::create_dir(base.join(".config.old-2024-05-17")).unwrap();
    let mine = format!(".egait-tmp-{dead}-1");
    std::fs::create_dir(base.join(&mine)).unwrap();
    std::fs::write(base.join(&mine).join("notes.txt"), "mine").unwrap();
    let out = egait(&["run", &spec("romeo_case1_lip"), "--out", "res", "--quiet"], &base);
    assert!(out.status.success());
    let mut expected =
        vec![alive, mine, ".config.old-2024-05-17".to_owned(), "keep.egait-tmp-1-0".to_owned()];
    expected.push("res".to_owned());
    expected.sort();
    assert_eq!(names(&base), expected);
    std::fs::remove_dir_all(&base).unwrap();
}

/// Runs racing on one `--out` (into a missing folder, then over an existing output) all
/// succeed and leave one complete output and no other folder. The spec is the slow one and
/// every run is started before any is waited on; that they overlap is checked: all their
/// staging folders exist at one moment.
#[test]
fn concurrent_runs_on_one_folder_leave_one_complete_output() {
    let base = scratch("race");
    let runs = 3;
    for round in 0..2 {
        let children: Vec<_> = (0..runs)
            .map(|_| {
                Command::new(env!("CARGO_BIN_EXE_egait"))
                    .args(["run", &spec("romeo_case1"), "--out", "res", "--quiet"])
                    .current_dir(&base)
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .unwrap()
            })
            .collect();
        let deadline = Instant::now() + Duration::from_secs(60);
        while names(&base).iter().filter(|n| n.starts_with(".egait-tmp-")).count() < runs {
            assert!(Instant::now() < deadline, "round {round}: the runs did not overlap");
            std::thread::sleep(Duration::from_millis(2));
        }
        for c in children {
            let o = c.wait_with_output().unwrap();
            assert!(o.status.success(), "round {round}: {}", String::from_utf8_lossy(&o.stderr));
        }
        assert_eq!(names(&base), ["res"], "round {round}");
        assert_complete(&base.join("res"));
    }
    std::fs::remove_dir_all(&base).unwrap();
}
