//! The inverse-kinematics layout. One solver: a large 3D view on the left and, on the right, the
//! solver's numbers and a plot of the residual against iteration. Several solvers (`--solver
//! all`): a row of 3D panels, one per solver, each labelled with how its run ended, and below them
//! one residual plot with a curve per solver. Every plot is log-scaled with a cursor at the
//! current iteration.
//!
//! Each 3D view, from one fixed camera that frames everything the animation ever draws: a
//! ground grid, the target q (a translucent sphere with a cross and a drop line to the floor),
//! faded ghosts of the last [`GHOSTS`] keyframes, the bones as solid octahedra rolled with their
//! joint frames, each joint as its kind (ball joints as spheres with RGB frame triads, hinges as
//! cylinders along their axes, prismatic joints as sliders on their travel, limits as arcs near
//! them), the tip's frame and an orientation target's frame as triads, and the path of the end
//! effector p so far.
//!
//! | file | content |
//! |------|---------|
//! | [`camera`](mod@camera) | the fixed camera that frames the whole animation, world sizes |
//! | [`grid`] | where the header, panels, info column and plot go at one image size |
//! | [`world`] | the 3D content: ground, stand, target, bones, ghosts |
//! | [`joints`] | each joint as its kind, limit arcs, the tip's and the target's frames |
//! | [`panels`] | the info column and the panels' title and status strips |
//! | [`residual`] | the residual plot |

mod camera;
mod grid;
mod joints;
mod panels;
mod residual;
mod world;

pub use camera::{FILL, VIEW_ANGLES, ik_camera};
pub use joints::{FRAME_TRIAD, JOINT_COLOR, LIMIT_COLOR, NEAR_LIMIT, RAIL_COLOR};

use crate::Result;
use crate::chain::SolverKind;
use crate::draw::TextStyle;
use crate::draw::fit;
use crate::draw::header::{self};
use crate::draw::identity::Identified;
use crate::draw::style::{self, Sizes};
use crate::draw::text::{MIN_TEXT_PX, fit_text};
use crate::draw::{Camera, Color, DrawList, Rect, Weight};
use crate::scene::ik::{IkScene, RunStatus};
use camera::{WorldSizes, fitted_camera, world_sizes};
use grid::Grid;
use nalgebra::{Point3, Vector3};
use panels::info_block;
use residual::residual_plot;
use std::borrow::Cow;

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

/// The bones of `pose` as the IK views draw them (octahedra in [`BONE_COLOR`], rolled with their
/// joint frames), for another mode's chain; `unit` is that drawing's world unit.
pub(super) fn draw_bones(view: &mut crate::draw::Scene3d, pose: &crate::chain::Pose, unit: f32) {
    let ws = WorldSizes {
        unit,
        floor_z: 0.0,
        lo: Vector3::zeros(),
        hi: Vector3::zeros(),
    };
    world::bones(view, pose, ws, BONE_COLOR);
}

/// The colour of a solver: its registry colour ([`Identified::identity`]).
pub fn solver_color(solver: SolverKind) -> Color {
    solver.identity().color
}

/// The colour of `run` in `scene`: its solver's, or with Jacobians compared its Jacobian's
/// ([`Identified::identity`] of [`crate::chain::JacobianKind`]), since one solver runs them all.
pub fn run_color(scene: &IkScene, run: &crate::scene::ik::SolverRun) -> Color {
    run_identity(scene, run).color
}

/// The identity (label and colour) of `run` in `scene`: its solver's, or with Jacobians compared
/// "SOLVER, KIND Jacobian" in the Jacobian's colour.
pub fn run_identity(scene: &IkScene, run: &crate::scene::ik::SolverRun) -> crate::draw::identity::Identity {
    if scene.compares_jacobians() {
        let label = match run.jacobian {
            crate::chain::JacobianKind::Exact => "exact Jacobian",
            crate::chain::JacobianKind::Lecture => "lecture's Jacobian",
            crate::chain::JacobianKind::CentralDifference => "numeric Jacobian",
            crate::chain::JacobianKind::Manifold => "on-manifold Jacobian",
        };
        crate::draw::identity::Identity {
            label,
            color: run.jacobian.identity().color,
        }
    } else {
        run.solver.identity()
    }
}

/// The short name of `run` for legends: the solver's ([`short_solver_label`]), or with Jacobians
/// compared the Jacobian's (`exact`, `lecture`, ...).
///
/// [`short_solver_label`]: crate::draw::identity::short_solver_label
pub fn run_short_label(scene: &IkScene, run: &crate::scene::ik::SolverRun) -> &'static str {
    if scene.compares_jacobians() {
        run.jacobian.name()
    } else {
        crate::draw::identity::short_solver_label(run.solver)
    }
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
        RunStatus::Unreachable { .. } | RunStatus::Stalled { .. } => UNREACHABLE_COLOR,
        RunStatus::Tracked { .. } if status.succeeded() => CONVERGED_COLOR,
        RunStatus::Tracked { .. } => STOPPED_COLOR,
    }
}

/// `text` at a size no larger than `size` that fits in `max_w` pixels, cut with an ellipsis where
/// it does not fit at [`MIN_TEXT_PX`]: [`fit_text`].
fn fitted(text: &str, size: f32, max_w: f32, weight: Weight) -> (String, f32) {
    fit_text(text, size, weight, max_w, MIN_TEXT_PX)
}

/// A distance for a label: [`significant`] to three digits, with its unit, "0 m" for zero.
pub fn metres(d: f64) -> String {
    with_unit(d, "m")
}

/// An angle for a label: [`significant`] to three digits, "0 rad" for zero.
pub fn radians(a: f64) -> String {
    with_unit(a, "rad")
}

