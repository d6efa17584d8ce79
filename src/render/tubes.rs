//! Thick 3D polylines ([`Tube`]) as geometry: each polyline becomes runs of ring records, a
//! circle of [`TUBE_SIDES`] vertices is swept through them ([`sweep`], one indexed triangle
//! list for all tubes of a draw: CPU rasterisers handle few large batches far better than many
//! tiny instances), with hemispherical caps at the ends of every run.
//!
//! A run breaks at a corner sharper than [`SHARP_TURN_DEG`]; the two caps meeting there form the
//! round join. Closed polylines (last point = first) without sharp corners become seamless loops.
//! The ring frame (`side` vector) is carried along by parallel transport so the rings do not
//! twist; a loop spreads its holonomy evenly so that the last ring equals the first.

use super::edges::{EdgeCandidate, EdgeCandidates, NO_FACE};
use super::gpu::LitVertex;
use super::meshes::{PlacedMesh, TUBE_SIDES};
use crate::draw::Tube;
use nalgebra::{Point3, Rotation3, Unit, Vector3};

/// Corners turning by more than this (degrees) split a tube into runs joined by round caps.
pub const SHARP_TURN_DEG: f32 = 25.0;

/// How far (pixels on screen) the centre line of a swept tube may stray from its polyline: the
/// points within this of the chord between their neighbours kept are dropped ([`simplify`]).
/// Dense curves (trails sampled every pixel or two) need a tenth of the rings for the same
/// picture, and a CPU rasteriser pays per triangle.
pub const SIMPLIFY_TOLERANCE_PX: f32 = 0.1;

/// The same for a ribbon ([`sweep_ribbon`]), whose edges are a pixel apart: a shift of its
/// centre line by s changes the coverage of its edge pixels by about s, so it may stray a
/// fiftieth of a pixel (coverage 0.02: about 5 levels of 255 in linear light at full contrast).
pub const RIBBON_SIMPLIFY_TOLERANCE_PX: f32 = 0.02;

/// One ring of a tube: centre and radius, tangent (w = 1 marks the last ring of a run), the
/// ring's reference side vector, and the linear colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubePointGpu {
    pub pos_radius: [f32; 4],
    pub tangent_end: [f32; 4],
    pub side: [f32; 4],
    pub color: [f32; 4],
}

/// (cos, sin) of the [`TUBE_SIDES`] directions around a ring, `2 pi k / TUBE_SIDES`: computed once,
/// not per tube per frame.
static RING_DIRECTIONS: std::sync::LazyLock<[(f32, f32); TUBE_SIDES]> = std::sync::LazyLock::new(|| {
    std::array::from_fn(|k| {
        let t = k as f32 / TUBE_SIDES as f32 * std::f32::consts::TAU;
        (t.cos(), t.sin())
    })
});

/// Sweeps a circle through ring records: [`TUBE_SIDES`] vertices per ring, and the quads
/// between each ring and the next unless the ring ends a run. Indices are absolute in
/// `vertices`; triangles wind counter-clockwise seen from outside. The edges along the tube
/// between neighbouring quads go to `edges` (where its silhouette runs; the rings' edges join
/// quads that turn by less than [`SHARP_TURN_DEG`], and the caps close the runs).
pub fn sweep(
    rings: &[TubePointGpu],
    vertices: &mut Vec<LitVertex>,
    indices: &mut Vec<u32>,
    edges: &mut EdgeCandidates,
) {
    let n = TUBE_SIDES;
    let table = &*RING_DIRECTIONS;
    for (i, r) in rings.iter().enumerate() {
        let c = Vector3::new(r.pos_radius[0], r.pos_radius[1], r.pos_radius[2]);
        let t = Vector3::new(r.tangent_end[0], r.tangent_end[1], r.tangent_end[2]);
        let s = Vector3::new(r.side[0], r.side[1], r.side[2]);
        let o = t.cross(&s);
        let base = vertices.len() as u32;
        for &(cs, sn) in table {
            let nrm = s * cs + o * sn;
            let p = c + nrm * r.pos_radius[3];
            vertices.push(LitVertex {
                position: [p.x, p.y, p.z],
                normal: [nrm.x, nrm.y, nrm.z],
                color: r.color,
            });
        }
        if r.tangent_end[3] == 0.0 && i + 1 < rings.len() {
            let next = base + n as u32;
            // Quad k is triangles 2k (base+k, base+k1, next+k1) and 2k + 1 (base+k, next+k1,
            // next+k) from `face`; the edge base+k -> next+k lies between quad k and quad k - 1.
            let face = (indices.len() / 3) as u32;
            for k in 0..n as u32 {
                let k1 = (k + 1) % n as u32;
                indices.extend_from_slice(&[base + k, base + k1, next + k1, base + k, next + k1, next + k]);
                let before = (k + n as u32 - 1) % n as u32;
                edges.edges.push(EdgeCandidate {
                    ends: [base + k, next + k],
                    faces: [face + 2 * k + 1, face + 2 * before],
                    crease: false,
                });
            }
        }
    }
}

