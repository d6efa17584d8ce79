//! Ticks and axes: "nice" 1-2-5 steps, tick labels, and the linear and log axes a plot maps its
//! data onto.

use crate::{Error, Result};

/// The 1-2-5 step for about `target` intervals over `span` > 0: the smallest of 1, 2, 5 (times a
/// power of ten) that is at least span / target.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let normalized = raw / magnitude;
    let factor = if normalized <= 1.0 + 1e-9 {
        1.0
    } else if normalized <= 2.0 + 1e-9 {
        2.0
    } else if normalized <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    factor * magnitude
}

/// `value` rounded up to a multiple of its [`nice_step`] for `target` intervals:
/// ceil(value / step) * step (a scale's end that reads well).
pub fn nice_ceil(value: f64, target: usize) -> f64 {
    let step = nice_step(value, target);
    (value / step).ceil() * step
}

/// The multiples k * step within [min, max] (with a tolerance of 1e-9 step at the ends), computed
/// as k * step so they carry no accumulated rounding.
pub fn ticks_in(min: f64, max: f64, step: f64) -> Vec<f64> {
    let first = (min / step - 1e-9).ceil() as i64;
    let last = (max / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * step })
        .collect()
}

/// The label of a linear tick at `step` spacing: as many decimals as the step needs, a real minus
/// sign, scientific notation for very large or very small steps.
pub fn format_tick(value: f64, step: f64) -> String {
    let value = if value.abs() < step * 1e-6 { 0.0 } else { value };
    let text = if !(1e-4..1e5).contains(&step) {
        format!("{value:.1e}")
    } else {
        let decimals = (-(step.log10() + 1e-9).floor()).clamp(0.0, 10.0) as usize;
        format!("{value:.decimals$}")
    };
    text.replace('-', "\u{2212}")
}

/// The label of the decade 10^k: plain digits for -3 <= k <= 4, `10` with a superscript exponent
/// otherwise.
pub fn format_decade(k: i32) -> String {
    if (-3..=4).contains(&k) {
        let decimals = usize::try_from(-k).unwrap_or(0);
        format!("{:.decimals$}", 10f64.powi(k))
    } else {
        const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let mut s = String::from("10");
        if k < 0 {
            s.push('⁻');
        }
        for d in k.unsigned_abs().to_string().bytes() {
            s.push(SUP[usize::from(d - b'0')]);
        }
        s
    }
}

/// One axis after layout: the mapped interval (for a log axis, of exponents) and its ticks.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Axis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) log: bool,
    /// Labelled ticks: mapped coordinate and label.
    pub(super) ticks: Vec<(f64, String)>,
    /// Unlabelled ticks, mapped coordinates.
    pub(super) minor: Vec<f64>,
}

impl Axis {
    /// The mapped coordinate of a data value (log10 on a log axis); `None` when not drawable.
    pub(super) fn coord(&self, v: f64) -> Option<f64> {
        let c = if self.log {
            if v > 0.0 { v.log10() } else { return None }
        } else {
            v
        };
        c.is_finite().then_some(c)
    }

    /// The fraction along the axis, 0 at `lo` and 1 at `hi` (outside [0, 1] beyond the range).
    pub(super) fn fraction(&self, v: f64) -> Option<f64> {
        self.coord(v).map(|c| (c - self.lo) / (self.hi - self.lo))
    }

    /// Refuses an axis whose span overflowed (data near the limits of f64).
    pub(super) fn check(&self, which: &str) -> Result<()> {
        if (self.hi - self.lo).is_finite() && self.lo < self.hi && self.ticks.len() <= 1000 {
            Ok(())
        } else {
            Err(Error::input(format!(
                "the {which} data spans ({}, {}), too wide to plot; give an explicit {which} range",
                self.lo, self.hi
            )))
        }
    }

    /// The range drawn, in data units.
    pub(super) fn data_range(&self) -> (f64, f64) {
        if self.log {
            (10f64.powf(self.lo), 10f64.powf(self.hi))
        } else {
            (self.lo, self.hi)
        }
    }
}

/// The finite values of one coordinate of all series, as mapped coordinates.
pub(super) fn mapped_extent(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let mut extent: Option<(f64, f64)> = None;
    for v in values {
        let c = if log {
            if v > 0.0 { v.log10() } else { continue }
        } else {
            v
        };
        if c.is_finite() {
            extent = Some(extent.map_or((c, c), |(lo, hi)| (lo.min(c), hi.max(c))));
        }
    }
    extent
}

/// Checks an explicit range: finite, min < max, and positive on a log axis.
pub(super) fn check_range(range: (f64, f64), log: bool, which: &str) -> Result<()> {
    let (lo, hi) = range;
    if !((hi - lo).is_finite() && lo < hi) {
        return Err(Error::input(format!(
            "plot {which} range ({lo}, {hi}) must be finite with min < max"
        )));
    }
    if log && lo <= 0.0 {
        return Err(Error::input(format!(
            "plot {which} range ({lo}, {hi}) must be positive on a log axis"
        )));
    }
    Ok(())
}

