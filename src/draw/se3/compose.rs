//! The composition layout: e^xi1 e^xi2 p beside e^xi2 e^xi1 p, drawn from a [`ComposeScene`].
//!
//! Each view shows one order: the world frame, the moving frame (the first twist growing from
//! the world, then the second acting in the first's frame), the point p riding on it with its
//! trail, the first twist's frame F_a as a ghost once reached, the second twist's motion of p in
//! the world (faint: the same motion, carried by F_a in stage 2), and the four points of the
//! lecture's picture, labelled. One camera for both views, so that the two end points compare.
//! Landscape: the views side by side; otherwise one above the other; the info lines under them.

use super::{InfoLine, add_ground, info_lines_height, paint_info_lines, point};
use crate::draw::gimbal::layout::design_height;
use crate::draw::gimbal::panels::{degrees, title_strip};
use crate::draw::header::{self, HeaderLayout};
use crate::draw::identity::Identified;
use crate::draw::labels::{PointLabel, place_labels};
use crate::draw::primitives::{sphere, triad};
use crate::draw::style::{self, MUTED_INK, Sizes, with_alpha};
use crate::draw::text::TextStyle;
use crate::draw::{Camera, DrawList, Rect, Scene3d, Tube};
use crate::scene::se3_compose::{ComposeScene, Order};
use crate::{Error, Result};
use nalgebra::{Isometry3, Point3, Vector3};

/// The header's title.
pub const TITLE: &str = "Composing twists: e^ξ₁ e^ξ₂ p ≠ e^ξ₂ e^ξ₁ p";

/// The smallest side of a view, in pixels.
pub const MIN_VIEW_PX: f32 = 70.0;

/// The two views' titles, longer and shorter.
fn order_titles(order: Order) -> [&'static str; 2] {
    match order {
        Order::Xi1Xi2 => ["e^ξ₁ e^ξ₂ p: ξ₁, then ξ₂ in ξ₁'s frame", "e^ξ₁ e^ξ₂ p"],
        Order::Xi2Xi1 => ["e^ξ₂ e^ξ₁ p: ξ₂, then ξ₁ in ξ₂'s frame", "e^ξ₂ e^ξ₁ p"],
    }
}

/// Where everything goes.
#[derive(Clone, Debug)]
pub struct ComposeLayout {
    pub sizes: Sizes,
    pub header: HeaderLayout,
    /// The two views (title strip included), e^xi1 e^xi2 first.
    pub views: [Rect; 2],
    pub info: Rect,
}

impl ComposeLayout {
    pub fn new(width: u32, height: u32, widest_status: &str, lines: usize) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let (w, h) = (width as f32, height as f32);
        let header = header::layout(w, TITLE, widest_status, &status_style(&sizes), &sizes);
        let m = sizes.margin.max(4.0);
        let top = header.height;
        let info_h = info_lines_height(&sizes, lines);
        let (cw, ch) = (w - 2.0 * m, h - top - info_h - 2.0 * m);
        let views = if w / h >= 1.0 {
            let vw = (cw - m) / 2.0;
            [Rect::new(m, top, vw, ch), Rect::new(m + vw + m, top, vw, ch)]
        } else {
            let vh = (ch - m) / 2.0;
            [Rect::new(m, top, cw, vh), Rect::new(m, top + vh + m, cw, vh)]
        };
        ComposeLayout {
            sizes,
            header,
            views,
            info: Rect::new(m, h - m - info_h, cw, info_h),
        }
    }
}

fn status_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

fn status_text(stage: u8, lambda: f64) -> String {
    let what = if stage == 1 {
        "first twist from the world"
    } else {
        "second twist in the first's frame"
    };
    format!("step {stage}: {what}, λ = {lambda:.2}")
}

/// The camera both views share and the world sizes.
#[derive(Clone, Debug)]
struct World {
    camera: Camera,
    unit: f32,
    reach: f32,
    floor_z: f32,
}

/// The composition drawn at one image size.
#[derive(Clone, Debug)]
pub struct ComposeDrawing {
    scene: ComposeScene,
    layout: ComposeLayout,
    world: World,
    width: u32,
    height: u32,
}

