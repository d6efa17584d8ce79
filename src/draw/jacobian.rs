//! The jacobian layout: the columns of the FK Jacobian dp/dθ as velocity arrows at the end
//! effector, three ways side by side (the lecture's, the exact one, central differences), each
//! with its manipulability ellipsoid, as one joint's angle-axis vector grows ([`JacobianScene`]).
//!
//! One frame shows, at the frame's |ω_K|:
//! - three 3D views with the same camera, one per Jacobian: the chain (its joints in their
//!   colours), from the tip an arrow [`ARROW_STEP`] J e_c for every column c, coloured as the
//!   joint it belongs to (the three columns of a ball joint dark to light: ωx, ωy, ωz), and the
//!   ellipsoid {J u : |u| <= [`ARROW_STEP`]} (semi-axes [`ARROW_STEP`] σ_i along the left
//!   singular vectors); the lecture's view also shows the exact arrows as faint ghosts;
//! - info lines: the three formulas, the numeric Jacobian's largest difference from the exact
//!   one, the lecture's relative error (joint K's columns, the whole Jacobian, along ω_K) and the
//!   singular values;
//! - the lecture's relative error against |ω_K|, with a cursor at the frame.
//!
//! Landscape (width / height at least [`LANDSCAPE_ASPECT`]): the views in a row, the info lines
//! and the plot side by side under them; from [`ROW_ASPECT`] on the views stay in a row with the
//! lines and the plot stacked under them; narrower images stack the views too.

use super::gimbal::layout::design_height;
use super::header::{self, HeaderLayout};
use super::identity::{Identified, joint_color};
use super::plot::{Plot, Series};
use super::primitives::{arrow, sphere};
use super::se3::{
    InfoLine, add_ground, check_view_and_info, info_lines_height, number, paint_info_lines, point, vector,
    widest_short_wording,
};
use super::style::{self, Sizes, lighten, panel_strips, with_alpha};
use super::text::{MIN_TEXT_PX, TextStyle, fit_text};
use super::{Anchor, Camera, DrawList, MeshInstance, Rect, Scene3d, Shape, Weight};
use crate::Result;
use crate::chain::JacobianKind;
use crate::scene::jacobian::{JacobianSample, JacobianScene, KINDS};
use nalgebra::{DMatrix, Matrix3, Matrix4, Point3, Vector3};

/// The header's title.
pub const TITLE: &str = "The FK Jacobian: the lecture's, the exact and a numeric one";

/// From this width / height on the info lines and the plot go side by side under the views.
pub const LANDSCAPE_ASPECT: f32 = 1.3;

/// From this width / height on the three views go in a row (else in a column).
pub const ROW_ASPECT: f32 = 0.9;

/// The smallest side of a 3D view, in pixels.
pub const MIN_VIEW_PX: f32 = 60.0;

/// The arrows and the ellipsoid show J times this step of the parameters (radians, or metres for
/// lengths and the base): the tip's first-order motion.
pub const ARROW_STEP: f64 = 0.4;

/// Azimuth and elevation (degrees) of the camera: the IK view's, the rest chain along +x running
/// left to right.
pub const VIEW_ANGLES: (f32, f32) = (-62.0, 28.0);

/// Where everything goes: a pure function of the image size and the texts.
#[derive(Clone, Debug)]
pub struct JacobianLayout {
    pub sizes: Sizes,
    pub header: HeaderLayout,
    /// Each view's panel (title strip on top), in the order of [`KINDS`].
    pub views: [Rect; 3],
    pub title_h: f32,
    pub info: Rect,
    pub plot: Rect,
    widest_info: f32,
}

