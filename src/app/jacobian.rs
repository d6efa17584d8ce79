//! `jacobian` and its gallery example.

use crate::Result;
use crate::cli::OutputOptions;
use crate::cli::jacobian::{DEFAULT_AXIS, JacobianJob};
use crate::draw::animation::Animation;
use crate::draw::jacobian::JacobianDrawing;
use crate::draw::null_space::NullSpaceDrawing;
use crate::scene::jacobian::{JacobianParams, JacobianScene};
use crate::scene::null_space::NullSpaceScene;
use nalgebra::{Unit, Vector3};

/// The animation of a `jacobian` job: the sweep, or with `--null-space` the self-motion.
pub fn animation(job: &JacobianJob) -> Result<Box<dyn Animation>> {
    let out = &job.output;
    Ok(if job.null_space {
        let scene = NullSpaceScene::new(job.params.clone(), out.frames)?;
        Box::new(NullSpaceDrawing::new(scene, out.width, out.height))
    } else {
        let scene = JacobianScene::new(job.params.clone(), out.frames)?;
        Box::new(JacobianDrawing::new(scene, out.width, out.height))
    })
}

/// The gallery's example, the command's defaults: the lecture's chain 1.0, 0.8, 0.6 from the rest
/// pose, joint 1's angle-axis vector growing along (0, 0.6, 0.8), in `out.frames` frames.
pub fn gallery_example(out: &OutputOptions) -> Result<JacobianDrawing> {
    let scene = JacobianScene::new(gallery_params()?, out.frames)?;
    Ok(JacobianDrawing::new(scene, out.width, out.height))
}

/// The chain 1.0, 0.8, 0.6 from the rest pose, joint 1 along [`DEFAULT_AXIS`].
fn gallery_params() -> Result<JacobianParams> {
    let chain = crate::chain::Chain::new(&crate::cli::ik::DEFAULT_BONES)?;
    Ok(JacobianParams {
        start: chain.rest_configuration(),
        chain,
        joint: 1,
        axis: Unit::new_normalize(Vector3::from(DEFAULT_AXIS)),
    })
}

/// The gallery's self-motion (`jacobian_null_space`): the same chain and joint, from the rest
/// pose bent at joint 1 by 60 degrees about z (a straight chain's null space turns it about its
/// own line only), joint 1 wanted to turn about its default axis.
pub fn gallery_null_space_example(out: &OutputOptions) -> Result<NullSpaceDrawing> {
    let mut params = gallery_params()?;
    params.start.joint_rotations[1] = Vector3::z() * 60f64.to_radians();
    params.start.joint_rotations[2] = Vector3::y() * (-40f64).to_radians();
    let scene = NullSpaceScene::new(params, out.frames)?;
    Ok(NullSpaceDrawing::new(scene, out.width, out.height))
}