/// `v` to three [`significant`] digits and its unit, "0 unit" for zero.
fn with_unit(v: f64, unit: &str) -> String {
    format!("{} {unit}", significant(v, 3))
}

/// `v` to `digits` significant digits (at least 1): fixed-point for 0.01 <= |v| < 10^5 (with
/// digits - 1 - floor(log10 |v|) decimals, none for large values), scientific notation
/// otherwise ("4.00e-6"), so that a small value never prints as zero; "0" for zero.
pub fn significant(v: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { format!("{v}") };
    }
    let magnitude = v.abs().log10().floor() as i64;
    if (-2..5).contains(&magnitude) {
        let decimals = (digits as i64 - 1 - magnitude).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.*e}", digits - 1)
    }
}

fn point(v: &Vector3<f64>) -> Point3<f32> {
    Point3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// Everything frame `index` of `scene` shows, at `width` x `height`: [`IkDrawing::frame`] of a
/// drawing made for this one frame (borrowing the scene).
///
/// Errors ([`crate::Error::Input`]) when the image is too small for the layout, naming the
/// smallest `--size` that fits.
pub fn draw_frame(scene: &IkScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    IkDrawing::of(Cow::Borrowed(scene), width, height).frame(index)
}

/// One IK animation drawn at one image size. What every frame shares is computed once here: the
/// layout, the world sizes and the fixed camera, which frames every frame of the animation (so
/// fitting it per frame would make drawing the animation quadratic in its length). It owns its
/// scene (`IkDrawing<'static>`, from [`IkDrawing::new`]), so that an animation can be built and
/// kept before it is rendered; a drawing that borrows one tries the layout at other sizes.
pub struct IkDrawing<'a> {
    scene: Cow<'a, IkScene>,
    grid: Grid,
    ws: WorldSizes,
    camera: Camera,
}

impl IkDrawing<'static> {
    /// The layout of `scene` at `width` x `height` and its camera ([`ik_camera`]).
    pub fn new(scene: IkScene, width: u32, height: u32) -> Self {
        IkDrawing::of(Cow::Owned(scene), width, height)
    }
}

impl<'a> IkDrawing<'a> {
    fn of(scene: Cow<'a, IkScene>, width: u32, height: u32) -> Self {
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
    /// Errors ([`crate::Error::Input`]) when the image is too small for the layout, naming the
    /// smallest `--size` of the same shape that fits ([`fit::too_small`]).
    pub fn frame(&self, index: usize) -> Result<DrawList> {
        let layout = match self.scene.runs.len() {
            1 => "the ik layout of one solver".to_owned(),
            n => format!("the ik layout of {n} solvers"),
        };
        let (width, height) = (self.grid.width as u32, self.grid.height as u32);
        fit::or_smallest_size(&layout, width, height, |w, h| {
            if (w, h) == (width, height) {
                self.lay_out_frame(index)
            } else {
                IkDrawing::of(Cow::Borrowed(self.scene()), w, h).lay_out_frame(index)
            }
        })
    }

    /// [`IkDrawing::frame`] without the size search: the layout's own error when it does not fit.
    fn lay_out_frame(&self, index: usize) -> Result<DrawList> {
        let scene: &IkScene = &self.scene;
        let g = &self.grid;
        let index = index.min(scene.frames.len().saturating_sub(1));
        let frame = &scene.frames[index];
        let s = &g.sizes;
        let mut list = DrawList::new(g.width as u32, g.height as u32, style::BACKGROUND);
        let (header_h, margin) = (g.header_h, g.margin);
        let status = progress(scene, frame.step, frame.between());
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
            residual_plot(scene, frame, g.plot, s.scale).draw(&mut list.overlay)?;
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
        (false, _) if scene.compares_jacobians() => {
            let names: Vec<&str> = scene.jacobians.iter().map(|j| j.name()).collect();
            format!(
                "Inverse kinematics: {}, the {} Jacobians",
                crate::draw::identity::short_solver_label(scene.runs[0].solver),
                names.join(" and ")
            )
        }
        (false, n) => format!("Inverse kinematics: {n} solvers from the same start"),
    }
}

/// The header's status at timeline position (`step`, `between`): the iteration shown (or the two
/// an in-between frame lies between), or the target sample, counted from 1 of the samples solved
/// (a closed path's first sample is solved again at the end, so 24 samples make 25 solves),
/// and the Jacobian the solvers use when it is not the default on-manifold one (`ik --jacobian`).
fn progress(scene: &IkScene, step: usize, between: bool) -> String {
    let steps = scene.steps();
    let at = match (scene.tracking(), between) {
        (true, false) => format!("target sample {} of {}", step + 1, steps + 1),
        (true, true) => format!("moving to target sample {} of {}", step + 2, steps + 1),
        (false, false) => format!("iteration {step} of {steps}"),
        (false, true) => format!("between iterations {step} and {} of {steps}", step + 1),
    };
    match scene.setup.jacobian {
        _ if scene.compares_jacobians() => at,
        crate::chain::JacobianKind::Exact => at,
        other => format!("{at}, {} Jacobian", other.name()),
    }
}

/// The widest header status of the animation: an in-between frame's near the end when there
/// are substeps, else the last frame's.
fn widest_progress(scene: &IkScene) -> String {
    let steps = scene.steps();
    if scene.setup.substeps > 0 && steps > 0 {
        progress(scene, steps - 1, true)
    } else {
        progress(scene, steps, false)
    }
}

/// The style of the header's status.
fn progress_style(s: &Sizes) -> TextStyle {
    TextStyle::regular(s.heading, style::INK)
}
