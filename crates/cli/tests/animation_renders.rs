//! `animation.html` really renders: written from a synthetic gait (ROMEO walking, with real
//! kinematics), opened offline in headless Chromium, which must report that the page drew
//! its first frame without a script error (`--dump-dom`, `data-status="ok ..."` on `<body>`)
//! and whose screenshot must show a robot (the left- and right-side link colours, many
//! non-background pixels of several colours in the canvas) and the control bar.
//!
//! Needs Debian's `chromium` (`/usr/bin/chromium`, or the path in `$CHROMIUM`). Without it
//! the test prints a loud SKIPPED message and passes, unless `EGAIT_REQUIRE_CHROMIUM=1`
//! (set by CI), which makes a missing browser a failure. `EGAIT_KEEP_RENDER=DIR` keeps the
//! page and the screenshot in DIR for a person to look at.

#[allow(dead_code)]
#[path = "../src/output/mod.rs"]
mod output;
#[allow(dead_code)]
#[path = "support/synthetic.rs"]
mod synthetic;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const WIDTH: usize = 1000;
const HEIGHT: usize = 700;

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let default = Path::new("/usr/bin/chromium");
    if default.exists() {
        return Some(default.to_owned());
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join("chromium")).find(|p| p.exists())
}

/// Runs headless Chromium on `url` with `extra` arguments; its stdout. A fresh profile,
/// no network services, killed after two minutes.
fn run_chromium(browser: &Path, scratch: &Path, tag: &str, extra: &[String], url: &str) -> String {
    let profile = scratch.join(format!("profile-{tag}"));
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .arg(format!("--window-size={WIDTH},{HEIGHT}"))
    .args(extra)
    .arg(url)
    .stdin(Stdio::null())
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap_or_else(|e| panic!("cannot start {}: {e}", browser.display()));
    let stdout = child.stdout.take().unwrap();
    let stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || std::io::read_to_string(stdout).unwrap_or_default());
    let err = std::thread::spawn(move || std::io::read_to_string(stderr).unwrap_or_default());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium ({tag}) did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (out, err) = (out.join().unwrap(), err.join().unwrap());
    assert!(status.success(), "chromium ({tag}) failed: {status}\n{err}");
    out
}

/// RGB pixels of a PNG file, and its size.
fn decode_png(path: &Path) -> (Vec<[u8; 3]>, usize, usize) {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let mut decoder = png::Decoder::new(file);
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    let mut px = Vec::with_capacity(w * h);
    for y in 0..h {
        let row = &buf[y * info.line_size..];
        for x in 0..w {
            let p = &row[x * channels..];
            px.push(if channels >= 3 { [p[0], p[1], p[2]] } else { [p[0], p[0], p[0]] });
        }
    }
    (px, w, h)
}

fn near(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|i| (a[i] as i32 - b[i] as i32).abs() <= tol)
}

/// The browser, or `None` after a loud SKIPPED message (a failure when
/// `EGAIT_REQUIRE_CHROMIUM=1`).
fn browser_or_skip() -> Option<PathBuf> {
    let Some(browser) = chromium() else {
        let msg = "chromium not found (/usr/bin/chromium or $CHROMIUM): install Debian's package \
                   `chromium` (apt-get install -y chromium) to check that animation.html renders";
        if std::env::var("EGAIT_REQUIRE_CHROMIUM").is_ok_and(|v| v == "1") {
            panic!("{msg} (EGAIT_REQUIRE_CHROMIUM=1)");
        }
        eprintln!(
            "\n==================== SKIPPED ====================\n{msg}\n=================================================\n"
        );
        return None;
    };
    Some(browser)
}

#[test]
fn animation_page_renders_a_robot_and_its_controls() {
    let Some(browser) = browser_or_skip() else { return };
    // Opened paused in the middle of the second step.
    render_and_check(&browser, &synthetic::walk(4, 0.5, 0.005), "page", 0.75, "left stance");
}

