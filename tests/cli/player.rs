//! `index.html`, the HTML player every animation folder gets, loaded in a real browser: headless
//! Chromium (Debian's `chromium`, which `.ci/run` installs) opens the page of a run and the tests
//! check that `index.html#frame=N` and the controls (buttons, keys, slider, address, playback in
//! loop / once / bounce at a speed) show the right frame, the manifest's numbers of that frame and
//! the plot's cursor where that frame's lambda is.
//!
//! Without Chromium these tests fail, saying how to install it; `SO3ANIM_CHROMIUM=PATH` names
//! another Chromium or Chrome, and `SO3ANIM_SKIP_BROWSER=1` skips them knowingly (with a line on
//! stderr), for a machine where no browser can be installed.

use crate::cli_support::{manifest, run_ok, scratch, text};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browser, or `None` when `SO3ANIM_SKIP_BROWSER=1` says to skip; fails the test otherwise.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("SO3ANIM_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let found = ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
                .map(|dir| dir.join(name))
                .find(|path| path.is_file())
        });
    if found.is_none() && std::env::var("SO3ANIM_SKIP_BROWSER").is_ok_and(|v| v == "1") {
        eprintln!("SKIPPED: the player's browser test (SO3ANIM_SKIP_BROWSER=1 and no Chromium)");
        return None;
    }
    assert!(
        found.is_some(),
        "the player's browser test needs headless Chromium: install it with `apt-get install -y \
         chromium` (.ci/run does), or name one with SO3ANIM_CHROMIUM=PATH; SO3ANIM_SKIP_BROWSER=1 \
         skips this test knowingly"
    );
    found
}

/// The DOM of `url` after its scripts ran (`--dump-dom`), in a fresh profile `profile`. The
/// virtual time budget lets timers run (playback) without waiting for them in real time.
fn dump_dom(browser: &Path, url: &str, profile: &Path) -> String {
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--allow-file-access-from-files",
            "--virtual-time-budget=30000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(["--dump-dom", url])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {}: {e}", browser.display()));
    let deadline = Instant::now() + Duration::from_secs(120);
    while child.try_wait().expect("waits").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            panic!("{} did not finish {url} in 120 s", browser.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let out = child.wait_with_output().expect("browser output");
    assert!(out.status.success(), "{} failed on {url}", browser.display());
    text(&out.stdout)
}

fn file_url(path: &Path) -> String {
    format!("file://{}", path.canonicalize().expect("exists").display())
}

/// The value of attribute `name` in the first tag of `dom` that contains `marker`.
fn attribute(dom: &str, marker: &str, name: &str) -> Option<String> {
    let start = dom.find(marker)?;
    let tag_start = dom[..start].rfind('<')?;
    let tag = &dom[tag_start..tag_start + dom[tag_start..].find('>')?];
    let from = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(tag[from..from + tag[from..].find('"')?].to_owned())
}

/// The exact value (`data-value`) the numbers table shows for `key`.
fn shown_value(dom: &str, key: &str) -> Option<f64> {
    let row = &dom[dom.find(&format!("data-key=\"{key}\""))?..];
    let row = &row[..row.find("</tr>")?];
    attribute(row, "class=\"value\"", "data-value").map(|v| v.parse().expect("a number"))
}

/// `manifest.frames[frame]` at the dotted `key`.
fn manifest_number(m: &Value, frame: usize, key: &str) -> f64 {
    let value = key.split('.').fold(&m["frames"][frame], |v, part| &v[part]);
    value
        .as_f64()
        .unwrap_or_else(|| panic!("frame {frame} has no number {key}"))
}

/// Whether the number the page holds is the manifest's: equal up to the last bit or two, because
/// serde_json (without its `float_roundtrip` feature) may read a decimal one unit in the last
/// place off the nearest double, while the browser reads it exactly.
fn same(shown: f64, manifest: f64) -> bool {
    (shown - manifest).abs() <= 4.0 * f64::EPSILON * manifest.abs()
}

