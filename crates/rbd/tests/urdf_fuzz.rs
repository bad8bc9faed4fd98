//! A mutation campaign on URDF text: truncations, attribute values replaced by NaN, huge,
//! negative or garbage values, deleted, duplicated or swapped lines, deep nesting. Whatever
//! the input, reading never panics: it gives an error or a robot, and a robot roots into a
//! model whose algorithms run (no panic; a finite CoM unless the text holds huge numbers).
//! The case count is modest for CI; the large inputs are ordinary tests (big_inputs.rs).

use egait_rbd::{Data, Model, Rooting, UrdfRobot, center_of_mass, rnea, robots::ROMEO_URDF};
use proptest::prelude::*;
use std::cell::Cell;

const ARM: &str = r#"<?xml version="1.0"?>
<robot name="t">
<link name="base">
  <inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  <collision><origin xyz="0 0 -0.05"/><geometry><box size="0.2 0.1 0.02"/></geometry></collision>
</link>
<link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<link name="tool"/>
<joint name="shoulder" type="revolute">
  <origin xyz="0 0 0.2" rpy="0 0.1 0"/>
  <parent link="base"/><child link="arm"/>
  <axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="10" velocity="1"/>
</joint>
<joint name="flange" type="fixed"><parent link="arm"/><child link="tool"/></joint>
</robot>
"#;

/// Values that have broken readers: non-numbers, non-finite, huge, negative, empty, xacro,
/// entities, several numbers where one is expected.
const NASTY: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "-1",
    "0",
    "-0",
    "garbage",
    "",
    " ",
    "1 2",
    "1 2 3 4",
    "${x}",
    "$(find p)",
    "&amp;",
    "&bogus;",
    "0x10",
    "1,5",
    "\u{e9}\u{0301}",
    "1e999",
];

/// Byte offsets of every attribute value (between the quotes) in `text`.
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(p) = text[from..].find("=\"") {
        let start = from + p + 2;
        let Some(len) = text[start..].find('"') else { break };
        out.push((start, start + len));
        from = start + len + 1;
    }
    out
}

/// Applies mutation `op` to `text`, `a` and `b` choosing where and what.
fn mutate(text: &str, op: u8, a: usize, b: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let line = |i: usize| i % lines.len();
    match op % 6 {
        0 => {
            // Truncation at a character boundary.
            let mut cut = a % (text.len() + 1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_owned()
        }
        1 => {
            let values = attribute_values(text);
            let (s, e) = values[a % values.len()];
            format!("{}{}{}", &text[..s], NASTY[b % NASTY.len()], &text[e..])
        }
        2 => {
            let mut l = lines.clone();
            l.remove(line(a));
            l.join("\n")
        }
        3 => {
            let mut l = lines.clone();
            l.insert(line(a), lines[line(b)]);
            l.join("\n")
        }
        4 => {
            let mut l = lines.clone();
            l.swap(line(a), line(b));
            l.join("\n")
        }
        _ => {
            // Nesting of up to 200 levels inserted before a line.
            let depth = b % 200;
            let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
            l.insert(line(a), format!("{}{}", "<n>".repeat(depth), "</n>".repeat(depth)));
            l.join("\n")
        }
    }
}

/// Reading, rooting and running the algorithms on `text` must not panic. Returns whether
/// the text was read as a robot.
fn exercise(text: &str) -> bool {
    let Ok(robot) = UrdfRobot::from_str(text) else { return false };
    for root in [robot.root_link, robot.links.len() - 1] {
        let Ok(model) = Model::new(&robot, &Rooting::fixed(&robot.links[root].name)) else { continue };
        let mut data = Data::new(&model);
        let zeros = vec![0.0; model.nq()];
        rnea(&model, &mut data, &zeros, &zeros, &zeros);
        let com = center_of_mass(&model, &mut data, &zeros);
        // Finite numbers of moderate size give a finite CoM (1e308 may overflow in sums).
        if !text.contains("e308") {
            assert!(com.0.iter().all(|c| c.is_finite()), "CoM {com:?} of\n{text}");
        }
    }
    true
}

fn campaign(base: &str, cases: u32, rounds: usize) {
    // A fixed seed: CI runs the same cases every time, and a failure is reproducible.
    let mut runner = egait_test_support::deterministic_runner(cases);
    let ops = proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>()), 1..=rounds);
    let (robots, errors) = (Cell::new(0), Cell::new(0));
    runner
        .run(&ops, |ops| {
            let mut text = base.to_owned();
            for (op, a, b) in ops {
                if text.is_empty() {
                    break;
                }
                text = mutate(&text, op, a, b);
            }
            let counter = if exercise(&text) { &robots } else { &errors };
            counter.set(counter.get() + 1);
            Ok(())
        })
        .unwrap();
    // The campaign is not degenerate: it reaches both outcomes, often.
    let (r, e) = (robots.get(), errors.get());
    assert!(r * 10 >= cases && e * 10 >= cases, "{r} robots, {e} errors in {cases} cases");
}

/// Mutations of a small arm touch every element kind often.
#[test]
fn mutated_small_urdfs_never_panic() {
    campaign(ARM, 400, 3);
}

/// Mutations of a real robot (ROMEO, 58 links) reach the graph and inertia checks with
/// realistic numbers.
#[test]
fn mutated_romeo_never_panics() {
    campaign(ROMEO_URDF, 120, 2);
}

/// Every nasty value in every attribute of the arm, one at a time: a robot or an error.
#[test]
fn every_nasty_value_in_every_attribute() {
    for (s, e) in attribute_values(ARM) {
        for nasty in NASTY {
            exercise(&format!("{}{}{}", &ARM[..s], nasty, &ARM[e..]));
        }
    }
}
