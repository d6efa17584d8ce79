//! The `jacobian --null-space` layout: a self-motion of the chain drawn from a
//! [`NullSpaceScene`]: the joints move while the end effector stays on p_0.
//!
//! One frame shows the chain (its joints in their colours, as in the jacobian views), faint
//! ghosts of earlier frames and every joint's trail so far, p_0 as a translucent ball; info lines
//! with the predictor-corrector step and its numbers; and the drift of the predicted steps and
//! the residual after the corrections against the path length, on a log axis. The layout is the
//! se3 one ([`Se3Layout`]): the view on the left and the lines and plot on the right in landscape,
//! stacked otherwise.

use super::gimbal::layout::design_height;
use super::header;
use super::identity::joint_color;
use super::jacobian::{ChainWorld, sci};
use super::plot::{Plot, Series};
use super::primitives::sphere;
use super::se3::{InfoLine, Se3Layout, number, paint_info_lines, point, vector, widest_short_wording};
use super::style::{self, Sizes, with_alpha};
use super::text::TextStyle;
use super::{DrawList, Scene3d, Tube};
use crate::Result;
use crate::scene::null_space::{CORRECTIONS, NullSpaceFrame, NullSpaceScene};
use nalgebra::Point3;

/// The header's title.
pub const TITLE: &str = "A self-motion: the joints move in the Jacobian's null space";

/// Ghost poses drawn behind the current one.
pub const GHOSTS: usize = 5;

/// Residuals below this are drawn at it on the log axis (round-off).
pub const RESIDUAL_FLOOR: f64 = 1e-17;

fn status_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

fn status_text(f: &NullSpaceFrame) -> String {
    format!(
        "|Δx| = {} rad    tip off p₀ by {} m",
        number(f.path_length, 2),
        sci(f.residual)
    )
}

fn info_lines(scene: &NullSpaceScene, f: &NullSpaceFrame) -> Vec<InfoLine> {
    let k = scene.params.joint;
    let sv = f.singular_values;
    let n = f.direction.len();
    vec![
        InfoLine::plain(
            [
                format!("step: x' = x + η (I − J⁺J) v / |(I − J⁺J) v|, v = joint {k} about a"),
                "x' = x + η (I − J⁺J) v / |…|".into(),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!("then x ← x − J⁺ (p(x) − p₀) until |p − p₀| < 1e-13 L (≤ {CORRECTIONS} times)"),
                "then x ← x' − J⁺ (p − p₀)".into(),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!(
                    "null space of the 3 × {n} Jacobian: dimension {}; σ = {}, {}, {}",
                    f.null_space_dimension,
                    number(sv[0], 2),
                    number(sv[1], 2),
                    number(sv[2], 2)
                ),
                format!("null space dimension {}", f.null_space_dimension),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!(
                    "this frame: drift before correction {} m, residual after {} m",
                    sci(f.drift),
                    sci(f.residual)
                ),
                format!("drift {} m, residual {} m", sci(f.drift), sci(f.residual)),
            ],
            style::INK,
        ),
        InfoLine::plain(
            [
                format!(
                    "p₀ = {}: the tip stays; a = {}",
                    vector(&scene.target, 2),
                    vector(&scene.params.axis, 2)
                ),
                format!("p₀ = {}", vector(&scene.target, 2)),
            ],
            style::MUTED_INK,
        ),
    ]
}

/// A null-space scene drawn at one image size, its layout and camera made once.
#[derive(Clone, Debug)]
pub struct NullSpaceDrawing {
    scene: NullSpaceScene,
    layout: Se3Layout,
    world: ChainWorld,
    width: u32,
    height: u32,
}

