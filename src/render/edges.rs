//! Geometric antialiasing of the 3D edges ("GPAA", after E. Persson, 2011): the coverage AA that
//! the one-sample frames of [`super::Antialiasing::Edges`] get instead of multisampling.
//!
//! A CPU rasteriser pays for every MSAA sample of every pixel; this pays per edge pixel. The
//! frame is drawn with one sample and read back with its depth. While the frame plan is built,
//! the CPU lists every visible edge that separates two differently coloured regions (below), in
//! frame pixels ([`ScreenEdge`]). After readback, [`antialias`] walks each edge along its major
//! axis: in each column (row) it spans, the one pixel whose centre lies within 1/2 of the edge
//! along the minor axis is the only pixel of that column the edge cuts. With `d` the offset from
//! that centre to the edge along the minor axis and `s` the slope, a sample at offset `o` from
//! the centre lies `d + o.minor − s · o.major` from the edge; of the 4 standard 4x MSAA sample
//! positions, `k` lie across it, and the pixel becomes
//!
//! ```text
//! (1 − k/4) · itself + (k/4) · its neighbour across the edge        (in linear light)
//! ```
//!
//! what 4x MSAA gives a straight edge between two flat colours. (|s| <= 1 keeps every sample
//! within 1/2 of the centre along the minor axis, so no other pixel of the column has a sample
//! across.) Both sides of an edge are treated alike, unlike edge "fringes" that can only add
//! coverage outwards. Done on the GPU instead, the pass reads the finished 3D views mid-frame,
//! which stalls lavapipe's pipeline: end to end 30 fps against 43 here (49 with no antialiasing).
//!
//! Which edges ([`EdgeCandidate`], built with the triangles; [`push_visible_edges`] picks):
//! - a **silhouette**: between a front-facing and a back-facing triangle;
//! - an **open side**: of one front-facing triangle only (a ribbon's sides and ends);
//! - a **crease**: between two front-facing triangles whose vertices there do not share a normal
//!   (a cube's edge, a cylinder's rim), where the shading jumps.
//!
//! An edge behind nearer geometry must not blur the pixels in front of it: the pass reads the
//! frame's depth and skips a pixel where both it and its neighbour across the edge hold
//! something nearer than the edge pulled [`OCCLUSION_TOLERANCE_PX`] towards the eye, and a
//! pixel where either holds the overlay (labels and strokes write depths in front of every
//! scene). (Either
//! alone would not do: beside a silhouette the front triangle faces the camera at a grazing
//! angle, so the pixel the edge cuts may lie several pixels' worth nearer than the edge, while
//! its neighbour across shows what lies behind.)
//!
//! Limits: two edges less than a pixel apart (a sub-pixel sliver) blend against the wrong
//! neighbour, and where edges cross (a corner, two objects) the last one listed wins that
//! pixel; ribbons are kept at least a pixel wide ([`super::tubes::RIBBON_MIN_HALF_WIDTH_PX`])
//! for this. Each edge reads the frame as it was before the pass, so the order of edges changes
//! nothing else.

use super::gpu::{LitVertex, SceneUniform};
use crate::draw::Scene3d;
use std::collections::HashMap;

/// An edge's missing second triangle (an open side).
pub const NO_FACE: u32 = u32::MAX;

/// How far towards the eye an edge is pulled for the occlusion test, in pixels of world size at
/// the edge's depth (see the module docs).
pub const OCCLUSION_TOLERANCE_PX: f32 = 1.5;

/// An edge of the lit triangles that may need antialiasing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeCandidate {
    /// Its end points: vertex indices (into the lit vertices the triangles index).
    pub ends: [u32; 2],
    /// The triangles on its two sides, numbered by their first index / 3; [`NO_FACE`] for an
    /// open side.
    pub faces: [u32; 2],
    /// Whether the two sides are shaded apart (their vertices at the edge have different
    /// normals), so that the edge shows even when both face the camera.
    pub crease: bool,
}

impl EdgeCandidate {
    /// The candidate renumbered: vertices by `vertex`, triangles shifted by `face_offset`.
    pub fn shifted(self, vertex: impl Fn(u32) -> u32, face_offset: u32) -> EdgeCandidate {
        let face = |f: u32| if f == NO_FACE { NO_FACE } else { f + face_offset };
        EdgeCandidate {
            ends: self.ends.map(vertex),
            faces: self.faces.map(face),
            crease: self.crease,
        }
    }
}

