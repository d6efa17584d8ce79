//! DrawList -> [`FramePlan`]: everything one frame uploads (uniforms, instances, tube rings,
//! 2D vertices) and the draw calls that use it, computed on the CPU with no GPU in sight.
//!
//! Depth layout of a frame (depth values in [0, 1], test `Less`): the overlay uses (0, 0.1),
//! scene `s` of `n` the slice below `1 - 0.9 s / n`, so later scenes and the overlay cover
//! earlier ones the way a painter would, with no depth clears between them. Each scene's
//! background quad sits at the far end of its slice.

use super::gpu::{MeshInstanceGpu, OverlayUniform, OverlayVertex, SceneUniform, TubePointGpu, linear_color};
use super::meshes::MeshKind;
use super::overlay::{push_glyph, push_polyline, push_quad};
use super::text_atlas::GlyphAtlas;
use super::tubes::push_tube;
use crate::Error;
use crate::draw::{Camera, DrawList, MeshInstance, Rect, Scene3d, Tube, text};
use nalgebra::{Matrix4, Point3, Vector3};

/// Depth below which the overlay lives.
pub const OVERLAY_DEPTH: f32 = 0.1;
/// Largest label size accepted, in pixels.
pub const MAX_LABEL_PX: f32 = 512.0;

/// One draw call inside a scene's viewport.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SceneDraw {
    /// `count` instances of a unit mesh starting at instance `first`; `mirrored` instances have
    /// a negative determinant and so wind the other way.
    Meshes {
        kind: MeshKind,
        first: u32,
        count: u32,
        translucent: bool,
        mirrored: bool,
    },
    /// `segments` tube segments: segment i joins ring records `first + i` and `first + i + 1`.
    Tube {
        first: u32,
        segments: u32,
        translucent: bool,
    },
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
    pub instances: Vec<MeshInstanceGpu>,
    pub tube_points: Vec<TubePointGpu>,
    /// Scene backgrounds first ([`FramePlan::background_vertices`] of them), then rects and lines.
    pub solid: Vec<OverlayVertex>,
    pub background_vertices: u32,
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
    let f = 1.0 / (0.5 * camera.fov_y_deg.to_radians()).tan();
    #[rustfmt::skip]
    let proj = Matrix4::new(
        f / aspect, 0.0, 0.0, 0.0,
        0.0, f, 0.0, 0.0,
        0.0, 0.0, far / (near - far), near * far / (near - far),
        0.0, 0.0, -1.0, 0.0,
    );
    let vp = proj * view;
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

/// The GPU instance of a mesh: the rows of its 3x4 affine part, its linear colour, and whether
/// its determinant is negative.
fn mesh_gpu(m: &MeshInstance) -> (MeshInstanceGpu, bool) {
    let t = &m.transform;
    let rows = [0, 1, 2].map(|r| [t[(r, 0)], t[(r, 1)], t[(r, 2)], t[(r, 3)]]);
    let det = t.fixed_view::<3, 3>(0, 0).determinant();
    (
        MeshInstanceGpu {
            rows,
            color: linear_color(m.color),
        },
        det < 0.0,
    )
}

fn view_depth(eye: &Point3<f32>, forward: &Vector3<f32>, p: &Point3<f32>) -> f32 {
    (p - eye).dot(forward)
}

enum Translucent<'a> {
    Mesh(MeshInstanceGpu, MeshKind, bool),
    Tube(&'a Tube),
}

