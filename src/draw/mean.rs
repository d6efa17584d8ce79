//! The rotation-averaging layout: one big 3D panel on the left with the samples as faint frames
//! (their axis tips as dots on the unit sphere, outliers grey), the truth as a long thin black
//! frame and each mean as a bold frame in its method's colour, labelled near its x tip; on the
//! right each method's geodesic error to the truth as bars, and the step norm of the Karcher
//! and median iterations on a log axis with a cursor at the iterate shown. During an iterative
//! stage the current iterate is bold and the path of its x, y, z tips is drawn.
//!
//! The noise sweep ([`draw_sweep_frame`]) keeps the 3D panel (the samples at the frame's noise
//! level and their converged means) and plots each method's error against the noise.

use super::TextStyle;
use super::header;
use super::identity::Identified;
use super::plot::{LegendPlacement, Plot, Series, nice_step};
use super::primitives::{sphere, triad};
use super::sphere_view::{sphere_camera, unit_sphere_backdrop};
use super::style::{self, Sizes, lighten, with_alpha};
use super::text::{MIN_TEXT_PX, fit_text, measure};
use super::{AXIS_COLORS, Anchor, Camera, Color, DrawList, Rect, Scene3d, Tube, Weight};
use crate::Result;
use crate::scene::mean::{MeanFrame, MeanScene, NoiseSweep, Stage};
use crate::so3::average::MeanMethod;
use nalgebra::{Matrix3, Point3, Rotation3};

/// Opacity of a sample's (inlier's) frame arrows.
pub const SAMPLE_ALPHA: f32 = 0.28;
/// Colour of an outlier's frame arrows and tip dots.
pub const OUTLIER_COLOR: Color = [0.45, 0.46, 0.50, 0.45];
/// Colour of the truth's frame.
pub const TRUTH_COLOR: Color = [0.05, 0.05, 0.07, 1.0];
/// Shaft radius of a sample's frame arrows (world units, unit sphere).
pub const SAMPLE_RADIUS: f32 = 0.0055;
/// Shaft radius of a bold mean frame.
pub const MEAN_RADIUS: f32 = 0.02;
/// The text of the truth's label.
pub const TRUTH_LABEL: &str = "truth";
/// The smallest image (width, height) the averaging layouts fit in.
pub const MIN_SIZE: (u32, u32) = (560, 300);

/// Refuses an image smaller than [`MIN_SIZE`], naming the size to use.
fn check_size(width: u32, height: u32) -> Result<()> {
    if width < MIN_SIZE.0 || height < MIN_SIZE.1 {
        return Err(crate::Error::input(format!(
            "--size {width}x{height} is too small for the averaging layout: give at least {}x{}",
            MIN_SIZE.0, MIN_SIZE.1
        )));
    }
    Ok(())
}

/// The label of a method, as drawn next to its frame and bar: its registry label
/// ([`Identified::identity`]).
pub fn method_label(method: MeanMethod) -> &'static str {
    method.identity().label
}

/// Text sizes of this layout's panels: the house sizes, kept a little larger on small images
/// (the 3D panel's labels and the bars' names must stay readable beside dense geometry).
struct Text {
    heading: f32,
    body: f32,
    small: f32,
}

impl Text {
    fn new(s: &Sizes) -> Self {
        Text {
            heading: s.heading.max(11.5),
            body: s.body.max(10.5),
            small: s.small.max(10.0),
        }
    }
}

fn to_f32(r: &Rotation3<f64>) -> Matrix3<f32> {
    r.matrix().map(|v| v as f32)
}

