//! `so3anim mean` and `so3anim metrics` through the binary: bad input exits 2 with the reason,
//! good input writes the manifest DESIGN.md describes, and metrics prints its distances.

use std::path::PathBuf;

use crate::cli_support::{assert_refused, manifest, refused_data_only as refused, run_ok, scratch, so3anim};

#[test]
fn bad_mean_parameters_are_refused_with_the_reason() {
    let t = ["mean", "--truth", "euler:10,20,30"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        t.iter().copied().chain(extra.iter().copied()).collect()
    };
    refused("samples0", &with(&["--samples", "0"]), "--samples 0");
    refused("noise-1", &with(&["--noise", "-1"]), "--noise -1");
    refused("noisenan", &with(&["--noise", "nan"]), ">= 0");
    refused(
        "outliers",
        &with(&["--samples", "10", "--outliers", "11"]),
        "--outliers 11 is more than --samples 10",
    );
    refused(
        "method",
        &with(&["--methods", "matrix,bogus"]),
        "unknown averaging method \"bogus\"",
    );
    refused("twice", &with(&["--methods", "matrix,matrix"]), "twice");
    refused("sweep", &with(&["--sweep", "-5"]), "--sweep -5");
    refused("truth", &["mean", "--truth", "euler:1,2"], "--truth");
    refused(
        "plane",
        &[
            "metrics",
            "--from",
            "euler:0,0,0",
            "--to",
            "euler:0,0,90",
            "--plane",
            "xz",
        ],
        "xy, yz or zx",
    );
}

#[test]
fn mean_data_only_writes_the_manifest_and_the_seed_reproduces_it() {
    let run = |name: &str, seed: &str| {
        let dir = scratch(name);
        let d = dir.to_string_lossy().to_string();
        run_ok(&[
            "mean",
            "--truth",
            "euler:30,-20,45",
            "--samples",
            "25",
            "--noise",
            "10",
            "--outliers",
            "3",
            "--seed",
            seed,
            "--frames",
            "20",
            "--data-only",
            "--quiet",
            "--out",
            &d,
        ]);
        assert!(
            !dir.join("frame_0000.png").exists(),
            "--data-only renders nothing"
        );
        let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        text
    };
    let a = run("a", "9");
    assert_eq!(a, run("b", "9"));
    assert_ne!(a, run("c", "10"));
    let json: serde_json::Value = serde_json::from_str(&a).unwrap();
    assert_eq!(json["samples"].as_array().unwrap().len(), 25);
    assert_eq!(json["outliers"].as_array().unwrap().len(), 3);
    for m in ["euler", "axis-angle", "matrix", "quaternion", "karcher", "median"] {
        assert!(json["means"][m].is_array(), "means.{m}");
    }
    assert!(json["karcher_iterations"].as_array().unwrap().len() >= 2);
    assert_eq!(json["frames"].as_array().unwrap().len(), 20);
}

