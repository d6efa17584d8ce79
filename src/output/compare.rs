//! Image comparison, for the golden tests and for users (`so3anim compare EXPECTED ACTUAL`).
//!
//! Two measures are reported for two images of the same size:
//! - per channel: d(p) = max over R, G, B, A of |expected(p) - actual(p)|. The largest d over all
//!   pixels, and the fraction of pixels with d(p) > `max_channel_delta` ("differing pixels").
//! - perceptual: NVIDIA's FLIP error map (the `nv-flip` crate, on the RGB channels as sRGB, at 67
//!   pixels per degree: a 0.7 m viewing distance from a 24" 4K screen), summarised by its mean and
//!   99th percentile. 0 means identical, 1 the largest possible difference.
//!
//! The images pass a [`Tolerance`] when their sizes agree, the differing fraction is at most
//! `max_differing_fraction`, and (when it is set) the FLIP mean is at most `flip_mean`.
//!
//! With `block` > 1 both images are first averaged over blocks of `block` x `block` pixels
//! ([`box_downsample`]) and every measure is taken on the blocks: a coarse comparison that ignores
//! antialiasing and rasterisation differences of a pixel or two (another GPU adapter) but not an
//! object that moved or vanished.

use super::png::{read_rgba, write_png_atomic};
use crate::{Error, Result};
use image::{Rgba, RgbaImage};
use std::fmt;
use std::path::Path;

/// When two images count as the same.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when any channel differs by more than this (0..=255).
    pub max_channel_delta: u8,
    /// The largest allowed fraction of differing pixels, in [0, 1].
    pub max_differing_fraction: f64,
    /// The largest allowed FLIP mean, in [0, 1]; `None` reports FLIP without gating on it.
    pub flip_mean: Option<f32>,
    /// Compare blocks of `block` x `block` pixels (their averages) instead of pixels; 1 = pixel
    /// by pixel. 1 to [`MAX_BLOCK`].
    pub block: u32,
}

/// The largest [`Tolerance::block`].
pub const MAX_BLOCK: u32 = 64;

impl Default for Tolerance {
    /// `max_channel_delta` 8 (about 3 % of the range: absorbs rounding and dithering differences
    /// between drivers), `max_differing_fraction` 0.002 (0.2 % of the pixels, about 115 pixels of a
    /// 320x180 image: a few antialiased edge pixels, never a moved object), and no FLIP gate.
    fn default() -> Self {
        Tolerance {
            max_channel_delta: 8,
            max_differing_fraction: 0.002,
            flip_mean: None,
            block: 1,
        }
    }
}

impl Tolerance {
    /// Exact equality: no channel may differ at all.
    pub const EXACT: Tolerance = Tolerance {
        max_channel_delta: 0,
        max_differing_fraction: 0.0,
        flip_mean: None,
        block: 1,
    };

    /// Checks the ranges: the fraction in [0, 1], the FLIP mean in [0, 1], the block in
    /// 1..=[`MAX_BLOCK`]; otherwise [`Error::Input`] saying which option is wrong.
    pub fn validate(&self) -> Result<()> {
        let f = self.max_differing_fraction;
        if !(0.0..=1.0).contains(&f) {
            return Err(Error::input(format!(
                "--max-differing-fraction must be a fraction in [0, 1], got {}",
                crate::error::quote_number(f)
            )));
        }
        if let Some(m) = self.flip_mean
            && !(0.0..=1.0).contains(&m)
        {
            return Err(Error::input(format!(
                "--flip-mean must be in [0, 1], got {}",
                crate::error::quote_number(m.into())
            )));
        }
        if !(1..=MAX_BLOCK).contains(&self.block) {
            return Err(Error::input(format!(
                "--block must be a block size in pixels from 1 (pixel by pixel) to {MAX_BLOCK}, got {}",
                self.block
            )));
        }
        Ok(())
    }
}

