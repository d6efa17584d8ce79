//! Themes and the image background: `--theme light|dark` and `--background opaque|transparent`,
//! applied to a finished [`DrawList`] by [`Look::apply`], so that every mode, the gallery and the
//! still figures follow them without a colour parameter in every drawing function.
//!
//! Every mode is designed in the light theme (the colours of [`super::style`], the plots' paint,
//! [`super::identity`]'s palette). The dark theme is a function of colour, [`Theme::color`],
//! applied to every colour a frame holds (image and panel backgrounds, meshes, tubes, rectangles,
//! lines, text), so that colours a drawing derives (lightened, translucent) follow as well. In
//! OKLab (Ottosson 2020; L in [0, 1], chroma C = sqrt(a^2 + b^2), hue kept):
//!
//! - the lightness of neutral colours is turned over along [`DARK_NEUTRAL`], a piecewise linear
//!   map through (L, L'): white panels (1.0) -> 0.25, grid lines (0.93) -> 0.31, guides (0.84) ->
//!   0.42, muted text (0.48) -> 0.75, ink (0.235) -> 0.93, black -> 0.97;
//! - chromatic colours keep their lightness from [`CHROMA_KNEE`] up (so light colour maps such as
//!   the metrics' viridis keep their top), and below it are lifted linearly:
//!   L' = L_lift + (L_knee - L_lift) L / L_knee with L_lift = [`CHROMA_LIFT`], so that a dark
//!   identity colour stays visible on a dark panel and the order of lightness is kept;
//! - the two are blended by w = smoothstep(0.025, 0.07, C) (a grey-blue guide is mostly neutral);
//!   a result outside sRGB keeps L and h and loses chroma until it fits;
//! - the method palette is not lifted by rule (that crowds its entries together: the six most
//!   shown fell to 10 CIEDE2000 units apart) but has its own entries, [`DARK_PALETTE`], same hues,
//!   chosen so that they keep most of the light palette's margins (the tests state them);
//! - text ([`Theme::text_color`]) is then lightened to a luminance of at least
//!   [`DARK_INK_MIN_LUMINANCE`], so every label has a WCAG contrast ratio of 4.5 or more on the
//!   dark panels, identity-coloured labels included.
//!
//! The image background is the theme's own ([`Theme::background`]), slightly darker than its
//! panels in both themes. [`Background::Transparent`] gives it alpha 0: panels, text and shapes
//! keep theirs, so the frame composites onto a slide (the renderer blends premultiplied and reads
//! straight alpha back).

use super::identity::{Identity, PALETTE, linear_to_srgb, srgb_to_linear};
use super::{Color, DrawList};
use crate::{Error, Result};

/// The colour scheme of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Theme {
    /// Dark text on an off-white background, white panels: the colours as designed.
    #[default]
    Light,
    /// Light text on a dark background and dark panels, for dark slides and dimmed lecture halls.
    Dark,
}

/// What lies outside the panels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Background {
    /// The theme's background colour.
    #[default]
    Opaque,
    /// Alpha 0 outside the panels (PNG frames and APNG with alpha), for compositing on slides.
    Transparent,
}

/// A theme and a background: how a frame is coloured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Look {
    pub theme: Theme,
    pub background: Background,
}

/// The light theme's image background: a warm off-white that prints well and reads on projectors.
pub const LIGHT_BACKGROUND: Color = super::style::BACKGROUND;
/// The dark theme's image background: OKLab L = 0.19, a little darker than its panels (0.25).
pub const DARK_BACKGROUND: Color = [0.086, 0.094, 0.110, 1.0];

/// The dark theme's method palette, entry by entry for [`PALETTE`] (same hues within 0.2 rad,
/// lighter): found by a coordinate search over OKLCh (lightness 0.52 to 0.88, chroma 0.6 to 1.5
/// times the light entry's) that maximised the smallest of the margins the light palette is held
/// to, each relative to its light value; the test states what it reached.
pub const DARK_PALETTE: [Color; 8] = [
    rgb(136, 78, 150),  // purple
    rgb(168, 152, 129), // tan
    rgb(39, 176, 240),  // azure
    rgb(86, 121, 115),  // teal
    rgb(225, 186, 205), // mauve
    rgb(150, 128, 40),  // olive
    rgb(167, 113, 147), // plum
    rgb(104, 175, 198), // cyan
];

/// The least relative luminance of text in the dark theme ([`Theme::text_color`]): 0.25, a
/// contrast ratio of 4.7 or more against its panels and background.
pub const DARK_INK_MIN_LUMINANCE: f32 = 0.25;

