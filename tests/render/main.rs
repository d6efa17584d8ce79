//! The pixel pipeline below the drawings (`render`, `output::png`, `output::contact_sheet`,
//! `output::writer`): the WGSL shaders (naga, no GPU), `DrawList`s rendered on a real adapter
//! (lavapipe without a GPU), frames and contact sheets written to files, and the animation writer
//! feeding its frame sinks. One test binary; tests/README.md says where a
//! new test goes.

mod frames;
mod renderer;
mod shaders;