/// The measured differences of two images of the same size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Differences {
    /// The largest per-channel difference over all pixels and channels.
    pub max_channel_delta: u8,
    /// Where that largest difference is (x, y), the first such pixel in row order (with blocks:
    /// the top-left pixel of the first such block).
    pub worst_pixel: (u32, u32),
    /// Pixels (with blocks: blocks) whose per-channel difference exceeds the tolerance's
    /// `max_channel_delta`.
    pub differing_pixels: u64,
    /// All pixels (with blocks: blocks) compared.
    pub total_pixels: u64,
    /// FLIP mean over the image, in [0, 1].
    pub flip_mean: f32,
    /// The 99th percentile of the FLIP error map (the value that 99 % of pixels do not exceed).
    pub flip_p99: f32,
}

impl Differences {
    /// `differing_pixels / total_pixels`, 0 for an empty image.
    pub fn differing_fraction(&self) -> f64 {
        if self.total_pixels == 0 {
            0.0
        } else {
            self.differing_pixels as f64 / self.total_pixels as f64
        }
    }
}

/// The result of comparing an expected image with an actual one under a tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub expected_size: (u32, u32),
    pub actual_size: (u32, u32),
    pub tolerance: Tolerance,
    /// `None` when the sizes differ (nothing else can be compared).
    pub differences: Option<Differences>,
}

impl Comparison {
    /// True when the sizes agree and every measure is within the tolerance.
    pub fn passed(&self) -> bool {
        self.failures().is_empty()
    }

    /// One sentence per violated criterion; empty when [`Comparison::passed`].
    pub fn failures(&self) -> Vec<String> {
        let Some(d) = &self.differences else {
            let ((ew, eh), (aw, ah)) = (self.expected_size, self.actual_size);
            return vec![format!("size mismatch: expected {ew}x{eh}, actual {aw}x{ah}")];
        };
        let tol = &self.tolerance;
        let mut out = Vec::new();
        if d.differing_fraction() > tol.max_differing_fraction {
            out.push(format!(
                "{:.4} % of {} differ by more than {} in some channel (allowed {:.4} %)",
                100.0 * d.differing_fraction(),
                units(tol.block),
                tol.max_channel_delta,
                100.0 * tol.max_differing_fraction
            ));
        }
        if let Some(limit) = tol.flip_mean
            && d.flip_mean > limit
        {
            out.push(format!(
                "FLIP mean {} exceeds {}",
                flip_value(d.flip_mean),
                flip_value(limit)
            ));
        }
        out
    }
}

impl fmt::Display for Comparison {
    /// A short multi-line report: the verdict, the sizes, every measure next to its limit.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let verdict = if self.passed() { "PASS" } else { "FAIL" };
        let (w, h) = self.expected_size;
        let tol = &self.tolerance;
        let scale = if tol.block > 1 {
            format!(", compared as averages of {0}x{0}-pixel blocks", tol.block)
        } else {
            String::new()
        };
        writeln!(f, "{verdict}: images {w}x{h}{scale}")?;
        match &self.differences {
            None => {
                let (aw, ah) = self.actual_size;
                writeln!(f, "  size mismatch: expected {w}x{h}, actual {aw}x{ah}")?;
            }
            Some(d) => {
                let (x, y) = d.worst_pixel;
                writeln!(
                    f,
                    "  largest channel difference: {} (at x={x}, y={y})",
                    d.max_channel_delta
                )?;
                writeln!(
                    f,
                    "  {} differing by more than {}: {} of {} = {:.4} % (allowed {:.4} %)",
                    units(tol.block),
                    tol.max_channel_delta,
                    d.differing_pixels,
                    d.total_pixels,
                    100.0 * d.differing_fraction(),
                    100.0 * tol.max_differing_fraction
                )?;
                let gate = tol
                    .flip_mean
                    .map_or("not gated".to_string(), |m| format!("allowed {}", flip_value(m)));
                writeln!(
                    f,
                    "  FLIP mean: {} ({gate}), 99th percentile: {}",
                    flip_value(d.flip_mean),
                    flip_value(d.flip_p99)
                )?;
            }
        }
        for failure in self.failures() {
            writeln!(f, "  failed: {failure}")?;
        }
        Ok(())
    }
}

/// A FLIP value for reports: five decimals, or scientific notation when it is small but not 0
/// (so that a difference never reads as 0.00000).
fn flip_value(v: f32) -> String {
    if v != 0.0 && v.abs() < 1e-4 {
        format!("{v:.2e}")
    } else {
        format!("{v:.5}")
    }
}