/// A linear axis over `range` or, without one, over the data widened to ticks; at least two
/// ticks fall inside it (the step is refined until they do).
pub(super) fn linear_axis(
    range: Option<(f64, f64)>,
    data: Option<(f64, f64)>,
    target: usize,
    pad: bool,
) -> Axis {
    let (lo, hi) = match (range, data) {
        (Some(r), _) => r,
        (None, None) => (0.0, 1.0),
        (None, Some((lo, hi))) => {
            let (lo, hi) = if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
                let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                (lo - half, hi + half)
            } else if pad {
                let margin = 0.05 * (hi - lo);
                let padded_lo = if lo >= 0.0 {
                    (lo - margin).max(0.0)
                } else {
                    lo - margin
                };
                (padded_lo, hi + margin)
            } else {
                (lo, hi)
            };
            // Widen to the enclosing ticks unless that would waste more than a quarter of the
            // span (then the ticks fall inside the padded data range).
            let step = nice_step(hi - lo, target);
            let widened = (
                (lo / step + 1e-9).floor() * step,
                (hi / step - 1e-9).ceil() * step,
            );
            if widened.1 - widened.0 <= 1.25 * (hi - lo) {
                widened
            } else {
                (lo, hi)
            }
        }
    };
    // At least two labelled ticks, so that the scale can be read: a finer step when the range
    // holds fewer.
    let mut step = nice_step(hi - lo, target);
    for finer in target + 1..=4 * target.max(1) {
        if ticks_in(lo, hi, step).len() >= 2 {
            break;
        }
        step = nice_step(hi - lo, finer);
    }
    let ticks = ticks_in(lo, hi, step)
        .into_iter()
        .map(|v| (v, format_tick(v, step)))
        .collect();
    Axis {
        lo,
        hi,
        log: false,
        ticks,
        minor: Vec::new(),
    }
}

/// A log axis over `range` (data units) or the data's decades; labelled ticks at every
/// `ceil(decades / target)`-th decade and minor ticks at the other decades, or, when every decade
/// is labelled, minor ticks at 2..9 times each decade.
pub(super) fn log_axis(range: Option<(f64, f64)>, data: Option<(f64, f64)>, target: usize) -> Axis {
    let (lo, hi) = match (range, data) {
        (Some((a, b)), _) => (a.log10(), b.log10()),
        (None, None) => (0.0, 1.0),
        (None, Some((a, b))) => {
            let (lo, hi) = (a.floor(), b.ceil());
            if hi - lo < 1.0 {
                (lo - 1.0, lo + 1.0)
            } else {
                (lo, hi)
            }
        }
    };
    let decades = ((hi - lo).ceil() as usize).max(1);
    let every = decades.div_ceil(target.max(1)).max(1) as i64;
    let (first, last) = ((lo - 1e-9).ceil() as i64, (hi + 1e-9).floor() as i64);
    let mut ticks = Vec::new();
    let mut minor = Vec::new();
    for k in first - 1..=last {
        if k >= first && k.rem_euclid(every) == 0 {
            let k32 = i32::try_from(k).unwrap_or(0);
            ticks.push((k as f64, format_decade(k32)));
        } else if k >= first {
            minor.push(k as f64);
        }
        if every == 1 {
            for m in 2..10 {
                let c = k as f64 + f64::from(m).log10();
                if c > lo + 1e-9 && c < hi - 1e-9 {
                    minor.push(c);
                }
            }
        }
    }
    Axis {
        lo,
        hi,
        log: true,
        ticks,
        minor,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_1_2_5_and_ticks_land_on_multiples() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(7.3, 5), 2.0);
        assert_eq!(nice_step(0.031, 4), 0.01);
        assert_eq!(nice_step(460.0, 5), 100.0);
        assert_eq!(ticks_in(-0.3, 1.05, 0.5), vec![0.0, 0.5, 1.0]);
        assert_eq!(ticks_in(0.0, 1.0, 0.2).len(), 6);
        assert_eq!(format_tick(0.6000000000000001, 0.2), "0.6");
        assert_eq!(format_tick(-1e-17, 0.5), "0.0");
        assert_eq!(format_tick(-2.0, 1.0), "\u{2212}2");
        assert_eq!(format_tick(250_000.0, 100_000.0), "2.5e5");
        assert_eq!(format_decade(-2), "0.01");
        assert_eq!(format_decade(3), "1000");
        assert_eq!(format_decade(-12), "10⁻¹²");
    }

    #[test]
    fn a_short_axis_still_gets_two_labelled_ticks() {
        // The winding speed plot: two flat curves at 2.09 and 8.38 in a short panel. A target of
        // two intervals gives a step of 5, which only 5 itself fits; the step is refined to 2.
        let axis = linear_axis(None, Some((2.09, 8.38)), 2, true);
        let values: Vec<f64> = axis.ticks.iter().map(|t| t.0).collect();
        assert!(values.len() >= 2, "{values:?}");
        assert!(values.iter().all(|v| (axis.lo..=axis.hi).contains(v)));
        let explicit = linear_axis(Some((0.3, 0.9)), None, 2, false);
        assert!(explicit.ticks.len() >= 2, "{:?}", explicit.ticks);
    }
}
