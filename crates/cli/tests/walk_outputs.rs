//! The output writers on a walk from standing to standing (`support/synthetic.rs`,
//! `standing_walk`: ROMEO standing, three steps with double supports between them, standing):
//! the `double` rows and per-foot wrench columns of `trajectory.csv`, the `walk` block and
//! the per-foot figures of `summary.json` (DESIGN.md, "Output files"), each foot's CoP, and
//! the plots and the animation of the phases.

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;
#[allow(dead_code)]
#[path = "support/synthetic.rs"]
mod synthetic;

use egait_gait::spec::Draw;
use egait_gait::{GaitResult, PhaseSupport, Sample, Stance, Support, Wrench};
use output::animation::animation_html;
use output::feet::{cop_world, sole_of, walk_footprints};
use output::summary::summary_json;
use output::write_outputs;
use serde_json::Value;
use std::sync::OnceLock;

/// The walk of every test: 3 steps, sampled every 10 ms.
fn walk() -> &'static GaitResult {
    static WALK: OnceLock<GaitResult> = OnceLock::new();
    WALK.get_or_init(|| synthetic::standing_walk(3, 0.01))
}

fn foot_wrench(s: &Sample, foot: Stance) -> &Wrench {
    match foot {
        Stance::Left => &s.foot_wrenches.left,
        Stance::Right => &s.foot_wrenches.right,
    }
}

/// Each foot's wrench brought to Sigma0 (the stance sole: its origin, its axes), summed.
fn sum_in_sigma0(s: &Sample) -> [f64; 6] {
    let mut total = [0.0; 6];
    for foot in [Stance::Left, Stance::Right] {
        let w = foot_wrench(s, foot);
        let (pose, stance) = (sole_of(s, foot), s.sole);
        let dyaw = pose.yaw - stance.yaw;
        let (sy, cy) = dyaw.sin_cos();
        let rot = |v: [f64; 3]| [cy * v[0] - sy * v[1], sy * v[0] + cy * v[1], v[2]];
        let (f, m) = (rot(w.force), rot(w.moment));
        // The foot's origin in Sigma0.
        let (ss, cs) = stance.yaw.sin_cos();
        let (dx, dy) = (pose.x - stance.x, pose.y - stance.y);
        let r = [cs * dx + ss * dy, -ss * dx + cs * dy, 0.0];
        let rxf = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
        for i in 0..3 {
            total[i] += f[i];
            total[3 + i] += m[i] + rxf[i];
        }
    }
    total
}

mod synthetic_walk {
    use super::*;

    #[test]
    fn has_standing_steps_and_double_supports_whose_foot_wrenches_sum_to_the_total() {
        let r = walk();
        let w = r.walk.as_ref().unwrap();
        let kinds: Vec<PhaseSupport> = w.phases.iter().map(|p| p.support).collect();
        use PhaseSupport::{Double, Single};
        assert_eq!(
            kinds,
            [
                Double,
                Single(Stance::Right),
                Double,
                Single(Stance::Left),
                Double,
                Single(Stance::Right),
                Double
            ]
        );
        assert!(w.phases.windows(2).all(|p| p[0].t1 == p[1].t0));
        assert!(r.periodic.is_none() && r.lip_end_state.is_none());
        let doubles = r.samples.iter().filter(|s| s.support == Support::Double).count();
        assert_eq!(doubles, 31 + 21 + 21 + 31);
        for s in &r.samples {
            let sum = sum_in_sigma0(s);
            let total = s.wrench.to_array();
            for i in 0..6 {
                assert!(
                    (sum[i] - total[i]).abs() < 1e-9 * total[2].abs(),
                    "t = {}: {sum:?} vs {total:?}",
                    s.t
                );
            }
            if s.support == Support::Single {
                assert_eq!(foot_wrench(s, s.stance.other()).to_array(), [0.0; 6]);
            }
        }
        // Standing still at both ends, half the weight on each foot.
        let (first, last) = (&r.samples[0], r.samples.last().unwrap());
        for s in [first, last] {
            assert!(s.dq.iter().all(|&v| v == 0.0));
            let (l, rr) = (s.foot_wrenches.left.normal(), s.foot_wrenches.right.normal());
            assert!((l - rr).abs() < 1e-9 * l, "{l} {rr}");
        }
    }
}

mod feet {
    use super::*;

