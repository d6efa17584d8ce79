//! The se3 layout: a rigid body moved from T1 to T2 along the lecture's twist path and along the
//! true SE(3) geodesic (the screw motion), in sync, drawn from an [`Se3Scene`].
//!
//! One frame shows, at the frame's l:
//! - the 3D view: both bodies (the lecture's in its colour, the screw's in its), each with its
//!   frame triad; the start and end poses as translucent ghosts; the trail of each body's origin
//!   (a straight line for the lecture, a helix about the screw axis for the screw) and of a point
//!   on its wing, the whole path faint and the part travelled solid; the screw axis with its
//!   direction;
//! - the info lines: both formulas, (omega, t), rho = V^-1 t, the axis, the angle and the pitch;
//! - the distance between the two bodies against l (the same for every point of the body, as
//!   the rotations agree), with a cursor at the frame's l.
//!
//! Landscape (width / height at least [`LANDSCAPE_ASPECT`]): the view on the left, the info
//! lines and the plot on the right; otherwise the view on top, then the lines, then the plot.

use super::gimbal::layout::design_height;
use super::gimbal::panels::degrees;
use super::header::{self, HeaderLayout};
use super::identity::Identified;
use super::labels::{PointLabel, place_labels};
use super::plot::{Plot, Series};
use super::primitives::{arrow, ground_grid, oriented_body, sphere, triad};
use super::style::{self, MUTED_INK, Sizes, lighten, with_alpha};
use super::text::{MIN_TEXT_PX, TextStyle, fit_text};
use super::{Anchor, Camera, Color, DrawList, Rect, Scene3d, Tube};
use crate::scene::se3::{Se3Path, Se3Sample, Se3Scene};

pub mod compose;
use crate::{Error, Result};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// The header's title.
pub const TITLE: &str = "Rigid motion: the lecture's twist and the SE(3) screw";

/// From this width / height on the info lines and the plot go beside the view.
pub const LANDSCAPE_ASPECT: f32 = 1.3;

/// The smallest side of the 3D view, in pixels.
pub const MIN_VIEW_PX: f32 = 80.0;

/// Where everything goes: a pure function of the image size and the texts.
#[derive(Clone, Debug)]
pub struct Se3Layout {
    pub sizes: Sizes,
    pub header: HeaderLayout,
    pub view: Rect,
    pub info: Rect,
    pub plot: Rect,
    pub landscape: bool,
    widest_info: f32,
}

impl Se3Layout {
    /// The layout of `width` x `height` with the header's widest status, `lines` info lines of
    /// which the widest is `widest_info` px wide at the house small size.
    pub fn new(width: u32, height: u32, widest_status: &str, lines: usize, widest_info: f32) -> Self {
        Se3Layout::titled(TITLE, width, height, widest_status, lines, widest_info)
    }

    /// [`Se3Layout::new`] under another header title (`jacobian --null-space` lays its one view,
    /// its lines and its plot out this way).
    pub fn titled(
        title: &str,
        width: u32,
        height: u32,
        widest_status: &str,
        lines: usize,
        widest_info: f32,
    ) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let (w, h) = (width as f32, height as f32);
        let header = header::layout(w, title, widest_status, &status_style(&sizes), &sizes);
        let m = sizes.margin.max(4.0);
        let top = header.height;
        let (cw, ch) = (w - 2.0 * m, h - top - m);
        let info_h = info_lines_height(&sizes, lines);
        let landscape = w / h >= LANDSCAPE_ASPECT;
        let (view, info, plot) = if landscape {
            let vw = (cw * 0.58).round();
            let side = Rect::new(m + vw + m, top, cw - vw - m, ch);
            (
                Rect::new(m, top, vw, ch),
                Rect::new(side.x, side.y, side.w, info_h),
                Rect::new(side.x, side.y + info_h + m, side.w, side.h - info_h - m),
            )
        } else {
            let plot_h = (ch * 0.3).round();
            let view_h = ch - plot_h - info_h - 2.0 * m;
            (
                Rect::new(m, top, cw, view_h),
                Rect::new(m, top + view_h + m, cw, info_h),
                Rect::new(m, top + view_h + info_h + 2.0 * m, cw, plot_h),
            )
        };
        Se3Layout {
            sizes,
            header,
            view,
            info,
            plot,
            landscape,
            widest_info,
        }
    }

    /// An error naming the first part too small: the view under [`MIN_VIEW_PX`] on a side, or
    /// info lines that do not fit their width even at the text floor.
    pub fn check(&self) -> Result<()> {
        check_view_and_info(
            "se3",
            self.view,
            MIN_VIEW_PX,
            self.info,
            self.widest_info,
            &self.sizes,
        )
    }
}

