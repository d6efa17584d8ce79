//! What every mode is to the rest of the program: an [`Animation`], a scene drawn at one image
//! size. Each one owns its scene and whatever drawing state its frames share (the model is
//! [`IkDrawing`], which lays the panels out and fits its camera once per animation), so that a
//! list of animations (the default gallery) can be built first and rendered afterwards.
//! [`crate::output`]'s writer turns any animation into a folder of frames and a manifest.
//!
//! | type | command (gallery folder) |
//! |------|--------------------------|
//! | [`InterpAnimation`] | `interp`, `winding` |
//! | [`IkAnimation`] | `ik` |
//! | [`MeanAnimation`] | `mean` |
//! | [`SweepAnimation`] | `mean --sweep` (`mean_sweep`) |
//! | [`MetricsAnimation`] | `metrics` |
//! | [`GimbalAnimation`] | `gimbal` |
//! | [`Se3Animation`] (the drawing itself) | `se3` |
//! | [`ComposeAnimation`] (the drawing itself) | `se3 --compose` (`se3_compose`) |
//! | [`JacobianAnimation`] (the drawing itself) | `jacobian` |
//! | [`NullSpaceAnimation`] (the drawing itself) | `jacobian --null-space` (`jacobian_null_space`) |
//!
//! A new mode implements [`Animation`] next to its drawing.

pub use super::jacobian::JacobianDrawing as JacobianAnimation;
pub use super::null_space::NullSpaceDrawing as NullSpaceAnimation;
pub use super::se3::Se3Drawing as Se3Animation;
pub use super::se3::compose::ComposeDrawing as ComposeAnimation;

use super::DrawList;
use super::gimbal::GimbalDrawing;
use super::ik::IkDrawing;
use super::interp::View;
use super::interp::quaternion::Chart;
use crate::Result;
use crate::scene::gimbal::GimbalScene;
use crate::scene::ik::IkScene;
use crate::scene::interp::InterpScene;
use crate::scene::mean::{MeanScene, NoiseSweep};
use crate::scene::metrics::MetricsScene;

/// A manifest as a serialisable value of any type: each mode's manifest struct, boxed. Serialising
/// it gives exactly the bytes of the struct itself (`erased_serde` forwards every call).
pub type Manifest<'a> = Box<dyn erased_serde::Serialize + 'a>;

/// A scene drawn at one image size: how many frames, what each frame shows, and the manifest of
/// every number drawn.
pub trait Animation {
    /// The command that makes it, and its folder in the default gallery: `interp`, `winding`,
    /// `ik`, `ik_urdf` (an `ik --urdf` run), `mean`, `mean_sweep`, `metrics`, `gimbal`, `se3`,
    /// `se3_compose`, `jacobian`, `jacobian_null_space`.
    fn name(&self) -> &'static str;

    /// The number of frames, at least 1.
    fn frame_count(&self) -> usize;

    /// `manifest.json`: the parameters and every number the frames draw.
    fn manifest(&self) -> Manifest<'_>;

    /// Everything frame `index` (in `0..frame_count()`) shows. Errors ([`crate::Error::Input`])
    /// when the image is too small for the layout.
    fn draw(&self, index: usize) -> Result<DrawList>;

    /// Lines to print once the animation is written (unless `--quiet`): how each run ended, for
    /// modes whose runs can end in several ways. None by default.
    fn summary(&self) -> Vec<String> {
        Vec::new()
    }
}

/// An interpolation comparison, or with the winding method the winding animation
/// ([`super::interp::draw_frame`]).
pub struct InterpAnimation {
    scene: InterpScene,
    views: Vec<View>,
    /// The quaternion view's chart, made once (None without that view).
    chart: Option<Chart>,
    mode: &'static str,
    width: u32,
    height: u32,
}

impl InterpAnimation {
    /// `scene` at `width` x `height` in the default views ([`View::DEFAULT`]); `mode` is its name
    /// and the manifest's `mode`: `"interp"` or `"winding"`.
    pub fn new(scene: InterpScene, mode: &'static str, width: u32, height: u32) -> Self {
        InterpAnimation {
            scene,
            views: View::DEFAULT.to_vec(),
            chart: None,
            mode,
            width,
            height,
        }
    }

    /// The same animation in `views` (at least one, each once; see [`View`]).
    pub fn with_views(mut self, views: &[View]) -> Self {
        self.chart = views.contains(&View::Quaternion).then(|| Chart::new(&self.scene));
        self.views = views.to_vec();
        self
    }
}

impl Animation for InterpAnimation {
    fn name(&self) -> &'static str {
        self.mode
    }

    fn frame_count(&self) -> usize {
        self.scene.frame_count
    }

    fn manifest(&self) -> Manifest<'_> {
        let mut manifest = self.scene.manifest(self.mode, (self.width, self.height));
        manifest.views = Some(self.views.iter().map(View::name).collect());
        Box::new(manifest)
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        super::interp::draw_frame_with_chart(
            &self.scene,
            &self.views,
            self.chart.as_ref(),
            index,
            self.width,
            self.height,
        )
    }
}