    #[test]
    fn each_foot_cop_is_where_its_wrench_puts_it_in_the_world() {
        let r = walk();
        let mut both = 0;
        for s in &r.samples {
            match s.support {
                // One foot: its CoP is the ZMP of the total wrench (the same wrench).
                Support::Single => {
                    let c = cop_world(s, s.stance).unwrap();
                    assert!(
                        (c[0] - s.zmp[0]).abs() < 1e-12 && (c[1] - s.zmp[1]).abs() < 1e-12,
                        "t = {}",
                        s.t
                    );
                    assert_eq!(cop_world(s, s.stance.other()), None);
                }
                // Two feet: the synthetic walk puts each foot's CoP at its sole origin; a
                // foot without load has none.
                Support::Double => {
                    for foot in [Stance::Left, Stance::Right] {
                        let fz = foot_wrench(s, foot).normal();
                        match cop_world(s, foot) {
                            Some(c) => {
                                let sole = sole_of(s, foot);
                                assert!((c[0] - sole.x).abs() < 1e-9 && (c[1] - sole.y).abs() < 1e-9);
                                both += 1;
                            }
                            None => assert!(fz < 1e-3 * s.wrench.normal(), "t = {}: fz {fz}", s.t),
                        }
                    }
                }
            }
        }
        assert!(both > 150, "{both}");
    }

    #[test]
    fn the_footprints_are_both_feet_of_every_phase_each_once() {
        let r = walk();
        let w = r.walk.as_ref().unwrap();
        let prints = walk_footprints(r, w);
        // The two standing feet, then one landing per step.
        let places: Vec<(Stance, f64, f64)> = prints.iter().map(|f| (f.foot, f.sole.x, f.sole.y)).collect();
        let wd = 0.192;
        assert_eq!(
            places,
            [
                (Stance::Left, -0.2, wd),
                (Stance::Right, 0.0, 0.0),
                (Stance::Left, 0.2, wd),
                (Stance::Right, 0.4, 0.0),
                (Stance::Left, 3.0 * 0.2, wd),
            ]
        );
        // The result's footprints are the three stance soles only: the polygons of the
        // others are the same foot's, moved.
        assert_eq!(r.footprints.len(), 3);
        for f in &prints {
            assert_eq!(f.polygon.len(), 4);
            let same = r.footprints.iter().find(|g| g.stance == f.foot).unwrap();
            for (p, q) in f.polygon.iter().zip(&same.polygon) {
                assert!((p[0] - f.sole.x - (q[0] - same.sole.x)).abs() < 1e-12);
                assert!((p[1] - f.sole.y - (q[1] - same.sole.y)).abs() < 1e-12);
            }
        }
        // On the ground from the phase it is first stood in until it lifts.
        let t = |i: usize| w.phases[i].t0;
        let end = w.phases.last().unwrap().t1;
        let times: Vec<(f64, f64)> = prints.iter().map(|f| (f.t_on, f.t_off)).collect();
        assert_eq!(times, [(0.0, t(1)), (0.0, t(3)), (t(2), t(5)), (t(4), end), (t(6), end)]);
    }
}

mod csv {
    use super::*;

    #[test]
    fn double_support_rows_say_double_and_carry_both_feet_wrenches() {
        let r = walk();
        let path = std::env::temp_dir().join(format!("egait-walk-csv-{}.csv", std::process::id()));
        output::write_trajectory_csv(r, &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header[..3], ["t", "step", "stance"]);
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), r.samples.len());
        let (fz, lfz, rfz) = (col("fz"), col("left_fz"), col("right_fz"));
        assert_eq!((fz, lfz, rfz), (22, 28, 34));
        let mut doubles = 0;
        for (row, s) in rows.iter().zip(&r.samples) {
            let expected = match s.support {
                Support::Double => "double",
                Support::Single => s.stance.name(),
            };
            assert_eq!(row[2], expected, "t = {}", s.t);
            assert_eq!(row[1].parse::<usize>().unwrap(), s.step);
            let v = |c: usize| row[c].parse::<f64>().unwrap();
            // The sole columns: Sigma0's sole (the next stance's, or the last one's).
            assert_eq!([v(3), v(4), v(5)], [s.sole.x, s.sole.y, s.sole.yaw]);
            // Vertical forces add whatever the soles' headings.
            assert!((v(lfz) + v(rfz) - v(fz)).abs() < 1e-9 * v(fz));
            if row[2] == "double" {
                doubles += 1;
            } else {
                let air = if row[2] == "left" { col("right_fx") } else { col("left_fx") };
                assert!((air..air + 6).all(|c| v(c) == 0.0));
            }
        }
        assert_eq!(doubles, 104);
        // The first row stands on both feet, Sigma0 on the first stance (right); a double
        // support between steps belongs to the step after it.
        assert_eq!(rows[0][..3], ["0", "0", "double"]);
        let after_first = r.walk.as_ref().unwrap().phases[2].t0;
        let k = r.samples.iter().position(|s| s.t == after_first && s.support == Support::Double).unwrap();
        assert_eq!((rows[k][1], rows[k][2], rows[k - 1][2]), ("1", "double", "right"));
        assert_eq!(rows.last().unwrap()[..3][1..], ["2", "double"]);
    }
}