/// Tubes thinner than this on screen (radius in pixels) are drawn as camera-facing ribbons.
pub const RIBBON_BELOW_PX: f32 = 1.25;

/// The smallest on-screen half-width of a ribbon, in pixels. A ribbon at least one pixel wide
/// covers a pixel centre in every row or column it crosses, so without multisampling a thin
/// guide line stays continuous instead of breaking into dashes.
pub const RIBBON_MIN_HALF_WIDTH_PX: f32 = 0.55;

/// Sweeps a camera-facing ribbon of width 2 r through ring records: two vertices per ring on
/// the line perpendicular to the tangent and the view ray, run ends pushed out by r (a square
/// cap, indistinguishable from a round one below [`RIBBON_BELOW_PX`]). The normal faces the
/// eye. This costs 2 triangles per segment instead of 2 x [`TUBE_SIDES`]. The half-width is
/// at least [`RIBBON_MIN_HALF_WIDTH_PX`]: `units_per_px_at_unit_depth` converts it to world
/// units at each ring's depth along `forward`. Its segments' two sides go to `edges` as ribbon
/// sides, the ends of its runs as open sides.
pub fn sweep_ribbon(
    rings: &[TubePointGpu],
    eye: &Point3<f32>,
    forward: &Vector3<f32>,
    units_per_px_at_unit_depth: f32,
    vertices: &mut Vec<LitVertex>,
    indices: &mut Vec<u32>,
    edges: &mut EdgeCandidates,
) {
    for (i, r) in rings.iter().enumerate() {
        let mut c = Vector3::new(r.pos_radius[0], r.pos_radius[1], r.pos_radius[2]);
        let t = Vector3::new(r.tangent_end[0], r.tangent_end[1], r.tangent_end[2]);
        let depth = (c - eye.coords).dot(forward).max(0.0);
        let radius = r.pos_radius[3].max(RIBBON_MIN_HALF_WIDTH_PX * units_per_px_at_unit_depth * depth);
        let starts_run = i == 0 || rings[i - 1].tangent_end[3] != 0.0;
        let ends_run = r.tangent_end[3] != 0.0 || i + 1 == rings.len();
        if starts_run {
            c -= t * radius;
        } else if ends_run {
            c += t * radius;
        }
        let to_eye = (eye.coords - c).try_normalize(1e-9).unwrap_or(Vector3::z());
        let w = t
            .cross(&to_eye)
            .try_normalize(1e-6)
            .unwrap_or_else(|| Vector3::new(r.side[0], r.side[1], r.side[2]));
        let base = vertices.len() as u32;
        for sign in [1.0, -1.0] {
            let p = c + w * (sign * radius);
            vertices.push(LitVertex {
                position: [p.x, p.y, p.z],
                normal: [to_eye.x, to_eye.y, to_eye.z],
                color: r.color,
            });
        }
        if !ends_run {
            // Triangle `face` (base, base+2, base+3) holds the next ring's end, `face + 1`
            // (base, base+3, base+1) this ring's.
            let face = (indices.len() / 3) as u32;
            indices.extend_from_slice(&[base, base + 2, base + 3, base, base + 3, base + 1]);
            edges.ribbon_sides.push([base, base + 2, base + 1, base + 3]);
            let open = |ends, face| EdgeCandidate {
                ends,
                faces: [face, NO_FACE],
                crease: false,
            };
            if starts_run {
                edges.edges.push(open([base, base + 1], face + 1));
            }
            if rings[i + 1].tangent_end[3] != 0.0 || i + 2 == rings.len() {
                edges.edges.push(open([base + 2, base + 3], face));
            }
        }
    }
}

