//! Display identity: the one label and the one colour of every interpolation method, mean method,
//! IK solver and metric, used by every mode (panel titles, curves, bars, legends, frames), so that
//! a concept keeps its colour from one picture to the next. Methods that are the same idea in
//! different modes share an entry: the geodesic (SLERP, the Karcher mean, d_R), Euler angles,
//! angle-axis (its interpolation, its mean, and d_H = ‖log R₂ − log R₁‖, the distance of angle-axis
//! vectors), the matrix (its interpolation, the chordal mean, d_F) and the quaternion (nlerp, the
//! quaternion mean, d_Q).
//!
//! The axis colours x red, y green, z blue ([`super::AXIS_COLORS`]) are reserved for axes: every
//! method colour lies at least 24 CIEDE2000 units from each of them in normal vision (at least 8
//! under simulated deuteranopia and protanopia, where red and green axes already look alike), and
//! the palette is colour-blind-safe: its first six entries are at least 19 units apart from each
//! other, all eight at least 10, in normal vision and under both simulations (the tests check
//! this against colour-science, scripts/palette_reference.py). No red, green or blue-violet hue
//! is among them: purple, tan, azure, dark teal, mauve, olive, plum, cyan. A lookup is a `match`
//! over the enum, and [`palette`] indexes cyclically, so no entry can be missing or out of range.

#[cfg(test)]
pub(crate) mod perceptual;

use super::Color;
use crate::chain::{JacobianKind, SolverKind};
use crate::scene::se3::Se3Path;
use crate::scene::se3_compose::Order;
use crate::so3::average::MeanMethod;
use crate::so3::interp::Method;
use crate::so3::metrics::Metric;

