//! The contact sheet: evenly spaced frames of an animation, downscaled into one grid image
//! (`DIR/contact_sheet.png`), so a whole sequence can be judged at a glance.
//!
//! Frames are chosen by [`evenly_spaced_indices`] (first and last always included) and can be
//! collected while streaming with [`ContactSheetBuilder`], which keeps only the thumbnails.

use super::sink::{FrameSink, Sequence, not_begun};
use crate::{Error, Result};
use image::imageops::{self, FilterType};
use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The most frames a default contact sheet shows.
pub const DEFAULT_MAX_CELLS: usize = 12;
/// Columns of a default contact sheet.
pub const DEFAULT_COLUMNS: u32 = 4;
/// Width of one cell of a default contact sheet, in pixels.
pub const DEFAULT_CELL_WIDTH: u32 = 320;
/// Gap between cells and around the grid, in pixels.
pub const GAP: u32 = 4;
/// Colour of the gaps.
pub const GAP_COLOR: Rgba<u8> = Rgba([48, 48, 48, 255]);

/// `min(frame_count, max_cells)` frame indices spread evenly over `0..frame_count`:
/// i_j = round(j (n - 1) / (k - 1)) for j = 0..k, so the first (0) and the last (n - 1) frames are
/// always included and no index repeats (the step (n - 1)/(k - 1) is at least 1). Empty when either
/// count is 0; `[0]` when only one cell is allowed.
pub fn evenly_spaced_indices(frame_count: usize, max_cells: usize) -> Vec<usize> {
    let k = frame_count.min(max_cells);
    match k {
        0 => Vec::new(),
        1 => vec![0],
        _ => {
            let span = (frame_count - 1) as f64 / (k - 1) as f64;
            (0..k).map(|j| (j as f64 * span).round() as usize).collect()
        }
    }
}

/// The size of one cell: `cell_width` wide, with the frame's aspect ratio (height at least 1).
fn cell_size(frame_width: u32, frame_height: u32, cell_width: u32) -> (u32, u32) {
    let h = (f64::from(cell_width) * f64::from(frame_height) / f64::from(frame_width.max(1))).round();
    (cell_width, (h as u32).max(1))
}

fn check_layout(columns: u32, cell_width: u32) -> Result<()> {
    if columns == 0 || cell_width == 0 {
        return Err(Error::input(format!(
            "a contact sheet needs at least 1 column and a cell width of at least 1 pixel, \
             got {columns} columns of width {cell_width}"
        )));
    }
    Ok(())
}

/// Lays already downscaled cells (all `cell` sized) into the grid: row-major, `columns` per row,
/// [`GAP`] pixels between cells and around the grid.
fn assemble(cells: &[RgbaImage], columns: u32, cell: (u32, u32)) -> RgbaImage {
    let n = u32::try_from(cells.len()).unwrap_or(u32::MAX);
    let cols = columns.min(n).max(1);
    let rows = n.div_ceil(cols).max(1);
    let (cw, ch) = cell;
    let mut sheet = RgbaImage::from_pixel(GAP + cols * (cw + GAP), GAP + rows * (ch + GAP), GAP_COLOR);
    for (i, thumb) in (0u32..).zip(cells) {
        let (col, row) = (i % cols, i / cols);
        let x = GAP + col * (cw + GAP);
        let y = GAP + row * (ch + GAP);
        imageops::replace(&mut sheet, thumb, i64::from(x), i64::from(y));
    }
    sheet
}

/// A frame downscaled to `cell` with a triangle (bilinear) filter.
fn thumbnail(frame: &RgbaImage, cell: (u32, u32)) -> RgbaImage {
    imageops::resize(frame, cell.0, cell.1, FilterType::Triangle)
}

/// A grid of all of `frames` in order, each downscaled to `cell_width` pixels wide (the first
/// frame's aspect ratio sets the cell height; other sizes are scaled into the same cell), `columns`
/// per row, separated by thin gaps. Errors ([`Error::Input`]): no frames, zero columns or width.
pub fn contact_sheet(frames: &[RgbaImage], columns: u32, cell_width: u32) -> Result<RgbaImage> {
    check_layout(columns, cell_width)?;
    let Some(first) = frames.first() else {
        return Err(Error::input("a contact sheet needs at least one frame, got none"));
    };
    let cell = cell_size(first.width(), first.height(), cell_width);
    let cells: Vec<RgbaImage> = frames.iter().map(|f| thumbnail(f, cell)).collect();
    Ok(assemble(&cells, columns, cell))
}

/// [`contact_sheet`] of image files, read one at a time (only thumbnails stay in memory).
/// An unreadable file is [`Error::Input`] naming it.
pub fn contact_sheet_from_paths<P: AsRef<Path>>(
    paths: &[P],
    columns: u32,
    cell_width: u32,
) -> Result<RgbaImage> {
    check_layout(columns, cell_width)?;
    if paths.is_empty() {
        return Err(Error::input("a contact sheet needs at least one frame, got none"));
    }
    let mut cell = None;
    let mut cells = Vec::with_capacity(paths.len());
    for path in paths {
        let frame = super::png::read_rgba(path.as_ref())?;
        let size = *cell.get_or_insert_with(|| cell_size(frame.width(), frame.height(), cell_width));
        cells.push(thumbnail(&frame, size));
    }
    Ok(assemble(&cells, columns, cell.unwrap_or((cell_width, 1))))
}

/// Collects a contact sheet while frames stream past: it knows in advance which indices it keeps
/// ([`evenly_spaced_indices`] of the frame count), downscales those as they are offered, and
/// ignores the rest, so the full-size frames never need to be held.
#[derive(Clone, Debug)]
pub struct ContactSheetBuilder {
    keep: Vec<usize>,
    columns: u32,
    cell_width: u32,
    cell: Option<(u32, u32)>,
    thumbs: Vec<Option<RgbaImage>>,
}

