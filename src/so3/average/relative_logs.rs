//! log(R^T R_i) of many samples R_i at one rotation R, the inner loop of the iterative means
//! ([`super::karcher_mean`], [`super::geodesic_median`]): the samples as unit quaternions in
//! structure-of-arrays form, [`LANES`] of them at a time through `wide::f64x4`, and the
//! one-sample route for the rest.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use wide::{CmpLe, CmpLt, f64x4};

/// The samples as unit quaternions (w, x, y, z) with their normalised weights, for the inner
/// loops of the iterative means. log(R^T R_i) through quaternions costs about a third of the
/// matrix route (no 3x3 product, one atan2), and the quaternion log is well conditioned all the
/// way to pi, so one formula serves. The components are stored apart (structure of arrays) so
/// that [`LANES`] samples go through the arithmetic at once (`wide::f64x4`, SSE2 or NEON on any
/// 64-bit target); every lane does the same IEEE operations as the one-sample route, so the
/// results do not depend on the target.
pub(super) struct QuaternionSamples {
    w: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    weights: Vec<f64>,
}

/// Samples processed together by the inner loops.
const LANES: usize = 4;

impl QuaternionSamples {
    pub(super) fn new(samples: &[Rotation3<f64>], weights: Vec<f64>) -> Self {
        let q: Vec<[f64; 4]> = samples.iter().map(quaternion_array).collect();
        let component = |k: usize| q.iter().map(|qi| qi[k]).collect();
        QuaternionSamples {
            w: component(0),
            x: component(1),
            y: component(2),
            z: component(3),
            weights,
        }
    }

    fn sample(&self, i: usize) -> [f64; 4] {
        [self.w[i], self.x[i], self.y[i], self.z[i]]
    }

    /// The tangent space at `r`, where the samples are seen as log(R^T R_i).
    pub(super) fn at(&self, r: &Rotation3<f64>) -> TangentView<'_> {
        TangentView {
            samples: self,
            at: quaternion_array(r),
        }
    }
}

/// The samples seen from one rotation R.
pub(super) struct TangentView<'a> {
    samples: &'a QuaternionSamples,
    at: [f64; 4],
}

/// [`LogParts`] of [`LANES`] samples, and which lanes the rational form covered (the others are
/// redone one by one with [`relative_log_parts`]).
pub(super) struct LogPartsX4 {
    pub(super) vector: [f64x4; 3],
    pub(super) numerator: f64x4,
    pub(super) denominator: f64x4,
    pub(super) weight: f64x4,
    in_range: f64x4,
}

impl TangentView<'_> {
    /// Calls `lanes` with the parts of every full group of [`LANES`] samples whose lanes all took
    /// the rational form, and `one` with the parts and weight of every other sample, each sample
    /// exactly once, in a fixed order.
    pub(super) fn for_each(&self, mut lanes: impl FnMut(&LogPartsX4), mut one: impl FnMut(LogParts, f64)) {
        let s = self.samples;
        let n = s.w.len();
        let full = n - n % LANES;
        let a = self.at.map(f64x4::splat);
        let load = |v: &[f64], i: usize| f64x4::new([v[i], v[i + 1], v[i + 2], v[i + 3]]);
        for i in (0..full).step_by(LANES) {
            let b = [load(&s.w, i), load(&s.x, i), load(&s.y, i), load(&s.z, i)];
            let parts = relative_log_parts_x4(&a, &b, load(&s.weights, i));
            if parts.in_range.all() {
                lanes(&parts);
            } else {
                for k in i..i + LANES {
                    one(relative_log_parts(&self.at, &s.sample(k)), s.weights[k]);
                }
            }
        }
        for k in full..n {
            one(relative_log_parts(&self.at, &s.sample(k)), s.weights[k]);
        }
    }
}

/// The unit quaternion of `r` as (w, x, y, z), either sign.
fn quaternion_array(r: &Rotation3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(r);
    [q.w, q.i, q.j, q.k]
}

/// log(R_a^T R_b) = `vector * numerator / denominator`: `vector` is the vector part v of the
/// relative quaternion p = conj(a) b = (w, v) made w >= 0, |v| = sin(theta / 2), and the ratio
/// (>= 0) is theta / |v| (2 at theta = 0). Kept as a ratio so that each mean divides once per
/// sample: the Karcher mean by `denominator`, the median by |v| `numerator` (see
/// [`super::geodesic_median`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct LogParts {
    pub(super) vector: Vector3<f64>,
    pub(super) numerator: f64,
    pub(super) denominator: f64,
}

