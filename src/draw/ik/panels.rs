//! The IK panels' text: the single-solver info column and each 3D panel's title and status
//! strips, around the 3D view of a run.

use super::joints::target_frame;
use super::world::{
    backdrop, bones, chain_meshes, ghost_keyframes, target_marker, world_triad, world_triad_length,
    world_triad_origin,
};
use super::{IkDrawing, TARGET_COLOR, fitted, metres, point, radians, significant, status_color};
use crate::draw::TextStyle;
use crate::draw::labels::push_clear;
use crate::draw::primitives::sphere;
use crate::draw::style::{self, Sizes, lighten, with_alpha};
use crate::draw::text::{MIN_TEXT_PX, fit_variant};
use crate::draw::{AXIS_COLORS, Anchor, Color, DrawList, Rect, Scene3d, Tube, Weight};
use crate::scene::ik::{IkFrame, IkScene, Keyframe, SolverFrame};
use nalgebra::Point3;

/// The single-solver info column: name, status, the numbers of the step under way, the target and
/// the bones, in that order, as many lines as fit in `col.h` (at least two: name and status). Returns the height
/// it used.
pub(super) fn info_block(list: &mut DrawList, scene: &IkScene, frame: &IkFrame, col: Rect, s: &Sizes) -> f32 {
    let run = &scene.runs[0];
    let state = &frame.solvers[0];
    let identity = super::run_identity(scene, run);
    let color = identity.color;
    let pad = 10.0 * s.scale;
    let line_h = (22.0 * s.text_scale).max(MIN_TEXT_PX * 1.3);
    let body = s.body.max(MIN_TEXT_PX);
    let mut lines: Vec<(String, Weight, Color, f32)> = Vec::new();
    lines.push((
        identity.label.to_string(),
        Weight::Bold,
        identity.ink(),
        s.heading,
    ));
    if state.finished {
        lines.push((run.status.label(), Weight::Bold, status_color(&run.status), body));
    } else if scene.tracking() {
        lines.push((
            if state.between() {
                format!("moving to target sample {}", state.keyframe + 2)
            } else {
                format!("solved target sample {}", state.keyframe + 1)
            },
            Weight::Regular,
            style::MUTED_INK,
            body,
        ));
    } else if state.between() {
        lines.push((
            format!("between iterations {} and {}", state.keyframe, state.keyframe + 1),
            Weight::Regular,
            style::MUTED_INK,
            body,
        ));
    } else {
        lines.push((
            format!("iteration {}", state.keyframe),
            Weight::Regular,
            style::MUTED_INK,
            body,
        ));
    }
    lines.push((
        format!("‖p − q‖ = {}", metres(state.residual)),
        Weight::Regular,
        style::INK,
        body,
    ));
    if let Some(r) = state.errors.rotation_residual {
        lines.push((
            format!("rotation error {}", radians(r)),
            Weight::Regular,
            style::INK,
            body,
        ));
    }
    let shown = shown_keyframe(&run.keyframes, state);
    if scene.tracking() {
        if let (Some(k), Some(warm)) = (shown.iterations_used, shown.warm_start_residual) {
            lines.push((
                format!("{k} iterations from a warm start {} away", metres(warm)),
                Weight::Regular,
                style::INK,
                body,
            ));
        }
    } else if state.keyframe == 0 && state.fraction == 0.0 {
        lines.push((
            "the start configuration".to_string(),
            Weight::Regular,
            style::INK,
            body,
        ));
    } else {
        lines.push((
            format!("step ‖Δx‖ = {}", significant(shown.step_length, 3)),
            Weight::Regular,
            style::INK,
            body,
        ));
        if let Some(sigma) = shown.smallest_singular_value {
            lines.push((
                format!("σ_min(J) = {}", significant(sigma, 3)),
                Weight::Regular,
                style::INK,
                body,
            ));
        }
        if let Some(lambda) = shown.damping {
            lines.push((
                format!("damping λ = {lambda:.1e}"),
                Weight::Regular,
                style::INK,
                body,
            ));
        }
    }
    let q = state.target;
    lines.push((
        format!("target q = ({:.2}, {:.2}, {:.2})", q.x, q.y, q.z),
        Weight::Regular,
        style::MUTED_INK,
        body,
    ));
    let chain_line = match &scene.arm {
        Some(arm) => format!(
            "{}: {} joints, {} → {}",
            arm.robot,
            arm.joint_names.len(),
            arm.base,
            arm.tip
        ),
        None => {
            let bones: Vec<String> = scene
                .setup
                .start
                .bone_lengths
                .iter()
                .map(|l| format!("{l:.2}"))
                .collect();
            format!("bones {} m", bones.join(", "))
        }
    };
    lines.push((chain_line, Weight::Regular, style::MUTED_INK, body));
    let fitting = ((col.h - 2.0 * pad) / line_h).floor().max(2.0) as usize;
    lines.truncate(fitting);
    let height = pad * 2.0 + line_h * lines.len() as f32;
    list.overlay
        .rects
        .push((Rect::new(col.x, col.y, col.w, height), style::PANEL_BACKGROUND));
    list.overlay
        .rects
        .push((Rect::new(col.x, col.y, 3.0 * s.scale.max(0.67), height), color));
    for (k, (text, weight, c, size)) in lines.into_iter().enumerate() {
        let (text, size) = fitted(&text, size, col.w - 2.0 * pad, weight);
        list.overlay.text(
            text,
            [col.x + pad, col.y + pad + line_h * (k as f32 + 0.5)],
            TextStyle::regular(size, c)
                .weighted(weight)
                .anchored(Anchor::CenterLeft),
        );
    }
    height
}

