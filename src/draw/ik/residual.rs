//! The IK residual plot: ‖p − q‖ per iteration (or after each solve), log scale, a curve per
//! solver, the tolerance, and a cursor at the frame shown.

use super::{RESIDUAL_FLOOR, solver_color};
use crate::draw::identity::short_solver_label;
use crate::draw::plot::{LegendPlacement, Plot, Series};
use crate::draw::style::{self, lighten};
use crate::draw::text::measure;
use crate::draw::{Rect, Weight};
use crate::scene::ik::{IkFrame, IkScene};

/// The residual against iteration (or target sample), log scale, cursor at the current frame.
pub(super) fn residual_plot(scene: &IkScene, frame: &IkFrame, rect: Rect, scale: f32) -> Plot {
    let floor = |r: f64| r.max(RESIDUAL_FLOOR);
    let (long_title, x_label) = if scene.tracking() {
        ("Residual ‖p − q‖ after each solve (log)", "target sample")
    } else {
        ("Residual ‖p − q‖ per iteration (log)", "iteration")
    };
    // Shorten the title to fit a small panel rather than shrinking it.
    let title_px = crate::draw::plot::PlotSizes::for_scale(scale).title;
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
        let name = if single && scene.tracking() {
            "solved"
        } else {
            short_solver_label(run.solver)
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
    // One legend entry per solver (the colours are the panels' too) and the tolerance: inside a
    // corner no curve crosses, else right of the plot, left out only where neither has room.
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