mod summary {
    use super::*;

    /// The keys of a JSON object in the text's order (serde_json's map is sorted).
    fn keys_in_order(text: &str, indent: usize, keys: &[&str]) -> Vec<usize> {
        let pad = " ".repeat(indent);
        keys.iter().map(|k| text.find(&format!("\n{pad}\"{k}\":")).unwrap_or_else(|| panic!("{k}"))).collect()
    }

    #[test]
    fn the_walk_block_has_the_contract_fields_in_order() {
        let r = walk();
        let w = r.walk.as_ref().unwrap();
        let text = summary_json(r, "romeo_walk").unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert!(v["periodic"].is_null() && v["lip_end_state"].is_null());
        let top =
            ["periodic", "walk", "lip_end_state", "zmp_max_error", "friction", "feet", "torque_max_abs"];
        assert!(keys_in_order(&text, 2, &top).windows(2).all(|p| p[0] < p[1]));
        let block = v["walk"].as_object().unwrap();
        let mut keys: Vec<&str> = block.keys().map(String::as_str).collect();
        let contract = [
            "phases",
            "start_state",
            "end_state",
            "rest_residual",
            "iterations",
            "converged",
            "residual",
            "residual_history",
            "continuation",
            "zmp_max_shift",
        ];
        let walk_text =
            &text[text.find("\n  \"walk\":").unwrap()..text.find("\n  \"lip_end_state\":").unwrap()];
        assert!(keys_in_order(walk_text, 4, &contract).windows(2).all(|p| p[0] < p[1]));
        keys.sort_unstable();
        let mut sorted = contract.to_vec();
        sorted.sort_unstable();
        assert_eq!(keys, sorted);
        assert_eq!(v["walk"]["iterations"], 5);
        assert_eq!(v["walk"]["converged"], true);
        assert_eq!(v["walk"]["rest_residual"].as_f64().unwrap(), 2.5e-13);
        assert_eq!(v["walk"]["residual_history"].as_array().unwrap().len(), 5);
        assert_eq!(v["walk"]["zmp_max_shift"].as_f64().unwrap(), 0.0042);
        let state = |key: &str| -> Vec<f64> {
            v["walk"][key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
        };
        assert_eq!(state("start_state"), w.start_state.to_array());
        assert_eq!(state("end_state"), w.end_state.to_array());
        assert_eq!(state("end_state")[2..], [0.0, 0.0]);
        // The phases: kind, stance, times and both soles, [x, y, yaw] on one line.
        let phases = v["walk"]["phases"].as_array().unwrap();
        assert_eq!(phases.len(), 7);
        let expected = [
            ("double", "both"),
            ("single", "right"),
            ("double", "both"),
            ("single", "left"),
            ("double", "both"),
            ("single", "right"),
            ("double", "both"),
        ];
        for ((p, (kind, stance)), phase) in phases.iter().zip(expected).zip(&w.phases) {
            let mut keys: Vec<&str> = p.as_object().unwrap().keys().map(String::as_str).collect();
            keys.sort_unstable();
            assert_eq!(keys, ["kind", "left_sole", "right_sole", "stance", "t0", "t1"]);
            assert_eq!((p["kind"].as_str().unwrap(), p["stance"].as_str().unwrap()), (kind, stance));
            assert_eq!(p["t0"].as_f64().unwrap(), phase.t0);
            assert_eq!(p["t1"].as_f64().unwrap(), phase.t1);
            let sole = |k: &str| -> Vec<f64> {
                p[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
            };
            assert_eq!(sole("left_sole"), [phase.left_sole.x, phase.left_sole.y, phase.left_sole.yaw]);
            assert_eq!(sole("right_sole"), [phase.right_sole.x, phase.right_sole.y, phase.right_sole.yaw]);
        }
        assert!(
            text.contains("\"kind\": \"double\",\n        \"stance\": \"both\",\n        \"t0\": 0.0,"),
            "{text}"
        );
        assert!(text.contains("\"left_sole\": [-0.2, 0.192, 0.0],"), "{text}");
        assert_eq!(v["steps"], 3);
        assert_eq!(v["samples"], r.samples.len());
        assert_eq!(v["impacts"], serde_json::json!([]));
    }

    #[test]
    fn each_foot_has_its_contact_figures() {
        let r = walk();
        let v: Value = serde_json::from_str(&summary_json(r, "romeo_walk").unwrap()).unwrap();
        for (name, foot) in [("left", &r.feasibility.feet.left), ("right", &r.feasibility.feet.right)] {
            let f = &v["feet"][name];
            let mut keys: Vec<&str> = f.as_object().unwrap().keys().map(String::as_str).collect();
            keys.sort_unstable();
            assert_eq!(keys, ["cop_min_margin", "friction_ratio_max", "fz_min", "samples"]);
            assert_eq!(f["samples"], foot.samples);
            assert_eq!(f["cop_min_margin"].as_f64().unwrap(), foot.cop_min_margin);
            assert_eq!(f["fz_min"].as_f64().unwrap(), foot.fz_min);
            assert_eq!(f["friction_ratio_max"].as_f64().unwrap(), foot.friction_ratio_max);
            assert!(foot.samples > 100 && foot.cop_min_margin > 0.0, "{name}: {foot:?}");
        }
        // The left foot stands through both standings, two double supports and one step.
        let left =
            r.samples.iter().filter(|s| s.support == Support::Double || s.stance == Stance::Left).count();
        assert_eq!(v["feet"]["left"]["samples"], left);
        // A foot that lifts with no load: its least normal force is zero.
        assert_eq!(v["feet"]["right"]["fz_min"].as_f64().unwrap(), 0.0);
    }

    #[test]
    fn a_periodic_gait_has_no_walk_and_a_foot_that_never_stands_is_null() {
        let r = synthetic::walk(2, 0.5, 0.05);
        let text = summary_json(&r, "x").unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert!(v["walk"].is_null());
        assert!(v["periodic"].is_object());
        // The synthetic gait reports no per-foot figures: never on the ground, infinite.
        assert_eq!(v["feet"]["left"]["samples"], 0);
        assert!(v["feet"]["left"]["cop_min_margin"].is_null() && v["feet"]["right"]["fz_min"].is_null());
        assert_eq!(v["feet"]["right"]["friction_ratio_max"].as_f64().unwrap(), 0.0);
    }
}

mod plots_and_animation {
    use super::*;
    use egait_test_support::files::scratch_dir;

    /// With `EGAIT_KEEP_OUTPUT=DIR` the files are kept in DIR/romeo_walk to look at.
    #[test]
    fn every_file_is_written_for_a_walk() {
        let keep = std::env::var_os("EGAIT_KEEP_OUTPUT").map(std::path::PathBuf::from);
        let base = keep.clone().unwrap_or_else(|| scratch_dir("egait-walk-output", "all"));
        let dir = base.join("romeo_walk");
        let files = write_outputs(walk(), "romeo_walk", &Draw::default(), &dir).unwrap();
        assert_eq!(files.len(), 7);
        let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
        let texts = |svg: &str| -> Vec<String> {
            svg.split("<text")
                .skip(1)
                .map(|c| c.split_once('>').unwrap().1.split("</text>").next().unwrap().trim().to_owned())
                .collect()
        };
        let top = read("top_view.svg");
        let labels = texts(&top);
        for wanted in [
            "left foot CoP",
            "right foot CoP",
            "the whole walk, standing to standing: 3 steps, 7 phases",
            "the start: standing, the first two steps",
        ] {
            assert!(labels.iter().any(|l| l == wanted), "top view: no {wanted:?} in {labels:?}");
        }
        // Every footprint is numbered, beside its sole, in the whole walk's panel.
        for n in 0..5 {
            assert!(labels.iter().filter(|l| **l == n.to_string()).count() >= 1, "footprint {n}");
        }
        // The foot CoPs are dashed polylines (one per foot and loaded run).
        assert!(top.matches("stroke-dasharray").count() >= 4, "{}", top.matches("stroke-dasharray").count());
        for (name, extra) in
            [("com_velocity.svg", "lift-off / touchdown"), ("ground_forces.svg", "right foot F_z")]
        {
            let svg = read(name);
            let labels = texts(&svg);
            assert!(labels.iter().any(|l| l == "double support"), "{name}: {labels:?}");
            assert!(labels.iter().any(|l| l == extra), "{name}: {labels:?}");
            // The four double supports shaded in each of the two panels.
            assert_eq!(svg.matches("opacity=\"0.14\"").count(), 8, "{name}");
            assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
        }
        assert!(texts(&read("ground_forces.svg")).iter().any(|l| l == "normal force F_z (both feet)"));
        if keep.is_none() {
            std::fs::remove_dir_all(&base).unwrap();
        }
    }

    #[test]
    fn non_finite_phases_and_wrenches_never_reach_the_svg_or_the_json() {
        let mut r = walk().clone();
        let w = r.walk.as_mut().unwrap();
        w.phases[2].t0 = f64::NAN;
        w.phases[3].left_sole.x = f64::INFINITY;
        w.rest_residual = f64::NAN;
        r.samples[40].foot_wrenches.left.moment[0] = f64::NAN;
        r.samples[100].foot_wrenches.right.force[2] = f64::INFINITY;
        let base = scratch_dir("egait-walk-output", "nan");
        let dir = base.join("w");
        write_outputs(&r, "w", &Draw::default(), &dir).unwrap();
        for name in ["top_view.svg", "com_velocity.svg", "ground_forces.svg", "torques.svg"] {
            let svg = std::fs::read_to_string(dir.join(name)).unwrap();
            assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}");
        }
        let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert!(v["walk"]["rest_residual"].is_null() && v["walk"]["phases"][2]["t0"].is_null());
        let html = std::fs::read_to_string(dir.join("animation.html")).unwrap();
        let data = embedded(&html);
        assert!(data["walk"]["phases"][2]["t0"].is_null());
        std::fs::remove_dir_all(&base).unwrap();
    }

    /// The JSON embedded in the page.
    fn embedded(html: &str) -> Value {
        let start = html.find("id=\"gait-data\">").unwrap() + "id=\"gait-data\">".len();
        let end = start + html[start..].find("</script>").unwrap();
        serde_json::from_str(&html[start..end]).unwrap()
    }

    #[test]
    fn the_page_has_the_phases_both_footprints_and_each_foot_cop() {
        let r = walk();
        let html = animation_html(r, "romeo_walk");
        let v = embedded(&html);
        let nf = v["t"].as_array().unwrap().len();
        assert_eq!(nf, r.samples.len());
        let phases = v["walk"]["phases"].as_array().unwrap();
        assert_eq!(phases.len(), 7);
        assert_eq!(
            (phases[0]["kind"].as_str(), phases[0]["stance"].as_str()),
            (Some("double"), Some("both"))
        );
        assert_eq!(phases[3]["stance"], "left");
        let support = v["support"].as_str().unwrap();
        assert_eq!(support.len(), nf);
        assert_eq!(support.matches('D').count(), 104);
        let feet = v["feet"].as_array().unwrap();
        assert_eq!(feet.len(), 5);
        assert_eq!((feet[0]["stance"].as_str(), feet[0]["on"].as_f64()), (Some("left"), Some(0.0)));
        assert_eq!(feet[4]["n"], 4);
        for key in ["cop_left", "cop_right"] {
            let cop = v[key].as_array().unwrap();
            assert_eq!(cop.len(), 2 * nf);
            // Loaded in some frames, unloaded (in the air) in others.
            assert!(cop.iter().any(Value::is_null) && cop.iter().any(Value::is_f64), "{key}");
        }
        assert!(html.contains("double support"));
        // A periodic gait's page has no walk.
        let periodic = embedded(&animation_html(&synthetic::walk(2, 0.5, 0.05), "x"));
        assert!(periodic["walk"].is_null() && periodic["cop_left"].is_null());
        assert_eq!(periodic["support"].as_str().unwrap().matches('S').count(), 22);
    }
}
