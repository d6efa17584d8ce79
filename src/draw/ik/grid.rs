//! Where an IK frame's parts go at one image size (the same for every frame): the header, the 3D
//! panels (one large view, or two rows of cells), the info column and the residual plot.

use super::{progress_style, title, widest_progress};
use crate::draw::Rect;
use crate::draw::header::{self, HeaderLayout};
use crate::draw::style::Sizes;
use crate::draw::text::MIN_TEXT_PX;
use crate::scene::ik::IkScene;

/// Where a frame's parts go at one image size; the same for every frame of an animation.
#[derive(Clone)]
pub(super) struct Grid {
    pub(super) sizes: Sizes,
    /// The header, laid out with the widest status (the last frame's).
    pub(super) header: HeaderLayout,
    pub(super) width: f32,
    pub(super) height: f32,
    pub(super) header_h: f32,
    pub(super) margin: f32,
    /// Number of 3D panels (runs).
    pub(super) panels: usize,
    /// One run: the width of the 3D view left of the info column. Several: unused.
    pub(super) view_w: f32,
    /// Several runs: columns of the two rows of cells, and a cell's size.
    pub(super) cols: usize,
    pub(super) cell_w: f32,
    pub(super) cell_h: f32,
}

impl Grid {
    pub(super) fn new(scene: &IkScene, width: u32, height: u32) -> Grid {
        let panels = scene.runs.len();
        let sizes = Sizes::for_height(height);
        let (w, h) = (width as f32, height as f32);
        let widest = widest_progress(scene);
        let header = header::layout(w, &title(scene), &widest, &progress_style(&sizes), &sizes);
        let header_h = header.height;
        let margin = sizes.margin.max(6.0);
        // Two rows of cells, panels first; the plot takes the cells left in the second row.
        let cols = (panels + 1).div_ceil(2).max(2);
        Grid {
            sizes,
            header,
            width: w,
            height: h,
            header_h,
            margin,
            panels,
            // The column is 36 % of the width, widened on small images for the plot's fixed-size text.
            view_w: (w - (w * 0.36).max((w * 0.5).min(180.0))).round(),
            cols,
            cell_w: (w - margin) / cols as f32 - margin,
            cell_h: (h - header_h - margin) / 2.0 - margin,
        }
    }

    /// Whether the panels carry title and status strips (several runs).
    pub(super) fn labelled(&self) -> bool {
        self.panels != 1
    }

    /// Cell `k` of the two-row layout.
    pub(super) fn cell(&self, k: usize) -> Rect {
        Rect::new(
            self.margin + (k % self.cols) as f32 * (self.cell_w + self.margin),
            self.header_h + (k / self.cols) as f32 * (self.cell_h + self.margin),
            self.cell_w,
            self.cell_h,
        )
    }

    /// The rect of 3D panel `k`, strips included.
    pub(super) fn panel(&self, k: usize) -> Rect {
        if self.labelled() {
            self.cell(k)
        } else {
            Rect::new(
                self.margin,
                self.header_h,
                self.view_w - 1.5 * self.margin,
                self.height - self.header_h - self.margin,
            )
        }
    }

    /// Heights of a labelled panel's title strip, of a status line and of the status strip.
    pub(super) fn strips(&self) -> (f32, f32, f32) {
        let s = &self.sizes;
        let title_h = (30.0 * s.scale).max(MIN_TEXT_PX * 1.7);
        let line_h = (19.0 * s.scale).max(MIN_TEXT_PX * 1.25);
        (title_h, line_h, 2.0 * line_h + 6.0 * s.scale)
    }

    /// The 3D viewport of panel `k`: the panel less its strips when labelled.
    pub(super) fn viewport(&self, k: usize) -> Rect {
        let rect = self.panel(k);
        if self.labelled() {
            let (title_h, _, info_h) = self.strips();
            Rect::new(rect.x, rect.y + title_h, rect.w, rect.h - title_h - info_h)
        } else {
            rect
        }
    }
}
