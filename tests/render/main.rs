//! The pixel pipeline below the drawings (`render`, `output::png`, `output::contact_sheet`): the
//! WGSL shaders (naga, no GPU), `DrawList`s rendered on a real adapter (lavapipe without a GPU),
//! and frames and contact sheets written to files. One test binary; tests/README.md says where a
//! new test goes.

mod frames;
mod renderer;
mod shaders;