/// The edges of an indexed triangle mesh (vertex `i` at `positions[i]` with `normals[i]`), its
/// vertices welded by position (to 1e-4), each edge once with the one or two triangles beside it
/// (numbered from 0). Edges of one triangle are left out unless `open_sides` (a tube cap's rim
/// always joins its tube). Used once per unit mesh when the mesh pool is built.
pub fn mesh_edges(
    positions: &[[f32; 3]],
    normals: &[[f32; 3]],
    indices: &[u32],
    open_sides: bool,
) -> Vec<EdgeCandidate> {
    let weld = |i: u32| positions[i as usize].map(|c| (c * 1e4).round() as i64);
    // Welded end points (lower first) -> the triangles along the edge, with its ends there.
    type Welded = ([i64; 3], [i64; 3]);
    let mut by_key: HashMap<Welded, Vec<(u32, [u32; 2])>> = HashMap::new();
    let mut order = Vec::new();
    for (t, tri) in indices.chunks(3).enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let (wa, wb) = (weld(a), weld(b));
            let key = if wa <= wb { (wa, wb) } else { (wb, wa) };
            let sides = by_key.entry(key).or_insert_with(|| {
                order.push(key);
                Vec::new()
            });
            sides.push((t as u32, [a, b]));
        }
    }
    let same_normal = |a: u32, b: u32| {
        let (na, nb) = (normals[a as usize], normals[b as usize]);
        (0..3).all(|i| (na[i] - nb[i]).abs() < 1e-3)
    };
    let mut edges = Vec::new();
    for key in order {
        let sides = &by_key[&key];
        match sides.as_slice() {
            [(t, ends)] if open_sides => edges.push(EdgeCandidate {
                ends: *ends,
                faces: [*t, NO_FACE],
                crease: false,
            }),
            [(t1, [a1, b1]), (t2, [a2, b2]), ..] => {
                // The second triangle runs along the edge the other way: a2 sits at b1.
                let crease = !(same_normal(*a1, *b2) && same_normal(*b1, *a2));
                edges.push(EdgeCandidate {
                    ends: [*a1, *b1],
                    faces: [*t1, *t2],
                    crease,
                });
            }
            _ => {}
        }
    }
    edges
}

/// What [`push_visible_edges`] needs of a scene: its camera, where its viewport lies, its depth
/// slice, and the world size of a pixel at unit view depth.
pub struct EdgeView {
    /// Projection * view, column-major (the scene uniform's).
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 3],
    pub forward: [f32; 3],
    /// x, y, width, height in frame pixels.
    pub viewport: [f32; 4],
    /// The window depths clip depth 0 and 1 map to.
    pub depth_range: [f32; 2],
    pub units_per_px_at_unit_depth: f32,
    /// The eye in clip coordinates: clip(p + t (eye - p)) = clip(p) + t (eye_clip - clip(p)), the
    /// projection being linear in homogeneous coordinates.
    eye_clip: [f32; 4],
}

/// `p` in clip coordinates under `view_proj` (column-major).
fn clip(view_proj: &[[f32; 4]; 4], p: [f32; 3]) -> [f32; 4] {
    let m = view_proj;
    [0, 1, 2, 3].map(|r| m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r])
}

/// A vertex projected into the frame: pixel position, window depth pulled towards the eye by
/// [`OCCLUSION_TOLERANCE_PX`], and whether it lies in front of the eye.
#[derive(Clone, Copy, Debug, Default)]
pub struct Projected {
    pub x: f32,
    pub y: f32,
    pub depth: f32,
    pub in_front: bool,
}

impl EdgeView {
    /// The edge view of `scene` drawn with `uniform` into `viewport` (frame pixels) and
    /// `depth_range`, at `px_per_unit` pixels per world unit at unit view depth.
    pub fn of(
        scene: &Scene3d,
        uniform: &SceneUniform,
        viewport: [f32; 4],
        depth_range: [f32; 2],
        px_per_unit: f32,
    ) -> EdgeView {
        let c = &scene.camera;
        let forward = (c.target - c.eye).normalize();
        EdgeView {
            eye_clip: clip(&uniform.view_proj, [c.eye.x, c.eye.y, c.eye.z]),
            view_proj: uniform.view_proj,
            eye: [c.eye.x, c.eye.y, c.eye.z],
            forward: [forward.x, forward.y, forward.z],
            viewport,
            depth_range,
            units_per_px_at_unit_depth: 1.0 / px_per_unit,
        }
    }

