//! The linear solves of the Jacobian steps, for the m x P Jacobian J of the residual (m <= 6 rows):
//!
//! ```text
//! pseudo-inverse (Newton):   dx = J^+ e = J^T (J J^T)^-1 e   (m <= P)   or   (J^T J)^-1 J^T e   (m > P)
//! damped (DLS):              dx = J^T (J J^T + lambda^2 I)^-1 e = (J^T J + lambda^2 I)^-1 J^T e
//! ```
//!
//! Both go through a Cholesky factorisation of the small Gram matrix (at most 6 x 6) when that is
//! well conditioned, which is exact and several times cheaper than an SVD; otherwise, near a
//! singular configuration, through the thin SVD J = U S V^T, where the pseudo-inverse drops the
//! singular values below the cutoff:
//!
//! ```text
//! dx = sum_i f(sigma_i) (u_i . e) v_i,   f(s) = 1/s (Newton, s above the cutoff), s / (s^2 + lambda^2) (DLS)
//! ```

use nalgebra::{DMatrix, DVector, Dyn, Matrix3, Matrix6, SVD, Vector6};

/// The Gram matrix is used for the pseudo-inverse only when its smallest Cholesky pivot is at least
/// this fraction of its largest diagonal entry (sigma_min / sigma_max above about 1e-4); nearer a
/// singularity the SVD decides which singular values to drop.
const WELL_CONDITIONED: f64 = 1e-8;

/// The Gram matrix G of the m x P Jacobian J: J J^T (by rows) when m <= P, else J^T J, of size
/// d = min(m, P) <= 6, held in the top-left corner of a 6 x 6 matrix whose rest is the identity
/// (so that one fixed-size Cholesky factorisation, on the stack, serves every size).
struct Gram {
    padded: Matrix6<f64>,
    size: usize,
    by_rows: bool,
    largest_diagonal: f64,
}

impl Gram {
    /// `None` when d > 6 (a residual has at most 6 rows, so only a Jacobian of an unusual shape).
    fn of(jac: &DMatrix<f64>) -> Option<Gram> {
        let (m, p) = jac.shape();
        let by_rows = m <= p;
        let size = m.min(p);
        if size > 6 || size == 0 {
            return None;
        }
        let mut padded = Matrix6::identity();
        let columns = jac.as_slice().chunks_exact(m);
        if by_rows {
            // G = sum over columns c of J of c c^T.
            let mut g = [[0.0; 6]; 6];
            for c in columns {
                for i in 0..m {
                    for j in 0..=i {
                        g[i][j] += c[i] * c[j];
                    }
                }
            }
            for i in 0..m {
                for j in 0..=i {
                    padded[(i, j)] = g[i][j];
                    padded[(j, i)] = g[i][j];
                }
            }
        } else {
            let columns: Vec<&[f64]> = columns.collect();
            for i in 0..p {
                for j in 0..=i {
                    let v = dot(columns[i], columns[j]);
                    padded[(i, j)] = v;
                    padded[(j, i)] = v;
                }
            }
        }
        let largest_diagonal = (0..size).map(|i| padded[(i, i)]).fold(0.0, f64::max);
        Some(Gram {
            padded,
            size,
            by_rows,
            largest_diagonal,
        })
    }

    /// dx from (G + lambda^2 I) y = rhs by Cholesky, rhs = e (by rows, then dx = J^T y) or J^T e
    /// (dx = y); `None` if the factorisation fails or its smallest pivot^2 is below
    /// [`WELL_CONDITIONED`] times the largest diagonal entry of G.
    fn solve(&self, jac: &DMatrix<f64>, e: &DVector<f64>, lambda2: f64) -> Option<DVector<f64>> {
        let d = self.size;
        let mut a = self.padded;
        for i in 0..d {
            a[(i, i)] += lambda2;
        }
        let chol = a.cholesky()?;
        let l = chol.l_dirty();
        let smallest = (0..d)
            .map(|i| l[(i, i)] * l[(i, i)])
            .fold(f64::INFINITY, f64::min);
        if !(smallest >= WELL_CONDITIONED * self.largest_diagonal && self.largest_diagonal > 0.0) {
            return None;
        }
        let m = jac.nrows();
        let columns = jac.as_slice().chunks_exact(m);
        let e = e.as_slice();
        let mut rhs = Vector6::zeros();
        if self.by_rows {
            rhs.as_mut_slice()[..d].copy_from_slice(e);
        } else {
            for (r, c) in rhs.iter_mut().zip(columns.clone()) {
                *r = dot(c, e);
            }
        }
        let y = chol.solve(&rhs);
        let dx = if self.by_rows {
            DVector::from_iterator(jac.ncols(), columns.map(|c| dot(c, &y.as_slice()[..m])))
        } else {
            DVector::from_column_slice(&y.as_slice()[..d])
        };
        dx.iter().all(|v| v.is_finite()).then_some(dx)
    }
}

