//! Kinematic chains, forward kinematics, Jacobians and IK solvers with traces.
