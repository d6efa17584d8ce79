//! The gimbal layout: Euler angles and gimbal lock, drawn from a [`GimbalScene`].
//!
//! One frame shows, at the frame's l:
//! - the gimbal panel: three nested rings for R = Rx(alpha) Ry(beta) Rz(gamma), each ring's
//!   rotation axis in its axis colour, the body on the inner ring and two translucent ghost bodies
//!   (alpha + 30 deg, and gamma turned 30 deg the matching way) that coincide at the lock; near
//!   and at beta = +-90 deg the outer and inner axes glow orange and the caption says so;
//! - the angles and E's singular values against l, the smallest reaching 0 at the lock;
//! - the lecture's three triples of one rotation, (45, 90, 45), (90, 90, 0), (0, 90, 90);
//! - the (0, 2 pi) dial: a linear Euler path from alpha = 170 deg to -170 deg turns 340 deg while
//!   the geodesic turns 20 deg.
//!
//! | file | content |
//! |------|---------|
//! | [`layout`] | where the panels go: a pure function of the image size |
//! | [`model`] | the 3D gimbal: stand, rings, pivot axes, body, ghosts, lock highlight |
//! | [`panels`] | the plots, the three triples and the topology dial |

pub mod layout;
pub mod model;
pub mod panels;

use self::layout::{GimbalLayout, GimbalPanel, LayoutTexts, strip_heights};
use self::model::{Detail, add_ghosts, add_gimbal, ghost_colors, gimbal_camera};
use self::panels::{degrees, draw_plots, draw_topology, draw_triples, fitted_text};
use super::style::{self, MUTED_INK, Sizes};
use super::text::{MIN_TEXT_PX, TextStyle};
use super::{AXIS_COLORS, Anchor, Color, DrawList, Rect, Scene3d, Weight};
use super::{fit, header};
use crate::Result;
use crate::scene::gimbal::{EulerEnd, GimbalFrame, GimbalScene};

/// The header's title.
pub const TITLE: &str = "Euler angles and gimbal lock";

/// Text about the lock: a dark orange that reads on white (the highlight [`LOCK`] is too light).
pub const LOCK_INK: Color = [0.70, 0.26, 0.0, 1.0];

/// A gimbal scene drawn at one image size, its layout made once for every frame.
#[derive(Clone, Debug)]
pub struct GimbalDrawing {
    scene: GimbalScene,
    layout: GimbalLayout,
    width: u32,
    height: u32,
}

