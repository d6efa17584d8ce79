//! The headless wgpu renderer: the only module that touches the GPU.
//!
//! A [`Renderer`] is long-lived: the device, pipelines, unit meshes, glyph atlas and buffers are
//! made once and reused (buffers grow when a frame needs more); each frame only rebuilds its
//! [`prepare::FramePlan`] from the [`DrawList`] and uploads it. One render pass draws
//! everything: each scene's background, then per scene (own viewport, scissor, camera and depth
//! slice) one draw of the opaque meshes and tubes and one of the translucent ones, back to front
//! without depth writes, then the 2D overlay (rects and lines, then text): about a dozen draw
//! calls for a five-panel frame. The multisampled colour target (sRGB) is resolved and copied into a staging
//! buffer with rows padded to 256 bytes, then read back.
//!
//! With [`Antialiasing::Edges`] (the default on CPU rasterisers) the frame is drawn the same way
//! with one sample, its depth is read back with it, and the edge pass ([`edges`]) then gives, on
//! the CPU, every pixel a visible 3D edge cuts the colour 4x MSAA would give it. (Done on the GPU
//! instead, the pass must read the finished views mid-frame, and lavapipe's queue thread then
//! waits for its raster threads each frame: 30 instead of 49 fps end to end.)
//!
//! | file | content |
//! |------|---------|
//! | [`device`] | adapter choice, antialiasing, device creation |
//! | [`edges`] | the 3D edges that show, and the edge pass that antialiases them (GPAA) |
//! | [`meshes`] | unit meshes, placed on the CPU into world-space vertices |
//! | [`tubes`] | thick 3D polylines -> swept circles or camera-facing ribbons, round caps |
//! | [`overlay`] | 2D rects, round-capped polylines and glyph quads as triangles |
//! | [`text_atlas`] | glyphs rasterised with ab_glyph into a cached atlas |
//! | [`prepare`] | DrawList -> frame plan (uploads + draw calls), depth layout |
//! | [`gpu`] | the structs shared with the WGSL shaders |
//! | [`pipelines`] | shader modules and pipelines |
//! | [`readback`] | staging ring and padded-row readback |

pub mod device;
pub mod edges;
pub mod gpu;
pub mod meshes;
pub mod overlay;
pub mod pipelines;
pub mod prepare;
pub mod readback;
pub mod text_atlas;
pub mod tubes;

use crate::Error;
use crate::draw::DrawList;
pub use device::Antialiasing;
use gpu::SCENE_UNIFORM_STRIDE;
use meshes::MeshPool;
use pipelines::Pipelines;
use prepare::FramePlan;
use readback::Targets;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use text_atlas::GlyphAtlas;

/// How to open the renderer.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RendererOptions {
    /// A case-insensitive substring of the adapter's name; when `None` the environment variable
    /// `SO3ANIM_ADAPTER` is read, and when that is unset the preferred adapter is used.
    pub adapter: Option<String>,
    /// MSAA samples of the whole frame: `Some(1)` none, `Some(4)` the whole frame 4x; `None` = the
    /// adapter's default: the whole frame 4x on a GPU, the edge pass (the 3D edges at 4x-MSAA
    /// coverage, one sample) on a CPU rasteriser ([`Antialiasing`], [`device::antialiasing`]).
    pub msaa: Option<u32>,
}

/// Which adapter renders, in words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: String,
    pub driver: String,
    pub driver_info: String,
}

impl std::fmt::Display for AdapterSummary {
    /// "name (backend, driver driver_info)", as reports and golden-image records print it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({}, {} {})",
            self.name, self.backend, self.driver, self.driver_info
        )
    }
}

