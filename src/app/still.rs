//! `--still V1,V2,...`: the still comparison figure ([`crate::draw::still`]) of `interp`,
//! `winding`, `ik` and `mean`, composed before any frame is drawn, so that a value out of range
//! or a `--still-size` too small is refused (exit 2) before anything is written.

use crate::cli::ik::IkJob;
use crate::cli::mean::MeanJob;
use crate::cli::still::StillRequest;
use crate::cli::{InterpJob, OutputOptions};
use crate::draw::DrawList;
use crate::draw::fit::MAX_IMAGE_SIDE;
use crate::draw::still::{self, IkStill, InterpStill, MeanStill, StillSource};
use crate::{Error, Result};

/// The still of an interp or winding job, if it asks for one.
pub fn interp(job: &InterpJob) -> Result<Option<DrawList>> {
    let Some(request) = &job.output.still else {
        return Ok(None);
    };
    let typed = job.typed_euler_deg.map(|t| t.map(|a| a.map(f64::to_radians)));
    let source = InterpStill::new(job.from, job.to, typed, &job.methods);
    compose(&source, request, &job.output).map(Some)
}

/// The still of an ik job, if it asks for one.
pub fn ik(job: &IkJob) -> Result<Option<DrawList>> {
    let Some(request) = &job.output.still else {
        return Ok(None);
    };
    let source = IkStill::new(&job.setup)?;
    compose(&source, request, &job.output).map(Some)
}

/// The still of a mean job, if it asks for one.
pub fn mean(job: &MeanJob) -> Result<Option<DrawList>> {
    let Some(request) = &job.output.still else {
        return Ok(None);
    };
    if job.sweep.is_some() {
        return Err(Error::input(
            "--still: mean --sweep has no still figure; leave --sweep out for the still of the iterations",
        ));
    }
    let source = MeanStill::new(&job.params)?;
    compose(&source, request, &job.output).map(Some)
}

/// `source` at the request's values, at `--still-size`, or by default with cells of
/// [`default_scales`] ([`default_size`]), the first whose cells the mode's layout fits.
fn compose(source: &dyn StillSource, request: &StillRequest, out: &OutputOptions) -> Result<DrawList> {
    if let Some((width, height)) = request.size {
        return still::compose(source, &request.values, width, height);
    }
    let (rows, columns) = (source.rows().len(), request.values.len());
    let mut result = Err(crate::Error::input("no still size was tried"));
    for scale in default_scales(out.height) {
        let (width, height) = default_size(rows, columns, out.width, out.height, scale);
        result = still::compose(source, &request.values, width, height);
        if result.is_ok() {
            break;
        }
    }
    result
}

/// The cell sizes the default still tries for frames `height` px tall, as fractions of the
/// frame's size, smallest first: half the frame, but at least 400 px tall (a smaller cell leaves
/// the mode's 3D views too small to read), then larger ones.
pub fn default_scales(height: u32) -> [f64; 4] {
    let first = (400.0 / f64::from(height.max(1))).max(0.5);
    [1.0, 1.3, 1.6, 2.0].map(|k| k * first)
}

/// A still size for `rows` x `columns` cells of about `scale` times frames `width` x `height`:
/// the cells, 3 % of their size between them, a label column of 260 px and a heading band of
/// 60 px (at 720 px, scaled), shrunk to at most [`MAX_IMAGE_SIDE`] / 2 on either side.
pub fn default_size(rows: usize, columns: usize, width: u32, height: u32, scale: f64) -> (u32, u32) {
    let (cw, ch) = (f64::from(width) * scale, f64::from(height) * scale);
    let k = f64::from(height) / 720.0;
    let w = columns as f64 * cw * 1.03 + 260.0 * k.max(0.5) + 24.0;
    let h = rows as f64 * ch * 1.03 + 60.0 * k.max(0.5) + 24.0;
    let fit = (f64::from(MAX_IMAGE_SIDE / 2) / w.max(h)).min(1.0);
    ((w * fit).round() as u32, (h * fit).round() as u32)
}
