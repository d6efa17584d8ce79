//! The inverse-kinematics layout. One solver: a large 3D view on the left and, on the right, the
//! solver's numbers and a plot of the residual against iteration. Several solvers (`--solver
//! all`): a row of 3D panels, one per solver, each labelled with how its run ended, and below them
//! one residual plot with a curve per solver. Every plot is log-scaled with a cursor at the
//! current iteration.
//!
//! Each 3D view, from one fixed camera that frames everything the animation ever draws: a
//! ground grid, the target q (a translucent sphere with a cross and a drop line to the floor),
//! faded ghosts of the last [`GHOSTS`] keyframes, the bones as solid octahedra rolled with their
//! joint frames, joints as spheres with small RGB frame triads, and the path of the end effector
//! p so far.

use super::TextStyle;
use super::header::{self, HeaderLayout};
use super::identity::Identified;
use super::plot::{LegendPlacement, Plot, Series};
use super::primitives::{along_with_side, circle, cylinder, ground_grid, sphere, triad};
use super::style::{self, Sizes, lighten, with_alpha};
use super::text::{MIN_TEXT_PX, fit_text, measure};
use super::{Anchor, Camera, Color, DrawList, MeshInstance, Rect, Scene3d, Shape, Tube, Weight};
use crate::Result;
use crate::chain::{Pose, SolverKind};
use crate::scene::ik::{IkFrame, IkScene, Keyframe, RunStatus, SolverFrame};
use nalgebra::{Matrix3, Point3, Unit, Vector3};

/// How many earlier keyframes are drawn as translucent ghosts.
pub const GHOSTS: usize = 6;

/// The least height in pixels the residual plot is given next to the single-solver info block.
pub const MIN_PLOT_HEIGHT: f32 = 110.0;

/// The residual drawn for an exact zero on the log plot (metres).
pub const RESIDUAL_FLOOR: f64 = 1e-16;

/// The colour of the target marker.
pub const TARGET_COLOR: Color = [0.80, 0.12, 0.55, 1.0];

/// Bones of the current pose.
pub const BONE_COLOR: Color = style::BODY;

/// The colour of a solver: its registry colour ([`Identified::identity`]).
pub fn solver_color(solver: SolverKind) -> Color {
    solver.identity().color
}

/// The name a panel shows for a solver: its registry label.
pub fn solver_label(solver: SolverKind) -> &'static str {
    solver.identity().label
}

/// Status text of a run that converged (or tracked every sample): green.
pub const CONVERGED_COLOR: Color = [0.173, 0.627, 0.173, 1.0];
/// Status text of a run that stopped before converging: orange.
pub const STOPPED_COLOR: Color = [1.000, 0.498, 0.055, 1.0];
/// Status text of an unreachable target: red.
pub const UNREACHABLE_COLOR: Color = [0.839, 0.153, 0.157, 1.0];

/// The colour of a finished run's status label: green converged, orange stopped, red unreachable
/// (the words say it too; these are status colours, not a solver's).
fn status_color(status: &RunStatus) -> Color {
    match status {
        RunStatus::Converged { .. } => CONVERGED_COLOR,
        RunStatus::Stopped { .. } => STOPPED_COLOR,
        RunStatus::Unreachable { .. } => UNREACHABLE_COLOR,
        RunStatus::Tracked { .. } if status.succeeded() => CONVERGED_COLOR,
        RunStatus::Tracked { .. } => STOPPED_COLOR,
    }
}

/// `text` at a size no larger than `size` that fits in `max_w` pixels, cut with an ellipsis where
/// it does not fit at [`MIN_TEXT_PX`]: [`fit_text`].
fn fitted(text: &str, size: f32, max_w: f32, weight: Weight) -> (String, f32) {
    fit_text(text, size, weight, max_w, MIN_TEXT_PX)
}

/// A distance for a label: three decimals from 1 cm up, scientific notation below, 0 as "0 m".
pub fn metres(d: f64) -> String {
    if d == 0.0 {
        "0 m".to_string()
    } else if d >= 0.01 {
        format!("{d:.3} m")
    } else {
        format!("{d:.1e} m")
    }
}

