//! The glyph atlas: glyphs rasterised once with ab_glyph into a single-channel coverage image
//! that lives across frames, packed in shelves. The renderer mirrors it into an `R8Unorm`
//! texture, uploading only the rows that changed.
//!
//! Glyphs are placed on whole pixels: the baseline is rounded to a pixel row and the pen's
//! horizontal fraction is quantised to [`SUBPIXEL_STEPS`] steps that are rasterised separately,
//! so text is crisp and the spacing of [`crate::draw::text::layout`] is kept to 1/4 pixel.

use crate::Error;
use crate::draw::Weight;
use crate::draw::text::{PlacedGlyph, font};
use ab_glyph::{Font as _, Glyph, GlyphId, PxScale, point};
use std::collections::HashMap;

/// Horizontal sub-pixel positions rasterised per glyph.
pub const SUBPIXEL_STEPS: u32 = 4;
/// The atlas width in texels (the height grows as needed).
pub const ATLAS_WIDTH: u32 = 1024;
const PADDING: u32 = 1;

/// What identifies one rasterised glyph image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GlyphKey {
    pub weight: Weight,
    pub id: GlyphId,
    /// The size in 1/64 pixel.
    pub size_64: u32,
    /// The sub-pixel step of the pen, 0 .. SUBPIXEL_STEPS.
    pub subpixel: u32,
}

/// Where a glyph image lies in the atlas and how it sits relative to its whole-pixel pen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GlyphSlot {
    /// Top-left texel in the atlas.
    pub atlas: [u32; 2],
    /// Width and height in texels (0 for blank glyphs such as a space).
    pub size: [u32; 2],
    /// Offset of the image's top-left corner from the whole-pixel pen position.
    pub offset: [i32; 2],
}

/// A glyph quad for one placed glyph: its top-left pixel, size and atlas texel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlyphQuad {
    pub pos: [f32; 2],
    pub size: [f32; 2],
    pub atlas: [f32; 2],
}

/// The CPU side of the atlas.
pub struct GlyphAtlas {
    width: u32,
    height: u32,
    max_height: u32,
    pixels: Vec<u8>,
    slots: HashMap<GlyphKey, GlyphSlot>,
    shelf_x: u32,
    shelf_y: u32,
    shelf_h: u32,
    /// Rows [start, end) changed since the last [`GlyphAtlas::take_dirty_rows`].
    dirty: Option<(u32, u32)>,
}

impl GlyphAtlas {
    /// An empty atlas of `ATLAS_WIDTH` x 256 texels that may grow to `max_height` rows.
    pub fn new(max_height: u32) -> GlyphAtlas {
        let height = 256.min(max_height);
        GlyphAtlas {
            width: ATLAS_WIDTH,
            height,
            max_height,
            pixels: vec![0; (ATLAS_WIDTH * height) as usize],
            slots: HashMap::new(),
            shelf_x: 0,
            shelf_y: 0,
            shelf_h: 0,
            dirty: None,
        }
    }

    /// Width and height in texels.
    pub fn size(&self) -> [u32; 2] {
        [self.width, self.height]
    }

    /// The coverage texels, row-major, one byte each.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    /// The rows changed since the last call, if any.
    pub fn take_dirty_rows(&mut self) -> Option<(u32, u32)> {
        self.dirty.take()
    }

    /// The quad of a placed glyph of `weight` at `size_px`, rasterising the glyph on first use;
    /// `None` for glyphs with no ink.
    pub fn quad(
        &mut self,
        g: &PlacedGlyph,
        weight: Weight,
        size_px: f32,
    ) -> crate::Result<Option<GlyphQuad>> {
        let x = g.origin[0];
        let mut pen_x = x.floor();
        let mut subpixel = ((x - pen_x) * SUBPIXEL_STEPS as f32).round() as u32;
        if subpixel == SUBPIXEL_STEPS {
            subpixel = 0;
            pen_x += 1.0;
        }
        let pen_y = g.origin[1].round();
        let key = GlyphKey {
            weight,
            id: g.id,
            size_64: (size_px * 64.0).round() as u32,
            subpixel,
        };
        let slot = match self.slots.get(&key) {
            Some(s) => *s,
            None => {
                let s = self.rasterise(&key)?;
                self.slots.insert(key, s);
                s
            }
        };
        if slot.size[0] == 0 || slot.size[1] == 0 {
            return Ok(None);
        }
        Ok(Some(GlyphQuad {
            pos: [pen_x + slot.offset[0] as f32, pen_y + slot.offset[1] as f32],
            size: [slot.size[0] as f32, slot.size[1] as f32],
            atlas: [slot.atlas[0] as f32, slot.atlas[1] as f32],
        }))
    }

