//! Projection of an arbitrary 3x3 matrix onto SO(3), the lecture's
//! pi_SO(3)(M) = argmin_{R in SO(3)} ||M - R||_F^2, by the SVD with the determinant fix.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// A singular value at most this fraction of the largest counts as zero when deciding the rank
/// of M (rank below 2 makes the projection non-unique).
pub const RANK_TOLERANCE: f64 = 1e-12;

/// What [`project_to_so3`] had to decide, besides computing the unique answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProjectionChoice {
    /// det(M) > 0 and rank >= 2: R = U V^T, the unique nearest rotation (the polar factor).
    Unique,
    /// det(M) <= 0 and rank >= 2: U V^T would be a reflection, so the singular vector of the
    /// smallest singular value is flipped, R = U diag(1, 1, -1) V^T. Unique unless the two
    /// smallest singular values are equal (then [`ProjectionChoice::ReflectionTie`]).
    ReflectionFixed,
    /// det(M) < 0 with s2 = s3 (to [`RANK_TOLERANCE`]): a whole circle of rotations is nearest;
    /// the one from the SVD's own third singular vector is returned (deterministic for the
    /// same input).
    ReflectionTie,
    /// Rank 1, M = s1 u1 v1^T: every rotation with R v1 = u1 is nearest (a circle). Chosen: the
    /// smallest rotation taking v1 to u1 (about v1 x u1; a half turn about the axis
    /// perpendicular to v1 with the largest component if u1 = -v1).
    RankOne,
    /// M = 0: every rotation is equally near; the identity is returned.
    RankZero,
    /// M has a NaN or infinite entry: nothing is nearest; the identity is returned and
    /// `degenerate` is set so that callers can refuse it.
    NotFinite,
}

/// The result of [`project_to_so3`]: the rotation and the facts about M that explain it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The nearest rotation, argmin ||M - R||_F (see [`Projection::choice`] when not unique).
    pub rotation: Rotation3<f64>,
    /// The singular values s1 >= s2 >= s3 >= 0 of M (zeros when M is not finite).
    pub singular_values: Vector3<f64>,
    /// det(M) (NaN is never stored: 0 when M is not finite).
    pub determinant: f64,
    /// Whether M has rank below 2 (s2 <= [`RANK_TOLERANCE`] s1) or is not finite, so that the
    /// nearest rotation is not unique and `rotation` is a documented choice.
    pub degenerate: bool,
    /// Which case applied and so what was chosen.
    pub choice: ProjectionChoice,
}

/// The rotation nearest to `m` in the Frobenius norm, with the SVD M = U S V^T:
///
/// ```text
/// R = U diag(1, 1, d) V^T,   d = sign(det(U V^T))
/// ```
///
/// which maximises trace(R^T M). Never NaN: degenerate inputs (rank < 2, non-finite entries)
/// get the deterministic choices described in [`ProjectionChoice`].
pub fn project_to_so3(m: &Matrix3<f64>) -> Projection {
    if m.iter().any(|x| !x.is_finite()) {
        return Projection {
            rotation: Rotation3::identity(),
            singular_values: Vector3::zeros(),
            determinant: 0.0,
            degenerate: true,
            choice: ProjectionChoice::NotFinite,
        };
    }
    // The projection does not depend on the scale of M; work on M / max|m_ij| so that huge or
    // subnormal entries neither overflow nor underflow, and scale the reported numbers back.
    let magnitude = m.amax();
    if magnitude == 0.0 {
        return Projection {
            rotation: Rotation3::identity(),
            singular_values: Vector3::zeros(),
            determinant: 0.0,
            degenerate: true,
            choice: ProjectionChoice::RankZero,
        };
    }
    let normalised = m / magnitude;
    let unit_determinant = normalised.determinant();
    // det(M) = det(M / c) c^3 (may overflow to infinity for entries beyond ~1e100, never NaN).
    let determinant = if unit_determinant == 0.0 {
        0.0
    } else {
        unit_determinant * magnitude.powi(3)
    };
    let svd = normalised.svd(true, true);
    let s = svd.singular_values * magnitude;
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        // Unreachable: nalgebra returns U and V^T when asked. Keep a defined, flagged answer.
        return Projection {
            rotation: Rotation3::identity(),
            singular_values: s,
            determinant,
            degenerate: true,
            choice: ProjectionChoice::NotFinite,
        };
    };
    let unit_s = svd.singular_values; // s / max|m_ij|, with unit_s[0] >= 1
    let (rotation, choice) = if unit_s[1] <= RANK_TOLERANCE * unit_s[0] {
        let u1 = u.column(0).into_owned();
        let v1 = v_t.row(0).transpose();
        (smallest_rotation_between(&v1, &u1), ProjectionChoice::RankOne)
    } else {
        let mut d = Matrix3::identity();
        let reflection = (u * v_t).determinant() < 0.0;
        if reflection {
            d[(2, 2)] = -1.0;
        }
        let r = Rotation3::from_matrix_unchecked(u * d * v_t);
        let choice = if !reflection {
            ProjectionChoice::Unique
        } else if unit_s[1] - unit_s[2] <= RANK_TOLERANCE * unit_s[0] {
            ProjectionChoice::ReflectionTie
        } else {
            ProjectionChoice::ReflectionFixed
        };
        (r, choice)
    };
    Projection {
        rotation,
        singular_values: s,
        determinant,
        degenerate: matches!(choice, ProjectionChoice::RankOne | ProjectionChoice::RankZero),
        choice,
    }
}

