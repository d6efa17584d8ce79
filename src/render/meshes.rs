//! The unit meshes the renderer instances: the five public [`Shape`]s and a low-poly hemisphere
//! (round tube caps), all built once on the CPU.
//!
//! Every triangle winds counter-clockwise seen from outside (front face = CCW), and vertex
//! normals point outwards; `tests` check both.

use super::edges::{EdgeCandidate, EdgeCandidates, mesh_edges};
use super::gpu::LitVertex;
use crate::draw::Shape;
use bytemuck::{Pod, Zeroable};
use std::f32::consts::{PI, TAU};

/// Tessellation of the round shapes at the finest level of detail: slices around the z axis.
pub const ROUND_SLICES: usize = 16;
/// Stacks (latitude bands) of the unit sphere at the finest level of detail.
pub const SPHERE_STACKS: usize = 12;
/// Levels of detail of the round shapes: (slices, sphere stacks), coarse to fine.
pub const LODS: [(usize, usize); 3] = [(8, 6), (12, 8), (ROUND_SLICES, SPHERE_STACKS)];
/// A round shape whose radius on screen is below `LOD_BELOW_PX[k]` pixels uses level `k`.
pub const LOD_BELOW_PX: [f32; 2] = [4.0, 12.0];

/// The level of detail for a shape of `radius_px` pixels on screen.
pub fn lod_for(radius_px: f32) -> usize {
    LOD_BELOW_PX
        .iter()
        .position(|&limit| radius_px < limit)
        .unwrap_or(LODS.len() - 1)
}
/// Sides of a swept tube and of its hemispherical caps.
pub const TUBE_SIDES: usize = 8;
/// Latitude bands of a tube cap hemisphere.
pub const CAP_STACKS: usize = 3;

/// One vertex of a lit mesh. Keep in sync with `VertexMesh` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MeshVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
}

/// An indexed triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    fn vertex(&mut self, position: [f32; 3], normal: [f32; 3]) -> u32 {
        self.vertices.push(MeshVertex { position, normal });
        (self.vertices.len() - 1) as u32
    }

    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend_from_slice(&[a, b, c]);
    }

    /// A flat-shaded triangle with its own three vertices; the normal is the face normal.
    fn flat_triangle(&mut self, a: [f32; 3], b: [f32; 3], c: [f32; 3]) {
        let n = normalize(cross(sub(b, a), sub(c, a)));
        let (i, j, k) = (self.vertex(a, n), self.vertex(b, n), self.vertex(c, n));
        self.triangle(i, j, k);
    }

    /// A disk of radius 1 in the plane z = `z` facing `+z` (`up`) or `-z`.
    fn disk(&mut self, z: f32, up: bool, slices: usize) {
        let n = [0.0, 0.0, if up { 1.0 } else { -1.0 }];
        let centre = self.vertex([0.0, 0.0, z], n);
        let first = self.vertices.len() as u32;
        for k in 0..slices {
            let t = k as f32 / slices as f32 * TAU;
            self.vertex([t.cos(), t.sin(), z], n);
        }
        for k in 0..slices as u32 {
            let (a, b) = (first + k, first + (k + 1) % slices as u32);
            if up {
                self.triangle(centre, a, b);
            } else {
                self.triangle(centre, b, a);
            }
        }
    }

    /// A latitude-longitude patch of the unit sphere between polar angles `theta0` and `theta1`
    /// (0 = +z pole), with `slices` x `stacks` quads.
    fn sphere_patch(&mut self, slices: usize, stacks: usize, theta0: f32, theta1: f32) {
        let first = self.vertices.len() as u32;
        for i in 0..=stacks {
            let theta = theta0 + (theta1 - theta0) * i as f32 / stacks as f32;
            for k in 0..=slices {
                let phi = k as f32 / slices as f32 * TAU;
                let p = [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()];
                self.vertex(p, p);
            }
        }
        let row = slices as u32 + 1;
        for i in 0..stacks as u32 {
            for k in 0..slices as u32 {
                let a = first + i * row + k;
                let (b, c, d) = (a + 1, a + row, a + row + 1);
                // Rows go from the +z pole downwards, columns eastwards: outward CCW is a, c, d.
                // At a pole one of the two triangles of the quad is degenerate: skip it.
                if i + 1 < stacks as u32 || theta1 < PI {
                    self.triangle(a, c, d);
                }
                if i > 0 || theta0 > 0.0 {
                    self.triangle(a, d, b);
                }
            }
        }
    }
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// The meshes the renderer keeps, in the order of their slots in the mesh pool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MeshKind {
    Cylinder,
    Cone,
    Sphere,
    Cube,
    Bone,
    /// The half unit sphere z >= 0 with [`TUBE_SIDES`] slices: a round tube cap.
    Cap,
}

