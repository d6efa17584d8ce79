//! Render targets of one image size and the ring of staging buffers they are read back through.
//!
//! Texture-to-buffer copies need rows aligned to 256 bytes, so a `w`-pixel row occupies
//! `padded_row(w) = ceil(4 w / 256) * 256` bytes in a staging buffer; [`unpad_rows`] drops the
//! padding again.

use super::device::{COLOR_FORMAT, DEPTH_FORMAT};
use super::edges::{ScreenEdge, antialias};
use super::prepare::OVERLAY_DEPTH;
use crate::Error;
use std::sync::mpsc::{Receiver, channel};

/// Bytes per row of a `width`-pixel RGBA8 image in a staging buffer (256-byte aligned).
pub fn padded_row(width: u32) -> u32 {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (4 * width).div_ceil(align) * align
}

/// The tightly packed RGBA rows of an image stored with `padded` bytes per row.
pub fn unpad_rows(padded_bytes: &[u8], width: u32, height: u32, padded: u32, out: &mut Vec<u8>) {
    let row = 4 * width as usize;
    out.clear();
    if padded as usize == row {
        out.extend_from_slice(&padded_bytes[..row * height as usize]);
        return;
    }
    out.reserve(row * height as usize);
    for y in 0..height as usize {
        let start = y * padded as usize;
        out.extend_from_slice(&padded_bytes[start..start + row]);
    }
}

/// Straight alpha from the target's premultiplied pixels, in place. Blending (colour
/// `src a + dst (1 - a)`, alpha `a + dst_a (1 - a)`) over a clear of alpha 0 leaves linear colour
/// premultiplied by alpha, stored sRGB-encoded; a pixel of alpha 0 < a < 1 becomes
/// sRGB(linear / a). Opaque pixels (every pixel of an opaque background) are left as they are;
/// pixels of alpha 0 become (0, 0, 0, 0).
pub fn unpremultiply(rgba: &mut [u8]) {
    use crate::draw::identity::{linear_to_srgb, srgb_to_linear};
    for px in rgba.chunks_exact_mut(4) {
        match px[3] {
            255 => {}
            0 => px.copy_from_slice(&[0; 4]),
            a => {
                let a = f32::from(a) / 255.0;
                for v in &mut px[..3] {
                    let linear = (srgb_to_linear(f32::from(*v) / 255.0) / a).min(1.0);
                    *v = (linear_to_srgb(linear) * 255.0).round() as u8;
                }
            }
        }
    }
}

struct Staging {
    buffer: wgpu::Buffer,
    /// Receives the map_async outcome while a map is pending.
    pending: Option<Receiver<Result<(), wgpu::BufferAsyncError>>>,
}

/// The frame's colour (multisampled when the whole frame is) and depth targets, the resolve
/// texture and the staging ring.
pub struct Targets {
    width: u32,
    height: u32,
    padded: u32,
    /// `None` without MSAA: then the scene renders straight into the resolve texture.
    pub msaa_view: Option<wgpu::TextureView>,
    pub resolve: wgpu::Texture,
    pub resolve_view: wgpu::TextureView,
    /// The depth target, and whether it is read back with the colour (for the edge pass: its
    /// staging buffers then hold the depth rows after the colour rows).
    depth: wgpu::Texture,
    pub depth_view: wgpu::TextureView,
    reads_depth: bool,
    staging: Vec<Staging>,
}

