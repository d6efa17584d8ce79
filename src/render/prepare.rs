//! DrawList -> [`FramePlan`]: everything one frame uploads (uniforms, instances, tube rings,
//! 2D vertices) and the draw calls that use it, computed on the CPU with no GPU in sight.
//!
//! Depth layout of a frame (depth values in [0, 1], test `Less`): the overlay uses (0, 0.1),
//! scene `s` of `n` the slice below `1 - 0.9 s / n`, so later scenes and the overlay cover
//! earlier ones the way a painter would, with no depth clears between them. Each scene's
//! background quad sits at the far end of its slice.

use super::edges::{EdgeCandidates, EdgeView, Projected, ScreenEdges, push_visible_edges};
use super::gpu::{LitVertex, OverlayUniform, OverlayVertex, SceneUniform, linear_color};
use super::meshes::{LODS, MeshKind, MeshPool, PlacedMesh, lod_for};
use super::overlay::{push_glyph, push_polyline, push_quad};
use super::text_atlas::GlyphAtlas;
use super::tubes::{
    RIBBON_BELOW_PX, RIBBON_SIMPLIFY_TOLERANCE_PX, SIMPLIFY_TOLERANCE_PX, TubePointGpu, push_tube, sweep,
    sweep_ribbon,
};
use crate::Error;
use crate::draw::{Camera, DrawList, MeshInstance, Rect, Scene3d, Tube, perspective, text};
use nalgebra::{Matrix4, Point3, Vector3};

/// Depth below which the overlay lives.
pub const OVERLAY_DEPTH: f32 = 0.1;
/// Largest label size accepted, in pixels.
pub const MAX_LABEL_PX: f32 = 512.0;

/// One draw call inside a scene's viewport: `count` indices of the lit geometry from index
/// `first`, opaque (depth writes) or translucent (blended, no depth writes, already in back to
/// front order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneDraw {
    pub first: u32,
    pub count: u32,
    pub translucent: bool,
}

/// One scene's viewport, scissor, depth slice and draws.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenePlan {
    /// x, y, width, height in pixels.
    pub viewport: [f32; 4],
    /// x, y, width, height in whole pixels.
    pub scissor: [u32; 4],
    /// The depth slice [min, max] the scene's clip depth [0, 1] is mapped onto.
    pub depth_range: [f32; 2],
    /// Index of its block in the uniform buffer.
    pub uniform_index: u32,
    pub draws: Vec<SceneDraw>,
}

/// Everything one frame needs, reused between frames (vectors keep their capacity).
#[derive(Default)]
pub struct FramePlan {
    pub width: u32,
    pub height: u32,
    /// The clear colour, linear.
    pub clear: [f64; 4],
    pub uniforms: Vec<SceneUniform>,
    pub overlay_uniform: OverlayUniform,
    /// World-space vertices of every placed mesh and tube of the frame.
    pub lit_vertices: Vec<LitVertex>,
    pub lit_indices: Vec<u32>,
    /// Whether to find the visible 3D edges and fill [`FramePlan::edges`]
    /// ([`super::Antialiasing::Edges`]).
    pub antialias_edges: bool,
    /// The visible 3D edges of every scene ([`super::edges`]), in frame
    /// pixels.
    pub edges: ScreenEdges,
    /// Scratch: the edges of the scene being built that may show.
    edge_candidates: EdgeCandidates,
    /// Scratch: the scene's vertices projected into the frame.
    projected: Vec<Projected>,
    /// Scratch: the ring records of the tubes being swept.
    rings: Vec<TubePointGpu>,
    /// Scratch: the end caps of the tube being swept.
    caps: Vec<PlacedMesh>,
    /// Scratch: one scene's translucent items with their view depths, sorted back to front.
    translucent: Vec<(f32, Translucent)>,
    /// Scratch: the draw lists of the last frame's scenes, emptied, for this frame's scenes.
    spare_draws: Vec<Vec<SceneDraw>>,
    /// Scene backgrounds first ([`FramePlan::background_vertices`] of them), then rects, then
    /// strokes from [`FramePlan::stroke_first`] on.
    pub solid: Vec<OverlayVertex>,
    pub background_vertices: u32,
    pub stroke_first: u32,
    /// Glyph quads, drawn last without depth test.
    pub text: Vec<OverlayVertex>,
    pub scenes: Vec<ScenePlan>,
}

