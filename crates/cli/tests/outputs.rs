//! The output writers of `egait run` (`crates/cli/src/output/`), tested against synthetic
//! gait results (`support/synthetic.rs`: ROMEO walking with real kinematics and dynamics):
//! the file contracts of DESIGN.md ("Output files"), exact number round trips, the atomic
//! replacement of the output folder.

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;
#[allow(dead_code)] // each test uses some of the synthetic results
#[path = "support/synthetic.rs"]
mod synthetic;

use egait_gait::GaitResult;
use egait_gait::spec::Draw;
use output::animation::{animation_html, frame_indices, write_animation};
use output::csv::write_trajectory_csv;
use output::plots::torque_panels;
use output::summary::summary_json;
use output::write_outputs;
use std::path::{Path, PathBuf};

mod folder {
    use super::*;

    use egait_test_support::files::{scratch_dir, sorted_names};

    fn scratch(tag: &str) -> PathBuf {
        scratch_dir("egait-output", tag)
    }

    fn leftovers(parent: &Path) -> Vec<String> {
        sorted_names(parent).into_iter().filter(|n| n.starts_with('.')).collect()
    }

    /// A run of the size of the paper's Case III output (12 steps of 0.5 s at 1 ms); with
    /// `EGAIT_KEEP_OUTPUT=DIR` its files are kept in DIR/synthetic_walk to look at.
    #[test]
    fn a_twelve_step_run_at_one_millisecond() {
        let r = synthetic::walk(12, 0.5, 0.001);
        let base = match std::env::var_os("EGAIT_KEEP_OUTPUT") {
            Some(dir) => PathBuf::from(dir),
            None => scratch("full"),
        };
        let dir = base.join("synthetic_walk");
        let files = write_outputs(&r, "synthetic_walk", &Draw::default(), &dir).unwrap();
        assert_eq!(files.len(), 7);
        for f in &files {
            let len = std::fs::metadata(f).unwrap().len();
            eprintln!("{len:>10} bytes  {}", f.display());
            assert!(len < 12_000_000, "{f:?}: {len} bytes");
        }
        let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 6012);
        if std::env::var_os("EGAIT_KEEP_OUTPUT").is_none() {
            std::fs::remove_dir_all(&base).unwrap();
        }
    }

    #[test]
    fn writes_every_enabled_file_and_replaces_an_old_folder() {
        let base = scratch("replace");
        let dir = base.join("out").join("case1");
        let result = synthetic::walk(2, 0.5, 0.01);
        let files = write_outputs(&result, "case1", &Draw::default(), &dir).unwrap();
        let names: Vec<_> =
            files.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(
            names,
            [
                "trajectory.csv",
                "summary.json",
                "top_view.svg",
                "com_velocity.svg",
                "ground_forces.svg",
                "torques.svg",
                "animation.html"
            ]
        );
        for f in &files {
            assert!(std::fs::metadata(f).unwrap().len() > 100, "{f:?}");
        }
        // A stale file in the old folder disappears with it; disabled plots are not written.
        std::fs::write(dir.join("stale.txt"), "old").unwrap();
        let draw = Draw { torques: false, animation: false, ..Draw::default() };
        let files = write_outputs(&result, "case1", &draw, &dir).unwrap();
        assert_eq!(files.len(), 5);
        assert!(!dir.join("stale.txt").exists());
        assert!(!dir.join("torques.svg").exists());
        assert!(leftovers(&base.join("out")).is_empty(), "{:?}", leftovers(&base.join("out")));
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_the_previous_output_untouched() {
        let base = scratch("fail");
        let dir = base.join("case");
        let good = synthetic::walk(1, 0.5, 0.01);
        write_outputs(&good, "case", &Draw::default(), &dir).unwrap();
        let before = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        // A sample with a missing body makes the last writer (the animation) fail, after the
        // CSV, the summary and the plots were written; one with a missing joint, the first.
        for (what, file) in [("body", "animation.html"), ("joint", "trajectory.csv")] {
            let mut bad = good.clone();
            bad.solve_seconds = 99.0;
            match what {
                "body" => drop(bad.samples[3].body_positions.pop()),
                _ => drop(bad.samples[3].q.pop()),
            }
            let err = write_outputs(&bad, "case", &Draw::default(), &dir).unwrap_err();
            // Reported at the file's final place, not in the temporary folder.
            let msg = err.to_string();
            assert!(msg.starts_with(&format!("{}: ", dir.join(file).display())), "{msg}");
            assert!(msg.contains("sample 3"), "{msg}");
            assert_eq!(std::fs::read_to_string(dir.join("summary.json")).unwrap(), before);
            assert!(leftovers(&base).is_empty(), "{:?}", leftovers(&base));
        }
        let mut bad = good.clone();
        bad.samples[3].q.pop();
        // No folder at all before: none after a failure either.
        let fresh = base.join("never");
        assert!(write_outputs(&bad, "case", &Draw::default(), &fresh).is_err());
        assert!(!fresh.exists());
        assert!(leftovers(&base).is_empty());
        std::fs::remove_dir_all(&base).unwrap();
    }

    #[test]
    fn refuses_a_regular_file_as_the_output_folder() {
        let base = scratch("file");
        let file = base.join("taken");
        std::fs::write(&file, "x").unwrap();
        let err = write_outputs(&synthetic::walk(1, 0.5, 0.01), "s", &Draw::default(), &file).unwrap_err();
        assert!(err.to_string().contains("taken") && err.to_string().contains("not a folder"), "{err}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
        std::fs::remove_dir_all(&base).unwrap();
    }
}

mod csv {
    use super::*;

    fn write(result: &GaitResult, tag: &str) -> String {
        let path = std::env::temp_dir().join(format!("egait-csv-{tag}-{}.csv", std::process::id()));
        write_trajectory_csv(result, &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        text
    }

    #[test]
    fn header_follows_the_contract() {
        let r = synthetic::walk(1, 0.5, 0.05);
        let text = write(&r, "header");
        let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
        let fixed = "t,step,stance,sole_x,sole_y,sole_yaw,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,\
                     com_x,com_y,com_z,zmp_x,zmp_y,zmp_des_x,zmp_des_y,fx,fy,fz,mx,my,mz,\
                     left_fx,left_fy,left_fz,left_mx,left_my,left_mz,\
                     right_fx,right_fy,right_fz,right_mx,right_my,right_mz";
        assert_eq!(header[..38].join(","), fixed);
        let n = r.joint_names.len();
        assert_eq!(n, 31);
        assert_eq!(header.len(), 38 + 4 * n);
        for (k, prefix) in ["q_", "dq_", "ddq_", "tau_"].iter().enumerate() {
            for (j, name) in r.joint_names.iter().enumerate() {
                assert_eq!(header[38 + k * n + j], format!("{prefix}{name}"));
            }
        }
        assert_eq!(header[38], "q_NeckYaw");
        assert_eq!(*header.last().unwrap(), "tau_RWristPitch");
    }

    #[test]
    fn every_value_round_trips_exactly() {
        let mut r = synthetic::walk(2, 0.5, 0.05);
        // Awkward values: tiny, huge, negative zero, many digits.
        r.samples[0].wrench = egait_gait::Wrench {
            force: [1e-300, -2.5e-17, 1e300],
            moment: [-0.0, 0.1 + 0.2, std::f64::consts::PI],
        };
        let text = write(&r, "roundtrip");
        let mut lines = text.lines();
        lines.next();
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), r.samples.len());
        for (row, s) in rows.iter().zip(&r.samples) {
            let cells: Vec<&str> = row.split(',').collect();
            assert_eq!(cells.len(), 38 + 4 * 31);
            assert_eq!(cells[0].parse::<f64>().unwrap(), s.t);
            assert_eq!(cells[1].parse::<usize>().unwrap(), s.step);
            assert_eq!(cells[2], s.stance.name());
            let expected: Vec<f64> = [s.sole.x, s.sole.y, s.sole.yaw]
                .into_iter()
                .chain(s.base_position)
                .chain(s.base_quaternion)
                .chain(s.com)
                .chain(s.zmp)
                .chain(s.zmp_desired)
                .chain(s.wrench.to_array())
                .chain(s.foot_wrenches.left.to_array())
                .chain(s.foot_wrenches.right.to_array())
                .chain(s.q.iter().copied())
                .chain(s.dq.iter().copied())
                .chain(s.ddq.iter().copied())
                .chain(s.tau.iter().copied())
                .collect();
            for (c, x) in cells[3..].iter().zip(&expected) {
                let back: f64 = c.parse().unwrap();
                assert_eq!(back.to_bits(), x.to_bits(), "{c} vs {x:e}");
            }
        }
        let cells: Vec<&str> = rows[0].split(',').collect();
        assert_eq!(
            cells[20..26],
            ["1e-300", "-2.5e-17", "1e300", "-0", "0.30000000000000004", "3.141592653589793"]
        );
        assert_eq!(rows[1].split(',').next(), Some("0.05"));
        assert!(rows[0].contains(",0.30000000000000004,"));
    }

    #[test]
    fn both_ends_of_every_step_are_rows_and_stances_alternate() {
        let r = synthetic::walk(3, 0.5, 0.1);
        let text = write(&r, "steps");
        let rows: Vec<Vec<String>> =
            text.lines().skip(1).map(|l| l.split(',').take(3).map(str::to_owned).collect()).collect();
        // 6 samples per step (0, 0.1, ..., 0.5), the boundary time twice.
        assert_eq!(rows.len(), 18);
        assert_eq!(rows[5][0], "0.5");
        assert_eq!(rows[6][0], "0.5");
        assert_eq!((rows[5][1].as_str(), rows[5][2].as_str()), ("0", "right"));
        assert_eq!((rows[6][1].as_str(), rows[6][2].as_str()), ("1", "left"));
    }

    #[test]
    fn a_short_joint_vector_is_an_error_naming_the_file_and_sample() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.samples[2].tau.push(0.0);
        let path = std::env::temp_dir().join("egait-csv-bad.csv");
        let msg = write_trajectory_csv(&r, &path).unwrap_err().to_string();
        assert!(
            msg.contains("egait-csv-bad.csv") && msg.contains("sample 2") && msg.contains("`tau`"),
            "{msg}"
        );
    }
}

