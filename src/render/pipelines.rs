//! Shader modules, bind group layouts and the render pipelines, created once per renderer.

use super::device::{COLOR_FORMAT, DEPTH_FORMAT};
use super::gpu::{MeshInstanceGpu, OverlayUniform, OverlayVertex, SCENE_UNIFORM_STRIDE, TubePointGpu};
use super::meshes::{MeshVertex, TubeVertex};
use std::num::NonZeroU64;

/// The WGSL of the lit 3D pass.
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");
/// The WGSL of the 2D overlay.
pub const OVERLAY_WGSL: &str = include_str!("../../shaders/overlay.wgsl");

/// Every pipeline and layout the renderer draws with.
pub struct Pipelines {
    pub scene_layout: wgpu::BindGroupLayout,
    pub overlay_layout: wgpu::BindGroupLayout,
    /// Indexed by `2 * translucent + mirrored`.
    pub mesh: [wgpu::RenderPipeline; 4],
    /// Indexed by `translucent`.
    pub tube: [wgpu::RenderPipeline; 2],
    pub overlay_solid: wgpu::RenderPipeline,
    pub overlay_text: wgpu::RenderPipeline,
}

const MESH_VERTEX: [wgpu::VertexAttribute; 2] = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
const MESH_INSTANCE: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4];
const TUBE_VERTEX: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x3];
const TUBE_A: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![1 => Float32x4, 2 => Float32x4, 3 => Float32x4, 4 => Float32x4];
const TUBE_B: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![5 => Float32x4, 6 => Float32x4, 7 => Float32x4, 8 => Float32x4];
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
    /// Compiles the shaders and builds every pipeline for `samples`-fold MSAA.
    pub fn new(device: &wgpu::Device, samples: u32) -> Pipelines {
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
        let mesh_buffers = [
            layout::<MeshVertex>(wgpu::VertexStepMode::Vertex, &MESH_VERTEX),
            layout::<MeshInstanceGpu>(wgpu::VertexStepMode::Instance, &MESH_INSTANCE),
        ];
        let tube_buffers = [
            layout::<TubeVertex>(wgpu::VertexStepMode::Vertex, &TUBE_VERTEX),
            layout::<TubePointGpu>(wgpu::VertexStepMode::Instance, &TUBE_A),
            layout::<TubePointGpu>(wgpu::VertexStepMode::Instance, &TUBE_B),
        ];
        let overlay_buffers = [layout::<OverlayVertex>(
            wgpu::VertexStepMode::Vertex,
            &OVERLAY_VERTEX,
        )];
        let lit = |label, vertex_entry, buffers, translucent: bool, mirrored: bool| {
            let v = Variant {
                label,
                module: &scene_module,
                vertex_entry,
                fragment_entry: "fs_lit",
                buffers,
                layout: &scene_pl,
                blend: translucent,
                depth_write: !translucent,
                depth_compare: wgpu::CompareFunction::Less,
                cull: Some(wgpu::Face::Back),
                front_face: if mirrored {
                    wgpu::FrontFace::Cw
                } else {
                    wgpu::FrontFace::Ccw
                },
            };
            pipeline(device, v, samples)
        };
        let flat = |label, fragment_entry, text: bool| {
            let v = Variant {
                label,
                module: &overlay_module,
                vertex_entry: "vs_overlay",
                fragment_entry,
                buffers: &overlay_buffers,
                layout: &overlay_pl,
                blend: true,
                depth_write: !text,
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
            mesh: [
                lit("mesh opaque", "vs_mesh", &mesh_buffers, false, false),
                lit("mesh opaque mirrored", "vs_mesh", &mesh_buffers, false, true),
                lit("mesh translucent", "vs_mesh", &mesh_buffers, true, false),
                lit("mesh translucent mirrored", "vs_mesh", &mesh_buffers, true, true),
            ],
            tube: [
                lit("tube opaque", "vs_tube", &tube_buffers, false, false),
                lit("tube translucent", "vs_tube", &tube_buffers, true, false),
            ],
            overlay_solid: flat("overlay solid", "fs_solid", false),
            overlay_text: flat("overlay text", "fs_text", true),
            scene_layout,
            overlay_layout,
        }
    }
}
