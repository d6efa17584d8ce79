//! The views of the interpolation comparison and the winding animation, chosen with `--views`:
//! the method panels on the unit sphere, and two panels every method shares, the lecture's
//! pictures of SO(3): the angle-axis ball ([`super::ball`]) and the quaternion double cover
//! ([`super::quaternion`]).

use crate::{Error, Result};
use std::fmt;
use std::str::FromStr;

/// One view of `interp` and `winding`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// One panel per method: the moving body, its frame and the axis-tip trails on the unit sphere.
    Sphere,
    /// The angle-axis ball of radius pi: every method's path log R(l), one shared panel.
    Ball,
    /// The unit quaternions on S^3 in a stereographic projection, q and -q: one shared panel.
    Quaternion,
}

impl View {
    /// Every view, in the order the command line lists them.
    pub const ALL: [View; 3] = [View::Sphere, View::Ball, View::Quaternion];

    /// The views drawn when `--views` is not given (the gallery's too).
    pub const DEFAULT: [View; 2] = [View::Sphere, View::Ball];

    /// The name on the command line and in the manifest: "sphere", "ball", "quaternion".
    pub fn name(&self) -> &'static str {
        match self {
            View::Sphere => "sphere",
            View::Ball => "ball",
            View::Quaternion => "quaternion",
        }
    }

    /// Whether this view is one panel shared by every method (the ball and the quaternions).
    pub fn is_shared(&self) -> bool {
        !matches!(self, View::Sphere)
    }
}

impl fmt::Display for View {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for View {
    type Err = Error;

    /// One of "sphere", "ball", "quaternion"; anything else is refused with the list.
    fn from_str(s: &str) -> Result<Self> {
        View::ALL
            .into_iter()
            .find(|v| v.name() == s.trim())
            .ok_or_else(|| {
                let names: Vec<_> = View::ALL.iter().map(View::name).collect();
                Error::input(format!(
                    "unknown view '{s}'; valid views are {}",
                    names.join(", ")
                ))
            })
    }
}