/// The per-channel difference of two pixels: the largest |a_c - b_c| over R, G, B, A.
fn pixel_delta(a: &Rgba<u8>, b: &Rgba<u8>) -> u8 {
    a.0.iter()
        .zip(b.0.iter())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

/// The RGB bytes of an image, for FLIP (alpha dropped: frames are opaque).
fn rgb_bytes(img: &RgbaImage) -> Vec<u8> {
    img.as_raw()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// The FLIP error map of two images of the same, non-zero size.
fn flip_error_map(expected: &RgbaImage, actual: &RgbaImage) -> Vec<f32> {
    let (w, h) = expected.dimensions();
    let reference = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_bytes(expected));
    let test = nv_flip::FlipImageRgb8::with_data(w, h, &rgb_bytes(actual));
    nv_flip::flip(reference, test, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

/// Mean and the `q`-quantile (nearest rank: the smallest value with at least q of the values at
/// or below it) of `values`; non-finite values count as 1, the largest FLIP error.
fn mean_and_quantile(mut values: Vec<f32>, q: f64) -> (f32, f32) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    for v in &mut values {
        if !v.is_finite() {
            *v = 1.0;
        }
    }
    let mean = (values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len() as f64) as f32;
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1;
    let (_, nth, _) = values.select_nth_unstable_by(rank, f32::total_cmp);
    (mean, *nth)
}

/// The image averaged over blocks of `factor` x `factor` pixels (a box filter; the last row and
/// column of blocks average the pixels they have), each channel rounded to the nearest integer.
/// Comparing two images at a coarser scale makes a comparison blind to antialiasing and
/// rasterisation differences of a pixel or two (different adapters) while an object that moved by
/// a block or more still shows. `factor` 0 or 1 returns a copy.
pub fn box_downsample(img: &RgbaImage, factor: u32) -> RgbaImage {
    if factor <= 1 {
        return img.clone();
    }
    let (w, h) = img.dimensions();
    RgbaImage::from_fn(w.div_ceil(factor), h.div_ceil(factor), |bx, by| {
        let (x0, y0) = (bx * factor, by * factor);
        let (x1, y1) = ((x0 + factor).min(w), (y0 + factor).min(h));
        let mut sum = [0u32; 4];
        for y in y0..y1 {
            for x in x0..x1 {
                for (s, c) in sum.iter_mut().zip(img.get_pixel(x, y).0) {
                    *s += u32::from(c);
                }
            }
        }
        let n = (x1 - x0) * (y1 - y0);
        Rgba(sum.map(|s| ((s + n / 2) / n) as u8))
    })
}

/// What the counts of a comparison count: pixels, or blocks of pixels.
fn units(block: u32) -> &'static str {
    if block > 1 { "blocks" } else { "pixels" }
}

/// Compares `actual` with `expected` under `tol` (see the module docs for the measures; with
/// `tol.block` > 1 on the [`box_downsample`]d images).
pub fn compare(expected: &RgbaImage, actual: &RgbaImage, tol: &Tolerance) -> Comparison {
    let mut comparison = Comparison {
        expected_size: expected.dimensions(),
        actual_size: actual.dimensions(),
        tolerance: *tol,
        differences: None,
    };
    if expected.dimensions() != actual.dimensions() {
        return comparison;
    }
    let block = tol.block.max(1);
    if block > 1 {
        let (e, a) = (box_downsample(expected, block), box_downsample(actual, block));
        let mut d = compare_pixels(&e, &a, tol.max_channel_delta);
        d.worst_pixel = (d.worst_pixel.0 * block, d.worst_pixel.1 * block);
        comparison.differences = Some(d);
    } else {
        comparison.differences = Some(compare_pixels(expected, actual, tol.max_channel_delta));
    }
    comparison
}

/// The measures of two images of the same size, pixel by pixel.
fn compare_pixels(expected: &RgbaImage, actual: &RgbaImage, max_channel_delta: u8) -> Differences {
    let (w, h) = expected.dimensions();
    let mut max_delta = 0u8;
    let mut worst_pixel = (0, 0);
    let mut differing_pixels = 0u64;
    for ((x, y, e), a) in expected.enumerate_pixels().zip(actual.pixels()) {
        let d = pixel_delta(e, a);
        if d > max_delta {
            max_delta = d;
            worst_pixel = (x, y);
        }
        if d > max_channel_delta {
            differing_pixels += 1;
        }
    }
    let total_pixels = u64::from(w) * u64::from(h);
    let (flip_mean, flip_p99) = if total_pixels == 0 || max_delta == 0 {
        (0.0, 0.0)
    } else {
        mean_and_quantile(flip_error_map(expected, actual), 0.99)
    };
    Differences {
        max_channel_delta: max_delta,
        worst_pixel,
        differing_pixels,
        total_pixels,
        flip_mean,
        flip_p99,
    }
}

/// Gap between the panels of a diff image, in pixels, and its colour.
const DIFF_GAP: u32 = 4;
const DIFF_GAP_COLOR: Rgba<u8> = Rgba([128, 128, 128, 255]);
/// Where one image has pixels and the other has none (size mismatch): magenta.
const NO_OVERLAP_COLOR: Rgba<u8> = Rgba([255, 0, 255, 255]);

/// The heat-map colour of a pixel of the difference panel. Within tolerance: the expected pixel's
/// luminance, dimmed to a quarter, so the picture stays recognisable; over it: a ramp from dark red
/// (just over) through red and yellow to white (255), so that any violation stands out.
fn heat(expected: &Rgba<u8>, delta: u8, max_channel_delta: u8) -> Rgba<u8> {
    if delta <= max_channel_delta {
        let [r, g, b, _] = expected.0;
        let luma = 0.2126 * f32::from(r) + 0.7152 * f32::from(g) + 0.0722 * f32::from(b);
        let v = (0.25 * luma).round() as u8;
        return Rgba([v, v, v, 255]);
    }
    let t = 0.35 + 0.65 * f32::from(delta) / 255.0;
    let channel = |x: f32| (255.0 * x.clamp(0.0, 1.0)).round() as u8;
    Rgba([
        channel(3.0 * t),
        channel(3.0 * t - 1.0),
        channel(3.0 * t - 2.0),
        255,
    ])
}

/// Expected | difference | actual, side by side with 4-pixel grey gaps. The middle panel covers the
/// overlap of the two images and shows the per-channel difference as a heat map (see `heat`:
/// dimmed grey where within `tol.max_channel_delta`, dark red to white above it); with
/// `tol.block` > 1 every pixel shows the difference of its block's averages, as compared. Where
/// the sizes differ, the part of the middle panel that only one image covers is magenta.
pub fn diff_image(expected: &RgbaImage, actual: &RgbaImage, tol: &Tolerance) -> RgbaImage {
    let (ew, eh) = expected.dimensions();
    let (aw, ah) = actual.dimensions();
    let block = tol.block.max(1);
    let blocks = (block > 1).then(|| (box_downsample(expected, block), box_downsample(actual, block)));
    let delta_at = |x: u32, y: u32| match &blocks {
        Some((e, a)) => pixel_delta(
            e.get_pixel(x / block, y / block),
            a.get_pixel(x / block, y / block),
        ),
        None => pixel_delta(expected.get_pixel(x, y), actual.get_pixel(x, y)),
    };
    let (mw, mh) = (ew.max(aw), eh.max(ah));
    let width = ew + mw + aw + 2 * DIFF_GAP;
    let mut out = RgbaImage::from_pixel(width, mh, DIFF_GAP_COLOR);
    image::imageops::replace(&mut out, expected, 0, 0);
    let middle_x = ew + DIFF_GAP;
    for y in 0..mh {
        for x in 0..mw {
            let pixel = if x < ew.min(aw) && y < eh.min(ah) {
                heat(expected.get_pixel(x, y), delta_at(x, y), tol.max_channel_delta)
            } else {
                NO_OVERLAP_COLOR
            };
            out.put_pixel(middle_x + x, y, pixel);
        }
    }
    image::imageops::replace(&mut out, actual, i64::from(middle_x + mw + DIFF_GAP), 0);
    out
}

/// Checks a diff image path before any work: it must end in `.png` (the diff is written as PNG;
/// `x.jpg` would be a PNG under a JPEG name), and its folder is created if missing, as `--out`
/// folders are. [`Error::Input`] for the name, [`Error::Environment`] for a folder that cannot be
/// made or written.
pub fn prepare_diff_path(path: &Path) -> Result<()> {
    let is_png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(Error::input(format!(
            "--diff {}: the diff image is written as PNG; give a name ending in .png, for example diff.png",
            path.display()
        )));
    }
    match path.parent() {
        Some(folder) if !folder.as_os_str().is_empty() => super::ensure_writable_dir(folder),
        _ => Ok(()),
    }
}

