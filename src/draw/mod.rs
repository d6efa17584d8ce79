//! Frame state -> [`DrawList`]: what a frame shows, as plain data with no GPU in it, so that it
//! can be built and tested anywhere. The renderer ([`crate::render`]) is the only consumer.
//!
//! Coordinates: 3D scenes are in world units, z up, right-handed. The overlay is in pixels with
//! the origin at the top-left corner of the image, y down. Colours are sRGB (as they appear on
//! screen) in [0, 1] with straight alpha; alpha < 1 makes a shape translucent.
//!
//! | file | content |
//! |------|---------|
//! | [`animation`] | the [`animation::Animation`] trait: a mode's scene drawn at one size, one per mode |
//! | [`identity`] | the registry of display identity: each method's, solver's and metric's label and colour; the palette |
//! | [`check`] | the layout check on a [`DrawList`]: text boxes apart, inside their panels and the image |
//! | [`fit`] | the smallest `--size` a layout fits, for the message when it does not |
//! | [`header`] | the header row of every layout: title left, status right |
//! | [`primitives`] | shapes placed between two points, arrows, frame triads, spheres, grids |
//! | [`style`] | house style: background, ink, guides, sizes scaled to the image height |
//! | [`sphere_view`] | the camera and unit-sphere backdrop of every frames-at-the-origin view |
//! | [`interp`] | the interpolation comparison layout (also winding) |
//! | [`mean`] | the rotation-averaging layout and its noise sweep |
//! | [`metrics`] | the metrics layout: heat maps over the angle-axis ball, the angle sweep |
//! | [`ik`] | the inverse-kinematics layout: chain panels and the residual plot |
//! | [`gimbal`] | Euler angles and gimbal lock: the rings, the Euler-rate map's singular values, three triples of one rotation, the (0, 2 pi) dial |
//! | [`se3`] | a rigid motion: the lecture's twist path and the SE(3) screw, the screw axis, the paths' distance |
//! | [`still`] | still comparison figures: one row per method or solver, one column per λ or iteration |
//! | [`labels`] | labels beside points, placed without overlaps (leader lines where moved) |
//! | [`plot`] | 2D plot panels (axes, nice ticks, curves, legend, cursor) as overlay data |
//! | [`text`] | the shipped font (DejaVu Sans), text measurement and glyph layout |
//! | [`theme`] | `--theme light|dark` and `--background opaque|transparent`: every colour of a finished frame |

pub mod animation;
pub mod check;
pub mod fit;
pub mod gimbal;
pub mod header;
pub mod identity;
pub mod ik;
pub mod interp;
pub mod jacobian;
pub mod labels;
pub mod mean;
pub mod metrics;
pub mod null_space;
pub mod plot;
pub mod primitives;
pub mod se3;
pub mod sphere_view;
pub mod still;
pub mod style;
pub mod text;
pub mod theme;

pub use text::TextStyle;

use nalgebra::{Matrix4, Point3, Vector3};

/// sRGB colour with straight alpha, each channel in [0, 1].
pub type Color = [f32; 4];

/// The axis colours of every frame triad: x red, y green, z blue.
pub const AXIS_COLORS: [Color; 3] = [
    [0.86, 0.15, 0.15, 1.0],
    [0.10, 0.62, 0.20, 1.0],
    [0.12, 0.32, 0.88, 1.0],
];

/// An axis-aligned rectangle in pixels, top-left origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x: f32,
    pub y: f32,
    pub w: f32,
    pub h: f32,
}

impl Rect {
    pub fn new(x: f32, y: f32, w: f32, h: f32) -> Self {
        Rect { x, y, w, h }
    }
}

/// A perspective camera looking from `eye` at `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Point3<f32>,
    pub target: Point3<f32>,
    pub up: Vector3<f32>,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
}