/// Frame `index` of the averaging animation at `width` x `height`.
///
/// Errors ([`crate::Error::Input`]) when the image is smaller than [`MIN_SIZE`].
pub fn draw_frame(scene: &MeanScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    check_size(width, height)?;
    let frame = scene.frame(index);
    let s = Sizes::for_height(height);
    let t = Text::new(&s);
    let (mut list, right) = sphere_page(
        scene,
        &frame,
        (width, height),
        &format!("Averaging {} noisy rotations", scene.params.samples),
        &subtitle(scene),
        (&s, &t),
    );

    let iterative: Vec<MeanMethod> = scene
        .means
        .iter()
        .map(|m| m.method)
        .filter(|m| crate::scene::mean::is_iterative(*m))
        .collect();
    // Right column: the error bars on top; below them the zoom on the x tips (when the image is
    // wide enough) beside the convergence plot.
    let bars_h = (right.h * 0.40).max(bar_rows_min_height(scene.means.len(), &t));
    error_bars(
        &mut list,
        scene,
        &frame,
        Rect::new(right.x, right.y, right.w, bars_h),
        &s,
        &t,
    );
    let bottom = Rect::new(
        right.x,
        right.y + bars_h + s.margin,
        right.w,
        right.h - bars_h - s.margin,
    );
    let zoom_w = if iterative.is_empty() {
        bottom.w
    } else {
        bottom.h.min(bottom.w * 0.5)
    };
    let show_zoom = width >= 900 && zoom_w >= 200.0;
    if show_zoom {
        x_tip_zoom(
            &mut list,
            scene,
            &frame,
            Rect::new(bottom.x, bottom.y, zoom_w, bottom.h),
            &s,
            &t,
        );
    }
    if !iterative.is_empty() {
        let rect = if show_zoom {
            Rect::new(
                bottom.x + zoom_w + s.margin,
                bottom.y,
                bottom.w - zoom_w - s.margin,
                bottom.h,
            )
        } else {
            bottom
        };
        convergence_plot(scene, &frame, rect, s.scale).draw(&mut list.overlay)?;
    }
    Ok(list)
}

/// "σ = 10° per axis · 6 of 40 outliers · seed 1".
fn subtitle(scene: &MeanScene) -> String {
    let p = &scene.params;
    format!(
        "noise σ = {}° per axis   {} of {} outliers   seed {}",
        trim_number(p.noise_deg),
        p.outliers,
        p.samples,
        p.seed
    )
}

