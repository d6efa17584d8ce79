//! Renders DrawLists on a real adapter (the CPU one, lavapipe or llvmpipe, where there is no
//! GPU; CI installs lavapipe). With no adapter at all these tests FAIL with the renderer's own
//! message saying what to install: they never skip silently.
//!
//! `cargo test --release --test render -- --ignored --nocapture render_only` prints render-only fps
//! of a representative five-panel 1280x720 frame.

use nalgebra::{Matrix3, Point3, Rotation3, Vector3};
use so3anim::draw::primitives::{arrow, cylinder, sphere, triad, wire_sphere};
use so3anim::draw::{Anchor, Camera, DrawList, MeshInstance, Rect, Scene3d, Shape, TextStyle, Tube};
use so3anim::render::{Antialiasing, Renderer, RendererOptions};

fn renderer() -> Renderer {
    match Renderer::new(&RendererOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("no usable graphics adapter, so the renderer cannot be tested: {e}"),
    }
}

/// The orientation at parameter `l` in [0, 1] of a demo interpolation.
fn rotation(l: f32, panel: usize) -> Matrix3<f32> {
    let axis = Vector3::new(0.3 + 0.2 * panel as f32, -0.5, 0.8).normalize();
    *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 2.2 * l).matrix()
}

/// One panel of a representative interp frame: an asymmetric body with its triad, ghosted
/// start and end triads, a translucent wire sphere and three axis-tip trails.
fn panel(viewport: Rect, l: f32, index: usize) -> Scene3d {
    let cam = Camera::orbit(Point3::origin(), 4.2, 35.0, 22.0, 32.0);
    let mut s = Scene3d::new(viewport, cam);
    s.background = Some([0.97, 0.97, 0.98, 1.0]);
    let r = rotation(l, index);
    s.meshes.extend(triad(Point3::origin(), &r, 1.0, 0.025, 1.0));
    s.meshes
        .extend(triad(Point3::origin(), &rotation(0.0, index), 1.0, 0.018, 0.3));
    s.meshes
        .extend(triad(Point3::origin(), &rotation(1.0, index), 1.0, 0.018, 0.3));
    // The body: a box, a bone along its x axis and a fin, all turned by r.
    let body = |m: nalgebra::Matrix4<f32>, shape: Shape, color: [f32; 4]| {
        let mut rot4 = nalgebra::Matrix4::identity();
        rot4.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        MeshInstance {
            shape,
            transform: rot4 * m,
            color,
        }
    };
    let scale = |x: f32, y: f32, z: f32| nalgebra::Matrix4::new_nonuniform_scaling(&Vector3::new(x, y, z));
    s.meshes
        .push(body(scale(0.35, 0.2, 0.1), Shape::Cube, [0.93, 0.68, 0.25, 1.0]));
    s.meshes.push(body(
        nalgebra::Matrix4::new_rotation(Vector3::new(0.0, std::f32::consts::FRAC_PI_2, 0.0))
            * scale(0.12, 0.12, 0.6),
        Shape::Bone,
        [0.55, 0.35, 0.75, 1.0],
    ));
    s.meshes.push(body(
        nalgebra::Matrix4::new_translation(&Vector3::new(0.0, 0.0, 0.1)) * scale(0.08, 0.08, 0.3),
        Shape::Cone,
        [0.3, 0.6, 0.6, 1.0],
    ));
    // Tip markers and joints: enough spheres and cylinders for ~60 instances.
    for k in 0..24 {
        let t = k as f32 / 23.0;
        let p = Point3::from(rotation(t, index) * Vector3::new(1.0, 0.0, 0.0));
        s.meshes.push(sphere(p, 0.02, [0.86, 0.15, 0.15, 1.0]));
    }
    for k in 0..6 {
        let a = Point3::new(-1.3 + 0.5 * k as f32, -1.3, -1.0);
        s.meshes.extend(cylinder(
            a,
            a + Vector3::new(0.0, 0.0, 0.2),
            0.02,
            [0.4, 0.4, 0.4, 1.0],
        ));
    }
    s.meshes.extend(arrow(
        Point3::new(0.0, 0.0, -1.2),
        Point3::new(0.0, 0.0, -0.6),
        0.02,
        [0.2, 0.2, 0.2, 1.0],
    ));
    s.meshes
        .push(sphere(Point3::origin(), 1.0, [0.55, 0.65, 0.85, 0.12]));
    s.tubes
        .extend(wire_sphere(1.0, 5, 6, 0.004, [0.45, 0.5, 0.6, 0.45]));
    for axis in 0..3 {
        let steps = 100;
        let upto = ((steps as f32) * l).max(1.0) as usize;
        let points = (0..=upto)
            .map(|k| Point3::from(rotation(k as f32 / steps as f32, index).column(axis).into_owned()))
            .collect();
        let mut color = so3anim::draw::AXIS_COLORS[axis];
        color[3] = 1.0;
        s.tubes.push(Tube {
            points,
            radius: 0.012,
            color,
        });
    }
    s
}

