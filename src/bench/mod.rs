//! Benchmarks behind `so3anim bench`: each returns a report whose Display is what the command
//! prints. Speed goals are checked here, never in timed unit tests.
//!
//! | file | benchmark |
//! |------|-----------|
//! | [`render`] | the default interp comparison, render-only and end to end, beside the matplotlib peer |
//! | [`ik`] | every IK solver on the ikpy peer's problem |
//! | [`mean`] | Karcher mean and geodesic median of 1,000 rotations |
//! | [`peer`] | running a peer script beside a benchmark and reading its figure |

pub mod ik;
pub mod mean;
pub mod peer;
pub mod render;
