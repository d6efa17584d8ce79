//! Still comparison figures (`--still V1,V2,...`): one image `DIR/still.png` for a handout or a
//! paper, one row per method or solver and one column per chosen λ or iteration, each cell the
//! mode's own frame of that one method at that value (so a cell shows exactly what the animation
//! shows, numbers and plots included), with the values above the columns and the methods'
//! labels, in their display colours, beside the rows.
//!
//! A mode offers a still by implementing [`StillSource`]; [`compose`] lays the figure out, a pure
//! function of its size.

use super::identity::{Identified, Identity};
use super::style::{self, Sizes};
use super::text::{MIN_TEXT_PX, TextStyle, fit_text};
use super::{Anchor, DrawList, Rect, Weight};
use crate::chain::SolverKind;
use crate::scene::ik::{IkScene, IkSetup};
use crate::scene::interp::InterpScene;
use crate::scene::mean::{MeanFrame, MeanParams, MeanScene, Stage};
use crate::so3::interp::Method;
use crate::{Error, Result};
use nalgebra::Rotation3;

/// The smallest side of a cell, pixels, before the mode's own layout is asked.
const MIN_CELL: u32 = 32;

/// The most columns (values) a still takes.
pub const MAX_VALUES: usize = 12;

/// What a still's columns are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StillAxis {
    /// The interpolation parameter λ in [0, 1].
    Lambda,
    /// An iteration count from 0 to the largest any row reached.
    Iteration { max: usize },
}

impl StillAxis {
    /// Refuses a value outside the axis, saying what to give.
    pub fn check(self, value: f64) -> Result<()> {
        let ok = match self {
            StillAxis::Lambda => (0.0..=1.0).contains(&value),
            StillAxis::Iteration { max } => value >= 0.0 && value.fract() == 0.0 && value <= max as f64,
        };
        if ok {
            return Ok(());
        }
        Err(Error::input(match self {
            StillAxis::Lambda => format!(
                "--still {value}: give values of lambda from 0 to 1 (0 is R1, 1 is R2), e.g. --still 0,0.25,0.5,1"
            ),
            StillAxis::Iteration { max } => format!(
                "--still {value}: give iterations, whole numbers from 0 to {max} (the most any run took), \
                 e.g. --still 0,1,2,{max}"
            ),
        }))
    }

    /// The column heading of `value`: `λ = 0.25`, `iteration 3`.
    pub fn heading(self, value: f64) -> String {
        match self {
            StillAxis::Lambda => format!("λ = {value}"),
            StillAxis::Iteration { .. } => format!("iteration {value}"),
        }
    }
}

/// A mode that can draw a still: its rows and one cell per row and value.
pub trait StillSource {
    /// The rows, in order: each method's or solver's label and colour.
    fn rows(&self) -> Vec<Identity>;
    /// What the columns are.
    fn axis(&self) -> StillAxis;
    /// Row `row` at `value` (checked against [`StillSource::axis`]), drawn at `width` x `height`.
    fn cell(&self, row: usize, value: f64, width: u32, height: u32) -> Result<DrawList>;
}

/// Frames of a one-method interp scene: λ = i / (frame count - 1) is exact for every λ with at
/// most six decimals (i / 10^6 is the double nearest to it), the rest round to six.
const LAMBDA_STEPS: usize = 1_000_000;

/// `interp` and `winding`: one row per method, each cell the comparison of that method alone.
pub struct InterpStill {
    scenes: Vec<InterpScene>,
}

impl InterpStill {
    /// The rows of a comparison from `from` to `to` (typed Euler ends in radians, as
    /// [`InterpScene::with_euler`]) of `methods`; the winding animation's are slerp and winding,
    /// drawn together in one row (its frame compares them).
    pub fn new(
        from: Rotation3<f64>,
        to: Rotation3<f64>,
        typed: [Option<[f64; 3]>; 2],
        methods: &[Method],
    ) -> Self {
        let winding = methods.iter().any(|m| matches!(m, Method::Winding { .. }));
        let rows: Vec<Vec<Method>> = if winding {
            vec![methods.to_vec()]
        } else {
            methods.iter().map(|&m| vec![m]).collect()
        };
        let scenes = rows
            .iter()
            .map(|row| InterpScene::with_euler(from, to, typed, row, LAMBDA_STEPS + 1))
            .collect();
        InterpStill { scenes }
    }
}

impl StillSource for InterpStill {
    fn rows(&self) -> Vec<Identity> {
        (self.scenes.iter())
            .map(|scene| {
                let method = scene.curves.last().map_or(Method::Slerp, |c| c.method);
                method.identity()
            })
            .collect()
    }

    fn axis(&self) -> StillAxis {
        StillAxis::Lambda
    }

    fn cell(&self, row: usize, value: f64, width: u32, height: u32) -> Result<DrawList> {
        let index = (value * LAMBDA_STEPS as f64).round() as usize;
        super::interp::draw_frame(&self.scenes[row], index, width, height)
    }
}