impl GimbalDrawing {
    /// `scene` at `width` x `height`.
    pub fn new(scene: GimbalScene, width: u32, height: u32) -> Self {
        let sizes = Sizes::for_height(layout::design_height(width, height));
        let widest_status = widest_status(&scene);
        let small = TextStyle::regular(sizes.small, style::INK);
        let widest_info = WIDEST_INFO
            .iter()
            .enumerate()
            .map(|(k, t)| {
                small
                    .weighted(if k == 0 { Weight::Bold } else { Weight::Regular })
                    .measure(t)[0]
            })
            .fold(0.0, f32::max);
        let texts = LayoutTexts {
            title: TITLE,
            widest_status: &widest_status,
            status_style: status_style(&sizes),
            info_lines: info_lines(&scene, &scene.frame(0)).len(),
            widest_info,
        };
        GimbalDrawing {
            layout: GimbalLayout::new(width, height, &texts),
            scene,
            width,
            height,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &GimbalScene {
        &self.scene
    }

    /// Where everything goes.
    pub fn layout(&self) -> &GimbalLayout {
        &self.layout
    }

    /// Everything frame `index` shows.
    ///
    /// Errors ([`crate::Error::Input`]) when the image is too small for the layout, naming the
    /// smallest `--size` that fits ([`fit::too_small`]).
    pub fn frame(&self, index: usize) -> Result<DrawList> {
        self.lay_out_frame(index).map_err(|cause| {
            fit::too_small("the gimbal layout", self.width, self.height, &cause, |w, h| {
                GimbalDrawing::new(self.scene.clone(), w, h)
                    .lay_out_frame(index)
                    .is_ok()
            })
        })
    }

    /// [`GimbalDrawing::frame`] without the size search: the layout's own error when it does not
    /// fit.
    fn lay_out_frame(&self, index: usize) -> Result<DrawList> {
        self.layout.check()?;
        let frame = self.scene.frame(index);
        let l = &self.layout;
        let s = &l.sizes;
        let mut list = DrawList::new(self.width, self.height, style::BACKGROUND);
        header::paint(&mut list, &l.header, &status(&frame), status_style(s), s);
        draw_gimbal_panel(&mut list, &l.gimbal_parts, &self.scene, &frame, s);
        draw_plots(&mut list, l, &self.scene, &frame)?;
        draw_triples(&mut list, l.triples, s);
        draw_topology(&mut list, l.topology, &frame, s);
        Ok(list)
    }
}

fn status_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

/// The header's status: l, the triple and sigma_min.
fn status(frame: &GimbalFrame) -> String {
    status_text(
        frame.lambda,
        frame.gimbal.euler_deg,
        frame.gimbal.svd.singular_values[2],
    )
}

fn status_text(lambda: f64, euler_deg: [f64; 3], sigma_min: f64) -> String {
    let [a, b, g] = euler_deg.map(|v| degrees(v, 1));
    format!("λ = {lambda:.3}    (α, β, γ) = ({a}, {b}, {g})    σ₃ = {sigma_min:.3}")
}

/// The status at its widest over the path: each angle is linear in l, so its most digits are at
/// an end, and it has a minus sign somewhere if either end is negative (DejaVu's digits all have
/// one width).
fn widest_status(scene: &GimbalScene) -> String {
    let (a, b) = (scene.from.euler_deg, scene.to.euler_deg);
    let widest: [f64; 3] = std::array::from_fn(|k| {
        let longest = if degrees(a[k].abs(), 1).len() >= degrees(b[k].abs(), 1).len() {
            a[k]
        } else {
            b[k]
        };
        if a[k] < 0.0 || b[k] < 0.0 {
            -longest.abs()
        } else {
            longest.abs()
        }
    });
    status_text(0.0, widest, 0.0)
}

/// The widest text each info line can have (the first is bold), for the layout.
const WIDEST_INFO: [&str; 5] = [
    "gimbal lock: α and γ turn about the same axis",
    "ω = E (α̇, β̇, γ̇),  det E = cos β = −0.000",
    "slowest (α̇, β̇, γ̇) ∝ (−0.71, 0.00, −0.71): |ω| = σ₃ = 0.000",
    "■ α + 30°  ■ γ − 30°  ghosts 180.0° apart",
    "α + 30° with γ − 30°: the body moves 180.0°",
];

/// One line of the gimbal panel's info strip: pieces of text, each with its colour and an
/// optional colour swatch before it.
struct InfoLine {
    pieces: Vec<(Option<Color>, String, Color)>,
    bold: bool,
}

impl InfoLine {
    fn plain(text: String, color: Color) -> Self {
        InfoLine {
            pieces: vec![(None, text, color)],
            bold: false,
        }
    }
}

/// The info strip's lines: how far the outer and inner axes are apart (and the lock), the ghosts,
/// the compensated move, and a line per end that was converted to its canonical triple.
fn info_lines(scene: &GimbalScene, frame: &GimbalFrame) -> Vec<InfoLine> {
    let g = &frame.gimbal;
    let apart = degrees(g.outer_inner_axis_angle_deg, 1);
    let lock = if g.locked {
        InfoLine {
            bold: true,
            ..InfoLine::plain("gimbal lock: α and γ turn about the same axis".into(), LOCK_INK)
        }
    } else if g.lock_closeness() > 0.0 {
        InfoLine::plain(
            format!("near gimbal lock: outer and inner axes {apart} apart"),
            LOCK_INK,
        )
    } else {
        InfoLine::plain(format!("outer and inner axes {apart} apart"), MUTED_INK)
    };
    let ghosts = &frame.ghosts;
    let d = degrees(ghosts.delta_deg, 0);
    let gamma_sign = if ghosts.gamma_turned_euler_deg[2] >= g.euler_deg[2] {
        "+"
    } else {
        "−"
    };
    let undo_sign = if gamma_sign == "+" { "−" } else { "+" };
    // The swatches look like the translucent ghosts over the white panel.
    let [ca, cg] = ghost_colors().map(|c| {
        let mut opaque = style::lighten(c, 1.0 - c[3]);
        opaque[3] = 1.0;
        opaque
    });
    let ghost_line = InfoLine {
        pieces: vec![
            (Some(ca), format!("α + {d}"), style::INK),
            (Some(cg), format!("γ {gamma_sign} {d}"), style::INK),
            (
                None,
                format!("ghosts {} apart", degrees(ghosts.apart_deg, 1)),
                MUTED_INK,
            ),
        ],
        bold: false,
    };
    let moves = InfoLine::plain(
        format!(
            "α + {d} with γ {undo_sign} {d}: the body moves {}",
            degrees(ghosts.compensated_moves_deg, 1)
        ),
        if g.locked { LOCK_INK } else { MUTED_INK },
    );
    let det = InfoLine::plain(
        format!(
            "ω = E (α̇, β̇, γ̇),  det E = cos β = {}",
            signed(g.euler_deg[1].to_radians().cos(), 3)
        ),
        style::INK,
    );
    let v = g.svd.slowest_rate();
    let [s1, _, s3] = g.svd.singular_values;
    let slowest = InfoLine::plain(
        if s1 - s3 < 1e-9 {
            // sin beta = 0: E = Rx(alpha) [x y +-z] is orthogonal, no direction is slower.
            "E is orthogonal here: |ω| = |(α̇, β̇, γ̇)| for every rate".to_owned()
        } else {
            format!(
                "slowest (α̇, β̇, γ̇) ∝ ({}, {}, {}): |ω| = σ₃ = {s3:.3}",
                signed(v[0], 2),
                signed(v[1], 2),
                signed(v[2], 2),
            )
        },
        MUTED_INK,
    );
    let mut lines = vec![lock, det, slowest, ghost_line, moves];
    for (name, end) in [("R₁", &scene.from), ("R₂", &scene.to)] {
        if let Some(note) = conversion_note(name, end) {
            lines.push(InfoLine::plain(note, style::INK));
        }
    }
    lines
}

/// `value` with `decimals` decimals, a true minus sign and no negative zero.
fn signed(value: f64, decimals: usize) -> String {
    degrees(value, decimals).trim_end_matches('°').to_owned()
}

/// "R₂ given as quat:...: its canonical triple (a, b, g)", for an end that was not `euler:`.
fn conversion_note(name: &str, end: &EulerEnd) -> Option<String> {
    let given = end.converted_from.as_ref()?;
    let [a, b, g] = end.euler_deg.map(|v| degrees(v, 1));
    Some(format!("{name} = {given}: canonical triple ({a}, {b}, {g})"))
}

/// The gimbal panel: the ring legend on top, the 3D gimbal, the info lines under or beside it.
fn draw_gimbal_panel(
    list: &mut DrawList,
    parts: &GimbalPanel,
    scene: &GimbalScene,
    frame: &GimbalFrame,
    s: &Sizes,
) {
    let (_, line_h) = strip_heights(s);
    let lines = info_lines(scene, frame);
    for strip in [parts.title, parts.info] {
        list.overlay.rects.push((strip, style::PANEL_BACKGROUND));
    }
    ring_legend(list, parts.title, s);

    let detail = Detail::MAIN;
    let viewport = parts.viewport;
    let mut scene3d = Scene3d::new(viewport, gimbal_camera(viewport.w / viewport.h, detail));
    scene3d.background = Some(style::PANEL_BACKGROUND);
    add_gimbal(
        &mut scene3d,
        &frame.gimbal,
        frame.gimbal.lock_closeness() as f32,
        detail,
    );
    add_ghosts(&mut scene3d, &frame.ghosts);
    list.scenes.push(scene3d);

    let info = parts.info;
    let block_h = lines.len() as f32 * line_h;
    let top = if parts.info_beside {
        info.y + (info.h - block_h) * 0.5
    } else {
        info.y + 3.0 * s.scale
    };
    for (k, line) in lines.iter().enumerate() {
        let center = [info.x + info.w * 0.5, top + k as f32 * line_h];
        info_row(list, line, center, info.w - 8.0 * s.scale, s);
    }
}

/// The title strip of the gimbal panel: which ring turns by which angle about which axis, each
/// in its axis colour.
fn ring_legend(list: &mut DrawList, strip: Rect, s: &Sizes) {
    let (rect, title_h) = (strip, strip.h);
    let texts = ["outer α about x", "middle β about y′", "inner γ about z″"];
    let gap = 14.0 * s.scale;
    let max_w = rect.w - 8.0 * s.scale;
    let base = TextStyle::bold(s.body, style::INK);
    let total =
        |size: f32| -> f32 { texts.iter().map(|t| base.sized(size).measure(t)[0]).sum::<f32>() + 2.0 * gap };
    let size = (s.body * (max_w / total(s.body)).min(1.0)).max(MIN_TEXT_PX);
    let short = ["α: x", "β: y′", "γ: z″"];
    let texts = if total(size) <= max_w { texts } else { short };
    let width: f32 = texts.iter().map(|t| base.sized(size).measure(t)[0]).sum::<f32>() + 2.0 * gap;
    let mut x = rect.x + (rect.w - width) * 0.5;
    for (k, text) in texts.iter().enumerate() {
        let style = base
            .sized(size)
            .colored(AXIS_COLORS[k])
            .anchored(Anchor::CenterLeft);
        list.overlay.text(*text, [x, rect.y + title_h * 0.5], style);
        x += style.measure(text)[0] + gap;
    }
}

/// One info line centred at `center` (top), its pieces side by side, shrunk to fit `max_w`.
fn info_row(list: &mut DrawList, line: &InfoLine, center: [f32; 2], max_w: f32, s: &Sizes) {
    let base = if line.bold {
        TextStyle::bold(s.small, style::INK)
    } else {
        TextStyle::regular(s.small, style::INK)
    };
    if let [(None, text, color)] = &line.pieces[..] {
        fitted_text(
            list,
            text,
            center,
            base.colored(*color).anchored(Anchor::TopCenter),
            max_w,
        );
        return;
    }
    let swatch = |size: f32| size * 0.7;
    let gap = |size: f32| size * 0.35;
    let width = |size: f32| -> f32 {
        line.pieces
            .iter()
            .map(|(sw, text, _)| {
                base.sized(size).measure(text)[0]
                    + sw.map_or(0.0, |_| swatch(size) + gap(size))
                    + 2.0 * gap(size)
            })
            .sum::<f32>()
    };
    let size = (s.small * (max_w / width(s.small)).min(1.0)).max(MIN_TEXT_PX);
    let mut x = center[0] - width(size).min(max_w) * 0.5;
    let row_h = base.sized(size).measure("Ag")[1];
    for (sw, text, color) in &line.pieces {
        if let Some(c) = sw {
            let side = swatch(size);
            list.overlay
                .rects
                .push((Rect::new(x, center[1] + (row_h - side) * 0.5, side, side), *c));
            x += side + gap(size);
        }
        let style = base.sized(size).colored(*color).anchored(Anchor::TopLeft);
        list.overlay.text(text.clone(), [x, center[1]], style);
        x += style.measure(text)[0] + 2.0 * gap(size);
    }
}