const fn rgb(r: u8, g: u8, b: u8) -> Color {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// The dark theme's lightness of neutral colours: (L, L') points in increasing L (module docs).
pub const DARK_NEUTRAL: [(f32, f32); 6] = [
    (0.0, 0.97),
    (0.235, 0.93),
    (0.48, 0.75),
    (0.84, 0.42),
    (0.93, 0.31),
    (1.0, 0.25),
];
/// The lightness from which the dark theme keeps a chromatic colour's lightness.
pub const CHROMA_KNEE: f32 = 0.80;
/// The lightness the dark theme gives a chromatic colour of lightness 0.
pub const CHROMA_LIFT: f32 = 0.30;

impl Theme {
    pub const ALL: [Theme; 2] = [Theme::Light, Theme::Dark];

    /// Its `--theme` value and manifest name: `light` or `dark`.
    pub fn name(self) -> &'static str {
        match self {
            Theme::Light => "light",
            Theme::Dark => "dark",
        }
    }

    /// Parses a `--theme` value (case-insensitive).
    pub fn parse(text: &str) -> Result<Theme> {
        Theme::ALL
            .into_iter()
            .find(|t| t.name().eq_ignore_ascii_case(text.trim()))
            .ok_or_else(|| Error::input(format!("--theme {text:?}: not a theme; give light or dark")))
    }

    /// The image background (opaque).
    pub fn background(self) -> Color {
        match self {
            Theme::Light => LIGHT_BACKGROUND,
            Theme::Dark => DARK_BACKGROUND,
        }
    }

    /// The light-theme text colour `c` in this theme: [`Theme::color`], and in the dark theme
    /// [`lightened_to`] [`DARK_INK_MIN_LUMINANCE`], so that text in a dark method colour reads on
    /// the dark panels.
    pub fn text_color(self, c: Color) -> Color {
        match self {
            Theme::Light => c,
            Theme::Dark => lightened_to(dark(c), DARK_INK_MIN_LUMINANCE),
        }
    }

    /// The light-theme colour `c` (as the drawings make it) in this theme; alpha is kept.
    pub fn color(self, c: Color) -> Color {
        match self {
            Theme::Light => c,
            Theme::Dark => dark(c),
        }
    }
}

impl Background {
    pub const ALL: [Background; 2] = [Background::Opaque, Background::Transparent];

    /// Its `--background` value and manifest name: `opaque` or `transparent`.
    pub fn name(self) -> &'static str {
        match self {
            Background::Opaque => "opaque",
            Background::Transparent => "transparent",
        }
    }

    /// Parses a `--background` value (case-insensitive).
    pub fn parse(text: &str) -> Result<Background> {
        Background::ALL
            .into_iter()
            .find(|b| b.name().eq_ignore_ascii_case(text.trim()))
            .ok_or_else(|| {
                Error::input(format!(
                    "--background {text:?}: give opaque (the theme's colour, the default) or transparent \
                     (alpha 0 outside the panels, for compositing on slides)"
                ))
            })
    }
}

impl Look {
    /// Whether this look changes nothing (the light theme on its opaque background).
    pub fn is_default(&self) -> bool {
        *self == Look::default()
    }

    /// `list` in this look: the house background ([`LIGHT_BACKGROUND`]) the theme's, any other
    /// through [`Theme::color`], alpha 0 when transparent; every other colour through
    /// [`Theme::color`] (text through [`Theme::text_color`]).
    pub fn apply(&self, list: &mut DrawList) {
        // Every field named: a new kind of content must decide how it is themed.
        let DrawList {
            width: _,
            height: _,
            background,
            scenes,
            overlay,
        } = list;
        // The house background becomes the theme's; a drawing's own goes through the theme.
        *background = if same_rgb(*background, LIGHT_BACKGROUND) {
            self.theme.background()
        } else {
            self.theme.color(*background)
        };
        if self.background == Background::Transparent {
            background[3] = 0.0;
        }
        if self.theme == Theme::Light {
            return;
        }
        let map = |c: &mut Color| *c = self.theme.color(*c);
        for scene in scenes {
            if let Some(c) = &mut scene.background {
                map(c);
            }
            scene.meshes.iter_mut().for_each(|m| map(&mut m.color));
            scene.tubes.iter_mut().for_each(|t| map(&mut t.color));
        }
        overlay.rects.iter_mut().for_each(|(_, c)| map(c));
        overlay.lines.iter_mut().for_each(|l| map(&mut l.color));
        for label in &mut overlay.labels {
            label.color = self.theme.text_color(label.color);
        }
    }
}

