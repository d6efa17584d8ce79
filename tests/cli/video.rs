//! `--video FILE`: the GIF and the animated PNG decoded back (frame count, delays, pixels against
//! the PNG frames of the same run), `--no-frames`, the manifest's `video` and `render` entries,
//! and bad input (an unknown extension, `--fps` out of range, an unwritable path) refused with
//! exit 2 and nothing half-written.

use crate::cli_support::{assert_refused, manifest, run_ok, scratch, so3anim};
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// The interp comparison at 320x180, `frames` frames, into `dir/interp`, with `extra` options.
pub(crate) fn interp_args(dir: &Path, frames: &str, extra: &[&str]) -> Vec<String> {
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

pub(crate) fn run(args: &[String]) -> std::process::Output {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    run_ok(&refs)
}

pub(crate) fn frame_png(dir: &Path, i: usize) -> RgbaImage {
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
pub(crate) fn decode_gif(path: &Path) -> (Frames<u16>, gif::Repeat) {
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
    let aa = render["antialiasing"].as_str().unwrap();
    assert!(
        ["3d-edges 4x coverage, overlay 1x", "whole frame 4x"].contains(&aa),
        "antialiased by default: {render}"
    );
    assert_eq!(
        names(&dir.join("talk")),
        ["interp.gif"],
        "no temporary file stays"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An animation's frames, each with its delay (a GIF's hundredths, an APNG's fraction).
pub(crate) type Frames<D> = Vec<(RgbaImage, D)>;

/// Every frame of an APNG (each must be whole, blended over nothing) and its delay as a fraction,
/// with the loop count.
pub(crate) fn decode_apng(path: &Path) -> (Frames<(u16, u16)>, u32) {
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
    let cases: [(&[&str], &str); 10] = [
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
        (
            &["--video", "clip.gif", "--video-quality", "high"],
            "only an .mp4 has a bitrate",
        ),
        (
            &["--video", "clip.mp4", "--video-quality", "best"],
            "give low, medium, high, or a bitrate",
        ),
        (&["--video-quality", "8M"], "give --video too"),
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

/// The boxes in `data` (one level of an MP4): each box's type and its payload.
fn mp4_boxes(data: &[u8]) -> Vec<([u8; 4], &[u8])> {
    let mut boxes = Vec::new();
    let mut i = 0;
    while i + 8 <= data.len() {
        let size32 = u32::from_be_bytes(data[i..i + 4].try_into().unwrap()) as usize;
        let kind: [u8; 4] = data[i + 4..i + 8].try_into().unwrap();
        let (header, size) = match size32 {
            0 => (8, data.len() - i),
            1 => (
                16,
                u64::from_be_bytes(data[i + 8..i + 16].try_into().unwrap()) as usize,
            ),
            n => (8, n),
        };
        assert!(
            size >= header && i + size <= data.len(),
            "box {:?} overruns",
            kind
        );
        boxes.push((kind, &data[i + header..i + size]));
        i += size;
    }
    assert_eq!(i, data.len(), "trailing bytes after the boxes");
    boxes
}

/// The payload of the first box at `path` (box types from the outside in) below `data`.
fn mp4_box<'a>(data: &'a [u8], path: &[&str]) -> &'a [u8] {
    path.iter().fold(data, |inside, kind| {
        mp4_boxes(inside)
            .into_iter()
            .find(|(k, _)| k == kind.as_bytes())
            .unwrap_or_else(|| panic!("no {kind} box in {path:?}"))
            .1
    })
}

fn be32(data: &[u8], at: usize) -> u32 {
    u32::from_be_bytes(data[at..at + 4].try_into().unwrap())
}

fn be16(data: &[u8], at: usize) -> u16 {
    u16::from_be_bytes(data[at..at + 2].try_into().unwrap())
}

/// What the MP4 test reads back from the file.
struct Mp4Facts {
    top_level: Vec<String>,
    handler: String,
    width: u16,
    height: u16,
    profile_idc: u8,
    timescale: u32,
    duration: u32,
    sync_samples: Vec<u32>,
    /// Every sample as Annex B (start codes), the first one led by the SPS and PPS.
    samples: Vec<Vec<u8>>,
}

/// Parses an MP4 with one H.264 track: the box order, the `avc1` entry and its `avcC`, the
/// timing, and every sample through the sample tables (stsz, stsc, stco).
fn read_mp4(data: &[u8]) -> Mp4Facts {
    let top_level = mp4_boxes(data)
        .iter()
        .map(|(k, _)| String::from_utf8_lossy(k).into_owned())
        .collect();
    let moov = mp4_box(data, &["moov"]);
    let mdia = mp4_box(moov, &["trak", "mdia"]);
    let mdhd = mp4_box(mdia, &["mdhd"]);
    assert_eq!(mdhd[0], 0, "mdhd version 0");
    let (timescale, duration) = (be32(mdhd, 12), be32(mdhd, 16));
    let handler = String::from_utf8_lossy(&mp4_box(mdia, &["hdlr"])[8..12]).into_owned();
    let stbl = mp4_box(mdia, &["minf", "stbl"]);
    let stsd = mp4_box(stbl, &["stsd"]);
    assert_eq!(be32(stsd, 4), 1, "one sample description");
    let entries = mp4_boxes(&stsd[8..]);
    assert_eq!(&entries[0].0, b"avc1", "the sample entry is H.264 (avc1)");
    let avc1 = entries[0].1;
    let (width, height) = (be16(avc1, 24), be16(avc1, 26));
    let avcc = mp4_box(&avc1[78..], &["avcC"]);
    let profile_idc = avcc[1];
    let nal_length = usize::from(avcc[4] & 3) + 1;
    assert_eq!(avcc[5] & 31, 1, "one SPS");
    let sps_len = usize::from(be16(avcc, 6));
    let sps = &avcc[8..8 + sps_len];
    assert_eq!(avcc[8 + sps_len], 1, "one PPS");
    let pps_len = usize::from(be16(avcc, 9 + sps_len));
    let pps = &avcc[11 + sps_len..11 + sps_len + pps_len];
    // Sample sizes, chunk offsets, and how many samples each chunk holds.
    let stsz = mp4_box(stbl, &["stsz"]);
    assert_eq!(be32(stsz, 4), 0, "samples of varying size");
    let sizes: Vec<usize> = (0..be32(stsz, 8) as usize)
        .map(|i| be32(stsz, 12 + 4 * i) as usize)
        .collect();
    let stco = mp4_box(stbl, &["stco"]);
    let offsets: Vec<usize> = (0..be32(stco, 4) as usize)
        .map(|i| be32(stco, 8 + 4 * i) as usize)
        .collect();
    let stsc = mp4_box(stbl, &["stsc"]);
    let runs: Vec<(usize, usize)> = (0..be32(stsc, 4) as usize)
        .map(|i| (be32(stsc, 8 + 12 * i) as usize, be32(stsc, 12 + 12 * i) as usize))
        .collect();
    let stss = mp4_box(stbl, &["stss"]);
    let sync_samples = (0..be32(stss, 4) as usize)
        .map(|i| be32(stss, 8 + 4 * i))
        .collect();
    let mut samples = Vec::new();
    let mut sample = 0;
    for (chunk, &offset) in offsets.iter().enumerate() {
        // The run that covers this chunk (chunks are numbered from 1).
        let per_chunk = runs
            .iter()
            .rev()
            .find(|(first, _)| *first <= chunk + 1)
            .expect("stsc covers it")
            .1;
        let mut at = offset;
        for _ in 0..per_chunk {
            let bytes = &data[at..at + sizes[sample]];
            let mut annex_b = Vec::new();
            if sample == 0 {
                for nal in [sps, pps] {
                    annex_b.extend_from_slice(&[0, 0, 0, 1]);
                    annex_b.extend_from_slice(nal);
                }
            }
            let mut i = 0;
            while i < bytes.len() {
                let n = bytes[i..i + nal_length]
                    .iter()
                    .fold(0usize, |n, &b| n << 8 | usize::from(b));
                annex_b.extend_from_slice(&[0, 0, 0, 1]);
                annex_b.extend_from_slice(&bytes[i + nal_length..i + nal_length + n]);
                i += nal_length + n;
            }
            samples.push(annex_b);
            at += sizes[sample];
            sample += 1;
        }
    }
    assert_eq!(sample, sizes.len(), "the chunks hold every sample");
    Mp4Facts {
        top_level,
        handler,
        width,
        height,
        profile_idc,
        timescale,
        duration,
        sync_samples,
        samples,
    }
}

/// A decoded 4:2:0 picture back to RGB with the inverse of BT.709 limited range (the matrix the
/// encoder declares), written here from the standard's coefficients.
fn bt709_to_rgb(y: &[u8], u: &[u8], v: &[u8], strides: (usize, usize, usize), w: u32, h: u32) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, yy| {
        let (x, yy) = (x as usize, yy as usize);
        let luma = (f64::from(y[yy * strides.0 + x]) - 16.0) * 255.0 / 219.0;
        let cb = (f64::from(u[yy / 2 * strides.1 + x / 2]) - 128.0) * 255.0 / 224.0;
        let cr = (f64::from(v[yy / 2 * strides.2 + x / 2]) - 128.0) * 255.0 / 224.0;
        let r = luma + 1.5748 * cr;
        let b = luma + 1.8556 * cb;
        let g = (luma - 0.2126 * r - 0.0722 * b) / 0.7152;
        let c = |v: f64| v.round().clamp(0.0, 255.0) as u8;
        image::Rgba([c(r), c(g), c(b), 255])
    })
}

#[test]
fn an_mp4_is_fast_start_h264_yuv420p_with_every_frame_close_to_the_pngs() {
    use openh264::formats::YUVSource;
    let dir = scratch("video-mp4");
    let path = dir.join("clip.mp4");
    let out = run(&interp_args(
        &dir,
        "9",
        &["--video", path.to_str().unwrap(), "--fps", "24"],
    ));
    // --quiet is quiet: OpenH264's warning at initialisation (no frame skipping) is silenced.
    assert_eq!(crate::cli_support::text(&out.stderr), "", "stderr under --quiet");
    let data = std::fs::read(&path).unwrap();
    let mp4 = read_mp4(&data);
    let moov = mp4
        .top_level
        .iter()
        .position(|k| k == "moov")
        .expect("a moov box");
    let mdat = mp4
        .top_level
        .iter()
        .position(|k| k == "mdat")
        .expect("an mdat box");
    assert_eq!(mp4.top_level[0], "ftyp");
    assert!(moov < mdat, "fast start: moov before mdat, {:?}", mp4.top_level);
    assert_eq!(mp4.handler, "vide");
    assert_eq!((mp4.width, mp4.height), (320, 180));
    // Constrained Baseline (66) or Main (77): no chroma_format_idc in the SPS, so 4:2:0.
    assert!([66, 77].contains(&mp4.profile_idc), "profile {}", mp4.profile_idc);
    assert_eq!(mp4.samples.len(), 9, "one sample per frame");
    assert_eq!(f64::from(mp4.duration) / f64::from(mp4.timescale), 9.0 / 24.0);
    assert_eq!(mp4.sync_samples[0], 1, "the first frame is a seek point");
    let folder = dir.join("interp");
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let mut decoded = 0;
    for (i, sample) in mp4.samples.iter().enumerate() {
        let picture = decoder
            .decode(sample)
            .unwrap()
            .expect("every sample is a picture");
        assert_eq!(picture.dimensions(), (320, 180));
        assert_eq!(
            picture.dimensions_uv(),
            (160, 90),
            "4:2:0: chroma at half size both ways"
        );
        let rgb = bt709_to_rgb(picture.y(), picture.u(), picture.v(), picture.strides(), 320, 180);
        let (mean, p99, max) = differences(&rgb, &frame_png(&folder, i));
        // At the default 0.14 bits per pixel, on 320x180 frames full of small text and thin
        // lines: measured mean 3.4 to 4.1 levels, 99th percentile 32 to 41.
        assert!(
            mean < 6.0 && p99 <= 64,
            "frame {i}: mean {mean:.2}, p99 {p99}, max {max}"
        );
        decoded += 1;
    }
    assert_eq!(decoded, 9);
    let m = manifest(&folder);
    let video = &m["video"];
    assert_eq!(video["format"], "mp4");
    assert_eq!(video["fps"], 24);
    assert!(video["codec"].as_str().unwrap().contains("yuv420p"));
    // high: 0.14 bits per pixel and frame.
    assert_eq!(video["bitrate_bps"], (0.14f64 * 320.0 * 180.0 * 24.0) as u64);
    assert!(video.get("padded").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_odd_size_is_padded_to_even_and_the_quality_sets_the_bitrate() {
    let dir = scratch("video-mp4-odd");
    let path = dir.join("odd.mp4");
    let mut args = interp_args(
        &dir,
        "2",
        &["--video", path.to_str().unwrap(), "--video-quality", "3M"],
    );
    let size = args.iter().position(|a| a == "320x180").unwrap();
    args[size] = "321x181".into();
    run(&args);
    let mp4 = read_mp4(&std::fs::read(&path).unwrap());
    assert_eq!((mp4.width, mp4.height), (322, 182));
    let video = &manifest(&dir.join("interp"))["video"];
    assert_eq!(video["padded"], true);
    assert_eq!(
        (video["width"].as_u64(), video["height"].as_u64()),
        (Some(322), Some(182))
    );
    assert_eq!(video["bitrate_bps"], 3_000_000);
    // At 3 Mbit/s (1.7 bits per pixel) what is left is 4:2:0's chroma on coloured edges: the
    // colour conversion round trip must be close (the padding is cropped off here).
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let picture = decoder.decode(&mp4.samples[0]).unwrap().expect("a picture");
    use openh264::formats::YUVSource;
    let rgb = bt709_to_rgb(picture.y(), picture.u(), picture.v(), picture.strides(), 321, 181);
    let (mean, p99, max) = differences(&rgb, &frame_png(&dir.join("interp"), 0));
    // Measured: mean 2.1 levels, 99th percentile 28 (coloured text and lines at half chroma).
    assert!(mean < 3.0, "mean {mean:.2}, p99 {p99}, max {max}");
    let _ = std::fs::remove_dir_all(&dir);
}