impl LogParts {
    #[cfg(test)]
    fn log(self) -> Vector3<f64> {
        self.vector * (self.numerator / self.denominator)
    }
}

/// The quaternion product conj(a) b as (w, x, y, z), for one sample or [`LANES`] at once.
#[inline]
fn conjugate_times<T>(a: &[T; 4], b: &[T; 4]) -> [T; 4]
where
    T: Copy + std::ops::Mul<Output = T> + std::ops::Add<Output = T> + std::ops::Sub<Output = T>,
{
    let [aw, ax, ay, az] = *a;
    let [bw, bx, by, bz] = *b;
    [
        aw * bw + ax * bx + ay * by + az * bz,
        aw * bx - ax * bw - ay * bz + az * by,
        aw * by + ax * bz - ay * bw - az * bx,
        aw * bz - ax * by + ay * bx - az * bw,
    ]
}

/// log(R_a^T R_b) from unit quaternions a, b of R_a, R_b: p = conj(a) b, made w >= 0 (the double
/// cover), then the angle-axis vector
///
/// ```text
/// omega = 2 atan2(|v|, w) v / |v| = 4 atan(t) / |v| v,   p = (w, v),   t = |v| / (1 + w)
/// ```
///
/// by the tangent half-angle identity atan2(s, w) = 2 atan(s / (1 + w)) for a unit (w, s), s >= 0.
/// With w >= 0, t = tan(theta / 4) lies in [0, 1]; up to t = [`ATAN_REDUCTION`] (theta below 134
/// degrees: every sample but the farthest outliers of a mean) Cephes' rational form
/// atan(t) = t (1 + z P(z) / Q(z)), z = t^2 = |v|^2 / (1 + w)^2, gives theta / |v| without a
/// square root, and with t / |v| = 1 / (1 + w),
///
/// ```text
/// theta / |v| = 4 (Q(z) + z P(z)) / (Q(z) (1 + w))
/// ```
///
/// Beyond it [`half_angle`] serves. The denominator 1 + w lies in [1, 2], so the formula is as
/// accurate at theta -> 0 (theta / |v| -> 2) as at theta -> pi; both routes agree with
/// `f64::atan2` to a few ulp.
#[inline]
fn relative_log_parts(a: &[f64; 4], b: &[f64; 4]) -> LogParts {
    let [w, x, y, z] = conjugate_times(a, b);
    // p and -p are the same rotation.
    let (w, vector) = if w < 0.0 {
        (-w, Vector3::new(-x, -y, -z))
    } else {
        (w, Vector3::new(x, y, z))
    };
    let s2 = x * x + y * y + z * z;
    let u = 1.0 + w;
    let t2 = s2 / (u * u);
    let (numerator, denominator) = if t2 <= ATAN_REDUCTION * ATAN_REDUCTION {
        let (p, q) = atan_rational(t2);
        (4.0 * (q + t2 * p), q * u)
    } else {
        let s = s2.sqrt();
        (2.0 * half_angle(s, w), s)
    };
    LogParts {
        vector,
        numerator,
        denominator,
    }
}

/// [`relative_log_parts`] of [`LANES`] samples `b` (components apart) by the rational form alone,
/// with `in_range` marking the lanes where it applies (the same operations lane by lane, so an
/// in-range lane gives the same bits as the one-sample route).
#[inline]
fn relative_log_parts_x4(a: &[f64x4; 4], b: &[f64x4; 4], weight: f64x4) -> LogPartsX4 {
    let [w, x, y, z] = conjugate_times(a, b);
    let flip = w.cmp_lt(f64x4::ZERO);
    let w = flip.blend(-w, w);
    let vector = [flip.blend(-x, x), flip.blend(-y, y), flip.blend(-z, z)];
    let s2 = x * x + y * y + z * z;
    let u = f64x4::ONE + w;
    let t2 = s2 / (u * u);
    let (p, q) = atan_rational(t2);
    LogPartsX4 {
        vector,
        numerator: f64x4::splat(4.0) * (q + t2 * p),
        denominator: q * u,
        weight,
        in_range: t2.cmp_le(f64x4::splat(ATAN_REDUCTION * ATAN_REDUCTION)),
    }
}