impl MeshKind {
    /// Every kind, in pool order.
    pub const ALL: [MeshKind; 6] = [
        MeshKind::Cylinder,
        MeshKind::Cone,
        MeshKind::Sphere,
        MeshKind::Cube,
        MeshKind::Bone,
        MeshKind::Cap,
    ];

    /// The mesh of a public shape.
    pub fn of(shape: Shape) -> MeshKind {
        match shape {
            Shape::Cylinder => MeshKind::Cylinder,
            Shape::Cone => MeshKind::Cone,
            Shape::Sphere => MeshKind::Sphere,
            Shape::Cube => MeshKind::Cube,
            Shape::Bone => MeshKind::Bone,
        }
    }

    /// A point inside the unit shape that stands for it when translucent shapes are sorted by
    /// depth: the centre of its bounding box.
    pub fn centre(self) -> [f32; 3] {
        match self {
            MeshKind::Cylinder | MeshKind::Cone | MeshKind::Bone => [0.0, 0.0, 0.5],
            MeshKind::Sphere | MeshKind::Cube => [0.0, 0.0, 0.0],
            MeshKind::Cap => [0.0, 0.0, 0.5],
        }
    }

    /// The radius of a sphere about [`MeshKind::centre`] that holds the unit shape.
    pub fn bounding_radius(self) -> f32 {
        match self {
            MeshKind::Cylinder | MeshKind::Cone | MeshKind::Bone => 1.12,
            MeshKind::Sphere => 1.0,
            MeshKind::Cube => 3f32.sqrt(),
            MeshKind::Cap => 1.12,
        }
    }

    /// Builds the unit mesh at the finest level of detail.
    pub fn build(self) -> Mesh {
        self.build_lod(LODS.len() - 1)
    }

