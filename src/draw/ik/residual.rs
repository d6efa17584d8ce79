//! The IK residual plot: ‖p − q‖ per iteration (or after each solve), log scale, a curve per
//! solver, the tolerance, and a cursor at the frame shown. With an orientation target each
//! solver also has a dashed curve of its rotation error (the masked |log(R_t^T R_e)|, radians),
//! which the same tolerance bounds.

use super::{RESIDUAL_FLOOR, solver_color};
use crate::draw::plot::{LegendPlacement, Plot, Series};
use crate::draw::style::{self, lighten};
use crate::draw::text::measure;
use crate::draw::{Rect, Weight};
use crate::scene::ik::{IkFrame, IkScene};

/// The residual against iteration (or target sample), log scale, cursor at the current frame.
pub(super) fn residual_plot(scene: &IkScene, frame: &IkFrame, rect: Rect, scale: f32) -> Plot {
    let floor = |r: f64| r.max(RESIDUAL_FLOOR);
    let goal = &scene.setup.goal;
    let oriented = goal.orientation().is_some() && goal.mask().has_rotation();
    let (long_title, x_label) = if scene.tracking() {
        ("Residual ‖p − q‖ after each solve (log)", "target sample")
    } else if oriented {
        (
            "Residual ‖p − q‖ and rotation error per iteration (log)",
            "iteration",
        )
    } else {
        ("Residual ‖p − q‖ per iteration (log)", "iteration")
    };
    let titles = if oriented {
        [
            long_title,
            "‖p − q‖ and rotation error (log)",
            "‖p − q‖, rotation",
        ]
    } else {
        [long_title, "Residual ‖p − q‖ (log)", "‖p − q‖"]
    };
    // Shorten the title to fit a small panel rather than shrinking it.
    let title_px = crate::draw::plot::PlotSizes::for_scale(scale).title;
    let title = titles
        .into_iter()
        .find(|t| measure(t, title_px, Weight::Bold)[0] <= rect.w - 24.0)
        .unwrap_or(titles[2]);
    let mut plot = Plot::new(rect, title);
    plot.scale = scale;
    plot.x_label = x_label.into();
    plot.y_label = match (oriented, rect.w >= 360.0) {
        (false, true) => "metres",
        (false, false) => "m",
        (true, true) => "metres, radians",
        (true, false) => "m, rad",
    }
    .into();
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
        if oriented {
            let rotation = run
                .keyframes
                .iter()
                .enumerate()
                .filter_map(|(k, kf)| kf.rotation_residual.map(|r| [k as f64, floor(r)]))
                .collect();
            plot.series.push(
                Series::new(
                    format!("{name} rotation (rad)"),
                    solver_color(run.solver),
                    rotation,
                )
                .dashed(),
            );
        }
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