#[test]
fn a_walk_renders_standing_on_both_feet_in_double_support() {
    let Some(browser) = browser_or_skip() else { return };
    // Opened paused in the double support after the first step.
    let walk = synthetic::standing_walk(3, 0.005);
    render_and_check(&browser, &walk, "walk", 0.9, "phase 3/7 \u{b7} double support");
}

/// Writes the page of `result`, opens it paused at `t` and checks that it drew the frame
/// (its status line saying `now`) and that the screenshot shows a robot and the controls.
fn render_and_check(browser: &Path, result: &egait_gait::GaitResult, tag: &str, t: f64, now: &str) {
    let scratch = egait_test_support::files::scratch_dir("egait-render", tag);
    let page = scratch.join("animation.html");
    output::write_animation(result, "synthetic_walk", &page).unwrap();
    let url = format!("file://{}#t={t}", page.display());
    let browser = browser.to_owned();

    let dom = run_chromium(&browser, &scratch, "dom", &["--dump-dom".to_owned()], &url);
    let status = dom
        .split("data-status=\"")
        .nth(1)
        .and_then(|s| s.split('"').next())
        .unwrap_or_else(|| panic!("no data-status in the DOM:\n{}", &dom[..dom.len().min(2000)]));
    assert!(status.starts_with("ok frames="), "the page reports: {status}");
    assert!(dom.contains(&format!("t = {t:.3} s")), "the page did not draw t = {t} s");
    assert!(dom.contains(now), "the page does not say {now:?}");

    let shot = scratch.join("screenshot.png");
    run_chromium(&browser, &scratch, "shot", &[format!("--screenshot={}", shot.display())], &url);
    let (px, w, h) = decode_png(&shot);
    assert!(w >= WIDTH / 2 && h >= HEIGHT / 2, "screenshot {w}x{h}");
    // The canvas area: everything above the control bar (about 50 px high), away from the
    // corner panels.
    let background = [0xee, 0xf2, 0xf6];
    let (x0, x1, y0, y1) = (w / 5, w * 4 / 5, h / 8, h - h / 8);
    let mut non_background = 0;
    let (mut left_links, mut right_links, mut com) = (0, 0, 0);
    let mut colours = std::collections::HashSet::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let p = px[y * w + x];
            if !near(p, background, 6) {
                non_background += 1;
            }
            left_links += near(p, [0x2f, 0x6f, 0xdf], 40) as usize;
            right_links += near(p, [0xe0, 0x50, 0x3a], 40) as usize;
            com += near(p, [0xff, 0x9f, 0x1c], 40) as usize;
            colours.insert([p[0] >> 4, p[1] >> 4, p[2] >> 4]);
        }
    }
    let area = (x1 - x0) * (y1 - y0);
    let report = format!(
        "{non_background} of {area} canvas pixels drawn, {} colours, left {left_links}, right {right_links}, \
         CoM {com} (screenshot: {})",
        colours.len(),
        shot.display()
    );
    eprintln!("{report}");
    assert!(non_background > area / 20, "{report}");
    assert!(colours.len() >= 12, "{report}");
    assert!(left_links > 150 && right_links > 150, "no left/right links visible: {report}");
    assert!(com > 20, "no CoM ball: {report}");
    // The control bar (bottom rows) holds a button and the slider: dark pixels on white.
    let bar_dark = px[(h - 40) * w..].iter().filter(|p| p.iter().all(|&c| c < 140)).count();
    assert!(bar_dark > 100, "no controls in the bottom bar ({bar_dark} dark pixels): {report}");

    if let Some(keep) = std::env::var_os("EGAIT_KEEP_RENDER") {
        let keep = PathBuf::from(keep);
        std::fs::create_dir_all(&keep).unwrap();
        std::fs::copy(&page, keep.join(format!("animation-{tag}.html"))).unwrap();
        std::fs::copy(&shot, keep.join(format!("animation-{tag}.png"))).unwrap();
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}