    /// `p` in frame pixels (y down) and window depth, pulled towards the eye by the tolerance.
    pub fn project(&self, p: [f32; 3]) -> Projected {
        let c = clip(&self.view_proj, p);
        if c[3] <= 1e-9 {
            return Projected::default();
        }
        let [vx, vy, vw, vh] = self.viewport;
        let to_eye = [0, 1, 2].map(|i| self.eye[i] - p[i]);
        let distance = (to_eye[0] * to_eye[0] + to_eye[1] * to_eye[1] + to_eye[2] * to_eye[2]).sqrt();
        let depth = (0..3).map(|i| -to_eye[i] * self.forward[i]).sum::<f32>();
        let pull =
            (OCCLUSION_TOLERANCE_PX * self.units_per_px_at_unit_depth * depth / distance.max(1e-12)).min(0.5);
        // The pulled point, on the same ray through the eye, in clip coordinates.
        let cq = [0, 1, 2, 3].map(|i| c[i] + pull * (self.eye_clip[i] - c[i]));
        let z = if cq[3] > 1e-9 {
            (cq[2] / cq[3]).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let [z0, z1] = self.depth_range;
        Projected {
            x: vx + (c[0] / c[3] + 1.0) * 0.5 * vw,
            y: vy + (1.0 - c[1] / c[3]) * 0.5 * vh,
            depth: z0 + z * (z1 - z0),
            in_front: true,
        }
    }
}

/// Triangle `t` of `indices` on screen: whether it faces the camera (counter-clockwise in NDC,
/// y up, so clockwise in frame pixels, y down, as the lit pipelines' culling decides), and its
/// height over the edge `a`-`b` in pixels (twice its area over the edge's length).
fn on_screen(
    projected: &[Projected],
    first_vertex: u32,
    indices: &[u32],
    t: u32,
    a: Projected,
    b: Projected,
) -> (bool, f32) {
    let i = 3 * t as usize;
    let [p, q, r] =
        [indices[i], indices[i + 1], indices[i + 2]].map(|v| projected[(v - first_vertex) as usize]);
    let area2 = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    let length = (b.x - a.x).hypot(b.y - a.y).max(1e-6);
    (area2 < 0.0, area2.abs() / length)
}

/// A crease shows only where both its faces are at least this high (pixels) over it: beside a
/// sliver of a face the crease lies within a pixel of the sliver's other edge, and the two
/// would fight over the same pixels.
pub const CREASE_MIN_FACE_PX: f32 = 1.0;

/// An edge that shows, in frame pixels: its ends, their window depths (pulled towards the eye
/// for the occlusion test), and the scissor of its scene (x, y, width, height), outside which
/// it touches nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenEdge {
    pub ends: [[f32; 2]; 2],
    pub depths: [f32; 2],
    pub scissor: [u32; 4],
}

/// The standard 4x MSAA sample positions (Vulkan, D3D) relative to the pixel centre, y down.
pub const SAMPLES_4X: [[f32; 2]; 4] = [[-0.125, -0.375], [0.375, -0.125], [-0.375, 0.125], [0.125, 0.375]];

/// sRGB-encoded byte -> linear light.
static SRGB_TO_LINEAR: std::sync::LazyLock<[f32; 256]> = std::sync::LazyLock::new(|| {
    std::array::from_fn(|i| crate::draw::identity::srgb_to_linear(i as f32 / 255.0))
});

/// Linear light in 4096 steps -> the nearest sRGB byte.
static LINEAR_TO_SRGB: std::sync::LazyLock<Vec<u8>> = std::sync::LazyLock::new(|| {
    (0..4096)
        .map(|i| (crate::draw::identity::linear_to_srgb(i as f32 / 4095.0) * 255.0).round() as u8)
        .collect()
});