mod summary {
    use super::*;
    use serde_json::Value;

    #[test]
    fn has_every_field_of_the_contract_in_order() {
        let mut r = synthetic::walk(2, 0.5, 0.05);
        r.feasibility.torque_over_limit = vec![("LKneePitch".into(), 51.2, 38.17)];
        r.feasibility.joint_limit_excursions = vec![("LAnklePitch".into(), -0.2)];
        let text = summary_json(&r, "romeo_case1").unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut sorted_expected = vec![
            "spec",
            "robot",
            "model",
            "phase",
            "periodic",
            "walk",
            "lip_end_state",
            "zmp_max_error",
            "zmp_min_margin",
            "fz_min",
            "friction_ratio_max",
            "friction",
            "feet",
            "torque_max_abs",
            "swing_min_height",
            "torque_over_limit",
            "joint_limit_excursions",
            "impacts",
            "steps",
            "samples",
            "solve_seconds",
            "optimization",
        ];
        // Order in the text follows DESIGN.md's example.
        let positions: Vec<usize> =
            sorted_expected.iter().map(|k| text.find(&format!("\n  \"{k}\":")).expect(k)).collect();
        assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
        sorted_expected.sort();
        assert_eq!(keys, sorted_expected);
        assert_eq!(v["spec"], "romeo_case1");
        assert_eq!(v["robot"]["name"], "romeo");
        assert_eq!(v["robot"]["dof"], 31);
        assert!((v["robot"]["mass"].as_f64().unwrap() - 40.529).abs() < 1e-3);
        assert_eq!(v["model"], "essential");
        assert_eq!(v["phase"], "time");
        let p = &v["periodic"];
        assert_eq!(p["converged"], true);
        assert_eq!(p["iterations"], 4);
        assert_eq!(p["method"], "mirror");
        assert_eq!(p["residual_history"].as_array().unwrap().len(), 4);
        assert_eq!(p["start_state"].as_array().unwrap().len(), 4);
        assert_eq!(p["end_state"][2].as_f64().unwrap(), r.periodic.as_mut().unwrap().end_state.velocity[0]);
        // A gait that was not optimized has no optimization (as a periodic gait has no walk).
        assert!(v["optimization"].is_null());
        assert_eq!(v["lip_end_state"][0].as_f64().unwrap(), 0.15);
        // A periodic gait has no walk block; both feet's figures are there.
        assert!(v["walk"].is_null());
        assert!(v["feet"]["left"].is_object() && v["feet"]["right"].is_object());
        assert_eq!(v["steps"], 2);
        assert_eq!(v["samples"], r.samples.len());
        assert_eq!(v["impacts"].as_array().unwrap().len(), 1);
        assert!(v["impacts"][0]["normal_impulse"].as_f64().unwrap() > 0.0);
        // Joint-keyed objects in URDF order, with every joint.
        let t = v["torque_max_abs"].as_object().unwrap();
        assert_eq!(t.len(), 31);
        let neck = text.find("\"NeckYaw\"").unwrap();
        let hip = text.find("\"LHipYaw\"").unwrap();
        let wrist = text.find("\"RWristPitch\"").unwrap();
        assert!(neck < hip && hip < wrist);
        assert_eq!(t["LKneePitch"].as_f64().unwrap(), r.feasibility.torque_max_abs[7].1);
        let over = &v["torque_over_limit"]["LKneePitch"];
        assert_eq!(over["limit"].as_f64().unwrap(), 38.17);
        assert!(v["joint_limit_excursions"]["LAnklePitch"].as_f64().unwrap() < 0.0);
    }