/// a . b for slices of one length.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// J^+ e, singular values below `cutoff * sigma_max` dropped (`cutoff` in [0, 1)).
pub(super) fn pseudo_inverse_solve(jac: &DMatrix<f64>, e: &DVector<f64>, cutoff: f64) -> DVector<f64> {
    if jac.ncols() == 0 {
        return DVector::zeros(0);
    }
    if cutoff <= 1e-6
        && let Some(dx) = Gram::of(jac).and_then(|g| g.solve(jac, e, 0.0))
    {
        return dx;
    }
    let svd = jacobian_svd(jac);
    let (_, sigma_max) = extreme_singular_values(&svd.singular_values);
    let cut = cutoff * sigma_max;
    filtered_solve(&svd, e, |s| if s > cut && s > 0.0 { 1.0 / s } else { 0.0 })
}

/// The damped solutions J^T (J J^T + lambda^2 I)^-1 e for the lambdas a DLS step tries, sharing
/// one Gram matrix (and one SVD if a Cholesky factorisation fails).
pub(super) struct DampedSolver<'a> {
    jac: &'a DMatrix<f64>,
    gram: Option<Gram>,
    svd: Option<SVD<f64, Dyn, Dyn>>,
}

impl<'a> DampedSolver<'a> {
    pub(super) fn new(jac: &'a DMatrix<f64>) -> Self {
        DampedSolver {
            jac,
            gram: Gram::of(jac),
            svd: None,
        }
    }

    /// dx = J^T (J J^T + lambda^2 I)^-1 e.
    pub(super) fn solve(&mut self, e: &DVector<f64>, lambda: f64) -> DVector<f64> {
        if self.jac.ncols() == 0 {
            return DVector::zeros(0);
        }
        let l2 = lambda * lambda;
        if let Some(dx) = self.gram.as_ref().and_then(|g| g.solve(self.jac, e, l2)) {
            return dx;
        }
        let svd = self.svd.get_or_insert_with(|| jacobian_svd(self.jac));
        filtered_solve(svd, e, |s| s / (s * s + l2))
    }
}

/// The smallest singular value of `jac` (0 for no columns).
pub(super) fn smallest_singular_value(jac: &DMatrix<f64>) -> f64 {
    if jac.ncols() == 0 {
        return 0.0;
    }
    extreme_singular_values(&jacobian_svd(jac).singular_values).0
}

/// The thin SVD J = U S V^T of the Jacobian. For the usual 3 x P position Jacobian (P >= 3) it goes
/// through the factorisation J = L Q^T (L 3 x 3 lower triangular, the columns of Q orthonormal, by
/// Gram-Schmidt on the three rows of J, each orthogonalised twice) and the SVD of the small factor:
///
/// ```text
/// L = U_L S V_L^T   =>   J = U_L S (Q V_L)^T,   so U = U_L and V = Q V_L
/// ```
///
/// Both steps are backward stable ("twice is enough" for Gram-Schmidt), so this is as accurate as a
/// direct SVD of J and several times cheaper: only a fixed-size 3 x 3 matrix is diagonalised. Other
/// shapes use the direct SVD.
pub(super) fn jacobian_svd(jac: &DMatrix<f64>) -> SVD<f64, Dyn, Dyn> {
    let (rows, cols) = jac.shape();
    if rows != 3 || cols < 3 {
        return jac.clone().svd_unordered(true, true);
    }
    let (l, q) = lq_of_rows(jac);
    let small = l.svd_unordered(true, true);
    let (Some(u_l), Some(v_t_l)) = (small.u, small.v_t) else {
        return jac.clone().svd_unordered(true, true);
    };
    let u = DMatrix::from_iterator(3, 3, u_l.iter().copied());
    // V^T = (Q V_L)^T = V_L^T Q^T, row i: sum_k (V_L^T)_ik q_k.
    let v_t = DMatrix::from_fn(3, cols, |i, j| (0..3).map(|k| v_t_l[(i, k)] * q[(j, k)]).sum());
    SVD {
        u: Some(u),
        v_t: Some(v_t),
        singular_values: DVector::from_iterator(3, small.singular_values.iter().copied()),
    }
}

/// Removes from column `k` of `q` its components along columns 0 .. k-1 (twice), adding the
/// coefficients to row `k` of `l` when given.
fn orthogonalise_column(q: &mut DMatrix<f64>, k: usize, mut l: Option<&mut Matrix3<f64>>) {
    for _ in 0..2 {
        for j in 0..k {
            let c = q.column(j).dot(&q.column(k));
            if let Some(l) = l.as_deref_mut() {
                l[(k, j)] += c;
            }
            for i in 0..q.nrows() {
                let t = q[(i, j)];
                q[(i, k)] -= c * t;
            }
        }
    }
}

