//! Benchmarks behind `so3anim bench`: each returns a report whose Display is what the command
//! prints; [`run`] runs the one a [`BenchJob`] names. Speed goals are checked here, never in timed
//! unit tests.
//!
//! | file | benchmark |
//! |------|-----------|
//! | [`render`] | the default interp comparison, render-only and end to end, beside the matplotlib peer |
//! | [`ik`] | every IK solver on the ikpy peer's problem |
//! | [`ik_urdf`] | pose IK on a URDF arm beside the ikpy URDF peer |
//! | [`mean`] | Karcher mean and geodesic median of 1,000 rotations |
//! | [`peer`] | running a peer script beside a benchmark and reading its figure |

pub mod ik;
pub mod ik_urdf;
pub mod mean;
pub mod peer;
pub mod render;

use crate::Result;
use crate::cli::{BenchJob, BenchTarget};

/// Runs the benchmark `job` names and prints its report on stdout; a peer given with `--peer`
/// runs beside it from its script in the peers folder.
pub fn run(job: &BenchJob) -> Result<()> {
    match job.what {
        BenchTarget::Render => {
            let peer = job.peer.as_ref().map(|(python, dir)| render::Peer {
                python: python.clone(),
                script: dir.join("peer_matplotlib_interp.py"),
                frames: 30,
            });
            let options = render::RenderBenchOptions {
                frames: job.count,
                width: job.width,
                height: job.height,
                msaa: job.msaa,
                adapter: job.adapter.clone(),
                scratch: job.scratch.clone(),
            };
            let report = render::run(&options, peer.as_ref())?;
            println!("{report}");
        }
        BenchTarget::Mean => println!("{}", mean::run(job.count, 42)?),
        BenchTarget::Ik if let Some(path) = &job.urdf => {
            let arm = crate::chain::urdf::read_urdf_file(path, None, None)?;
            let peer = job.peer.as_ref().map(|(python, dir)| ik::IkPeer {
                python: python.clone(),
                script: dir.join("peer_ikpy_urdf.py"),
            });
            print!(
                "{}",
                ik_urdf::run_with_peer(&arm, path, job.count, 1, peer.as_ref())?
            );
        }
        BenchTarget::Ik => {
            let peer = job.peer.as_ref().map(|(python, dir)| ik::IkPeer {
                python: python.clone(),
                script: dir.join("peer_ikpy.py"),
            });
            print!("{}", ik::run_with_peer(job.count, 1, peer.as_ref())?);
        }
    }
    Ok(())
}
