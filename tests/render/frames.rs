//! The frame writer and the contact sheet, on real files in a scratch folder; the animation
//! writer and its sinks on a real adapter (lavapipe where there is no GPU).

use image::{Rgba, RgbaImage};
use so3anim::Error;
use so3anim::draw::DrawList;
use so3anim::draw::animation::{Animation, Manifest};
use so3anim::output::contact_sheet::{self, ContactSheetBuilder, GAP, GAP_COLOR};
use so3anim::output::player::PLAYER_FILE;
use so3anim::output::png::{FrameWriter, PngSettings, encode_png_with, frame_path, read_rgba};
use so3anim::output::sink::{FrameSink, Sequence};
use so3anim::output::writer::AnimationWriter;
use so3anim::output::{CONTACT_SHEET_FILE, MANIFEST_FILE, write_atomic};
use so3anim::render::{Renderer, RendererOptions};
use std::cell::RefCell;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;
use std::time::Instant;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("so3anim-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A frame of uniform colour `c` (with frame-specific content in the first pixel row).
fn solid(w: u32, h: u32, c: [u8; 3], index: usize) -> RgbaImage {
    let mut img = RgbaImage::from_pixel(w, h, Rgba([c[0], c[1], c[2], 255]));
    for x in 0..w {
        img.put_pixel(x, 0, Rgba([(index * 7 + x as usize) as u8, 0, 0, 255]));
    }
    img
}

/// Something that looks like a rendered frame: a light background, five panels each with a shaded
/// disc (smooth gradients, like lit spheres), antialiased diagonal bands and a darker plot strip.
fn synthetic_frame(w: u32, h: u32, phase: f32) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, y| {
        let (xf, yf) = (x as f32, y as f32);
        let panel_w = w as f32 / 5.0;
        let panel = (xf / panel_w).floor();
        let (cx, cy) = ((panel + 0.5) * panel_w, h as f32 * 0.35);
        let r = panel_w * 0.3;
        let d = ((xf - cx).powi(2) + (yf - cy).powi(2)).sqrt();
        let mut c = [242.0f32, 244.0, 247.0];
        if d < r {
            let shade = 1.0 - 0.6 * (d / r).powi(2) + 0.1 * (phase + panel).sin();
            c = [200.0 * shade, 80.0 + 60.0 * shade, 60.0 + 40.0 * panel];
        }
        let band = ((xf + yf * 0.5 + phase * 40.0) / 9.0).sin();
        if band > 0.92 {
            let a = ((band - 0.92) / 0.08).min(1.0);
            c = [
                c[0] * (1.0 - a) + 20.0 * a,
                c[1] * (1.0 - a) + 90.0 * a,
                c[2] * (1.0 - a) + 200.0 * a,
            ];
        }
        if yf > h as f32 * 0.72 {
            c = [255.0, 255.0, 255.0];
            let curve = h as f32 * 0.86 + 30.0 * ((xf / 60.0) + phase).sin();
            let dist = (yf - curve).abs();
            if dist < 2.5 {
                let a = (2.5 - dist).min(1.0);
                c = [
                    255.0 * (1.0 - a),
                    255.0 * (1.0 - a) + 120.0 * a,
                    255.0 * (1.0 - a),
                ];
            }
        }
        Rgba([
            c[0].clamp(0.0, 255.0) as u8,
            c[1].clamp(0.0, 255.0) as u8,
            c[2].clamp(0.0, 255.0) as u8,
            255,
        ])
    })
}

