//! Perceptual colour distance for the palette tests: sRGB -> CIELAB (D65), CIEDE2000 (Sharma, Wu
//! and Dalal 2005), and colour-vision deficiency simulated with the matrices of Machado, Oliveira
//! and Fernandes (2009) at severity 1 on linear sRGB. Checked against colour-science
//! (scripts/palette_reference.py, tests/data/palette_reference.json).

use super::{PALETTE, srgb_to_linear};
use crate::draw::{AXIS_COLORS, Color};

/// How a colour is seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    Normal,
    Deuteranopia,
    Protanopia,
}

pub const VIEWS: [View; 3] = [View::Normal, View::Deuteranopia, View::Protanopia];

/// Machado et al. (2009), severity 1.0, rows applied to linear RGB.
const DEUTERANOPIA: [[f64; 3]; 3] = [
    [0.367322, 0.860646, -0.227968],
    [0.280085, 0.672501, 0.047413],
    [-0.011820, 0.042940, 0.968881],
];
const PROTANOPIA: [[f64; 3]; 3] = [
    [0.152286, 1.052583, -0.204868],
    [0.114503, 0.786281, 0.099216],
    [-0.003882, -0.048116, 1.051998],
];

/// Linear sRGB -> CIE XYZ (from the sRGB primaries and D65 white).
const SRGB_TO_XYZ: [[f64; 3]; 3] = [
    [0.412_390_80, 0.357_584_34, 0.180_480_79],
    [0.212_639_01, 0.715_168_68, 0.072_192_32],
    [0.019_330_82, 0.119_194_78, 0.950_532_15],
];
/// D65 white (x, y) = (0.3127, 0.3290) as XYZ with Y = 1.
const WHITE: [f64; 3] = [0.3127 / 0.3290, 1.0, (1.0 - 0.3127 - 0.3290) / 0.3290];

fn mul(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    m.map(|row| row[0] * v[0] + row[1] * v[1] + row[2] * v[2])
}