impl JacobianLayout {
    /// The layout of `width` x `height` with the header's widest status and `lines` info lines,
    /// the widest `widest_info` px at the house small size.
    pub fn new(width: u32, height: u32, widest_status: &str, lines: usize, widest_info: f32) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let (w, h) = (width as f32, height as f32);
        let header = header::layout(w, TITLE, widest_status, &status_style(&sizes), &sizes);
        let m = sizes.margin.max(4.0);
        let top = header.height;
        let (cw, ch) = (w - 2.0 * m, h - top - m);
        let info_h = info_lines_height(&sizes, lines);
        let aspect = w / h;
        let (views_rect, info, plot) = if aspect >= LANDSCAPE_ASPECT {
            let below = info_h.max((ch * 0.36).round());
            let views_h = ch - below - m;
            let info_w = (cw * 0.56).round();
            let y = top + views_h + m;
            (
                Rect::new(m, top, cw, views_h),
                Rect::new(m, y, info_w, info_h),
                Rect::new(m + info_w + m, y, cw - info_w - m, below),
            )
        } else {
            let plot_h = (ch * if aspect >= ROW_ASPECT { 0.26 } else { 0.22 }).round();
            let views_h = ch - plot_h - info_h - 2.0 * m;
            (
                Rect::new(m, top, cw, views_h),
                Rect::new(m, top + views_h + m, cw, info_h),
                Rect::new(m, top + views_h + info_h + 2.0 * m, cw, plot_h),
            )
        };
        let v = views_rect;
        let views = if aspect >= ROW_ASPECT {
            let vw = ((v.w - 2.0 * m) / 3.0).floor();
            std::array::from_fn(|i| Rect::new(v.x + i as f32 * (vw + m), v.y, vw, v.h))
        } else {
            let vh = ((v.h - 2.0 * m) / 3.0).floor();
            std::array::from_fn(|i| Rect::new(v.x, v.y + i as f32 * (vh + m), v.w, vh))
        };
        JacobianLayout {
            title_h: (sizes.small * 1.6).round(),
            sizes,
            header,
            views,
            info,
            plot,
            widest_info,
        }
    }

    /// The viewport of view `i`, under its title strip.
    pub fn viewport(&self, i: usize) -> Rect {
        let r = self.views[i];
        Rect::new(r.x, r.y + self.title_h, r.w, r.h - self.title_h)
    }

    /// An error naming the first part too small.
    pub fn check(&self) -> Result<()> {
        check_view_and_info(
            "jacobian",
            self.viewport(0),
            MIN_VIEW_PX,
            self.info,
            self.widest_info,
            &self.sizes,
        )
    }
}

fn status_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

fn status_text(scene: &JacobianScene, sample: &JacobianSample) -> String {
    let k = subscript(scene.params.joint);
    format!(
        "|ω{k}| = {}°    lecture's joint-{} columns off by {} %",
        number(sample.angle.to_degrees(), 1),
        scene.params.joint,
        number(100.0 * sample.lecture_error_joint, 1)
    )
}

/// `k` in subscript digits.
fn subscript(k: usize) -> String {
    k.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// A number in scientific notation with one decimal, e.g. 3.2e-10 (0 as "0").
pub(super) fn sci(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v:.1e}") }
}

fn kind_line(kind: JacobianKind, texts: [String; 2]) -> InfoLine {
    let id = kind.identity();
    InfoLine {
        swatch: Some(id.color),
        texts,
        color: id.ink(),
    }
}

/// The info lines of one frame.
fn info_lines(scene: &JacobianScene, sample: &JacobianSample) -> Vec<InfoLine> {
    let k = subscript(scene.params.joint);
    let sv = sample.singular[1].0;
    vec![
        kind_line(
            JacobianKind::Lecture,
            [
                format!("lecture: ∂p/∂ω{k} = −[d{k}]× A{k}   (d e^ω / dθ = (dω̂) e^ω, drops J_l)"),
                format!("lecture: −[d{k}]× A{k}"),
            ],
        ),
        kind_line(
            JacobianKind::Exact,
            [
                format!("exact: −[d{k}]× A{k} J_l(ω{k}),  J_l = I + (1−cos θ)/θ² ω̂ + (θ−sin θ)/θ³ ω̂²"),
                format!("exact: −[d{k}]× A{k} J_l(ω{k})"),
            ],
        ),
        kind_line(
            JacobianKind::CentralDifference,
            [
                format!(
                    "numeric: central differences of p, h = 1e-6: max |J_num − J_exact| = {}",
                    sci(sample.numeric_error)
                ),
                format!("numeric: max |ΔJ| = {}", sci(sample.numeric_error)),
            ],
        ),
        InfoLine::plain(
            [
                format!(
                    "lecture error ‖ΔJ‖_F/‖J‖_F: joint {} {} %, all {} %; along ω{k} {} (exact there)",
                    scene.params.joint,
                    number(100.0 * sample.lecture_error_joint, 1),
                    number(100.0 * sample.lecture_error, 1),
                    sci(sample.lecture_error_along)
                ),
                format!(
                    "lecture error {} %, along ω {}",
                    number(100.0 * sample.lecture_error_joint, 1),
                    sci(sample.lecture_error_along)
                ),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!(
                    "σ(J_exact) = {}, {}, {}: ellipsoid {{J u : |u| ≤ {ARROW_STEP}}}",
                    number(sv[0], 3),
                    number(sv[1], 3),
                    number(sv[2], 3)
                ),
                format!(
                    "σ = {}, {}, {}",
                    number(sv[0], 2),
                    number(sv[1], 2),
                    number(sv[2], 2)
                ),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!(
                    "arrows: {ARROW_STEP} × each column from the tip, in its joint's colour (ωx, ωy, ωz dark to light); ω{k} along {}",
                    vector(&scene.params.axis, 2)
                ),
                format!("arrows: {ARROW_STEP} × columns, by joint"),
            ],
            style::MUTED_INK,
        ),
    ]
}