impl ComposeDrawing {
    pub fn new(scene: ComposeScene, width: u32, height: u32) -> Self {
        let lines = info_lines(&scene);
        let layout = ComposeLayout::new(width, height, &status_text(2, 0.0), lines.len());
        let mut framed: Vec<Point3<f64>> = vec![Point3::origin()];
        for order in Order::BOTH {
            framed.extend(scene.trail(order, 2.0));
            let (a, _) = scene.twists(order);
            framed.push(Point3::from(a.lecture_transform().translation.vector));
            framed.push(Point3::from(scene.composed(order).translation.vector));
        }
        let (lo, hi) = framed
            .iter()
            .fold((framed[0].coords, framed[0].coords), |(lo, hi), p| {
                (lo.inf(&p.coords), hi.sup(&p.coords))
            });
        let extent = (hi - lo).norm();
        let unit = 0.22 * extent.max(1.0);
        let mut points: Vec<Point3<f32>> = framed.iter().map(point).collect();
        for d in [Vector3::<f32>::x(), Vector3::y(), Vector3::z()] {
            points.push(Point3::from(d * (0.8 * unit as f32)));
        }
        let v = layout.views[0];
        let aspect = v.w / (v.h - title_height(&layout.sizes)).max(1.0);
        // 0.75: room beside the points for their labels.
        let camera = Camera::framing(&points, -58.0, 24.0, 30.0, aspect, 0.75);
        let world = World {
            camera,
            unit: unit as f32,
            reach: (0.5 * extent + unit) as f32,
            floor_z: (lo.z - 0.3 * unit) as f32,
        };
        ComposeDrawing {
            scene,
            layout,
            world,
            width,
            height,
        }
    }

    pub fn scene(&self) -> &ComposeScene {
        &self.scene
    }

    fn lay_out_frame(&self, index: usize) -> Result<DrawList> {
        let l = &self.layout;
        let s = &l.sizes;
        let title_h = title_height(s);
        for v in &l.views {
            if v.w < MIN_VIEW_PX || v.h - title_h < MIN_VIEW_PX {
                return Err(Error::input(format!(
                    "the composition view {:.0}x{:.0} is under {MIN_VIEW_PX} px on a side",
                    v.w,
                    v.h - title_h
                )));
            }
        }
        let t = self.scene.moment(index);
        let now = self.scene.state(Order::Xi1Xi2, t);
        let mut list = DrawList::new(self.width, self.height, style::BACKGROUND);
        header::paint(
            &mut list,
            &l.header,
            &status_text(now.stage, now.lambda),
            status_style(s),
            s,
        );
        for (order, rect) in Order::BOTH.into_iter().zip(l.views) {
            self.draw_view(&mut list, order, rect, t);
        }
        paint_info_lines(&mut list, l.info, &info_lines(&self.scene), s)?;
        Ok(list)
    }

    fn draw_view(&self, list: &mut DrawList, order: Order, rect: Rect, t: f64) {
        let s = &self.layout.sizes;
        let title_h = title_strip(list, rect, &order_titles(order), s);
        let viewport = Rect::new(rect.x, rect.y + title_h, rect.w, rect.h - title_h);
        let w = &self.world;
        let u = w.unit;
        let mut view = Scene3d::new(viewport, w.camera);
        view.background = Some(style::PANEL_BACKGROUND);
        add_ground(&mut view, w.camera.target, w.reach, w.floor_z, u);
        let color = order.identity().color;
        let identity_frame = Isometry3::identity();
        let (a, b) = self.scene.twists(order);
        let state = self.scene.state(order, t);
        // The world frame, the first twist's frame once reached, the moving frame.
        add_frame(&mut view, &identity_frame, u, 0.7);
        if state.stage == 2 {
            add_frame(&mut view, &a.lecture_transform(), u, 0.35);
        }
        add_frame(&mut view, &state.frame, u, 1.0);
        // The second twist's motion of p in the world, faint.
        let second_alone: Vec<Point3<f32>> = (0..=crate::scene::se3_compose::STAGE_SAMPLES)
            .map(|k| {
                let l = k as f64 / crate::scene::se3_compose::STAGE_SAMPLES as f64;
                point(&(crate::se3::Twist::new(b.omega * l, b.t * l).lecture_transform() * self.scene.point))
            })
            .collect();
        view.tubes.push(Tube {
            points: second_alone,
            radius: 0.008 * u,
            color: with_alpha(MUTED_INK, 0.45),
        });
        let trail: Vec<Point3<f32>> = self.scene.trail(order, t).iter().map(point).collect();
        view.tubes.push(Tube {
            points: self.scene.trail(order, 2.0).iter().map(point).collect(),
            radius: 0.008 * u,
            color: with_alpha(color, 0.25),
        });
        if trail.len() >= 2 {
            view.tubes.push(Tube {
                points: trail,
                radius: 0.014 * u,
                color,
            });
        }
        let pts = self.scene.points();
        let marks = [
            ("p", pts.p),
            ("e^ξ₂ p", pts.xi2_p),
            ("e^ξ₁ e^ξ₂ p", pts.xi1_xi2_p),
            ("e^ξ₂ e^ξ₁ p", pts.xi2_xi1_p),
        ];
        let mine = match order {
            Order::Xi1Xi2 => 2,
            Order::Xi2Xi1 => 3,
        };
        let mut labels = Vec::new();
        for (k, (name, p)) in marks.iter().enumerate() {
            let c = if k == mine {
                color
            } else {
                with_alpha(style::INK, 0.55)
            };
            view.meshes.push(sphere(point(p), 0.028 * u, c));
            if let Some(at) = w.camera.project(&point(p), &viewport) {
                labels.push(PointLabel {
                    anchor: at,
                    text: (*name).into(),
                    color: if k == mine {
                        order.identity().ink()
                    } else {
                        MUTED_INK
                    },
                });
            }
        }
        view.meshes.push(sphere(point(&state.point), 0.045 * u, color));
        list.scenes.push(view);
        let centre = [viewport.x + viewport.w * 0.5, viewport.y + viewport.h * 0.5];
        place_labels(&mut list.overlay, &viewport, centre, labels, s.small);
    }
}