/// An interp run of `frames` frames at 640x360 into scratch folder `name`.
fn interp_run(name: &str, frames: usize) -> PathBuf {
    let dir = scratch(name);
    let frames = frames.to_string();
    run_ok(&[
        "interp",
        "--from",
        "euler:120,20,60",
        "--to",
        "euler:-100,-30,-120",
        "--frames",
        &frames,
        "--size",
        "640x360",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    dir
}

/// Keys whose numbers vary along the comparison (SLERP's speed does not, so it proves nothing).
const KEYS: [&str; 3] = [
    "angular_speed.matrix",
    "distance_to_geodesic.euler",
    "slerp_lag.nlerp",
];

#[test]
fn the_fragment_opens_its_frame_with_that_frames_numbers() {
    let Some(browser) = chromium() else { return };
    let dir = interp_run("player-fragment", 6);
    let m = manifest(&dir);
    assert!(
        m["files"].as_array().unwrap().iter().any(|f| f == "index.html"),
        "the manifest lists the player: {}",
        m["files"]
    );
    for frame in [0, 4, 5] {
        let url = format!("{}#frame={frame}", file_url(&dir.join("index.html")));
        let dom = dump_dom(&browser, &url, &dir.join(format!("profile-{frame}")));
        let src = attribute(&dom, "id=\"image\"", "src");
        assert_eq!(
            src.as_deref(),
            Some(format!("frame_{frame:04}.png").as_str()),
            "{url}"
        );
        assert!(dom.contains(&format!("frame {frame} / 5")), "{url}: the label");
        assert_eq!(
            attribute(&dom, "id=\"slider\"", "max").as_deref(),
            Some("5"),
            "the slider spans the frames"
        );
        for key in KEYS.iter().chain(&["lambda"]) {
            let shown = shown_value(&dom, key).unwrap_or_else(|| panic!("{url}: no {key}"));
            assert!(
                same(shown, manifest_number(&m, frame, key)),
                "{url}: {key} {shown}"
            );
        }
    }
    let beyond = format!("{}#frame=99", file_url(&dir.join("index.html")));
    let dom = dump_dom(&browser, &beyond, &dir.join("profile-beyond"));
    assert_eq!(
        attribute(&dom, "id=\"image\"", "src").as_deref(),
        Some("frame_0005.png"),
        "a frame past the end shows the last"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// One step of the harness: what the player showed.
struct Shown {
    name: String,
    frame: usize,
    value: f64,
    text: String,
    cursor: f64,
    step: Value,
}

#[test]
fn the_controls_keys_and_playback_show_the_right_frames_and_numbers() {
    let Some(browser) = chromium() else { return };
    let dir = interp_run("player-controls", 6);
    let m = manifest(&dir);
    std::fs::copy("tests/data/player_harness.html", dir.join("harness.html")).unwrap();
    let dom = dump_dom(
        &browser,
        &file_url(&dir.join("harness.html")),
        &dir.join("profile"),
    );
    let start = dom.find("<pre id=\"result\">").expect("the harness's result") + 17;
    let json = &dom[start..start + dom[start..].find("</pre>").unwrap()];
    let json = json
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let result: Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("the harness wrote {json:?}: {e}"));
    let steps: Vec<Shown> = result["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| Shown {
            name: s["name"].as_str().unwrap().to_owned(),
            frame: s["frame"].as_u64().unwrap() as usize,
            value: s["value"].as_str().unwrap().parse().unwrap(),
            text: s["text"].as_str().unwrap().to_owned(),
            cursor: s["cursor"].as_f64().unwrap(),
            step: s.clone(),
        })
        .collect();
    let expected = [
        ("fragment", 2),
        ("next", 3),
        ("ArrowRight", 4),
        ("ArrowLeft twice", 2),
        ("last", 5),
        ("Home", 0),
        ("slider", 3),
        ("hashchange", 1),
        ("once ended", 5),
        ("loop paused", 1),
        ("bounce paused", 3),
    ];
    let got: Vec<(&str, usize)> = steps.iter().map(|s| (s.name.as_str(), s.frame)).collect();
    assert_eq!(got, expected);
    let cursor_at = |frame: usize| steps.iter().find(|s| s.frame == frame).unwrap().cursor;
    let (left, right) = (cursor_at(0), cursor_at(5));
    assert!(right > left, "the cursor moves right with lambda");
    for s in &steps {
        let f = s.frame;
        assert_eq!(s.step["src"], format!("frame_{f:04}.png"), "{}", s.name);
        assert_eq!(
            s.step["hash"],
            format!("#frame={f}"),
            "{}: the address follows",
            s.name
        );
        assert_eq!(s.step["slider"], f, "{}", s.name);
        assert_eq!(s.step["playing"], "play", "{}: paused", s.name);
        let exact = manifest_number(&m, f, "angular_speed.matrix");
        assert!(
            same(s.value, exact),
            "{}: the frame's number {} for {exact}",
            s.name,
            s.value
        );
        let shown: f64 = s.text.parse().unwrap();
        assert!(
            (shown - exact).abs() <= 5e-6 * exact.abs(),
            "{}: {shown} for {exact}",
            s.name
        );
        let lambda = manifest_number(&m, f, "lambda");
        let along = (s.cursor - left) / (right - left);
        assert!(
            (along - lambda).abs() < 1e-6,
            "{}: cursor at {along}, lambda {lambda}",
            s.name
        );
    }
    let fps = result["fps"].as_f64().unwrap();
    // Playback: the frames visited and the time between them (virtual time, so exact up to the
    // browser's timer rounding): once at 1x from frame 1, loop at 4x from the end, bounce at 2x
    // from the last frame.
    for (mode, frames, speed) in [
        ("once", vec![2, 3, 4, 5], 1.0),
        ("loop", vec![0, 1, 2, 3, 4, 5, 0, 1], 4.0),
        ("bounce", vec![4, 3, 2, 1, 0, 1, 2, 3], 2.0),
    ] {
        let visits = result["playback"][mode].as_array().unwrap();
        let visited: Vec<u64> = visits.iter().map(|v| v[0].as_u64().unwrap()).collect();
        assert_eq!(visited, frames, "{mode}");
        let period = 1000.0 / (fps * speed);
        for pair in visits.windows(2) {
            let dt = pair[1][1].as_f64().unwrap() - pair[0][1].as_f64().unwrap();
            assert!(
                (dt - period).abs() < 0.25 * period + 1.0,
                "{mode}: {dt} ms between frames, want {period}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The player's numbers come from the manifest in every mode's shape: ik's per-solver residuals,
/// mean's iterates (rule 2 of `output::player::table`).
#[test]
fn the_embedded_numbers_follow_each_modes_manifest() {
    let dir = scratch("player-mean");
    run_ok(&[
        "mean",
        "--truth",
        "euler:30,-20,45",
        "--samples",
        "20",
        "--noise",
        "10",
        "--seed",
        "3",
        "--frames",
        "8",
        "--size",
        "640x360",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let m = manifest(&dir);
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let start = page.find("id=\"so3anim-data\">").unwrap() + 18;
    let data: Value =
        serde_json::from_str(&page[start..start + page[start..].find("</script>").unwrap()]).unwrap();
    assert_eq!(data["frames"].as_array().unwrap().len(), 8);
    let columns = data["table"]["numbers"].as_array().unwrap();
    let karcher = columns
        .iter()
        .find(|c| c["key"] == "error_deg.karcher")
        .expect("the Karcher iterate's error per frame");
    let mut seen = 0;
    for (i, frame) in m["frames"].as_array().unwrap().iter().enumerate() {
        let expected = match (frame["stage"].as_str(), frame["iteration"].as_u64()) {
            (Some("karcher"), Some(k)) => m["karcher_iterations"][k as usize]["error_deg"].clone(),
            _ => Value::Null,
        };
        seen += usize::from(!expected.is_null());
        assert_eq!(karcher["values"][i], expected, "frame {i}");
    }
    assert!(seen > 0, "some frame shows a Karcher iterate");
    let run = data["table"]["run"].as_array().unwrap();
    let error = run.iter().find(|r| r["key"] == "errors_deg.karcher").unwrap();
    assert_eq!(error["value"], m["errors_deg"]["karcher"]);
    let _ = std::fs::remove_dir_all(&dir);
}
