//! Geometric antialiasing of the 3D edges ("GPAA", after E. Persson, 2011): the coverage AA that
//! the one-sample 3D views of [`super::Antialiasing::Edges`] get instead of multisampling.
//!
//! A CPU rasteriser pays for every MSAA sample of every pixel; this pays per edge pixel. The 3D
//! views are drawn with one sample. Then every visible edge that separates two differently
//! coloured regions (below) is drawn as a parallelogram one pixel high (an edge that is more
//! horizontal than vertical) or one pixel wide (otherwise), centred on the edge. It covers, in
//! each column (row) the edge spans, the one pixel whose centre lies within 1/2 of the edge
//! along the minor axis: the only pixel of that column the edge cuts. With `d` the offset from
//! the pixel centre to the edge along the minor axis, the box-filter coverage of the side the
//! centre lies on is `1/2 + |d|` (exact for a straight edge that leaves the pixel through the
//! sides it is measured between), so the pixel becomes
//!
//! ```text
//! (1/2 + |d|) · itself + (1/2 − |d|) · its neighbour across the edge,
//! ```
//!
//! which one bilinear sample of the one-sample image, taken `1/2 − |d|` pixels towards the
//! edge's other side, gives in linear light (the views' target is sRGB, so filtering decodes
//! first). Both sides of an edge are treated alike, unlike edge "fringes" that can only add
//! coverage outwards.
//!
//! Which edges ([`EdgeCandidate`], built with the triangles; [`push_visible_edges`] picks):
//! - a **silhouette**: between a front-facing and a back-facing triangle;
//! - an **open side**: of one front-facing triangle only (a ribbon's sides and ends);
//! - a **crease**: between two front-facing triangles whose vertices there do not share a normal
//!   (a cube's edge, a cylinder's rim), where the shading jumps.
//!
//! An edge behind nearer geometry must not blur the pixels in front of it: the pass reads the
//! views' depth buffer and skips a pixel where both it and its neighbour across the edge hold
//! something nearer than the edge pulled [`OCCLUSION_TOLERANCE_PX`] towards the eye. (Either
//! alone would not do: beside a silhouette the front triangle faces the camera at a grazing
//! angle, so the pixel the edge cuts may lie several pixels' worth nearer than the edge, while
//! its neighbour across shows what lies behind.)
//!
//! Limits: two edges less than a pixel apart (a sub-pixel sliver) blend against the wrong
//! neighbour, and where edges of different objects cross, the last one drawn wins that pixel;
//! ribbons are kept at least a pixel wide ([`super::tubes::RIBBON_MIN_HALF_WIDTH_PX`]) for this.