/// The edge pass over a rendered frame (module docs): `pixels` premultiplied RGBA8 in sRGB,
/// `width` per row, `depth` its window depths (row-major, `depth_stride` per row), `edges` what
/// shows. Each pixel an
/// edge cuts gets the colour 4x MSAA would give it, blended in linear light from the frame as it
/// was before the pass. Pixels where the overlay drew (depth below `overlay_depth`) are left
/// alone, and so is an edge where both the pixel and its neighbour across hold something nearer.
pub fn antialias(
    pixels: &mut [u8],
    depth: &[f32],
    depth_stride: usize,
    width: u32,
    edges: &[ScreenEdge],
    overlay_depth: f32,
) {
    if edges.is_empty() {
        return;
    }
    let original = pixels.to_vec();
    let (to_linear, to_srgb) = (&*SRGB_TO_LINEAR, &*LINEAR_TO_SRGB);
    let mut blend = |here: usize, there: usize, w: f32| {
        for c in 0..4 {
            let (a, b) = (original[4 * here + c], original[4 * there + c]);
            pixels[4 * here + c] = if c == 3 {
                (a as f32 + (b as f32 - a as f32) * w).round() as u8
            } else {
                let l = to_linear[a as usize] + (to_linear[b as usize] - to_linear[a as usize]) * w;
                to_srgb[(l * 4095.0).round().clamp(0.0, 4095.0) as usize]
            };
        }
    };
    for e in edges {
        let [p, q] = e.ends;
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        if dx.abs().max(dy.abs()) < 1e-3 {
            continue;
        }
        // Work along the major axis (index `ma`), across along the minor one (`mi`).
        let (ma, mi) = if dx.abs() >= dy.abs() { (0, 1) } else { (1, 0) };
        let (a, b, za, zb) = if p[ma] <= q[ma] {
            (p, q, e.depths[0], e.depths[1])
        } else {
            (q, p, e.depths[1], e.depths[0])
        };
        let slope = (b[mi] - a[mi]) / (b[ma] - a[ma]);
        let [sx, sy, sw, sh] = e.scissor.map(|v| v as i64);
        let (lo, hi) = ([sx, sy], [sx + sw, sy + sh]);
        // The columns (rows) whose centres lie in [a, b) along the major axis.
        let first = ((a[ma] - 0.5).ceil() as i64).max(lo[ma]);
        let last = ((b[ma] - 0.5).ceil() as i64).min(hi[ma]);
        for m in first..last {
            let centre = m as f32 + 0.5;
            let t = (centre - a[ma]) / (b[ma] - a[ma]);
            let edge = a[mi] + slope * (centre - a[ma]);
            // The pixel the edge cuts, its centre's offset d past the edge, its neighbour across.
            let k = edge.floor() as i64;
            let d = k as f32 + 0.5 - edge;
            let across = if d >= 0.0 { k - 1 } else { k + 1 };
            if k < lo[mi] || k >= hi[mi] || across < lo[mi] || across >= hi[mi] {
                continue;
            }
            let xy = |minor: i64| if ma == 0 { (m, minor) } else { (minor, m) };
            let (pixel, depth_at) = (
                |(x, y): (i64, i64)| (y * width as i64 + x) as usize,
                |(x, y): (i64, i64)| depth[y as usize * depth_stride + x as usize],
            );
            let (here, there) = (pixel(xy(k)), pixel(xy(across)));
            let (dh, dt) = (depth_at(xy(k)), depth_at(xy(across)));
            if dh < overlay_depth || dt < overlay_depth || dh.max(dt) < za + (zb - za) * t {
                continue;
            }
            let n = SAMPLES_4X
                .iter()
                .filter(|s| {
                    let ds = d + s[mi] - slope * s[ma];
                    (ds < 0.0) != (d < 0.0)
                })
                .count();
            if n > 0 {
                blend(here, there, n as f32 * 0.25);
            }
        }
    }
}

/// The edges that show, gathered for a frame.
#[derive(Default)]
pub struct ScreenEdges {
    pub list: Vec<ScreenEdge>,
}

impl ScreenEdges {
    pub fn clear(&mut self) {
        self.list.clear();
    }

    fn push(&mut self, a: Projected, b: Projected, scissor: [u32; 4]) {
        self.list.push(ScreenEdge {
            ends: [[a.x, a.y], [b.x, b.y]],
            depths: [a.depth, b.depth],
            scissor,
        });
    }
}

impl EdgeCandidates {
    pub fn clear(&mut self) {
        self.edges.clear();
        self.ribbon_sides.clear();
    }
}

/// The edges of a scene's lit triangles that may need antialiasing, gathered as the triangles
/// are built.
#[derive(Default)]
pub struct EdgeCandidates {
    /// Edges between two triangles or of one.
    pub edges: Vec<EdgeCandidate>,
    /// Ribbon segments, whose two long sides always show (a ribbon faces the eye): `[a0, a1, b0,
    /// b1]`, side a from vertex a0 to a1, side b from b0 to b1.
    pub ribbon_sides: Vec<[u32; 4]>,
}