#[test]
fn metrics_prints_every_distance_with_its_unit_and_writes_them() {
    let dir = scratch("metrics");
    let d = dir.to_string_lossy().to_string();
    let out = run_ok(&[
        "metrics",
        "--from",
        "euler:0,0,0",
        "--to",
        "axis-angle:0,0,1,90",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let json = manifest(&dir);
    let theta = std::f64::consts::FRAC_PI_2;
    let expected = [
        ("geodesic", theta, "rad"),
        ("hyperbolic", 2f64.sqrt() * theta, "rad"),
        ("frobenius", 2.0 * 2f64.sqrt() * (theta / 2.0).sin(), "chord"),
        ("quaternion", 2.0 * (theta / 4.0).sin(), "chord"),
        ("quaternion-lecture", 2.0 * (theta / 4.0).sin(), "chord"),
    ];
    for (name, value, unit) in expected {
        let line = stdout
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no {name} line in {stdout}"));
        let printed: f64 = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        assert!((printed - value).abs() < 1e-8, "{line}");
        assert!(line.contains(unit), "{line}");
        assert!(
            (json["distances"][name].as_f64().unwrap() - value).abs() < 1e-12,
            "{name}"
        );
    }
    assert_eq!(
        json["frame_sweep_angles"].as_array().unwrap().len(),
        1,
        "one image by default"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn images_too_small_for_the_layouts_are_refused_before_any_gpu_work() {
    // Without --data-only: the first frame is laid out before the renderer opens.
    for (name, args, expect) in [
        (
            "mean-small",
            vec!["mean", "--truth", "euler:10,20,30", "--size", "320x180"],
            "at least 560x300",
        ),
        (
            "metrics-small",
            vec![
                "metrics",
                "--from",
                "euler:0,0,0",
                "--to",
                "euler:0,0,90",
                "--size",
                "480x270",
            ],
            "at least 616x350",
        ),
    ] {
        let dir = scratch(name);
        let d = dir.to_string_lossy().to_string();
        let mut full = args.clone();
        full.extend(["--out", &d, "--quiet"]);
        assert_refused(&so3anim(&full), &full, expect);
        assert!(!dir.join("manifest.json").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The two commands end to end on the adapter there is (lavapipe on a machine without a GPU):
/// frames of the asked size with the picture's colours in them.
#[test]
fn mean_and_metrics_render_their_frames() {
    let dir = scratch("render");
    let d = dir.to_string_lossy().to_string();
    let runs: [&[&str]; 3] = [
        &[
            "mean",
            "--truth",
            "euler:30,-20,45",
            "--samples",
            "15",
            "--outliers",
            "2",
            "--frames",
            "4",
        ],
        &[
            "mean",
            "--truth",
            "euler:30,-20,45",
            "--samples",
            "10",
            "--sweep",
            "20",
            "--frames",
            "2",
        ],
        &[
            "metrics",
            "--from",
            "axis-angle:1,0,0,150",
            "--to",
            "axis-angle:1,0,0,-150",
        ],
    ];
    for (k, args) in runs.iter().enumerate() {
        let sub = format!("{d}/{k}");
        let mut full = args.to_vec();
        full.extend(["--size", "640x360", "--quiet", "--out", &sub]);
        run_ok(&full);
        let frames = if args[0] == "metrics" {
            1
        } else {
            args[args.len() - 1].parse().unwrap()
        };
        for i in 0..frames {
            let path = PathBuf::from(&sub).join(format!("frame_{i:04}.png"));
            let img = image::open(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
                .to_rgba8();
            assert_eq!(img.dimensions(), (640, 360));
            let distinct: std::collections::HashSet<[u8; 4]> = img.pixels().map(|p| p.0).collect();
            assert!(
                distinct.len() > 200,
                "{}: only {} colours",
                path.display(),
                distinct.len()
            );
        }
        assert!(PathBuf::from(&sub).join("manifest.json").exists());
    }
    // The metrics heat maps are in viridis: its dark purple end is on the image (at R1's
    // minimum of every map).
    let img = image::open(format!("{d}/2/frame_0000.png")).unwrap().to_rgba8();
    let purple = img
        .pixels()
        .filter(|p| p.0[0] < 90 && p.0[1] < 30 && p.0[2] > 60 && p.0[2] < 110)
        .count();
    assert!(purple > 10, "{purple} viridis-purple pixels");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The default heat-map plane contains log R1 and log R2 (issue 17): for two rotations about z,
/// a plane with z in it, not xy; `--plane` still chooses a coordinate plane.
#[test]
fn metrics_default_plane_contains_both_log_vectors_and_plane_overrides_it() {
    let logs = |from: &str, to: &str| -> [[f64; 3]; 2] {
        let degrees = |s: &str| -> [f64; 4] {
            let v: Vec<f64> = s
                .trim_start_matches("axis-angle:")
                .split(',')
                .map(|x| x.parse().unwrap())
                .collect();
            [v[0], v[1], v[2], v[3]]
        };
        [from, to].map(|s| {
            let [x, y, z, deg] = degrees(s);
            let n = (x * x + y * y + z * z).sqrt();
            // The principal log of an angle in (-180, 180): the axis times the signed angle.
            [x / n, y / n, z / n].map(|c| c * deg.to_radians())
        })
    };
    for (k, (from, to, plane, want_name)) in [
        ("axis-angle:0,0,1,179", "axis-angle:0,0,1,-179", None, "yz"),
        ("axis-angle:1,0,0,30", "axis-angle:0,1,1,100", None, "spanned"),
        ("axis-angle:1,2,3,40", "axis-angle:-2,1,0.5,120", None, "spanned"),
        ("axis-angle:1,1,1,60", "axis-angle:1,1,1,-20", None, "spanned"),
        ("axis-angle:0,0,1,179", "axis-angle:0,0,1,-179", Some("xy"), "xy"),
    ]
    .into_iter()
    .enumerate()
    {
        let dir = scratch(&format!("metrics-plane-{k}"));
        let d = dir.to_string_lossy().to_string();
        let mut args = vec![
            "metrics",
            "--from",
            from,
            "--to",
            to,
            "--data-only",
            "--quiet",
            "--out",
            &d,
        ];
        if let Some(p) = plane {
            args.extend(["--plane", p]);
        }
        run_ok(&args);
        let json = manifest(&dir);
        assert_eq!(json["slice_plane"], want_name, "{from} {to}");
        let axis = |k: &str| -> [f64; 3] {
            let a = json["plane"][k].as_array().unwrap();
            [0, 1, 2].map(|i| a[i].as_f64().unwrap())
        };
        let (u, v) = (axis("u"), axis("v"));
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        assert!(
            (dot(u, u) - 1.0).abs() < 1e-12 && (dot(v, v) - 1.0).abs() < 1e-12 && dot(u, v).abs() < 1e-12
        );
        if plane.is_none() {
            for w in logs(from, to) {
                let (a, b) = (dot(w, u), dot(w, v));
                let off = [0, 1, 2].map(|i| w[i] - a * u[i] - b * v[i]);
                assert!(
                    dot(off, off).sqrt() < 1e-9,
                    "{from} {to}: log vector {w:?} is off the plane {u:?} {v:?}"
                );
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