/// Any unit vector perpendicular to the unit vector `t`.
pub fn perpendicular(t: &Vector3<f32>) -> Vector3<f32> {
    let a = t.abs();
    let e = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    t.cross(&e).normalize()
}

/// The affine rows of a cap: the half unit sphere z >= 0 scaled by `radius` at `p`, its pole
/// along the unit vector `dir`.
pub fn cap_instance(p: &Point3<f32>, dir: &Vector3<f32>, radius: f32, color: [f32; 4]) -> PlacedMesh {
    let x = perpendicular(dir);
    let y = dir.cross(&x);
    let cols = [x * radius, y * radius, dir * radius];
    PlacedMesh {
        rows: [0, 1, 2].map(|r| [cols[0][r], cols[1][r], cols[2][r], p[r]]),
        color,
    }
}

/// The distance from `q` to the segment from `a` to `b`.
fn distance_to_segment(q: &Point3<f32>, a: &Point3<f32>, b: &Point3<f32>) -> f32 {
    let ab = b - a;
    let t = ((q - a).dot(&ab) / ab.norm_squared().max(f32::MIN_POSITIVE)).clamp(0.0, 1.0);
    (q - (a + ab * t)).norm()
}

/// The polyline `p` with fewer points, none of the dropped ones further than `tolerance` from
/// the result: from each kept point a, the next kept point is the furthest b such that every
/// point between a and b lies within `tolerance` of the segment ab (a greedy reach-ahead, so
/// the first and the last point are always kept). A tolerance of 0 keeps every point that is
/// not exactly on its chord.
pub fn simplify(p: &[Point3<f32>], tolerance: f32) -> Vec<Point3<f32>> {
    let Some(&first) = p.first() else {
        return Vec::new();
    };
    let mut kept = vec![first];
    let mut anchor = 0;
    while anchor + 1 < p.len() {
        let mut end = anchor + 1;
        while end + 1 < p.len()
            && p[anchor + 1..=end]
                .iter()
                .all(|q| distance_to_segment(q, &p[anchor], &p[end + 1]) <= tolerance)
        {
            end += 1;
        }
        kept.push(p[end]);
        anchor = end;
    }
    kept
}

/// Appends the ring records of `tube` (colour already linear) to `points` and its caps to
/// `caps`, its polyline simplified to `tolerance` (world units; see [`simplify`]; a closed
/// polyline keeps its points if fewer than 4 would be left). The last record of every run
/// carries the run-end flag, so the segment instance that starts there is dropped by the vertex
/// shader.
pub fn push_tube(
    tube: &Tube,
    color: [f32; 4],
    tolerance: f32,
    points: &mut Vec<TubePointGpu>,
    caps: &mut Vec<PlacedMesh>,
) {
    let r = tube.radius;
    // Drop repeated points: a zero-length segment has no direction.
    let eps = 1e-4 * r;
    let mut p: Vec<Point3<f32>> = Vec::with_capacity(tube.points.len());
    for q in &tube.points {
        if p.last().is_none_or(|l| (q - l).norm() > eps) {
            p.push(*q);
        }
    }
    match p.len() {
        0 => return,
        1 => {
            caps.push(cap_instance(&p[0], &Vector3::z(), r, color));
            caps.push(cap_instance(&p[0], &-Vector3::z(), r, color));
            return;
        }
        _ => {}
    }
    let cos_sharp = SHARP_TURN_DEG.to_radians().cos();
    let closed = p.len() >= 4 && (p[0] - p[p.len() - 1]).norm() <= 1e-3 * r.max(1e-6);
    // Simplifying keeps both ends, so a closed polyline stays closed (if 4 points are left).
    let simplified = simplify(&p, tolerance);
    if !closed || simplified.len() >= 4 {
        p = simplified;
    }
    if closed {
        p.pop();
        let n = p.len();
        let dir = |i: usize| (p[(i + 1) % n] - p[i]).normalize();
        let sharp: Vec<bool> = (0..n)
            .map(|i| dir((i + n - 1) % n).dot(&dir(i)) < cos_sharp)
            .collect();
        match sharp.iter().position(|&s| s) {
            None => {
                push_loop(&p, r, color, points);
                return;
            }
            Some(start) => {
                // Open the loop at a sharp corner: start and end there.
                let mut open: Vec<Point3<f32>> = (0..=n).map(|k| p[(start + k) % n]).collect();
                std::mem::swap(&mut p, &mut open);
            }
        }
    }
    // Split the open polyline into runs at sharp corners.
    let mut run_start = 0;
    for i in 1..p.len() - 1 {
        let (a, b) = ((p[i] - p[i - 1]).normalize(), (p[i + 1] - p[i]).normalize());
        if a.dot(&b) < cos_sharp {
            push_run(&p[run_start..=i], r, color, points, caps);
            run_start = i;
        }
    }
    push_run(&p[run_start..], r, color, points, caps);
}