/// An error naming the first part of the `mode` layout too small: the 3D `view` under `min_view`
/// px on a side, or info lines whose widest shorter wording (`widest_info` px at the house small
/// size of `s`) does not fit the `info` strip even at the text floor.
pub(super) fn check_view_and_info(
    mode: &str,
    view: Rect,
    min_view: f32,
    info: Rect,
    widest_info: f32,
    s: &Sizes,
) -> Result<()> {
    if view.w < min_view || view.h < min_view {
        return Err(Error::input(format!(
            "the {mode} view {:.0}x{:.0} is under {min_view} px on a side",
            view.w, view.h
        )));
    }
    if widest_info * MIN_TEXT_PX / s.small > info.w - 8.0 * s.scale {
        return Err(Error::input(format!(
            "the {mode} info lines do not fit their {:.0} px even at the text floor",
            info.w
        )));
    }
    Ok(())
}

fn status_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

fn status_text(lambda: f64, distance: f64) -> String {
    format!("λ = {lambda:.3}    bodies {} apart", number(distance, 3))
}

/// `value` with `decimals` decimals, a true minus sign and no negative zero.
pub(super) fn number(value: f64, decimals: usize) -> String {
    degrees(value, decimals).trim_end_matches('°').to_owned()
}

/// (x, y, z) with `decimals` decimals each ([`number`]).
pub(super) fn vector(v: &Vector3<f64>, decimals: usize) -> String {
    format!(
        "({}, {}, {})",
        number(v.x, decimals),
        number(v.y, decimals),
        number(v.z, decimals)
    )
}

/// One info line: an optional swatch, the text (a longer and a shorter wording) and its colour.
pub(super) struct InfoLine {
    pub(super) swatch: Option<Color>,
    pub(super) texts: [String; 2],
    pub(super) color: Color,
}

impl InfoLine {
    /// A line without a swatch.
    pub(super) fn plain(texts: [String; 2], color: Color) -> InfoLine {
        InfoLine {
            swatch: None,
            texts,
            color,
        }
    }
}

fn line(texts: [String; 2], color: Color) -> InfoLine {
    InfoLine::plain(texts, color)
}

/// The height of a line of info text at the house sizes `s`.
fn info_line_height(s: &Sizes) -> f32 {
    (s.small * 1.25).max(MIN_TEXT_PX * 1.25)
}

/// The height of a strip of `lines` info lines.
pub(super) fn info_lines_height(s: &Sizes, lines: usize) -> f32 {
    lines as f32 * info_line_height(s) + 8.0 * s.scale
}

/// Paints `lines` into `rect` on the panel background, each in its longer wording where that
/// fits at 85 % of the small size, else the shorter one shrunk to the text floor; an error when
/// a shorter wording does not fit even there.
pub(super) fn paint_info_lines(list: &mut DrawList, rect: Rect, lines: &[InfoLine], s: &Sizes) -> Result<()> {
    list.overlay.rects.push((rect, style::PANEL_BACKGROUND));
    let pad = 6.0 * s.scale;
    let max_w = rect.w - 2.0 * pad;
    let line_h = info_line_height(s);
    let weight = super::Weight::Regular;
    for (k, info) in lines.iter().enumerate() {
        let y = rect.y + 4.0 * s.scale + k as f32 * line_h;
        let room = swatch_room(s.small, info);
        if let Some(c) = info.swatch {
            let side = s.small * 0.7;
            list.overlay
                .rects
                .push((Rect::new(rect.x + pad, y + (s.small - side) * 0.5, side, side), c));
        }
        let long = fit_text(&info.texts[0], s.small, weight, max_w - room, s.small * 0.85);
        let (text, px) = if long.0 == info.texts[0] {
            long
        } else {
            fit_text(&info.texts[1], s.small, weight, max_w - room, MIN_TEXT_PX)
        };
        if text != info.texts[1] && text != info.texts[0] {
            return Err(Error::input(format!(
                "the info line {:?} does not fit {max_w:.0} px even at the text floor",
                info.texts[1]
            )));
        }
        list.overlay.text(
            text,
            [rect.x + pad + room, y],
            TextStyle::regular(px, info.color).anchored(Anchor::TopLeft),
        );
    }
    Ok(())
}

