//! Kinematic chains (`chain`, and `bench ik`'s report): forward kinematics, the Jacobians, the IK
//! solvers and their traces, chain files. One test binary, one module per topic; tests/README.md
//! says where a new test goes.

mod ball_fast_path;
mod bench;
mod fast_path;
mod file;
mod fk;
mod fuzz;
mod jacobian;
mod pose_targets;
mod solvers;
mod urdf;
