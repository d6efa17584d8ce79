//! The rotation-averaging layout: one big 3D panel on the left with the samples as faint frames
//! (their axis tips as dots on the unit sphere, outliers grey), the truth as a long thin black
//! frame and each mean as a bold frame in its method's colour, labelled near its x tip; on the
//! right each method's geodesic error to the truth as bars, a zoom on the error rotations
//! log(R_truthᵀ R) (from [`MIN_ZOOM_WIDTH`] pixels wide; narrower images say where it went),
//! and the step norm of the Karcher and median iterations on a log axis with a cursor at the
//! iterate shown. During an iterative
//! stage the current iterate is bold and the path of its x, y, z tips is drawn.
//!
//! The noise sweep ([`draw_sweep_frame`]) keeps the 3D panel (the samples at the frame's noise
//! level and their converged means) and plots each method's error against the noise.
//!
//! | file | content |
//! |------|---------|
//! | [`sphere`] | the 3D panel: samples, truth, means, iterate paths, labels, its camera |
//! | [`zoom`] | the errors log(R_truthᵀ R), all three components, magnified |
//! | [`bars`] | the error bars |
//!
//! Labels beside the frames and dots are placed by [`crate::draw::labels`].

mod bars;
mod sphere;
mod zoom;

pub use sphere::{camera_for, step_formula};
pub use zoom::error_vector_deg;

use super::TextStyle;
use super::fit;
use super::header;
use super::identity::Identified;
use super::plot::{LegendPlacement, Plot, Series};
use super::style::{self, Sizes};
use super::{Color, DrawList, Rect};
use crate::Result;
use crate::scene::mean::{MeanFrame, MeanScene, NoiseSweep};
use crate::so3::average::MeanMethod;
use bars::{bar_rows_min_height, error_bars};
use nalgebra::{Matrix3, Rotation3};
use sphere::sphere_panel;
use zoom::error_zoom;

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

/// The narrowest image that shows the zoom on the errors beside the convergence plot.
pub const MIN_ZOOM_WIDTH: u32 = 900;

/// The least width / height at which the 3D panel and the plots stand side by side ([`columns`]).
pub const SIDE_BY_SIDE_ASPECT: f32 = 1.2;

/// The share of the height below the header that a stacked layout gives its 3D panel.
pub const STACKED_PANEL_SHARE: f32 = 0.46;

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
/// Errors ([`crate::Error::Input`]) when the image is smaller than [`MIN_SIZE`], or too small for
/// the layout in another way, naming a `--size` that fits ([`fit::too_small`]).
pub fn draw_frame(scene: &MeanScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    check_size(width, height)?;
    fit::or_smallest_size("the averaging layout", width, height, |w, h| {
        check_size(w, h)?;
        lay_out_frame(scene, index, w, h)
    })
}

/// [`draw_frame`] past the size check, without the size search.
fn lay_out_frame(scene: &MeanScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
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
    // Side by side, the right column has the error bars on top and below them the zoom on the
    // errors (when the image is wide enough) beside the convergence plot. Stacked, the part under
    // the 3D panel has the bars over the convergence plot on the left and the zoom on the right.
    let stacked = (width as f32) < SIDE_BY_SIDE_ASPECT * height as f32;
    let (column, beside) = if stacked && width >= MIN_ZOOM_WIDTH {
        let half = (right.w - s.margin) * 0.5;
        (
            Rect::new(right.x, right.y, half, right.h),
            Some(Rect::new(right.x + half + s.margin, right.y, half, right.h)),
        )
    } else {
        (right, None)
    };
    let bars_h = (column.h * 0.40).max(bar_rows_min_height(scene.means.len(), &s, &t));
    error_bars(
        &mut list,
        scene,
        &frame,
        Rect::new(column.x, column.y, column.w, bars_h),
        &s,
        &t,
    );
    let bottom = Rect::new(
        column.x,
        column.y + bars_h + s.margin,
        column.w,
        column.h - bars_h - s.margin,
    );
    let zoom_w = if iterative.is_empty() {
        bottom.w
    } else {
        bottom.h.min(bottom.w * 0.5)
    };
    let zoom = match beside {
        Some(rect) => Some(rect),
        None => (width >= MIN_ZOOM_WIDTH && zoom_w >= 200.0)
            .then(|| Rect::new(bottom.x, bottom.y, zoom_w, bottom.h)),
    };
    // Without the zoom, a line at the foot of the column says that it is left out and how to see it.
    let bottom = if let Some(rect) = zoom {
        error_zoom(&mut list, scene, &frame, rect, &s, &t);
        bottom
    } else {
        let line_h = t.small + 6.0;
        let note = [
            format!(
                "The zoom on the errors log(R_truthᵀR) needs an image {MIN_ZOOM_WIDTH} px wide or more (--size 1280x720)"
            ),
            format!("Zoom on the errors left out: needs {MIN_ZOOM_WIDTH} px width"),
            "Zoom on the errors left out".to_string(),
        ];
        let (note, px) = super::text::fit_variant(
            &note,
            t.small,
            super::Weight::Regular,
            bottom.w,
            super::text::MIN_TEXT_PX,
        );
        list.overlay.text(
            note,
            [bottom.x + bottom.w * 0.5, bottom.y + bottom.h],
            TextStyle::regular(px, style::MUTED_INK).anchored(super::Anchor::BottomCenter),
        );
        Rect::new(bottom.x, bottom.y, bottom.w, bottom.h - line_h)
    };
    if !iterative.is_empty() {
        let rect = match zoom {
            Some(_) if beside.is_none() => Rect::new(
                bottom.x + zoom_w + s.margin,
                bottom.y,
                bottom.w - zoom_w - s.margin,
                bottom.h,
            ),
            _ => bottom,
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

/// The 3D panel and the column of bars and plots below the header: side by side (the panel left,
/// about square) on an image at least [`SIDE_BY_SIDE_ASPECT`] times as wide as tall, else stacked
/// (the panel on top, full width, [`STACKED_PANEL_SHARE`] of the height).
fn columns(w: f32, h: f32, header_h: f32, s: &Sizes) -> (Rect, Rect) {
    let panel_h = h - header_h - s.margin;
    if w < SIDE_BY_SIDE_ASPECT * h {
        let top_h = (panel_h * STACKED_PANEL_SHARE).min(w * 1.05);
        let top = Rect::new(s.margin, header_h, w - 2.0 * s.margin, top_h);
        let below_y = header_h + top_h + s.margin;
        return (
            top,
            Rect::new(s.margin, below_y, w - 2.0 * s.margin, h - below_y - s.margin),
        );
    }
    let panel_w = (w * 0.42).min(panel_h * 1.05);
    let left = Rect::new(s.margin, header_h, panel_w, panel_h);
    let right_x = left.x + left.w + s.margin;
    let right = Rect::new(right_x, header_h, w - right_x - s.margin, panel_h);
    (left, right)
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
    fit::or_smallest_size("the noise sweep layout", width, height, |w, h| {
        check_size(w, h)?;
        lay_out_sweep_frame(sweep, index, count, w, h)
    })
}

/// [`draw_sweep_frame`] past the size check, without the size search.
fn lay_out_sweep_frame(
    sweep: &NoiseSweep,
    index: usize,
    count: usize,
    width: u32,
    height: u32,
) -> Result<DrawList> {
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