/// A ground grid under a view: `reach` to each side of `target` (rounded to the grid's step), at
/// height `floor_z`, lines scaled to the body size `unit`.
pub(super) fn add_ground(view: &mut Scene3d, target: Point3<f32>, reach: f32, floor_z: f32, unit: f32) {
    let spacing = crate::draw::plot::nice_step(f64::from(reach), 4) as f32;
    let cells = ((2.0 * reach / spacing).ceil() as usize).clamp(2, 40);
    let shift = Vector3::new(
        (target.x / spacing).round() * spacing,
        (target.y / spacing).round() * spacing,
        floor_z,
    );
    for mut tube in ground_grid(0.0, cells, spacing, 0.006 * unit, style::GUIDE) {
        for p in &mut tube.points {
            *p += shift;
        }
        view.tubes.push(tube);
    }
}

/// The info lines of `scene` (the same on every frame).
fn info_lines(scene: &Se3Scene) -> Vec<InfoLine> {
    let lecture = Se3Path::Lecture.identity();
    let screw = Se3Path::Screw.identity();
    let tw = &scene.twist;
    let sc = &scene.screw;
    let mut lines = vec![
        InfoLine {
            swatch: Some(lecture.color),
            texts: [
                "lecture: T₁ [e^(λω̂) λt; 0 1], the origin on a straight line".into(),
                "lecture: T₁ [e^(λω̂) λt; 0 1]".into(),
            ],
            color: lecture.ink(),
        },
        InfoLine {
            swatch: Some(screw.color),
            texts: [
                "screw: T₁ exp(λ log(T₁⁻¹T₂)), the origin on a helix".into(),
                "screw: T₁ exp(λ log(T₁⁻¹T₂))".into(),
            ],
            color: screw.ink(),
        },
        line(
            [
                format!(
                    "T₁⁻¹T₂: ω = {}, |ω| = {}, t = {}",
                    vector(&tw.omega, 2),
                    degrees(sc.angle.to_degrees(), 1),
                    vector(&tw.t, 2)
                ),
                format!("ω = {}, t = {}", vector(&tw.omega, 2), vector(&tw.t, 2)),
            ],
            style::INK,
        ),
        line(
            [
                format!("true log: ρ = V(ω)⁻¹ t = {}", vector(&scene.tangent.rho, 2)),
                format!("ρ = V⁻¹t = {}", vector(&scene.tangent.rho, 2)),
            ],
            style::INK,
        ),
    ];
    match (sc.direction, sc.pitch) {
        (Some(d), Some(h)) => {
            lines.push(line(
                [
                    format!(
                        "screw axis through {} along {}",
                        vector(&sc.point.coords, 2),
                        vector(&d, 2)
                    ),
                    format!("axis {} along {}", vector(&sc.point.coords, 1), vector(&d, 2)),
                ],
                style::INK,
            ));
            lines.push(line(
                [
                    format!(
                        "pitch h = ω·ρ / |ω|² = {} per rad: {} along the axis",
                        number(h, 3),
                        number(sc.translation_along_axis, 3)
                    ),
                    format!("pitch h = {} per rad", number(h, 3)),
                ],
                style::INK,
            ));
        }
        (Some(_), None) => lines.push(line(
            [
                "no rotation: both paths are the same straight translation".into(),
                "no rotation: the paths coincide".into(),
            ],
            style::INK,
        )),
        _ => lines.push(line(
            ["T₁ = T₂: no motion".into(), "no motion".into()],
            style::INK,
        )),
    }
    lines.push(line(
        [
            "same rotation at every λ: every body point is the plotted distance apart".into(),
            "same rotation at every λ".into(),
        ],
        MUTED_INK,
    ));
    lines
}