#[test]
fn writer_writes_every_frame_in_order_and_leaves_no_temporary_files() {
    let dir = scratch("writer");
    let writer = FrameWriter::new(&dir, 3).unwrap();
    let frames: Vec<RgbaImage> = (0..10)
        .map(|i| solid(17, 9, [i as u8 * 20, 100, 200], i))
        .collect();
    // Submit out of order: the paths still come back by index.
    for i in (0..10).rev() {
        writer.submit(i, frames[i].clone()).unwrap();
    }
    let paths = writer.finish().unwrap();
    assert_eq!(paths, (0..10).map(|i| frame_path(&dir, i)).collect::<Vec<_>>());
    for (i, path) in paths.iter().enumerate() {
        assert_eq!(read_rgba(path).unwrap(), frames[i], "frame {i}");
    }
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 10, "{names:?}");
    assert!(
        names
            .iter()
            .all(|n| n.starts_with("frame_") && n.ends_with(".png")),
        "{names:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn duplicate_frames_and_zero_threads_are_input_errors() {
    let dir = scratch("dup");
    assert_eq!(FrameWriter::new(&dir, 0).err().unwrap().exit_code(), 2);
    let writer = FrameWriter::new(&dir, 1).unwrap();
    writer.submit(4, solid(2, 2, [1, 2, 3], 4)).unwrap();
    let err = writer.submit(4, solid(2, 2, [1, 2, 3], 4)).unwrap_err();
    assert!(err.to_string().contains("submitted twice"), "{err}");
    assert_eq!(writer.finish().unwrap().len(), 1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unwritable_folder_fails_up_front_naming_the_path() {
    let dir = scratch("unwritable");
    std::fs::create_dir_all(&dir).unwrap();
    let blocker = dir.join("a_file");
    std::fs::write(&blocker, b"not a folder").unwrap();
    let err = FrameWriter::new(&blocker.join("frames"), 2).err().unwrap();
    assert_eq!(err.exit_code(), 2);
    let msg = err.to_string();
    assert!(msg.contains("a_file") && msg.contains("--out"), "{msg}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failed_write_is_reported_by_finish_and_later_submits() {
    let dir = scratch("failing");
    let writer = FrameWriter::new(&dir, 2).unwrap();
    // A folder where frame 3 should go: its rename cannot replace a folder.
    std::fs::create_dir_all(frame_path(&dir, 3)).unwrap();
    let mut submit_error = None;
    for i in 0..40 {
        if let Err(e) = writer.submit(i, solid(8, 8, [9, 9, 9], i)) {
            submit_error = Some(e);
            break;
        }
    }
    let err = writer.finish().unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("frame_0003.png"), "{err}");
    if let Some(e) = submit_error {
        assert!(e.to_string().contains("earlier failure"), "{e}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn contact_sheet_streams_the_chosen_frames_into_a_grid() {
    let frame_count = 30;
    let mut builder = ContactSheetBuilder::new(frame_count, 6, 3, 40).unwrap();
    assert_eq!(builder.kept_indices(), &[0, 6, 12, 17, 23, 29]);
    for i in 0..frame_count {
        assert_eq!(builder.wants(i), builder.kept_indices().contains(&i));
        builder.offer(i, &solid(80, 40, [(i * 8) as u8, 50, 50], i));
    }
    let sheet = builder.finish().unwrap();
    // 3 columns x 2 rows of 40x20 cells with 4-pixel gaps.
    assert_eq!(sheet.dimensions(), (GAP + 3 * (40 + GAP), GAP + 2 * (20 + GAP)));
    assert_eq!(*sheet.get_pixel(1, 1), GAP_COLOR);
    // The centre of the fifth cell (row 1, column 1) shows frame 23's colour.
    let (x, y) = (GAP + (40 + GAP) + 20, GAP + (20 + GAP) + 10);
    assert_eq!(sheet.get_pixel(x, y).0, [(23 * 8) as u8, 50, 50, 255]);

    let mut incomplete = ContactSheetBuilder::new(5, 12, 4, 10).unwrap();
    incomplete.offer(0, &solid(10, 10, [0, 0, 0], 0));
    let err = incomplete.finish().unwrap_err();
    assert!(err.to_string().contains("[1, 2, 3, 4]"), "{err}");
    assert!(contact_sheet::contact_sheet(&[], 4, 100).is_err());
}

#[test]
fn contact_sheet_from_files_matches_the_in_memory_one() {
    let dir = scratch("sheet-files");
    let writer = FrameWriter::new(&dir, 2).unwrap();
    let frames: Vec<RgbaImage> = (0..5).map(|i| synthetic_frame(64, 36, i as f32)).collect();
    for (i, f) in frames.iter().enumerate() {
        writer.submit(i, f.clone()).unwrap();
    }
    let paths = writer.finish().unwrap();
    let mut builder = ContactSheetBuilder::new(5, 12, 2, 32).unwrap();
    for (i, f) in frames.iter().enumerate() {
        builder.offer(i, f);
    }
    let sheet_path = builder.write_into(&dir).unwrap();
    assert_eq!(sheet_path, dir.join("contact_sheet.png"));
    let from_files = contact_sheet::contact_sheet_from_paths(&paths, 2, 32).unwrap();
    let in_memory = contact_sheet::contact_sheet(&frames, 2, 32).unwrap();
    assert_eq!(from_files, in_memory);
    assert_eq!(read_rgba(&sheet_path).unwrap(), in_memory);
    assert_eq!(
        in_memory.dimensions(),
        (GAP + 2 * (32 + GAP), GAP + 3 * (18 + GAP))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A test animation of `frames` flat frames of `size`: frame i is filled with grey level
/// 20 (i + 1) / 255, so its pixels say which frame it is. `size_changes_at` draws that frame at
/// another size; `draw_fails_at` refuses to draw that frame; `value` goes into the manifest.
struct Flat {
    frames: usize,
    size: (u32, u32),
    size_changes_at: Option<usize>,
    draw_fails_at: Option<usize>,
    value: f64,
}

impl Flat {
    fn new(frames: usize) -> Self {
        Flat {
            frames,
            size: (64, 48),
            size_changes_at: None,
            draw_fails_at: None,
            value: 0.5,
        }
    }
}

#[derive(serde::Serialize)]
struct FlatManifest {
    mode: &'static str,
    frames: usize,
    value: f64,
}

impl Animation for Flat {
    fn name(&self) -> &'static str {
        "flat"
    }
    fn frame_count(&self) -> usize {
        self.frames
    }
    fn manifest(&self) -> Manifest<'_> {
        Box::new(FlatManifest {
            mode: "flat",
            frames: self.frames,
            value: self.value,
        })
    }
    fn draw(&self, index: usize) -> so3anim::Result<DrawList> {
        if self.draw_fails_at == Some(index) {
            return Err(Error::input(format!("frame {index} does not fit")));
        }
        let (w, h) = match self.size_changes_at {
            Some(k) if k == index => (self.size.0 + 8, self.size.1),
            _ => self.size,
        };
        let grey = 20.0 * (index + 1) as f32 / 255.0;
        Ok(DrawList::new(w, h, [grey, grey, grey, 1.0]))
    }
}

/// What a [`Recorder`] saw, in call order.
#[derive(Default, Debug)]
struct Log {
    /// (dir, name, width, height, frame count) of every begin.
    begins: Vec<(PathBuf, String, u32, u32, usize)>,
    /// (index, pixel (0, 0)) of every frame.
    frames: Vec<(usize, [u8; 4])>,
    /// For every finish: whether manifest.json existed at that moment.
    finishes: Vec<bool>,
}

/// A sink that records its calls, writes `recorded.txt` (atomically, the frame count) at finish,
/// and fails at frame `fail_at` or at finish when asked.
struct Recorder {
    log: Rc<RefCell<Log>>,
    dir: PathBuf,
    fail_at: Option<usize>,
    fail_finish: bool,
}

impl Recorder {
    fn new(log: &Rc<RefCell<Log>>) -> Self {
        Recorder {
            log: Rc::clone(log),
            dir: PathBuf::new(),
            fail_at: None,
            fail_finish: false,
        }
    }
}

impl FrameSink for Recorder {
    fn begin(&mut self, s: &Sequence) -> so3anim::Result<()> {
        self.dir = s.dir.to_path_buf();
        let entry = (
            s.dir.to_path_buf(),
            s.name.to_string(),
            s.width,
            s.height,
            s.frame_count,
        );
        self.log.borrow_mut().begins.push(entry);
        Ok(())
    }
    fn frame(&mut self, index: usize, image: &Arc<RgbaImage>) -> so3anim::Result<()> {
        if self.fail_at == Some(index) {
            return Err(Error::env(format!("the recorder fails at frame {index}")));
        }
        self.log
            .borrow_mut()
            .frames
            .push((index, image.get_pixel(0, 0).0));
        Ok(())
    }
    fn finish(&mut self, dir: &Path) -> so3anim::Result<Vec<PathBuf>> {
        let manifest_exists = dir.join(MANIFEST_FILE).exists();
        self.log.borrow_mut().finishes.push(manifest_exists);
        if self.fail_finish {
            return Err(Error::env("the recorder fails at finish"));
        }
        assert_eq!(dir, self.dir, "finish names the folder begin named");
        let path = dir.join("recorded.txt");
        let count = self.log.borrow().frames.len();
        write_atomic(&path, |w| {
            w.write_all(count.to_string().as_bytes())
                .map_err(|e| Error::io(&path, e))
        })?;
        Ok(vec![path])
    }
}

fn gpu() -> Renderer {
    match Renderer::new(&RendererOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("no usable graphics adapter, so the animation writer cannot be tested: {e}"),
    }
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn the_animation_writer_feeds_every_sink_every_frame_in_order_prunes_and_writes_the_manifest_last() {
    let dir = scratch("animation-writer");
    std::fs::create_dir_all(&dir).unwrap();
    // An earlier, longer run's frames, and files that are not frames.
    for i in 3..7 {
        std::fs::write(frame_path(&dir, i), b"stale").unwrap();
    }
    std::fs::write(dir.join("notes.txt"), b"mine").unwrap();
    std::fs::write(dir.join("frame_final.png"), b"not a numbered frame").unwrap();
    let log = Rc::new(RefCell::new(Log::default()));
    let mut renderer = gpu();
    let animation = Flat::new(5);
    let files = AnimationWriter::new(&dir)
        .quiet(true)
        .sink(Recorder::new(&log))
        .write(&animation, || Ok(&mut renderer))
        .unwrap();

    let mut expected: Vec<PathBuf> = (0..5).map(|i| frame_path(&dir, i)).collect();
    expected.extend([
        dir.join(CONTACT_SHEET_FILE),
        dir.join("recorded.txt"),
        dir.join(PLAYER_FILE),
        dir.join(MANIFEST_FILE),
    ]);
    assert_eq!(
        files, expected,
        "sinks' files in sink order, the player after them, the manifest last"
    );
    let log = log.borrow();
    // The sinks write into the run's staging folder; the writer swaps their files in.
    let staging = dir.join(format!(".so3anim-run-{}", std::process::id()));
    assert_eq!(log.begins, vec![(staging, "flat".to_string(), 64, 48, 5)]);
    let indices: Vec<usize> = log.frames.iter().map(|(i, _)| *i).collect();
    assert_eq!(indices, vec![0, 1, 2, 3, 4], "every frame once, in order");
    for (i, pixel) in &log.frames {
        // The sink saw the frame the PNG sequence wrote under that index, and it is frame i.
        assert_eq!(
            read_rgba(&frame_path(&dir, *i)).unwrap().get_pixel(0, 0).0,
            *pixel
        );
    }
    let reds: Vec<u8> = log.frames.iter().map(|(_, p)| p[0]).collect();
    assert!(
        reds.windows(2).all(|w| w[0] < w[1]),
        "frames out of order: {reds:?}"
    );
    assert_eq!(
        log.finishes,
        vec![false],
        "the manifest existed before the sinks finished"
    );
    assert_eq!(
        names_in(&dir),
        [
            "contact_sheet.png",
            "frame_0000.png",
            "frame_0001.png",
            "frame_0002.png",
            "frame_0003.png",
            "frame_0004.png",
            "frame_final.png",
            "index.html",
            "manifest.json",
            "notes.txt",
            "recorded.txt",
        ],
        "stale frames 5 and 6 removed, no temporary file left, other files kept"
    );
    assert_ne!(std::fs::read(frame_path(&dir, 3)).unwrap(), b"stale");
    let manifest = std::fs::read_to_string(dir.join(MANIFEST_FILE)).unwrap();
    // The animation's keys, then what rendered it and in which look, then the files.
    let adapter = renderer.adapter();
    let render = format!(
        "  \"render\": {{\n    \"adapter\": {:?},\n    \"backend\": {:?},\n    \"driver\": {:?},\n    \
         \"msaa\": {},\n    \"antialiasing\": {:?}\n  }},\n",
        adapter.name,
        adapter.backend,
        format!("{} {}", adapter.driver, adapter.driver_info).trim(),
        renderer.msaa(),
        renderer.antialiasing_mode().label()
    );
    assert_eq!(
        manifest,
        format!(
            "{{\n  \"mode\": \"flat\",\n  \"frames\": 5,\n  \"value\": 0.5,\n{render}  \"theme\": \"light\",\n  \"background\": \"opaque\",\n  \"files\": [\n    \
             \"frame_0000.png\",\n    \"frame_0001.png\",\n    \"frame_0002.png\",\n    \"frame_0003.png\",\n    \
             \"frame_0004.png\",\n    \"contact_sheet.png\",\n    \"recorded.txt\",\n    \"index.html\"\n  ]\n}}\n"
        )
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failing_sink_or_frame_leaves_the_old_manifest_and_no_temporary_file() {
    let dir = scratch("animation-writer-fails");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(MANIFEST_FILE), b"old").unwrap();
    let mut renderer = gpu();
    let log = Rc::new(RefCell::new(Log::default()));
    let at_frame = Recorder {
        fail_at: Some(2),
        ..Recorder::new(&log)
    };
    let at_finish = Recorder {
        fail_finish: true,
        ..Recorder::new(&log)
    };
    let resized = Flat {
        size_changes_at: Some(3),
        ..Flat::new(5)
    };
    let runs: [(Recorder, &Flat, &str); 3] = [
        (at_frame, &Flat::new(5), "fails at frame 2"),
        (at_finish, &Flat::new(5), "fails at finish"),
        (
            Recorder::new(&log),
            &resized,
            "frame 3 of the flat animation is 72x48",
        ),
    ];
    for (sink, animation, message) in runs {
        let err = AnimationWriter::new(&dir)
            .quiet(true)
            .sink(sink)
            .write(animation, || Ok(&mut renderer))
            .unwrap_err();
        assert!(err.to_string().contains(message), "{err}");
        assert_eq!(
            std::fs::read(dir.join(MANIFEST_FILE)).unwrap(),
            b"old",
            "{message}"
        );
        let names = names_in(&dir);
        assert!(!names.iter().any(|n| n.contains(".tmp-")), "{message}: {names:?}");
    }
    // The renderer survives the failures: the next animation renders on it.
    let files = AnimationWriter::new(&dir)
        .quiet(true)
        .write(&Flat::new(5), || Ok(&mut renderer))
        .unwrap();
    assert_eq!(files.len(), 5 + 3, "frames, contact sheet, player, manifest");
    assert_ne!(std::fs::read(dir.join(MANIFEST_FILE)).unwrap(), b"old");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn data_only_writes_the_manifest_alone_and_a_bad_first_frame_or_manifest_writes_nothing() {
    let dir = scratch("animation-writer-data-only");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(frame_path(&dir, 9), b"earlier frame").unwrap();
    std::fs::write(dir.join(CONTACT_SHEET_FILE), b"earlier sheet").unwrap();
    let log = Rc::new(RefCell::new(Log::default()));
    let no_gpu = || -> so3anim::Result<&mut Renderer> { Err(Error::env("the GPU was opened")) };
    let files = AnimationWriter::new(&dir)
        .data_only(true)
        .quiet(true)
        .sink(Recorder::new(&log))
        .write(&Flat::new(4), no_gpu)
        .unwrap();
    assert_eq!(files, vec![dir.join(MANIFEST_FILE)]);
    // The earlier run's frames and contact sheet go: the new manifest describes no frames.
    assert_eq!(names_in(&dir), ["manifest.json"]);
    let manifest = std::fs::read_to_string(dir.join(MANIFEST_FILE)).unwrap();
    assert!(manifest.ends_with("\"files\": []\n}\n"), "{manifest}");
    assert!(log.borrow().begins.is_empty(), "a sink was begun in --data-only");

    // A first frame that cannot be laid out fails before the GPU opens; a non-finite manifest
    // is refused; neither writes a manifest.
    let fresh = scratch("animation-writer-refused");
    let unfit = Flat {
        draw_fails_at: Some(0),
        ..Flat::new(4)
    };
    let err = AnimationWriter::new(&fresh).write(&unfit, no_gpu).unwrap_err();
    assert!(err.to_string().contains("frame 0 does not fit"), "{err}");
    let nan = Flat {
        value: f64::NAN,
        ..Flat::new(4)
    };
    let err = AnimationWriter::new(&fresh)
        .data_only(true)
        .write(&nan, no_gpu)
        .unwrap_err();
    assert!(err.to_string().contains("$.value = NaN"), "{err}");
    assert!(
        !fresh.exists(),
        "the folder the failed runs created is removed again"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&fresh);
}

/// The best of three passes over `frames`: milliseconds per frame and KiB per frame.
fn best_encode_time(frames: &[RgbaImage], settings: PngSettings) -> (f64, f64) {
    let mut best = f64::INFINITY;
    let mut bytes = 0;
    for _ in 0..3 {
        bytes = 0;
        let start = Instant::now();
        for f in frames {
            let mut out = Vec::with_capacity(1 << 20);
            encode_png_with(f, settings, &mut out).unwrap();
            bytes += out.len();
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    let n = frames.len() as f64;
    (best * 1e3 / n, bytes as f64 / 1024.0 / n)
}

/// Encode timings of a 1280x720 frame. Run with
/// `cargo test --release --test render -- --ignored --nocapture encode_timings`.
#[test]
#[ignore = "timing report, not a check"]
fn encode_timings() {
    use image::codecs::png::{CompressionType, FilterType};
    let frames: Vec<RgbaImage> = (0..8)
        .map(|i| synthetic_frame(1280, 720, i as f32 * 0.3))
        .collect();
    let settings = [
        ("fast+adaptive", CompressionType::Fast, FilterType::Adaptive),
        ("fast+sub", CompressionType::Fast, FilterType::Sub),
        ("fast+paeth", CompressionType::Fast, FilterType::Paeth),
        ("fast+none", CompressionType::Fast, FilterType::NoFilter),
        ("default+adaptive", CompressionType::Default, FilterType::Adaptive),
        ("level1+adaptive", CompressionType::Level(1), FilterType::Adaptive),
    ];
    for (name, compression, filter) in settings {
        let (ms, kib) = best_encode_time(
            &frames,
            PngSettings {
                compression,
                filter,
                ..PngSettings::FAST
            },
        );
        println!("{name:>18} RGB8 : {ms:7.2} ms/frame, {kib:7.1} KiB/frame");
    }
    // RGBA8 for comparison.
    let always_rgba = PngSettings {
        rgb_when_opaque: false,
        ..PngSettings::FAST
    };
    let (ms, kib) = best_encode_time(&frames, always_rgba);
    println!("     fast+adaptive RGBA8: {ms:7.2} ms/frame, {kib:7.1} KiB/frame");

    for threads in [1, 2, 4] {
        let dir = scratch(&format!("timing-{threads}"));
        let writer = FrameWriter::new(&dir, threads).unwrap();
        let start = Instant::now();
        for i in 0..48 {
            writer.submit(i, frames[i % frames.len()].clone()).unwrap();
        }
        writer.finish().unwrap();
        let fps = 48.0 / start.elapsed().as_secs_f64();
        println!(
            "FrameWriter {threads} thread(s): {fps:6.1} frames/s written to {}",
            dir.display()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// The names in `dir` that a run of so3anim leaves only while it runs: `NAME.tmp-PID` files and
/// `.so3anim-run-PID` staging folders.
fn leftovers(dir: &Path) -> Vec<String> {
    names_in(dir)
        .into_iter()
        .filter(|n| n.contains(".tmp-") || n.starts_with(".so3anim-"))
        .collect()
}

/// Every file of `dir` with its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    names_in(dir)
        .into_iter()
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect()
}

#[test]
fn a_rerun_that_fails_half_way_leaves_the_earlier_run_whole() {
    // The injected form of the full-disk test (tests/cli/run.rs fills a real tmpfs where it can
    // mount one): a sink that fails at frame 4 of a larger, longer rerun over a finished run. Its
    // frames, contact sheet and manifest used to be left beside a mix of new frames.
    let dir = scratch("animation-writer-rerun-fails");
    let mut renderer = gpu();
    AnimationWriter::new(&dir)
        .quiet(true)
        .write(&Flat::new(3), || Ok(&mut renderer))
        .unwrap();
    let before = snapshot(&dir);
    assert_eq!(before.len(), 3 + 3, "{:?}", names_in(&dir));
    let log = Rc::new(RefCell::new(Log::default()));
    let failing = Recorder {
        fail_at: Some(4),
        ..Recorder::new(&log)
    };
    let bigger = Flat {
        size: (96, 64),
        value: 0.25,
        ..Flat::new(8)
    };
    let err = AnimationWriter::new(&dir)
        .quiet(true)
        .sink(failing)
        .write(&bigger, || Ok(&mut renderer))
        .unwrap_err();
    assert!(err.to_string().contains("fails at frame 4"), "{err}");
    assert_eq!(log.borrow().frames.len(), 4, "frames 0 to 3 reached the sinks");
    assert_eq!(snapshot(&dir), before, "the earlier run is whole, byte for byte");
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_sweeps_what_dead_runs_left_and_keeps_what_running_ones_write() {
    let dir = scratch("animation-writer-sweep");
    std::fs::create_dir_all(&dir).unwrap();
    // Linux's pid_max is at most 2^22: a larger process id is never running. Process 1 always is.
    let dead = 4_194_304 + 99;
    std::fs::write(dir.join(format!("frame_0002.png.tmp-{dead}")), b"half a frame").unwrap();
    std::fs::write(dir.join(format!("manifest.json.tmp-{dead}")), b"{").unwrap();
    std::fs::create_dir(dir.join(format!(".so3anim-run-{dead}"))).unwrap();
    std::fs::write(dir.join(format!(".so3anim-run-{dead}/frame_0000.png")), b"x").unwrap();
    std::fs::write(dir.join("frame_0001.png.tmp-1"), b"a running process's").unwrap();
    let no_gpu = || -> so3anim::Result<&mut Renderer> { Err(Error::env("the GPU was opened")) };
    AnimationWriter::new(&dir)
        .data_only(true)
        .quiet(true)
        .write(&Flat::new(2), no_gpu)
        .unwrap();
    assert_eq!(names_in(&dir), ["frame_0001.png.tmp-1", "manifest.json"]);
    let _ = std::fs::remove_dir_all(&dir);
}