/// A number with at most 2 decimals and no trailing zeros.
fn trim_number(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The page both averaging layouts start from: a `width` x `height` list with the [`header`]
/// row
/// (`title`, `right_text`) and the 3D panel of `frame` in the left [`columns`] column; returns the
/// list and the right column, which the caller fills.
fn sphere_page(
    scene: &MeanScene,
    frame: &MeanFrame,
    (width, height): (u32, u32),
    title: &str,
    right_text: &str,
    (s, t): (&Sizes, &Text),
) -> (DrawList, Rect) {
    let mut list = DrawList::new(width, height, style::BACKGROUND);
    let status_style = TextStyle::regular(t.body, style::MUTED_INK);
    let header_h = header::draw(&mut list, title, right_text, status_style, s).height;
    let (left, right) = columns(width as f32, height as f32, header_h, s);
    sphere_panel(&mut list, scene, frame, left, s, t);
    (list, right)
}

/// The 3D panel (left, about square) and the right column below the header.
fn columns(w: f32, h: f32, header_h: f32, s: &Sizes) -> (Rect, Rect) {
    let panel_h = h - header_h - s.margin;
    let panel_w = (w * 0.42).min(panel_h * 1.05);
    let left = Rect::new(s.margin, header_h, panel_w, panel_h);
    let right_x = left.x + left.w + s.margin;
    let right = Rect::new(right_x, header_h, w - right_x - s.margin, panel_h);
    (left, right)
}

/// What the 3D panel's top strip says at this frame.
fn stage_caption(scene: &MeanScene, frame: &MeanFrame) -> (String, Option<MeanMethod>) {
    let iterations = frame
        .stage
        .method()
        .and_then(|m| Some((m, scene.mean_of(m)?.iterations.as_ref()?, frame.iteration?)));
    match (frame.stage, iterations) {
        (Stage::Direct, _) => ("Closed-form means of the estimates".into(), None),
        (_, Some((method, it, k))) => {
            let name = if method == MeanMethod::Karcher {
                "Karcher"
            } else {
                "Weiszfeld median"
            };
            let step = it.step_norms.get(k).copied().unwrap_or(0.0);
            (
                format!(
                    "{name} iteration {k}/{}, ‖r‖ = {}",
                    it.iterations(),
                    format_step(step)
                ),
                Some(method),
            )
        }
        _ => ("Every mean, converged".into(), None),
    }
}

/// A step norm in radians, "1.2e-4 rad" style (0 as "0").
fn format_step(v: f64) -> String {
    if v == 0.0 {
        "0 rad".into()
    } else {
        format!("{v:.1e} rad").replace('-', "\u{2212}")
    }
}

/// The frames-at-the-origin panel: samples, truth, the means on screen, iterate paths, labels.
fn sphere_panel(list: &mut DrawList, scene: &MeanScene, frame: &MeanFrame, rect: Rect, s: &Sizes, t: &Text) {
    let title_h = t.heading + 14.0 * s.scale;
    let info_h = 2.0 * t.small + 14.0 * s.scale;
    let viewport = style::panel_strips(list, rect, title_h, info_h);
    let (caption, active) = stage_caption(scene, frame);
    let caption_color = active.map_or(style::INK, |m| m.identity().ink());
    list.overlay.text(
        caption,
        [rect.x + rect.w * 0.5, rect.y + title_h * 0.5],
        TextStyle::bold(t.heading, caption_color).anchored(Anchor::Center),
    );
    let camera = camera_for(&scene.params.truth, viewport.w / viewport.h);
    let mut scene3d = Scene3d::new(viewport, camera);
    scene3d.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut scene3d);
    let origin = Point3::origin();

    // Samples: faint frames and their tips.
    for sample in &scene.set.samples {
        let r = to_f32(&sample.rotation);
        if sample.is_outlier {
            let grey = triad(origin, &r, 1.0, SAMPLE_RADIUS, 1.0)
                .into_iter()
                .map(|mut m| {
                    m.color = OUTLIER_COLOR;
                    m
                });
            scene3d.meshes.extend(grey);
        } else {
            scene3d
                .meshes
                .extend(triad(origin, &r, 1.0, SAMPLE_RADIUS, SAMPLE_ALPHA));
        }
        for (axis, axis_color) in AXIS_COLORS.iter().enumerate() {
            let tip = Point3::from(r.column(axis).into_owned());
            let color = if sample.is_outlier {
                OUTLIER_COLOR
            } else {
                with_alpha(lighten(*axis_color, 0.2), 0.85)
            };
            scene3d.meshes.push(sphere(tip, 0.02, color));
        }
    }

    // The truth: long, thin, black.
    let truth = to_f32(&scene.params.truth);
    scene3d
        .meshes
        .extend(triad(origin, &truth, 1.22, 0.011, 1.0).into_iter().map(|mut m| {
            m.color = TRUTH_COLOR;
            m
        }));
    let mut labels = vec![(
        Point3::from(truth.column(0).into_owned() * 1.3),
        TRUTH_LABEL.to_string(),
        TRUTH_COLOR,
    )];

    // The means on screen: bold when current, thin otherwise.
    for mean in &scene.means {
        if !scene.shows(mean.method, frame) {
            continue;
        }
        let identity = mean.method.identity();
        let color = identity.color;
        let (rotation, _) = scene.shown_rotation(mean, frame);
        let r = to_f32(&rotation);
        let bold = match active {
            Some(m) => m == mean.method,
            None => true,
        };
        let (radius, alpha) = if bold { (MEAN_RADIUS, 1.0) } else { (0.008, 0.45) };
        scene3d
            .meshes
            .extend(triad(origin, &r, 1.0, radius, 1.0).into_iter().map(|mut m| {
                m.color = with_alpha(color, alpha);
                m
            }));
        if bold {
            let text = match (active, frame.iteration) {
                (Some(_), Some(k)) => format!("{} k = {k}", method_label(mean.method)),
                _ => method_label(mean.method).to_string(),
            };
            labels.push((
                Point3::from(r.column(0).into_owned() * 1.08),
                text,
                identity.ink(),
            ));
        }
        // The path of the iterates so far, during the method's own stage.
        if let (Some(it), Some(k), true) = (&mean.iterations, frame.iteration, active == Some(mean.method)) {
            for axis in 0..3 {
                let points: Vec<Point3<f32>> = it.iterates[..=k]
                    .iter()
                    .map(|q| Point3::from(to_f32(q).column(axis).into_owned()))
                    .collect();
                for p in &points {
                    scene3d.meshes.push(sphere(*p, 0.014, lighten(color, 0.25)));
                }
                if points.len() >= 2 {
                    scene3d.tubes.push(Tube {
                        points,
                        radius: 0.006,
                        color: lighten(color, 0.25),
                    });
                }
            }
        }
    }
    scene3d.meshes.push(sphere(origin, 0.04, style::INK));
    if let Some(centre) = camera.project(&Point3::origin(), &viewport) {
        let labels = labels
            .into_iter()
            .filter_map(|(p, text, color)| {
                camera
                    .project(&p, &viewport)
                    .map(|anchor| PendingLabel { anchor, text, color })
            })
            .collect();
        place_labels(list, &viewport, centre, labels, t.small);
    }
    list.scenes.push(scene3d);

    let inliers = scene.params.samples - scene.set.outlier_count();
    let outliers = scene.set.outlier_count();
    let lines = [
        if outliers > 0 {
            format!("faint frames: {inliers} estimates, dots: their axis tips; grey: {outliers} outliers")
        } else {
            format!("faint frames: {inliers} estimates, dots: their axis tips")
        },
        "long black frame: the truth   bold: the means, by method".to_string(),
    ];
    for (k, line) in lines.iter().enumerate() {
        // Shrunk to the panel's width where it would not fit.
        let (line, size) = fit_text(line, t.small, Weight::Regular, rect.w - 8.0, MIN_TEXT_PX);
        list.overlay.text(
            line,
            [
                rect.x + rect.w * 0.5,
                rect.y + rect.h - info_h + 5.0 * s.scale + k as f32 * (t.small + 4.0 * s.scale),
            ],
            TextStyle::regular(size, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
}

/// The shared sphere camera, orbited to the view (azimuth every 10 degrees, elevation 10 to
/// 40) in which the truth's three axes look longest: the largest smallest projected length
/// sqrt(1 - (a_i . d)^2) over the axes a_i, d the view direction; ties go to the house view
/// (azimuth 32, elevation 20).
pub fn camera_for(truth: &Rotation3<f64>, aspect: f32) -> Camera {
    let base = sphere_camera(aspect);
    let distance = (base.eye - base.target).norm();
    let r = to_f32(truth);
    let score = |az: f32, el: f32| {
        let d = Camera::orbit_direction(az, el);
        let shortest = (0..3)
            .map(|i| (1.0 - r.column(i).dot(&d).powi(2)).max(0.0).sqrt())
            .fold(f32::INFINITY, f32::min);
        shortest - 1e-4 * ((az - 32.0).abs() + (el - 20.0).abs())
    };
    let mut best = (32.0, 20.0, score(32.0, 20.0));
    for az in (0..36).map(|k| k as f32 * 10.0) {
        for el in [10.0, 20.0, 30.0, 40.0] {
            let sc = score(az, el);
            if sc > best.2 {
                best = (az, el, sc);
            }
        }
    }
    Camera::orbit(base.target, distance, best.0, best.1, base.fov_y_deg)
}

/// A label to place beside a point, in pixels.
struct PendingLabel {
    anchor: [f32; 2],
    text: String,
    color: Color,
}

/// Places labels beside their anchors on the side away from `centre` (right of anchors right
/// of it, left of the others), and moves each away from the centre vertically (up above it,
/// down below it) until no two overlap, inside `bounds`; labels nearer the centre are placed
/// first (inside the viewport `viewport`). A label moved away from its anchor gets a thin leader line.
fn place_labels(
    list: &mut DrawList,
    viewport: &Rect,
    centre: [f32; 2],
    labels: Vec<PendingLabel>,
    size: f32,
) {
    let line_h = measure("Ag", size, Weight::Bold)[1];
    let mut placed: Vec<(PendingLabel, [f32; 2], f32)> = labels
        .into_iter()
        .map(|l| {
            let w = measure(&l.text, size, Weight::Bold)[0];
            let anchor = l.anchor;
            (l, anchor, w)
        })
        .collect();
    placed.sort_by(|a, b| (a.1[1] - centre[1]).abs().total_cmp(&(b.1[1] - centre[1]).abs()));
    let (gap, h) = (2.0, line_h);
    let (top, bottom) = (viewport.y + 2.0, viewport.y + viewport.h - h - 2.0);
    let mut boxes: Vec<Rect> = Vec::new();
    for (label, anchor, w) in placed {
        let right = anchor[0] >= centre[0];
        let x = if right {
            anchor[0] + 6.0
        } else {
            anchor[0] - 6.0 - w
        };
        let x = x.min(viewport.x + viewport.w - w - 4.0).max(viewport.x + 4.0);
        let up = anchor[1] < centre[1];
        let mut y = (anchor[1] - h * 0.5).clamp(top, bottom);
        let overlaps = |y: f32, b: &Rect| {
            x < b.x + b.w + gap && b.x < x + w + gap && y < b.y + b.h + gap && b.y < y + h + gap
        };
        // Step past every box it overlaps, away from the centre; turn round at the viewport's edge.
        let mut direction_up = up;
        for _ in 0..2 * boxes.len() + 2 {
            let Some(b) = boxes.iter().find(|b| overlaps(y, b)) else {
                break;
            };
            y = if direction_up {
                b.y - gap - h
            } else {
                b.y + b.h + gap
            };
            if y < top || y > bottom {
                direction_up = !direction_up;
                y = y.clamp(top, bottom);
            }
        }
        boxes.push(Rect::new(x, y, w, h));
        let centre_y = y + h * 0.5;
        if (centre_y - anchor[1]).abs() > h * 0.6 {
            let end_x = if right { x - 1.0 } else { x + w + 1.0 };
            list.overlay
                .line(vec![anchor, [end_x, centre_y]], 1.0, with_alpha(label.color, 0.7));
        }
        list.overlay.rects.push((
            Rect::new(x - 2.0, y, w + 4.0, h),
            with_alpha(style::PANEL_BACKGROUND, 0.8),
        ));
        list.overlay
            .text(label.text, [x, y], TextStyle::bold(size, label.color));
    }
}

/// Where the x tip of `r` lies seen from the truth's x tip, in degrees: the angles
/// (atan2(p . u, p . t), atan2(p . v, p . t)) of p = R e_x towards u = R_truth e_y and
/// v = R_truth e_z, t = R_truth e_x. `None` on the far hemisphere (p . t <= 0).
pub fn x_tip_offset(truth: &Rotation3<f64>, r: &Rotation3<f64>) -> Option<[f64; 2]> {
    let p = r.matrix().column(0).into_owned();
    let m = truth.matrix();
    let depth = p.dot(&m.column(0));
    (depth > 0.0).then(|| {
        [
            p.dot(&m.column(1)).atan2(depth).to_degrees(),
            p.dot(&m.column(2)).atan2(depth).to_degrees(),
        ]
    })
}

/// The zoom's half-width in degrees: every mean and iterate within 3/4 of it, a 1-2-5 value,
/// at least 1 degree; fixed for the whole animation.
fn zoom_half_width(scene: &MeanScene) -> f64 {
    let truth = &scene.params.truth;
    let largest = scene
        .means
        .iter()
        .flat_map(|m| {
            std::iter::once(m.rotation).chain(m.iterations.iter().flat_map(|it| it.iterates.iter().copied()))
        })
        .filter_map(|r| x_tip_offset(truth, &r))
        .map(|o| o[0].abs().max(o[1].abs()))
        .fold(0.0f64, f64::max);
    let wanted = (largest / 0.75).max(1.0);
    let step = nice_step(wanted, 1);
    (wanted / step).ceil() * step
}

/// The x tips near the truth's, magnified: samples as dots (outliers grey), the truth as a
/// cross, the means on screen as labelled dots, and during an iterative stage the path of its
/// iterates so far.
fn x_tip_zoom(list: &mut DrawList, scene: &MeanScene, frame: &MeanFrame, rect: Rect, s: &Sizes, t: &Text) {
    let truth = scene.params.truth;
    let half = zoom_half_width(scene);
    let pad = 8.0 * s.scale.max(0.6);
    let tick_w = measure(&format!("−{}", trim_number(half)), t.small, Weight::Regular)[0] + 6.0;
    let o = &mut list.overlay;
    o.rects.push((rect, style::PANEL_BACKGROUND));
    o.text(
        "x-axis tips, zoomed on the truth's",
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(t.body, style::INK).anchored(Anchor::TopCenter),
    );
    let top = rect.y + pad + t.body + 8.0;
    let side = (rect.w - 2.0 * pad - tick_w).min(rect.y + rect.h - pad - 2.0 * t.small - 10.0 - top);
    let area = Rect::new(
        rect.x + pad + tick_w + (rect.w - 2.0 * pad - tick_w - side) * 0.5,
        top,
        side,
        side,
    );
    let to_px = |d: [f64; 2]| -> [f32; 2] {
        [
            area.x + ((d[0] / half + 1.0) * 0.5) as f32 * side,
            area.y + ((1.0 - d[1] / half) * 0.5) as f32 * side,
        ]
    };
    let inside = |d: &[f64; 2]| d[0].abs() <= half && d[1].abs() <= half;
    // Grid, frame, ticks.
    let step = nice_step(half, 2);
    for k in super::plot::ticks_in(-half, half, step) {
        let [x, y] = to_px([k, k]);
        let grid = if k == 0.0 {
            style::GUIDE
        } else {
            [0.92, 0.93, 0.95, 1.0]
        };
        o.line(vec![[x, area.y], [x, area.y + side]], 1.0, grid);
        o.line(vec![[area.x, y], [area.x + side, y]], 1.0, grid);
        let label = trim_number(k).replace('-', "\u{2212}");
        o.text(
            label.clone(),
            [x, area.y + side + 3.0],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
        o.text(
            label,
            [area.x - 4.0, y],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::CenterRight),
        );
    }
    let (x0, y0, x1, y1) = (area.x, area.y, area.x + side, area.y + side);
    o.line(
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]],
        1.0,
        style::MUTED_INK,
    );
    o.text(
        "degrees towards the truth's y axis →   (↑ towards z)",
        [area.x + side * 0.5, area.y + side + t.small + 6.0],
        TextStyle::regular(t.small, style::INK).anchored(Anchor::TopCenter),
    );
    let dot = |o: &mut super::Overlay, p: [f32; 2], d: f32, c: Color| {
        o.line(vec![[p[0] - 0.25, p[1]], [p[0] + 0.25, p[1]]], d, c);
    };
    for sample in &scene.set.samples {
        if let Some(d) = x_tip_offset(&truth, &sample.rotation).filter(inside) {
            let c = if sample.is_outlier {
                OUTLIER_COLOR
            } else {
                with_alpha(lighten(AXIS_COLORS[0], 0.3), 0.7)
            };
            dot(o, to_px(d), 5.0 * s.scale.max(0.7), c);
        }
    }
    let centre = to_px([0.0, 0.0]);
    let arm = 7.0 * s.scale.max(0.7);
    o.line(
        vec![[centre[0] - arm, centre[1]], [centre[0] + arm, centre[1]]],
        2.5,
        TRUTH_COLOR,
    );
    o.line(
        vec![[centre[0], centre[1] - arm], [centre[0], centre[1] + arm]],
        2.5,
        TRUTH_COLOR,
    );
    let active = frame.stage.method();
    let mut labels = vec![PendingLabel {
        anchor: [centre[0] + arm * 0.5, centre[1] - arm * 0.5],
        text: TRUTH_LABEL.into(),
        color: TRUTH_COLOR,
    }];
    for mean in &scene.means {
        if !scene.shows(mean.method, frame) {
            continue;
        }
        let identity = mean.method.identity();
        let color = identity.color;
        let bold = active.is_none_or(|m| m == mean.method);
        if let (Some(it), Some(k), true) = (&mean.iterations, frame.iteration, active == Some(mean.method)) {
            let path: Vec<[f32; 2]> = it.iterates[..=k]
                .iter()
                .filter_map(|r| x_tip_offset(&truth, r))
                .map(to_px)
                .collect();
            if path.len() >= 2 {
                o.line(path.clone(), 1.5, lighten(color, 0.2));
            }
            for p in path {
                dot(o, p, 5.0, lighten(color, 0.2));
            }
        }
        let (rotation, _) = scene.shown_rotation(mean, frame);
        if let Some(d) = x_tip_offset(&truth, &rotation).filter(inside) {
            let p = to_px(d);
            if bold {
                dot(o, p, 11.0, style::PANEL_BACKGROUND);
                dot(o, p, 8.0, color);
                labels.push(PendingLabel {
                    anchor: p,
                    text: identity.label.to_string(),
                    color: identity.ink(),
                });
            } else {
                dot(o, p, 7.0, with_alpha(color, 0.6));
            }
        }
    }
    place_labels(list, &area, centre, labels, t.small);
}

/// The height the bar panel needs for `rows` methods at the smallest row height.
fn bar_rows_min_height(rows: usize, t: &Text) -> f32 {
    let title = t.heading + 16.0;
    title + rows as f32 * (t.small + 6.0) + 26.0
}

/// The largest error any bar shows over the whole animation (means and every iterate), degrees.
fn bar_scale_deg(scene: &MeanScene) -> f64 {
    let largest = scene
        .means
        .iter()
        .flat_map(|m| {
            let iterates = m
                .iterations
                .iter()
                .flat_map(|it| it.iterates.iter())
                .map(|r| crate::so3::metrics::geodesic(&scene.params.truth, r));
            std::iter::once(m.error).chain(iterates)
        })
        .fold(0.0f64, f64::max)
        .to_degrees();
    if largest <= 0.0 {
        return 1.0;
    }
    let step = nice_step(largest, 4);
    (largest / step).ceil() * step
}

/// One horizontal bar per method: d_R(truth, mean) in degrees (the current iterate's during an
/// iterative stage; "not yet" before it).
fn error_bars(list: &mut DrawList, scene: &MeanScene, frame: &MeanFrame, rect: Rect, s: &Sizes, t: &Text) {
    let o = &mut list.overlay;
    o.rects.push((rect, style::PANEL_BACKGROUND));
    let pad = 10.0 * s.scale.max(0.6);
    o.text(
        "Geodesic error to the truth, d(R̄, R_truth)",
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(t.heading, style::INK).anchored(Anchor::TopCenter),
    );
    let top = rect.y + pad + t.heading + 10.0 * s.scale;
    let axis_h = t.small + 8.0;
    let n = scene.means.len().max(1);
    let row_h = ((rect.y + rect.h - pad - axis_h - top) / n as f32).min(34.0 * s.scale.max(0.6));
    let name_w = scene
        .means
        .iter()
        .map(|m| measure(method_label(m.method), t.body, Weight::Regular)[0])
        .fold(0.0, f32::max);
    let value_w = measure("888.88°", t.body, Weight::Regular)[0];
    let bar_x = rect.x + pad + name_w + 10.0;
    let bar_w = (rect.x + rect.w - pad - value_w - 8.0 - bar_x).max(10.0);
    let scale = bar_scale_deg(scene);
    for (i, mean) in scene.means.iter().enumerate() {
        let y = top + i as f32 * row_h;
        let color = mean.method.identity().color;
        o.text(
            method_label(mean.method),
            [bar_x - 10.0, y + row_h * 0.5],
            TextStyle::regular(t.body, style::INK).anchored(Anchor::CenterRight),
        );
        if !scene.shows(mean.method, frame) {
            o.text(
                "its iterations come next",
                [bar_x, y + row_h * 0.5],
                TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::CenterLeft),
            );
            continue;
        }
        let (_, error) = scene.shown_rotation(mean, frame);
        let deg = error.to_degrees();
        let len = (bar_w * (deg / scale) as f32).clamp(0.0, bar_w);
        o.rects.push((
            Rect::new(bar_x, y + row_h * 0.2, len.max(1.0), row_h * 0.6),
            color,
        ));
        o.text(
            format!("{deg:.2}°"),
            [bar_x + len + 6.0, y + row_h * 0.5],
            TextStyle::regular(t.body, style::INK).anchored(Anchor::CenterLeft),
        );
    }
    // A degree axis under the bars.
    let axis_y = top + n as f32 * row_h + 2.0;
    o.line(
        vec![[bar_x, axis_y], [bar_x + bar_w, axis_y]],
        1.0,
        style::MUTED_INK,
    );
    let step = nice_step(scale, 4);
    let ticks = (scale / step).round() as usize;
    for k in 0..=ticks {
        let v = k as f64 * step;
        let x = bar_x + bar_w * (v / scale) as f32;
        o.line(vec![[x, axis_y], [x, axis_y + 4.0]], 1.0, style::MUTED_INK);
        o.text(
            format!("{}°", trim_number(v)),
            [x, axis_y + 5.0],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
}

/// The step norm |r| of each iterative method against the iteration, log y, cursor at the
/// iterate shown.
fn convergence_plot(scene: &MeanScene, frame: &MeanFrame, rect: Rect, scale: f32) -> Plot {
    let mut plot = Plot::new(rect, "Step norm ‖r‖ of the iterations");
    plot.scale = scale;
    plot.x_label = "iteration k".into();
    plot.y_label = "‖r‖ (rad)".into();
    plot.log_y = true;
    // Both curves fall from the top-left corner, so the top-right one is free.
    plot.legend = LegendPlacement::Inside(super::plot::Corner::TopRight);
    for mean in &scene.means {
        if let Some(it) = &mean.iterations {
            let points = it
                .step_norms
                .iter()
                .enumerate()
                .map(|(k, v)| [k as f64, *v])
                .collect();
            let name = if mean.method == MeanMethod::Karcher {
                "Karcher (Manton)"
            } else {
                "median (Weiszfeld)"
            };
            plot.series
                .push(Series::new(name, mean.method.identity().color, points));
        }
    }
    plot.cursor_x = frame.iteration.map(|k| k as f64);
    plot
}

/// Frame `index` of `count` of the noise sweep: the 3D panel of the samples at the frame's
/// noise level with their converged means, and each method's mean error against the noise with
/// a cursor at that level.
pub fn draw_sweep_frame(
    sweep: &NoiseSweep,
    index: usize,
    count: usize,
    width: u32,
    height: u32,
) -> Result<DrawList> {
    check_size(width, height)?;
    let noise = sweep.noise_at(index, count);
    let mut params = sweep.params.clone();
    params.noise_deg = noise;
    let scene = MeanScene::new(params, 1)?;
    let frame = scene.frame(0);
    let s = Sizes::for_height(height);
    let t = Text::new(&s);
    let (mut list, right) = sphere_page(
        &scene,
        &frame,
        (width, height),
        "Averaging error against the noise",
        &format!(
            "{} estimates, {} outliers, mean over {} seeded sets per level",
            sweep.params.samples,
            sweep.params.outliers,
            crate::scene::mean::SWEEP_TRIALS
        ),
        (&s, &t),
    );
    let mut plot = Plot::new(right, format!("Mean geodesic error, σ = {noise:.1}°"));
    plot.scale = s.scale;
    plot.x_label = "noise σ per axis (degrees)".into();
    plot.y_label = "error (degrees)".into();
    plot.x_range = Some((0.0, sweep.max_noise_deg()));
    plot.legend = LegendPlacement::Inside(super::plot::Corner::TopLeft);
    for (method, errors) in sweep.params.methods.iter().zip(&sweep.errors_deg) {
        let points = sweep
            .levels_deg
            .iter()
            .zip(errors)
            .map(|(l, e)| [*l, e.unwrap_or(f64::NAN)])
            .collect();
        plot.series.push(Series::new(
            method_label(*method),
            method.identity().color,
            points,
        ));
    }
    plot.cursor_x = Some(noise);
    plot.draw(&mut list.overlay)?;
    Ok(list)
}