    #[test]
    fn arrays_of_numbers_sit_on_one_line_and_strings_are_untouched() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.periodic.as_mut().unwrap().residual_history = vec![0.021, 3.5e-5, f64::NAN];
        let name = "odd [1,\n 2] \"name\" \\ [";
        let text = summary_json(&r, name).unwrap();
        assert!(text.contains("\"lip_end_state\": [0.15, 0.075, 0.777764, 0.218303],\n"), "{text}");
        assert!(text.contains("\"residual_history\": [0.021, 0.000035, null],\n"), "{text}");
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["spec"], name);
        // Arrays of objects stay pretty.
        assert!(text.contains("\"impacts\": []"));
        let r2 = synthetic::walk(3, 0.5, 0.1);
        let text = summary_json(&r2, "x").unwrap();
        assert!(text.contains("\"impacts\": [\n    {\n      \"normal_impulse\""), "{text}");
    }

    #[test]
    fn non_finite_numbers_become_null_and_the_json_stays_valid() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.periodic.as_mut().unwrap().residual = f64::NAN;
        r.periodic.as_mut().unwrap().residual_history = vec![1.0, f64::INFINITY];
        r.feasibility.fz_min = f64::NEG_INFINITY;
        r.feasibility.torque_max_abs[0].1 = f64::NAN;
        r.periodic.as_mut().unwrap().converged = false;
        let text = summary_json(&r, "bad").unwrap();
        assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        let v: Value = serde_json::from_str(&text).unwrap();
        assert!(v["periodic"]["residual"].is_null());
        assert_eq!(v["periodic"]["residual_history"], serde_json::json!([1.0, null]));
        assert!(v["fz_min"].is_null());
        assert!(v["torque_max_abs"]["NeckYaw"].is_null());
        assert_eq!(v["periodic"]["converged"], false);
    }

    #[test]
    fn numbers_round_trip_exactly() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.periodic.as_mut().unwrap().end_state = [0.147532, 0.07544, 0.663698, 0.1 + 0.2].into();
        r.feasibility.zmp_max_error = 1.234567890123e-13;
        let v: Value = serde_json::from_str(&summary_json(&r, "x").unwrap()).unwrap();
        for k in 0..4 {
            assert_eq!(
                v["periodic"]["end_state"][k].as_f64().unwrap().to_bits(),
                r.periodic.as_mut().unwrap().end_state.to_array()[k].to_bits()
            );
        }
        assert_eq!(v["zmp_max_error"].as_f64().unwrap(), 1.234567890123e-13);
    }
}

