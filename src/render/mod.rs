//! The headless wgpu renderer: the only module that touches the GPU.