/// A jacobian scene drawn at one image size, its layout and camera made once.
#[derive(Clone, Debug)]
pub struct JacobianDrawing {
    scene: JacobianScene,
    layout: JacobianLayout,
    world: ChainWorld,
    width: u32,
    height: u32,
}

/// The fixed camera and world sizes of a chain's view: made once for every frame.
#[derive(Clone, Copy, Debug)]
pub(super) struct ChainWorld {
    pub(super) camera: Camera,
    /// The world unit: the chain's length / 2.4 (1 for the chain 1.0, 0.8, 0.6).
    pub(super) unit: f32,
    floor_z: f32,
    /// The framed points' radius about the camera's target: the ground grid's half-width.
    reach: f32,
}

impl ChainWorld {
    /// The camera at [`VIEW_ANGLES`] that frames `framed` inside `fill` of `viewport`, for a
    /// chain whose bones are those of `start`.
    pub(super) fn new(
        framed: &[Point3<f32>],
        start: &crate::chain::Configuration,
        viewport: Rect,
        fill: f32,
    ) -> Self {
        let total: f64 = start.bone_lengths.iter().sum();
        let unit = (total / 2.4).max(1e-3) as f32;
        let aspect = viewport.w / viewport.h.max(1.0);
        let camera = Camera::framing(framed, VIEW_ANGLES.0, VIEW_ANGLES.1, 30.0, aspect, fill);
        let low = framed.iter().map(|p| p.z).fold(f32::MAX, f32::min);
        let reach = framed
            .iter()
            .map(|p| (p - camera.target).norm())
            .fold(0.0, f32::max);
        ChainWorld {
            camera,
            unit,
            floor_z: low - 0.15 * unit,
            reach,
        }
    }

    /// An empty view into `viewport` on the panel background with the ground grid, its lines
    /// sized for the world unit `grid_unit`.
    pub(super) fn view(&self, viewport: Rect, grid_unit: f32) -> Scene3d {
        let mut view = Scene3d::new(viewport, self.camera);
        view.background = Some(style::PANEL_BACKGROUND);
        add_ground(&mut view, self.camera.target, self.reach, self.floor_z, grid_unit);
        view
    }
}

/// The tip plus [`ARROW_STEP`] times each column of `j`.
fn arrow_tips(tip: &Vector3<f64>, j: &DMatrix<f64>) -> Vec<Point3<f64>> {
    (0..j.ncols())
        .map(|c| Point3::from(tip + j.column(c) * ARROW_STEP))
        .collect()
}

impl JacobianDrawing {
    /// `scene` at `width` x `height`.
    pub fn new(scene: JacobianScene, width: u32, height: u32) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let last = scene.frame(scene.frame_count - 1);
        let lines = info_lines(&scene, &last);
        let widest_info = widest_short_wording(&lines, &sizes);
        let widest_status = status_text(&scene, &last).replace(|c: char| c.is_ascii_digit(), "8");
        let layout = JacobianLayout::new(width, height, &widest_status, lines.len(), widest_info);
        let mut points: Vec<Point3<f64>> = Vec::new();
        for s in &scene.dense {
            points.extend(s.pose.joint_positions.iter().map(|p| Point3::from(*p)));
            let tip = s.pose.end_effector();
            for (j, (sigma, u)) in s.jacobians.iter().zip(&s.singular) {
                points.extend(arrow_tips(&tip, j));
                for (i, sigma_i) in sigma.iter().enumerate() {
                    let axis = u.column(i) * (sigma_i * ARROW_STEP);
                    points.push(Point3::from(tip + axis));
                    points.push(Point3::from(tip - axis));
                }
            }
        }
        let framed: Vec<Point3<f32>> = points.iter().map(point).collect();
        let world = ChainWorld::new(&framed, &scene.params.start, layout.viewport(0), 0.95);
        JacobianDrawing {
            scene,
            layout,
            world,
            width,
            height,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &JacobianScene {
        &self.scene
    }

    /// Where everything goes.
    pub fn layout(&self) -> &JacobianLayout {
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
            &status_text(&self.scene, &sample),
            status_style(s),
            s,
        );
        for (i, kind) in KINDS.iter().enumerate() {
            self.draw_view(&mut list, i, *kind, &sample);
        }
        paint_info_lines(&mut list, l.info, &info_lines(&self.scene, &sample), s)?;
        self.draw_plot(&mut list, &sample)?;
        Ok(list)
    }

