//! Honest y ranges for plots of speeds, distances and lags: a zero baseline, a minimum span (so
//! that rounding noise of 1e-12 draws as a flat zero, not as chaotic motion), and a range that
//! an isolated spike does not flatten: a peak far above the bulk of the data is clipped at the
//! top of the plot and named by a marker with its true value.

use super::{Marker, Series};

/// A peak is clipped when it exceeds this many times the 90th percentile of |y| over all series.
pub const SPIKE_RATIO: f64 = 8.0;

/// Headroom above the highest drawn value, as a fraction of the span.
const HEADROOM: f64 = 0.06;

/// The y range chosen for some series and the peaks it leaves out.
#[derive(Clone, Debug, PartialEq)]
pub struct YRange {
    pub lo: f64,
    pub hi: f64,
    /// (series index, x, y) of each series' highest point above `hi` (or lowest below `lo`).
    pub clipped: Vec<(usize, f64, f64)>,
}

/// The y range of `series` (non-finite points ignored): it includes 0, spans at least
/// `min_span`, and leaves out isolated peaks beyond [`SPIKE_RATIO`] times the 90th percentile
/// of |y| (those are listed in [`YRange::clipped`]). The percentile weighs each point by the
/// stretch of x it stands for, so a curve sampled densely inside its peak does not make the
/// peak look typical.
pub fn y_range(series: &[Series], min_span: f64) -> YRange {
    let typical = weighted_percentile_of_magnitude(series, 0.9).max(min_span);
    let limit = SPIKE_RATIO * typical;
    let clip = |y: f64| y.clamp(-limit, limit);
    let (mut lo, mut hi) = finite_ys(series).fold((0.0_f64, 0.0_f64), |(lo, hi), y| {
        (lo.min(clip(y)), hi.max(clip(y)))
    });
    if hi - lo < min_span {
        if lo < 0.0 && hi <= 0.0 {
            lo = hi - min_span;
        } else {
            hi = lo + min_span;
        }
    }
    let pad = HEADROOM * (hi - lo);
    let (lo, hi) = (
        if lo < 0.0 { lo - pad } else { lo },
        if hi > 0.0 { hi + pad } else { hi },
    );
    let clipped = series
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            let finite = || s.points.iter().filter(|p| p[0].is_finite() && p[1].is_finite());
            let top = finite()
                .max_by(|a, b| a[1].total_cmp(&b[1]))
                .filter(|p| p[1] > hi);
            let bottom = finite()
                .min_by(|a, b| a[1].total_cmp(&b[1]))
                .filter(|p| p[1] < lo);
            [top, bottom].into_iter().flatten().map(move |p| (k, p[0], p[1]))
        })
        .collect();
    YRange { lo, hi, clipped }
}

/// The `q` quantile of |y| over all series, each finite point weighted by half the x-distance to
/// its finite neighbours in its series (0 for no points).
fn weighted_percentile_of_magnitude(series: &[Series], q: f64) -> f64 {
    let mut weighted: Vec<(f64, f64)> = Vec::new();
    for s in series {
        let finite: Vec<[f64; 2]> = s
            .points
            .iter()
            .copied()
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .collect();
        for (k, p) in finite.iter().enumerate() {
            let left = k.checked_sub(1).map_or(p[0], |j| finite[j][0]);
            let right = finite.get(k + 1).map_or(p[0], |n| n[0]);
            weighted.push((p[1].abs(), 0.5 * (right - left).abs()));
        }
    }
    weighted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = weighted.iter().map(|w| w.1).sum();
    if total <= 0.0 {
        // Every point at one x: plain order statistics.
        return weighted.get((weighted.len() * 9) / 10).map_or(0.0, |w| w.0);
    }
    let mut seen = 0.0;
    for (value, weight) in &weighted {
        seen += weight;
        if seen >= q * total {
            return *value;
        }
    }
    weighted.last().map_or(0.0, |w| w.0)
}