/// A frame triad, `alpha` its opacity.
fn add_frame(view: &mut Scene3d, frame: &Isometry3<f64>, u: f32, alpha: f32) {
    let o = point(&Point3::from(frame.translation.vector));
    let r = frame.rotation.to_rotation_matrix().matrix().map(|v| v as f32);
    view.meshes.extend(triad(o, &r, 0.8 * u, 0.018 * u, alpha));
}

/// The title strip's height.
fn title_height(s: &Sizes) -> f32 {
    crate::draw::gimbal::layout::strip_heights(s).0
}

/// The info lines: the twists, the four points and how far apart the two orders end.
fn info_lines(scene: &ComposeScene) -> Vec<InfoLine> {
    let twist = |name: &str, xi: &crate::se3::Twist| {
        format!(
            "{name} = (ω, t): ω = {} (|ω| = {}), t = {}",
            super::vector(&xi.omega, 2),
            degrees(xi.omega.norm().to_degrees(), 1),
            super::vector(&xi.t, 2)
        )
    };
    let pts = scene.points();
    let apart = (pts.xi1_xi2_p - pts.xi2_xi1_p).norm();
    let c = |o: Order| o.identity();
    vec![
        InfoLine::plain([twist("ξ₁", &scene.xi1), twist("ξ₁", &scene.xi1)], style::INK),
        InfoLine::plain([twist("ξ₂", &scene.xi2), twist("ξ₂", &scene.xi2)], style::INK),
        InfoLine {
            swatch: Some(c(Order::Xi1Xi2).color),
            texts: [
                format!(
                    "e^ξ₁ e^ξ₂ p = {}: e^ξ₂ p carried into ξ₁'s frame",
                    super::vector(&pts.xi1_xi2_p.coords, 2)
                ),
                format!("e^ξ₁ e^ξ₂ p = {}", super::vector(&pts.xi1_xi2_p.coords, 2)),
            ],
            color: c(Order::Xi1Xi2).ink(),
        },
        InfoLine {
            swatch: Some(c(Order::Xi2Xi1).color),
            texts: [
                format!(
                    "e^ξ₂ e^ξ₁ p = {}: e^ξ₁ p carried into ξ₂'s frame",
                    super::vector(&pts.xi2_xi1_p.coords, 2)
                ),
                format!("e^ξ₂ e^ξ₁ p = {}", super::vector(&pts.xi2_xi1_p.coords, 2)),
            ],
            color: c(Order::Xi2Xi1).ink(),
        },
        InfoLine::plain(
            [
                format!(
                    "p = {}; the two orders end {} apart",
                    super::vector(&pts.p.coords, 2),
                    super::number(apart, 3)
                ),
                format!("the orders end {} apart", super::number(apart, 3)),
            ],
            MUTED_INK,
        ),
    ]
}

super::drawing_is_the_animation!(ComposeDrawing, "se3_compose", "the se3 composition layout");