/// CIELAB of sRGB `c` as seen in `view`.
pub fn lab(c: Color, view: View) -> [f64; 3] {
    let mut linear = [0, 1, 2].map(|i| f64::from(srgb_to_linear(c[i])));
    linear = match view {
        View::Normal => linear,
        View::Deuteranopia => mul(&DEUTERANOPIA, linear).map(|v| v.clamp(0.0, 1.0)),
        View::Protanopia => mul(&PROTANOPIA, linear).map(|v| v.clamp(0.0, 1.0)),
    };
    let xyz = mul(&SRGB_TO_XYZ, linear);
    let f = |t: f64| {
        let d = 6.0 / 29.0;
        if t > d * d * d {
            t.cbrt()
        } else {
            t / (3.0 * d * d) + 4.0 / 29.0
        }
    };
    let [fx, fy, fz] = [0, 1, 2].map(|i| f(xyz[i] / WHITE[i]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIEDE2000 colour difference of two CIELAB colours (kL = kC = kH = 1).
pub fn ciede2000(a: [f64; 3], b: [f64; 3]) -> f64 {
    use std::f64::consts::PI;
    let ([l1, a1, b1], [l2, a2, b2]) = (a, b);
    let c_bar = (a1.hypot(b1) + a2.hypot(b2)) / 2.0;
    let g = 0.5 * (1.0 - (c_bar.powi(7) / (c_bar.powi(7) + 25f64.powi(7))).sqrt());
    let (a1p, a2p) = ((1.0 + g) * a1, (1.0 + g) * a2);
    let (c1p, c2p) = (a1p.hypot(b1), a2p.hypot(b2));
    let hue = |bb: f64, ap: f64| {
        if bb == 0.0 && ap == 0.0 {
            0.0
        } else {
            bb.atan2(ap).rem_euclid(2.0 * PI)
        }
    };
    let (h1p, h2p) = (hue(b1, a1p), hue(b2, a2p));
    let dl = l2 - l1;
    let dc = c2p - c1p;
    let dh = if c1p * c2p == 0.0 {
        0.0
    } else {
        let d = h2p - h1p;
        if d > PI {
            d - 2.0 * PI
        } else if d < -PI {
            d + 2.0 * PI
        } else {
            d
        }
    };
    let dh_big = 2.0 * (c1p * c2p).sqrt() * (dh / 2.0).sin();
    let l_bar = (l1 + l2) / 2.0;
    let c_bar_p = (c1p + c2p) / 2.0;
    let h_bar = if c1p * c2p == 0.0 {
        h1p + h2p
    } else if (h1p - h2p).abs() <= PI {
        (h1p + h2p) / 2.0
    } else if h1p + h2p < 2.0 * PI {
        (h1p + h2p + 2.0 * PI) / 2.0
    } else {
        (h1p + h2p - 2.0 * PI) / 2.0
    };
    let t = 1.0 - 0.17 * (h_bar - PI / 6.0).cos()
        + 0.24 * (2.0 * h_bar).cos()
        + 0.32 * (3.0 * h_bar + PI / 30.0).cos()
        - 0.20 * (4.0 * h_bar - 63f64.to_radians()).cos();
    let d_theta = 30f64.to_radians() * (-((h_bar.to_degrees() - 275.0) / 25.0).powi(2)).exp();
    let r_c = 2.0 * (c_bar_p.powi(7) / (c_bar_p.powi(7) + 25f64.powi(7))).sqrt();
    let s_l = 1.0 + 0.015 * (l_bar - 50.0).powi(2) / (20.0 + (l_bar - 50.0).powi(2)).sqrt();
    let s_c = 1.0 + 0.045 * c_bar_p;
    let s_h = 1.0 + 0.015 * c_bar_p * t;
    let r_t = -(2.0 * d_theta).sin() * r_c;
    ((dl / s_l).powi(2) + (dc / s_c).powi(2) + (dh_big / s_h).powi(2) + r_t * (dc / s_c) * (dh_big / s_h))
        .sqrt()
}

/// The CIEDE2000 distance of two sRGB colours as seen in `view`.
pub fn distance(a: Color, b: Color, view: View) -> f64 {
    ciede2000(lab(a, view), lab(b, view))
}

/// The smallest distance between two entries of `palette` in any of the views.
pub fn min_pairwise(palette: &[Color]) -> f64 {
    let mut min = f64::INFINITY;
    for (i, a) in palette.iter().enumerate() {
        for b in &palette[i + 1..] {
            for view in VIEWS {
                min = min.min(distance(*a, *b, view));
            }
        }
    }
    min
}

/// The smallest distance of an entry of `palette` from an axis colour in `views`.
pub fn min_from_axes(palette: &[Color], views: &[View]) -> f64 {
    min_from_axes_in(palette, &AXIS_COLORS, views)
}

/// The smallest distance of an entry of `palette` from one of `axes` (the axis colours as a theme
/// shows them) in `views`.
pub fn min_from_axes_in(palette: &[Color], axes: &[Color; 3], views: &[View]) -> f64 {
    let mut min = f64::INFINITY;
    for c in palette {
        for axis in axes {
            for view in views {
                min = min.min(distance(*c, *axis, *view));
            }
        }
    }
    min
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn reference() -> Value {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/palette_reference.json");
        serde_json::from_str(&std::fs::read_to_string(path).expect("reference data")).expect("JSON")
    }

    const NAMES: [(&str, View); 3] = [
        ("normal", View::Normal),
        ("deuteranopia", View::Deuteranopia),
        ("protanopia", View::Protanopia),
    ];

    #[test]
    fn our_colour_science_agrees_with_the_colour_science_library() {
        let data = reference();
        let srgb: Vec<Color> = data["palette_srgb255"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let v: Vec<f32> = c
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap() as f32 / 255.0)
                    .collect();
                [v[0], v[1], v[2], 1.0]
            })
            .collect();
        assert_eq!(
            srgb,
            PALETTE.to_vec(),
            "the reference script's palette is PALETTE"
        );
        for (i, entry) in data["lab"].as_array().unwrap().iter().enumerate() {
            for (name, view) in NAMES {
                let expected: Vec<f64> = entry[name]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                let got = lab(PALETTE[i], view);
                for k in 0..3 {
                    assert!(
                        (got[k] - expected[k]).abs() < 0.02,
                        "entry {i} {name}: {got:?} vs {expected:?}"
                    );
                }
            }
        }
        for pair in data["pairs"].as_array().unwrap() {
            let (a, b) = (
                pair["a"].as_u64().unwrap() as usize,
                pair["b"].as_u64().unwrap() as usize,
            );
            for (name, view) in NAMES {
                let (got, want) = (
                    distance(PALETTE[a], PALETTE[b], view),
                    pair[name].as_f64().unwrap(),
                );
                assert!((got - want).abs() < 0.02, "{a}-{b} {name}: {got} vs {want}");
            }
        }
        for row in data["axes"].as_array().unwrap() {
            let (i, k) = (
                row["entry"].as_u64().unwrap() as usize,
                row["axis"].as_u64().unwrap() as usize,
            );
            for (name, view) in NAMES {
                let (got, want) = (
                    distance(PALETTE[i], AXIS_COLORS[k], view),
                    row[name].as_f64().unwrap(),
                );
                assert!(
                    (got - want).abs() < 0.02,
                    "{i} vs axis {k} {name}: {got} vs {want}"
                );
            }
        }
        // Sharma, Wu and Dalal's test pairs 1 and 17 (a blue pair and a large difference).
        assert!((ciede2000([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485]) - 2.0425).abs() < 1e-4);
        assert!((ciede2000([50.0, 2.5, 0.0], [73.0, 25.0, -18.0]) - 27.1492).abs() < 1e-4);
    }

    #[test]
    fn the_palette_is_colour_blind_safe_and_keeps_clear_of_the_axes() {
        // The six entries a mode shows most (the mean's defaults, the interpolation comparison,
        // the solvers) and all eight, in normal vision and both simulations.
        assert!(
            min_pairwise(&PALETTE[..6]) >= 19.0,
            "{}",
            min_pairwise(&PALETTE[..6])
        );
        assert!(min_pairwise(&PALETTE) >= 10.0, "{}", min_pairwise(&PALETTE));
        assert!(min_from_axes(&PALETTE, &[View::Normal]) >= 24.0);
        assert!(min_from_axes(&PALETTE, &[View::Deuteranopia, View::Protanopia]) >= 8.0);
    }

    #[test]
    fn solver_colours_keep_clear_of_the_ik_target_and_bones() {
        use crate::chain::SolverKind;
        use crate::draw::identity::Identified;
        use crate::draw::ik::{BONE_COLOR, TARGET_COLOR};
        let solvers: Vec<Color> = SolverKind::ALL.iter().map(|s| s.identity().color).collect();
        assert!(min_pairwise(&solvers) >= 19.0);
        for c in solvers {
            assert!(distance(c, TARGET_COLOR, View::Normal) >= 14.0, "{c:?}");
            assert!(distance(c, BONE_COLOR, View::Normal) >= 14.0, "{c:?}");
        }
    }

    #[test]
    fn the_old_tableau_palette_fails_the_same_test() {
        // Tableau 10's blue, orange, green, red, purple, cyan: its blue, green and red are the
        // axis colours' neighbours (the Karcher mean and the median vanished in the sample cloud).
        let tableau: [Color; 6] = [
            [0.122, 0.467, 0.706, 1.0],
            [1.000, 0.498, 0.055, 1.0],
            [0.173, 0.627, 0.173, 1.0],
            [0.839, 0.153, 0.157, 1.0],
            [0.580, 0.404, 0.741, 1.0],
            [0.090, 0.745, 0.812, 1.0],
        ];
        assert!(min_from_axes(&tableau, &[View::Normal]) < 10.0);
        assert!(min_pairwise(&tableau) < 10.0);
    }
}
