//! `--video FILE`: the GIF and the animated PNG decoded back (frame count, delays, pixels against
//! the PNG frames of the same run), `--no-frames`, the manifest's `video` and `render` entries,
//! and bad input (an unknown extension, `--fps` out of range, an unwritable path) refused with
//! exit 2 and nothing half-written.

use crate::cli_support::{assert_refused, manifest, run_ok, scratch, so3anim};
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// The interp comparison at 320x180, `frames` frames, into `dir/interp`, with `extra` options.
fn interp_args(dir: &Path, frames: &str, extra: &[&str]) -> Vec<String> {
    // The method panels alone: the default views' ball needs more than 320x180.
    let mut args: Vec<String> = [
        "interp",
        "--views",
        "sphere",
        "--from",
        "euler:120,20,60",
        "--to",
        "euler:-100,-30,-120",
        "--frames",
        frames,
        "--size",
        "320x180",
        "--quiet",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.push(dir.join("interp").to_string_lossy().into_owned());
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

fn run(args: &[String]) -> std::process::Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    run_ok(&refs)
}

fn frame_png(dir: &Path, i: usize) -> RgbaImage {
    image::open(dir.join(format!("frame_{i:04}.png")))
        .expect("frame written")
        .into_rgba8()
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Per-channel absolute differences of two images of one size: (mean, 99th percentile, max).
fn differences(a: &RgbaImage, b: &RgbaImage) -> (f64, u8, u8) {
    assert_eq!(a.dimensions(), b.dimensions());
    let mut d: Vec<u8> = a
        .pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c])))
        .collect();
    let mean = d.iter().map(|&x| f64::from(x)).sum::<f64>() / d.len() as f64;
    d.sort_unstable();
    (mean, d[d.len() * 99 / 100], d[d.len() - 1])
}

/// Every frame of a GIF as RGBA and its delay in hundredths, and the loop count.
fn decode_gif(path: &Path) -> (Frames<u16>, gif::Repeat) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(path).expect("GIF written"))
        .expect("a GIF");
    let (w, h) = (u32::from(decoder.width()), u32::from(decoder.height()));
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().expect("a frame") {
        assert_eq!(
            (
                frame.left,
                frame.top,
                u32::from(frame.width),
                u32::from(frame.height)
            ),
            (0, 0, w, h),
            "every frame is whole"
        );
        let image = RgbaImage::from_raw(w, h, frame.buffer.to_vec()).expect("RGBA frame");
        frames.push((image, frame.delay));
    }
    (frames, decoder.repeat())
}