/// An IK descent: one frame per iteration and substep of every solver ([`IkDrawing`]).
pub struct IkAnimation {
    drawing: IkDrawing<'static>,
    width: u32,
    height: u32,
    name: &'static str,
}

impl IkAnimation {
    /// `scene` at `width` x `height`; the panels' layout and the camera are fitted here, once.
    pub fn new(scene: IkScene, width: u32, height: u32) -> Self {
        IkAnimation {
            drawing: IkDrawing::new(scene, width, height),
            width,
            height,
            name: "ik",
        }
    }

    /// This animation under another gallery name (its folder), e.g. `ik_urdf`.
    pub fn named(mut self, name: &'static str) -> Self {
        self.name = name;
        self
    }

    /// The scene drawn.
    pub fn scene(&self) -> &IkScene {
        self.drawing.scene()
    }
}

impl Animation for IkAnimation {
    fn name(&self) -> &'static str {
        self.name
    }

    fn frame_count(&self) -> usize {
        self.scene().frame_count()
    }

    fn manifest(&self) -> Manifest<'_> {
        Box::new(self.scene().manifest((self.width, self.height)))
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        self.drawing.frame(index)
    }

    /// `ik SOLVER: how it ended`, one line per solver.
    fn summary(&self) -> Vec<String> {
        let runs = &self.scene().runs;
        runs.iter()
            .map(|run| format!("ik {}: {}", self.scene().run_key(run), run.status.label()))
            .collect()
    }
}

/// The averaging animation ([`super::mean::draw_frame`]).
pub struct MeanAnimation {
    scene: MeanScene,
    width: u32,
    height: u32,
}

impl MeanAnimation {
    /// `scene` at `width` x `height`.
    pub fn new(scene: MeanScene, width: u32, height: u32) -> Self {
        MeanAnimation { scene, width, height }
    }
}

impl Animation for MeanAnimation {
    fn name(&self) -> &'static str {
        "mean"
    }

    fn frame_count(&self) -> usize {
        self.scene.frame_count()
    }

    fn manifest(&self) -> Manifest<'_> {
        Box::new(self.scene.manifest((self.width, self.height)))
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        super::mean::draw_frame(&self.scene, index, self.width, self.height)
    }
}

/// The noise sweep of the averaging methods, `frames` frames from no noise to the sweep's
/// largest ([`super::mean::draw_sweep_frame`]).
pub struct SweepAnimation {
    sweep: NoiseSweep,
    frames: usize,
    width: u32,
    height: u32,
}

impl SweepAnimation {
    /// `sweep` in `frames` frames at `width` x `height`.
    pub fn new(sweep: NoiseSweep, frames: usize, width: u32, height: u32) -> Self {
        SweepAnimation {
            sweep,
            frames,
            width,
            height,
        }
    }
}

impl Animation for SweepAnimation {
    fn name(&self) -> &'static str {
        "mean_sweep"
    }

    fn frame_count(&self) -> usize {
        self.frames
    }

    fn manifest(&self) -> Manifest<'_> {
        Box::new(self.sweep.manifest((self.width, self.height), self.frames))
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        super::mean::draw_sweep_frame(&self.sweep, index, self.frames, self.width, self.height)
    }
}

/// The metrics picture: heat maps over the angle-axis ball and the sweep past pi
/// ([`super::metrics::draw_frame`]).
pub struct MetricsAnimation {
    scene: MetricsScene,
    width: u32,
    height: u32,
}

impl MetricsAnimation {
    /// `scene` at `width` x `height`.
    pub fn new(scene: MetricsScene, width: u32, height: u32) -> Self {
        MetricsAnimation { scene, width, height }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &MetricsScene {
        &self.scene
    }
}

impl Animation for MetricsAnimation {
    fn name(&self) -> &'static str {
        "metrics"
    }

    fn frame_count(&self) -> usize {
        self.scene.frame_count
    }

    fn manifest(&self) -> Manifest<'_> {
        Box::new(self.scene.manifest((self.width, self.height)))
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        super::metrics::draw_frame(&self.scene, index, self.width, self.height)
    }
}

/// Euler angles and gimbal lock ([`GimbalDrawing`], which lays the frame out once).
pub struct GimbalAnimation {
    drawing: GimbalDrawing,
    width: u32,
    height: u32,
}

impl GimbalAnimation {
    /// `scene` at `width` x `height`.
    pub fn new(scene: GimbalScene, width: u32, height: u32) -> Self {
        GimbalAnimation {
            drawing: GimbalDrawing::new(scene, width, height),
            width,
            height,
        }
    }

    /// The scene drawn.
    pub fn scene(&self) -> &GimbalScene {
        self.drawing.scene()
    }
}

impl Animation for GimbalAnimation {
    fn name(&self) -> &'static str {
        "gimbal"
    }

    fn frame_count(&self) -> usize {
        self.scene().frame_count
    }

    fn manifest(&self) -> Manifest<'_> {
        Box::new(self.scene().manifest((self.width, self.height)))
    }

    fn draw(&self, index: usize) -> Result<DrawList> {
        self.drawing.frame(index)
    }
}
