//! The geodesic every method is measured against: SLERP's segment from R1 to R2 in a comparison,
//! the whole closed geodesic in a winding animation (whose path runs round it, past R2).

use crate::so3::geodesic::Geodesic;
use nalgebra::Rotation3;
use std::f64::consts::TAU;

/// The reference geodesic of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reference {
    /// min over mu in [0, 1]: the segment SLERP traverses.
    Segment(Geodesic),
    /// min over the whole closed geodesic (mu = 1 where it first reaches R2).
    Closed(Geodesic),
}

/// How far a rotation is from the reference and where along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// The distance (rad) to the nearest point of the reference.
    pub distance: f64,
    /// mu* - l (ahead > 0). On a closed geodesic mu* is the branch continuous from the previous
    /// sample (mu* = 0 at l = 0), so a winding path that is a turn ahead reads as a turn ahead,
    /// not as a point near SLERP's. None when the reference has no parameter (R1 = R2).
    pub lag: Option<f64>,
}

impl Reference {
    /// The geodesic as a set.
    pub fn geodesic(&self) -> &Geodesic {
        match self {
            Reference::Segment(g) | Reference::Closed(g) => g,
        }
    }

    /// The name the manifest gives it: "segment" or "closed".
    pub fn name(&self) -> &'static str {
        match self {
            Reference::Segment(_) => "segment",
            Reference::Closed(_) => "closed",
        }
    }

    /// The fit of `rotation`, shown at `lambda`; `previous` is the (l, lag) of the sample before
    /// on the same curve, which fixes the branch of mu* on a closed geodesic.
    pub fn closest(
        &self,
        rotation: &Rotation3<f64>,
        lambda: f64,
        previous: Option<(f64, Option<f64>)>,
    ) -> Fit {
        let geodesic = self.geodesic();
        let closest = geodesic.closest(rotation);
        let lag = closest.parameter.map(|mu| match self {
            Reference::Segment(_) => mu - lambda,
            Reference::Closed(g) => {
                let period = TAU / g.length();
                let before = previous
                    .and_then(|(l, lag)| lag.map(|lag| l + lag))
                    .unwrap_or(0.0);
                mu + period * ((before - mu) / period).round() - lambda
            }
        });
        Fit {
            distance: closest.distance,
            lag,
        }
    }
}