/// OKLab [L, a, b] of an sRGB colour (Ottosson's matrices, linear sRGB -> LMS -> cube root).
pub fn oklab(c: Color) -> [f32; 3] {
    let [r, g, b] = [0, 1, 2].map(|i| srgb_to_linear(c[i].clamp(0.0, 1.0)));
    let l = (0.412_221_46 * r + 0.536_332_55 * g + 0.051_445_995 * b).cbrt();
    let m = (0.211_903_5 * r + 0.680_699_5 * g + 0.107_396_96 * b).cbrt();
    let s = (0.088_302_46 * r + 0.281_718_85 * g + 0.629_978_7 * b).cbrt();
    [
        0.210_454_26 * l + 0.793_617_8 * m - 0.004_072_047 * s,
        1.977_998_5 * l - 2.428_592_2 * m + 0.450_593_7 * s,
        0.025_904_037 * l + 0.782_771_77 * m - 0.808_675_77 * s,
    ]
}

/// Linear sRGB of OKLab [L, a, b] (may lie outside [0, 1]: out of gamut).
fn oklab_to_linear([ll, a, b]: [f32; 3]) -> [f32; 3] {
    let l = (ll + 0.396_337_78 * a + 0.215_803_76 * b).powi(3);
    let m = (ll - 0.105_561_346 * a - 0.063_854_17 * b).powi(3);
    let s = (ll - 0.089_484_18 * a - 1.291_485_5 * b).powi(3);
    [
        4.076_741_7 * l - 3.307_711_6 * m + 0.230_969_94 * s,
        -1.268_438 * l + 2.609_757_4 * m - 0.341_319_38 * s,
        -0.004_196_086_3 * l - 0.703_418_6 * m + 1.707_614_7 * s,
    ]
}

/// Piecewise linear interpolation through `points` (increasing x), clamped at the ends.
fn piecewise(points: &[(f32, f32)], x: f32) -> f32 {
    let (first, last) = (points[0], points[points.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        if x <= x1 {
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
        }
    }
    last.1
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Whether `a` and `b` have the same RGB (alpha aside).
fn same_rgb(a: Color, b: Color) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-6)
}

/// `c` with its linear-light RGB moved towards white, c' = 1 - (1 - c) k, so that its luminance
/// is at least `y_min` (luminance is linear in linear light: k = (1 - y_min) / (1 - Y)).
pub fn lightened_to(c: Color, y_min: f32) -> Color {
    let y = super::identity::luminance(c);
    if y >= y_min {
        return c;
    }
    let k = (1.0 - y_min) / (1.0 - y);
    let f = |v: f32| linear_to_srgb(1.0 - (1.0 - srgb_to_linear(v)) * k);
    [f(c[0]), f(c[1]), f(c[2]), c[3]]
}

/// The dark theme's colour for the light-theme colour `c` (module docs): a palette entry or its
/// text colour ([`Identity::ink`]), at any alpha, becomes its [`DARK_PALETTE`] entry; any other
/// colour goes through the OKLab rule.
fn dark(c: Color) -> Color {
    for (i, &entry) in PALETTE.iter().enumerate() {
        let with = |d: Color| [d[0], d[1], d[2], c[3]];
        if same_rgb(c, entry) {
            return with(DARK_PALETTE[i]);
        }
        if same_rgb(
            c,
            Identity {
                label: "",
                color: entry,
            }
            .ink(),
        ) {
            return with(DARK_PALETTE[i]);
        }
    }
    let [l, a, b] = oklab(c);
    let chroma = a.hypot(b);
    let neutral = piecewise(&DARK_NEUTRAL, l);
    let lifted = if l >= CHROMA_KNEE {
        l
    } else {
        CHROMA_LIFT + (CHROMA_KNEE - CHROMA_LIFT) * l / CHROMA_KNEE
    };
    let w = smoothstep(0.025, 0.07, chroma);
    let l2 = neutral + (lifted - neutral) * w;
    // Keep L and h; halve the chroma until the colour fits in sRGB, then refine between.
    let fits = |k: f32| {
        oklab_to_linear([l2, a * k, b * k])
            .iter()
            .all(|v| (-1e-4..=1.0 + 1e-4).contains(v))
    };
    let k = if fits(1.0) {
        1.0
    } else {
        let (mut lo, mut hi) = (0.0_f32, 1.0_f32);
        for _ in 0..16 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    };
    let rgb = oklab_to_linear([l2, a * k, b * k]).map(|v| linear_to_srgb(v.clamp(0.0, 1.0)));
    [rgb[0], rgb[1], rgb[2], c[3]]
}

