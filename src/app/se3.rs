//! `se3` and its gallery example.

use crate::Result;
use crate::cli::OutputOptions;
use crate::cli::se3::{Se3Job, Se3Motion};
use crate::cli::values::parse_pose;
use crate::draw::animation::Se3Animation;
use crate::scene::se3::Se3Scene;

/// The animation of an `se3` job.
pub fn animation(job: &Se3Job) -> Se3Animation {
    motion(&job.motion, &job.output)
}

fn motion(m: &Se3Motion, out: &OutputOptions) -> Se3Animation {
    let scene = Se3Scene::new(m.from, m.to, m.from_text.clone(), m.to_text.clone(), out.frames);
    Se3Animation::new(scene, out.width, out.height)
}

/// The gallery's poses: from the identity to 150 deg about z with the origin moved
/// (1, 0.6, 0.8): a screw of pitch 0.31 per radian about a vertical axis through (0.42, 0.43, 0),
/// so the screw's origin climbs a helix while the lecture's runs straight.
pub const GALLERY_FROM: &str = "rotvec:0,0,0@0,0,0";
/// See [`GALLERY_FROM`].
pub const GALLERY_TO: &str = "axis-angle:0,0,1,150@1,0.6,0.8";

/// The gallery's example in `out.frames` frames.
pub fn gallery_example(out: &OutputOptions) -> Result<Se3Animation> {
    let m = Se3Motion {
        from: parse_pose(GALLERY_FROM, false)?,
        to: parse_pose(GALLERY_TO, false)?,
        from_text: GALLERY_FROM.into(),
        to_text: GALLERY_TO.into(),
    };
    Ok(motion(&m, out))
}