/// Where one frame's time went in [`Renderer::render_timed`], each stage run alone (nothing
/// overlaps, unlike [`Renderer::render_sequence`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// DrawList -> frame plan on the CPU: meshes placed, tubes swept, glyphs laid out as vertices.
    pub prepare: Duration,
    /// Glyph atlas and vertex buffer writes, command encoding and submission.
    pub upload: Duration,
    /// Waiting for the GPU: the render pass (clear, draws, MSAA resolve) and the copy of the image
    /// into its staging buffer.
    pub raster: Duration,
    /// Mapping the staging buffer and copying its rows into an image.
    pub readback: Duration,
}

/// Frames in flight at most in [`Renderer::render_sequence`]: the size of the staging ring.
pub const STAGING_RING: usize = 3;

/// A buffer that is recreated, twice as large, when the data outgrows it.
struct GrowBuffer {
    buffer: wgpu::Buffer,
    usage: wgpu::BufferUsages,
    label: &'static str,
}

impl GrowBuffer {
    fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages, size: u64) -> GrowBuffer {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage,
            mapped_at_creation: false,
        });
        GrowBuffer { buffer, usage, label }
    }

    /// Uploads `data`; true when the buffer had to be replaced (bind groups must follow).
    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) -> bool {
        let need = data.len() as u64;
        let grown = need > self.buffer.size();
        if grown {
            let size = need.next_power_of_two().max(256);
            self.buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            });
        }
        if !data.is_empty() {
            queue.write_buffer(&self.buffer, 0, data);
        }
        grown
    }
}

/// The headless renderer. Create one and reuse it for every frame.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    summary: AdapterSummary,
    aa: Antialiasing,
    max_size: u32,
    errors: Arc<Mutex<Vec<String>>>,
    pipelines: Pipelines,
    pool: MeshPool,
    lit_vertices: GrowBuffer,
    lit_indices: GrowBuffer,
    solid: GrowBuffer,
    text: GrowBuffer,
    scene_uniforms: GrowBuffer,
    scene_bind_group: wgpu::BindGroup,
    overlay_uniform: wgpu::Buffer,
    atlas: GlyphAtlas,
    atlas_texture: wgpu::Texture,
    overlay_bind_group: wgpu::BindGroup,
    targets: Option<Targets>,
    plan: FramePlan,
    /// The visible 3D edges of the frame in each staging slot, for the edge pass when it is read
    /// back ([`Antialiasing::Edges`]).
    slot_edges: Vec<Vec<edges::ScreenEdge>>,
}

fn scene_bind_group(device: &wgpu::Device, p: &Pipelines, buffer: &wgpu::Buffer) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("scene uniform"),
        layout: &p.scene_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: 0,
                size: wgpu::BufferSize::new(SCENE_UNIFORM_STRIDE),
            }),
        }],
    })
}

fn atlas_texture(device: &wgpu::Device, size: [u32; 2]) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("glyph atlas"),
        size: wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::R8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    })
}

fn overlay_bind_group(
    device: &wgpu::Device,
    p: &Pipelines,
    uniform: &wgpu::Buffer,
    atlas: &wgpu::Texture,
) -> wgpu::BindGroup {
    let view = atlas.create_view(&Default::default());
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("overlay"),
        layout: &p.overlay_layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&view),
            },
        ],
    })
}

/// Begins a render pass into `view` (resolved into `resolve` with MSAA, the samples then
/// discarded), loading or clearing the colour, with the depth buffer `depth` cleared, and kept
/// after the pass when `keep_depth` (for the edge pass).
fn begin_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    resolve: Option<&wgpu::TextureView>,
    load: wgpu::LoadOp<wgpu::Color>,
    depth: &wgpu::TextureView,
    keep_depth: bool,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("frame"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: resolve,
            ops: wgpu::Operations {
                load,
                store: if resolve.is_some() {
                    wgpu::StoreOp::Discard
                } else {
                    wgpu::StoreOp::Store
                },
            },
        })],
        depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
            view: depth,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(1.0),
                store: if keep_depth {
                    wgpu::StoreOp::Store
                } else {
                    wgpu::StoreOp::Discard
                },
            }),
            stencil_ops: None,
        }),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