/// The right-handed perspective projection with clip depth in [0, 1] (wgpu's convention): with
/// f = 1 / tan(fov_y / 2), view-space (x, y, z) maps to clip (f x / aspect, f y,
/// (far z + near far) / (near - far), -z), so z = -near lands at depth 0 and z = -far at 1.
pub fn perspective(fov_y_deg: f32, aspect: f32, near: f32, far: f32) -> Matrix4<f32> {
    let f = 1.0 / (fov_y_deg.to_radians() / 2.0).tan();
    #[rustfmt::skip]
    let proj = Matrix4::new(
        f / aspect, 0.0, 0.0, 0.0,
        0.0, f, 0.0, 0.0,
        0.0, 0.0, far / (near - far), near * far / (near - far),
        0.0, 0.0, -1.0, 0.0,
    );
    proj
}

impl Camera {
    /// A camera on a sphere of radius `distance` around `target` (z up): `azimuth_deg` is measured
    /// in the x-y plane from +x towards +y, `elevation_deg` above that plane.
    pub fn orbit(
        target: Point3<f32>,
        distance: f32,
        azimuth_deg: f32,
        elevation_deg: f32,
        fov_y_deg: f32,
    ) -> Self {
        Camera {
            eye: target + Self::orbit_direction(azimuth_deg, elevation_deg) * distance,
            target,
            up: Vector3::z(),
            fov_y_deg,
        }
    }

    /// The orbit camera at `azimuth_deg`, `elevation_deg` (as in [`Camera::orbit`]) that sees
    /// every one of `points` inside `fill` of a viewport of `aspect` = width / height, as close
    /// as that allows, aimed so that the points' projection is centred.
    ///
    /// With forward f, right r, up u and the eye at c - d f, a point at view coordinates
    /// (x, y, z) = (r, u, f) . (p - c) lands at x / ((d + z) tan(fov_x / 2)) in normalised
    /// coordinates, so d = max over p of max(|x| / (fill tan(fov_x / 2)), |y| / (fill tan(fov_y / 2))) - z;
    /// the centre c starts at the points' bounding box centre and moves once by the middle of
    /// their normalised extent.
    pub fn framing(
        points: &[Point3<f32>],
        azimuth_deg: f32,
        elevation_deg: f32,
        fov_y_deg: f32,
        aspect: f32,
        fill: f32,
    ) -> Self {
        let forward = -Self::orbit_direction(azimuth_deg, elevation_deg);
        let right = forward.cross(&Vector3::z()).normalize();
        let up = right.cross(&forward);
        let ty = (fov_y_deg.to_radians() / 2.0).tan();
        let tx = ty * aspect;
        let (lo, hi) = points.iter().fold(
            (Vector3::repeat(f32::MAX), Vector3::repeat(f32::MIN)),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        let mut center = if points.is_empty() {
            Point3::origin()
        } else {
            Point3::from((lo + hi) * 0.5)
        };
        let view = |c: &Point3<f32>, p: &Point3<f32>| {
            let v = p - c;
            (right.dot(&v), up.dot(&v), forward.dot(&v))
        };
        let distance = |c: &Point3<f32>| {
            points.iter().fold(1e-3_f32, |d, p| {
                let (x, y, z) = view(c, p);
                d.max((x.abs() / (fill * tx)).max(y.abs() / (fill * ty)) - z)
            })
        };
        let d = distance(&center);
        let (mut xr, mut yr) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
        for p in points {
            let (x, y, z) = view(&center, p);
            let (nx, ny) = (x / ((d + z) * tx), y / ((d + z) * ty));
            xr = (xr.0.min(nx), xr.1.max(nx));
            yr = (yr.0.min(ny), yr.1.max(ny));
        }
        if !points.is_empty() {
            center += right * (0.5 * (xr.0 + xr.1) * d * tx) + up * (0.5 * (yr.0 + yr.1) * d * ty);
        }
        Camera::orbit(center, distance(&center), azimuth_deg, elevation_deg, fov_y_deg)
    }

    /// The unit vector from an orbit camera's target to its eye:
    /// (cos el cos az, cos el sin az, sin el), angles in degrees as in [`Camera::orbit`].
    pub fn orbit_direction(azimuth_deg: f32, elevation_deg: f32) -> Vector3<f32> {
        let (az, el) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin())
    }

