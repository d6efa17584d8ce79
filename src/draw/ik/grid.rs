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
    /// Several runs: columns of the rows of cells, and a cell's size.
    pub(super) cols: usize,
    pub(super) cell_w: f32,
    pub(super) cell_h: f32,
    /// Several runs: where the residual plot goes.
    pub(super) plot: Rect,
}

/// The share of the height below the header that a portrait layout of several runs gives its
/// residual plot (the full width, under the panels).
pub const PORTRAIT_PLOT_SHARE: f32 = 0.3;

impl Grid {
    pub(super) fn new(scene: &IkScene, width: u32, height: u32) -> Grid {
        let panels = scene.runs.len();
        let sizes = Sizes::for_image(width, height);
        let (w, h) = (width as f32, height as f32);
        let widest = widest_progress(scene);
        let header = header::layout(w, &title(scene), &widest, &progress_style(&sizes), &sizes);
        let header_h = header.height;
        let margin = sizes.margin.max(6.0);
        // Landscape and square: two rows of cells, panels first; the plot takes the cells left in
        // the second row. Portrait: two columns of panels (an odd last one centred) and the plot
        // under them across the width, where its legend has room.
        let portrait = w < h;
        let cols = if portrait {
            2
        } else {
            (panels + 1).div_ceil(2).max(2)
        };
        let cell_w = (w - margin) / cols as f32 - margin;
        let (cell_h, plot) = if portrait {
            let rows = panels.div_ceil(cols).max(1);
            let plot_h = ((h - header_h) * PORTRAIT_PLOT_SHARE).round();
            let cell_h = (h - header_h - plot_h - margin) / rows as f32 - margin;
            let plot_y = header_h + rows as f32 * (cell_h + margin);
            (
                cell_h,
                Rect::new(margin, plot_y, w - 2.0 * margin, h - plot_y - margin),
            )
        } else {
            let cell_h = (h - header_h - margin) / 2.0 - margin;
            let x = margin + (panels % cols) as f32 * (cell_w + margin);
            let y = header_h + (panels / cols) as f32 * (cell_h + margin);
            (cell_h, Rect::new(x, y, w - margin - x, cell_h))
        };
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
            cell_w,
            cell_h,
            plot,
        }
    }

    /// Whether the panels carry title and status strips (several runs).
    pub(super) fn labelled(&self) -> bool {
        self.panels != 1
    }

    /// Cell `k` of the rows of panels; a last row with fewer panels than columns is centred in
    /// portrait.
    pub(super) fn cell(&self, k: usize) -> Rect {
        let (row, col) = (k / self.cols, k % self.cols);
        let in_row = self.panels.saturating_sub(row * self.cols).clamp(1, self.cols);
        let indent = if self.width < self.height {
            (self.cols - in_row) as f32 * (self.cell_w + self.margin) * 0.5
        } else {
            0.0
        };
        Rect::new(
            self.margin + indent + col as f32 * (self.cell_w + self.margin),
            self.header_h + row as f32 * (self.cell_h + self.margin),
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
        let title_h = (30.0 * s.text_scale).max(MIN_TEXT_PX * 1.7);
        let line_h = (19.0 * s.text_scale).max(MIN_TEXT_PX * 1.25);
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
