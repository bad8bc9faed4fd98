//! Mutated shipped specs and random text never make parsing or validation panic: the
//! answer is a spec or a [`SpecError`] with a message. Validation builds the robot (the
//! structural checks, the cost and reach checks), so the robot-level mutations below run
//! those too. A walk spec that validates also builds its walk problem (`GaitSpec::to_run`);
//! a periodic spec with an `optimize` or `sweep` block that validates builds its
//! `Optimization` and `Sweep`.

use egait_gait::spec::{SpecError, SpecProblem, parse_spec, validate};
use egait_test_support::romeo;
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// The shipped specs mutated below: the periodic ones, then the walks.
const SHIPPED: [&str; 7] = [
    "romeo_case1.ron",
    "romeo_case1_lip.ron",
    "romeo_case2.ron",
    "romeo_case3.ron",
    "romeo_walk.ron",
    "romeo_walk_turn.ron",
    "romeo_walk_speeds.ron",
];

fn shipped() -> &'static [String] {
    static TEXTS: OnceLock<Vec<String>> = OnceLock::new();
    TEXTS.get_or_init(|| {
        let dir = egait_test_support::files::specs_dir();
        SHIPPED.iter().map(|f| std::fs::read_to_string(dir.join(f)).expect("shipped spec")).collect()
    })
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "'",
    "//",
    "/*",
    "*/",
    "#",
    "NaN",
    "-NaN",
    "inf",
    "-inf",
    "1e999",
    "-1e308",
    "-1",
    "0",
    "0.0",
    "1e-320",
    "18446744073709551616",
    "Some(",
    "None",
    "true",
    "r#\"",
    "b\"",
    "Lip",
    "Com",
    "Polynomial",
    "TwoStep",
    "Mirror",
    "Ramp(",
    "Constant(",
    "Path(x: (",
    "Offset(link: ",
    "\"LKneePitch\"",
    "\"r_sole\"",
    "\"\"",
    "é",
    "\u{0}",
    "\n",
    " ",
    "steps: [",
    "duration: ",
    "upper_body: [",
    "walk: (",
    "walk: None",
    "footsteps: ",
    "Straight(distance: ",
    "Arc(radius: ",
    "TurnInPlace(angle: ",
    "Waypoints([",
    "Explicit(steps: [",
    "(foot: left, x: ",
    "(foot: right, y: ",
    "start: Width(",
    "ZeroPose",
    "Soles(left: (x: ",
    "limits: (",
    "max_turn: ",
    "first_foot: ",
    "overrides: [(footstep: ",
    "double_support: ",
    "end_double_support: ",
    "99999999",
    "optimize: (",
    "sweep: (",
    "variables: [(place: \"",
    "axes: [(place: \"",
    "min: ",
    "max: ",
    "count: ",
    "\"zmp.x0\"",
    "\"upper_body.LKneePitch\"",
    "constraints: (joints: [(joint: ",
    "max_evaluations: ",
];

/// One edit of a text held as characters (so every cut is on a character boundary).
#[derive(Clone, Debug)]
enum Edit {
    Delete {
        at: usize,
        len: usize,
    },
    Insert {
        at: usize,
        token: usize,
    },
    InsertChar {
        at: usize,
        c: char,
    },
    Swap {
        a: usize,
        b: usize,
        len: usize,
    },
    /// Replace the `n`-th number with a bad one.
    Number {
        n: usize,
        with: usize,
    },
    /// Misspell the `n`-th identifier: drop, double or change one of its letters.
    Misspell {
        n: usize,
        how: usize,
        at: usize,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..20usize).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, token)| Edit::Insert { at, token }),
        (any::<usize>(), any::<char>()).prop_map(|(at, c)| Edit::InsertChar { at, c }),
        (any::<usize>(), any::<usize>(), 1..12usize).prop_map(|(a, b, len)| Edit::Swap { a, b, len }),
        (any::<usize>(), 0..BAD_NUMBERS.len()).prop_map(|(n, with)| Edit::Number { n, with }),
        (any::<usize>(), 0..3usize, any::<usize>()).prop_map(|(n, how, at)| Edit::Misspell { n, how, at }),
    ]
}

const BAD_NUMBERS: &[&str] =
    &["NaN", "inf", "-inf", "1e300", "-1e300", "-0.5", "0", "-0.0", "1e-300", "99999999999999999999"];

