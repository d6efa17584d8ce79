//! `--still V1,V2,...`: `DIR/still.png`, one row per method or solver and one column per value;
//! each cell is exactly the mode's frame of that one method at that value, and bad values are
//! refused before anything is written.

use crate::cli_support::{assert_refused, manifest, run_ok, scratch, so3anim};
use so3anim::draw::still;

/// The words of `command`, then `out`.
fn words<'a>(command: &'a str, out: &'a str) -> Vec<&'a str> {
    command.split_whitespace().chain([out]).collect()
}

const FROM: &str = "euler:120,20,60";
const TO: &str = "euler:-100,-30,-120";

fn interp_args<'a>(dir: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "interp", "--from", FROM, "--to", TO, "--frames", "3", "--size", "640x360", "--quiet", "--msaa", "1",
        "--out", dir,
    ];
    args.extend_from_slice(extra);
    args
}

#[test]
fn an_interp_still_has_a_cell_per_method_and_lambda_each_the_methods_own_frame() {
    let dir = scratch("still-interp");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&interp_args(
        &d,
        &[
            "--methods",
            "slerp,matrix",
            "--still",
            "0,0.5,1",
            "--still-size",
            "1500x900",
        ],
    ));
    let m = manifest(&dir);
    assert!(
        m["files"].as_array().unwrap().iter().any(|f| f == "still.png"),
        "still.png is listed: {}",
        m["files"]
    );
    let figure = image::open(dir.join("still.png")).unwrap().to_rgba8();
    assert_eq!(figure.dimensions(), (1500, 900));
    // The matrix method's row at lambda = 0.5: the same pixels as that method's own comparison
    // frame at the cell's size (frame 1 of 3 is lambda = 0.5).
    let layout = still::layout(2, 3, 1500, 900);
    let cell = layout.cells[1][1];
    let (cw, ch) = (cell.w as u32, cell.h as u32);
    let alone = scratch("still-interp-alone");
    let a = alone.to_string_lossy().into_owned();
    let size = format!("{cw}x{ch}");
    run_ok(&[
        "interp",
        "--from",
        FROM,
        "--to",
        TO,
        "--methods",
        "matrix",
        "--frames",
        "3",
        "--size",
        &size,
        "--quiet",
        "--msaa",
        "1",
        "--out",
        &a,
    ]);
    let frame = image::open(alone.join("frame_0001.png")).unwrap().to_rgba8();
    let crop = image::imageops::crop_imm(&figure, cell.x as u32, cell.y as u32, cw, ch).to_image();
    let differing = (frame.pixels().zip(crop.pixels()))
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(x, y)| x.abs_diff(y) > 2))
        .count();
    assert!(
        differing * 1000 <= (cw * ch) as usize,
        "{differing} of {} pixels differ between the cell and the frame",
        cw * ch
    );
    // The cell of another lambda differs from it (the frames move).
    let other = image::imageops::crop_imm(&figure, layout.cells[1][0].x as u32, cell.y as u32, cw, ch);
    assert_ne!(other.to_image(), crop, "lambda 0 and 0.5 look alike");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&alone);
}

#[test]
fn ik_and_mean_stills_are_written_at_the_default_size() {
    let dir = scratch("still-ik");
    let d = dir.to_string_lossy().into_owned();
    let ik = "ik --bones 1,0.8,0.6 --target 1,1,0.5 --solver newton,ccd --size 640x360 --quiet \
              --msaa 1 --still 0,1,3 --out";
    run_ok(&words(ik, &d));
    let figure = image::open(dir.join("still.png")).unwrap();
    // Three cells of at least 400 px tall (or larger where the layout needs it) and the label
    // column; two rows and the heading band.
    let sizes: Vec<(u32, u32)> = (so3anim::app::still::default_scales(360).iter())
        .map(|&k| so3anim::app::still::default_size(2, 3, 640, 360, k))
        .collect();
    assert!(sizes.contains(&(figure.width(), figure.height())), "{sizes:?}");
    let mean = scratch("still-mean");
    let md = mean.to_string_lossy().into_owned();
    let mean_args = "mean --truth euler:30,-20,45 --samples 20 --noise 10 --seed 3 --frames 6 \
                     --size 640x360 --quiet --msaa 1 --still 0,2 --out";
    run_ok(&words(mean_args, &md));
    assert!(mean.join("still.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&mean);
}

#[test]
fn bad_still_values_are_refused_before_anything_is_written() {
    let cases: [(&[&str], &str); 7] = [
        (&["--still", "0,1.5"], "give values of lambda from 0 to 1"),
        (&["--still", "0,x"], "is not a finite number"),
        (&["--still", "-0.1"], "from 0 to 1"),
        (&["--still-size", "800x600"], "give --still V1,V2,... too"),
        (
            &["--still", "0,1", "--still-size", "200x120"],
            "give a larger --still-size",
        ),
        (&["--still", "0,1", "--still-size", "0x60"], "--still-size"),
        (
            &["--still", "0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,0.95,0.99,1"],
            "give 1 to 12",
        ),
    ];
    for (k, (extra, expect)) in cases.iter().enumerate() {
        let dir = scratch(&format!("still-bad-{k}"));
        let d = dir.to_string_lossy().into_owned();
        let args = interp_args(&d, extra);
        assert_refused(&so3anim(&args), &args, expect);
        assert!(!dir.exists(), "{args:?} left {}", dir.display());
    }
    let dir = scratch("still-bad-ik");
    let d = dir.to_string_lossy().into_owned();
    for (values, expect) in [
        ("0,9999", "give iterations, whole numbers from 0 to"),
        ("0.5", "whole numbers"),
    ] {
        let ik = format!("ik --bones 1,0.8,0.6 --target 1,1,0.5 --still {values} --out");
        let args = words(&ik, &d);
        assert_refused(&so3anim(&args), &args, expect);
    }
    for command in [
        vec!["gimbal", "--from", "euler:0,0,0", "--to", "euler:0,90,0"],
        vec!["metrics", "--from", "euler:0,0,0", "--to", "euler:0,90,0"],
        vec!["gallery"],
    ] {
        let mut args = command.clone();
        args.extend(["--still", "0", "--out", &d]);
        assert_refused(
            &so3anim(&args),
            &args,
            "it belongs to interp, winding, ik and mean",
        );
    }
    assert!(!dir.exists());
}