fn texture(
    device: &wgpu::Device,
    label: &str,
    w: u32,
    h: u32,
    samples: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: samples,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

impl Targets {
    /// Targets for `width` x `height` with `samples`-fold MSAA and `ring` staging buffers.
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        samples: u32,
        ring: usize,
        reads_depth: bool,
    ) -> Targets {
        let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let msaa_view = (samples > 1).then(|| {
            texture(
                device,
                "msaa colour",
                width,
                height,
                samples,
                COLOR_FORMAT,
                attach,
            )
            .create_view(&Default::default())
        });
        let resolve = texture(
            device,
            "resolved colour",
            width,
            height,
            1,
            COLOR_FORMAT,
            attach | wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST,
        );
        let resolve_view = resolve.create_view(&Default::default());
        let depth_usage = if reads_depth {
            attach | wgpu::TextureUsages::COPY_SRC
        } else {
            attach
        };
        let depth = texture(device, "depth", width, height, samples, DEPTH_FORMAT, depth_usage);
        let depth_view = depth.create_view(&Default::default());
        let padded = padded_row(width);
        // Colour rows, then (when read) depth rows: both 4 bytes per pixel.
        let images = if reads_depth { 2 } else { 1 };
        let staging = (0..ring)
            .map(|_| Staging {
                buffer: device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("staging"),
                    size: images * padded as u64 * height as u64,
                    usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                }),
                pending: None,
            })
            .collect();
        Targets {
            width,
            height,
            padded,
            msaa_view,
            resolve,
            resolve_view,
            depth,
            depth_view,
            reads_depth,
            staging,
        }
    }

    /// Width and height in pixels.
    pub fn size(&self) -> [u32; 2] {
        [self.width, self.height]
    }

    /// Whether the depth is read back with the colour.
    pub fn reads_depth(&self) -> bool {
        self.reads_depth
    }

    /// Records the copy of the resolved image (and the depth, when read back) into staging
    /// buffer `slot`.
    pub fn copy_to_staging(&self, encoder: &mut wgpu::CommandEncoder, slot: usize) {
        let copy = |encoder: &mut wgpu::CommandEncoder, texture, aspect, offset| {
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer: &self.staging[slot].buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset,
                        bytes_per_row: Some(self.padded),
                        rows_per_image: Some(self.height),
                    },
                },
                wgpu::Extent3d {
                    width: self.width,
                    height: self.height,
                    depth_or_array_layers: 1,
                },
            )
        };
        copy(encoder, &self.resolve, wgpu::TextureAspect::All, 0);
        if self.reads_depth {
            let offset = self.padded as u64 * self.height as u64;
            copy(encoder, &self.depth, wgpu::TextureAspect::DepthOnly, offset);
        }
    }

    /// Asks for staging buffer `slot` to be mapped once the submitted copy is done.
    pub fn map_staging(&mut self, slot: usize) {
        let (tx, rx) = channel();
        let s = &mut self.staging[slot];
        s.buffer.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
        s.pending = Some(rx);
    }

    /// Copies the (already waited-for) staging buffer `slot` into an image and unmaps it.
    /// With the depth read back, the edge pass ([`super::edges::antialias`]) runs over `edges`
    /// before the colours get straight alpha.
    pub fn read_staging(
        &mut self,
        device: &wgpu::Device,
        slot: usize,
        edges: &[ScreenEdge],
    ) -> crate::Result<image::RgbaImage> {
        let s = &mut self.staging[slot];
        let rx = s
            .pending
            .take()
            .ok_or_else(|| Error::env("read back a staging buffer that was never mapped"))?;
        let outcome = match rx.try_recv() {
            Ok(r) => r,
            Err(_) => {
                device
                    .poll(wgpu::PollType::wait_indefinitely())
                    .map_err(|e| Error::env(format!("waiting for the GPU failed: {e}")))?;
                rx.recv().map_err(|_| Error::env("the GPU dropped a readback"))?
            }
        };
        outcome.map_err(|e| Error::env(format!("reading the frame back failed: {e}")))?;
        let mut pixels = Vec::new();
        {
            let view = s
                .buffer
                .get_mapped_range(..)
                .map_err(|e| Error::env(format!("reading the frame back failed: {e}")))?;
            let image_bytes = self.padded as usize * self.height as usize;
            unpad_rows(
                &view[..image_bytes],
                self.width,
                self.height,
                self.padded,
                &mut pixels,
            );
            if self.reads_depth {
                // Rows start 256-byte aligned in the mapping, so the floats are aligned too.
                let depth: &[f32] = bytemuck::cast_slice(&view[image_bytes..2 * image_bytes]);
                let stride = self.padded as usize / 4;
                antialias(&mut pixels, depth, stride, self.width, edges, OVERLAY_DEPTH);
            }
        }
        s.buffer.unmap();
        unpremultiply(&mut pixels);
        image::RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| Error::env("the read-back frame has the wrong size"))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn premultiplied_pixels_get_straight_alpha_and_opaque_ones_stay() {
        use crate::draw::identity::{linear_to_srgb, srgb_to_linear};
        // An sRGB 200 ink at half coverage over nothing: linear 0.578 * 0.5 stored as sRGB.
        let stored = (linear_to_srgb(srgb_to_linear(200.0 / 255.0) * 128.0 / 255.0) * 255.0).round() as u8;
        let mut px = vec![10, 20, 30, 255, stored, stored, stored, 128, 9, 9, 9, 0];
        super::unpremultiply(&mut px);
        assert_eq!(&px[..4], &[10, 20, 30, 255]);
        assert!((i32::from(px[4]) - 200).abs() <= 1, "{px:?}");
        assert_eq!(px[7], 128);
        assert_eq!(&px[8..], &[0, 0, 0, 0]);
    }

    use super::*;

    #[test]
    fn rows_are_padded_to_256_bytes_and_unpadded_exactly() {
        assert_eq!(padded_row(64), 256);
        assert_eq!(padded_row(65), 512);
        assert_eq!(padded_row(1280), 5120);
        let (w, h) = (3u32, 2u32);
        let padded = padded_row(w);
        let mut src = vec![0u8; (padded * h) as usize];
        for y in 0..h {
            for x in 0..4 * w {
                src[(y * padded + x) as usize] = (10 * y + x) as u8;
            }
        }
        let mut out = Vec::new();
        unpad_rows(&src, w, h, padded, &mut out);
        assert_eq!(out.len(), 24);
        assert_eq!(out[12], 10);
        assert_eq!(out[23], 21);
        // Rows that need no padding are copied whole.
        let tight: Vec<u8> = (0..=255).collect();
        unpad_rows(&tight, 64, 1, padded_row(64), &mut out);
        assert_eq!(out, tight);
    }
}
