//! Clipping and dashing in pixel space: the part of a segment inside a rectangle (Liang-Barsky),
//! each series as clipped polylines, and a dash pattern laid along polylines.

use super::Series;
use super::ticks::Axis;
use crate::draw::Rect;

/// The part of segment a-b inside `r` (Liang-Barsky), or `None` when it misses.
pub(super) fn clip_segment(a: [f64; 2], b: [f64; 2], r: &Rect) -> Option<([f64; 2], [f64; 2])> {
    let (x0, y0, x1, y1) = (
        f64::from(r.x),
        f64::from(r.y),
        f64::from(r.x + r.w),
        f64::from(r.y + r.h),
    );
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a[0] - x0),
        (dx, x1 - a[0]),
        (-dy, a[1] - y0),
        (dy, y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| ([a[0] + t0 * dx, a[1] + t0 * dy], [a[0] + t1 * dx, a[1] + t1 * dy]))
}

/// Splits pixel-space `runs` into dashes of `on` pixels separated by `off`, continuing the dash
/// pattern along each run.
pub(super) fn dash_runs(runs: &[Vec<[f32; 2]>], on: f32, off: f32) -> Vec<Vec<[f32; 2]>> {
    let mut dashes = Vec::new();
    for run in runs {
        let (mut drawing, mut left) = (true, on);
        let mut current = vec![run[0]];
        for w in run.windows(2) {
            let (mut a, b) = (w[0], w[1]);
            let mut len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            while len > left {
                let t = left / len;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                if drawing {
                    current.push(p);
                    dashes.push(std::mem::take(&mut current));
                } else {
                    current = vec![p];
                }
                drawing = !drawing;
                len -= left;
                left = if drawing { on } else { off };
                a = p;
            }
            left -= len;
            if drawing {
                current.push(b);
            }
        }
        if drawing && current.len() >= 2 {
            dashes.push(current);
        }
    }
    dashes
}

/// Does segment a-b touch rectangle `r`?
pub(super) fn segment_hits(a: [f32; 2], b: [f32; 2], r: &Rect) -> bool {
    let f = |p: [f32; 2]| [f64::from(p[0]), f64::from(p[1])];
    clip_segment(f(a), f(b), r).is_some()
}

/// Each series as pixel polylines clipped to `clip`: a point that cannot be drawn (not finite,
/// not positive on a log axis) ends a run, and so does leaving the clip rectangle.
pub(super) fn curve_runs(
    series: &[Series],
    x_axis: &Axis,
    y_axis: &Axis,
    clip: &Rect,
) -> Vec<Vec<Vec<[f32; 2]>>> {
    let map = |p: &[f64; 2]| -> Option<[f64; 2]> {
        let (fx, fy) = (x_axis.fraction(p[0])?, y_axis.fraction(p[1])?);
        let q = [
            f64::from(clip.x) + fx * f64::from(clip.w),
            f64::from(clip.y) + f64::from(clip.h) * (1.0 - fy),
        ];
        // Kept in f64 until clipped, so that far-away points lose no precision.
        (q[0].is_finite() && q[1].is_finite()).then_some(q)
    };
    series
        .iter()
        .map(|series| {
            let mut runs: Vec<Vec<[f32; 2]>> = Vec::new();
            let mut current: Vec<[f32; 2]> = Vec::new();
            let mut previous: Option<[f64; 2]> = None;
            for p in &series.points {
                let q = map(p);
                if let (Some(a), Some(b)) = (previous, q) {
                    if let Some((s, e)) = clip_segment(a, b, clip) {
                        let (s32, e32) = ([s[0] as f32, s[1] as f32], [e[0] as f32, e[1] as f32]);
                        if current.last() != Some(&s32) {
                            if current.len() >= 2 {
                                runs.push(std::mem::take(&mut current));
                            }
                            current = vec![s32];
                        }
                        current.push(e32);
                    }
                } else if current.len() >= 2 {
                    runs.push(std::mem::take(&mut current));
                }
                if q.is_none() {
                    current.clear();
                }
                previous = q;
            }
            if current.len() >= 2 {
                runs.push(current);
            }
            runs
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_alternate_along_the_path() {
        let runs = vec![vec![[0.0, 0.0], [30.0, 0.0], [30.0, 30.0]]];
        let dashes = dash_runs(&runs, 8.0, 5.0);
        // 60 px of path: dashes start at 0, 13, 26, 39, 52.
        assert_eq!(dashes.len(), 5);
        assert_eq!(dashes[0], vec![[0.0, 0.0], [8.0, 0.0]]);
        assert_eq!(dashes[2], vec![[26.0, 0.0], [30.0, 0.0], [30.0, 4.0]]);
        assert_eq!(dashes[4], vec![[30.0, 22.0], [30.0, 30.0]]);
    }
}
