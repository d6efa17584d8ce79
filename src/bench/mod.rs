//! Benchmarks behind so3anim bench

pub mod mean;
pub mod render;