    /// The world -> clip-space matrix for a viewport of `aspect` = width / height: a right-handed
    /// look-at view and a perspective projection with depth in [0, 1] (wgpu's convention),
    /// near and far planes at 1/20 and 20 times the eye-target distance.
    pub fn view_projection(&self, aspect: f32) -> Matrix4<f32> {
        let distance = (self.eye - self.target).norm().max(1e-6);
        let view = Matrix4::look_at_rh(&self.eye, &self.target, &self.up);
        let (near, far) = (distance / 20.0, distance * 20.0);
        perspective(self.fov_y_deg, aspect, near, far) * view
    }

    /// Where the world point `p` lands in `viewport`, in image pixels (top-left origin);
    /// `None` behind the camera.
    pub fn project(&self, p: &Point3<f32>, viewport: &Rect) -> Option<[f32; 2]> {
        let clip = self.view_projection(viewport.w / viewport.h) * p.to_homogeneous();
        if clip.w <= 1e-6 {
            return None;
        }
        let (x, y) = (clip.x / clip.w, clip.y / clip.w);
        Some([
            viewport.x + (x + 1.0) * 0.5 * viewport.w,
            viewport.y + (1.0 - y) * 0.5 * viewport.h,
        ])
    }
}

/// The unit shapes the renderer has meshes for. Each is defined in its own local frame:
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    /// Radius 1, from z = 0 to z = 1.
    Cylinder,
    /// Base of radius 1 at z = 0, apex at z = 1.
    Cone,
    /// Radius 1, centred at the origin.
    Sphere,
    /// The cube [-1, 1]^3.
    Cube,
    /// A bone: an octahedron from (0, 0, 0) to (0, 0, 1) whose widest square section, of
    /// half-width 1 in x and y, lies at z = 0.2.
    Bone,
}

/// One placed shape: `transform` maps the unit shape's frame into the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshInstance {
    pub shape: Shape,
    pub transform: Matrix4<f32>,
    pub color: Color,
}

/// A thick 3D polyline drawn as geometry with round caps and joins, `radius` in world units.
#[derive(Clone, Debug, PartialEq)]
pub struct Tube {
    pub points: Vec<Point3<f32>>,
    pub radius: f32,
    pub color: Color,
}

/// One 3D view: a camera looking at meshes and tubes, drawn into `viewport`.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene3d {
    pub viewport: Rect,
    pub camera: Camera,
    /// Filled behind the scene inside the viewport; `None` keeps the image background.
    pub background: Option<Color>,
    pub meshes: Vec<MeshInstance>,
    pub tubes: Vec<Tube>,
}

impl Scene3d {
    pub fn new(viewport: Rect, camera: Camera) -> Self {
        Scene3d {
            viewport,
            camera,
            background: None,
            meshes: Vec::new(),
            tubes: Vec::new(),
        }
    }
}

/// A thick 2D polyline in pixels with round caps and joins, `width` in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline2d {
    pub points: Vec<[f32; 2]>,
    pub width: f32,
    pub color: Color,
}

/// Which point of a label's box `Label::pos` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    TopLeft,
    TopCenter,
    TopRight,
    CenterLeft,
    Center,
    CenterRight,
    BottomLeft,
    BottomCenter,
    BottomRight,
}

/// Font weight of a label.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Weight {
    Regular,
    Bold,
}

/// A line of text in pixels. `size_px` is the font's line height (ascent - descent), about
/// 1.16 times its em size for DejaVu Sans; the box is the advance width by that height.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub text: String,
    pub pos: [f32; 2],
    pub anchor: Anchor,
    pub size_px: f32,
    pub weight: Weight,
    pub color: Color,
    /// The panel of [`Overlay::panels`] the label belongs to and must stay inside; `None`: the
    /// image itself. [`Overlay::text`] sets it to the panel open at the time.
    pub panel: Option<usize>,
}

