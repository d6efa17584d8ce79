//! Shader modules, bind group layouts and the render pipelines, created once per renderer.

use super::device::{Antialiasing, COLOR_FORMAT, DEPTH_FORMAT};
use super::gpu::{LitVertex, OverlayUniform, OverlayVertex, SCENE_UNIFORM_STRIDE};
use std::num::NonZeroU64;

/// The WGSL of the lit 3D pass.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");
/// The WGSL of the 2D overlay.
pub const OVERLAY_WGSL: &str = include_str!("../../shaders/overlay.wgsl");

/// Every pipeline and layout the renderer draws with.
pub struct Pipelines {
    pub scene_layout: wgpu::BindGroupLayout,
    pub overlay_layout: wgpu::BindGroupLayout,
    /// The lit 3D geometry, indexed by `translucent`, at the 3D views' samples.
    pub lit: [wgpu::RenderPipeline; 2],
    /// The scene backgrounds (solid quads, depth written), at the 3D views' samples.
    pub background: wgpu::RenderPipeline,
    /// The overlay, at the frame's samples.
    pub overlay_solid: wgpu::RenderPipeline,
    pub overlay_stroke: wgpu::RenderPipeline,
    pub overlay_text: wgpu::RenderPipeline,
}

const LIT_VERTEX: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
const OVERLAY_VERTEX: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32, 3 => Float32x4];

fn layout<'a, T>(
    step_mode: wgpu::VertexStepMode,
    attributes: &'a [wgpu::VertexAttribute],
) -> Option<wgpu::VertexBufferLayout<'a>> {
    Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<T>() as u64,
        step_mode,
        attributes,
    })
}

/// How one pipeline differs from the others.
struct Variant<'a> {
    label: &'a str,
    module: &'a wgpu::ShaderModule,
    vertex_entry: &'a str,
    fragment_entry: &'a str,
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    layout: &'a wgpu::PipelineLayout,
    blend: bool,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    cull: Option<wgpu::Face>,
    front_face: wgpu::FrontFace,
}

fn pipeline(device: &wgpu::Device, v: Variant, samples: u32) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(v.label),
        layout: Some(v.layout),
        vertex: wgpu::VertexState {
            module: v.module,
            entry_point: Some(v.vertex_entry),
            compilation_options: Default::default(),
            buffers: v.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: v.front_face,
            cull_mode: v.cull,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(v.depth_write),
            depth_compare: Some(v.depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module: v.module,
            entry_point: Some(v.fragment_entry),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: v.blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

impl Pipelines {
    /// Compiles the shaders and builds every pipeline for the antialiasing `aa`: the 3D views'
    /// pipelines at [`Antialiasing::view_samples`], the overlay's at [`Antialiasing::frame_samples`].
    pub fn new(device: &wgpu::Device, aa: Antialiasing) -> Pipelines {
        let (view_samples, frame_samples) = (aa.view_samples(), aa.frame_samples());
        let scene_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let overlay_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("overlay.wgsl"),
            source: wgpu::ShaderSource::Wgsl(OVERLAY_WGSL.into()),
        });
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene uniform"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: NonZeroU64::new(SCENE_UNIFORM_STRIDE),
                },
                count: None,
            }],
        });
        let overlay_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("overlay"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: NonZeroU64::new(std::mem::size_of::<OverlayUniform>() as u64),
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
            ],
        });
        let scene_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&scene_layout)],
            immediate_size: 0,
        });
        let overlay_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("overlay"),
            bind_group_layouts: &[Some(&overlay_layout)],
            immediate_size: 0,
        });
        let lit_buffers = [layout::<LitVertex>(wgpu::VertexStepMode::Vertex, &LIT_VERTEX)];
        let overlay_buffers = [layout::<OverlayVertex>(
            wgpu::VertexStepMode::Vertex,
            &OVERLAY_VERTEX,
        )];
        let lit = |label, translucent: bool| {
            let v = Variant {
                label,
                module: &scene_module,
                vertex_entry: "vs_lit",
                fragment_entry: "fs_lit",
                buffers: &lit_buffers,
                layout: &scene_pl,
                blend: translucent,
                depth_write: !translucent,
                depth_compare: wgpu::CompareFunction::Less,
                cull: Some(wgpu::Face::Back),
                front_face: wgpu::FrontFace::Ccw,
            };
            pipeline(device, v, view_samples)
        };
        let flat = |label, fragment_entry: &str, text: bool, samples: u32| {
            let v = Variant {
                label,
                module: &overlay_module,
                vertex_entry: "vs_overlay",
                fragment_entry,
                buffers: &overlay_buffers,
                layout: &overlay_pl,
                blend: true,
                // Text writes its depth too (in front of every scene) so that the edge pass
                // leaves the pixels under labels alone; nothing is drawn after it.
                depth_write: true,
                depth_compare: if text {
                    wgpu::CompareFunction::Always
                } else {
                    wgpu::CompareFunction::Less
                },
                cull: None,
                front_face: wgpu::FrontFace::Ccw,
            };
            pipeline(device, v, samples)
        };
        Pipelines {
            lit: [lit("lit opaque", false), lit("lit translucent", true)],
            background: flat("scene background", "fs_solid", false, view_samples),
            overlay_solid: flat("overlay solid", "fs_solid", false, frame_samples),
            overlay_stroke: flat("overlay stroke", "fs_stroke", false, frame_samples),
            overlay_text: flat("overlay text", "fs_text", true, frame_samples),
            scene_layout,
            overlay_layout,
        }
    }
}