/// An sRGB colour from 0-255 channels, opaque.
const fn rgb(r: u8, g: u8, b: u8) -> Color {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// The method palette, in the order methods take it; see the module docs for its margins.
pub const PALETTE: [Color; 8] = [
    rgb(150, 1, 143),   // purple: the geodesic (SLERP, Karcher, d_R)
    rgb(173, 146, 106), // tan: Euler angles, Jacobian transpose
    rgb(21, 155, 247),  // azure: angle-axis (and d_H), Newton
    rgb(30, 92, 75),    // dark teal: the matrix (and d_F), damped least squares
    rgb(166, 109, 145), // mauve: the quaternion (and d_Q), FABRIK
    rgb(112, 106, 4),   // olive: the geodesic median, CCD
    rgb(139, 75, 117),  // plum: Markley, quaternion slerp, the lecture's quaternion distance
    rgb(64, 161, 190),  // cyan: winding, the long way
];

/// Entry `i` of [`PALETTE`], cyclically: any index has a colour.
pub fn palette(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// How something is shown: its label and its colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Identity {
    pub label: &'static str,
    /// For lines, fills, frames and swatches.
    pub color: Color,
}

/// The largest relative luminance Y of text drawn in a method's colour: CIE L* = 50 (Y =
/// ((50 + 16) / 116)^3), dark enough for bold text on white (contrast ratio above 3.4).
pub const INK_MAX_LUMINANCE: f32 = 0.184_186;

impl Identity {
    /// The colour for text in this identity: its colour darkened, hue kept, to at most
    /// [`INK_MAX_LUMINANCE`] by scaling its linear-light RGB (luminance is linear in it), so
    /// that light entries stay readable as text; dark entries are returned unchanged.
    pub fn ink(&self) -> Color {
        darkened_to(self.color, INK_MAX_LUMINANCE)
    }
}

/// The sRGB transfer function inverse: an sRGB channel in [0, 1] to linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light in [0, 1] to an sRGB channel.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// Relative luminance Y of an sRGB colour: 0.2126 R + 0.7152 G + 0.0722 B of its linear light.
pub fn luminance(c: Color) -> f32 {
    0.2126 * srgb_to_linear(c[0]) + 0.7152 * srgb_to_linear(c[1]) + 0.0722 * srgb_to_linear(c[2])
}

/// `c` with its linear-light RGB scaled by `y_max / Y` when its luminance Y exceeds `y_max`.
fn darkened_to(c: Color, y_max: f32) -> Color {
    let y = luminance(c);
    if y <= y_max {
        return c;
    }
    let k = y_max / y;
    let f = |v: f32| linear_to_srgb(srgb_to_linear(v) * k);
    [f(c[0]), f(c[1]), f(c[2]), c[3]]
}

/// Anything with a display identity.
pub trait Identified {
    fn identity(&self) -> Identity;
}

impl Identified for Method {
    /// The label is [`Method::label`].
    fn identity(&self) -> Identity {
        let entry = match self {
            Method::Slerp => 0,
            Method::Euler => 1,
            Method::AxisAngle => 2,
            Method::Matrix => 3,
            Method::Nlerp => 4,
            Method::QuatSlerp => 6,
            Method::Winding { .. } | Method::LongWay => 7,
        };
        Identity {
            label: self.label(),
            color: PALETTE[entry],
        }
    }
}

impl Identified for MeanMethod {
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            MeanMethod::Euler => ("Euler angles", 1),
            MeanMethod::AxisAngle => ("angle-axis", 2),
            MeanMethod::Matrix => ("matrix (chordal)", 3),
            MeanMethod::Quaternion => ("quaternion", 4),
            MeanMethod::Markley => ("Markley", 6),
            MeanMethod::Karcher => ("Karcher", 0),
            MeanMethod::Median => ("median", 5),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

/// The short name of a solver for legends and tight labels: "Newton", "transpose", "DLS", "CCD",
/// "FABRIK" (its [`Identified::identity`] label, shortened).
pub fn short_solver_label(solver: SolverKind) -> &'static str {
    match solver {
        SolverKind::Newton => "Newton",
        SolverKind::Transpose => "transpose",
        SolverKind::Dls => "DLS",
        SolverKind::Ccd => "CCD",
        SolverKind::Fabrik => "FABRIK",
    }
}

impl Identified for SolverKind {
    /// Solvers take the entries that lie farthest from the IK target's magenta and the bones'
    /// gold (the purple and the plum are near the target).
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            SolverKind::Newton => ("Newton (pseudo-inverse)", 2),
            SolverKind::Transpose => ("Jacobian transpose", 1),
            SolverKind::Dls => ("Damped least squares", 3),
            SolverKind::Ccd => ("CCD", 5),
            SolverKind::Fabrik => ("FABRIK", 4),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

impl Identified for Metric {
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            Metric::Geodesic => ("geodesic", 0),
            Metric::Hyperbolic => ("hyperbolic", 2),
            Metric::Frobenius => ("Frobenius", 3),
            Metric::Quaternion => ("quaternion", 4),
            Metric::QuaternionLecture => ("lecture quaternion", 6),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

impl Identified for Se3Path {
    /// The lecture's path is linear in its exponential coordinates (l omega, l t), as angle-axis
    /// interpolation is; the screw is the geodesic of SE(3).
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            Se3Path::Lecture => ("lecture's twist", 2),
            Se3Path::Screw => ("SE(3) screw", 0),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

impl Identified for Order {
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            Order::Xi1Xi2 => ("e^ξ₁ e^ξ₂", 7),
            Order::Xi2Xi1 => ("e^ξ₂ e^ξ₁", 4),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

impl Identified for JacobianKind {
    /// The lecture's Jacobian drops the left Jacobian, as angle-axis interpolation treats the
    /// angle-axis vector as flat: it takes angle-axis's azure; the exact one the geodesic's purple;
    /// central differences the olive; the on-manifold one the cyan.
    fn identity(&self) -> Identity {
        let (label, entry) = match self {
            JacobianKind::Lecture => ("lecture", 2),
            JacobianKind::Exact => ("exact", 0),
            JacobianKind::CentralDifference => ("numeric", 5),
            JacobianKind::Manifold => ("on the manifold", 7),
        };
        Identity {
            label,
            color: PALETTE[entry],
        }
    }
}

/// The palette entries joints take (`jacobian`'s arrows and joints), none of them a Jacobian
/// kind's colour: tan, mauve, dark teal, plum.
const JOINT_ENTRIES: [usize; 4] = [1, 4, 3, 6];

/// The colour of joint `i` of a chain (cyclic): distinct from the Jacobian kinds' colours.
pub fn joint_color(i: usize) -> Color {
    PALETTE[JOINT_ENTRIES[i % JOINT_ENTRIES.len()]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::AXIS_COLORS;
    use std::collections::HashSet;

    /// The colours of `items`, as bit patterns (exact comparison).
    fn colours<T: Identified>(items: &[T]) -> Vec<[u32; 4]> {
        items
            .iter()
            .map(|i| i.identity().color.map(f32::to_bits))
            .collect()
    }

    fn distinct(c: &[[u32; 4]]) -> bool {
        c.iter().collect::<HashSet<_>>().len() == c.len()
    }

    #[test]
    fn what_a_mode_shows_together_has_distinct_colours() {
        let compared = Method::COMPARED;
        assert!(distinct(&colours(&compared)), "interp");
        assert!(
            distinct(&colours(&[Method::Slerp, Method::Winding { turns: 2 }])),
            "winding"
        );
        assert!(distinct(&colours(&MeanMethod::all())), "mean");
        assert!(distinct(&colours(&SolverKind::ALL)), "ik");
        assert!(distinct(&colours(&Metric::all())), "metrics");
        assert!(distinct(&colours(&Se3Path::BOTH)), "se3");
        assert!(distinct(&colours(&Order::BOTH)), "se3 --compose");
        let mut jacobian = colours(&crate::scene::jacobian::KINDS);
        jacobian.extend((0..4).map(|i| joint_color(i).map(f32::to_bits)));
        assert!(distinct(&jacobian), "jacobian: kinds and joints");
        // Labels too, within each kind.
        let labels: HashSet<&str> = MeanMethod::all().iter().map(|m| m.identity().label).collect();
        assert_eq!(labels.len(), MeanMethod::all().len());
        let labels: HashSet<&str> = SolverKind::ALL.iter().map(|s| s.identity().label).collect();
        assert_eq!(labels.len(), SolverKind::ALL.len());
    }

    #[test]
    fn the_same_idea_has_the_same_colour_in_every_mode() {
        let c = |i: Identity| i.color;
        assert_eq!(c(Method::Slerp.identity()), c(MeanMethod::Karcher.identity()));
        assert_eq!(c(Method::Slerp.identity()), c(Metric::Geodesic.identity()));
        assert_eq!(c(Method::Euler.identity()), c(MeanMethod::Euler.identity()));
        assert_eq!(
            c(Method::AxisAngle.identity()),
            c(MeanMethod::AxisAngle.identity())
        );
        assert_eq!(c(Method::AxisAngle.identity()), c(Metric::Hyperbolic.identity()));
        assert_eq!(c(Method::Matrix.identity()), c(MeanMethod::Matrix.identity()));
        assert_eq!(c(Method::Matrix.identity()), c(Metric::Frobenius.identity()));
        assert_eq!(c(Method::Nlerp.identity()), c(MeanMethod::Quaternion.identity()));
        assert_eq!(c(Method::Nlerp.identity()), c(Metric::Quaternion.identity()));
    }

    #[test]
    fn no_method_colour_is_an_axis_colour_and_lookups_never_run_out() {
        for entry in PALETTE {
            assert!(!AXIS_COLORS.contains(&entry));
        }
        for i in 0..3 * PALETTE.len() {
            assert_eq!(palette(i), PALETTE[i % PALETTE.len()]);
        }
    }

    #[test]
    fn ink_darkens_light_colours_to_the_text_luminance_and_keeps_dark_ones() {
        for entry in PALETTE {
            let ink = Identity {
                label: "",
                color: entry,
            }
            .ink();
            let y = luminance(ink);
            assert!(y <= INK_MAX_LUMINANCE * 1.001, "{entry:?} -> {ink:?}: Y = {y}");
            if luminance(entry) <= INK_MAX_LUMINANCE {
                assert_eq!(ink, entry);
            } else {
                assert!((y - INK_MAX_LUMINANCE).abs() < 1e-3, "{entry:?}: Y = {y}");
                // The hue is kept: linear channels keep their ratios.
                let (a, b) = (
                    srgb_to_linear(entry[0]) / srgb_to_linear(entry[2]),
                    srgb_to_linear(ink[0]) / srgb_to_linear(ink[2]),
                );
                assert!((a - b).abs() < 1e-3 * a.max(1.0), "{a} {b}");
            }
        }
    }
}