/// J = L Q^T for a 3 x P matrix J (P >= 3): L lower triangular, Q with 3 orthonormal columns. A row
/// that depends on the earlier ones (to 1e-13 of the largest entry) gets L_kk = 0 and a unit vector
/// orthogonal to the earlier columns as its column of Q, so Q stays orthonormal.
fn lq_of_rows(jac: &DMatrix<f64>) -> (Matrix3<f64>, DMatrix<f64>) {
    let p = jac.ncols();
    let negligible = 1e-13 * jac.amax();
    let mut q = DMatrix::zeros(p, 3);
    let mut l = Matrix3::zeros();
    for k in 0..3 {
        for i in 0..p {
            q[(i, k)] = jac[(k, i)];
        }
        orthogonalise_column(&mut q, k, Some(&mut l));
        let mut norm = q.column(k).norm();
        if norm > negligible && norm > 0.0 {
            l[(k, k)] = norm;
        } else {
            // Complete the basis with the coordinate axis farthest from the earlier columns.
            let axis = (0..p)
                .max_by(|&a, &b| {
                    let off = |i: usize| 1.0 - (0..k).map(|j| q[(i, j)] * q[(i, j)]).sum::<f64>();
                    off(a).total_cmp(&off(b))
                })
                .unwrap_or(0);
            q.column_mut(k).fill(0.0);
            q[(axis, k)] = 1.0;
            orthogonalise_column(&mut q, k, None);
            norm = q.column(k).norm();
        }
        q.column_mut(k).unscale_mut(norm);
    }
    (l, q)
}

/// sum_i f(sigma_i) (u_i . e) v_i over the singular triplets of J: with f(s) = 1/s the pseudo-inverse
/// J^+ e, with f(s) = s / (s^2 + lambda^2) the damped solution J^T (J J^T + lambda^2 I)^-1 e.
fn filtered_solve(
    svd: &SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    e: &DVector<f64>,
    f: impl Fn(f64) -> f64,
) -> DVector<f64> {
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return DVector::zeros(0);
    };
    let mut dx = DVector::zeros(v_t.ncols());
    for (i, &sigma) in svd.singular_values.iter().enumerate() {
        let weight = f(sigma) * u.column(i).dot(e);
        if weight != 0.0 {
            for (d, v) in dx.iter_mut().zip(v_t.row(i).iter()) {
                *d += weight * v;
            }
        }
    }
    dx
}

/// The smallest and largest singular values.
fn extreme_singular_values(singular_values: &DVector<f64>) -> (f64, f64) {
    let min = singular_values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = singular_values.iter().copied().fold(0.0, f64::max);
    (min, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_svd_reconstructs_the_jacobian_with_orthonormal_factors() {
        // A 3 x 9 matrix with a nearly dependent row, like a nearly straight chain.
        let mut jac = DMatrix::from_fn(3, 9, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
        let row = jac.row(0) * 2.0 + jac.row(1) * 1e-9;
        jac.set_row(2, &row);
        let svd = jacobian_svd(&jac);
        let (u, v_t) = (svd.u.clone().unwrap(), svd.v_t.clone().unwrap());
        let rebuilt = &u * DMatrix::from_diagonal(&svd.singular_values) * &v_t;
        assert!((rebuilt - &jac).amax() < 1e-14);
        assert!((u.transpose() * &u - DMatrix::identity(3, 3)).amax() < 1e-14);
        assert!((&v_t * v_t.transpose() - DMatrix::identity(3, 3)).amax() < 1e-14);
        // The same singular values as the direct SVD, the tiny one included.
        let mut direct: Vec<f64> = jac.singular_values().iter().copied().collect();
        let mut ours: Vec<f64> = svd.singular_values.iter().copied().collect();
        direct.sort_by(f64::total_cmp);
        ours.sort_by(f64::total_cmp);
        for (a, b) in direct.iter().zip(&ours) {
            assert!((a - b).abs() < 1e-14 * direct[2], "{a} vs {b}");
        }
        assert!(ours[0] < 1e-8);
    }
}

#[cfg(test)]
mod singular_tests {
    use super::*;

    #[test]
    fn exactly_singular_jacobians_keep_orthonormal_factors() {
        // The rest pose: the x row of J is exactly zero, and a row may repeat another.
        let mut jac = DMatrix::from_fn(3, 9, |i, j| ((i * 5 + j * 2) as f64 * 0.41).cos());
        jac.row_mut(0).fill(0.0);
        let copy = jac.row(1).into_owned();
        jac.set_row(2, &copy);
        let svd = jacobian_svd(&jac);
        let (u, v_t) = (svd.u.clone().unwrap(), svd.v_t.clone().unwrap());
        assert!((&u * DMatrix::from_diagonal(&svd.singular_values) * &v_t - &jac).amax() < 1e-14);
        assert!((&v_t * v_t.transpose() - DMatrix::identity(3, 3)).amax() < 1e-14);
        let zeros = svd.singular_values.iter().filter(|&&s| s < 1e-14).count();
        assert_eq!(zeros, 2, "{}", svd.singular_values);
    }
}
