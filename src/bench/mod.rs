//! Benchmarks behind `so3anim bench`.

pub mod ik;