mod animation {
    use super::*;

    #[test]
    fn frames_are_decimated_keeping_both_ends() {
        assert_eq!(frame_indices(0, 2000), Vec::<usize>::new());
        assert_eq!(frame_indices(5, 2000), [0, 1, 2, 3, 4]);
        let idx = frame_indices(6012, 2000);
        assert!(idx.len() <= 2000 && idx.len() > 1000, "{}", idx.len());
        assert_eq!((idx[0], *idx.last().unwrap()), (0, 6011));
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(frame_indices(2000, 2000).len(), 2000);
        assert!(frame_indices(2001, 2000).len() <= 2000);
    }

    /// The JSON embedded in the page.
    fn embedded(html: &str) -> &str {
        let start = html.find("id=\"gait-data\">").unwrap() + "id=\"gait-data\">".len();
        let end = start + html[start..].find("</script>").unwrap();
        &html[start..end]
    }

    #[test]
    fn numbers_are_rounded_to_four_decimals_and_never_nan() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.samples[0].body_positions[0] = [0.123456, -0.00004, -2.50006];
        r.samples[0].com = [f64::INFINITY, 12345.678912, 1.0];
        let html = animation_html(&r, "x");
        let data = embedded(&html);
        assert!(
            data.contains("\"bodies\":[0.1235,0,-2.5001,"),
            "{}",
            &data[data.find("\"bodies\"").unwrap()..][..60]
        );
        assert!(data.contains("\"com\":[null,12345.6789,1,"));
        assert!(!data.contains("NaN") && !data.contains("inf"));
    }

    #[test]
    fn the_page_is_self_contained_and_its_data_parse() {
        let mut r = synthetic::walk(2, 0.5, 0.01);
        r.samples[5].com[0] = f64::NAN;
        let html = animation_html(&r, "a<b>&\"c\"</script>");
        for banned in ["http://", "https://", "<link", "src=", "@import", "url("] {
            assert!(!html.contains(banned), "{banned}");
        }
        assert!(
            html.contains(
                "<title>a&lt;b&gt;&amp;&quot;c&quot;&lt;/script&gt; — romeo walking (egait)</title>"
            )
        );
        let v: serde_json::Value = serde_json::from_str(embedded(&html)).unwrap();
        assert_eq!(v["spec"], "a<b>&\"c\"</script>");
        let nb = r.body_parents.len();
        assert_eq!(v["parents"].as_array().unwrap().len(), nb);
        assert_eq!(v["parents"][0], -1);
        let nf = v["t"].as_array().unwrap().len();
        assert_eq!(nf, r.samples.len());
        assert_eq!(v["bodies"].as_array().unwrap().len(), nf * nb * 3);
        assert!(v["com"][15].is_null());
        assert_eq!(v["feet"].as_array().unwrap().len(), 2);
        assert_eq!(v["side"].as_str().unwrap().len(), nb);
        assert!(v["side"].as_str().unwrap().contains('L') && v["side"].as_str().unwrap().contains('R'));
    }

    #[test]
    fn twelve_steps_at_one_millisecond_stay_near_a_megabyte() {
        let r = synthetic::walk(12, 0.5, 0.001);
        assert_eq!(r.samples.len(), 6012);
        let html = animation_html(&r, "romeo_case1");
        eprintln!("animation.html for 12 steps of 0.5 s at 1 ms: {} bytes", html.len());
        assert!(html.len() < 1_600_000, "{}", html.len());
    }

    #[test]
    fn body_count_mismatch_is_an_error_naming_the_file() {
        let mut r = synthetic::walk(1, 0.5, 0.1);
        r.samples[1].body_positions.pop();
        let msg = write_animation(&r, "x", Path::new("/tmp/egait-anim-bad.html")).unwrap_err().to_string();
        assert!(msg.contains("egait-anim-bad.html") && msg.contains("sample 1"), "{msg}");
    }
}