/// A representative five-panel 1280x720 interp frame at parameter `l`, with a plot panel of
/// ~30 polylines and ~40 labels in the overlay.
fn interp_frame(l: f32, width: u32, height: u32) -> DrawList {
    let (w, h) = (width as f32, height as f32);
    let mut list = DrawList::new(width, height, [1.0, 1.0, 1.0, 1.0]);
    let names = ["SLERP", "Euler XYZ", "axis-angle", "matrix + projection", "nlerp"];
    let pw = w / 5.0;
    let ph = 0.58 * h;
    let sz = h / 720.0;
    for (i, name) in names.iter().enumerate() {
        list.scenes.push(panel(
            Rect::new(i as f32 * pw + 2.0, 30.0 * sz, pw - 4.0, ph),
            l,
            i,
        ));
        list.overlay.text(
            *name,
            [i as f32 * pw + pw / 2.0, 6.0 * sz],
            TextStyle::bold(18.0 * sz, [0.1, 0.1, 0.12, 1.0]).anchored(Anchor::TopCenter),
        );
        list.overlay.text(
            format!("θ = {:.1}°", 126.0 * l),
            [i as f32 * pw + pw / 2.0, 30.0 * sz + ph - 4.0],
            TextStyle::regular(13.0 * sz, [0.2, 0.2, 0.25, 1.0]).anchored(Anchor::BottomCenter),
        );
    }
    // The plot panel: frame, axes, ticks, curves, legend, cursor.
    let (x0, y0, x1, y1) = (
        70.0 * sz,
        30.0 * sz + ph + 30.0 * sz,
        w - 30.0 * sz,
        h - 40.0 * sz,
    );
    list.overlay
        .rects
        .push((Rect::new(x0, y0, x1 - x0, y1 - y0), [0.96, 0.96, 0.97, 1.0]));
    list.overlay
        .line(vec![[x0, y0], [x0, y1], [x1, y1]], 1.5, [0.15, 0.15, 0.15, 1.0]);
    for k in 0..=10 {
        let x = x0 + (x1 - x0) * k as f32 / 10.0;
        list.overlay
            .line(vec![[x, y1], [x, y1 + 5.0]], 1.0, [0.15, 0.15, 0.15, 1.0]);
        list.overlay.text(
            format!("{:.1}", k as f32 / 10.0),
            [x, y1 + 7.0],
            TextStyle::regular(12.0 * sz, [0.2, 0.2, 0.2, 1.0]).anchored(Anchor::TopCenter),
        );
    }
    for k in 0..=4 {
        let y = y1 - (y1 - y0) * k as f32 / 4.0;
        list.overlay
            .line(vec![[x0 - 5.0, y], [x0, y]], 1.0, [0.15, 0.15, 0.15, 1.0]);
        list.overlay.text(
            format!("{:.1}", 0.5 * k as f32),
            [x0 - 8.0, y],
            TextStyle::regular(12.0 * sz, [0.2, 0.2, 0.2, 1.0]).anchored(Anchor::CenterRight),
        );
    }
    let colors = [
        [0.12, 0.47, 0.71, 1.0],
        [0.85, 0.37, 0.01, 1.0],
        [0.17, 0.63, 0.17, 1.0],
        [0.84, 0.15, 0.16, 1.0],
        [0.58, 0.4, 0.74, 1.0],
    ];
    for (m, c) in colors.iter().enumerate() {
        let curve: Vec<[f32; 2]> = (0..=200)
            .map(|k| {
                let t = k as f32 / 200.0;
                let v = 0.5
                    + 0.35 * (m as f32 * 0.3) * (std::f32::consts::PI * t * (1.0 + m as f32)).sin()
                    + 0.08 * m as f32;
                [x0 + (x1 - x0) * t, y1 - (y1 - y0) * v.clamp(0.0, 1.0)]
            })
            .collect();
        list.overlay.line(curve, 2.0, *c);
        let ly = y0 + 10.0 + 16.0 * m as f32 * sz;
        list.overlay
            .line(vec![[x1 - 150.0 * sz, ly], [x1 - 125.0 * sz, ly]], 3.0, *c);
        list.overlay.text(
            names[m],
            [x1 - 118.0 * sz, ly],
            TextStyle::regular(12.0 * sz, [0.1, 0.1, 0.1, 1.0]).anchored(Anchor::CenterLeft),
        );
    }
    let cx = x0 + (x1 - x0) * l;
    list.overlay
        .line(vec![[cx, y0], [cx, y1]], 1.5, [0.1, 0.1, 0.1, 0.6]);
    list.overlay.text(
        "λ",
        [x1, y1 + 22.0 * sz],
        TextStyle::bold(14.0 * sz, [0.1, 0.1, 0.1, 1.0]).anchored(Anchor::TopRight),
    );
    list.overlay.text(
        "angular speed ‖ω‖ (rad per unit λ)",
        [x0, y0 - 4.0],
        TextStyle::regular(13.0 * sz, [0.1, 0.1, 0.1, 1.0]).anchored(Anchor::BottomLeft),
    );
    list
}

