//! The plain-old-data structs uploaded to the GPU, each kept in sync with its WGSL twin.

use bytemuck::{Pod, Zeroable};

/// Byte stride between the per-scene uniform blocks (the largest uniform offset alignment
/// WebGPU allows, so any adapter accepts it as a dynamic offset).
pub const SCENE_UNIFORM_STRIDE: u64 = 256;

/// Per-scene camera and light. Keep in sync with `SceneUniform` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SceneUniform {
    /// Projection * view, column-major; maps world points to clip space (depth in [0, 1]).
    pub view_proj: [[f32; 4]; 4],
    /// The camera position (w unused).
    pub eye: [f32; 4],
    /// Unit direction towards the key light, world space (w unused).
    pub key_dir: [f32; 4],
    /// Pads the block to [`SCENE_UNIFORM_STRIDE`] bytes.
    pub pad: [[f32; 4]; 10],
}

/// A vertex of the lit 3D geometry, built on the CPU (placed meshes and swept tubes): world position, outward normal, linear colour
/// with straight alpha. Keep in sync with `VertexLit` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LitVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub color: [f32; 4],
}

/// A 2D vertex in pixels: `uv` is the atlas texel (text only), `z` the depth that keeps the
/// painter's order, `color` linear with straight alpha. Keep in sync with `VertexOverlay` in
/// shaders/overlay.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct OverlayVertex {
    pub pos: [f32; 2],
    pub uv: [f32; 2],
    pub z: f32,
    pub color: [f32; 4],
}

/// The overlay's uniform: the frame's size in pixels; a pixel p lands at NDC
/// x = 2 p.x / size.x - 1, y = 1 - 2 p.y / size.y. `pad` fills the block to 16 bytes. Keep in sync
/// with `OverlayUniform` in shaders/overlay.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct OverlayUniform {
    pub target_size: [f32; 2],
    pub pad: [f32; 2],
}

/// sRGB-encoded channel value -> linear light (IEC 61966-2-1).
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// An sRGB colour with straight alpha -> linear colour with the same alpha.
pub fn linear_color(c: [f32; 4]) -> [f32; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3].clamp(0.0, 1.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_match_the_shaders() {
        assert_eq!(std::mem::size_of::<SceneUniform>() as u64, SCENE_UNIFORM_STRIDE);
        assert_eq!(std::mem::size_of::<LitVertex>(), 40);
        assert_eq!(std::mem::size_of::<OverlayVertex>(), 36);
    }

    #[test]
    fn srgb_decoding_matches_the_standard() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.21404).abs() < 1e-4);
        assert!((srgb_to_linear(0.04) - 0.04 / 12.92).abs() < 1e-7);
    }
}