    fn draw_view(&self, list: &mut DrawList, i: usize, kind: JacobianKind, sample: &JacobianSample) {
        let l = &self.layout;
        let s = &l.sizes;
        let u = self.world.unit;
        let viewport = panel_strips(list, l.views[i], l.title_h, 0.0);
        let id = kind.identity();
        let title = match kind {
            JacobianKind::Lecture => "lecture's Jacobian (exact ones faint)",
            JacobianKind::Exact => "exact Jacobian (left Jacobian J_l)",
            _ => "numeric Jacobian (central differences)",
        };
        let (text, px) = fit_text(
            title,
            s.small,
            Weight::Bold,
            l.views[i].w - 8.0 * s.scale,
            MIN_TEXT_PX,
        );
        list.overlay.text(
            text,
            [l.views[i].x + 4.0 * s.scale, l.views[i].y + l.title_h * 0.5],
            TextStyle::bold(px, id.ink()).anchored(Anchor::CenterLeft),
        );
        let mut view = self.world.view(viewport, u);
        let pose = &sample.pose;
        super::ik::draw_bones(&mut view, pose, u);
        for (k, p) in pose.joint_positions[..pose.joint_positions.len() - 1]
            .iter()
            .enumerate()
        {
            view.meshes
                .push(sphere(point(&Point3::from(*p)), 0.05 * u, joint_color(k)));
        }
        let tip = pose.end_effector();
        view.meshes
            .push(sphere(point(&Point3::from(tip)), 0.04 * u, style::INK));
        let owners = self.scene.column_owners();
        let draw_arrows = |view: &mut Scene3d, j: &DMatrix<f64>, radius: f32, alpha: f32| {
            let mut shade = 0usize;
            for (c, end) in arrow_tips(&tip, j).iter().enumerate() {
                shade = if c > 0 && owners[c] == owners[c - 1] {
                    shade + 1
                } else {
                    0
                };
                let base = owners[c].map_or(style::MUTED_INK, joint_color);
                let color = with_alpha(lighten(base, 0.22 * shade as f32), alpha);
                view.meshes
                    .extend(arrow(point(&Point3::from(tip)), point(end), radius, color));
            }
        };
        if kind == JacobianKind::Lecture {
            draw_arrows(&mut view, sample.jacobian(JacobianKind::Exact), 0.008 * u, 0.35);
        }
        draw_arrows(&mut view, sample.jacobian(kind), 0.016 * u, 1.0);
        let (sigma, axes) = &sample.singular[crate::scene::jacobian::kind_index(kind)];
        view.meshes
            .push(ellipsoid(&tip, sigma, axes, 0.01 * u, with_alpha(id.color, 0.16)));
        list.scenes.push(view);
    }

    fn draw_plot(&self, list: &mut DrawList, sample: &JacobianSample) -> Result<()> {
        let s = &self.layout.sizes;
        let k = self.scene.params.joint;
        let mut plot = Plot::new(self.layout.plot, "The lecture's relative error against |ω|");
        plot.short_titles = vec!["Lecture's error".into()];
        plot.x_label = format!("|ω{}| (°)", subscript(k));
        plot.y_label = "‖J_lecture − J_exact‖_F / ‖J_exact‖_F (%)".into();
        plot.x_range = Some((0.0, self.scene.max_angle.to_degrees()));
        plot.cursor_x = Some(sample.angle.to_degrees());
        plot.scale = s.scale;
        let color = JacobianKind::Lecture.identity().color;
        let curve = |f: &dyn Fn(&JacobianSample) -> f64| -> Vec<[f64; 2]> {
            self.scene
                .dense
                .iter()
                .map(|d| [d.angle.to_degrees(), 100.0 * f(d)])
                .collect()
        };
        plot.series = vec![
            Series::new(
                format!("joint {k}'s columns"),
                color,
                curve(&|d| d.lecture_error_joint),
            ),
            Series::new("whole Jacobian", color, curve(&|d| d.lecture_error)).dashed(),
        ];
        plot.draw(&mut list.overlay)?;
        Ok(())
    }
}

/// The ellipsoid centred at `center` with semi-axes `sigma[i]` [`ARROW_STEP`] along the columns
/// of `axes` (each at least `floor`, so that a singular Jacobian's flat ellipse still shows).
fn ellipsoid(
    center: &Vector3<f64>,
    sigma: &[f64; 3],
    axes: &Matrix3<f64>,
    floor: f32,
    color: super::Color,
) -> MeshInstance {
    let scale = Vector3::from_fn(|i, _| ((sigma[i] * ARROW_STEP) as f32).max(floor));
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(axes.map(|v| v as f32) * Matrix3::from_diagonal(&scale)));
    m.fixed_view_mut::<3, 1>(0, 3)
        .copy_from(&center.map(|v| v as f32));
    MeshInstance {
        shape: Shape::Sphere,
        transform: m,
        color,
    }
}

super::se3::drawing_is_the_animation!(JacobianDrawing, "jacobian", "the jacobian layout");
