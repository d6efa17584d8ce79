//! Every mode's scene and drawing without a GPU (`scene`, `draw`): frame states, manifests and
//! the `DrawList` of known frames. One test binary, one module per mode, `support` for what they
//! share; tests/README.md says where a new test goes.

mod gimbal;
mod ik;
mod ik_captions;
mod ik_urdf;
mod interp;
mod interp_views;
mod jacobian;
mod layout;
mod mean;
mod mean_captions;
mod metrics;
mod metrics_captions;
mod null_space;
mod se3;
mod sizes;
mod support;
mod winding_captions;