/// Below this argument Cephes' rational form of atan needs no range reduction.
const ATAN_REDUCTION: f64 = 0.66;

/// (P(z), Q(z)) of Cephes' atan(x) = x + x z P(z) / Q(z), z = x^2, |x| <= [`ATAN_REDUCTION`],
/// for one argument or [`LANES`] at once.
#[inline]
fn atan_rational<T>(z: T) -> (T, T)
where
    T: Copy + From<f64> + std::ops::Mul<Output = T> + std::ops::Add<Output = T>,
{
    let c = |v: f64| T::from(v);
    let p = (((c(ATAN_P[0]) * z + c(ATAN_P[1])) * z + c(ATAN_P[2])) * z + c(ATAN_P[3])) * z + c(ATAN_P[4]);
    let q =
        ((((z + c(ATAN_Q[0])) * z + c(ATAN_Q[1])) * z + c(ATAN_Q[2])) * z + c(ATAN_Q[3])) * z + c(ATAN_Q[4]);
    (p, q)
}

/// Cephes' rational approximation atan(x) = x + x z P(z) / Q(z), z = x^2, for |x| <= 0.66
/// (S. L. Moshier, Cephes Math Library, atan.c), digits as published there.
#[allow(clippy::excessive_precision)]
const ATAN_P: [f64; 5] = [
    -8.750608600031904122785e-1,
    -1.615753718733365076637e1,
    -7.500855792314704667340e1,
    -1.228866684490136173410e2,
    -6.485021904942025371773e1,
];
#[allow(clippy::excessive_precision)]
const ATAN_Q: [f64; 5] = [
    2.485846490142306297962e1,
    1.650270098316988542046e2,
    4.328810604912902668951e2,
    4.853903996359136964868e2,
    1.945506571482613964425e2,
];