#[test]
fn a_gif_has_every_frame_the_delays_of_its_fps_and_pixels_close_to_the_frames() {
    let dir = scratch("video-gif");
    let gif_path = dir.join("talk").join("interp.gif");
    let out = run(&interp_args(&dir, "7", &["--video", gif_path.to_str().unwrap()]));
    assert!(out.stderr.is_empty(), "--quiet prints nothing");
    let (frames, repeat) = decode_gif(&gif_path);
    assert_eq!(repeat, gif::Repeat::Infinite);
    let delays: Vec<u16> = frames.iter().map(|f| f.1).collect();
    // 30 fps: frame i starts at round(100 i / 30) hundredths.
    assert_eq!(delays, [3, 4, 3, 3, 4, 3, 3]);
    let folder = dir.join("interp");
    for (i, (image, _)) in frames.iter().enumerate() {
        let (mean, p99, max) = differences(image, &frame_png(&folder, i));
        // NeuQuant's 256 colours (no dithering) on antialiased edges and text: measured on these
        // frames (lavapipe) mean 0.51 to 0.61 levels, 99th percentile 10 to 12, max 53 to 86.
        assert!(
            mean < 1.5 && p99 <= 20 && max <= 128,
            "frame {i}: mean {mean:.2}, p99 {p99}, max {max}"
        );
    }
    let m = manifest(&folder);
    let video = &m["video"];
    assert_eq!(video["file"], gif_path.to_str().unwrap());
    assert_eq!(video["format"], "gif");
    assert_eq!(video["fps"], 30);
    assert_eq!(video["frames"], 7);
    assert_eq!(video["delay_cycle_cs"], serde_json::json!([3, 4, 3]));
    assert!(video["codec"].as_str().unwrap().contains("NeuQuant"));
    let render = &m["render"];
    assert!(!render["adapter"].as_str().unwrap().is_empty(), "{render}");
    assert!(!render["backend"].as_str().unwrap().is_empty(), "{render}");
    assert!([1, 4].contains(&render["msaa"].as_u64().unwrap()), "{render}");
    assert_eq!(
        names(&dir.join("talk")),
        ["interp.gif"],
        "no temporary file stays"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An animation's frames, each with its delay (a GIF's hundredths, an APNG's fraction).
type Frames<D> = Vec<(RgbaImage, D)>;

/// Every frame of an APNG (each must be whole, blended over nothing) and its delay as a fraction,
/// with the loop count.
fn decode_apng(path: &Path) -> (Frames<(u16, u16)>, u32) {
    let file = std::io::BufReader::new(std::fs::File::open(path).expect("APNG written"));
    let mut decoder = png::Decoder::new(file);
    decoder.set_transformations(png::Transformations::ALPHA);
    let mut reader = decoder.read_info().expect("a PNG");
    let info = reader.info();
    let (w, h) = (info.width, info.height);
    let control = info.animation_control.expect("an animated PNG has acTL");
    let mut frames = Vec::new();
    let mut buffer = vec![0; reader.output_buffer_size().expect("fits in memory")];
    for _ in 0..control.num_frames {
        let output = reader.next_frame(&mut buffer).expect("a frame");
        let fctl = reader.info().frame_control.expect("every frame has fcTL");
        assert_eq!(
            (fctl.x_offset, fctl.y_offset, fctl.width, fctl.height),
            (0, 0, w, h)
        );
        assert_eq!(fctl.blend_op, png::BlendOp::Source);
        assert_eq!(output.color_type, png::ColorType::Rgba, "expanded to RGBA");
        let image = RgbaImage::from_raw(w, h, buffer[..output.buffer_size()].to_vec()).unwrap();
        frames.push((image, (fctl.delay_num, fctl.delay_den)));
    }
    (frames, control.num_plays)
}

#[test]
fn an_animated_png_holds_every_frame_exactly_at_one_over_fps() {
    let dir = scratch("video-apng");
    for (name, fps) in [("a.apng", "30"), ("b.png", "12")] {
        let path = dir.join(name);
        run(&interp_args(
            &dir,
            "5",
            &["--video", path.to_str().unwrap(), "--fps", fps],
        ));
        let (frames, plays) = decode_apng(&path);
        assert_eq!(plays, 0, "loops forever");
        assert_eq!(frames.len(), 5);
        let folder = dir.join("interp");
        for (i, (image, delay)) in frames.iter().enumerate() {
            assert_eq!(*delay, (1, fps.parse().unwrap()), "{name} frame {i}");
            assert!(
                *image == frame_png(&folder, i),
                "{name} frame {i} is not the PNG frame"
            );
        }
        let m = manifest(&folder);
        assert_eq!(m["video"]["format"], "apng");
        assert_eq!(m["video"]["fps"], fps.parse::<u64>().unwrap());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_frames_writes_the_video_the_contact_sheet_and_the_manifest() {
    let dir = scratch("video-no-frames");
    let path = dir.join("only.apng");
    // A run with frames first: --no-frames then removes them, as the manifest says.
    run(&interp_args(&dir, "3", &[]));
    assert!(dir.join("interp").join("frame_0002.png").exists());
    run(&interp_args(
        &dir,
        "3",
        &["--video", path.to_str().unwrap(), "--no-frames"],
    ));
    assert_eq!(names(&dir.join("interp")), ["contact_sheet.png", "manifest.json"]);
    assert_eq!(
        manifest(&dir.join("interp"))["files"],
        serde_json::json!(["contact_sheet.png"])
    );
    assert_eq!(decode_apng(&path).0.len(), 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_video_options_are_refused_before_anything_is_written() {
    let dir = scratch("video-refused");
    std::fs::create_dir_all(&dir).unwrap();
    let blocker = dir.join("plain-file");
    std::fs::write(&blocker, b"not a folder").unwrap();
    let inside_file = blocker.join("clip.gif");
    let cases: [(&[&str], &str); 7] = [
        (
            &["--video", "clip.avi"],
            "no video format with the extension .avi",
        ),
        (&["--video", "clip"], "no extension"),
        (
            &["--video", "clip.gif", "--fps", "0"],
            "--fps 0: give a frame rate from 1 to 240",
        ),
        (&["--video", "clip.apng", "--fps", "-3"], "--fps -3"),
        (
            &["--video", "clip.gif", "--fps", "60"],
            "give --fps 50 or less for a GIF",
        ),
        (&["--no-frames"], "give --video FILE too"),
        (&["--video", "clip.gif", "--data-only"], "drop --video"),
    ];
    for (extra, expect) in cases {
        let args = interp_args(&dir, "3", extra);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&so3anim(&refs), &refs, expect);
    }
    // An unwritable path fails when the video is opened, before the first frame is written.
    let args = interp_args(&dir, "3", &["--video", inside_file.to_str().unwrap()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_refused(&so3anim(&refs), &refs, "cannot create the folder");
    assert_eq!(
        names(&dir),
        ["plain-file"],
        "nothing half-written, no animation folder"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_video_path_that_is_a_folder_is_refused_and_an_old_video_stays() {
    let dir = scratch("video-folder");
    let folder_path = dir.join("clips.gif");
    std::fs::create_dir_all(&folder_path).unwrap();
    let args = interp_args(&dir, "2", &["--video", folder_path.to_str().unwrap()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_refused(&so3anim(&refs), &refs, "that is a folder");
    assert_eq!(names(&dir), ["clips.gif"]);
    // A refused run leaves an earlier video as it was.
    let old: PathBuf = dir.join("old.gif");
    run(&interp_args(&dir, "2", &["--video", old.to_str().unwrap()]));
    let before = std::fs::read(&old).unwrap();
    let args = interp_args(&dir, "2", &["--video", old.to_str().unwrap(), "--fps", "51"]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_refused(&so3anim(&refs), &refs, "--fps 51");
    assert_eq!(std::fs::read(&old).unwrap(), before);
    let _ = std::fs::remove_dir_all(&dir);
}
