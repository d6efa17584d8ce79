//! `jacobian` and its gallery example.

use crate::Result;
use crate::cli::OutputOptions;
use crate::cli::jacobian::{DEFAULT_AXIS, JacobianJob};
use crate::draw::jacobian::JacobianDrawing;
use crate::scene::jacobian::{JacobianParams, JacobianScene};
use nalgebra::{Unit, Vector3};

/// The animation of a `jacobian` job.
pub fn animation(job: &JacobianJob) -> Result<JacobianDrawing> {
    let out = &job.output;
    let scene = JacobianScene::new(job.params.clone(), out.frames)?;
    Ok(JacobianDrawing::new(scene, out.width, out.height))
}

/// The gallery's example, the command's defaults: the lecture's chain 1.0, 0.8, 0.6 from the rest
/// pose, joint 1's angle-axis vector growing along (0, 0.6, 0.8), in `out.frames` frames.
pub fn gallery_example(out: &OutputOptions) -> Result<JacobianDrawing> {
    let chain = crate::chain::Chain::new(&crate::cli::ik::DEFAULT_BONES)?;
    let params = JacobianParams {
        start: chain.rest_configuration(),
        chain,
        joint: 1,
        axis: Unit::new_normalize(Vector3::from(DEFAULT_AXIS)),
    };
    let scene = JacobianScene::new(params, out.frames)?;
    Ok(JacobianDrawing::new(scene, out.width, out.height))
}
