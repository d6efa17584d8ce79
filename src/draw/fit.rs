//! The size a layout needs. Layouts are pure functions of the image size, so when one does not
//! fit its image the smallest `--size` that does can be found by trying sizes: [`too_small`]
//! turns a layout's failure ("plot panel 155.5x63.2 is too small ...", a detail of the drawing)
//! into what the user can act on: "--size 320x180 is too small for the interp comparison of one
//! method: give at least 400x226 (the same shape)".

use crate::Error;

/// The largest image side so3anim draws (the command line's `--size` limit; an adapter may
/// allow less).
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// How a suggested size differs from the one asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Both sides scaled by one factor.
    Same,
    /// Only the width grown.
    Wider,
    /// Only the height grown.
    Taller,
}

/// The smallest sizes at least `width` x `height` for which `fits` holds, rounded up to even
/// sides (what video encoders want): the one of the same shape, if one up to [`MAX_IMAGE_SIDE`]
/// fits, and for an image more than three times as wide as tall (or the reverse) or one that no
/// scale fits, the smaller of growing only the width or only the height, if that is smaller than
/// the first. Empty when no size fits. Each is found by growing the size by steps of half of it
/// to the first that fits and bisecting the last step to a pixel: text scales with the image
/// height, so a layout may fit at a moderate size and not at the largest.
pub fn smallest_fitting(width: u32, height: u32, fits: impl Fn(u32, u32) -> bool) -> Vec<(u32, u32, Shape)> {
    // Up to even, ignoring the last hundredth of a pixel the bisection leaves above the bound.
    let even = |v: f64| ((((v - 0.01) / 2.0).ceil() as u32) * 2).min(MAX_IMAGE_SIDE);
    let (w, h) = (f64::from(width.max(1)), f64::from(height.max(1)));
    // The least factor k in (1, k_max] for which fits_at(k) holds, if any.
    let least_factor = |fits_at: &dyn Fn(f64) -> bool, k_max: f64| -> Option<f64> {
        let mut lo: f64 = 1.0;
        let mut hi = loop {
            let next = (lo * 1.5).min(k_max);
            if fits_at(next) {
                break next;
            }
            if next >= k_max {
                return None;
            }
            lo = next;
        };
        // To a pixel: the step is at most half the size, at most 8192 px.
        for _ in 0..14 {
            let mid = 0.5 * (lo + hi);
            if fits_at(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    };
    let max = f64::from(MAX_IMAGE_SIDE);
    let mut found = Vec::new();
    // The search tries the exact scaled sizes (rounded down); the answer rounds them up to even,
    // so that it keeps the shape (320x180 -> 534x300, not 530x300) and fits.
    let same = least_factor(
        &|k| fits((w * k).floor() as u32, (h * k).floor() as u32),
        max / w.max(h),
    );
    if let Some(k) = same {
        found.push((even(w * k), even(h * k), Shape::Same));
    }
    if found.is_empty() || w.max(h) > 3.0 * w.min(h) {
        let wider = least_factor(&|k| fits((w * k).floor() as u32, height), max / w)
            .map(|k| (even(w * k), height, Shape::Wider));
        let taller = least_factor(&|k| fits(width, (h * k).floor() as u32), max / h)
            .map(|k| (width, even(h * k), Shape::Taller));
        let area = |c: &(u32, u32, Shape)| u64::from(c.0) * u64::from(c.1);
        let one_sided = [wider, taller].into_iter().flatten().min_by_key(area);
        if let Some(c) = one_sided
            && found.first().is_none_or(|same| area(&c) < area(same))
        {
            found.push(c);
        }
    }
    found
}

/// The error for a `layout` (named as in "the interp comparison of 5 methods") that does not fit
/// `width` x `height`: the smallest sizes that fit ([`smallest_fitting`] with `fits`), or when
/// none does, the layout's own `cause`.
pub fn too_small(
    layout: &str,
    width: u32,
    height: u32,
    cause: &Error,
    fits: impl Fn(u32, u32) -> bool,
) -> Error {
    let sizes = smallest_fitting(width, height, fits);
    if sizes.is_empty() {
        return Error::input(format!(
            "--size {width}x{height} is too small for {layout}, and no size up to \
             {MAX_IMAGE_SIDE}x{MAX_IMAGE_SIDE} fits it: {cause}"
        ));
    }
    let options: Vec<String> = sizes
        .iter()
        .map(|(w, h, shape)| {
            let how = match shape {
                Shape::Same => "the same shape",
                Shape::Wider => "wider",
                Shape::Taller => "taller",
            };
            format!("{w}x{h} ({how})")
        })
        .collect();
    Error::input(format!(
        "--size {width}x{height} is too small for {layout}: give at least {}",
        options.join(" or ")
    ))
}

/// `draw(width, height)`, or when the layout does not fit, the [`too_small`] error for `layout`
/// found by calling `draw` at other sizes. How every mode's drawing reports its size.
pub fn or_smallest_size<T>(
    layout: &str,
    width: u32,
    height: u32,
    draw: impl Fn(u32, u32) -> Result<T, Error>,
) -> Result<T, Error> {
    draw(width, height).map_err(|cause| too_small(layout, width, height, &cause, |w, h| draw(w, h).is_ok()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_size_keeps_the_shape_or_grows_one_side_where_that_is_smaller() {
        // A layout that needs 400 px of width and 300 px of height.
        let fits = |w: u32, h: u32| w >= 400 && h >= 300;
        assert_eq!(smallest_fitting(320, 180, fits), vec![(534, 300, Shape::Same)]);
        assert_eq!(smallest_fitting(200, 200, fits), vec![(400, 400, Shape::Same)]);
        // At 64x16384 no scale keeps the shape: only wider. A layout that fits at a moderate size
        // only (text grows with the height) is found too.
        assert_eq!(
            smallest_fitting(64, 16384, fits),
            vec![(400, 16384, Shape::Wider)]
        );
        assert_eq!(
            smallest_fitting(16384, 64, fits),
            vec![(16384, 300, Shape::Taller)]
        );
        assert_eq!(
            smallest_fitting(1000, 64, fits),
            vec![(4688, 300, Shape::Same), (1000, 300, Shape::Taller)]
        );
        assert!(smallest_fitting(64, 64, |_, _| false).is_empty());
        let moderate = |w: u32, h: u32| (400..2000).contains(&w) && (300..1000).contains(&h);
        assert_eq!(
            smallest_fitting(320, 180, moderate),
            vec![(534, 300, Shape::Same)]
        );
        assert_eq!(
            smallest_fitting(1000, 64, moderate),
            vec![(1000, 300, Shape::Taller)]
        );
    }

    #[test]
    fn the_message_names_the_size_and_not_the_panels() {
        let cause = Error::input("plot panel 155.5x63.2 is too small");
        let fits = |w: u32, h: u32| w >= 400 && h >= 300;
        let msg = too_small("the test layout", 320, 180, &cause, fits).to_string();
        assert_eq!(
            msg,
            "--size 320x180 is too small for the test layout: give at least 534x300 (the same shape)"
        );
        let msg = too_small("the test layout", 1000, 64, &cause, fits).to_string();
        assert!(
            msg.ends_with("give at least 4688x300 (the same shape) or 1000x300 (taller)"),
            "{msg}"
        );
        let msg = too_small("the test layout", 64, 64, &cause, |_, _| false).to_string();
        assert!(
            msg.contains("no size up to 16384x16384 fits it: plot panel"),
            "{msg}"
        );
    }
}