fn point(v: &Vector3<f64>) -> Point3<f32> {
    Point3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// The world lengths of the drawing, scaled to the chain: `unit` is the total bone length over 2.4
/// (1 for the default chain 1.0, 0.8, 0.6); `floor_z` the height of the ground grid, a little
/// below everything drawn; `lo`, `hi` the corners of [`IkScene::bounds`].
#[derive(Clone, Copy, Debug)]
struct WorldSizes {
    unit: f32,
    floor_z: f32,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

/// Azimuth and elevation (degrees) of the IK camera: a three-quarter view from the -y side, so
/// that the rest chain, along +x, runs left to right.
pub const VIEW_ANGLES: (f32, f32) = (-62.0, 28.0);

/// The fraction of the viewport's half-width and half-height the drawing may fill.
pub const FILL: f32 = 0.86;

/// The fixed camera of every frame: [`VIEW_ANGLES`], looking at the centre of everything drawn,
/// just far enough that every joint of every frame, every target and the feet of the base and
/// the target's drop line project inside [`FILL`] of the viewport.
///
/// With forward f, right r, up u and the eye at c - d f, a point p at view coordinates
/// (x, y, z) = (r, u, f) . (p - c) lands at |x| / ((d + z) tan(fov_x / 2)) in normalised
/// coordinates, so d = max over p of max(|x| / (FILL tan(fov_x / 2)), |y| / (FILL tan(fov_y / 2))) - z.
pub fn ik_camera(scene: &IkScene, aspect: f32) -> Camera {
    fitted_camera(scene, world_sizes(scene), aspect)
}

/// [`ik_camera`] for the world sizes `ws` of `scene`.
fn fitted_camera(scene: &IkScene, ws: WorldSizes, aspect: f32) -> Camera {
    let (lo, hi) = (ws.lo, ws.hi);
    let fov_y = 30.0_f32;
    let ty = (fov_y.to_radians() / 2.0).tan();
    let tx = ty * aspect;
    let unit_camera = Camera::orbit(Point3::origin(), 1.0, VIEW_ANGLES.0, VIEW_ANGLES.1, fov_y);
    let forward = (unit_camera.target - unit_camera.eye).normalize();
    let right = forward.cross(&Vector3::z()).normalize();
    let up = right.cross(&forward);
    let points = framed_points(scene, ws);
    // The distance that fits every point around `center`, and the points' normalised extent there.
    let fit = |center: Point3<f32>| {
        let view = |p: &Point3<f32>| {
            let v = p - center;
            (right.dot(&v), up.dot(&v), forward.dot(&v))
        };
        let distance = points.iter().map(view).fold(0.5 * ws.unit, |d, (x, y, z)| {
            d.max((x.abs() / (FILL * tx)).max(y.abs() / (FILL * ty)) - z)
        });
        let (mut x_range, mut y_range) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
        for (x, y, z) in points.iter().map(view) {
            let (nx, ny) = (x / ((distance + z) * tx), y / ((distance + z) * ty));
            x_range = (x_range.0.min(nx), x_range.1.max(nx));
            y_range = (y_range.0.min(ny), y_range.1.max(ny));
        }
        (distance, x_range, y_range)
    };
    // Centre on the box, then shift the centre so that the drawing's projection is centred too.
    let mut center = point(&((lo + hi) * 0.5));
    let (distance, x_range, y_range) = fit(center);
    center += right * (0.5 * (x_range.0 + x_range.1) * distance * tx)
        + up * (0.5 * (y_range.0 + y_range.1) * distance * ty);
    let (distance, _, _) = fit(center);
    Camera::orbit(center, distance, VIEW_ANGLES.0, VIEW_ANGLES.1, fov_y)
}

/// The points the camera must frame: every joint and target of every frame (each widened by a
/// small margin), the feet of the target drop lines and the foot of the base stand.
fn framed_points(scene: &IkScene, ws: WorldSizes) -> Vec<Point3<f32>> {
    let margin = 0.1 * ws.unit;
    let mut points = Vec::new();
    let widen = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
    ];
    for f in &scene.frames {
        for s in &f.solvers {
            for p in s.pose.joint_positions.iter().chain([&s.target]) {
                let p = point(p);
                points.extend(widen.iter().map(|d| p + d * margin));
            }
            points.push(Point3::new(s.target.x as f32, s.target.y as f32, ws.floor_z));
        }
    }
    for f in &scene.frames {
        for s in &f.solvers {
            let base = point(&s.pose.joint_positions[0]);
            points.push(Point3::new(base.x, base.y, ws.floor_z));
        }
    }
    points
}

fn world_sizes(scene: &IkScene) -> WorldSizes {
    let total: f64 = scene.setup.start.bone_lengths.iter().sum();
    let (lo, hi) = scene.bounds();
    let unit = (total / 2.4).max(1e-3) as f32;
    WorldSizes {
        unit,
        floor_z: lo.z as f32 - 0.12 * unit,
        lo,
        hi,
    }
}

/// Everything frame `index` of `scene` shows, at `width` x `height`: [`IkDrawing::frame`] of a
/// drawing made for this one frame (of a copy of the scene).
///
/// Errors ([`crate::Error::Input`]) when the image is too small for the plot's labels.
pub fn draw_frame(scene: &IkScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    IkDrawing::new(scene.clone(), width, height).frame(index)
}

/// Where a frame's parts go at one image size; the same for every frame of an animation.
#[derive(Clone)]
struct Grid {
    sizes: Sizes,
    /// The header, laid out with the widest status (the last frame's).
    header: HeaderLayout,
    width: f32,
    height: f32,
    header_h: f32,
    margin: f32,
    /// Number of 3D panels (runs).
    panels: usize,
    /// One run: the width of the 3D view left of the info column. Several: unused.
    view_w: f32,
    /// Several runs: columns of the two rows of cells, and a cell's size.
    cols: usize,
    cell_w: f32,
    cell_h: f32,
}

impl Grid {
    fn new(scene: &IkScene, width: u32, height: u32) -> Grid {
        let panels = scene.runs.len();
        let sizes = Sizes::for_height(height);
        let (w, h) = (width as f32, height as f32);
        let widest = progress(scene, scene.steps());
        let header = header::layout(w, &title(scene), &widest, &progress_style(&sizes), &sizes);
        let header_h = header.height;
        let margin = sizes.margin.max(6.0);
        // Two rows of cells, panels first; the plot takes the cells left in the second row.
        let cols = (panels + 1).div_ceil(2).max(2);
        Grid {
            sizes,
            header,
            width: w,
            height: h,
            header_h,
            margin,
            panels,
            // The column is 36 % of the width, widened on small images for the plot's fixed-size text.
            view_w: (w - (w * 0.36).max((w * 0.5).min(180.0))).round(),
            cols,
            cell_w: (w - margin) / cols as f32 - margin,
            cell_h: (h - header_h - margin) / 2.0 - margin,
        }
    }

    /// Whether the panels carry title and status strips (several runs).
    fn labelled(&self) -> bool {
        self.panels != 1
    }

    /// Cell `k` of the two-row layout.
    fn cell(&self, k: usize) -> Rect {
        Rect::new(
            self.margin + (k % self.cols) as f32 * (self.cell_w + self.margin),
            self.header_h + (k / self.cols) as f32 * (self.cell_h + self.margin),
            self.cell_w,
            self.cell_h,
        )
    }

    /// The rect of 3D panel `k`, strips included.
    fn panel(&self, k: usize) -> Rect {
        if self.labelled() {
            self.cell(k)
        } else {
            Rect::new(
                self.margin,
                self.header_h,
                self.view_w - 1.5 * self.margin,
                self.height - self.header_h - self.margin,
            )
        }
    }

    /// Heights of a labelled panel's title strip, of a status line and of the status strip.
    fn strips(&self) -> (f32, f32, f32) {
        let s = &self.sizes;
        let title_h = (30.0 * s.scale).max(MIN_TEXT_PX * 1.7);
        let line_h = (19.0 * s.scale).max(MIN_TEXT_PX * 1.25);
        (title_h, line_h, 2.0 * line_h + 6.0 * s.scale)
    }

    /// The 3D viewport of panel `k`: the panel less its strips when labelled.
    fn viewport(&self, k: usize) -> Rect {
        let rect = self.panel(k);
        if self.labelled() {
            let (title_h, _, info_h) = self.strips();
            Rect::new(rect.x, rect.y + title_h, rect.w, rect.h - title_h - info_h)
        } else {
            rect
        }
    }
}

/// One IK animation drawn at one image size. What every frame shares is computed once here: the
/// layout, the world sizes and the fixed camera, which frames every frame of the animation (so
/// fitting it per frame would make drawing the animation quadratic in its length). It owns its
/// scene, so that an animation can be built and kept before it is rendered.
pub struct IkDrawing {
    scene: IkScene,
    grid: Grid,
    ws: WorldSizes,
    camera: Camera,
}

impl IkDrawing {
    /// The layout of `scene` at `width` x `height` and its camera ([`ik_camera`]).
    pub fn new(scene: IkScene, width: u32, height: u32) -> Self {
        let grid = Grid::new(&scene, width, height);
        // Every panel has the viewport size of the first.
        let viewport = grid.viewport(0);
        let ws = world_sizes(&scene);
        let camera = fitted_camera(&scene, ws, viewport.w / viewport.h);
        IkDrawing {
            scene,
            grid,
            ws,
            camera,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &IkScene {
        &self.scene
    }

    /// Everything frame `index` shows (the last frame for an index past the end).
    ///
    /// Errors ([`crate::Error::Input`]) when the image is too small for the plot's labels.
    pub fn frame(&self, index: usize) -> Result<DrawList> {
        let scene = &self.scene;
        let g = &self.grid;
        let index = index.min(scene.frames.len().saturating_sub(1));
        let frame = &scene.frames[index];
        let s = &g.sizes;
        let mut list = DrawList::new(g.width as u32, g.height as u32, style::BACKGROUND);
        let (header_h, margin) = (g.header_h, g.margin);
        let status = progress(scene, frame.step);
        header::paint(&mut list, &g.header, &status, progress_style(s), s);
        for m in 0..g.panels {
            self.chain_panel(&mut list, m, index);
        }
        let (w, h) = (g.width, g.height);
        if !g.labelled() {
            let col_x = g.view_w;
            let col_w = w - col_x - margin;
            // The info block gives up its last lines before the plot drops below MIN_PLOT_HEIGHT.
            let info_room = h - header_h - 2.0 * margin - MIN_PLOT_HEIGHT;
            let info_h = info_block(
                &mut list,
                scene,
                frame,
                Rect::new(col_x, header_h, col_w, info_room),
                s,
            );
            let plot_top = header_h + info_h + margin;
            let plot = Rect::new(col_x, plot_top, col_w, h - plot_top - margin);
            residual_plot(scene, frame, plot, s.scale).draw(&mut list.overlay)?;
        } else {
            let first = g.cell(g.panels);
            let plot = Rect::new(first.x, first.y, w - margin - first.x, g.cell_h);
            residual_plot(scene, frame, plot, s.scale).draw(&mut list.overlay)?;
        }
        Ok(list)
    }
}

/// The header's title: the solver, or how many run, and whether the target moves.
fn title(scene: &IkScene) -> String {
    match (scene.tracking(), scene.runs.len()) {
        (true, 1) => format!(
            "Reaching for a moving target: {}",
            solver_label(scene.runs[0].solver)
        ),
        (true, _) => "Reaching for a moving target, warm-started".to_string(),
        (false, 1) => format!("Inverse kinematics: {}", solver_label(scene.runs[0].solver)),
        (false, n) => format!("Inverse kinematics: {n} solvers from the same start"),
    }
}

/// The header's status at step `step`: the iteration or target sample of all.
fn progress(scene: &IkScene, step: usize) -> String {
    if scene.tracking() {
        format!("target sample {step} of {}", scene.steps())
    } else {
        format!("iteration {step} of {}", scene.steps())
    }
}

/// The style of the header's status.
fn progress_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}

/// The single-solver info column: name, status, the numbers of the step under way, the target and
/// the bones, in that order, as many lines as fit in `col.h` (at least two: name and status). Returns the height
/// it used.
fn info_block(list: &mut DrawList, scene: &IkScene, frame: &IkFrame, col: Rect, s: &Sizes) -> f32 {
    let run = &scene.runs[0];
    let state = &frame.solvers[0];
    let identity = run.solver.identity();
    let color = identity.color;
    let pad = 10.0 * s.scale;
    let line_h = (22.0 * s.scale).max(MIN_TEXT_PX * 1.3);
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
            if state.fraction > 0.0 {
                format!("moving to target sample {}", state.keyframe + 1)
            } else {
                format!("solved target sample {}", state.keyframe)
            },
            Weight::Regular,
            style::MUTED_INK,
            body,
        ));
    } else if state.fraction > 0.0 {
        lines.push((
            format!("step {} → {}", state.keyframe, state.keyframe + 1),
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
            format!("step ‖Δx‖ = {:.3}", shown.step_length),
            Weight::Regular,
            style::INK,
            body,
        ));
        if let Some(sigma) = shown.smallest_singular_value {
            lines.push((
                format!("σ_min(J) = {sigma:.3}"),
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
    let bones: Vec<String> = scene
        .setup
        .start
        .bone_lengths
        .iter()
        .map(|l| format!("{l:.2}"))
        .collect();
    lines.push((
        format!("bones {} m", bones.join(", ")),
        Weight::Regular,
        style::MUTED_INK,
        body,
    ));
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

impl IkDrawing {
    /// Run `run_index`'s 3D panel at frame `frame_index` (with a title and a status strip when
    /// the grid is labelled).
    fn chain_panel(&self, list: &mut DrawList, run_index: usize, frame_index: usize) {
        let (scene, ws, camera) = (&self.scene, self.ws, self.camera);
        let (rect, s) = (self.grid.panel(run_index), &self.grid.sizes);
        let run = &scene.runs[run_index];
        let frame = &scene.frames[frame_index];
        let state = &frame.solvers[run_index];
        let color = solver_color(run.solver);
        let viewport = if self.grid.labelled() {
            let (title_h, line_h, info_h) = self.grid.strips();
            let viewport = style::panel_strips(list, rect, title_h, info_h);
            list.overlay
                .rects
                .push((Rect::new(rect.x, rect.y, rect.w, 3.0 * s.scale.max(0.67)), color));
            let (name, name_px) = fitted(solver_label(run.solver), s.heading, rect.w - 8.0, Weight::Bold);
            list.overlay.text(
                name,
                [rect.x + rect.w * 0.5, rect.y + 2.0 + title_h * 0.5],
                TextStyle::bold(name_px, run.solver.identity().ink()).anchored(Anchor::Center),
            );
            let (status, status_c, weight) = if state.finished {
                (run.status.label(), status_color(&run.status), Weight::Bold)
            } else if scene.tracking() {
                (
                    format!("sample {}", state.keyframe),
                    style::MUTED_INK,
                    Weight::Regular,
                )
            } else {
                (
                    format!("iteration {}", state.keyframe),
                    style::MUTED_INK,
                    Weight::Regular,
                )
            };
            let residual = format!("‖p − q‖ = {}", metres(state.residual));
            let top = rect.y + rect.h - info_h + 3.0 * s.scale;
            for (k, (text, c, weight)) in [
                (status, status_c, weight),
                (residual, style::MUTED_INK, Weight::Regular),
            ]
            .into_iter()
            .enumerate()
            {
                let (text, size) = fitted(&text, s.small, rect.w - 8.0, weight);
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
        target_marker(&mut view, &state.target, ws);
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
        chain_meshes(&mut view, &state.pose, ws);
        let tip = point(&state.pose.end_effector());
        view.meshes.push(sphere(tip, 0.05 * ws.unit, color));
        list.scenes.push(view);

        let label_px = s.small.max(MIN_TEXT_PX);
        let offset = 10.0 * s.scale.max(0.6);
        if let Some([x, y]) = camera.project(&point(&state.target), &viewport) {
            list.overlay.text(
                "q",
                [x + offset, y - offset],
                TextStyle::bold(label_px * 1.1, TARGET_COLOR).anchored(Anchor::BottomLeft),
            );
        }
        if let Some([x, y]) = camera.project(&tip, &viewport) {
            list.overlay.text(
                "p",
                [x - offset, y + offset],
                TextStyle::bold(label_px * 1.1, run.solver.identity().ink()).anchored(Anchor::TopRight),
            );
        }
    }
}

/// The keyframes drawn as ghosts at a frame, newest first: up to [`GHOSTS`] before the pose shown.
fn ghost_keyframes(state: &SolverFrame) -> Vec<usize> {
    let newest = if state.fraction > 0.0 {
        Some(state.keyframe)
    } else {
        state.keyframe.checked_sub(1)
    };
    match newest {
        None => Vec::new(),
        Some(k) => (k.saturating_sub(GHOSTS - 1)..=k).rev().collect(),
    }
}

/// The ground grid under everything, the stand under joint 0 of `pose` (it moves with a movable
/// base) and, for a moving target, its path.
fn backdrop(view: &mut Scene3d, scene: &IkScene, pose: &Pose, ws: WorldSizes) {
    let (lo, hi) = (ws.lo, ws.hi);
    let reach = lo.xy().abs().sup(&hi.xy().abs()).max() as f32 + 0.4 * ws.unit;
    let spacing = super::plot::nice_step(f64::from(reach), 4) as f32;
    let cells = ((2.0 * reach / spacing).ceil() as usize).max(2);
    view.tubes.extend(ground_grid(
        ws.floor_z,
        cells,
        spacing,
        0.005 * ws.unit,
        style::GUIDE,
    ));
    let base = point(&pose.joint_positions[0]);
    let foot = Point3::new(base.x, base.y, ws.floor_z);
    view.meshes
        .extend(cylinder(foot, base, 0.05 * ws.unit, [0.45, 0.46, 0.50, 1.0]));
    view.meshes.push(MeshInstance {
        shape: Shape::Cylinder,
        transform: nalgebra::Matrix4::new_translation(&foot.coords)
            * nalgebra::Matrix4::new_nonuniform_scaling(&Vector3::new(
                0.16 * ws.unit,
                0.16 * ws.unit,
                0.02 * ws.unit,
            )),
        color: [0.45, 0.46, 0.50, 1.0],
    });
    if let crate::scene::ik::Goal::Circle(c) = &scene.setup.goal {
        view.tubes.push(Tube {
            points: circle(
                point(&c.center),
                &Unit::new_normalize(Vector3::z()),
                c.radius as f32,
                120,
            ),
            radius: 0.006 * ws.unit,
            color: with_alpha(TARGET_COLOR, 0.45),
        });
    }
}

/// The target: a translucent sphere, a dark cross through it and a drop line to the floor.
fn target_marker(view: &mut Scene3d, q: &Vector3<f64>, ws: WorldSizes) {
    let c = point(q);
    let r = 0.085 * ws.unit;
    for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
        view.meshes.extend(cylinder(
            c - axis * (1.5 * r),
            c + axis * (1.5 * r),
            0.1 * r,
            [0.45, 0.05, 0.30, 1.0],
        ));
    }
    let floor = Point3::new(c.x, c.y, ws.floor_z);
    view.meshes
        .extend(cylinder(floor, c, 0.006 * ws.unit, with_alpha(TARGET_COLOR, 0.5)));
    view.meshes
        .push(sphere(floor, 0.03 * ws.unit, with_alpha(TARGET_COLOR, 0.5)));
    view.meshes.push(sphere(c, r, with_alpha(TARGET_COLOR, 0.35)));
}

/// The bones of `pose` as octahedra rolled with their joint frames (side = the frame's y axis).
fn bones(view: &mut Scene3d, pose: &Pose, ws: WorldSizes, color: Color) {
    let p = &pose.joint_positions;
    for k in 0..p.len() - 1 {
        let (a, b) = (point(&p[k]), point(&p[k + 1]));
        let length = (b - a).norm();
        let side: Vector3<f32> = pose.joint_frames[k].matrix().column(1).map(|v| v as f32);
        let radius = (0.075 * length).min(0.09 * ws.unit);
        if let Some(transform) = along_with_side(a, b, radius, &side) {
            view.meshes.push(MeshInstance {
                shape: Shape::Bone,
                transform,
                color,
            });
        }
    }
}

/// The current pose: bones, joint spheres and every joint's frame triad.
fn chain_meshes(view: &mut Scene3d, pose: &Pose, ws: WorldSizes) {
    bones(view, pose, ws, BONE_COLOR);
    let n = pose.joint_positions.len();
    for (k, (p, frame)) in pose.joint_positions.iter().zip(&pose.joint_frames).enumerate() {
        let c = point(p);
        if k + 1 < n {
            view.meshes.push(sphere(c, 0.045 * ws.unit, style::INK));
        }
        let m: Matrix3<f32> = frame.matrix().map(|v| v as f32);
        view.meshes
            .extend(triad(c, &m, 0.24 * ws.unit, 0.011 * ws.unit, 1.0));
    }
}

/// The residual against iteration (or target sample), log scale, cursor at the current frame.
fn residual_plot(scene: &IkScene, frame: &IkFrame, rect: Rect, scale: f32) -> Plot {
    let floor = |r: f64| r.max(RESIDUAL_FLOOR);
    let (long_title, x_label) = if scene.tracking() {
        ("Residual ‖p − q‖ after each solve (log)", "target sample")
    } else {
        ("Residual ‖p − q‖ per iteration (log)", "iteration")
    };
    // Shorten the title to fit a small panel rather than shrinking it.
    let title_px = super::plot::PlotSizes::for_scale(scale).title;
    let title = [long_title, "Residual ‖p − q‖ (log)", "‖p − q‖"]
        .into_iter()
        .find(|t| measure(t, title_px, Weight::Bold)[0] <= rect.w - 24.0)
        .unwrap_or("‖p − q‖");
    let mut plot = Plot::new(rect, title);
    plot.scale = scale;
    plot.x_label = x_label.into();
    plot.y_label = if rect.w >= 360.0 { "metres" } else { "m" }.into();
    plot.log_y = true;
    let single = scene.runs.len() == 1;
    for run in &scene.runs {
        let points = run
            .keyframes
            .iter()
            .enumerate()
            .map(|(k, kf)| [k as f64, floor(kf.residual)])
            .collect();
        let name = if scene.tracking() {
            "solved"
        } else {
            run.solver.name()
        };
        plot.series
            .push(Series::new(name, solver_color(run.solver), points));
        if single && scene.tracking() {
            let warm = run
                .keyframes
                .iter()
                .enumerate()
                .filter_map(|(k, kf)| kf.warm_start_residual.map(|r| [k as f64, floor(r)]))
                .collect();
            plot.series.push(
                Series::new(
                    "before (warm start)",
                    lighten(solver_color(run.solver), 0.35),
                    warm,
                )
                .dashed(),
            );
        }
    }
    let steps = scene.steps().max(1) as f64;
    plot.series.push(
        Series::new(
            format!("tolerance {:.0e}", scene.setup.tolerance),
            style::MUTED_INK,
            vec![[0.0, scene.setup.tolerance], [steps, scene.setup.tolerance]],
        )
        .dashed(),
    );
    plot.x_range = Some((0.0, steps));
    let (lo, hi) = plot
        .series
        .iter()
        .flat_map(|series| series.points.iter().map(|p| p[1]))
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
    plot.y_range = Some((lo * 0.3, hi * 3.0));
    plot.legend = if single && rect.w >= 360.0 {
        LegendPlacement::Auto
    } else {
        LegendPlacement::Hidden
    };
    plot.cursor_x = Some(frame.step as f64 + frame.fraction);
    plot
}