use super::gpu::{EdgeVertex, LitVertex, SceneUniform};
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
            view_proj: uniform.view_proj,
            eye: [c.eye.x, c.eye.y, c.eye.z],
            forward: [forward.x, forward.y, forward.z],
            viewport,
            depth_range,
            units_per_px_at_unit_depth: 1.0 / px_per_unit,
        }
    }

    fn clip(&self, p: [f32; 3]) -> [f32; 4] {
        let m = &self.view_proj;
        [0, 1, 2, 3].map(|r| m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r])
    }

    /// `p` in frame pixels (y down) and window depth, pulled towards the eye by the tolerance.
    pub fn project(&self, p: [f32; 3]) -> Projected {
        let c = self.clip(p);
        if c[3] <= 1e-9 {
            return Projected::default();
        }
        let [vx, vy, vw, vh] = self.viewport;
        let to_eye = [0, 1, 2].map(|i| self.eye[i] - p[i]);
        let distance = (to_eye[0] * to_eye[0] + to_eye[1] * to_eye[1] + to_eye[2] * to_eye[2]).sqrt();
        let depth = (0..3).map(|i| -to_eye[i] * self.forward[i]).sum::<f32>();
        let pull =
            (OCCLUSION_TOLERANCE_PX * self.units_per_px_at_unit_depth * depth / distance.max(1e-12)).min(0.5);
        let q = [0, 1, 2].map(|i| p[i] + to_eye[i] * pull);
        let cq = self.clip(q);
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

/// The antialiased edges of a frame: indexed quads in frame pixels, each holding one edge or a
/// ribbon segment's two sides.
#[derive(Default)]
pub struct EdgeQuads {
    pub vertices: Vec<EdgeVertex>,
    pub indices: Vec<u32>,
}

/// An edge's line as the edge pass needs it: a point on it, its minor axis ((0, 1) when it is
/// more horizontal than vertical, else (1, 0)) and its slope (change along the minor axis per
/// pixel along the major one, at most 1 in size).
#[derive(Clone, Copy, Debug, PartialEq)]
struct EdgeLine {
    start: [f32; 2],
    axis: [f32; 2],
    slope: f32,
}

impl EdgeLine {
    /// The line from `a` to `b`; `None` when they lie within a thousandth of a pixel.
    fn through(a: Projected, b: Projected) -> Option<EdgeLine> {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let (axis, slope) = if dx.abs().max(dy.abs()) < 1e-3 {
            return None;
        } else if dx.abs() >= dy.abs() {
            ([0.0, 1.0], dy / dx)
        } else {
            ([1.0, 0.0], dx / dy)
        };
        Some(EdgeLine {
            start: [a.x, a.y],
            axis,
            slope,
        })
    }
}

/// A second line no pixel lies near, for a quad with one edge.
const NO_LINE: EdgeLine = EdgeLine {
    start: [-1e6, -1e6],
    axis: [0.0, 1.0],
    slope: 0.0,
};

impl EdgeQuads {
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.indices.clear();
    }

    /// Appends the quad with `corners` (position, depth): two at one end, then the two at the
    /// other in the same order. It must cover the pixels whose centres lie within 1/2 of
    /// `lines` along their shared minor axis.
    fn push(&mut self, corners: [([f32; 2], f32); 4], lines: [EdgeLine; 2]) {
        let base = self.vertices.len() as u32;
        let [a, b] = lines;
        self.vertices.extend(corners.iter().map(|&(pos, z)| EdgeVertex {
            pos,
            z,
            axis: a.axis,
            lines: [a.start[0], a.start[1], a.slope, b.start[0], b.start[1], b.slope],
        }));
        self.indices
            .extend_from_slice(&[base, base + 1, base + 3, base, base + 3, base + 2]);
    }

    /// The quad of one edge from `a` to `b`: half a pixel either side along its minor axis.
    fn push_edge(&mut self, a: Projected, b: Projected) {
        let Some(line) = EdgeLine::through(a, b) else {
            return;
        };
        let corner =
            |p: Projected, push: f32| ([p.x + line.axis[0] * push, p.y + line.axis[1] * push], p.depth);
        self.push(
            [corner(a, -0.5), corner(a, 0.5), corner(b, -0.5), corner(b, 0.5)],
            [line, NO_LINE],
        );
    }

    /// The quad of a ribbon segment's two sides, `a0`-`a1` and `b0`-`b1` (a pixel or more
    /// apart): from half a pixel beyond one side to half a pixel beyond the other.
    fn push_ribbon(&mut self, [a0, a1, b0, b1]: [Projected; 4]) {
        let (Some(a), Some(b)) = (EdgeLine::through(a0, a1), EdgeLine::through(b0, b1)) else {
            return;
        };
        // Both sides along side a's minor axis; push each half a pixel away from the other.
        let b = if b.axis == a.axis {
            b
        } else {
            return self.push_sides_apart([a0, a1, b0, b1]);
        };
        let minor = |p: Projected| if a.axis[1] == 1.0 { p.y } else { p.x };
        let out = if minor(a0) + minor(a1) >= minor(b0) + minor(b1) {
            0.5
        } else {
            -0.5
        };
        let corner = |p: Projected, push: f32| ([p.x + a.axis[0] * push, p.y + a.axis[1] * push], p.depth);
        self.push(
            [
                corner(a0, out),
                corner(b0, -out),
                corner(a1, out),
                corner(b1, -out),
            ],
            [a, b],
        );
    }

    /// A ribbon segment whose two sides have different minor axes (it runs at 45 degrees on
    /// screen): one quad per side.
    fn push_sides_apart(&mut self, [a0, a1, b0, b1]: [Projected; 4]) {
        self.push_edge(a0, a1);
        self.push_edge(b0, b1);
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
    /// Ribbon segments, both long sides in one quad (a ribbon always faces the eye, and its
    /// sides lie at least a pixel apart): `[a0, a1, b0, b1]`, side a from vertex a0 to a1, side
    /// b from b0 to b1.
    pub ribbon_sides: Vec<[u32; 4]>,
}

/// Appends the quads of the edges among `candidates` that show (module docs): `vertices` from
/// `first_vertex` on are the scene's, projected into `scratch`.
pub fn push_visible_edges(
    view: &EdgeView,
    vertices: &[LitVertex],
    first_vertex: u32,
    indices: &[u32],
    candidates: &EdgeCandidates,
    scratch: &mut Vec<Projected>,
    out: &mut EdgeQuads,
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
            out.push_edge(a, b);
        }
    }
    for r in &candidates.ribbon_sides {
        let corners = r.map(at);
        if corners.iter().all(|p| p.in_front) {
            out.push_ribbon(corners);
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
        let mut quads = EdgeQuads::default();
        push_visible_edges(
            &view,
            &vertices,
            0,
            &indices,
            &candidates,
            &mut Vec::new(),
            &mut quads,
        );
        assert!(quads.indices.len() / 6 >= 12, "{} edges", quads.indices.len() / 6);
        // The silhouette of a sphere of radius 1 at distance 5: a circle of angular radius
        // asin(1/5) about the centre of the view.
        let radius = px_per_unit * (0.2f32.asin()).tan();
        for v in &quads.vertices {
            let r = (v.pos[0] - 200.0).hypot(v.pos[1] - 200.0);
            // Within the tessellation's chord error, plus the quad's half pixel.
            assert!(
                (r - radius).abs() < 0.08 * radius + 0.8,
                "corner at {r} px, silhouette {radius} px"
            );
        }
    }
}