impl Renderer {
    /// Opens the adapter chosen by `opts` (see [`device::choose_adapter`]), its device, and builds
    /// every pipeline and unit mesh. No adapter -> [`Error::Environment`] naming what to install.
    pub fn new(opts: &RendererOptions) -> crate::Result<Renderer> {
        let filter = device::adapter_filter(opts.adapter.as_deref());
        let adapter = device::choose_adapter(filter.as_deref())?;
        let aa = device::antialiasing(&adapter, opts.msaa)?;
        let summary = device::summary(&adapter.get_info());
        let (device, queue) = device::open_device(&adapter)?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let max_size = device.limits().max_texture_dimension_2d;
        let pipelines = Pipelines::new(&device, aa);
        let pool = MeshPool::build();
        let vertex = wgpu::BufferUsages::VERTEX;
        let scene_uniforms = GrowBuffer::new(
            &device,
            "scene uniforms",
            wgpu::BufferUsages::UNIFORM,
            8 * SCENE_UNIFORM_STRIDE,
        );
        let scene_bind_group = scene_bind_group(&device, &pipelines, &scene_uniforms.buffer);
        let uniform = |label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: std::mem::size_of::<gpu::OverlayUniform>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let overlay_uniform = uniform("overlay uniform");
        let atlas = GlyphAtlas::new(max_size.min(8192));
        let atlas_tex = atlas_texture(&device, atlas.size());
        let overlay_bind_group = overlay_bind_group(&device, &pipelines, &overlay_uniform, &atlas_tex);
        Ok(Renderer {
            lit_vertices: GrowBuffer::new(&device, "lit vertices", vertex, 1 << 22),
            lit_indices: GrowBuffer::new(&device, "lit indices", wgpu::BufferUsages::INDEX, 1 << 21),
            solid: GrowBuffer::new(&device, "overlay solids", vertex, 1 << 18),
            text: GrowBuffer::new(&device, "overlay text", vertex, 1 << 16),
            device,
            queue,
            summary,
            aa,
            max_size,
            errors,
            pipelines,
            pool,
            scene_uniforms,
            scene_bind_group,
            overlay_uniform,
            atlas,
            atlas_texture: atlas_tex,
            overlay_bind_group,
            targets: None,
            slot_edges: vec![Vec::new(); STAGING_RING],
            plan: FramePlan::default(),
        })
    }