/// The tangent at point `i` of an open run: the segment direction at the ends, the bisector of
/// the two segment directions inside.
fn run_tangent(p: &[Point3<f32>], i: usize) -> Vector3<f32> {
    let before = (i > 0).then(|| (p[i] - p[i - 1]).normalize());
    let after = (i + 1 < p.len()).then(|| (p[i + 1] - p[i]).normalize());
    match (before, after) {
        (Some(a), Some(b)) => (a + b).try_normalize(1e-6).unwrap_or(b),
        (Some(a), None) => a,
        (None, Some(b)) => b,
        (None, None) => Vector3::z(),
    }
}

/// Parallel transport of a unit side vector `side` onto the plane perpendicular to `t`.
fn transport(side: &Vector3<f32>, t: &Vector3<f32>) -> Vector3<f32> {
    (side - t * t.dot(side))
        .try_normalize(1e-6)
        .unwrap_or_else(|| perpendicular(t))
}

fn record(p: &Point3<f32>, r: f32, t: &Vector3<f32>, side: &Vector3<f32>, color: [f32; 4]) -> TubePointGpu {
    TubePointGpu {
        pos_radius: [p.x, p.y, p.z, r],
        tangent_end: [t.x, t.y, t.z, 0.0],
        side: [side.x, side.y, side.z, 0.0],
        color,
    }
}

fn push_run(
    p: &[Point3<f32>],
    r: f32,
    color: [f32; 4],
    points: &mut Vec<TubePointGpu>,
    caps: &mut Vec<PlacedMesh>,
) {
    let last = p.len() - 1;
    let first_tangent = run_tangent(p, 0);
    let mut side = perpendicular(&first_tangent);
    for (i, q) in p.iter().enumerate() {
        let t = run_tangent(p, i);
        side = transport(&side, &t);
        points.push(record(q, r, &t, &side, color));
    }
    if let Some(end) = points.last_mut() {
        end.tangent_end[3] = 1.0;
    }
    caps.push(cap_instance(&p[0], &-first_tangent, r, color));
    caps.push(cap_instance(&p[last], &run_tangent(p, last), r, color));
}