/// The rotation of smallest angle taking the unit vector `from` to the unit vector `to`: about
/// from x to by the angle between them; for opposite vectors a half turn about the unit vector
/// perpendicular to `from` obtained from the coordinate axis least aligned with it.
pub fn smallest_rotation_between(from: &Vector3<f64>, to: &Vector3<f64>) -> Rotation3<f64> {
    let cross = from.cross(to);
    let sin = cross.norm();
    let cos = from.dot(to);
    if sin > 1e-12 || cos > 0.0 {
        let theta = sin.atan2(cos);
        let axis = if sin > 0.0 { cross / sin } else { Vector3::z() };
        return super::maps::exp(&(axis * theta));
    }
    // Opposite: pick the coordinate axis least aligned with `from`, orthogonalise.
    let k = (0..3)
        .min_by(|&i, &j| from[i].abs().total_cmp(&from[j].abs()))
        .unwrap_or(0);
    let e = Vector3::ith(k, 1.0);
    let perpendicular = (e - from * from.dot(&e)).normalize();
    super::maps::exp(&(perpendicular * std::f64::consts::PI))
}

/// How far `m` is from being orthogonal, ||M^T M - I||_F (0 for a rotation or a reflection).
/// The command line rejects a `matrix:` rotation when this exceeds its tolerance.
pub fn orthogonality_error(m: &Matrix3<f64>) -> f64 {
    (m.transpose() * m - Matrix3::identity()).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::maps::exp;

    #[test]
    fn projection_of_a_rotation_is_itself() {
        let r = exp(&Vector3::new(0.3, 2.0, -1.0));
        let p = project_to_so3(r.matrix());
        assert_eq!(p.choice, ProjectionChoice::Unique);
        assert!((p.rotation.matrix() - r.matrix()).norm() < 1e-14);
        assert!((p.determinant - 1.0).abs() < 1e-14);
    }

    #[test]
    fn reflections_and_degenerate_matrices_give_rotations() {
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * 2.0;
        let p = project_to_so3(&reflection);
        assert_eq!(p.choice, ProjectionChoice::ReflectionTie);
        assert!((p.rotation.matrix().determinant() - 1.0).abs() < 1e-14);
        let rank_one = Vector3::new(0.0, 0.0, 1.0) * Vector3::new(1.0, 0.0, 0.0).transpose();
        let p = project_to_so3(&rank_one);
        assert!(p.degenerate && p.choice == ProjectionChoice::RankOne);
        // Nearest: R x = z.
        assert!((p.rotation * Vector3::x() - Vector3::z()).norm() < 1e-14);
        let p = project_to_so3(&Matrix3::from_element(f64::NAN));
        assert!(p.degenerate && p.rotation == Rotation3::identity());
        assert!(project_to_so3(&Matrix3::zeros()).degenerate);
    }

    #[test]
    fn huge_and_tiny_scales_neither_overflow_nor_underflow() {
        let r = exp(&Vector3::new(1.0, -0.5, 0.25));
        for scale in [1e-300, 1e-200, 1e150, 1e300] {
            let p = project_to_so3(&(r.matrix() * scale));
            assert!(
                (p.rotation.matrix() - r.matrix()).norm() < 1e-14,
                "scale {scale:e}"
            );
            assert!(!p.determinant.is_nan() && p.choice == ProjectionChoice::Unique);
        }
        // Subnormal entries carry fewer digits, but the answer is still the nearest rotation.
        let p = project_to_so3(&(r.matrix() * 1e-310));
        assert!((p.rotation.matrix() - r.matrix()).norm() < 1e-10);
    }
}
