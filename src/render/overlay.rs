//! 2D geometry in pixels: filled rectangles, thick polylines with round caps and joins, and
//! glyph quads, as triangle lists of [`OverlayVertex`].
//!
//! Every solid item carries its own depth `z` and is drawn with depth test `Less` and depth
//! writes: later items get smaller `z` and cover earlier ones, while the overlapping triangles
//! of one polyline (joins, caps) are blended only once, so translucent strokes stay even.
//! Strokes are antialiased analytically (a fringe of [`FRINGE_PX`] whose coverage falls off with
//! the distance from the centre line); their partly covered fragments write a depth a hair
//! behind the stroke's own, so a fully covered fragment of the same stroke still wins there.

use super::gpu::OverlayVertex;
use super::text_atlas::GlyphQuad;

/// Below this outer-edge gap (pixels) a join gets no round fill: the quads already meet.
const JOIN_GAP_PX: f32 = 0.2;

/// Appends the two triangles of an axis-aligned quad.
pub fn push_quad(
    out: &mut Vec<OverlayVertex>,
    min: [f32; 2],
    max: [f32; 2],
    uv: [[f32; 2]; 2],
    z: f32,
    color: [f32; 4],
) {
    let v = |x: f32, y: f32, u: f32, w: f32| OverlayVertex {
        pos: [x, y],
        uv: [u, w],
        z,
        color,
    };
    let (a, b, c, d) = (
        v(min[0], min[1], uv[0][0], uv[0][1]),
        v(max[0], min[1], uv[1][0], uv[0][1]),
        v(max[0], max[1], uv[1][0], uv[1][1]),
        v(min[0], max[1], uv[0][0], uv[1][1]),
    );
    out.extend_from_slice(&[a, b, c, a, c, d]);
}

/// Appends a glyph quad whose texels map 1:1 onto pixels.
pub fn push_glyph(out: &mut Vec<OverlayVertex>, q: &GlyphQuad, color: [f32; 4]) {
    let max = [q.pos[0] + q.size[0], q.pos[1] + q.size[1]];
    let uv = [q.atlas, [q.atlas[0] + q.size[0], q.atlas[1] + q.size[1]]];
    push_quad(out, q.pos, max, uv, 0.0, color);
}

/// Sides of the polygon that stands for a disc of radius `r` pixels: chords of about 1.5 px.
pub fn disc_sides(r: f32) -> usize {
    ((std::f32::consts::TAU * r / 1.5).ceil() as usize).clamp(8, 96)
}

/// How far (pixels) stroke geometry reaches beyond the stroke's edge: the antialiasing fringe.
pub const FRINGE_PX: f32 = 0.5;

/// A stroke vertex: `uv` = (distance from the stroke's centre line or centre point, half width);
/// the stroke shader turns it into coverage clamp(half width + 1/2 - |distance|, 0, 1).
fn stroke_vertex(p: [f32; 2], distance: f32, r: f32, z: f32, color: [f32; 4]) -> OverlayVertex {
    OverlayVertex {
        pos: p,
        uv: [distance, r],
        z,
        color,
    }
}

/// A disc of radius r + [`FRINGE_PX`] around `c` whose distance varying grows from the centre.
fn push_disc(out: &mut Vec<OverlayVertex>, c: [f32; 2], r: f32, z: f32, color: [f32; 4]) {
    let outer = r + FRINGE_PX;
    let n = disc_sides(outer);
    let at = |k: usize| {
        let t = k as f32 / n as f32 * std::f32::consts::TAU;
        stroke_vertex(
            [c[0] + outer * t.cos(), c[1] + outer * t.sin()],
            outer,
            r,
            z,
            color,
        )
    };
    let centre = stroke_vertex(c, 0.0, r, z, color);
    for k in 0..n {
        out.extend_from_slice(&[centre, at(k), at(k + 1)]);
    }
}