impl NullSpaceDrawing {
    /// `scene` at `width` x `height`.
    pub fn new(scene: NullSpaceScene, width: u32, height: u32) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let last = &scene.frames[scene.frames.len() - 1];
        let lines = info_lines(&scene, last);
        let widest_info = widest_short_wording(&lines, &sizes);
        let widest_status = status_text(last).replace(|c: char| c.is_ascii_digit(), "8");
        let layout = Se3Layout::titled(TITLE, width, height, &widest_status, lines.len(), widest_info);
        let framed: Vec<Point3<f32>> = scene
            .frames
            .iter()
            .flat_map(|f| f.pose.joint_positions.iter().map(|p| point(&Point3::from(*p))))
            .collect();
        let world = ChainWorld::new(&framed, &scene.params.start, layout.view, 0.9);
        NullSpaceDrawing {
            scene,
            layout,
            world,
            width,
            height,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &NullSpaceScene {
        &self.scene
    }

    fn lay_out_frame(&self, index: usize) -> Result<DrawList> {
        let l = &self.layout;
        l.check()?;
        let s = &l.sizes;
        let f = &self.scene.frames[index.min(self.scene.frames.len() - 1)];
        let mut list = DrawList::new(self.width, self.height, style::BACKGROUND);
        header::paint(&mut list, &l.header, &status_text(f), status_style(s), s);
        self.draw_view(&mut list, index);
        paint_info_lines(&mut list, l.info, &info_lines(&self.scene, f), s)?;
        self.draw_plot(&mut list, f)?;
        Ok(list)
    }

    fn draw_view(&self, list: &mut DrawList, index: usize) {
        let u = self.world.unit;
        // The grid's lines as thin as the se3 view's, whose unit is a third of a chain's.
        let mut view = self.world.view(self.layout.view, 0.4 * u);
        let frames = &self.scene.frames[..=index.min(self.scene.frames.len() - 1)];
        let current = &frames[frames.len() - 1];
        // Every joint's trail so far.
        let joints = current.pose.joint_positions.len() - 1;
        for k in 0..joints {
            let points: Vec<Point3<f32>> = frames
                .iter()
                .map(|f| point(&Point3::from(f.pose.joint_positions[k])))
                .collect();
            if points.len() >= 2 {
                view.tubes.push(Tube {
                    points,
                    radius: 0.012 * u,
                    color: with_alpha(joint_color(k), 0.7),
                });
            }
        }
        // Ghosts of earlier frames, evenly spread over what has been travelled.
        let earlier = frames.len() - 1;
        for g in 0..GHOSTS.min(earlier) {
            let f = &frames[g * earlier / GHOSTS.min(earlier)];
            let mut ghost = Scene3d::new(self.layout.view, self.world.camera);
            super::ik::draw_bones(&mut ghost, &f.pose, u);
            view.meshes.extend(ghost.meshes.into_iter().map(|mut m| {
                m.color = with_alpha(style::MUTED_INK, 0.18);
                m
            }));
        }
        super::ik::draw_bones(&mut view, &current.pose, u);
        for k in 0..joints {
            let p = point(&Point3::from(current.pose.joint_positions[k]));
            view.meshes.push(sphere(p, 0.05 * u, joint_color(k)));
        }
        let tip = point(&Point3::from(current.pose.end_effector()));
        view.meshes.push(sphere(tip, 0.04 * u, style::INK));
        let target = point(&Point3::from(self.scene.target));
        view.meshes
            .push(sphere(target, 0.11 * u, with_alpha(super::ik::TARGET_COLOR, 0.3)));
        list.scenes.push(view);
    }

    fn draw_plot(&self, list: &mut DrawList, f: &NullSpaceFrame) -> Result<()> {
        let s = &self.layout.sizes;
        let mut plot = Plot::new(self.layout.plot, "How far the tip leaves p₀");
        plot.short_titles = vec!["Tip off p₀".into()];
        plot.x_label = "|Δx| travelled (rad)".into();
        plot.y_label = "|p − p₀| (m)".into();
        let end = self.scene.frames[self.scene.frames.len() - 1].path_length;
        plot.x_range = Some((0.0, end.max(1e-9)));
        plot.cursor_x = Some(f.path_length);
        plot.scale = s.scale;
        plot.log_y = true;
        let floor = |v: f64| v.max(RESIDUAL_FLOOR);
        let frames = &self.scene.frames[1..];
        let hi = frames
            .iter()
            .map(|f| floor(f.drift))
            .fold(RESIDUAL_FLOOR * 10.0, f64::max);
        plot.y_range = Some((RESIDUAL_FLOOR, hi * 10.0));
        plot.series = vec![
            Series::new(
                "after correction",
                style::INK,
                frames
                    .iter()
                    .map(|f| [f.path_length, floor(f.residual)])
                    .collect(),
            ),
            Series::new(
                "predicted step, before",
                style::MUTED_INK,
                frames.iter().map(|f| [f.path_length, floor(f.drift)]).collect(),
            )
            .dashed(),
        ];
        plot.draw(&mut list.overlay)?;
        Ok(())
    }
}

super::se3::drawing_is_the_animation!(
    NullSpaceDrawing,
    "jacobian_null_space",
    "the jacobian --null-space layout"
);