    fn rasterise(&mut self, key: &GlyphKey) -> crate::Result<GlyphSlot> {
        let size = key.size_64 as f32 / 64.0;
        let glyph = Glyph {
            id: key.id,
            scale: PxScale::from(size),
            position: point(key.subpixel as f32 / SUBPIXEL_STEPS as f32, 0.0),
        };
        let Some(outlined) = font(key.weight).outline_glyph(glyph) else {
            return Ok(GlyphSlot {
                atlas: [0, 0],
                size: [0, 0],
                offset: [0, 0],
            });
        };
        let b = outlined.px_bounds();
        let (w, h) = (b.width() as u32, b.height() as u32);
        let [ax, ay] = self.allocate(w, h)?;
        let stride = self.width as usize;
        let pixels = &mut self.pixels;
        outlined.draw(|x, y, c| {
            let i = (ay + y) as usize * stride + (ax + x) as usize;
            pixels[i] = (c.clamp(0.0, 1.0) * 255.0).round() as u8;
        });
        let rows = (ay, ay + h);
        self.dirty = Some(match self.dirty {
            Some((a, b)) => (a.min(rows.0), b.max(rows.1)),
            None => rows,
        });
        Ok(GlyphSlot {
            atlas: [ax, ay],
            size: [w, h],
            offset: [b.min.x as i32, b.min.y as i32],
        })
    }

    /// A free w x h area (shelf packing), growing the atlas downwards when it is full.
    fn allocate(&mut self, w: u32, h: u32) -> crate::Result<[u32; 2]> {
        if w + PADDING > self.width {
            return Err(Error::input(format!(
                "a glyph {w} pixels wide does not fit the {}-texel glyph atlas: use a smaller label size",
                self.width
            )));
        }
        if self.shelf_x + w + PADDING > self.width {
            self.shelf_y += self.shelf_h + PADDING;
            self.shelf_x = 0;
            self.shelf_h = 0;
        }
        while self.shelf_y + h + PADDING > self.height {
            if self.height >= self.max_height {
                return Err(Error::input(format!(
                    "the labels need more glyph images than a {}x{} atlas holds: use fewer sizes of text",
                    self.width, self.max_height
                )));
            }
            self.height = (self.height * 2).min(self.max_height);
            self.pixels.resize((self.width * self.height) as usize, 0);
        }
        let at = [self.shelf_x, self.shelf_y];
        self.shelf_x += w + PADDING;
        self.shelf_h = self.shelf_h.max(h);
        Ok(at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::text::layout;
    use crate::draw::{Anchor, Label};

    fn label(text: &str, x: f32) -> Label {
        Label {
            text: text.into(),
            pos: [x, 10.0],
            anchor: Anchor::TopLeft,
            size_px: 16.0,
            weight: Weight::Regular,
            color: [0.0, 0.0, 0.0, 1.0],
            panel: None,
        }
    }

    #[test]
    fn glyphs_are_rasterised_once_and_placed_on_whole_pixels() {
        let mut atlas = GlyphAtlas::new(4096);
        let glyphs: Vec<_> = layout(&label("aa a", 3.3)).collect();
        let quads: Vec<_> = glyphs
            .iter()
            .map(|g| atlas.quad(g, Weight::Regular, 16.0).unwrap())
            .collect();
        assert!(quads[2].is_none(), "a space has no ink");
        let (a0, a1) = (quads[0].unwrap(), quads[1].unwrap());
        assert_eq!(a0.size, a1.size);
        for q in [a0, a1] {
            assert_eq!(q.pos.map(f32::fract), [0.0, 0.0]);
        }
        // The ink of an 'a' is there and the rows were marked for upload.
        let [w, _] = atlas.size();
        let ink: u32 = (0..a0.size[1] as u32)
            .flat_map(|y| (0..a0.size[0] as u32).map(move |x| (x, y)))
            .map(|(x, y)| {
                atlas.pixels()[((a0.atlas[1] as u32 + y) * w + a0.atlas[0] as u32 + x) as usize] as u32
            })
            .sum();
        assert!(ink > 255 * 10);
        assert!(atlas.take_dirty_rows().is_some());
        // The same glyph at the same sub-pixel step reuses its slot; nothing new to upload.
        let again = atlas.quad(&glyphs[0], Weight::Regular, 16.0).unwrap().unwrap();
        assert_eq!(again.atlas, a0.atlas);
        assert!(atlas.take_dirty_rows().is_none());
    }

    #[test]
    fn the_atlas_grows_when_full_and_refuses_beyond_its_limit() {
        let mut atlas = GlyphAtlas::new(512);
        for size in [100.0, 110.0, 120.0] {
            let big = Label {
                size_px: size,
                ..label("WMQ@#&%ABCDEFGH", 0.0)
            };
            for g in layout(&big) {
                atlas.quad(&g, Weight::Bold, size).unwrap();
            }
        }
        assert!(atlas.size()[1] > 256);
        let huge = Label {
            size_px: 900.0,
            ..label("W", 0.0)
        };
        let err = atlas.quad(&layout(&huge).next().unwrap(), Weight::Bold, 900.0);
        assert!(err.is_err());
    }
}