/// Byte-free spans `[start, end)` of runs of characters satisfying `pred`.
fn runs(chars: &[char], pred: impl Fn(char) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        if pred(chars[i]) {
            let start = i;
            while i < chars.len() && pred(chars[i]) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply(chars: &mut Vec<char>, e: &Edit) {
    let n = chars.len();
    match *e {
        Edit::Delete { at, len } if n > 0 => {
            let at = at % n;
            chars.drain(at..(at + len).min(n));
        }
        Edit::Insert { at, token } => {
            let at = at % (n + 1);
            chars.splice(at..at, TOKENS[token].chars());
        }
        Edit::InsertChar { at, c } => chars.insert(at % (n + 1), c),
        Edit::Swap { a, b, len } if n > 2 * len => {
            let (a, b) = (a % (n - len), b % (n - len));
            let (a, b) = (a.min(b), a.max(b));
            if b >= a + len {
                for k in 0..len {
                    chars.swap(a + k, b + k);
                }
            }
        }
        Edit::Number { n: k, with } => {
            let numbers = runs(chars, |c| c.is_ascii_digit() || c == '.' || c == '-');
            if !numbers.is_empty() {
                let (s, t) = numbers[k % numbers.len()];
                chars.splice(s..t, BAD_NUMBERS[with].chars());
            }
        }
        Edit::Misspell { n: k, how, at } => {
            let idents = runs(chars, |c| c.is_ascii_alphabetic() || c == '_');
            if !idents.is_empty() {
                let (s, t) = idents[k % idents.len()];
                let i = s + at % (t - s);
                match how {
                    0 => {
                        chars.remove(i);
                    }
                    1 => chars.insert(i, chars[i]),
                    _ => chars[i] = if chars[i] == 'x' { 'y' } else { 'x' },
                }
            }
        }
        _ => {}
    }
}

/// Parses and validates; panics (failing the property) only if the answer is malformed.
fn check(text: &str) {
    let file = Path::new("fuzz.ron");
    let result = parse_spec(text, file).and_then(|spec| validate(&spec, romeo(), file, text).map(|_| spec));
    if let Ok(spec) = &result
        && spec.is_walk()
    {
        // A walk that passes `check` builds in `run`.
        match spec.to_run(romeo()) {
            Ok(SpecProblem::Walk(_)) => {}
            Ok(SpecProblem::Periodic(_)) => panic!("a walk spec built a periodic gait"),
            Err(e) => panic!("a validated walk does not build: {e}\n{text}"),
        }
    }
    if let Ok(spec) = &result
        && !spec.is_walk()
        && (spec.optimize.is_some() || spec.sweep.is_some())
    {
        // An optimization or sweep that passes `check` builds in `run` and `sweep`.
        let problem = spec
            .to_problem(romeo())
            .unwrap_or_else(|e| panic!("a validated spec does not build: {e}\n{text}"));
        if let Err(e) = spec.optimization(&problem) {
            panic!("a validated optimize block does not build: {e}\n{text}");
        }
        if let Err(e) = spec.sweep_of(&problem) {
            panic!("a validated sweep block does not build: {e}\n{text}");
        }
    }
    if let Err(e) = result {
        let message = e.to_string();
        assert!(!message.is_empty());
        assert_eq!(e.exit_code(), 2);
        if let Some((line, column)) = e.position() {
            assert!(message.starts_with(&format!("fuzz.ron:{line}:{column}: ")), "{message}");
            assert!(line >= 1 && column >= 1);
            assert!(line <= text.matches('\n').count() + 1, "line {line} past the end: {message}");
        }
        assert!(message.contains("accepted: "), "{message}");
        assert!(!matches!(e, SpecError::Io { .. }));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_shipped_specs_never_panic(which in 0..SHIPPED.len(), edits in prop::collection::vec(edit(), 1..5)) {
        let mut chars: Vec<char> = shipped()[which].chars().collect();
        for e in &edits {
            apply(&mut chars, e);
        }
        check(&chars.into_iter().collect::<String>());
    }

    #[test]
    fn bad_numbers_in_shipped_specs_are_reported(
        which in 0..SHIPPED.len(),
        edits in prop::collection::vec((any::<usize>(), 0..BAD_NUMBERS.len()), 1..4),
    ) {
        let mut chars: Vec<char> = shipped()[which].chars().collect();
        for &(n, with) in &edits {
            apply(&mut chars, &Edit::Number { n, with });
        }
        check(&chars.into_iter().collect::<String>());
    }

    #[test]
    fn random_text_never_panics(text in ".{0,200}") {
        check(&text);
    }

    #[test]
    fn random_ron_tokens_never_panic(tokens in prop::collection::vec(0..TOKENS.len(), 0..60)) {
        let text: String = tokens.iter().map(|&t| TOKENS[t]).collect::<Vec<_>>().join(" ");
        check(&format!("({text})"));
    }
}

/// ROMEO's link and joint names, and a few that are not.
fn names() -> &'static (Vec<String>, Vec<String>) {
    static NAMES: OnceLock<(Vec<String>, Vec<String>)> = OnceLock::new();
    NAMES.get_or_init(|| {
        let r = romeo();
        let mut links: Vec<String> = r.links.iter().map(|l| l.name.clone()).collect();
        let mut joints: Vec<String> = r.joints.iter().map(|j| j.name.clone()).collect();
        for odd in ["", "nope", "l_sole ", "\u{e9}"] {
            links.push(odd.to_owned());
            joints.push(odd.to_owned());
        }
        (links, joints)
    })
}

/// Case I with its robot-level fields replaced: pelvis, soles, mirror pairs, ZMP, CoM
/// height and bump, step length, output size.
#[derive(Clone, Debug)]
struct RobotEdit {
    pelvis: usize,
    soles: (usize, usize, Option<(f64, f64, f64)>),
    pairs: Vec<(usize, usize)>,
    zmp: (f64, f64),
    com: (f64, f64),
    length: f64,
    output: (usize, f64),
}

fn robot_edit() -> impl Strategy<Value = RobotEdit> {
    let n_links = names().0.len();
    let n_joints = names().1.len();
    let small = -0.3..0.3f64;
    (
        0..n_links,
        (0..n_links, 0..n_links, prop::option::of((small.clone(), small.clone(), small.clone()))),
        prop::collection::vec((0..n_joints, 0..n_joints), 0..3),
        (small.clone(), small),
        (0.05..1.2f64, -0.2..0.2f64),
        0.0..3.0f64,
        (1..20_000usize, prop::sample::select(vec![1e-6, 1e-4, 1e-3, 0.01, 0.5])),
    )
        .prop_map(|(pelvis, soles, pairs, zmp, com, length, output)| RobotEdit {
            pelvis,
            soles,
            pairs,
            zmp,
            com,
            length,
            output,
        })
}

fn robot_text(e: &RobotEdit) -> String {
    let (links, joints) = names();
    let sole = |i: usize| match e.soles.2 {
        Some((x, y, z)) => format!("Offset(link: {:?}, xyz: ({x}, {y}, {z}))", links[i]),
        None => format!("Frame({:?})", links[i]),
    };
    let pairs: Vec<String> =
        e.pairs.iter().map(|&(a, b)| format!("({:?}, {:?})", joints[a], joints[b])).collect();
    shipped()[0]
        .replacen("pelvis: \"body\"", &format!("pelvis: {:?}", links[e.pelvis]), 1)
        .replacen(
            "soles: (left: Frame(\"l_sole\"), right: Frame(\"r_sole\"))",
            &format!("soles: (left: {}, right: {})", sole(e.soles.0), sole(e.soles.1)),
            1,
        )
        .replacen(
            "output_steps: 4,",
            &format!("output_steps: {},\n    mirror_pairs: [{}],", e.output.0, pairs.join(", ")),
            1,
        )
        .replacen("sample_period: 0.001", &format!("sample_period: {}", e.output.1), 1)
        .replacen("zmp: Fixed(0.0, 0.0)", &format!("zmp: Fixed({}, {})", e.zmp.0, e.zmp.1), 1)
        .replacen("com_height: 0.65", &format!("com_height: {}, com_bump: {}", e.com.0, e.com.1), 1)
        .replacen("swing: Cycloid", "swing: Polynomial", 1)
        .replacen("length: 0.3", &format!("length: {}", e.length), 1)
}

proptest! {
    // Each case that passes the early checks builds the robot (about a millisecond).
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn robot_level_mutations_never_panic(e in robot_edit()) {
        check(&robot_text(&e));
    }
}

/// A walk block of any kind, with numbers from ordinary to absurd.
fn walk_block() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        4 => -1.0..3.0f64,
        1 => prop::sample::select(vec![0.0, -0.0, 1e-9, 1e-300, 1e6, 1e300, f64::NAN, f64::INFINITY, -f64::INFINITY]),
    ];
    let footsteps = prop_oneof![
        number.clone().prop_map(|d| format!("Straight(distance: {d:?})")),
        (number.clone(), number.clone()).prop_map(|(r, a)| format!("Arc(radius: {r:?}, angle: {a:?})")),
        number.clone().prop_map(|a| format!("TurnInPlace(angle: {a:?})")),
        prop::collection::vec((number.clone(), number.clone()), 0..5).prop_map(|points| {
            let p: Vec<String> = points.iter().map(|(x, y)| format!("({x:?}, {y:?})")).collect();
            format!("Waypoints([{}])", p.join(", "))
        }),
        (
            prop::sample::select(vec![
                "",
                "start: ZeroPose, ",
                "start: Width(0.15), ",
                "start: Width(-1.0), ",
                "start: Soles(left: (x: 0.0, y: 0.1), right: (x: 0.0, y: -0.1)), "
            ]),
            prop::collection::vec((any::<bool>(), number.clone(), number.clone(), number.clone()), 0..6),
        )
            .prop_map(|(start, steps)| {
                let s: Vec<String> = steps
                    .iter()
                    .map(|(left, x, y, yaw)| {
                        let foot = if *left { "left" } else { "right" };
                        format!("(foot: {foot}, x: {x:?}, y: {y:?}, yaw: {yaw:?})")
                    })
                    .collect();
                format!("Explicit({start}steps: [{}])", s.join(", "))
            }),
    ];
    let limits = prop::option::of((number.clone(), number.clone(), number.clone(), any::<bool>()));
    let overrides = prop::collection::vec(
        (
            0..12usize,
            prop::option::of(number.clone()),
            prop::option::of(number.clone()),
            prop::option::of(number.clone()),
        ),
        0..3,
    );
    (footsteps, limits, number.clone(), number.clone(), overrides).prop_map(|(footsteps, limits, ds, rest, overrides)| {
        let limits = limits.map_or(String::new(), |(l, w, t, left)| {
            let foot = if left { "left" } else { "right" };
            format!("limits: (max_length: {l:?}, width: {w:?}, max_turn: {t:?}, first_foot: {foot}), ")
        });
        let o: Vec<String> = overrides
            .iter()
            .map(|(k, d, ds, z)| {
                let mut fields = vec![format!("footstep: {k}")];
                if let Some(d) = d {
                    fields.push(format!("duration: {d:?}"));
                }
                if let Some(ds) = ds {
                    fields.push(format!("double_support: {ds:?}"));
                }
                if let Some(z) = z {
                    fields.push(format!("com_height: {z:?}"));
                }
                format!("({})", fields.join(", "))
            })
            .collect();
        format!(
            "walk: (footsteps: {footsteps}, {limits}double_support: {ds:?}, end_double_support: {rest:?}, overrides: [{}]),",
            o.join(", ")
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_walk_blocks_never_panic(block in walk_block()) {
        let text = format!(
            "(\n    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05)],\n    {block}\n)\n"
        );
        check(&text);
    }
}

/// Place names, good and bad: every kind of place, a path ZMP's on a fixed ZMP, a leg joint,
/// an unknown joint, a misspelling, a walk's place.
const PLACES: &[&str] = &[
    "length",
    "width",
    "duration",
    "com_height",
    "com_bump",
    "swing_height",
    "pelvis_end.roll",
    "pelvis_end.pitch",
    "zmp.x",
    "zmp.y",
    "zmp.x0",
    "zmp.y2",
    "upper_body.RShoulderPitch",
    "upper_body.TrunkYaw",
    "upper_body.LKneePitch",
    "upper_body.Nope",
    "upper_body.",
    "com_heigth",
    "double_support",
    "",
];

/// Bounds that hold each [`PLACES`] entry's start value within the step's rules (the bad
/// names get some too).
const GOOD_RANGES: &[(f64, f64)] = &[
    (0.2, 0.4),
    (0.1, 0.2),
    (0.4, 0.6),
    (0.6, 0.68),
    (-0.02, 0.02),
    (0.02, 0.08),
    (-0.1, 0.1),
    (-0.1, 0.2),
    (-0.02, 0.05),
    (-0.01, 0.01),
    (-0.04, 0.0),
    (-0.01, 0.01),
    (-0.5, 2.0),
    (-0.2, 0.2),
    (-0.1, 0.1),
    (-0.1, 0.1),
    (-0.1, 0.1),
    (0.6, 0.68),
    (0.1, 0.3),
    (0.0, 1.0),
];

/// A number from ordinary to absurd.
fn any_number() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        4 => -1.0..2.0f64,
        1 => prop::sample::select(vec![0.0, -0.0, 1e-9, 0.3, 0.5, 0.65, 1.0, 1e300, f64::NAN, f64::INFINITY, -f64::INFINITY]),
    ]
}

/// A place and two numbers: mostly its good range (so that blocks validate and get built),
/// sometimes anything.
fn place_range() -> impl Strategy<Value = (usize, f64, f64)> {
    // The first 14 places are the robot's and the step's (but for the ZMP form and the
    // cycloid's CoM bump).
    let place = prop_oneof![3 => 0..14usize, 1 => 0..PLACES.len()];
    (place, any::<u8>(), any_number(), any_number()).prop_map(|(p, mode, a, b)| {
        let (lo, hi) = GOOD_RANGES[p];
        match mode % 4 {
            0 => (p, a, b),
            1 => (p, lo, b),
            _ => (p, lo, hi),
        }
    })
}

/// Optional constraints: none, or a margin, a clearance and one joint override, each
/// sensible or not.
fn constraints_block() -> impl Strategy<Value = String> {
    let joint = prop::option::of((
        prop::sample::select(vec!["RKneePitch", "LShoulderPitch", "Nope", ""]),
        prop::option::of(any_number()),
        prop::option::of(any_number()),
        prop::option::of(prop_oneof![3 => Just(50.0), 1 => any_number()]),
    ));
    let margin = prop_oneof![3 => Just(Some(0.01)), 1 => prop::option::of(any_number())];
    let clearance = prop_oneof![3 => Just(None), 1 => prop::option::of(any_number())];
    prop::option::of((margin, clearance, joint)).prop_map(|c| {
        let Some((margin, clearance, joint)) = c else { return String::new() };
        let mut fields = Vec::new();
        if let Some(m) = margin {
            fields.push(format!("zmp_margin: {m:?}"));
        }
        if let Some(h) = clearance {
            fields.push(format!("swing_clearance: {h:?}"));
        }
        if let Some((name, lower, upper, effort)) = joint {
            let mut j = vec![format!("joint: {name:?}")];
            for (key, v) in [("lower", lower), ("upper", upper), ("effort", effort)] {
                if let Some(v) = v {
                    j.push(format!("{key}: {v:?}"));
                }
            }
            fields.push(format!("joints: [({})]", j.join(", ")));
        }
        format!(", constraints: ({})", fields.join(", "))
    })
}

/// An `optimize` and/or `sweep` block with places from [`PLACES`] and numbers from good to
/// absurd, on a step with a fixed or a path ZMP and a cycloid or polynomial swing, sometimes
/// with `model: Lip` or a `walk` block.
fn optimize_spec() -> impl Strategy<Value = String> {
    let variables = prop_oneof![6 => prop::collection::vec(place_range(), 1..3), 1 => prop::collection::vec(place_range(), 0..4)];
    let count = prop_oneof![4 => 1..6usize, 1 => prop::sample::select(vec![0usize, 101, 10_001])];
    let axes = prop_oneof![6 => prop::collection::vec((place_range(), count.clone()), 1..3), 1 => prop::collection::vec((place_range(), count), 0..4)];
    let options = prop::option::of((
        prop::sample::select(vec![0usize, 1, 150, 10_000, 10_001]),
        any_number(),
        any_number(),
    ));
    (
        (any::<(bool, bool)>(), 0..8u8),
        prop::option::of((variables, options, constraints_block())),
        prop::option::of((axes, constraints_block())),
    )
        .prop_map(|(((path_zmp, polynomial), kind), optimize, sweep)| {
            let mut blocks = String::new();
            if let Some((variables, options, constraints)) = optimize {
                let v: Vec<String> = variables
                    .iter()
                    .map(|&(p, min, max)| format!("(place: {:?}, min: {min:?}, max: {max:?})", PLACES[p]))
                    .collect();
                let options = options.map_or(String::new(), |(evaluations, step, tolerance)| {
                    format!(", max_evaluations: {evaluations}, initial_step: {step:?}, tolerance: {tolerance:?}")
                });
                blocks += &format!("    optimize: (variables: [{}]{options}{constraints}),\n", v.join(", "));
            }
            if let Some((axes, constraints)) = sweep {
                let a: Vec<String> = axes
                    .iter()
                    .map(|&((p, from, to), count)| {
                        format!("(place: {:?}, from: {from:?}, to: {to:?}, count: {count})", PLACES[p])
                    })
                    .collect();
                blocks += &format!("    sweep: (axes: [{}]{constraints}),\n", a.join(", "));
            }
            let zmp = if path_zmp { "Path(x: (-0.02, 0.05), y: (0.0, 0.0, 0.0))" } else { "Fixed(0.0, 0.0)" };
            let swing = if polynomial { "Polynomial" } else { "Cycloid" };
            let top = match kind {
                0 => "    model: Lip,\n",
                1 => "    walk: (footsteps: Straight(distance: 0.6)),\n",
                _ => "",
            };
            format!(
                "(\n{top}    steps: [(length: 0.3, width: 0.15, duration: 0.5, com_height: 0.65, swing_height: 0.05, swing: {swing}, zmp: {zmp})],\n{blocks})\n"
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_optimize_and_sweep_blocks_never_panic(text in optimize_spec()) {
        check(&text);
    }
}
