//! `se3` (a motion between two poses, or `--compose`) and their gallery examples.

use crate::Result;
use crate::cli::OutputOptions;
use crate::cli::se3::{Se3Job, Se3Kind, Se3Motion, parse_twist};
use crate::cli::values::parse_pose;
use crate::draw::animation::{Animation, ComposeAnimation, Se3Animation};
use crate::scene::se3::Se3Scene;
use crate::scene::se3_compose::ComposeScene;
use nalgebra::Point3;

/// The animation of an `se3` job.
pub fn animation(job: &Se3Job) -> Box<dyn Animation> {
    let out = &job.output;
    match &job.kind {
        Se3Kind::Motion(m) => Box::new(motion(m, out)),
        Se3Kind::Compose { xi1, xi2, point } => Box::new(ComposeAnimation::new(
            ComposeScene::new(*xi1, *xi2, *point, out.frames),
            out.width,
            out.height,
        )),
    }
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

/// The gallery's twists of the composition: xi1 a quarter turn about z and a step along x, xi2 a
/// quarter turn about x and a step along x; p = (0.6, 0.3, 0.2).
pub const GALLERY_COMPOSE: [&str; 2] = ["0,0,1.5708,1,0,0", "1.5708,0,0,0.6,0,0"];

/// The gallery's motion example in `out.frames` frames.
pub fn gallery_example(out: &OutputOptions) -> Result<Se3Animation> {
    let m = Se3Motion {
        from: parse_pose(GALLERY_FROM, false)?,
        to: parse_pose(GALLERY_TO, false)?,
        from_text: GALLERY_FROM.into(),
        to_text: GALLERY_TO.into(),
    };
    Ok(motion(&m, out))
}

/// The gallery's composition example (`se3_compose`) in `out.frames` frames.
pub fn gallery_compose_example(out: &OutputOptions) -> Result<ComposeAnimation> {
    let [a, b] = GALLERY_COMPOSE;
    let scene = ComposeScene::new(
        parse_twist(a)?,
        parse_twist(b)?,
        Point3::from(crate::cli::se3::DEFAULT_POINT),
        out.frames,
    );
    Ok(ComposeAnimation::new(scene, out.width, out.height))
}