/// The WCAG 2 contrast ratio of two opaque sRGB colours: (Y_light + 0.05) / (Y_dark + 0.05) with
/// Y the relative luminance.
pub fn contrast_ratio(a: Color, b: Color) -> f32 {
    let (ya, yb) = (super::identity::luminance(a), super::identity::luminance(b));
    (ya.max(yb) + 0.05) / (ya.min(yb) + 0.05)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::identity::perceptual::{VIEWS, View, distance, min_from_axes_in, min_pairwise};
    use crate::draw::style;

    #[test]
    fn oklab_round_trips_and_matches_ottossons_reference_values() {
        // Ottosson's published values: white L = 1, a = b = 0; sRGB red (1, 0, 0) ->
        // (0.627955, 0.224863, 0.125846).
        let w = oklab([1.0, 1.0, 1.0, 1.0]);
        assert!(
            (w[0] - 1.0).abs() < 1e-4 && w[1].abs() < 1e-4 && w[2].abs() < 1e-4,
            "{w:?}"
        );
        let r = oklab([1.0, 0.0, 0.0, 1.0]);
        for (got, want) in r.iter().zip([0.627_955, 0.224_863, 0.125_846]) {
            assert!((got - want).abs() < 1e-4, "{r:?}");
        }
        for c in PALETTE {
            let back = oklab_to_linear(oklab(c)).map(linear_to_srgb);
            for i in 0..3 {
                assert!((back[i] - c[i]).abs() < 1e-4, "{c:?} -> {back:?}");
            }
        }
    }

    #[test]
    fn the_light_theme_changes_no_colour_and_the_dark_keeps_alpha_and_hue() {
        for c in PALETTE {
            assert_eq!(Theme::Light.color(c), c);
        }
        let translucent = [0.150, 0.004, 0.56, 0.3];
        let d = Theme::Dark.color(translucent);
        assert_eq!(d[3], 0.3);
        let (a, b) = (oklab(translucent), oklab(d));
        let hue = |v: [f32; 3]| v[2].atan2(v[1]);
        assert!((hue(a) - hue(b)).abs() < 0.02, "{a:?} {b:?}");
        // Neutral colours turn over: white panels dark, ink light.
        assert!(oklab(Theme::Dark.color(style::PANEL_BACKGROUND))[0] < 0.3);
        assert!(oklab(Theme::Dark.color(style::INK))[0] > 0.9);
    }

    /// Text colours against the backgrounds they sit on: WCAG 2's 4.5 for body text (ink and
    /// muted ink) in both themes; identity-coloured labels (bold) 3 in the light theme (WCAG's
    /// large or bold text; [`crate::draw::identity::INK_MAX_LUMINANCE`]) and 4.5 in the dark.
    #[test]
    fn text_keeps_its_contrast_in_both_themes() {
        for theme in Theme::ALL {
            let grounds = [theme.background(), theme.color(style::PANEL_BACKGROUND)];
            for ground in grounds {
                for text in [style::INK, style::MUTED_INK] {
                    let ratio = contrast_ratio(theme.text_color(text), ground);
                    assert!(ratio >= 4.5, "{theme:?}: {text:?} on {ground:?}: {ratio}");
                }
                for color in PALETTE {
                    let ink = theme.text_color(Identity { label: "", color }.ink());
                    let ratio = contrast_ratio(ink, ground);
                    let least = if theme == Theme::Dark { 4.5 } else { 3.0 };
                    assert!(
                        ratio >= least,
                        "{theme:?}: ink of {color:?} on {ground:?}: {ratio}"
                    );
                }
            }
        }
    }

    /// The palette stays distinguishable in the dark theme (CIEDE2000, in normal vision and under
    /// simulated deuteranopia and protanopia, as [`crate::draw::identity`]'s test of the light
    /// palette), from the axis colours as the dark theme shows them, and from its grounds.
    /// Measured: six 15.7 (light: 19), all eight 8.2 (10), axes 19.5 (24), axes under CVD 6.6 (8).
    #[test]
    fn the_palette_stays_distinct_and_visible_in_the_dark_theme() {
        let dark: Vec<Color> = PALETTE.iter().map(|&c| Theme::Dark.color(c)).collect();
        assert_eq!(dark, DARK_PALETTE.to_vec());
        let axes = crate::draw::AXIS_COLORS.map(|c| Theme::Dark.color(c));
        let six = min_pairwise(&dark[..6]);
        let all = min_pairwise(&dark);
        let from_axes = min_from_axes_in(&dark, &axes, &[View::Normal]);
        let cvd_axes = min_from_axes_in(&dark, &axes, &[View::Deuteranopia, View::Protanopia]);
        assert!(six >= 15.0, "{six}");
        assert!(all >= 8.0, "{all}");
        assert!(from_axes >= 19.0, "{from_axes}");
        assert!(cvd_axes >= 6.0, "{cvd_axes}");
        for theme in Theme::ALL {
            let grounds = [theme.background(), theme.color(style::PANEL_BACKGROUND)];
            for c in PALETTE {
                for ground in grounds {
                    for view in VIEWS {
                        let d = distance(theme.color(c), ground, view);
                        assert!(d >= 25.0, "{theme:?} {c:?} on {ground:?} ({view:?}): {d}");
                    }
                }
            }
        }
    }
}