/// Reads two image files, compares them under `tol`, and writes the [`diff_image`] to `diff_path`
/// when given (whatever the verdict; [`prepare_diff_path`] first). An unreadable or undecodable
/// input, an invalid tolerance or a diff name not ending in `.png` is [`Error::Input`] (exit 2); a
/// diff that cannot be written is [`Error::Environment`]. The caller
/// turns a comparison that did not pass into [`Error::CheckFailed`] (exit 1), for example with
/// [`Comparison::into_result`].
pub fn compare_files(
    expected_path: &Path,
    actual_path: &Path,
    diff_path: Option<&Path>,
    tol: &Tolerance,
) -> Result<Comparison> {
    tol.validate()?;
    if let Some(path) = diff_path {
        prepare_diff_path(path)?;
    }
    let expected = read_rgba(expected_path)?;
    let actual = read_rgba(actual_path)?;
    let comparison = compare(&expected, &actual, tol);
    if let Some(path) = diff_path {
        write_png_atomic(path, &diff_image(&expected, &actual, tol))?;
    }
    Ok(comparison)
}

impl Comparison {
    /// `Ok(self)` when it passed, else [`Error::CheckFailed`] carrying the report (exit code 1).
    pub fn into_result(self) -> Result<Comparison> {
        if self.passed() {
            Ok(self)
        } else {
            Err(Error::CheckFailed(self.to_string()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_quantile() {
        let values: Vec<f32> = (1..=100).map(|i| i as f32 / 100.0).collect();
        let (mean, p99) = mean_and_quantile(values, 0.99);
        assert!((mean - 0.505).abs() < 1e-6);
        assert_eq!(p99, 0.99);
        assert_eq!(mean_and_quantile(vec![f32::NAN, 0.0], 0.99), (0.5, 1.0));
        assert_eq!(mean_and_quantile(Vec::new(), 0.99), (0.0, 0.0));
    }

    #[test]
    fn box_downsample_averages_blocks_and_keeps_partial_ones() {
        let img = RgbaImage::from_fn(5, 3, |x, y| Rgba([(10 * x) as u8, (100 * y) as u8, 7, 255]));
        let small = box_downsample(&img, 2);
        assert_eq!(small.dimensions(), (3, 2));
        // Block (0, 0): x 0..2, y 0..2 -> red (0 + 10 + 0 + 10) / 4 = 5, green (0 + 0 + 100 + 100) / 4.
        assert_eq!(small.get_pixel(0, 0).0, [5, 50, 7, 255]);
        // The partial corner block holds the single pixel (4, 2).
        assert_eq!(small.get_pixel(2, 1).0, [40, 200, 7, 255]);
        assert_eq!(box_downsample(&img, 1), img);
    }

    #[test]
    fn heat_map_marks_only_pixels_over_tolerance() {
        let white = Rgba([255, 255, 255, 255]);
        let calm = heat(&white, 3, 8);
        assert_eq!(calm.0[0], calm.0[1]);
        assert!(calm.0[0] < 70);
        let just_over = heat(&white, 9, 8);
        assert!(just_over.0[0] > 2 * just_over.0[1].max(1), "{just_over:?}");
        assert_eq!(heat(&white, 255, 8), white);
    }

    #[test]
    fn tolerance_ranges_are_checked() {
        assert!(Tolerance::default().validate().is_ok());
        let bad = Tolerance {
            max_differing_fraction: f64::NAN,
            ..Tolerance::default()
        };
        assert_eq!(bad.validate().unwrap_err().exit_code(), 2);
        let bad_flip = Tolerance {
            flip_mean: Some(-0.1),
            ..Tolerance::default()
        };
        assert!(
            bad_flip
                .validate()
                .unwrap_err()
                .to_string()
                .contains("--flip-mean")
        );
    }
}