    /// Builds the unit mesh at level of detail `lod` (an index into [`LODS`]; shapes with flat
    /// faces and the tube cap ignore it).
    pub fn build_lod(self, lod: usize) -> Mesh {
        let (slices, stacks) = LODS[lod.min(LODS.len() - 1)];
        let mut m = Mesh::default();
        match self {
            MeshKind::Sphere => m.sphere_patch(slices, stacks, 0.0, PI),
            MeshKind::Cap => m.sphere_patch(TUBE_SIDES, CAP_STACKS, 0.0, PI / 2.0),
            MeshKind::Cylinder => {
                let first = m.vertices.len() as u32;
                for k in 0..=slices {
                    let t = k as f32 / slices as f32 * TAU;
                    let n = [t.cos(), t.sin(), 0.0];
                    m.vertex([n[0], n[1], 0.0], n);
                    m.vertex([n[0], n[1], 1.0], n);
                }
                for k in 0..slices as u32 {
                    let a = first + 2 * k;
                    m.triangle(a, a + 2, a + 3);
                    m.triangle(a, a + 3, a + 1);
                }
                m.disk(0.0, false, slices);
                m.disk(1.0, true, slices);
            }
            MeshKind::Cone => {
                // Side normals of the cone r = 1 - z are (cos t, sin t, 1) / sqrt 2; the apex is
                // duplicated per slice with the normal of the slice's middle.
                let s = std::f32::consts::FRAC_1_SQRT_2;
                for k in 0..slices {
                    let (t0, t1) = (
                        k as f32 / slices as f32 * TAU,
                        (k + 1) as f32 / slices as f32 * TAU,
                    );
                    let tm = 0.5 * (t0 + t1);
                    let a = m.vertex([t0.cos(), t0.sin(), 0.0], [s * t0.cos(), s * t0.sin(), s]);
                    let b = m.vertex([t1.cos(), t1.sin(), 0.0], [s * t1.cos(), s * t1.sin(), s]);
                    let apex = m.vertex([0.0, 0.0, 1.0], [s * tm.cos(), s * tm.sin(), s]);
                    m.triangle(a, b, apex);
                }
                m.disk(0.0, false, slices);
            }
            MeshKind::Cube => {
                for axis in 0..3 {
                    for sign in [-1.0f32, 1.0] {
                        // Face at coordinate `axis` = sign; (u, v) span it so that u x v = outward.
                        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                        let corner = |a: f32, b: f32| {
                            let mut p = [0.0; 3];
                            p[axis] = sign;
                            p[u] = a * sign;
                            p[v] = b;
                            p
                        };
                        let (p0, p1, p2, p3) = (
                            corner(-1.0, -1.0),
                            corner(1.0, -1.0),
                            corner(1.0, 1.0),
                            corner(-1.0, 1.0),
                        );
                        m.flat_triangle(p0, p1, p2);
                        m.flat_triangle(p0, p2, p3);
                    }
                }
            }
            MeshKind::Bone => {
                // The octahedral bone of `Shape::Bone`: tail at the origin, head at z = 1, the
                // square section's corners on the x and y axes at z = 0.2.
                let ring = [
                    [1.0, 0.0, 0.2],
                    [0.0, 1.0, 0.2],
                    [-1.0, 0.0, 0.2],
                    [0.0, -1.0, 0.2],
                ];
                for k in 0..4 {
                    let (a, b) = (ring[k], ring[(k + 1) % 4]);
                    m.flat_triangle(a, b, [0.0, 0.0, 1.0]);
                    m.flat_triangle(b, a, [0.0, 0.0, 0.0]);
                }
            }
        }
        m
    }
}

/// A unit mesh placed in the world: the rows of its 3x4 affine transform and its linear colour
/// with straight alpha.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedMesh {
    pub rows: [[f32; 4]; 3],
    pub color: [f32; 4],
}

/// Where one unit mesh (a kind at a level of detail) lies in a [`MeshPool`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshRange {
    /// Its triangles: `indices[first_index..first_index + index_count]`, numbered from the mesh's
    /// own first vertex.
    pub first_index: u32,
    pub index_count: u32,
    /// The pool vertices its triangles use, `vertices[vertex_start..vertex_end]`; the first of them
    /// is numbered `lowest_index` in its triangles.
    pub vertex_start: u32,
    pub vertex_end: u32,
    pub lowest_index: u32,
    /// Its edges ([`mesh_edges`]): `edges[edge_first..edge_first + edge_count]`, in the mesh's own
    /// vertex and triangle numbers.
    pub edge_first: u32,
    pub edge_count: u32,
}

/// All meshes concatenated into one vertex and one index list, with each kind's ranges.
pub struct MeshPool {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
    pub edges: Vec<EdgeCandidate>,
    /// Per [`MeshKind::ALL`] entry and level of detail.
    pub ranges: Vec<[MeshRange; LODS.len()]>,
}

