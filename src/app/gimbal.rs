//! `gimbal` and its gallery example.

use crate::cli::OutputOptions;
use crate::cli::gimbal::GimbalJob;
use crate::draw::animation::GimbalAnimation;
use crate::scene::gimbal::{EulerEnd, GimbalScene};

/// The animation of a `gimbal` job.
pub fn animation(job: &GimbalJob) -> GimbalAnimation {
    let out = &job.output;
    let scene = GimbalScene::new(job.from.clone(), job.to.clone(), out.frames);
    GimbalAnimation::new(scene, out.width, out.height)
}

/// The gallery's example in `out.frames` frames: from (0, 0, 90) through the lecture's
/// (45, 90, 45), at gimbal lock, which falls on frame k = ceil((n - 1) / 2) exactly. The end is
/// (90, 180, 0) scaled by (n - 1) / (2 k) so that frame k is the middle of the angles: for an odd
/// frame count n it is (90, 180, 0), for the default 90 frames (89, 178, 1). One frame shows the
/// lock itself.
pub fn gallery_example(out: &OutputOptions) -> GimbalAnimation {
    let n = out.frames.max(1);
    let k = (n - 1).div_ceil(2);
    let (from, to) = if k == 0 {
        ([45.0, 90.0, 45.0], [45.0, 90.0, 45.0])
    } else {
        // l_k = k / (n - 1); e(l) = from + l (to - from) = (45, 90, 45) at l_k.
        let stretch = (n - 1) as f64 / k as f64;
        (
            [0.0, 0.0, 90.0],
            [45.0 * stretch, 90.0 * stretch, 90.0 - 45.0 * stretch],
        )
    };
    let scene = GimbalScene::new(EulerEnd::typed(from), EulerEnd::typed(to), n);
    GimbalAnimation::new(scene, out.width, out.height)
}