fn differing_pixels(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

#[test]
fn a_small_frame_is_drawn_deterministically_and_follows_its_input() {
    let mut r = renderer();
    eprintln!("adapter: {:?}, msaa {}", r.adapter(), r.msaa());
    let (w, h) = (320, 180);
    let a = r.render(&interp_frame(0.3, w, h)).unwrap();
    assert_eq!(a.dimensions(), (w, h));
    // Not blank: many colours, and the scene background, the axis colours and dark text appear.
    let distinct: std::collections::HashSet<[u8; 4]> = a.pixels().map(|p| p.0).collect();
    assert!(
        distinct.len() > 200,
        "only {} colours: the frame looks blank",
        distinct.len()
    );
    let reddish = a
        .pixels()
        .filter(|p| p[0] > 150 && p[1] < 90 && p[2] < 90)
        .count();
    let dark = a.pixels().filter(|p| p[0] < 60 && p[1] < 60 && p[2] < 60).count();
    assert!(reddish > 50 && dark > 50, "red {reddish}, dark {dark}");
    assert!(a.pixels().all(|p| p[3] == 255), "the frame must be opaque");
    // Same input, same adapter -> identical bytes; a different lambda -> a different frame.
    let again = r.render(&interp_frame(0.3, w, h)).unwrap();
    assert_eq!(a.as_raw(), again.as_raw());
    let b = r.render(&interp_frame(0.7, w, h)).unwrap();
    assert!(differing_pixels(&a, &b) > 500, "lambda 0.3 and 0.7 look the same");
    let out = std::env::temp_dir().join("so3anim_render_smoke.png");
    a.save(&out).unwrap();
    eprintln!("wrote {}", out.display());
}

#[test]
fn sequences_match_single_renders_and_arrive_in_order() {
    let mut r = renderer();
    let (w, h) = (200, 120);
    let singles: Vec<_> = (0..5)
        .map(|k| r.render(&interp_frame(k as f32 / 4.0, w, h)).unwrap())
        .collect();
    let mut got = Vec::new();
    r.render_sequence(
        5,
        |k| Ok(interp_frame(k as f32 / 4.0, w, h)),
        |k, img| {
            got.push((k, img));
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(got.iter().map(|g| g.0).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4]);
    for (k, img) in got {
        assert_eq!(
            img.as_raw(),
            singles[k].as_raw(),
            "frame {k} of the sequence differs"
        );
    }
    // Frames of changing sizes come back whole and in order.
    let sizes = [(200, 120), (200, 120), (160, 90), (160, 90), (200, 120)];
    let mut got = Vec::new();
    r.render_sequence(
        sizes.len(),
        |k| Ok(interp_frame(0.5, sizes[k].0, sizes[k].1)),
        |k, img| {
            got.push((k, img.dimensions()));
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(
        got,
        sizes.iter().enumerate().map(|(k, s)| (k, *s)).collect::<Vec<_>>()
    );
    // A fresh renderer (fresh glyph atlas, buffers) gives the same bytes.
    let mut fresh = renderer();
    assert_eq!(
        fresh.render(&interp_frame(0.75, w, h)).unwrap().as_raw(),
        singles[3].as_raw()
    );
    // A sink error stops the sequence and comes back.
    let e = r.render_sequence(
        3,
        |k| Ok(interp_frame(k as f32 / 2.0, w, h)),
        |_, _| Err(so3anim::Error::env("disk full")),
    );
    assert!(e.is_err());
}

#[test]
fn translucent_and_overlay_layers_compose_in_order() {
    let mut r = renderer();
    let mut list = DrawList::new(64, 64, [1.0, 1.0, 1.0, 1.0]);
    let cam = Camera::orbit(Point3::origin(), 5.0, 0.0, 0.0, 30.0);
    let mut s = Scene3d::new(Rect::new(0.0, 0.0, 64.0, 64.0), cam);
    s.background = Some([0.0, 0.0, 0.0, 1.0]);
    s.meshes.push(sphere(Point3::origin(), 0.8, [1.0, 0.0, 0.0, 1.0]));
    s.meshes
        .push(sphere(Point3::new(1.0, 0.0, 0.0), 0.5, [0.0, 0.0, 1.0, 0.5]));
    list.scenes.push(s);
    list.overlay
        .rects
        .push((Rect::new(0.0, 0.0, 10.0, 10.0), [0.0, 1.0, 0.0, 1.0]));
    let img = r.render(&list).unwrap();
    let c = img.get_pixel(32, 32);
    // The red sphere is behind the translucent blue one (the camera is on +x): both show.
    assert!(c[0] > 40 && c[2] > 80, "centre {c:?}");
    assert_eq!(
        img.get_pixel(3, 3).0,
        [0, 255, 0, 255],
        "the overlay rect is on top"
    );
    assert_eq!(
        img.get_pixel(60, 3).0,
        [0, 0, 0, 255],
        "the viewport background fills its corner"
    );
    // Bad sizes are errors, not panics.
    assert!(r.render(&DrawList::new(0, 10, [1.0; 4])).is_err());
    assert!(
        r.render(&DrawList::new(r.max_image_size() + 1, 10, [1.0; 4]))
            .is_err()
    );
}

#[test]
fn four_times_msaa_draws_the_same_figure_with_smoother_edges() {
    let (Some(mut one), Some(mut four)) = (with_msaa(Some(1)), with_msaa(Some(4))) else {
        return;
    };
    let list = interp_frame(0.4, 320, 180);
    let (a, b) = (one.render(&list).unwrap(), four.render(&list).unwrap());
    assert_eq!(four.msaa(), 4);
    let diff: f64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| (*x as f64 - *y as f64).abs())
        .sum::<f64>()
        / a.as_raw().len() as f64;
    assert!(
        diff > 0.05 && diff < 6.0,
        "mean channel difference {diff}: 4x should only soften edges"
    );
    // Edges get intermediate shades: 4x has more distinct colours.
    let colours = |i: &image::RgbaImage| {
        i.pixels()
            .map(|p| p.0)
            .collect::<std::collections::HashSet<_>>()
            .len()
    };
    assert!(colours(&b) > colours(&a), "{} vs {}", colours(&b), colours(&a));
}

/// The mean absolute difference of two images' RGB channels (0-255), as
/// scripts/antialiasing_mad.py computes it.
fn mad_rgb(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let sum: f64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|c| (p.0[c] as f64 - q.0[c] as f64).abs()).sum::<f64>())
        .sum();
    sum / (3.0 * a.width() as f64 * a.height() as f64)
}

fn with_msaa(msaa: Option<u32>) -> Option<Renderer> {
    match Renderer::new(&RendererOptions { adapter: None, msaa }) {
        Ok(r) => Some(r),
        // The adapter says which counts it supports; 1x is then the only path.
        Err(e) if e.to_string().contains("MSAA") => None,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn the_default_antialiasing_is_at_least_twice_as_close_to_4x_msaa_as_1x_is() {
    let (Some(mut one), Some(mut four)) = (with_msaa(Some(1)), with_msaa(Some(4))) else {
        return;
    };
    let mut default = renderer();
    let list = interp_frame(0.45, 640, 360);
    let [a, d, f] = [&mut one, &mut default, &mut four].map(|r| r.render(&list).unwrap());
    let (one_off, default_off) = (mad_rgb(&a, &f), mad_rgb(&d, &f));
    eprintln!(
        "{}: mean |default - 4x| {default_off:.4}, |1x - 4x| {one_off:.4}",
        default.antialiasing()
    );
    assert!(
        one_off > 0.1,
        "1x and 4x barely differ ({one_off}): the measure would prove nothing"
    );
    assert!(
        default_off <= 0.5 * one_off,
        "the default ({}) is {default_off:.4} from 4x MSAA, 1x is {one_off:.4}: not twice as close",
        default.antialiasing()
    );
    assert_ne!(
        default.antialiasing_mode(),
        Antialiasing::None,
        "the default antialiases the 3D views"
    );
    if let Antialiasing::Edges = default.antialiasing_mode() {
        // Only the 3D views' edges are antialiased: around the views the frame is the 1x frame,
        // byte for byte (the overlay at one sample, composited the same way).
        let mut plan_box = [u32::MAX, u32::MAX, 0, 0];
        for s in &list.scenes {
            let v = s.viewport;
            plan_box[0] = plan_box[0].min(v.x.floor() as u32);
            plan_box[1] = plan_box[1].min(v.y.floor() as u32);
            plan_box[2] = plan_box[2].max((v.x + v.w).ceil() as u32);
            plan_box[3] = plan_box[3].max((v.y + v.h).ceil() as u32);
        }
        let [x0, y0, x1, y1] = plan_box;
        let outside = |x: u32, y: u32| x < x0 || x >= x1 || y < y0 || y >= y1;
        let mut compared = 0;
        for (x, y, p) in d.enumerate_pixels() {
            if outside(x, y) {
                assert_eq!(p, a.get_pixel(x, y), "pixel ({x}, {y}) outside the 3D views");
                compared += 1;
            }
        }
        assert!(compared > 640 * 100, "only {compared} pixels outside the views");
        // And inside them the default frame is not the 1x one.
        assert!(mad_rgb(&d, &a) > 0.5 * one_off);
    }
}

/// A dark box turned by 12 degrees about the view axis and 25 about the horizontal one, and a
/// pale one behind it, over a white background: straight silhouettes and creases between nearly
/// flat colours, where the edge pass gives what 4x MSAA gives. (No face is seen edge on: two
/// edges less than a pixel apart are the edge pass's known limit.)
fn tilted_boxes(width: u32, height: u32) -> DrawList {
    let mut list = DrawList::new(width, height, [1.0; 4]);
    let cam = Camera {
        eye: Point3::new(0.0, -6.0, 0.0),
        target: Point3::origin(),
        up: Vector3::z(),
        fov_y_deg: 30.0,
    };
    let mut s = Scene3d::new(Rect::new(0.0, 0.0, width as f32, height as f32), cam);
    s.background = Some([1.0; 4]);
    let turn = nalgebra::Matrix4::new_rotation(Vector3::new(25f32.to_radians(), 0.0, 0.0))
        * nalgebra::Matrix4::new_rotation(Vector3::new(0.0, 12f32.to_radians(), 0.0));
    let boxed = |size: f32, y: f32, color: [f32; 4]| MeshInstance {
        shape: Shape::Cube,
        transform: nalgebra::Matrix4::new_translation(&Vector3::new(0.0, y, 0.0))
            * turn
            * nalgebra::Matrix4::new_scaling(size),
        color,
    };
    s.meshes.push(boxed(0.6, 0.0, [0.1, 0.12, 0.3, 1.0]));
    s.meshes.push(boxed(1.1, 2.0, [0.85, 0.6, 0.3, 1.0]));
    list.scenes.push(s);
    list
}

#[test]
fn the_edge_pass_gives_straight_edges_the_colours_of_4x_msaa() {
    let (Some(mut one), Some(mut four)) = (with_msaa(Some(1)), with_msaa(Some(4))) else {
        return;
    };
    let mut edges = renderer();
    if edges.antialiasing_mode() != Antialiasing::Edges {
        return;
    }
    let list = tilted_boxes(320, 180);
    let [a, e, f] = [&mut one, &mut edges, &mut four].map(|r| r.render(&list).unwrap());
    let channel_gap = |x: &image::RgbaImage, y: &image::RgbaImage, k: usize| {
        let (p, q) = (x.as_raw(), y.as_raw());
        (0..3).map(|c| p[4 * k + c].abs_diff(q[4 * k + c])).max().unwrap()
    };
    // The edge pixels: where 1x and 4x MSAA differ visibly.
    let edge_pixels: Vec<usize> = (0..(a.width() * a.height()) as usize)
        .filter(|&k| channel_gap(&a, &f, k) > 6)
        .collect();
    let close = edge_pixels
        .iter()
        .filter(|&&k| channel_gap(&e, &f, k) <= 6)
        .count();
    eprintln!(
        "{} of {} edge pixels within 6 levels of 4x MSAA",
        close,
        edge_pixels.len()
    );
    assert!(edge_pixels.len() > 300, "too few edge pixels for a measure");
    // The shading inside a face varies a little between the sample positions and the centre;
    // where two edges meet (the boxes' corners) a pixel takes one edge's blend.
    assert!(
        close as f64 >= 0.98 * edge_pixels.len() as f64,
        "only {close} of {} edge pixels are within 6 levels of 4x MSAA",
        edge_pixels.len()
    );
}

/// Encodes PNGs on `threads` worker threads (image crate, fast compression, Sub filter) and
/// returns the total bytes written: a stand-in for the output module's encoder pool.
fn encode_pool(
    threads: usize,
) -> (
    std::sync::mpsc::SyncSender<image::RgbaImage>,
    Vec<std::thread::JoinHandle<usize>>,
) {
    use image::ImageEncoder;
    let (tx, rx) = std::sync::mpsc::sync_channel::<image::RgbaImage>(threads);
    let rx = std::sync::Arc::new(std::sync::Mutex::new(rx));
    let workers = (0..threads)
        .map(|_| {
            let rx = rx.clone();
            std::thread::spawn(move || {
                let mut total = 0;
                loop {
                    let Ok(img) = rx.lock().unwrap().recv() else {
                        break total;
                    };
                    let mut out = Vec::new();
                    let enc = image::codecs::png::PngEncoder::new_with_quality(
                        &mut out,
                        image::codecs::png::CompressionType::Fast,
                        image::codecs::png::FilterType::Sub,
                    );
                    enc.write_image(
                        img.as_raw(),
                        img.width(),
                        img.height(),
                        image::ExtendedColorType::Rgba8,
                    )
                    .unwrap();
                    total += out.len();
                }
            })
        })
        .collect();
    (tx, workers)
}

/// CPU seconds (user + system, all threads, lavapipe's included) this process has used, from
/// /proc/self/stat (Linux; 0 elsewhere): a figure that other load on the machine barely moves.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after_name = stat.rsplit(')').next().unwrap_or("");
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // utime and stime are fields 14 and 15 of stat, 12 and 13 after the name; 100 ticks per second.
    (ticks(11) + ticks(12)) / 100.0
}

#[test]
#[ignore = "timing: run with --release --ignored --nocapture"]
fn render_only_throughput_of_the_five_panel_frame() {
    // BENCH_MSAA=4 measures 4x MSAA (the CPU adapters' default is 1x).
    let msaa = std::env::var("BENCH_MSAA").ok().and_then(|v| v.parse().ok());
    let mut r = Renderer::new(&RendererOptions { adapter: None, msaa }).unwrap();
    let (w, h) = (1280, 720);
    let img = r.render(&interp_frame(0.45, w, h)).unwrap();
    let out = std::env::temp_dir().join("so3anim_render_bench.png");
    img.save(&out).unwrap();
    let frames = 90;
    let lambda = |k: usize| k as f32 / (frames - 1) as f32;
    let (start, cpu0) = (std::time::Instant::now(), cpu_seconds());
    r.render_sequence(
        frames,
        |k| Ok(interp_frame(lambda(k), w, h)),
        |_, img| {
            assert_eq!(img.width(), w);
            Ok(())
        },
    )
    .unwrap();
    let render_only = frames as f64 / start.elapsed().as_secs_f64();
    let render_cpu_ms = (cpu_seconds() - cpu0) * 1e3 / frames as f64;
    // The same frames one render() at a time, without overlap, for comparison.
    let start = std::time::Instant::now();
    for k in 0..frames / 3 {
        r.render(&interp_frame(lambda(3 * k), w, h)).unwrap();
    }
    let serial = (frames / 3) as f64 / start.elapsed().as_secs_f64();
    let (tx, workers) = encode_pool(2);
    let (start, cpu0) = (std::time::Instant::now(), cpu_seconds());
    r.render_sequence(
        frames,
        |k| Ok(interp_frame(lambda(k), w, h)),
        |_, img| tx.send(img).map_err(|_| so3anim::Error::env("encoder gone")),
    )
    .unwrap();
    drop(tx);
    let png_bytes: usize = workers.into_iter().map(|j| j.join().unwrap()).sum();
    let with_png = frames as f64 / start.elapsed().as_secs_f64();
    let png_cpu_ms = (cpu_seconds() - cpu0) * 1e3 / frames as f64;
    println!(
        "render-only: {render_only:.1} fps ({render_cpu_ms:.1} CPU-ms/frame; one render() at a time: {serial:.1} fps); with PNG encoding on 2 threads \
         (in memory, {:.0} KB/frame): {with_png:.1} fps ({png_cpu_ms:.1} CPU-ms/frame); efficiency {:.2} \
         ({frames} frames {w}x{h} incl. DrawList building, {} {} MSAA x{}; frame at {})",
        png_bytes as f64 / frames as f64 / 1e3,
        with_png / render_only,
        r.adapter().name,
        r.adapter().backend,
        r.msaa(),
        out.display()
    );
}

/// Two 3D views in a row with a gap between them, each with `backgrounds[k]` and a small
/// sphere in its centre, on a frame of background `frame`.
fn two_views(frame: [f32; 4], backgrounds: [[f32; 4]; 2]) -> DrawList {
    let mut list = DrawList::new(200, 100, frame);
    for (k, bg) in backgrounds.into_iter().enumerate() {
        let camera = Camera::orbit(Point3::origin(), 4.0, 30.0, 20.0, 35.0);
        let mut s = Scene3d::new(Rect::new(10.0 + 100.0 * k as f32, 10.0, 80.0, 80.0), camera);
        s.background = Some(bg);
        s.meshes.push(sphere(Point3::origin(), 0.3, [0.8, 0.2, 0.2, 1.0]));
        list.scenes.push(s);
    }
    list
}

#[test]
fn views_sharing_a_background_keep_the_frame_background_between_them() {
    let Some(mut one) = with_msaa(Some(1)) else {
        return;
    };
    let mut default = renderer();
    let (frame, panel, other) = ([0.2, 0.3, 0.4, 1.0], [0.95, 0.95, 0.9, 1.0], [0.6, 0.9, 0.6, 1.0]);
    // Shared: the views' target is cleared to the panel colour; different: quads drawn.
    for backgrounds in [[panel, panel], [panel, other]] {
        let list = two_views(frame, backgrounds);
        let (a, d) = (one.render(&list).unwrap(), default.render(&list).unwrap());
        for (x, y) in [(95, 50), (5, 5), (195, 95), (50, 95)] {
            assert_eq!(
                d.get_pixel(x, y),
                a.get_pixel(x, y),
                "frame background at ({x}, {y})"
            );
        }
        for (x, y, k) in [(15, 15, 0), (85, 85, 0), (115, 15, 1), (185, 85, 1)] {
            let p = d.get_pixel(x, y);
            assert_eq!(p, a.get_pixel(x, y), "view {k}'s background at ({x}, {y})");
            let expected = backgrounds[k].map(|c| (c * 255.0).round() as u8);
            assert!(
                (0..3).all(|i| p[i].abs_diff(expected[i]) <= 1),
                "view {k}'s background at ({x}, {y}) is {p:?}, not {expected:?}"
            );
        }
        // The spheres are drawn in both views.
        for x in [50, 150] {
            let p = d.get_pixel(x, 50);
            assert!(p[0] > p[1] + 60, "sphere at ({x}, 50): {p:?}");
        }
    }
}
