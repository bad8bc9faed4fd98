//! `egait check` builds the robot and states what the run will cost; `egait run` refuses the
//! same specs through the same checks, before any solve, with exit code 2 and the position.

use egait_test_support::files::{scratch_dir, specs_dir as specs};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn egait(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_egait")).args(args).current_dir(cwd).output().expect("egait runs")
}

fn scratch(name: &str) -> PathBuf {
    scratch_dir("egait-check", name)
}

/// The check of Case I states the straight-leg CoM height, the legs, the sample count, the
/// memory and the CSV size.
#[test]
fn check_states_the_robot_and_the_cost_of_the_run() {
    let dir = scratch("case1");
    let out = egait(&["check", specs().join("romeo_case1.ron").to_str().unwrap()], &dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    for part in [
        "robot: CoM 0.704 m above the stance sole with straight legs (zero pose)",
        "legs from the pelvis: left LHipYaw LHipRoll LHipPitch LKneePitch LAnklePitch LAnkleRoll",
        "output: 4 steps, 2004 samples at 0.001 s (at most 200000 on this robot): about 4.7 MB of memory",
        "trajectory.csv up to about 6.5 MB (162 columns)",
    ] {
        assert!(text.contains(part), "{part:?} missing from:\n{text}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A device given as the spec is refused at once (a read would never end).
#[cfg(unix)]
#[test]
fn a_device_is_refused_at_once() {
    let dir = scratch("device");
    let started = Instant::now();
    let out = egait(&["check", "/dev/urandom"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/dev/urandom: is a device, not a regular file"));
    assert!(started.elapsed() < Duration::from_secs(20), "took {:?}", started.elapsed());
    std::fs::remove_dir_all(&dir).ok();
}

/// `run` refuses what `check` refuses, with the same message, before solving and without
/// writing anything: a structural error (soles swapped) and a spec that cannot succeed (the
/// printed Case III, whose ZMP path leaves the sole).
#[test]
fn run_refuses_what_check_refuses_before_solving() {
    let dir = scratch("same");
    let case1 = std::fs::read_to_string(specs().join("romeo_case1.ron")).unwrap();
    let swapped = case1.replacen(
        "(left: Frame(\"l_sole\"), right: Frame(\"r_sole\"))",
        "(left: Frame(\"r_sole\"), right: Frame(\"l_sole\"))",
        1,
    );
    std::fs::write(dir.join("swapped.ron"), swapped).unwrap();
    let printed = specs().join("romeo_case3_printed.ron");
    let printed_text = std::fs::read_to_string(&printed).unwrap();
    let before = &printed_text[..printed_text.find("zmp: Path(x: (-0.02").unwrap()];
    let zmp_at = format!(
        "romeo_case3_printed.ron:{}:{}: `steps[0].zmp`",
        before.matches('\n').count() + 1,
        before.rsplit('\n').next().unwrap().len() + 1
    );
    for (spec, parts) in [
        ("swapped.ron".to_owned(), vec!["swapped.ron:16:5: `soles`", "the soles are swapped"]),
        (printed.to_str().unwrap().to_owned(), vec![zmp_at.as_str(), "outside the stance sole's polygon"]),
    ] {
        let check = egait(&["check", &spec], &dir);
        let started = Instant::now();
        let run = egait(&["run", &spec, "--out", "result", "--quiet"], &dir);
        assert!(started.elapsed() < Duration::from_secs(20), "{spec}: took {:?}", started.elapsed());
        assert_eq!((check.status.code(), run.status.code()), (Some(2), Some(2)), "{spec}");
        let (check_err, run_err) =
            (String::from_utf8_lossy(&check.stderr), String::from_utf8_lossy(&run.stderr));
        assert_eq!(check_err, run_err);
        for p in parts {
            assert!(run_err.contains(p), "{p:?} missing from:\n{run_err}");
        }
        assert!(!dir.join("result").exists(), "a refused run writes nothing");
    }
    std::fs::remove_dir_all(&dir).ok();
}