impl FramePlan {
    /// Fills the plan from `list`, rasterising new glyphs into `atlas`.
    pub fn build(&mut self, list: &DrawList, atlas: &mut GlyphAtlas) -> crate::Result<()> {
        self.width = list.width;
        self.height = list.height;
        let bg = linear_color(list.background);
        self.clear = [bg[0] as f64, bg[1] as f64, bg[2] as f64, 1.0];
        self.uniforms.clear();
        self.instances.clear();
        self.tube_points.clear();
        self.solid.clear();
        self.text.clear();
        self.scenes.clear();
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
            self.uniforms
                .push(scene_uniform(&scene.camera, v.w / v.h, bounds(scene)));
            let draws = self.build_scene(scene, i)?;
            self.scenes.push(ScenePlan {
                viewport: [vx0, vy0, vx1 - vx0, vy1 - vy0],
                scissor: sc,
                depth_range: [lo + 1e-5, far_end - 1e-5],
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
            if !(label.size_px > 0.0 && label.size_px <= MAX_LABEL_PX) || !finite(&label.pos) {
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

    /// Instances and tube rings of one scene, opaque first (grouped by mesh), then translucent
    /// ones back to front.
    fn build_scene(&mut self, scene: &Scene3d, index: usize) -> crate::Result<Vec<SceneDraw>> {
        let eye = scene.camera.eye;
        let forward = (scene.camera.target - eye).normalize();
        let mut draws = Vec::new();
        // Buckets of opaque instances per (mesh, mirrored).
        let mut buckets: Vec<Vec<MeshInstanceGpu>> = vec![Vec::new(); 2 * MeshKind::ALL.len()];
        let mut translucent: Vec<(f32, Translucent)> = Vec::new();
        for (k, m) in scene.meshes.iter().enumerate() {
            if !m.transform.iter().all(|v| v.is_finite()) {
                return Err(Error::input(format!(
                    "scene {index}: mesh {k} has a non-finite transform"
                )));
            }
            let kind = MeshKind::of(m.shape);
            let (gpu, mirrored) = mesh_gpu(m);
            if m.color[3] < 1.0 {
                let c = kind.centre();
                let centre = m.transform.transform_point(&Point3::new(c[0], c[1], c[2]));
                translucent.push((
                    view_depth(&eye, &forward, &centre),
                    Translucent::Mesh(gpu, kind, mirrored),
                ));
            } else {
                buckets[2 * kind as usize + mirrored as usize].push(gpu);
            }
        }
        let tube_first = self.tube_points.len() as u32;
        for (k, t) in scene.tubes.iter().enumerate() {
            if !finite(&[t.radius]) || !t.points.iter().all(|p| p.iter().all(|v| v.is_finite())) {
                return Err(Error::input(format!(
                    "scene {index}: tube {k} has a non-finite point or radius"
                )));
            }
            if !(t.radius > 0.0) || t.points.is_empty() {
                continue;
            }
            if t.color[3] < 1.0 {
                let c = t.points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / t.points.len() as f32;
                translucent.push((view_depth(&eye, &forward, &Point3::from(c)), Translucent::Tube(t)));
            } else {
                let caps = &mut buckets[2 * MeshKind::Cap as usize];
                push_tube(t, linear_color(t.color), &mut self.tube_points, caps);
            }
        }
        let tube_count = self.tube_points.len() as u32 - tube_first;
        for kind in MeshKind::ALL {
            for mirrored in [false, true] {
                let bucket = &buckets[2 * kind as usize + mirrored as usize];
                if !bucket.is_empty() {
                    let first = self.instances.len() as u32;
                    self.instances.extend_from_slice(bucket);
                    draws.push(SceneDraw::Meshes {
                        kind,
                        first,
                        count: bucket.len() as u32,
                        translucent: false,
                        mirrored,
                    });
                }
            }
        }
        if tube_count > 1 {
            draws.push(SceneDraw::Tube {
                first: tube_first,
                segments: tube_count - 1,
                translucent: false,
            });
        }
        // Back to front; the stable sort keeps the list order for equal depths.
        translucent.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut caps = Vec::new();
        for (_, item) in translucent {
            match item {
                Translucent::Mesh(gpu, kind, mirrored) => {
                    let first = self.instances.len() as u32;
                    self.instances.push(gpu);
                    match draws.last_mut() {
                        Some(SceneDraw::Meshes {
                            kind: k,
                            first: f,
                            count,
                            translucent: true,
                            mirrored: m,
                        }) if *k == kind && *m == mirrored && *f + *count == first => *count += 1,
                        _ => draws.push(SceneDraw::Meshes {
                            kind,
                            first,
                            count: 1,
                            translucent: true,
                            mirrored,
                        }),
                    }
                }
                Translucent::Tube(t) => {
                    let first = self.tube_points.len() as u32;
                    caps.clear();
                    push_tube(t, linear_color(t.color), &mut self.tube_points, &mut caps);
                    let rings = self.tube_points.len() as u32 - first;
                    if rings > 1 {
                        draws.push(SceneDraw::Tube {
                            first,
                            segments: rings - 1,
                            translucent: true,
                        });
                    }
                    if !caps.is_empty() {
                        let first = self.instances.len() as u32;
                        self.instances.extend_from_slice(&caps);
                        let count = caps.len() as u32;
                        draws.push(SceneDraw::Meshes {
                            kind: MeshKind::Cap,
                            first,
                            count,
                            translucent: true,
                            mirrored: false,
                        });
                    }
                }
            }
        }
        Ok(draws)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::primitives::{sphere, triad, wire_sphere};
    use crate::draw::{Anchor, Weight};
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
        l.overlay.text(
            "slerp",
            [10.0, 10.0],
            Anchor::TopLeft,
            14.0,
            Weight::Bold,
            [0.0, 0.0, 0.0, 1.0],
        );
        l.overlay
            .line(vec![[0.0, 170.0], [300.0, 170.0]], 2.0, [0.0, 0.0, 0.0, 1.0]);
        l
    }

    #[test]
    fn translucent_draws_come_after_opaque_ones_sorted_back_to_front() {
        let mut plan = FramePlan::default();
        plan.build(&list(), &mut GlyphAtlas::new(2048)).unwrap();
        assert_eq!(plan.scenes.len(), 2);
        let draws = &plan.scenes[0].draws;
        let first_translucent = draws
            .iter()
            .position(|d| {
                matches!(
                    d,
                    SceneDraw::Meshes {
                        translucent: true,
                        ..
                    } | SceneDraw::Tube {
                        translucent: true,
                        ..
                    }
                )
            })
            .unwrap();
        assert!(draws[first_translucent..].iter().all(|d| matches!(
            d,
            SceneDraw::Meshes {
                translucent: true,
                ..
            } | SceneDraw::Tube {
                translucent: true,
                ..
            }
        )));
        // The camera is above the equator: the sphere at z = -1 is further and drawn first.
        let eye = Camera::orbit(Point3::origin(), 4.0, 30.0, 20.0, 35.0).eye;
        let spheres: Vec<f32> = draws
            .iter()
            .filter_map(|d| match d {
                SceneDraw::Meshes {
                    kind: MeshKind::Sphere,
                    first,
                    translucent: true,
                    ..
                } => Some(*first),
                _ => None,
            })
            .map(|f| {
                let r = plan.instances[f as usize].rows;
                (Point3::new(r[0][3], r[1][3], r[2][3]) - eye).norm()
            })
            .collect();
        assert_eq!(spheres.len(), 2);
        assert!(spheres[0] > spheres[1]);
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
                .build(&l, &mut GlyphAtlas::new(2048))
                .is_err()
        );
        let mut l = list();
        l.scenes[0].meshes[0].transform[(0, 0)] = f32::NAN;
        assert!(
            FramePlan::default()
                .build(&l, &mut GlyphAtlas::new(2048))
                .is_err()
        );
        let mut l = list();
        l.overlay.labels[0].size_px = -3.0;
        assert!(
            FramePlan::default()
                .build(&l, &mut GlyphAtlas::new(2048))
                .is_err()
        );
    }
}