/// atan2(s, w) for s, w >= 0 (not both 0), the half angle of a quaternion with w >= 0, within
/// 2 ulp of `f64::atan2` and about twice as fast: the inner loops of the means spend most of
/// their time here. Reduces to t = min(s, w) / max(s, w) in [0, 1], then to |x| <= 0.66 by
/// atan(t) = pi / 4 + atan((t - 1) / (t + 1)), then Cephes' rational approximation.
#[inline]
fn half_angle(s: f64, w: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    let swapped = s > w;
    let t = if swapped { w / s } else { s / w };
    let (offset, x) = if t > ATAN_REDUCTION {
        (FRAC_PI_4, (t - 1.0) / (t + 1.0))
    } else {
        (0.0, t)
    };
    let z = x * x;
    let (p, q) = atan_rational(z);
    let atan_t = offset + (x + x * z * p / q);
    if swapped { FRAC_PI_2 - atan_t } else { atan_t }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::maps::{exp, log};

    #[test]
    fn half_angle_is_within_two_ulp_of_atan2_on_the_quarter_circle() {
        let n = 200_000;
        let mut worst = 0.0f64;
        for k in 0..=n {
            let phi = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
            let (s, w) = (phi.sin(), phi.cos());
            let (fast, libm) = (half_angle(s, w), s.atan2(w));
            if libm > 0.0 {
                worst = worst.max((fast - libm).abs() / libm);
            } else {
                assert_eq!(fast, 0.0);
            }
        }
        assert!(worst <= 2.0 * f64::EPSILON, "relative error {worst:e}");
        // Unnormalised arguments too (the quaternion product is unit only to rounding).
        assert!((half_angle(3.0, 4.0) - 3f64.atan2(4.0)).abs() < 1e-16);
        assert!((half_angle(1.0, 0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-16);
    }

    #[test]
    fn relative_log_matches_the_matrix_log_everywhere_it_is_unique() {
        let a = Rotation3::from_scaled_axis(Vector3::new(0.3, -0.4, 0.9));
        for w in [
            Vector3::zeros(),
            Vector3::new(1e-9, 0.0, 0.0),
            Vector3::new(1e-5, -2e-5, 0.0),
            Vector3::new(0.5, 0.2, -0.1),
            Vector3::new(-1.0, 2.0, 0.5),
            Vector3::new(0.0, 0.0, std::f64::consts::PI - 1e-7),
            // Either side of the switch to half_angle at theta = 4 atan(0.66) = 133.7 degrees.
            Vector3::new(0.0, 1.0, 0.0) * (4.0 * ATAN_REDUCTION.atan() - 1e-9),
            Vector3::new(0.0, 1.0, 0.0) * (4.0 * ATAN_REDUCTION.atan() + 1e-9),
        ] {
            let b = a * exp(&w);
            let fast = relative_log_parts(&quaternion_array(&a), &quaternion_array(&b)).log();
            assert!((fast - log(&(a.inverse() * b))).norm() < 1e-13, "{w}");
        }
    }

    /// `n` rotations spread up to 170 degrees from `a` (some beyond the rational form's range).
    fn spread(a: &Rotation3<f64>, n: usize) -> Vec<Rotation3<f64>> {
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.7;
                let axis = Vector3::new(t.sin(), (1.3 * t).cos(), 0.4).normalize();
                a * exp(&(axis * (170f64.to_radians() * ((i * 37) % 11) as f64 / 10.0)))
            })
            .collect()
    }

    #[test]
    fn the_four_lane_logs_give_the_bits_of_the_one_sample_route_and_flag_the_rest() {
        let a = Rotation3::from_scaled_axis(Vector3::new(0.3, -0.4, 0.9));
        let samples = spread(&a, 40);
        let q = QuaternionSamples::new(&samples, vec![0.025; 40]);
        let at = quaternion_array(&a).map(f64x4::splat);
        let (mut in_range, mut out_of_range) = (0, 0);
        for i in (0..40).step_by(LANES) {
            let b = [&q.w, &q.x, &q.y, &q.z].map(|c| f64x4::new([c[i], c[i + 1], c[i + 2], c[i + 3]]));
            let lanes = relative_log_parts_x4(&at, &b, f64x4::splat(0.025));
            for k in 0..LANES {
                let one = relative_log_parts(&quaternion_array(&a), &q.sample(i + k));
                let theta = one.log().norm();
                if lanes.in_range.to_array()[k] != 0.0 {
                    in_range += 1;
                    assert!(theta < 4.0 * ATAN_REDUCTION.atan() + 1e-12, "{theta}");
                    let v = one.vector;
                    assert_eq!([v.x, v.y, v.z], lanes.vector.map(|c| c.to_array()[k]));
                    assert_eq!(one.numerator, lanes.numerator.to_array()[k]);
                    assert_eq!(one.denominator, lanes.denominator.to_array()[k]);
                } else {
                    out_of_range += 1;
                    assert!(theta > 4.0 * ATAN_REDUCTION.atan() - 1e-12, "{theta}");
                }
            }
        }
        assert!(in_range > 10 && out_of_range > 5, "{in_range} {out_of_range}");
    }

    #[test]
    fn every_sample_is_visited_once_whatever_the_count() {
        let a = Rotation3::from_scaled_axis(Vector3::new(-0.2, 0.1, 0.5));
        for n in 1..=13 {
            let samples = spread(&a, n);
            // Weight 2^i tells which samples were seen: their sum is 2^n - 1 exactly.
            let q = QuaternionSamples::new(&samples, (0..n).map(|i| (1u64 << i) as f64).collect());
            let view = q.at(&a);
            let (mut lanes, mut one) = (0.0, 0.0);
            let (mut lane_sum, mut one_sum) = (Vector3::zeros(), Vector3::zeros());
            view.for_each(
                |p| {
                    lanes += p.weight.reduce_add();
                    let k = p.numerator / p.denominator;
                    lane_sum += Vector3::from(p.vector.map(|v| (v * k).reduce_add()));
                },
                |p, wi| {
                    one += wi;
                    one_sum += p.log();
                },
            );
            assert_eq!(lanes + one, ((1u64 << n) - 1) as f64, "n = {n}");
            let sum = lane_sum + one_sum;
            let expected: Vector3<f64> = samples.iter().map(|r| log(&(a.inverse() * r))).sum();
            assert!((sum - expected).norm() < 1e-12, "n = {n}: {sum} vs {expected}");
        }
    }
}