impl MeshPool {
    /// Builds every unit mesh into one pool.
    pub fn build() -> MeshPool {
        let mut pool = MeshPool {
            vertices: Vec::new(),
            indices: Vec::new(),
            edges: Vec::new(),
            ranges: Vec::new(),
        };
        for kind in MeshKind::ALL {
            let mut ranges = [MeshRange::default(); LODS.len()];
            for (lod, range) in ranges.iter_mut().enumerate() {
                let m = kind.build_lod(lod);
                let base = pool.vertices.len() as u32;
                let lowest_index = m.indices.iter().copied().min().unwrap_or(0);
                *range = MeshRange {
                    first_index: pool.indices.len() as u32,
                    index_count: m.indices.len() as u32,
                    vertex_start: base + lowest_index,
                    vertex_end: base + m.indices.iter().copied().max().map_or(0, |v| v + 1),
                    lowest_index,
                    edge_first: pool.edges.len() as u32,
                    edge_count: 0,
                };
                let positions: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.position).collect();
                let normals: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.normal).collect();
                // A tube cap's rim always joins its tube: not an open side.
                let edges = mesh_edges(&positions, &normals, &m.indices, kind != MeshKind::Cap);
                range.edge_count = edges.len() as u32;
                pool.edges.extend(edges);
                pool.vertices.extend_from_slice(&m.vertices);
                pool.indices.extend_from_slice(&m.indices);
            }
            pool.ranges.push(ranges);
        }
        pool
    }

    /// Where a kind at a level of detail lies in the pool.
    pub fn range(&self, kind: MeshKind, lod: usize) -> MeshRange {
        self.ranges[kind as usize][lod.min(LODS.len() - 1)]
    }

    /// Appends the unit mesh `kind` placed by `m` as world-space vertices and absolute indices,
    /// and its edges to `edges` (absolute vertex and triangle numbers).
    /// Normals map by the cofactor matrix det(A) A^-T = [b x c, c x a, a x b] of the linear part
    /// A = [a b c], times sign(det A); a mirrored placement (det A < 0) has its triangles
    /// reversed so they still wind counter-clockwise seen from outside.
    ///
    /// CPU rasterisers run their whole vertex pipeline once per instance, so expanding the few
    /// hundred placed meshes of a frame here and drawing them in one call is several times
    /// faster on lavapipe than instancing, and costs a GPU nothing noticeable.
    pub fn expand(
        &self,
        kind: MeshKind,
        lod: usize,
        m: &PlacedMesh,
        vertices: &mut Vec<LitVertex>,
        indices: &mut Vec<u32>,
        edges: &mut EdgeCandidates,
    ) {
        let range = self.range(kind, lod);
        let face_offset = (indices.len() / 3) as u32;
        let r = &m.rows;
        let a = [r[0][0], r[1][0], r[2][0]];
        let b = [r[0][1], r[1][1], r[2][1]];
        let c = [r[0][2], r[1][2], r[2][2]];
        let (bc, ca, ab) = (cross(b, c), cross(c, a), cross(a, b));
        let det = a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2];
        let sign = if det < 0.0 { -1.0 } else { 1.0 };
        let first = range.first_index as usize;
        let tris = &self.indices[first..first + range.index_count as usize];
        let offset = vertices.len() as u32;
        for v in &self.vertices[range.vertex_start as usize..range.vertex_end as usize] {
            let [x, y, z] = v.position;
            let [nx, ny, nz] = v.normal;
            let p = [0, 1, 2].map(|i| r[i][0] * x + r[i][1] * y + r[i][2] * z + r[i][3]);
            let n = [0, 1, 2].map(|i| sign * (bc[i] * nx + ca[i] * ny + ab[i] * nz));
            vertices.push(LitVertex {
                position: p,
                normal: n,
                color: m.color,
            });
        }
        let shift = |i: u32| i - range.lowest_index + offset;
        let own = &self.edges[range.edge_first as usize..(range.edge_first + range.edge_count) as usize];
        edges
            .edges
            .extend(own.iter().map(|e| e.shifted(shift, face_offset)));
        for t in tris.chunks(3) {
            if det < 0.0 {
                indices.extend_from_slice(&[shift(t[0]), shift(t[2]), shift(t[1])]);
            } else {
                indices.extend_from_slice(&[shift(t[0]), shift(t[1]), shift(t[2])]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn every_triangle_winds_ccw_from_outside_and_normals_are_unit() {
        for (kind, lod) in MeshKind::ALL
            .into_iter()
            .flat_map(|k| (0..LODS.len()).map(move |l| (k, l)))
        {
            let m = kind.build_lod(lod);
            assert!(!m.indices.is_empty() && m.indices.len() % 3 == 0, "{kind:?}");
            for t in m.indices.chunks(3) {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.vertices[i as usize]);
                let face = cross(sub(b.position, a.position), sub(c.position, a.position));
                let area2 = dot(face, face).sqrt();
                assert!(area2 > 1e-6, "{kind:?} has a degenerate triangle");
                let mean_n = [0, 1, 2].map(|i| a.normal[i] + b.normal[i] + c.normal[i]);
                assert!(dot(face, mean_n) > 0.0, "{kind:?} triangle {t:?} winds inwards");
                for v in [a, b, c] {
                    assert!((dot(v.normal, v.normal) - 1.0).abs() < 1e-5);
                }
            }
        }
    }

    #[test]
    fn expanded_placements_keep_outward_winding_even_when_mirrored() {
        let pool = MeshPool::build();
        for det_sign in [1.0f32, -1.0] {
            let m = PlacedMesh {
                rows: [
                    [2.0 * det_sign, 0.0, 0.0, 1.0],
                    [0.0, 0.5, 0.0, 2.0],
                    [0.0, 0.0, 1.0, 3.0],
                ],
                color: [1.0; 4],
            };
            let (mut v, mut idx) = (
                vec![LitVertex {
                    position: [9.0; 3],
                    normal: [0.0; 3],
                    color: [0.0; 4],
                }],
                Vec::new(),
            );
            pool.expand(
                MeshKind::Sphere,
                1,
                &m,
                &mut v,
                &mut idx,
                &mut crate::render::edges::EdgeCandidates::default(),
            );
            assert_eq!(
                idx.iter().min(),
                Some(&1),
                "indices are absolute, after the existing vertex"
            );
            for t in idx.chunks(3) {
                let [p, q, r] = [t[0], t[1], t[2]].map(|i| v[i as usize].position);
                let face = cross(sub(q, p), sub(r, p));
                let centre = [1.0, 2.0, 3.0];
                let out = sub(
                    [
                        (p[0] + q[0] + r[0]) / 3.0,
                        (p[1] + q[1] + r[1]) / 3.0,
                        (p[2] + q[2] + r[2]) / 3.0,
                    ],
                    centre,
                );
                assert!(dot(face, out) > 0.0, "det sign {det_sign}");
                let n = v[t[0] as usize].normal;
                assert!(dot(n, sub(p, centre)) > 0.0, "normals point outwards");
            }
        }
    }

    #[test]
    fn coarser_levels_have_fewer_triangles_and_are_picked_for_small_shapes() {
        let tris = |lod| MeshKind::Sphere.build_lod(lod).indices.len() / 3;
        assert!(tris(0) < tris(1) && tris(1) < tris(2));
        assert_eq!(tris(2), 2 * ROUND_SLICES * (SPHERE_STACKS - 1));
        assert_eq!((lod_for(2.0), lod_for(8.0), lod_for(50.0)), (0, 1, 2));
    }

    #[test]
    fn closed_meshes_enclose_the_volume_of_their_shape() {
        // Divergence theorem: V = (1/6) sum over triangles of a . (b x c).
        let volume = |m: &Mesh| -> f32 {
            m.indices
                .chunks(3)
                .map(|t| {
                    let [a, b, c] = [t[0], t[1], t[2]].map(|i| m.vertices[i as usize].position);
                    dot(a, cross(b, c)) / 6.0
                })
                .sum()
        };
        let n = ROUND_SLICES as f32;
        let polygon = 0.5 * n * (TAU / n).sin(); // area of the inscribed n-gon
        let cases = [
            (MeshKind::Cube, 8.0, 1e-5),
            (MeshKind::Cylinder, polygon, 1e-4),
            (MeshKind::Cone, polygon / 3.0, 1e-4),
            (MeshKind::Bone, 2.0 / 3.0, 1e-5), // two pyramids on a square of area 2, total height 1
            (MeshKind::Sphere, 4.0 / 3.0 * PI, 0.12),
        ];
        for (kind, expected, tol) in cases {
            let v = volume(&kind.build());
            assert!(
                (v - expected).abs() < tol * expected.max(1.0),
                "{kind:?}: {v} vs {expected}"
            );
        }
    }
}