fn finite(values: &[f32]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn check_camera(c: &Camera, i: usize) -> crate::Result<()> {
    let ok = finite(&[
        c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z,
    ]);
    if !ok || (c.eye - c.target).norm() < 1e-9 {
        return Err(Error::input(format!(
            "scene {i}: the camera needs finite eye, target and up with eye != target (got eye {:?}, target {:?})",
            c.eye, c.target
        )));
    }
    if !(c.fov_y_deg > 0.5 && c.fov_y_deg < 179.0) {
        return Err(Error::input(format!(
            "scene {i}: the camera's vertical field of view must lie in (0.5, 179) degrees, got {}",
            c.fov_y_deg
        )));
    }
    Ok(())
}

/// The whole-pixel scissor of a viewport clipped to the image; `None` when nothing is left.
fn scissor(r: &Rect, width: u32, height: u32) -> Option<[u32; 4]> {
    let x0 = r.x.max(0.0).floor() as u32;
    let y0 = r.y.max(0.0).floor() as u32;
    let x1 = ((r.x + r.w).ceil().max(0.0) as u32).min(width);
    let y1 = ((r.y + r.h).ceil().max(0.0) as u32).min(height);
    (x1 > x0 && y1 > y0).then(|| [x0, y0, x1 - x0, y1 - y0])
}

/// A sphere (centre, radius) holding everything in a scene, or `None` for an empty one.
fn bounds(scene: &Scene3d) -> Option<(Point3<f32>, f32)> {
    let (mut lo, mut hi) = (Vector3::repeat(f32::INFINITY), Vector3::repeat(f32::NEG_INFINITY));
    let mut add = |c: Vector3<f32>, r: f32| {
        lo = lo.inf(&(c - Vector3::repeat(r)));
        hi = hi.sup(&(c + Vector3::repeat(r)));
    };
    for m in &scene.meshes {
        let kind = MeshKind::of(m.shape);
        let c = kind.centre();
        let centre = m.transform.transform_point(&Point3::new(c[0], c[1], c[2]));
        let scale = (0..3)
            .map(|j| m.transform.fixed_view::<3, 1>(0, j).norm())
            .fold(0.0, f32::max);
        add(centre.coords, scale * kind.bounding_radius());
    }
    for t in &scene.tubes {
        for p in &t.points {
            add(p.coords, t.radius);
        }
    }
    (lo.x <= hi.x).then(|| {
        let c = (lo + hi) * 0.5;
        (Point3::from(c), ((hi - lo) * 0.5).norm().max(1e-6))
    })
}

/// The camera uniform of a scene: a right-handed look-at view and a perspective projection
/// with clip depth in [0, 1], near and far planes fitted around the scene's bounding sphere.
pub fn scene_uniform(camera: &Camera, aspect: f32, bounds: Option<(Point3<f32>, f32)>) -> SceneUniform {
    let forward = (camera.target - camera.eye).normalize();
    let mut up = camera.up.try_normalize(1e-9).unwrap_or(Vector3::z());
    if forward.cross(&up).norm() < 1e-4 {
        up = if forward.z.abs() < 0.9 {
            Vector3::z()
        } else {
            Vector3::y()
        };
    }
    let view = Matrix4::look_at_rh(&camera.eye, &camera.target, &up);
    let (near, far) = match bounds {
        Some((c, r)) => {
            let d = (c - camera.eye).dot(&forward);
            let far = ((d + r) * 1.01 + 1e-4).max(1e-3);
            let near = ((d - r) * 0.99).max(far * 1e-3).min(far * 0.5);
            (near, far)
        }
        None => (0.01, 100.0),
    };
    // The projection of Camera::view_projection; the near and far planes are fitted to the scene
    // instead (tighter depth), which leaves x, y and w, so the picture, the same.
    let vp = perspective(camera.fov_y_deg, aspect, near, far) * view;
    let right = forward.cross(&up).normalize();
    let cam_up = right.cross(&forward);
    // Key light from above-left of the camera, a little in front of the objects.
    let key = (-0.45 * right + 0.8 * cam_up - 0.45 * forward).normalize();
    let mut view_proj = [[0.0; 4]; 4];
    for (j, col) in view_proj.iter_mut().enumerate() {
        for (i, v) in col.iter_mut().enumerate() {
            *v = vp[(i, j)];
        }
    }
    SceneUniform {
        view_proj,
        eye: [camera.eye.x, camera.eye.y, camera.eye.z, 1.0],
        key_dir: [key.x, key.y, key.z, 0.0],
        pad: [[0.0; 4]; 10],
    }
}

/// A mesh instance as rows of its 3x4 affine part and its linear colour.
fn placed(m: &MeshInstance) -> PlacedMesh {
    let t = &m.transform;
    let rows = [0, 1, 2].map(|r| [t[(r, 0)], t[(r, 1)], t[(r, 2)], t[(r, 3)]]);
    PlacedMesh {
        rows,
        color: linear_color(m.color),
    }
}

/// Records the draw of indices `first..end` of the frame's lit geometry, unless it is empty.
fn push_draw(draws: &mut Vec<SceneDraw>, first: u32, end: u32, translucent: bool) {
    if end > first {
        draws.push(SceneDraw {
            first,
            count: end - first,
            translucent,
        });
    }
}

/// What a ribbon needs of the camera: where it is, where it looks, and the world size of one
/// pixel at unit depth.
struct RibbonView {
    eye: Point3<f32>,
    forward: Vector3<f32>,
    units_per_px_at_unit_depth: f32,
}

/// Pixels per world unit at unit view depth in `scene`'s viewport: (h / 2) / tan(fov_y / 2).
fn px_per_unit_at_unit_depth(scene: &Scene3d) -> f32 {
    0.5 * scene.viewport.h / (0.5 * scene.camera.fov_y_deg.to_radians()).tan()
}

fn view_depth(eye: &Point3<f32>, forward: &Vector3<f32>, p: &Point3<f32>) -> f32 {
    (p - eye).dot(forward)
}

/// A translucent item waiting for the back-to-front sort: a placed mesh with its kind and level
/// of detail, or the index of a tube in its scene.
enum Translucent {
    Mesh(PlacedMesh, MeshKind, usize),
    Tube(usize),
}

impl FramePlan {
    /// Fills the plan from `list`, rasterising new glyphs into `atlas`.
    pub fn build(&mut self, list: &DrawList, pool: &MeshPool, atlas: &mut GlyphAtlas) -> crate::Result<()> {
        self.width = list.width;
        self.height = list.height;
        let bg = linear_color(list.background);
        // Premultiplied (the target blends premultiplied, readback::unpremultiply): a transparent
        // background clears to (0, 0, 0, 0).
        let a = bg[3] as f64;
        self.clear = [bg[0] as f64 * a, bg[1] as f64 * a, bg[2] as f64 * a, a];
        self.uniforms.clear();
        self.lit_vertices.clear();
        self.lit_indices.clear();
        self.edges.clear();
        self.solid.clear();
        self.text.clear();
        self.spare_draws.extend(self.scenes.drain(..).map(|s| s.draws));
        self.overlay_uniform = OverlayUniform {
            target_size: [list.width as f32, list.height as f32],
            pad: [0.0; 2],
        };

        let n = list.scenes.len().max(1) as f32;
        let slice = (1.0 - OVERLAY_DEPTH) / n;
        for (i, scene) in list.scenes.iter().enumerate() {
            check_camera(&scene.camera, i)?;
            let v = &scene.viewport;
            if !finite(&[v.x, v.y, v.w, v.h]) {
                return Err(Error::input(format!(
                    "scene {i}: the viewport {v:?} has a non-finite value"
                )));
            }
            // wgpu needs the viewport inside the target; a scene partly outside the image would
            // need an off-centre projection, which no layout here asks for.
            let (w, h) = (list.width as f32, list.height as f32);
            if v.x < -0.5 || v.y < -0.5 || v.x + v.w > w + 0.5 || v.y + v.h > h + 0.5 {
                return Err(Error::input(format!(
                    "scene {i}: the viewport {v:?} reaches outside the {}x{} image; keep viewports inside it",
                    list.width, list.height
                )));
            }
            let Some(sc) = scissor(v, list.width, list.height) else {
                continue;
            };
            let (vx0, vy0) = (v.x.max(0.0), v.y.max(0.0));
            let (vx1, vy1) = ((v.x + v.w).min(w), (v.y + v.h).min(h));
            let hi = 1.0 - i as f32 * slice;
            let lo = hi - slice;
            let far_end = hi - 1e-6;
            if let Some(c) = scene.background {
                push_quad(
                    &mut self.solid,
                    [sc[0] as f32, sc[1] as f32],
                    [(sc[0] + sc[2]) as f32, (sc[1] + sc[3]) as f32],
                    [[0.0; 2]; 2],
                    far_end,
                    linear_color(c),
                );
            }
            let uniform_index = self.uniforms.len() as u32;
            let uniform = scene_uniform(&scene.camera, v.w / v.h, bounds(scene));
            self.uniforms.push(uniform);
            let mut draws = self.spare_draws.pop().unwrap_or_default();
            draws.clear();
            let first_vertex = self.lit_vertices.len() as u32;
            self.edge_candidates.clear();
            self.build_scene(scene, i, pool, &mut draws)?;
            let viewport = [vx0, vy0, vx1 - vx0, vy1 - vy0];
            let depth_range = [lo + 1e-5, far_end - 1e-5];
            if self.antialias_edges {
                let px_per_unit = px_per_unit_at_unit_depth(scene);
                let view = EdgeView::of(scene, &uniform, viewport, depth_range, px_per_unit);
                push_visible_edges(
                    &view,
                    &self.lit_vertices,
                    first_vertex,
                    &self.lit_indices,
                    &self.edge_candidates,
                    sc,
                    &mut self.projected,
                    &mut self.edges,
                );
            }
            self.scenes.push(ScenePlan {
                viewport,
                scissor: sc,
                depth_range,
                uniform_index,
                draws,
            });
        }
        self.background_vertices = self.solid.len() as u32;

        let o = &list.overlay;
        let items = (o.rects.len() + o.lines.len()) as f32;
        let z = |k: usize| OVERLAY_DEPTH * (1.0 - (k as f32 + 1.0) / (items + 2.0));
        for (k, (r, c)) in o.rects.iter().enumerate() {
            if !finite(&[r.x, r.y, r.w, r.h]) {
                return Err(Error::input(format!(
                    "overlay rect {k} {r:?} has a non-finite value"
                )));
            }
            if r.w > 0.0 && r.h > 0.0 {
                push_quad(
                    &mut self.solid,
                    [r.x, r.y],
                    [r.x + r.w, r.y + r.h],
                    [[0.0; 2]; 2],
                    z(k),
                    linear_color(*c),
                );
            }
        }
        self.stroke_first = self.solid.len() as u32;
        for (k, l) in o.lines.iter().enumerate() {
            if !finite(&[l.width]) || !l.points.iter().all(|p| finite(p)) {
                return Err(Error::input(format!(
                    "overlay line {k} has a non-finite point or width"
                )));
            }
            if l.width > 0.0 {
                push_polyline(
                    &mut self.solid,
                    &l.points,
                    l.width,
                    z(o.rects.len() + k),
                    linear_color(l.color),
                );
            }
        }
        for (k, label) in o.labels.iter().enumerate() {
            let size_ok = label.size_px > 0.0 && label.size_px <= MAX_LABEL_PX;
            if !size_ok || !finite(&label.pos) {
                return Err(Error::input(format!(
                    "label {k} ({:?}) needs a finite position and a size in (0, {MAX_LABEL_PX}] px, got {} px",
                    label.text, label.size_px
                )));
            }
            let color = linear_color(label.color);
            for g in text::layout(label) {
                if let Some(q) = atlas.quad(&g, label.weight, label.size_px)? {
                    push_glyph(&mut self.text, &q, color);
                }
            }
        }
        Ok(())
    }

    /// The lit geometry of one scene, its draws appended to `draws`: one opaque draw, then one
    /// translucent draw with the translucent meshes and tubes back to front (by the view depth of
    /// their centres).
    fn build_scene(
        &mut self,
        scene: &Scene3d,
        index: usize,
        pool: &MeshPool,
        draws: &mut Vec<SceneDraw>,
    ) -> crate::Result<()> {
        let eye = scene.camera.eye;
        let forward = (scene.camera.target - eye).normalize();
        let mut translucent = std::mem::take(&mut self.translucent);
        translucent.clear();
        let opaque_first = self.lit_indices.len() as u32;
        let px_per_unit = px_per_unit_at_unit_depth(scene);
        for (k, m) in scene.meshes.iter().enumerate() {
            if !m.transform.iter().all(|v| v.is_finite()) {
                return Err(Error::input(format!(
                    "scene {index}: mesh {k} has a non-finite transform"
                )));
            }
            let kind = MeshKind::of(m.shape);
            let c = kind.centre();
            let centre = m.transform.transform_point(&Point3::new(c[0], c[1], c[2]));
            let depth = view_depth(&eye, &forward, &centre);
            // Level of detail from the on-screen radius of the round cross-section (x and y).
            let radius = (0..2)
                .map(|j| m.transform.fixed_view::<3, 1>(0, j).norm())
                .fold(0.0, f32::max);
            let near = depth - radius * kind.bounding_radius();
            let lod = if near > 1e-6 {
                lod_for(radius * px_per_unit / near)
            } else {
                LODS.len() - 1
            };
            if m.color[3] < 1.0 {
                translucent.push((depth, Translucent::Mesh(placed(m), kind, lod)));
            } else {
                pool.expand(
                    kind,
                    lod,
                    &placed(m),
                    &mut self.lit_vertices,
                    &mut self.lit_indices,
                    &mut self.edge_candidates,
                );
            }
        }
        // A tube's on-screen scale at its nearest point: pixels per world unit there.
        let nearest_px_per_unit = |t: &Tube| {
            let nearest = t
                .points
                .iter()
                .map(|p| view_depth(&eye, &forward, p))
                .fold(f32::INFINITY, f32::min);
            px_per_unit / nearest.max(1e-6)
        };
        let view = RibbonView {
            eye,
            forward,
            units_per_px_at_unit_depth: 1.0 / px_per_unit,
        };
        for (k, t) in scene.tubes.iter().enumerate() {
            if !finite(&[t.radius]) || !t.points.iter().all(|p| p.iter().all(|v| v.is_finite())) {
                return Err(Error::input(format!(
                    "scene {index}: tube {k} has a non-finite point or radius"
                )));
            }
            // The radius is finite here, so this also skips no NaN.
            if t.radius <= 0.0 || t.points.is_empty() {
                continue;
            }
            if t.color[3] < 1.0 {
                let c = t.points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / t.points.len() as f32;
                translucent.push((view_depth(&eye, &forward, &Point3::from(c)), Translucent::Tube(k)));
            } else {
                self.push_tube_geometry(t, nearest_px_per_unit(t), &view, pool);
            }
        }
        push_draw(draws, opaque_first, self.lit_indices.len() as u32, false);
        // Back to front; the stable sort keeps the list order for equal depths.
        translucent.sort_by(|a, b| b.0.total_cmp(&a.0));
        let translucent_first = self.lit_indices.len() as u32;
        for (_, item) in translucent.drain(..) {
            match item {
                Translucent::Mesh(m, kind, lod) => pool.expand(
                    kind,
                    lod,
                    &m,
                    &mut self.lit_vertices,
                    &mut self.lit_indices,
                    &mut self.edge_candidates,
                ),
                Translucent::Tube(k) => {
                    let t = &scene.tubes[k];
                    self.push_tube_geometry(t, nearest_px_per_unit(t), &view, pool)
                }
            }
        }
        self.translucent = translucent;
        push_draw(draws, translucent_first, self.lit_indices.len() as u32, true);
        Ok(())
    }

    /// Appends a tube whose nearest point is drawn at `px_per_unit` pixels per world unit: a
    /// ribbon when it is thinner than [`RIBBON_BELOW_PX`] on screen, else a swept circle with
    /// hemispherical caps, its polyline simplified to [`RIBBON_SIMPLIFY_TOLERANCE_PX`] or
    /// [`SIMPLIFY_TOLERANCE_PX`] on screen. (A ribbon costs 2 triangles per segment, a swept
    /// circle 2 x [`TUBE_SIDES`](super::meshes::TUBE_SIDES).)
    fn push_tube_geometry(&mut self, t: &Tube, px_per_unit: f32, view: &RibbonView, pool: &MeshPool) {
        self.rings.clear();
        self.caps.clear();
        let ribbon = t.radius * px_per_unit < RIBBON_BELOW_PX;
        let tolerance_px = if ribbon {
            RIBBON_SIMPLIFY_TOLERANCE_PX
        } else {
            SIMPLIFY_TOLERANCE_PX
        };
        let tolerance = tolerance_px / px_per_unit;
        push_tube(
            t,
            linear_color(t.color),
            tolerance,
            &mut self.rings,
            &mut self.caps,
        );
        if ribbon {
            sweep_ribbon(
                &self.rings,
                &view.eye,
                &view.forward,
                view.units_per_px_at_unit_depth,
                &mut self.lit_vertices,
                &mut self.lit_indices,
                &mut self.edge_candidates,
            );
        } else {
            sweep(
                &self.rings,
                &mut self.lit_vertices,
                &mut self.lit_indices,
                &mut self.edge_candidates,
            );
            for c in &self.caps {
                pool.expand(
                    MeshKind::Cap,
                    0,
                    c,
                    &mut self.lit_vertices,
                    &mut self.lit_indices,
                    &mut self.edge_candidates,
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::TextStyle;
    use crate::draw::primitives::{sphere, triad, wire_sphere};
    use nalgebra::Matrix3;

    fn list() -> DrawList {
        let mut l = DrawList::new(320, 180, [1.0; 4]);
        let cam = Camera::orbit(Point3::origin(), 4.0, 30.0, 20.0, 35.0);
        let mut s = Scene3d::new(Rect::new(0.0, 0.0, 160.0, 180.0), cam);
        s.background = Some([0.9, 0.9, 0.9, 1.0]);
        s.meshes
            .extend(triad(Point3::origin(), &Matrix3::identity(), 1.0, 0.03, 1.0));
        s.meshes
            .push(sphere(Point3::new(0.0, 0.0, 1.0), 0.2, [0.2, 0.3, 0.9, 0.4]));
        s.meshes
            .push(sphere(Point3::new(0.0, 0.0, -1.0), 0.2, [0.2, 0.3, 0.9, 0.4]));
        s.tubes.extend(wire_sphere(1.0, 3, 4, 0.01, [0.5, 0.5, 0.5, 0.3]));
        l.scenes.push(s.clone());
        s.viewport = Rect::new(160.0, 0.0, 160.0, 180.0);
        l.scenes.push(s);
        l.overlay
            .text("slerp", [10.0, 10.0], TextStyle::bold(14.0, [0.0, 0.0, 0.0, 1.0]));
        l.overlay
            .line(vec![[0.0, 170.0], [300.0, 170.0]], 2.0, [0.0, 0.0, 0.0, 1.0]);
        l
    }

    #[test]
    fn translucent_draws_come_after_opaque_ones_sorted_back_to_front() {
        let mut plan = FramePlan::default();
        plan.build(&list(), &MeshPool::build(), &mut GlyphAtlas::new(2048))
            .unwrap();
        assert_eq!(plan.scenes.len(), 2);
        let draws = &plan.scenes[0].draws;
        assert_eq!(draws.len(), 2);
        assert!(!draws[0].translucent && draws[1].translucent);
        assert_eq!(draws[0].first + draws[0].count, draws[1].first);
        // The camera is above the equator: the translucent sphere at z = -1 is further, so its
        // vertices come before those of the sphere at z = +1 in the translucent draw.
        let translucent =
            &plan.lit_indices[draws[1].first as usize..(draws[1].first + draws[1].count) as usize];
        let blue = |i: &&u32| plan.lit_vertices[**i as usize].color[3] == 0.4;
        let first_blue = plan.lit_vertices[*translucent.iter().find(blue).unwrap() as usize].position;
        let last_blue = plan.lit_vertices[*translucent.iter().rfind(blue).unwrap() as usize].position;
        assert!(
            first_blue[2] < -0.5 && last_blue[2] > 0.5,
            "{first_blue:?} then {last_blue:?}"
        );
        // Later scenes get nearer depth slices; backgrounds sit at the far end of theirs.
        let (a, b) = (plan.scenes[0].depth_range, plan.scenes[1].depth_range);
        assert!(b[1] < a[0] && a[0] < a[1] && b[0] > OVERLAY_DEPTH);
        assert_eq!(plan.background_vertices, 12, "two background quads");
        assert!(!plan.text.is_empty() && plan.solid.len() > 6);
    }

    #[test]
    fn the_projection_keeps_the_scene_between_near_and_far() {
        let l = list();
        let s = &l.scenes[0];
        let u = scene_uniform(&s.camera, 160.0 / 180.0, bounds(s));
        let vp = Matrix4::from_fn(|i, j| u.view_proj[j][i]);
        for p in [
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(-1.0, 0.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
            Point3::origin(),
        ] {
            let c = vp * p.to_homogeneous();
            let z = c.z / c.w;
            assert!(z > 0.0 && z < 1.0, "{p:?} -> depth {z}");
        }
        // The target projects to the centre of the viewport.
        let c = vp * Point3::origin().to_homogeneous();
        assert!((c.x / c.w).abs() < 1e-5 && (c.y / c.w).abs() < 1e-5);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let mut l = list();
        l.scenes[0].camera.fov_y_deg = 0.0;
        assert!(
            FramePlan::default()
                .build(&l, &MeshPool::build(), &mut GlyphAtlas::new(2048))
                .is_err()
        );
        let mut l = list();
        l.scenes[0].meshes[0].transform[(0, 0)] = f32::NAN;
        assert!(
            FramePlan::default()
                .build(&l, &MeshPool::build(), &mut GlyphAtlas::new(2048))
                .is_err()
        );
        let mut l = list();
        l.overlay.labels[0].size_px = -3.0;
        assert!(
            FramePlan::default()
                .build(&l, &MeshPool::build(), &mut GlyphAtlas::new(2048))
                .is_err()
        );
    }
}