/// Appends the edges among `candidates` that show (module docs), each with `scissor`:
/// `vertices` from `first_vertex` on are the scene's, projected into `scratch`.
#[allow(clippy::too_many_arguments)]
pub fn push_visible_edges(
    view: &EdgeView,
    vertices: &[LitVertex],
    first_vertex: u32,
    indices: &[u32],
    candidates: &EdgeCandidates,
    scissor: [u32; 4],
    scratch: &mut Vec<Projected>,
    out: &mut ScreenEdges,
) {
    scratch.clear();
    scratch.extend(
        vertices[first_vertex as usize..]
            .iter()
            .map(|v| view.project(v.position)),
    );
    let at = |v: u32| scratch[(v - first_vertex) as usize];
    for e in &candidates.edges {
        let [a, b] = e.ends.map(at);
        if !(a.in_front && b.in_front) {
            continue;
        }
        let faces = e
            .faces
            .map(|f| (f != NO_FACE).then(|| on_screen(scratch, first_vertex, indices, f, a, b)));
        let shows = match faces {
            [Some((front, _)), None] | [None, Some((front, _))] => front,
            [Some((f1, h1)), Some((f2, h2))] => {
                f1 != f2 || (f1 && e.crease && h1.min(h2) >= CREASE_MIN_FACE_PX)
            }
            [None, None] => false,
        };
        if shows {
            out.push(a, b, scissor);
        }
    }
    for r in &candidates.ribbon_sides {
        let [a0, a1, b0, b1] = r.map(at);
        if [a0, a1, b0, b1].iter().all(|p| p.in_front) {
            out.push(a0, a1, scissor);
            out.push(b0, b1, scissor);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::meshes::{MeshKind, MeshPool};
    use crate::render::prepare::scene_uniform;
    use nalgebra::{Point3, Vector3};

    fn unit_edges(kind: MeshKind) -> Vec<EdgeCandidate> {
        let m = kind.build();
        let positions: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.position).collect();
        let normals: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.normal).collect();
        mesh_edges(&positions, &normals, &m.indices, kind != MeshKind::Cap)
    }

    #[test]
    fn a_cube_has_twelve_creases_and_closed_round_shapes_have_none() {
        let cube = unit_edges(MeshKind::Cube);
        // 12 edges between faces, 6 face diagonals between the two triangles of a face.
        assert_eq!(cube.len(), 18);
        assert_eq!(cube.iter().filter(|e| e.crease).count(), 12);
        assert!(cube.iter().all(|e| e.faces[1] != NO_FACE), "a cube is closed");
        // The sphere's seam (phi = 0 and 2 pi, separate vertices) welds into ordinary edges.
        let sphere = unit_edges(MeshKind::Sphere);
        assert!(sphere.iter().all(|e| !e.crease && e.faces[1] != NO_FACE));
        // A cylinder's two rims are creases; its side seam is not.
        let cylinder = unit_edges(MeshKind::Cylinder);
        let slices = crate::render::meshes::ROUND_SLICES;
        assert_eq!(cylinder.iter().filter(|e| e.crease).count(), 2 * slices);
    }

    #[test]
    fn a_spheres_visible_edges_lie_on_its_silhouette() {
        // A unit sphere seen from 5 units away along -y, in a 400x400 viewport.
        let camera = crate::draw::Camera {
            eye: Point3::new(0.0, -5.0, 0.0),
            target: Point3::origin(),
            up: Vector3::z(),
            fov_y_deg: 30.0,
        };
        let mut scene = Scene3d::new(crate::draw::Rect::new(0.0, 0.0, 400.0, 400.0), camera);
        scene
            .meshes
            .push(crate::draw::primitives::sphere(Point3::origin(), 1.0, [1.0; 4]));
        let uniform = scene_uniform(&scene.camera, 1.0, Some((Point3::origin(), 1.0)));
        let px_per_unit = 200.0 / (15f32).to_radians().tan();
        let view = EdgeView::of(
            &scene,
            &uniform,
            [0.0, 0.0, 400.0, 400.0],
            [0.0, 1.0],
            px_per_unit,
        );
        let pool = MeshPool::build();
        let (mut vertices, mut indices, mut candidates) = (Vec::new(), Vec::new(), EdgeCandidates::default());
        let m = super::super::meshes::PlacedMesh {
            rows: [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
            color: [1.0; 4],
        };
        pool.expand(
            MeshKind::Sphere,
            2,
            &m,
            &mut vertices,
            &mut indices,
            &mut candidates,
        );
        let mut edges = ScreenEdges::default();
        push_visible_edges(
            &view,
            &vertices,
            0,
            &indices,
            &candidates,
            [0, 0, 400, 400],
            &mut Vec::new(),
            &mut edges,
        );
        assert!(edges.list.len() >= 12, "{} edges", edges.list.len());
        // The silhouette of a sphere of radius 1 at distance 5: a circle of angular radius
        // asin(1/5) about the centre of the view.
        let radius = px_per_unit * (0.2f32.asin()).tan();
        for p in edges.list.iter().flat_map(|e| e.ends) {
            let r = (p[0] - 200.0).hypot(p[1] - 200.0);
            // Within the tessellation's chord error.
            assert!(
                (r - radius).abs() < 0.08 * radius + 0.8,
                "corner at {r} px, silhouette {radius} px"
            );
        }
    }
}