mod sides {
    use super::*;
    use egait_gait::Side;

    #[test]
    fn the_stick_figure_takes_its_sides_from_the_result() {
        // The animation colours each body by the side the solver reports (from the task
        // coordinates and the mirror), never by reading names: swap two bodies' sides in
        // the result and the page's side string follows.
        let mut r = synthetic::walk(1, 0.5, 0.1);
        let left = r.body_names.iter().position(|n| n == "LKneePitch_link").unwrap_or(1);
        r.body_sides[left] = Side::Right;
        let html = animation_html(&r, "x");
        let expected: String = r
            .body_sides
            .iter()
            .map(|s| match s {
                Side::Left => 'L',
                Side::Right => 'R',
                Side::Centre => 'C',
            })
            .collect();
        assert!(html.contains(&format!("\"side\":\"{expected}\"")), "side string not {expected}");
        assert!(expected.contains('L') && expected.contains('R') && expected.contains('C'), "{expected}");
    }
}

mod plots {
    use super::*;

    fn write_svg(r: &GaitResult, name: &str, tag: &str) -> String {
        let path = std::env::temp_dir().join(format!("egait-plot-{tag}-{}-{name}", std::process::id()));
        let write = match name {
            "top_view.svg" => output::write_top_view,
            "com_velocity.svg" => output::write_com_velocity,
            "ground_forces.svg" => output::write_ground_forces,
            "torques.svg" => output::write_torques,
            _ => unreachable!(),
        };
        write(r, "case_x", &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        text
    }

    /// The texts of an SVG with their anchor attributes: (x, y, text-anchor, content).
    fn texts(svg: &str) -> Vec<(f64, f64, String, String)> {
        let attr = |tag: &str, name: &str| -> String {
            let key = format!(" {name}=\"");
            tag.find(&key)
                .map(|i| tag[i + key.len()..].split('"').next().unwrap().to_owned())
                .unwrap_or_default()
        };
        svg.split("<text")
            .skip(1)
            .map(|chunk| {
                let (tag, rest) = chunk.split_once('>').unwrap();
                let content = rest.split("</text>").next().unwrap().trim().to_owned();
                (
                    attr(tag, "x").parse().unwrap(),
                    attr(tag, "y").parse().unwrap(),
                    attr(tag, "text-anchor"),
                    content,
                )
            })
            .collect()
    }

    #[test]
    fn every_plot_has_a_title_axis_labels_with_units_and_a_legend() {
        let r = synthetic::walk(3, 0.5, 0.01);
        let cases: [(&str, &[&str]); 4] = [
            (
                "top_view.svg",
                &[
                    "case_x: top view (equal axes)",
                    "x [m] (world)",
                    "y [m]",
                    "left footprint",
                    "CoM",
                    "ZMP desired",
                    "ZMP (complete model)",
                ],
            ),
            (
                "com_velocity.svg",
                &[
                    "CoM velocity in the stance-sole frame Σ0",
                    "t [s]",
                    "ẋ [m/s]",
                    "ẏ [m/s]",
                    "support exchange",
                ],
            ),
            (
                "ground_forces.svg",
                &[
                    "ground reaction force",
                    "t [s]",
                    "F_z [N]",
                    "normal force F_z",
                    "tangential |F_tan|",
                    "friction limit μ F_z (μ = 0.7)",
                ],
            ),
            (
                "torques.svg",
                &[
                    "joint torques",
                    "t [s]",
                    "τ [N m]",
                    "left leg (6 joints)",
                    "right leg (6 joints)",
                    "LKneePitch",
                    "RKneePitch",
                ],
            ),
        ];
        for (name, wanted) in cases {
            let svg = write_svg(&r, name, "labels");
            assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"), "{name}");
            let contents: Vec<String> = texts(&svg).into_iter().map(|t| t.3).collect();
            for w in wanted {
                assert!(contents.iter().any(|c| c.contains(w)), "{name}: no text {w:?} in {contents:?}");
            }
            assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
        }
    }

    #[test]
    fn the_top_view_has_equal_axis_scales() {
        let r = synthetic::walk(6, 0.5, 0.01);
        let svg = write_svg(&r, "top_view.svg", "equal");
        let ticks: Vec<(f64, f64, String, f64)> = texts(&svg)
            .into_iter()
            .filter_map(|(x, y, anchor, c)| c.parse::<f64>().ok().map(|v| (x, y, anchor, v)))
            .collect();
        // The first panel's x ticks share a y, its y ticks (right-aligned) share an x.
        let first_x = ticks.iter().find(|t| t.2 == "middle").unwrap().1;
        let xs: Vec<_> = ticks.iter().filter(|t| t.2 == "middle" && t.1 == first_x).collect();
        let first_y = ticks.iter().find(|t| t.2 == "end").unwrap().0;
        let ys: Vec<_> =
            ticks.iter().filter(|t| t.2 == "end" && t.0 == first_y).take_while(|t| t.1 < first_x).collect();
        assert!(xs.len() >= 4 && ys.len() >= 3, "{xs:?} {ys:?}");
        let (x0, x1) = (xs[0], xs[xs.len() - 1]);
        let (y0, y1) = (ys[0], ys[ys.len() - 1]);
        let px_per_m_x = (x1.0 - x0.0) / (x1.3 - x0.3);
        let px_per_m_y = -(y1.1 - y0.1) / (y1.3 - y0.3);
        assert!(
            ((px_per_m_x - px_per_m_y) / px_per_m_x).abs() < 0.02,
            "x {px_per_m_x} px/m, y {px_per_m_y} px/m"
        );
    }

    #[test]
    fn non_finite_samples_never_reach_the_svg() {
        let mut r = synthetic::walk(2, 0.5, 0.01);
        r.samples[10].com = [f64::NAN; 3];
        r.samples[20].wrench.force[2] = f64::INFINITY;
        r.samples[30].tau[7] = f64::NAN;
        for name in ["top_view.svg", "com_velocity.svg", "ground_forces.svg", "torques.svg"] {
            let svg = write_svg(&r, name, "nan");
            assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
        }
    }

    #[test]
    fn torque_panels_are_the_two_legs_and_the_busiest_upper_body_joints() {
        let r = synthetic::walk(1, 0.5, 0.05);
        let panels = torque_panels(&r);
        let names = |j: &[usize]| j.iter().map(|&j| r.joint_names[j].as_str()).collect::<Vec<_>>();
        assert_eq!(panels.len(), 3);
        assert_eq!(panels[0].0, "left leg (6 joints)");
        assert_eq!(
            names(&panels[0].1),
            ["LHipYaw", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"]
        );
        assert_eq!(panels[1].0, "right leg (6 joints)");
        assert_eq!(names(&panels[1].1)[3], "RKneePitch");
        assert_eq!(panels[2].1.len(), 8);
        assert!(panels[2].0.contains("8 largest of 19"), "{}", panels[2].0);
        // Names play no part: the legs and their sides are the result's (the task chain and
        // the mirror), so joints named `joint0`, `joint1`, ... give the same panels.
        let mut anonymous = r.clone();
        for (j, n) in anonymous.joint_names.iter_mut().enumerate() {
            *n = format!("joint{j}");
        }
        let same: Vec<Vec<usize>> = torque_panels(&anonymous).into_iter().map(|p| p.1).collect();
        assert_eq!(same, panels.iter().map(|p| p.1.clone()).collect::<Vec<_>>());
    }
}
