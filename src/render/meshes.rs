//! The unit meshes the renderer instances: the five public [`Shape`]s, a low-poly hemisphere
//! (round tube caps) and the unit tube segment, all built once on the CPU.
//!
//! Every triangle winds counter-clockwise seen from outside (front face = CCW), and vertex
//! normals point outwards; `tests` check both.

use crate::draw::Shape;
use bytemuck::{Pod, Zeroable};
use std::f32::consts::{PI, TAU};

/// Tessellation of the round shapes: slices around the z axis.
pub const ROUND_SLICES: usize = 16;
/// Stacks (latitude bands) of the unit sphere.
pub const SPHERE_STACKS: usize = 12;
/// Sides of a tube segment and of its hemispherical caps.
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
    fn disk(&mut self, z: f32, up: bool) {
        let n = [0.0, 0.0, if up { 1.0 } else { -1.0 }];
        let centre = self.vertex([0.0, 0.0, z], n);
        let first = self.vertices.len() as u32;
        for k in 0..ROUND_SLICES {
            let t = k as f32 / ROUND_SLICES as f32 * TAU;
            self.vertex([t.cos(), t.sin(), z], n);
        }
        for k in 0..ROUND_SLICES as u32 {
            let (a, b) = (first + k, first + (k + 1) % ROUND_SLICES as u32);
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

    /// Builds the unit mesh.
    pub fn build(self) -> Mesh {
        let mut m = Mesh::default();
        match self {
            MeshKind::Sphere => m.sphere_patch(ROUND_SLICES, SPHERE_STACKS, 0.0, PI),
            MeshKind::Cap => m.sphere_patch(TUBE_SIDES, CAP_STACKS, 0.0, PI / 2.0),
            MeshKind::Cylinder => {
                let first = m.vertices.len() as u32;
                for k in 0..=ROUND_SLICES {
                    let t = k as f32 / ROUND_SLICES as f32 * TAU;
                    let n = [t.cos(), t.sin(), 0.0];
                    m.vertex([n[0], n[1], 0.0], n);
                    m.vertex([n[0], n[1], 1.0], n);
                }
                for k in 0..ROUND_SLICES as u32 {
                    let a = first + 2 * k;
                    m.triangle(a, a + 2, a + 3);
                    m.triangle(a, a + 3, a + 1);
                }
                m.disk(0.0, false);
                m.disk(1.0, true);
            }
            MeshKind::Cone => {
                // Side normals of the cone r = 1 - z are (cos t, sin t, 1) / sqrt 2; the apex is
                // duplicated per slice with the normal of the slice's middle.
                let s = std::f32::consts::FRAC_1_SQRT_2;
                for k in 0..ROUND_SLICES {
                    let (t0, t1) = (
                        k as f32 / ROUND_SLICES as f32 * TAU,
                        (k + 1) as f32 / ROUND_SLICES as f32 * TAU,
                    );
                    let tm = 0.5 * (t0 + t1);
                    let a = m.vertex([t0.cos(), t0.sin(), 0.0], [s * t0.cos(), s * t0.sin(), s]);
                    let b = m.vertex([t1.cos(), t1.sin(), 0.0], [s * t1.cos(), s * t1.sin(), s]);
                    let apex = m.vertex([0.0, 0.0, 1.0], [s * tm.cos(), s * tm.sin(), s]);
                    m.triangle(a, b, apex);
                }
                m.disk(0.0, false);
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

/// One vertex of the unit tube segment: the ring direction `(cos t, sin t)` and which end of the
/// segment (0 start, 1 end). Keep in sync with `VertexTube` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TubeVertex {
    pub ring: [f32; 3],
}

/// The unit tube segment: an open cylinder of [`TUBE_SIDES`] sides whose two rings the vertex
/// shader places at consecutive points of a tube.
pub fn tube_segment() -> (Vec<TubeVertex>, Vec<u32>) {
    let mut vertices = Vec::with_capacity(2 * TUBE_SIDES);
    for k in 0..TUBE_SIDES {
        let t = k as f32 / TUBE_SIDES as f32 * TAU;
        vertices.push(TubeVertex {
            ring: [t.cos(), t.sin(), 0.0],
        });
        vertices.push(TubeVertex {
            ring: [t.cos(), t.sin(), 1.0],
        });
    }
    let n = TUBE_SIDES as u32;
    let mut indices = Vec::with_capacity(6 * TUBE_SIDES);
    for k in 0..n {
        let (a, b) = (2 * k, 2 * ((k + 1) % n));
        indices.extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
    }
    (vertices, indices)
}

/// All meshes concatenated into one vertex and one index buffer, with each kind's ranges.
pub struct MeshPool {
    pub vertices: Vec<MeshVertex>,
    pub indices: Vec<u32>,
    /// Per [`MeshKind::ALL`] entry: (first index, index count, base vertex).
    pub ranges: Vec<(u32, u32, i32)>,
}

impl MeshPool {
    /// Builds every unit mesh into one pool.
    pub fn build() -> MeshPool {
        let mut pool = MeshPool {
            vertices: Vec::new(),
            indices: Vec::new(),
            ranges: Vec::new(),
        };
        for kind in MeshKind::ALL {
            let m = kind.build();
            pool.ranges.push((
                pool.indices.len() as u32,
                m.indices.len() as u32,
                pool.vertices.len() as i32,
            ));
            pool.vertices.extend_from_slice(&m.vertices);
            pool.indices.extend_from_slice(&m.indices);
        }
        pool
    }

    /// (first index, index count, base vertex) of a kind.
    pub fn range(&self, kind: MeshKind) -> (u32, u32, i32) {
        self.ranges[kind as usize]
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
        for kind in MeshKind::ALL {
            let m = kind.build();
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

    #[test]
    fn tube_segment_faces_outwards() {
        let (v, idx) = tube_segment();
        assert_eq!(idx.len(), 6 * TUBE_SIDES);
        for t in idx.chunks(3) {
            let p = [t[0], t[1], t[2]].map(|i| v[i as usize].ring);
            let face = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let outward = [p[0][0] + p[1][0] + p[2][0], p[0][1] + p[1][1] + p[2][1], 0.0];
            assert!(dot(face, outward) > 0.0);
        }
    }
}