/// A closed smooth loop through `p` (first point not repeated): n + 1 records, the last a copy
/// of the first, with the transport's holonomy spread over the loop.
fn push_loop(p: &[Point3<f32>], r: f32, color: [f32; 4], points: &mut Vec<TubePointGpu>) {
    let n = p.len();
    let tangents: Vec<Vector3<f32>> = (0..n)
        .map(|i| {
            let a = (p[i] - p[(i + n - 1) % n]).normalize();
            let b = (p[(i + 1) % n] - p[i]).normalize();
            (a + b).try_normalize(1e-6).unwrap_or(b)
        })
        .collect();
    let mut sides = Vec::with_capacity(n);
    let mut side = perpendicular(&tangents[0]);
    for t in &tangents {
        side = transport(&side, t);
        sides.push(side);
    }
    // Transport once more around to the start and measure the twist about t0.
    let back = transport(&side, &tangents[0]);
    let t0 = tangents[0];
    let twist = back.cross(&sides[0]).dot(&t0).atan2(back.dot(&sides[0]));
    let first = points.len();
    for i in 0..n {
        let turn = twist * i as f32 / n as f32;
        let s = Rotation3::from_axis_angle(&Unit::new_unchecked(tangents[i]), turn) * sides[i];
        points.push(record(&p[i], r, &tangents[i], &s, color));
    }
    let mut closing = points[first];
    closing.tangent_end[3] = 1.0;
    points.push(closing);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::primitives::circle;

    fn tube(points: Vec<Point3<f32>>) -> Tube {
        Tube {
            points,
            radius: 0.05,
            color: [1.0; 4],
        }
    }

    fn v(r: &TubePointGpu, field: fn(&TubePointGpu) -> [f32; 4]) -> Vector3<f32> {
        let a = field(r);
        Vector3::new(a[0], a[1], a[2])
    }

    #[test]
    fn a_smooth_circle_is_one_seamless_loop_without_caps() {
        let c = circle(Point3::new(0.0, 0.0, 0.3), &Vector3::z_axis(), 1.0, 96);
        let (mut pts, mut caps) = (Vec::new(), Vec::new());
        push_tube(&tube(c), [1.0; 4], 0.0, &mut pts, &mut caps);
        assert_eq!(pts.len(), 97);
        assert!(caps.is_empty());
        assert_eq!(pts[0].pos_radius, pts[96].pos_radius);
        assert_eq!(pts[0].side, pts[96].side);
        assert!(pts[..96].iter().all(|p| p.tangent_end[3] == 0.0) && pts[96].tangent_end[3] == 1.0);
        // Frames are orthonormal and change little between neighbours (no twist).
        for w in pts.windows(2) {
            let (s0, s1) = (v(&w[0], |r| r.side), v(&w[1], |r| r.side));
            let t1 = v(&w[1], |r| r.tangent_end);
            assert!(s1.dot(&t1).abs() < 1e-5 && (s1.norm() - 1.0).abs() < 1e-5);
            assert!(s0.dot(&s1) > 0.99);
        }
    }

    #[test]
    fn a_sharp_corner_splits_into_capped_runs() {
        let l = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        let (mut pts, mut caps) = (Vec::new(), Vec::new());
        push_tube(&tube(l), [1.0; 4], 0.0, &mut pts, &mut caps);
        assert_eq!(pts.len(), 4); // two runs of two records
        assert_eq!(caps.len(), 4);
        assert_eq!([pts[1].tangent_end[3], pts[3].tangent_end[3]], [1.0, 1.0]);
        assert_eq!(pts[0].tangent_end[3], 0.0);
        // The end cap of the first run points along +x at the corner.
        let end_cap = &caps[1];
        assert!((end_cap.rows[0][2] - 0.05).abs() < 1e-6 && (end_cap.rows[0][3] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn swept_quads_face_outwards_and_skip_run_ends() {
        let l = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        let (mut rings, mut caps) = (Vec::new(), Vec::new());
        push_tube(&tube(l), [1.0; 4], 0.0, &mut rings, &mut caps);
        let (mut verts, mut idx) = (Vec::new(), Vec::new());
        sweep(
            &rings,
            &mut verts,
            &mut idx,
            &mut crate::render::edges::EdgeCandidates::default(),
        );
        assert_eq!(verts.len(), 4 * TUBE_SIDES);
        assert_eq!(
            idx.len(),
            2 * 6 * TUBE_SIDES,
            "two segments; none across the run break"
        );
        for t in idx.chunks(3) {
            let p = [t[0], t[1], t[2]].map(|i| Vector3::from(verts[i as usize].position));
            let n = [t[0], t[1], t[2]].map(|i| Vector3::from(verts[i as usize].normal));
            let face = (p[1] - p[0]).cross(&(p[2] - p[0]));
            assert!(face.dot(&(n[0] + n[1] + n[2])) > 0.0);
        }
    }

    /// The largest distance from a point of `dense` to the polyline `kept`.
    fn largest_stray(dense: &[Point3<f32>], kept: &[Point3<f32>]) -> f32 {
        dense
            .iter()
            .map(|q| {
                kept.windows(2)
                    .map(|w| distance_to_segment(q, &w[0], &w[1]))
                    .fold(f32::INFINITY, f32::min)
            })
            .fold(0.0, f32::max)
    }

    #[test]
    fn simplify_keeps_the_ends_and_every_point_within_the_tolerance() {
        // A half circle of radius 1 sampled 1,000 times: chords of sagitta s = L^2 / 8 need
        // about pi / sqrt(8 s) of them.
        let dense: Vec<Point3<f32>> = (0..=1000)
            .map(|k| {
                let t = std::f32::consts::PI * k as f32 / 1000.0;
                Point3::new(t.cos(), t.sin(), 0.0)
            })
            .collect();
        let tolerance = 1e-3;
        let kept = simplify(&dense, tolerance);
        assert_eq!((kept[0], kept[kept.len() - 1]), (dense[0], dense[1000]));
        assert!(largest_stray(&dense, &kept) <= tolerance * 1.001);
        let needed = std::f32::consts::PI / (8.0 * tolerance).sqrt();
        assert!(
            (kept.len() as f32) < 1.5 * needed + 2.0 && kept.len() as f32 > needed,
            "{} points kept, about {needed} needed",
            kept.len()
        );
        // Tolerance 0 keeps every point of a curve; collinear points go at any tolerance.
        assert_eq!(simplify(&dense, 0.0).len(), dense.len());
        let line: Vec<Point3<f32>> = (0..10).map(|k| Point3::new(k as f32, 0.0, 0.0)).collect();
        assert_eq!(simplify(&line, 0.0).len(), 2);
        assert!(simplify(&[], 1.0).is_empty());
        assert_eq!(simplify(&dense[..1], 1.0).len(), 1);
    }

    #[test]
    fn simplify_keeps_a_corner_beyond_the_tolerance() {
        let l = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(0.5, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 0.5, 0.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        assert_eq!(simplify(&l, 0.1), vec![l[0], l[2], l[4]]);
        // Within the tolerance the corner may be cut, and nothing strays further than it.
        let cut = simplify(&l, 0.8);
        assert_eq!(cut, vec![l[0], l[4]]);
        assert!(largest_stray(&l, &cut) <= 0.8);
    }

    #[test]
    fn a_dense_loop_is_simplified_but_stays_a_seamless_loop() {
        let c = circle(Point3::origin(), &Vector3::z_axis(), 1.0, 960);
        let (mut pts, mut caps) = (Vec::new(), Vec::new());
        push_tube(&tube(c), [1.0; 4], 1e-3, &mut pts, &mut caps);
        assert!(caps.is_empty(), "still one closed loop");
        assert!(pts.len() < 120 && pts.len() > 40, "{} rings", pts.len());
        assert_eq!(pts[0].pos_radius, pts[pts.len() - 1].pos_radius);
        // A loop that would fall below 4 points keeps them all.
        let (mut pts, mut caps) = (Vec::new(), Vec::new());
        let coarse = circle(Point3::origin(), &Vector3::z_axis(), 1.0, 24);
        push_tube(&tube(coarse), [1.0; 4], 10.0, &mut pts, &mut caps);
        assert_eq!((pts.len(), caps.len()), (25, 0));
    }

    #[test]
    fn repeated_points_and_single_points_are_handled() {
        let p = Point3::new(0.5, 0.5, 0.5);
        let (mut pts, mut caps) = (Vec::new(), Vec::new());
        push_tube(&tube(vec![p, p, p]), [1.0; 4], 0.0, &mut pts, &mut caps);
        assert!(pts.is_empty());
        assert_eq!(caps.len(), 2);
        push_tube(&tube(Vec::new()), [1.0; 4], 0.0, &mut pts, &mut caps);
        assert_eq!(caps.len(), 2);
    }
}