fn finite_ys(series: &[Series]) -> impl Iterator<Item = f64> + '_ {
    series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| p[0].is_finite() && p[1].is_finite())
        .map(|p| p[1])
}

impl YRange {
    /// Markers naming each clipped peak: "peak 229 at λ = 0.500" (`unit` after the value,
    /// `digits` decimals), on the clipped curve at 82 % of the range towards the peak (a clipped
    /// peak is narrow, so the dot sits on its flank and the label to its right stays inside).
    pub fn peak_markers(&self, series: &[Series], unit: &str, digits: usize) -> Vec<Marker> {
        self.clipped
            .iter()
            .map(|&(k, x, y)| Marker {
                at: [
                    x,
                    if y > 0.0 {
                        self.lo + 0.82 * (self.hi - self.lo)
                    } else {
                        self.lo + 0.18 * (self.hi - self.lo)
                    },
                ],
                color: series[k].color,
                label: Some(format!(
                    "{} {y:.digits$}{unit} at λ = {x:.3}",
                    if y > 0.0 { "peak" } else { "low" }
                )),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(points: Vec<[f64; 2]>) -> Series {
        Series::new("s", [0.0, 0.0, 0.0, 1.0], points)
    }

    #[test]
    fn noise_draws_flat_and_zero_is_the_baseline() {
        let noise = series(
            (0..100)
                .map(|k| [k as f64 / 99.0, 8e-12 * (k % 7) as f64])
                .collect(),
        );
        let r = y_range(&[noise], 1.0);
        assert_eq!(r.lo, 0.0);
        assert!(r.hi >= 1.0 && r.hi < 1.1, "{r:?}");
        assert!(r.clipped.is_empty());
    }

    #[test]
    fn an_isolated_spike_is_clipped_and_named_but_a_broad_peak_is_not() {
        // 179 degrees: the matrix speed rises to 229 over 1 % of l; the others stay near 3.
        let flat = series((0..=1000).map(|k| [k as f64 / 1000.0, 3.1]).collect());
        // Sampled ten times more densely inside the peak, as the adaptive samples are.
        let xs = (0..=1000)
            .map(|k| k as f64 / 1000.0)
            .chain((0..=1000).map(|k| 0.49 + k as f64 * 2e-5));
        let mut xs: Vec<f64> = xs.collect();
        xs.sort_by(f64::total_cmp);
        let spike = series(
            xs.iter()
                .map(|&x| [x, 229.0 / (1.0 + ((x - 0.5) / 0.004).powi(2))])
                .collect(),
        );
        let r = y_range(&[flat.clone(), spike.clone()], 1.0);
        assert!(r.hi < 40.0, "{r:?}");
        assert_eq!(r.clipped.len(), 1);
        let markers = r.peak_markers(&[flat.clone(), spike], " rad", 0);
        assert_eq!(markers[0].label.as_deref(), Some("peak 229 rad at λ = 0.500"));
        // The default gallery: a peak of 24 over a tenth of l stays whole.
        let broad = series(
            (0..=1000)
                .map(|k| {
                    let x = k as f64 / 1000.0;
                    [x, 24.0 / (1.0 + ((x - 0.5) / 0.05).powi(2))]
                })
                .collect(),
        );
        let r = y_range(&[flat, broad], 1.0);
        assert!(r.clipped.is_empty() && r.hi >= 24.0, "{r:?}");
    }

    #[test]
    fn signed_data_keeps_zero_inside_and_gaps_are_ignored() {
        let lag = series(vec![
            [0.0, 0.0],
            [0.3, -0.2],
            [0.5, f64::NAN],
            [0.7, 0.1],
            [1.0, 0.0],
        ]);
        let r = y_range(&[lag], 0.01);
        assert!(r.lo < -0.2 && r.hi > 0.1, "{r:?}");
        let r = y_range(&[series(vec![])], 0.5);
        assert_eq!((r.lo, r.hi), (0.0, 0.5 * (1.0 + HEADROOM)));
    }
}