    /// The adapter in use.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.summary
    }

    /// The MSAA samples of the 3D views (1 = none); the overlay may have fewer, see
    /// [`Renderer::antialiasing_mode`].
    pub fn msaa(&self) -> u32 {
        self.aa.view_samples()
    }

    /// The antialiasing in use.
    pub fn antialiasing_mode(&self) -> Antialiasing {
        self.aa
    }

    /// The largest image width or height the adapter renders.
    pub fn max_image_size(&self) -> u32 {
        self.max_size
    }

    /// The antialiasing in use, in words: "none (MSAA x1)", "MSAA x4, whole frame" or "3D edges
    /// at 4x MSAA coverage (1 sample + edge pass), overlay x1".
    pub fn antialiasing(&self) -> String {
        match self.aa {
            Antialiasing::None => "none (MSAA x1)".to_string(),
            Antialiasing::Frame(n) => format!("MSAA x{n}, whole frame"),
            Antialiasing::Edges => {
                "3D edges at 4x MSAA coverage (1 sample + edge pass), overlay x1".to_string()
            }
        }
    }

    /// Renders one frame and reads it back.
    pub fn render(&mut self, list: &DrawList) -> crate::Result<image::RgbaImage> {
        let index = self.submit(list, 0)?;
        self.read(0, index)
    }

    /// [`Renderer::render`], timing each stage on its own: the frame is prepared, uploaded and
    /// submitted, waited for, then read back, one after the other.
    pub fn render_timed(&mut self, list: &DrawList) -> crate::Result<(image::RgbaImage, StageTimes)> {
        let start = Instant::now();
        let (index, prepare) = self.submit_measured(list, 0)?;
        let submitted = Instant::now();
        self.wait(index)?;
        let rastered = Instant::now();
        let image = self.read_staging(0)?;
        let times = StageTimes {
            prepare,
            upload: submitted.duration_since(start).saturating_sub(prepare),
            raster: rastered.duration_since(submitted),
            readback: rastered.elapsed(),
        };
        Ok((image, times))
    }

    /// Renders frames `0..n`, overlapping GPU work, readback and the sink (which does PNG
    /// encoding on other threads): a small ring of staging buffers ([`STAGING_RING`]). Frame
    /// k + 1 is prepared and submitted while frame k renders; frames reach `sink` in order.
    /// With a sink that drops its images this measures render-only throughput.
    ///
    /// When `make` or `sink` fails, the frames still in flight are read back and dropped before
    /// the error returns, so that no staging buffer stays mapped and the renderer can draw the
    /// next animation.
    pub fn render_sequence(
        &mut self,
        n: usize,
        make: impl FnMut(usize) -> crate::Result<DrawList>,
        sink: impl FnMut(usize, image::RgbaImage) -> crate::Result<()>,
    ) -> crate::Result<()> {
        let mut in_flight = VecDeque::new();
        let result = self.pipeline_frames(n, make, sink, &mut in_flight);
        if result.is_err() {
            while let Some((_, slot, index)) = in_flight.pop_front() {
                let _ = self.read(slot, index);
            }
        }
        result
    }

    /// The loop of [`Renderer::render_sequence`]; `in_flight` holds (frame, staging slot,
    /// submission) of the frames submitted and not yet read back.
    fn pipeline_frames(
        &mut self,
        n: usize,
        mut make: impl FnMut(usize) -> crate::Result<DrawList>,
        mut sink: impl FnMut(usize, image::RgbaImage) -> crate::Result<()>,
        in_flight: &mut VecDeque<(usize, usize, wgpu::SubmissionIndex)>,
    ) -> crate::Result<()> {
        for k in 0..n {
            let list = make(k)?;
            // A new image size replaces the targets and their staging ring: finish the frames
            // still in flight in the old ones first.
            if self
                .targets
                .as_ref()
                .is_some_and(|t| t.size() != [list.width, list.height])
            {
                while let Some((frame, slot, index)) = in_flight.pop_front() {
                    let image = self.read(slot, index)?;
                    sink(frame, image)?;
                }
            }
            // The slot of frame k is free: the frame that used it last was read back already.
            let slot = k % STAGING_RING;
            let index = self.submit(&list, slot)?;
            in_flight.push_back((k, slot, index));
            while in_flight.len() >= STAGING_RING - 1 {
                let Some((frame, slot, index)) = in_flight.pop_front() else {
                    break;
                };
                let image = self.read(slot, index)?;
                sink(frame, image)?;
            }
        }
        while let Some((frame, slot, index)) = in_flight.pop_front() {
            let image = self.read(slot, index)?;
            sink(frame, image)?;
        }
        Ok(())
    }

    fn take_errors(&self) -> crate::Result<()> {
        let mut errors = self
            .errors
            .lock()
            .map_err(|_| Error::env("the GPU error log was poisoned"))?;
        if errors.is_empty() {
            return Ok(());
        }
        let text = errors.join("; ");
        errors.clear();
        Err(Error::env(format!("the GPU reported an error: {text}")))
    }

    /// Builds, uploads, encodes and submits one frame whose pixels go to staging slot `slot`.
    fn submit(&mut self, list: &DrawList, slot: usize) -> crate::Result<wgpu::SubmissionIndex> {
        self.submit_measured(list, slot).map(|(index, _)| index)
    }

    /// [`Renderer::submit`], also returning how long building the frame plan took.
    fn submit_measured(
        &mut self,
        list: &DrawList,
        slot: usize,
    ) -> crate::Result<(wgpu::SubmissionIndex, Duration)> {
        let (w, h) = (list.width, list.height);
        if w == 0 || h == 0 || w > self.max_size || h > self.max_size {
            return Err(Error::input(format!(
                "the image size {w}x{h} is not renderable: width and height must lie in 1..={} on {}",
                self.max_size, self.summary.name
            )));
        }
        if self.targets.as_ref().is_none_or(|t| t.size() != [w, h]) {
            let samples = self.aa.frame_samples();
            let reads_depth = self.aa == Antialiasing::Edges;
            self.targets = Some(Targets::new(
                &self.device,
                w,
                h,
                samples,
                STAGING_RING,
                reads_depth,
            ));
        }
        let mut plan = std::mem::take(&mut self.plan);
        plan.antialias_edges = self.aa == Antialiasing::Edges;
        let start = Instant::now();
        let built = plan.build(list, &self.pool, &mut self.atlas);
        let prepare = start.elapsed();
        let result = built.and_then(|()| self.encode(&plan, slot));
        // The edges go with the frame to its staging slot, for the edge pass at readback.
        std::mem::swap(&mut self.slot_edges[slot], &mut plan.edges.list);
        self.plan = plan;
        result.map(|index| (index, prepare))
    }

    fn sync_atlas(&mut self) {
        let size = self.atlas.size();
        let tex_size = [self.atlas_texture.width(), self.atlas_texture.height()];
        let rows = if size != tex_size {
            self.atlas_texture = atlas_texture(&self.device, size);
            self.overlay_bind_group = overlay_bind_group(
                &self.device,
                &self.pipelines,
                &self.overlay_uniform,
                &self.atlas_texture,
            );
            self.atlas.take_dirty_rows();
            Some((0, size[1]))
        } else {
            self.atlas.take_dirty_rows()
        };
        if let Some((y0, y1)) = rows {
            let start = (y0 * size[0]) as usize;
            let end = (y1 * size[0]) as usize;
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &self.atlas_texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x: 0, y: y0, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                &self.atlas.pixels()[start..end],
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(size[0]),
                    rows_per_image: Some(y1 - y0),
                },
                wgpu::Extent3d {
                    width: size[0],
                    height: y1 - y0,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    fn encode(&mut self, plan: &FramePlan, slot: usize) -> crate::Result<wgpu::SubmissionIndex> {
        self.sync_atlas();
        let (device, queue) = (&self.device, &self.queue);
        if self
            .scene_uniforms
            .write(device, queue, bytemuck::cast_slice(&plan.uniforms))
        {
            self.scene_bind_group = scene_bind_group(device, &self.pipelines, &self.scene_uniforms.buffer);
        }
        self.lit_vertices
            .write(device, queue, bytemuck::cast_slice(&plan.lit_vertices));
        self.lit_indices
            .write(device, queue, bytemuck::cast_slice(&plan.lit_indices));
        self.solid.write(device, queue, bytemuck::cast_slice(&plan.solid));
        self.text.write(device, queue, bytemuck::cast_slice(&plan.text));
        queue.write_buffer(
            &self.overlay_uniform,
            0,
            bytemuck::bytes_of(&plan.overlay_uniform),
        );

        let targets = self
            .targets
            .as_ref()
            .ok_or_else(|| Error::env("render targets missing"))?;
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("frame") });
        let [r, g, b, a] = plan.clear;
        let clear = wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a });
        {
            let (view, resolve) = match &targets.msaa_view {
                Some(m) => (m, Some(&targets.resolve_view)),
                None => (&targets.resolve_view, None),
            };
            // The edge pass reads the depth back with the colour.
            let keep_depth = targets.reads_depth();
            let mut pass = begin_pass(
                &mut encoder,
                view,
                resolve,
                clear,
                &targets.depth_view,
                keep_depth,
            );
            self.draw_scenes(&mut pass, plan);
            self.draw_overlay(&mut pass, plan);
        }
        targets.copy_to_staging(&mut encoder, slot);
        let index = queue.submit([encoder.finish()]);
        if let Some(t) = self.targets.as_mut() {
            t.map_staging(slot);
        }
        self.take_errors()?;
        Ok(index)
    }

    /// The scene backgrounds and every 3D view, each in its viewport, scissor and depth slice.
    fn draw_scenes(&self, pass: &mut wgpu::RenderPass<'_>, plan: &FramePlan) {
        let p = &self.pipelines;
        // Scene backgrounds at the far end of each scene's depth slice.
        if plan.background_vertices > 0 {
            pass.set_bind_group(0, &self.overlay_bind_group, &[]);
            pass.set_vertex_buffer(0, self.solid.buffer.slice(..));
            pass.set_pipeline(&p.background);
            pass.draw(0..plan.background_vertices, 0..1);
        }
        for scene in &plan.scenes {
            let [x, y, vw, vh] = scene.viewport;
            pass.set_viewport(x, y, vw, vh, scene.depth_range[0], scene.depth_range[1]);
            let [sx, sy, sw, sh] = scene.scissor;
            pass.set_scissor_rect(sx, sy, sw, sh);
            let offset = scene.uniform_index * SCENE_UNIFORM_STRIDE as u32;
            pass.set_bind_group(0, &self.scene_bind_group, &[offset]);
            pass.set_vertex_buffer(0, self.lit_vertices.buffer.slice(..));
            pass.set_index_buffer(self.lit_indices.buffer.slice(..), wgpu::IndexFormat::Uint32);
            for d in &scene.draws {
                pass.set_pipeline(&p.lit[d.translucent as usize]);
                pass.draw_indexed(d.first..d.first + d.count, 0, 0..1);
            }
        }
    }

    /// The 2D overlay over the whole image: rects, strokes, then text.
    fn draw_overlay(&self, pass: &mut wgpu::RenderPass<'_>, plan: &FramePlan) {
        let p = &self.pipelines;
        let (w, h) = (plan.width as f32, plan.height as f32);
        pass.set_viewport(0.0, 0.0, w, h, 0.0, 1.0);
        pass.set_scissor_rect(0, 0, plan.width, plan.height);
        pass.set_bind_group(0, &self.overlay_bind_group, &[]);
        pass.set_vertex_buffer(0, self.solid.buffer.slice(..));
        if plan.stroke_first > plan.background_vertices {
            pass.set_pipeline(&p.overlay_solid);
            pass.draw(plan.background_vertices..plan.stroke_first, 0..1);
        }
        let solid_count = plan.solid.len() as u32;
        if solid_count > plan.stroke_first {
            pass.set_pipeline(&p.overlay_stroke);
            pass.draw(plan.stroke_first..solid_count, 0..1);
        }
        if !plan.text.is_empty() {
            pass.set_pipeline(&p.overlay_text);
            pass.set_vertex_buffer(0, self.text.buffer.slice(..));
            pass.draw(0..plan.text.len() as u32, 0..1);
        }
    }

    /// Waits for submission `index`, then copies staging slot `slot` into an image.
    fn read(&mut self, slot: usize, index: wgpu::SubmissionIndex) -> crate::Result<image::RgbaImage> {
        self.wait(index)?;
        self.read_staging(slot)
    }

    /// Waits until the GPU has finished submission `index`.
    fn wait(&self, index: wgpu::SubmissionIndex) -> crate::Result<()> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(index),
                timeout: None,
            })
            .map(|_| ())
            .map_err(|e| Error::env(format!("waiting for the GPU failed: {e}")))
    }

    /// Copies the finished staging slot `slot` into an image.
    fn read_staging(&mut self, slot: usize) -> crate::Result<image::RgbaImage> {
        let targets = self
            .targets
            .as_mut()
            .ok_or_else(|| Error::env("render targets missing"))?;
        let image = targets.read_staging(&self.device, slot, &self.slot_edges[slot])?;
        self.take_errors()?;
        Ok(image)
    }
}