/// The keyframe whose step numbers describe a frame: the one being approached, or the one shown.
fn shown_keyframe<'a>(keyframes: &'a [Keyframe], state: &SolverFrame) -> &'a Keyframe {
    let k = state.keyframe + usize::from(state.fraction > 0.0);
    &keyframes[k.min(keyframes.len() - 1)]
}

impl IkDrawing<'_> {
    /// Run `run_index`'s 3D panel at frame `frame_index` (with a title and a status strip when
    /// the grid is labelled).
    pub(super) fn chain_panel(&self, list: &mut DrawList, run_index: usize, frame_index: usize) {
        let (scene, ws, camera): (&IkScene, _, _) = (&self.scene, self.ws, self.camera);
        let (rect, s) = (self.grid.panel(run_index), &self.grid.sizes);
        let run = &scene.runs[run_index];
        let frame = &scene.frames[frame_index];
        let state = &frame.solvers[run_index];
        let color = super::run_color(scene, run);
        let viewport = if self.grid.labelled() {
            let (title_h, line_h, info_h) = self.grid.strips();
            let viewport = style::panel_strips(list, rect, title_h, info_h);
            list.overlay
                .rects
                .push((Rect::new(rect.x, rect.y, rect.w, 3.0 * s.scale.max(0.67)), color));
            let identity = super::run_identity(scene, run);
            let (name, name_px) = fitted(identity.label, s.heading, rect.w - 8.0, Weight::Bold);
            list.overlay.text(
                name,
                [rect.x + rect.w * 0.5, rect.y + 2.0 + title_h * 0.5],
                TextStyle::bold(name_px, identity.ink()).anchored(Anchor::Center),
            );
            // Each line as wordings from the most explicit to the shortest, for narrow panels.
            let (status, status_c, weight) = if state.finished {
                (vec![run.status.label()], status_color(&run.status), Weight::Bold)
            } else {
                let (a, b) = (state.keyframe, state.keyframe + 1);
                let text = match (scene.tracking(), state.between()) {
                    (true, false) => vec![format!("sample {}", a + 1)],
                    (true, true) => vec![format!("to sample {}", b + 1)],
                    (false, false) => vec![format!("iteration {a}")],
                    (false, true) => vec![
                        format!("between iterations {a} and {b}"),
                        format!("iterations {a} → {b}"),
                        format!("{a} → {b}"),
                    ],
                };
                (text, style::MUTED_INK, Weight::Regular)
            };
            let residual = match state.errors.rotation_residual {
                Some(r) => vec![
                    format!("‖p − q‖ = {}, rotation {}", metres(state.residual), radians(r)),
                    format!("{}, {}", metres(state.residual), radians(r)),
                ],
                None => vec![
                    format!("‖p − q‖ = {}", metres(state.residual)),
                    metres(state.residual),
                ],
            };
            let top = rect.y + rect.h - info_h + 3.0 * s.scale;
            for (k, (variants, c, weight)) in [
                (status, status_c, weight),
                (residual, style::MUTED_INK, Weight::Regular),
            ]
            .into_iter()
            .enumerate()
            {
                let (text, size) = fit_variant(&variants, s.small, weight, rect.w - 8.0, MIN_TEXT_PX);
                list.overlay.text(
                    text,
                    [rect.x + rect.w * 0.5, top + line_h * (k as f32 + 0.5)],
                    TextStyle::regular(size, c)
                        .weighted(weight)
                        .anchored(Anchor::Center),
                );
            }
            viewport
        } else {
            rect
        };
        let mut view = Scene3d::new(viewport, camera);
        view.background = Some(style::PANEL_BACKGROUND);
        backdrop(&mut view, scene, &state.pose, ws);
        world_triad(&mut view, &state.pose, ws);
        target_marker(&mut view, &state.target, ws);
        if let Some(orientation) = scene.setup.goal.orientation() {
            target_frame(&mut view, &state.target, &orientation, ws);
        }
        for (age, k) in ghost_keyframes(state).into_iter().enumerate() {
            let alpha = 0.32 - 0.04 * age as f32;
            bones(
                &mut view,
                &run.keyframes[k].pose,
                ws,
                with_alpha(lighten(color, 0.25), alpha),
            );
        }
        let path: Vec<Point3<f32>> = scene
            .effector_path(run_index, frame_index)
            .iter()
            .map(point)
            .collect();
        if path.len() >= 2 {
            view.tubes.push(Tube {
                points: path,
                radius: 0.011 * ws.unit,
                color,
            });
        }
        chain_meshes(
            &mut view,
            &scene.setup.chain,
            &state.configuration,
            &state.pose,
            ws,
        );
        let tip = point(&state.pose.end_effector());
        view.meshes.push(sphere(tip, 0.05 * ws.unit, color));
        list.scenes.push(view);

        let label_px = s.small.max(MIN_TEXT_PX);
        let offset = 10.0 * s.scale.max(0.6);
        // The world triad's axis names, just past its tips, and the target and tip names, each
        // moved clear of the ones placed before it (crate::draw::labels::push_clear).
        let mut taken = Vec::new();
        let origin = world_triad_origin(&state.pose, ws);
        for (axis, name) in ["x", "y", "z"].into_iter().enumerate() {
            let mut tip = origin;
            tip[axis] += 1.3 * world_triad_length(ws);
            if let Some(p) = camera.project(&tip, &viewport) {
                let style = TextStyle::bold(label_px, AXIS_COLORS[axis]).anchored(Anchor::Center);
                push_clear(&mut list.overlay, style.label(name, p), &viewport, &mut taken);
            }
        }
        if let Some([x, y]) = camera.project(&point(&state.target), &viewport) {
            let style = TextStyle::bold(label_px * 1.1, TARGET_COLOR).anchored(Anchor::BottomLeft);
            push_clear(
                &mut list.overlay,
                style.label("q", [x + offset, y - offset]),
                &viewport,
                &mut taken,
            );
        }
        if let Some([x, y]) = camera.project(&tip, &viewport) {
            let style = TextStyle::bold(label_px * 1.1, super::run_identity(scene, run).ink())
                .anchored(Anchor::TopRight);
            push_clear(
                &mut list.overlay,
                style.label("p", [x - offset, y + offset]),
                &viewport,
                &mut taken,
            );
        }
    }
}