/// What the 3D view frames and the world sizes it draws with.
#[derive(Clone, Debug)]
struct World {
    camera: Camera,
    /// The body's length.
    unit: f32,
    floor_z: f32,
    /// The radius of the framed points about their centre: the ground grid's half-width.
    reach: f32,
    /// The screw axis segment drawn, from and to; `None` for no rotation or an axis far
    /// outside the view.
    axis: Option<(Point3<f32>, Point3<f32>)>,
}

/// Azimuth and elevation (degrees) of the se3 camera.
pub const VIEW_ANGLES: (f32, f32) = (-58.0, 24.0);

/// A world point in the drawing's single precision.
pub(super) fn point(p: &Point3<f64>) -> Point3<f32> {
    p.map(|v| v as f32)
}

impl World {
    fn new(scene: &Se3Scene, aspect: f32) -> World {
        let size = scene.body_size;
        let b = scene.body_point();
        let mut points: Vec<Point3<f64>> = Vec::new();
        for s in &scene.dense {
            for pose in [&s.lecture, &s.screw] {
                points.push(Point3::from(pose.translation.vector));
                points.push(pose * b);
            }
        }
        let (mut lo, mut hi) = (points[0].coords, points[0].coords);
        for p in &points {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let center = (lo + hi) * 0.5;
        let radius = points
            .iter()
            .map(|p| (p.coords - center).norm())
            .fold(0.0, f64::max)
            + 0.6 * size;
        let axis = match (scene.screw.direction, scene.screw.pitch) {
            (Some(d), Some(_)) => {
                let q = scene.screw.point.coords;
                let off = (center - q) - d * d.dot(&(center - q));
                (off.norm() < 2.0 * radius).then(|| {
                    let along = |p: &Vector3<f64>| d.dot(&(p - q));
                    let (s0, s1) = points.iter().fold((f64::MAX, f64::MIN), |(a, z), p| {
                        (a.min(along(&p.coords)), z.max(along(&p.coords)))
                    });
                    let margin = 0.5 * size;
                    (
                        point(&Point3::from(q + d * (s0 - margin))),
                        point(&Point3::from(q + d * (s1 + margin))),
                    )
                })
            }
            _ => None,
        };
        // Every trail point, and each end pose widened by the body's size.
        let mut framed: Vec<Point3<f32>> = points.iter().map(point).collect();
        for pose in [&scene.from, &scene.to] {
            let o = point(&Point3::from(pose.translation.vector));
            for d in [
                Vector3::x(),
                -Vector3::x(),
                Vector3::y(),
                -Vector3::y(),
                Vector3::z(),
                -Vector3::z(),
            ] {
                framed.push(o + d * (0.5 * size as f32));
            }
        }
        framed.extend(axis.iter().flat_map(|(a, b)| [*a, *b]));
        let camera = Camera::framing(&framed, VIEW_ANGLES.0, VIEW_ANGLES.1, 30.0, aspect, 0.9);
        World {
            camera,
            unit: size as f32,
            floor_z: (lo.z - 0.35 * size) as f32,
            reach: radius as f32,
            axis,
        }
    }
}

/// An se3 scene drawn at one image size, its layout and camera made once for every frame.
#[derive(Clone, Debug)]
pub struct Se3Drawing {
    scene: Se3Scene,
    layout: Se3Layout,
    world: World,
    width: u32,
    height: u32,
}

impl Se3Drawing {
    /// `scene` at `width` x `height`.
    pub fn new(scene: Se3Scene, width: u32, height: u32) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let lines = info_lines(&scene);
        let widest_info = widest_short_wording(&lines, &sizes);
        let widest_status = status_text(0.0, scene.largest_distance().0.max(10.0));
        let layout = Se3Layout::new(width, height, &widest_status, lines.len(), widest_info);
        let world = World::new(&scene, layout.view.w / layout.view.h.max(1.0));
        Se3Drawing {
            scene,
            layout,
            world,
            width,
            height,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &Se3Scene {
        &self.scene
    }

    /// Where everything goes.
    pub fn layout(&self) -> &Se3Layout {
        &self.layout
    }

    fn lay_out_frame(&self, index: usize) -> Result<DrawList> {
        let l = &self.layout;
        l.check()?;
        let s = &l.sizes;
        let sample = self.scene.frame(index);
        let mut list = DrawList::new(self.width, self.height, style::BACKGROUND);
        header::paint(
            &mut list,
            &l.header,
            &status_text(sample.lambda, sample.distance()),
            status_style(s),
            s,
        );
        self.draw_view(&mut list, &sample);
        self.draw_info(&mut list)?;
        self.draw_plot(&mut list, &sample)?;
        Ok(list)
    }

    fn draw_view(&self, list: &mut DrawList, sample: &Se3Sample) {
        let w = &self.world;
        let u = w.unit;
        let viewport = self.layout.view;
        let mut view = Scene3d::new(viewport, w.camera);
        view.background = Some(style::PANEL_BACKGROUND);
        add_ground(&mut view, w.camera.target, w.reach, w.floor_z, u);
        // Ghosts of the ends.
        let ghost = with_alpha(style::MUTED_INK, 0.22);
        for pose in [&self.scene.from, &self.scene.to] {
            let (o, r) = placed(pose);
            view.meshes.extend(oriented_body(o, &r, u, ghost));
        }
        if let Some((a, b)) = w.axis {
            view.meshes
                .extend(arrow(a, b, 0.012 * u, with_alpha(style::INK, 0.8)));
        }
        let body_point = self.scene.body_point();
        let met = sample.distance() < 1e-3 * self.scene.body_size;
        for path in Se3Path::BOTH {
            let color = path.identity().color;
            let trail = |f: &dyn Fn(&Isometry3<f64>) -> Point3<f64>, upto: bool| -> Vec<Point3<f32>> {
                self.scene
                    .dense
                    .iter()
                    .filter(|d| !upto || d.lambda <= sample.lambda)
                    .map(|d| point(&f(path.pose(d))))
                    .chain(upto.then(|| point(&f(path.pose(sample)))))
                    .collect()
            };
            let origin = |p: &Isometry3<f64>| Point3::from(p.translation.vector);
            let wing = |p: &Isometry3<f64>| p * body_point;
            for (f, radius, tone) in [
                (
                    &origin as &dyn Fn(&Isometry3<f64>) -> Point3<f64>,
                    0.016 * u,
                    color,
                ),
                (&wing, 0.011 * u, lighten(color, 0.35)),
            ] {
                view.tubes.push(Tube {
                    points: trail(f, false),
                    radius: radius * 0.6,
                    color: with_alpha(tone, 0.28),
                });
                let done = trail(f, true);
                if done.len() >= 2 {
                    view.tubes.push(Tube {
                        points: done,
                        radius,
                        color: tone,
                    });
                }
            }
            let pose = path.pose(sample);
            let (o, r) = placed(pose);
            // Where the bodies meet (both ends), one body in the house colour.
            let body_color = if met { style::BODY } else { color };
            if !met || path == Se3Path::Screw {
                view.meshes.extend(oriented_body(o, &r, u, body_color));
                view.meshes.extend(triad(o, &r, 0.55 * u, 0.014 * u, 1.0));
            }
            view.meshes
                .push(sphere(point(&(pose * body_point)), 0.03 * u, lighten(color, 0.2)));
        }
        let mut labels = Vec::new();
        for (name, pose) in [("T₁", &self.scene.from), ("T₂", &self.scene.to)] {
            if let Some(at) = w.camera.project(&placed(pose).0, &viewport) {
                labels.push(PointLabel {
                    anchor: at,
                    text: name.into(),
                    color: style::INK,
                });
            }
        }
        if let Some((_, b)) = w.axis
            && let Some(at) = w.camera.project(&b, &viewport)
        {
            labels.push(PointLabel {
                anchor: at,
                text: "screw axis".into(),
                color: style::INK,
            });
        }
        list.scenes.push(view);
        let centre = [viewport.x + viewport.w * 0.5, viewport.y + viewport.h * 0.5];
        place_labels(
            &mut list.overlay,
            &viewport,
            centre,
            labels,
            self.layout.sizes.small,
        );
    }

    fn draw_info(&self, list: &mut DrawList) -> Result<()> {
        paint_info_lines(
            list,
            self.layout.info,
            &info_lines(&self.scene),
            &self.layout.sizes,
        )
    }

    fn draw_plot(&self, list: &mut DrawList, sample: &Se3Sample) -> Result<()> {
        let s = &self.layout.sizes;
        let mut plot = Plot::new(self.layout.plot, "Distance between the two bodies");
        plot.short_titles = vec!["Distance apart".into()];
        plot.x_label = "λ".into();
        plot.y_label = "|o_lecture − o_screw|".into();
        plot.x_range = Some((0.0, 1.0));
        plot.cursor_x = Some(sample.lambda);
        plot.scale = s.scale;
        plot.legend = super::plot::LegendPlacement::Hidden;
        let largest = self.scene.largest_distance().0;
        if largest < 1e-9 {
            plot.y_range = Some((0.0, 1.0));
        }
        plot.series = vec![Series::new(
            "distance",
            style::INK,
            self.scene
                .dense
                .iter()
                .map(|d| [d.lambda, d.distance()])
                .collect(),
        )];
        plot.draw(&mut list.overlay)?;
        Ok(())
    }
}

/// `impl Animation` for a drawing of this module that holds its `scene` (with `frame_count`
/// and `manifest(size)`), its `width` and `height`, is made by `new(scene, width, height)` and
/// draws a frame with `lay_out_frame(index)`: the animation is the drawing, its layout and camera
/// made once. Also writes the drawing's `frame(index)`: `lay_out_frame`, or for an image too small
/// an error ([`crate::Error::Input`]) naming `$layout` and the smallest `--size` that fits
/// ([`fit::too_small`](crate::draw::fit::too_small)).
macro_rules! drawing_is_the_animation {
    ($drawing:ty, $name:literal, $layout:literal) => {
        impl $drawing {
            /// Everything frame `index` shows; errors ([`crate::Error::Input`]) when the image
            /// is too small, naming the smallest `--size` that fits.
            pub fn frame(&self, index: usize) -> $crate::Result<$crate::draw::DrawList> {
                self.lay_out_frame(index).map_err(|cause| {
                    $crate::draw::fit::too_small($layout, self.width, self.height, &cause, |w, h| {
                        <$drawing>::new(self.scene.clone(), w, h)
                            .lay_out_frame(index)
                            .is_ok()
                    })
                })
            }
        }

        impl $crate::draw::animation::Animation for $drawing {
            fn name(&self) -> &'static str {
                $name
            }

            fn frame_count(&self) -> usize {
                self.scene.frame_count
            }

            fn manifest(&self) -> $crate::draw::animation::Manifest<'_> {
                Box::new(self.scene.manifest((self.width, self.height)))
            }

            fn draw(&self, index: usize) -> $crate::Result<$crate::draw::DrawList> {
                self.frame(index)
            }
        }
    };
}
pub(super) use drawing_is_the_animation;

drawing_is_the_animation!(Se3Drawing, "se3", "the se3 layout");

/// The width of the widest shorter wording of `lines` (with its swatch) at the house small size
/// of `sizes`: what a layout must fit at the text floor.
pub(super) fn widest_short_wording(lines: &[InfoLine], sizes: &Sizes) -> f32 {
    let small = TextStyle::regular(sizes.small, style::INK);
    lines
        .iter()
        .map(|l| small.measure(&l.texts[1])[0] + swatch_room(small.size_px, l))
        .fold(0.0, f32::max)
}

/// The room a line's swatch takes before its text.
fn swatch_room(size: f32, line: &InfoLine) -> f32 {
    if line.swatch.is_some() { size * 1.05 } else { 0.0 }
}

/// A pose as the drawing's origin and rotation matrix.
fn placed(pose: &Isometry3<f64>) -> (Point3<f32>, Matrix3<f32>) {
    (
        point(&Point3::from(pose.translation.vector)),
        pose.rotation.to_rotation_matrix().matrix().map(|v| v as f32),
    )
}
