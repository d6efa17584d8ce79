//! The `so3anim` binary run as a user runs it (`env!("CARGO_BIN_EXE_so3anim")`): exit codes,
//! messages for bad input, what each command writes. One test binary, one module per command
//! (or concern); tests/README.md says where a new test goes.

#[path = "../cli_support/mod.rs"]
mod cli_support;

mod compare;
mod errors;
mod fuzz;
mod gimbal;
mod ik;
mod ik_urdf;
mod jacobian;
mod look;
mod mean_and_metrics;
mod player;
mod run;
mod se3;
mod still;
mod video;