/// Appends a polyline of `width` pixels with round caps and joins, antialiased by a fringe of
/// [`FRINGE_PX`]; nothing for an empty one.
pub fn push_polyline(out: &mut Vec<OverlayVertex>, points: &[[f32; 2]], width: f32, z: f32, color: [f32; 4]) {
    let r = 0.5 * width;
    let outer = r + FRINGE_PX;
    // Repeated points (closer than 1e-4 px to the last one kept) are skipped as they come.
    let mut last_kept: Option<[f32; 2]> = None;
    let mut pts = points.iter().copied().filter(move |p| {
        let keep = last_kept.is_none_or(|l| (p[0] - l[0]).hypot(p[1] - l[1]) > 1e-4);
        if keep {
            last_kept = Some(*p);
        }
        keep
    });
    let Some(first) = pts.next() else { return };
    push_disc(out, first, r, z, color);
    let mut prev_dir: Option<[f32; 2]> = None;
    let mut a = first;
    for b in pts {
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let d = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
        if let Some(pd) = prev_dir {
            // Round join where the quads leave a visible wedge open on the outer side.
            let turn = (pd[0] * d[1] - pd[1] * d[0])
                .atan2(pd[0] * d[0] + pd[1] * d[1])
                .abs();
            if r * turn > JOIN_GAP_PX {
                push_disc(out, a, r, z, color);
            }
        }
        let n = [-d[1] * outer, d[0] * outer];
        let v = |p: [f32; 2], side: f32| stroke_vertex(p, side * outer, r, z, color);
        let (p0, p1, p2, p3) = (
            v([a[0] + n[0], a[1] + n[1]], 1.0),
            v([b[0] + n[0], b[1] + n[1]], 1.0),
            v([b[0] - n[0], b[1] - n[1]], -1.0),
            v([a[0] - n[0], a[1] - n[1]], -1.0),
        );
        out.extend_from_slice(&[p0, p1, p2, p0, p2, p3]);
        prev_dir = Some(d);
        a = b;
    }
    if prev_dir.is_some() {
        push_disc(out, a, r, z, color);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The area covered by the union of triangles, by counting a fine grid of sample points.
    fn covered_area(tris: &[OverlayVertex], min: [f32; 2], max: [f32; 2], step: f32) -> f32 {
        let inside = |p: [f32; 2], t: &[OverlayVertex]| {
            let s = |a: [f32; 2], b: [f32; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
            let (d0, d1, d2) = (
                s(t[0].pos, t[1].pos),
                s(t[1].pos, t[2].pos),
                s(t[2].pos, t[0].pos),
            );
            (d0 >= 0.0 && d1 >= 0.0 && d2 >= 0.0) || (d0 <= 0.0 && d1 <= 0.0 && d2 <= 0.0)
        };
        let mut count = 0;
        let mut y = min[1] + 0.5 * step;
        while y < max[1] {
            let mut x = min[0] + 0.5 * step;
            while x < max[0] {
                if tris.chunks(3).any(|t| inside([x, y], t)) {
                    count += 1;
                }
                x += step;
            }
            y += step;
        }
        count as f32 * step * step
    }

    #[test]
    fn a_straight_stroke_covers_a_capsule() {
        let mut out = Vec::new();
        push_polyline(&mut out, &[[10.0, 10.0], [30.0, 10.0]], 4.0, 0.5, [1.0; 4]);
        let area = covered_area(&out, [0.0, 0.0], [40.0, 20.0], 0.05);
        // The geometry is the capsule of radius 2 grown by the fringe.
        let r = 2.0 + FRINGE_PX;
        let capsule = 20.0 * 2.0 * r + std::f32::consts::PI * r * r;
        assert!((area - capsule).abs() < 0.02 * capsule, "{area} vs {capsule}");
    }

    #[test]
    fn a_right_angle_gets_a_round_join_and_single_points_a_dot() {
        let mut out = Vec::new();
        push_polyline(
            &mut out,
            &[[0.0, 0.0], [20.0, 0.0], [20.0, 20.0]],
            6.0,
            0.5,
            [1.0; 4],
        );
        // Two capsules of length 20 and radius 3 (+ fringe) sharing one disc.
        let r = 3.0 + FRINGE_PX;
        let expected = 2.0 * 20.0 * 2.0 * r + std::f32::consts::PI * r * r;
        let area = covered_area(&out, [-5.0, -5.0], [25.0, 25.0], 0.05);
        assert!((area - expected).abs() < 0.02 * expected, "{area} vs {expected}");
        let mut dot = Vec::new();
        push_polyline(&mut dot, &[[5.0, 5.0], [5.0, 5.0]], 2.0, 0.5, [1.0; 4]);
        assert_eq!(dot.len(), 3 * disc_sides(1.0 + FRINGE_PX));
        assert!(
            dot.iter().all(|v| v.uv[1] == 1.0),
            "the half width rides along for the coverage"
        );
        let mut none = Vec::new();
        push_polyline(&mut none, &[], 2.0, 0.5, [1.0; 4]);
        assert!(none.is_empty());
    }
}
