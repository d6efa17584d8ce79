//! # so3anim
//!
//! A headless animation generator for the mathematics of rotations and kinematic chains:
//! interpolation on SO(3), inverse kinematics, rotation averaging, drawn offscreen with wgpu
//! and written as PNG frame sequences with a `manifest.json` of every number drawn.
//!
//! Data flows one way; each module imports only from the ones listed before it, with no
//! exception (the binary, `main.rs`, runs a [`cli::Task`] through [`app::run`] or
//! [`bench::run`]):
//!
//! | module     | role |
//! |------------|------|
//! | [`error`]  | the error type and its exit codes (2 bad input / environment, 1 check failed) |
//! | [`so3`]    | rotations: hat/vee, exp/log, Euler angles, quaternions, projection, interpolation, metrics, averaging |
//! | [`se3`]    | twists and rigid transforms |
//! | [`chain`]  | kinematic chains, forward kinematics, Jacobians, IK solvers with traces |
//! | [`scene`]  | what an animation is: parameters -> sequence of frame states + manifest |
//! | [`draw`]   | frame state -> [`draw::DrawList`] (plain data: meshes, tubes, labels, plots); every mode as an [`draw::animation::Animation`]; no GPU |
//! | [`render`] | headless wgpu device, pipelines, offscreen targets, readback: the only GPU code |
//! | [`output`] | an animation written into its folder ([`output::writer::AnimationWriter`], frame sinks, manifest last), PNG, contact sheet, image comparison |
//! | [`cli`]    | command-line arguments -> validated tasks (plain data) |
//! | [`app`]    | the recipes: a validated job -> an animation, written by the output's writer |
//! | [`bench`](mod@bench) | benchmarks behind `so3anim bench`: the pipelines, timed |
//!
//! Conventions: right-handed frames, axis colours x red, y green, z blue; Euler angles are
//! R = Rx(alpha) Ry(beta) Rz(gamma) (intrinsic X-Y-Z); angle-axis vectors in radians;
//! quaternions (w, x, y, z); matrices in files row-major.

pub mod app;
pub mod bench;
pub mod chain;
pub mod cli;
pub mod draw;
pub mod error;
pub mod output;
pub mod render;
pub mod scene;
pub mod se3;
pub mod so3;

pub use error::{Error, Result};
