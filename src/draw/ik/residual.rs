//! The IK plot under or beside the 3D views. A fixed target: ‖p − q‖ per iteration, a curve per
//! solver, the tolerance, and, where the target is out of reach, the distance of the closest
//! reachable point as a reference line on an axis that shows the plateau. A moving target: the
//! iterations each warm-started solve took, per target sample, with every solver's total (the
//! residual after a converged solve is below the tolerance, noise on a log axis). A cursor marks
//! the iterate (or sample) the frame shows or last passed.

use super::RESIDUAL_FLOOR;
use crate::draw::plot::{LegendPlacement, Plot, Series};
use crate::draw::style;
use crate::draw::text::measure;
use crate::draw::{Rect, Weight};
use crate::scene::ik::{IkFrame, IkScene, RunStatus};

/// The colour of the closest-reachable reference line.
pub const REACH_COLOR: crate::draw::Color = [0.839, 0.153, 0.157, 1.0];

/// The first of `titles` that fits the plot's width at its title size.
fn fitting_title(titles: &[&'static str], rect: Rect, scale: f32) -> &'static str {
    let title_px = crate::draw::plot::PlotSizes::for_scale(scale).title;
    let last = titles.last().copied().unwrap_or_default();
    titles
        .iter()
        .copied()
        .find(|t| measure(t, title_px, Weight::Bold)[0] <= rect.w - 24.0)
        .unwrap_or(last)
}

/// The plot of frame `frame`: [`tracking_plot`] for a moving target, else the residuals.
pub(super) fn residual_plot(scene: &IkScene, frame: &IkFrame, rect: Rect, scale: f32) -> Plot {
    if scene.tracking() {
        return tracking_plot(scene, frame, rect, scale);
    }
    let floor = |r: f64| r.max(RESIDUAL_FLOOR);
    let title = fitting_title(
        &["Residual ‖p − q‖ per iteration", "Residual ‖p − q‖", "‖p − q‖"],
        rect,
        scale,
    );
    let mut plot = Plot::new(rect, title);
    plot.scale = scale;
    plot.x_label = "iteration".into();
    plot.y_label = if rect.w >= 360.0 { "metres" } else { "m" }.into();
    let single = scene.runs.len() == 1;
    // With an orientation target each solver also has a dashed curve of its rotation error (the
    // masked |log(R_t^T R_e)|, radians), which the same tolerance bounds.
    let goal = &scene.setup.goal;
    let oriented = goal.orientation().is_some() && goal.mask().has_rotation();
    if oriented {
        plot.y_label = if rect.w >= 360.0 {
            "metres, radians"
        } else {
            "m, rad"
        }
        .into();
    }
    for run in &scene.runs {
        let name = super::run_short_label(scene, run);
        let color = super::run_color(scene, run);
        let points = run
            .keyframes
            .iter()
            .enumerate()
            .map(|(k, kf)| [k as f64, floor(kf.residual)])
            .collect();
        plot.series.push(Series::new(name, color, points));
        if oriented {
            let rotation = run
                .keyframes
                .iter()
                .enumerate()
                .filter_map(|(k, kf)| kf.rotation_residual.map(|r| [k as f64, floor(r)]))
                .collect();
            plot.series
                .push(Series::new(format!("{name} rotation (rad)"), color, rotation).dashed());
        }
    }
    let steps = scene.steps().max(1) as f64;
    // The distance of the closest reachable point, where a run proved the target out of reach.
    let closest = scene.runs.iter().find_map(|r| match r.status {
        RunStatus::Unreachable { closest, .. } => Some(closest),
        _ => None,
    });
    if let Some(d) = closest {
        plot.series.push(
            Series::new(
                format!("closest reachable {}", super::metres(d)),
                REACH_COLOR,
                vec![[0.0, floor(d)], [steps, floor(d)]],
            )
            .dashed(),
        );
    }
    // The tolerance, where some run comes near it; otherwise it would stretch the axis far
    // below every curve and flatten the plateau.
    let tol = scene.setup.tolerance;
    let lowest = plot
        .series
        .iter()
        .flat_map(|series| series.points.iter().map(|p| p[1]))
        .fold(f64::INFINITY, f64::min);
    if lowest <= 100.0 * tol {
        plot.series.push(
            Series::new(
                format!("tolerance {tol:.0e}"),
                style::MUTED_INK,
                vec![[0.0, tol], [steps, tol]],
            )
            .dashed(),
        );
    }
    plot.x_range = Some((0.0, steps));
    let (lo, hi) = plot
        .series
        .iter()
        .flat_map(|series| series.points.iter().map(|p| p[1]))
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| (lo.min(r), hi.max(r)));
    // A log axis over many decades; a linear one (from 0) when every value is within a factor
    // of 20, as on a plateau short of an unreachable target.
    plot.log_y = hi > 20.0 * lo;
    plot.y_range = Some(if plot.log_y {
        (lo * 0.3, hi * 3.0)
    } else {
        (0.0, hi * 1.1)
    });
    if plot.log_y {
        plot.title = fitting_title(
            &[
                "Residual ‖p − q‖ per iteration (log)",
                "Residual ‖p − q‖ (log)",
                "‖p − q‖",
            ],
            rect,
            scale,
        )
        .into();
    }
    // One legend entry per solver (the colours are the panels' too) and the reference lines:
    // inside a corner no curve crosses, else right of the plot, left out only where neither
    // has room.
    plot.legend = if single && rect.w < 360.0 {
        LegendPlacement::Hidden
    } else {
        LegendPlacement::Auto
    };
    // The curves join iterates only; an in-between frame's cursor stays on the iterate last
    // passed, so that its dots are iterates' residuals, never a blend's.
    plot.cursor_x = Some(frame.step as f64);
    plot
}

/// A moving target: the iterations of each warm-started solve against the target sample
/// (numbered from 1, as the header counts them), a curve per solver named with its total.
fn tracking_plot(scene: &IkScene, frame: &IkFrame, rect: Rect, scale: f32) -> Plot {
    let title = fitting_title(
        &[
            "Iterations per target sample, warm-started",
            "Iterations per sample",
            "Iterations",
        ],
        rect,
        scale,
    );
    let mut plot = Plot::new(rect, title);
    plot.scale = scale;
    plot.x_label = "target sample".into();
    plot.y_label = "iterations".into();
    let mut most = 1.0_f64;
    for run in &scene.runs {
        let points: Vec<[f64; 2]> = run
            .keyframes
            .iter()
            .enumerate()
            .map(|(k, kf)| [(k + 1) as f64, kf.iterations_used.unwrap_or(0) as f64])
            .collect();
        most = points.iter().fold(most, |m, p| m.max(p[1]));
        let total: usize = run.keyframes.iter().filter_map(|kf| kf.iterations_used).sum();
        plot.series.push(Series::new(
            format!("{}: {total} in total", super::run_short_label(scene, run)),
            super::run_color(scene, run),
            points,
        ));
    }
    let samples = (scene.steps() + 1) as f64;
    plot.x_range = Some((1.0, samples.max(2.0)));
    plot.y_range = Some((0.0, most * 1.15));
    plot.legend = if rect.w < 300.0 {
        LegendPlacement::Hidden
    } else {
        LegendPlacement::Auto
    };
    plot.cursor_x = Some(frame.step as f64 + 1.0);
    plot
}