impl ContactSheetBuilder {
    /// A builder for an animation of `frame_count` frames, keeping at most `max_cells` of them.
    /// Errors ([`Error::Input`]): no frames or no cells allowed, zero columns or cell width.
    pub fn new(frame_count: usize, max_cells: usize, columns: u32, cell_width: u32) -> Result<Self> {
        check_layout(columns, cell_width)?;
        let keep = evenly_spaced_indices(frame_count, max_cells);
        if keep.is_empty() {
            return Err(Error::input(format!(
                "a contact sheet needs at least one frame and one cell, got {frame_count} frames and \
                 {max_cells} cells"
            )));
        }
        let thumbs = vec![None; keep.len()];
        Ok(ContactSheetBuilder {
            keep,
            columns,
            cell_width,
            cell: None,
            thumbs,
        })
    }

    /// [`ContactSheetBuilder::new`] with [`DEFAULT_MAX_CELLS`], [`DEFAULT_COLUMNS`] and
    /// [`DEFAULT_CELL_WIDTH`].
    pub fn with_defaults(frame_count: usize) -> Result<Self> {
        Self::new(
            frame_count,
            DEFAULT_MAX_CELLS,
            DEFAULT_COLUMNS,
            DEFAULT_CELL_WIDTH,
        )
    }

    /// The frame indices this sheet shows, ascending.
    pub fn kept_indices(&self) -> &[usize] {
        &self.keep
    }

    /// Whether frame `index` is one of the kept ones (so the caller may skip copying it otherwise).
    pub fn wants(&self, index: usize) -> bool {
        self.keep.binary_search(&index).is_ok()
    }

    /// Offers frame `index`; a kept frame is downscaled and stored, any other is ignored.
    pub fn offer(&mut self, index: usize, frame: &RgbaImage) {
        if let Ok(slot) = self.keep.binary_search(&index) {
            let cell = *self
                .cell
                .get_or_insert_with(|| cell_size(frame.width(), frame.height(), self.cell_width));
            self.thumbs[slot] = Some(thumbnail(frame, cell));
        }
    }

    /// [`ContactSheetBuilder::finish`], written atomically to `DIR/contact_sheet.png`; returns
    /// the path.
    pub fn write_into(self, dir: &Path) -> Result<std::path::PathBuf> {
        let path = dir.join(super::CONTACT_SHEET_FILE);
        super::png::write_png_atomic(&path, &self.finish()?)?;
        Ok(path)
    }

    /// The grid of the kept frames. A kept frame that was never offered is [`Error::Input`] naming
    /// it (the sheet would silently misrepresent the sequence otherwise).
    pub fn finish(self) -> Result<RgbaImage> {
        let missing: Vec<usize> = (self.keep.iter())
            .zip(&self.thumbs)
            .filter(|(_, t)| t.is_none())
            .map(|(i, _)| *i)
            .collect();
        if !missing.is_empty() {
            return Err(Error::input(format!(
                "contact sheet: frames {missing:?} were never offered"
            )));
        }
        let cell = self.cell.unwrap_or((self.cell_width, 1));
        let cells: Vec<RgbaImage> = self.thumbs.into_iter().flatten().collect();
        Ok(assemble(&cells, self.columns, cell))
    }
}

/// The contact sheet sink: keeps thumbnails of the frames a [`ContactSheetBuilder::with_defaults`]
/// chooses and writes `DIR/contact_sheet.png` atomically when the sequence finishes.
#[derive(Default)]
pub struct ContactSheetSink {
    builder: Option<ContactSheetBuilder>,
}

impl ContactSheetSink {
    pub fn new() -> Self {
        Self::default()
    }
}

impl FrameSink for ContactSheetSink {
    fn begin(&mut self, sequence: &Sequence) -> Result<()> {
        self.builder = Some(ContactSheetBuilder::with_defaults(sequence.frame_count)?);
        Ok(())
    }

    fn frame(&mut self, index: usize, image: &Arc<RgbaImage>) -> Result<()> {
        let builder = self.builder.as_mut().ok_or_else(|| not_begun("contact sheet"))?;
        builder.offer(index, image);
        Ok(())
    }

    fn finish(&mut self, dir: &Path) -> Result<Vec<PathBuf>> {
        let builder = self.builder.take().ok_or_else(|| not_begun("contact sheet"))?;
        Ok(vec![builder.write_into(dir)?])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_even_distinct_and_include_both_ends() {
        assert_eq!(evenly_spaced_indices(100, 12).len(), 12);
        assert_eq!(evenly_spaced_indices(5, 3), vec![0, 2, 4]);
        assert_eq!(evenly_spaced_indices(4, 12), vec![0, 1, 2, 3]);
        assert_eq!(evenly_spaced_indices(10, 1), vec![0]);
        assert!(evenly_spaced_indices(0, 12).is_empty());
        for n in 1..200 {
            let idx = evenly_spaced_indices(n, 12);
            assert_eq!((idx[0], *idx.last().unwrap()), (0, n - 1));
            assert!(idx.windows(2).all(|w| w[0] < w[1]), "{n}: {idx:?}");
            // Evenly spaced: consecutive steps differ by at most one frame.
            let steps: Vec<usize> = idx.windows(2).map(|w| w[1] - w[0]).collect();
            if let (Some(lo), Some(hi)) = (steps.iter().min(), steps.iter().max()) {
                assert!(hi - lo <= 1, "{n}: {steps:?}");
            }
        }
    }

    #[test]
    fn cells_keep_the_frame_aspect() {
        assert_eq!(cell_size(1280, 720, 320), (320, 180));
        assert_eq!(cell_size(1000, 1, 10), (10, 1));
    }
}