/// `ik`: one row per solver, each cell that solver's descent alone at an iteration.
pub struct IkStill {
    scenes: Vec<IkScene>,
}

impl IkStill {
    /// Solves `setup` once per solver, one keyframe per frame (no substeps, no hold).
    pub fn new(setup: &IkSetup) -> Result<Self> {
        let scenes = (setup.solvers.iter())
            .map(|&solver| {
                IkScene::new(IkSetup {
                    solvers: vec![solver],
                    substeps: 0,
                    frames: None,
                    ..setup.clone()
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(IkStill { scenes })
    }

    fn solver(&self, row: usize) -> SolverKind {
        self.scenes[row].runs[0].solver
    }
}

impl StillSource for IkStill {
    fn rows(&self) -> Vec<Identity> {
        (0..self.scenes.len())
            .map(|r| self.solver(r).identity())
            .collect()
    }

    fn axis(&self) -> StillAxis {
        let max = (self.scenes.iter())
            .map(|s| s.runs[0].keyframes.len().saturating_sub(1))
            .max()
            .unwrap_or(0);
        StillAxis::Iteration { max }
    }

    /// A solver that stopped before `value` shows its last iteration (the frame says which).
    fn cell(&self, row: usize, value: f64, width: u32, height: u32) -> Result<DrawList> {
        let scene = &self.scenes[row];
        let index = (value as usize).min(scene.natural_frames - 1);
        super::ik::draw_frame(scene, index, width, height)
    }
}

/// `mean`: one row per iterative mean (Karcher, the median), each cell the averaging frame that
/// shows that mean's iterate.
pub struct MeanStill {
    scene: MeanScene,
    stages: Vec<Stage>,
}

/// Frames of the still's mean scene: enough that every iterate of a stage has a frame.
const MEAN_FRAMES: usize = 20_000;

impl MeanStill {
    /// The samples and means of `params`; errors when no iterative mean was chosen.
    pub fn new(params: &MeanParams) -> Result<Self> {
        let scene = MeanScene::new(params.clone(), MEAN_FRAMES)?;
        let stages: Vec<Stage> = [Stage::Karcher, Stage::Median]
            .into_iter()
            .filter(|s| s.method().is_some_and(|m| scene.mean_of(m).is_some()))
            .collect();
        if stages.is_empty() {
            return Err(Error::input(
                "--still on mean shows the iterations of the iterative means: add karcher or median to --methods",
            ));
        }
        Ok(MeanStill { scene, stages })
    }

    /// The number of iterates of row `row`'s mean (its start included).
    fn iterates(&self, row: usize) -> usize {
        (self.stages[row].method())
            .and_then(|m| self.scene.mean_of(m))
            .and_then(|m| m.iterations.as_ref())
            .map_or(1, |it| it.iterates.len())
    }
}

impl StillSource for MeanStill {
    fn rows(&self) -> Vec<Identity> {
        (self.stages.iter())
            .filter_map(|s| s.method())
            .map(|m| m.identity())
            .collect()
    }

    fn axis(&self) -> StillAxis {
        let max = (0..self.stages.len())
            .map(|r| self.iterates(r) - 1)
            .max()
            .unwrap_or(0);
        StillAxis::Iteration { max }
    }

    /// A mean that converged before `value` shows its last iterate.
    fn cell(&self, row: usize, value: f64, width: u32, height: u32) -> Result<DrawList> {
        let wanted = MeanFrame {
            stage: self.stages[row],
            iteration: Some((value as usize).min(self.iterates(row) - 1)),
        };
        let index = (0..self.scene.frame_count())
            .find(|&i| self.scene.frame(i) == wanted)
            .ok_or_else(|| {
                Error::env(format!(
                    "no frame of the mean still shows {wanted:?}; this is a bug in so3anim"
                ))
            })?;
        super::mean::draw_frame(&self.scene, index, width, height)
    }
}

/// Where a still's parts go at `width` x `height`: the headings' band, the labels' column and
/// the cells.
#[derive(Clone, Debug)]
pub struct StillLayout {
    pub sizes: Sizes,
    /// The column of row labels.
    pub labels: Rect,
    /// The band of column headings.
    pub headings: Rect,
    /// `cells[row][column]`, whole pixels (each is drawn as an image of its own size).
    pub cells: Vec<Vec<Rect>>,
}

/// The layout of a still of `rows` x `columns` cells at `width` x `height`: headings in a band
/// `2 heading` high, labels in a column 22 % of the width (at most 260 px x scale), the cells
/// filling the rest with a margin between them.
pub fn layout(rows: usize, columns: usize, width: u32, height: u32) -> StillLayout {
    let s = Sizes::for_height(height.min(width));
    let (w, h) = (width as f32, height as f32);
    let label_w = (0.22 * w).min(260.0 * s.scale.max(0.5));
    let band_h = 2.0 * s.heading;
    let m = s.margin.max(2.0);
    let cell_w = ((w - label_w - m * (columns as f32 + 1.0)) / columns as f32).floor();
    let cell_h = ((h - band_h - m * rows as f32) / rows as f32).floor();
    let cells = (0..rows)
        .map(|r| {
            (0..columns)
                .map(|c| {
                    let x = (label_w + m + c as f32 * (cell_w + m)).round();
                    let y = (band_h + r as f32 * (cell_h + m)).round();
                    Rect::new(x, y, cell_w, cell_h)
                })
                .collect()
        })
        .collect();
    StillLayout {
        sizes: s,
        labels: Rect::new(0.0, band_h, label_w, h - band_h),
        headings: Rect::new(label_w, 0.0, w - label_w, band_h),
        cells,
    }
}

/// The still of `source` at `values` (each checked), `width` x `height`. Errors when a value is
/// out of range or the cells are too small for the mode's frame (naming a `--still-size` that
/// fits).
pub fn compose(source: &dyn StillSource, values: &[f64], width: u32, height: u32) -> Result<DrawList> {
    let axis = source.axis();
    for &v in values {
        axis.check(v)?;
    }
    if values.is_empty() || values.len() > MAX_VALUES {
        return Err(Error::input(format!(
            "--still: give 1 to {MAX_VALUES} comma-separated values, e.g. --still 0,0.5,1"
        )));
    }
    let rows = source.rows();
    let layout = layout(rows.len(), values.len(), width, height);
    let s = &layout.sizes;
    let mut list = DrawList::new(width, height, style::BACKGROUND);
    for (r, identity) in rows.iter().enumerate() {
        for (c, &value) in values.iter().enumerate() {
            let rect = layout.cells[r][c];
            let (cw, ch) = (rect.w.max(0.0) as u32, rect.h.max(0.0) as u32);
            if cw < MIN_CELL || ch < MIN_CELL {
                return Err(Error::input(format!(
                    "--still-size {width}x{height}: {} rows of {} cells leave {cw}x{ch} pixels a cell; \
                     give a larger --still-size, or fewer values",
                    rows.len(),
                    values.len()
                )));
            }
            let cell = source.cell(r, value, cw, ch).map_err(|e| {
                Error::input(format!(
                    "--still-size {width}x{height}: each of the {}x{} cells would be {cw}x{ch}, and {e}; \
                     give a larger --still-size, or fewer values",
                    rows.len(),
                    values.len()
                ))
            })?;
            place(&mut list, cell, rect.x, rect.y);
        }
        let first = layout.cells[r][0];
        let pad = s.margin.max(2.0);
        let (text, size) = fit_text(
            identity.label,
            s.heading,
            Weight::Bold,
            layout.labels.w - 2.0 * pad,
            MIN_TEXT_PX,
        );
        list.overlay.rects.push((
            Rect::new(pad, first.y, 3.0 * s.scale.max(0.5), first.h),
            identity.color,
        ));
        list.overlay.text(
            text,
            [2.0 * pad, first.y + first.h * 0.5],
            TextStyle::bold(size, identity.ink()).anchored(Anchor::CenterLeft),
        );
    }
    for (c, &value) in values.iter().enumerate() {
        let rect = layout.cells[0][c];
        let heading = axis.heading(value);
        let style = TextStyle::bold(s.heading, style::INK).fitted(&heading, rect.w);
        list.overlay.text(
            heading,
            [rect.x + rect.w * 0.5, layout.headings.y + layout.headings.h * 0.5],
            style.anchored(Anchor::Center),
        );
    }
    Ok(list)
}

/// Draws `cell` (a whole image's draw list) into `target` with its top-left corner at (`x`, `y`):
/// its 3D views, rectangles, lines and labels moved by that offset, its background as a
/// rectangle under them. Painter's order is kept within the cell; the target's earlier overlay
/// stays below it.
pub fn place(target: &mut DrawList, cell: DrawList, x: f32, y: f32) {
    let shift = |r: Rect| Rect::new(r.x + x, r.y + y, r.w, r.h);
    let mut cell = cell;
    for scene in &mut cell.scenes {
        scene.viewport = shift(scene.viewport);
        if scene.background.is_none() {
            scene.background = Some(cell.background);
        }
    }
    target.scenes.extend(cell.scenes);
    let overlay = &mut target.overlay;
    overlay
        .rects
        .extend(cell.overlay.rects.into_iter().map(|(r, c)| (shift(r), c)));
    overlay.lines.extend(cell.overlay.lines.into_iter().map(|mut l| {
        l.points.iter_mut().for_each(|p| *p = [p[0] + x, p[1] + y]);
        l
    }));
    overlay
        .labels
        .extend(cell.overlay.labels.into_iter().map(|mut l| {
            l.pos = [l.pos[0] + x, l.pos[1] + y];
            l
        }));
}
