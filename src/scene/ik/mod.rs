//! The inverse-kinematics animation: every chosen solver's descent from the same start, as a
//! timeline of keyframes (one per solver iteration toward a fixed target, or one per sample of a
//! moving target, tracked with warm starts) with geodesic in-between frames, and the manifest of
//! every number drawn. Each file's docs give its formulas.
//!
//! | file | content |
//! |------|---------|
//! | setup.rs | [`IkSetup`], [`Goal`], [`PoseGoal`], [`TargetCircle`], [`ArmLabels`]: what the animation is made from |
//! | run.rs | [`SolverRun`]: one solver's keyframes toward the goal, and its [`RunStatus`] |
//! | timeline.rs | [`IkScene`]: every run on one frame schedule, each frame's [`IkFrame`] |
//! | manifest.rs | [`IkManifest`]: every number drawn, as manifest.json stores it |

mod manifest;
mod run;
mod setup;
mod timeline;

pub use manifest::{
    FinalEntry, FrameEntry, IkManifest, IterationEntry, PoseState, SampleEntry, SolverEntry, TargetPathEntry,
    UrdfEntry, pose_matrix,
};
pub use run::{Keyframe, RunStatus, SolverRun};
pub use setup::{ArmLabels, Goal, IkSetup, MAX_LENGTH, PoseErrors, PoseGoal, TargetCircle};
pub use timeline::{HOLD_FRAMES, IkFrame, IkScene, MAX_FRAMES, SolverFrame};