/// A region of a layout that holds text: a header, a plot, a 3D panel with its strips, a legend.
/// Nothing draws it; it states where its labels (and its child panels) must stay, so that a
/// layout can be checked on the [`DrawList`] alone ([`check`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// What it is, for messages: "header", "plot", ...
    pub name: String,
    pub rect: Rect,
    /// The panel it lies in (an index into [`Overlay::panels`]); `None`: the image.
    pub parent: Option<usize>,
}

/// The 2D layer drawn over every 3D scene, in painter's order: rectangles, then lines, then text.
/// `panels` and `open` only record the layout's structure ([`Panel`]); they draw nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    pub rects: Vec<(Rect, Color)>,
    pub lines: Vec<Polyline2d>,
    pub labels: Vec<Label>,
    pub panels: Vec<Panel>,
    /// The panel that labels added now belong to ([`Overlay::open`]).
    pub open: Option<usize>,
}

/// What [`Overlay::open`] returns, for [`Overlay::close`]: the panel open before.
#[must_use = "close the panel with Overlay::close"]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Opened(Option<usize>);

impl Overlay {
    /// Adds a label of `text` at `pos` in `style`, in the open panel.
    pub fn text(&mut self, text: impl Into<String>, pos: [f32; 2], style: text::TextStyle) {
        let label = style.label(text, pos);
        self.push_label(label);
    }

    /// Adds `label` in the open panel.
    pub fn push_label(&mut self, label: Label) {
        self.labels.push(Label {
            panel: self.open,
            ..label
        });
    }

    /// Opens a panel `name` at `rect` inside the one open now: labels added until
    /// [`Overlay::close`] belong to it.
    pub fn open(&mut self, name: impl Into<String>, rect: Rect) -> Opened {
        self.panels.push(Panel {
            name: name.into(),
            rect,
            parent: self.open,
        });
        let before = Opened(self.open);
        self.open = Some(self.panels.len() - 1);
        before
    }

    /// Closes the panel [`Overlay::open`] opened: the one open before it is open again.
    pub fn close(&mut self, opened: Opened) {
        self.open = opened.0;
    }

    /// Adds a polyline.
    pub fn line(&mut self, points: Vec<[f32; 2]>, width: f32, color: Color) {
        self.lines.push(Polyline2d { points, width, color });
    }
}

/// Everything one frame shows: the image size, its background, 3D scenes (each in its own
/// viewport), and a 2D overlay on top.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawList {
    pub width: u32,
    pub height: u32,
    pub background: Color,
    pub scenes: Vec<Scene3d>,
    pub overlay: Overlay,
}

impl DrawList {
    pub fn new(width: u32, height: u32, background: Color) -> Self {
        DrawList {
            width,
            height,
            background,
            scenes: Vec::new(),
            overlay: Overlay::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every point projects inside `fill` of the viewport, and the extremes touch it.
    #[test]
    fn a_framing_camera_sees_every_point_inside_the_fill() {
        let points: Vec<Point3<f32>> = [
            [0.0, 0.0, 0.0],
            [1.2, 1.2, 0.3],
            [1.3, -0.2, 0.6],
            [0.6, 0.3, 0.2],
            [-0.4, 0.1, 0.9],
        ]
        .iter()
        .map(|p| Point3::from(*p))
        .collect();
        for aspect in [0.6_f32, 1.0, 1.8] {
            let viewport = Rect::new(10.0, 20.0, 300.0 * aspect, 300.0);
            let camera = Camera::framing(&points, -58.0, 24.0, 30.0, aspect, 0.8);
            let mut widest = 0.0_f32;
            for p in &points {
                let [x, y] = camera.project(p, &viewport).expect("in front");
                let nx = (x - viewport.x) / viewport.w * 2.0 - 1.0;
                let ny = (y - viewport.y) / viewport.h * 2.0 - 1.0;
                assert!(
                    nx.abs() <= 0.8 + 1e-3 && ny.abs() <= 0.8 + 1e-3,
                    "aspect {aspect}: {p} at {nx}, {ny}"
                );
                widest = widest.max(nx.abs()).max(ny.abs());
            }
            assert!(widest > 0.7, "aspect {aspect}: the points fill only {widest}");
        }
    }
}
