//! The linear solves of the Jacobian steps, for the m x P Jacobian J of the residual (m <= 6 rows):
//!
//! ```text
//! pseudo-inverse (Newton):   dx = J^+ e = J^T (J J^T)^-1 e   (m <= P)   or   (J^T J)^-1 J^T e   (m > P)
//! damped (DLS):              dx = J^T (J J^T + lambda^2 I)^-1 e = (J^T J + lambda^2 I)^-1 J^T e
//! ```
//!
//! Both go through a Cholesky factorisation (its square-root-free form, L D L^T) of the small
//! Gram matrix (at most 6 x 6) when that is well conditioned (once the exactly zero rows of J are
//! set aside, see [`Gram`]), which is exact and several times cheaper than an SVD; otherwise, near
//! a singular configuration, through the thin SVD J = U S V^T, where the pseudo-inverse drops the
//! singular values below the cutoff:
//!
//! ```text
//! dx = sum_i f(sigma_i) (u_i . e) v_i,   f(s) = 1/s (Newton, s above the cutoff), s / (s^2 + lambda^2) (DLS)
//! ```

use nalgebra::{DMatrix, DVector, Dyn, Matrix3, SVD};

/// The Gram matrix is used for the pseudo-inverse only when its smallest Cholesky pivot is at least
/// this fraction of its largest diagonal entry (sigma_min / sigma_max above about 1e-4); nearer a
/// singularity the SVD decides which singular values to drop.
const WELL_CONDITIONED: f64 = 1e-8;

/// `f::<D>(args)` with the runtime size in 1..=6 as the constant D, so that the loops over the
/// small Gram matrix unroll (sizes above 6 never reach here: [`Gram::of_columns`] refuses them).
macro_rules! with_size {
    ($d:expr, $f:ident($($arg:expr),*)) => {
        match $d {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            _ => $f::<6>($($arg),*),
        }
    };
}

/// `$body` with `$i` bound to 0, 1, ... D - 1 in turn as literals (D <= 6): the loop over the
/// rows or columns of a small factor written out, so that the loops inside it, whose bounds
/// depend on `$i`, have constant trip counts and unroll (as a `for` loop over `$i` they do not,
/// and their counters cost a quarter of a 6 x 6 solve). `$body` may `return`.
macro_rules! for_each_index {
    ($d:expr, $i:ident => $body:block) => {
        for_each_index!(@ $d, $i, $body, 0 1 2 3 4 5)
    };
    ($d:expr, rev $i:ident => $body:block) => {
        for_each_index!(@ $d, $i, $body, 5 4 3 2 1 0)
    };
    (@ $d:expr, $i:ident, $body:block, $($n:literal)*) => {
        $(
            if $n < $d {
                let $i: usize = $n;
                $body
            }
        )*
    };
}

/// The Gram matrix G of the m x P Jacobian J: J J^T (by rows) when m <= P, else J^T J, of size
/// d = min(m, P) <= 6, its lower triangle in the top-left corner of a 6 x 6 array on the stack, so
/// that one Cholesky factorisation written for d <= 6 serves every size (3 x 3 for a position
/// target: 9 multiply-adds to factor instead of a padded 6 x 6's 56).
///
/// A zero diagonal entry G_ii is an exactly zero row i of J (by rows; a zero column by columns),
/// as the straight rest pose of a lecture chain has (every lever along x, so no column moves the
/// tip along x). Its singular value is exactly 0, which the pseudo-inverse drops and the damped
/// solve multiplies by nothing, so both solve the system without row i and set y_i = 0:
///
/// ```text
/// J = P^T [J_r; 0]   =>   J^+ e = J_r^+ e_r,   J^T (J J^T + lambda^2 I)^-1 e = J_r^T (J_r J_r^T + lambda^2 I)^-1 e_r
/// ```
///
/// The solves do that by factoring G with such an entry replaced by the largest diagonal entry
/// (its row and column are exactly zero, so the other rows' factor is unchanged) and a zero
/// right-hand side there: a Cholesky solve of the reduced system instead of an SVD.
struct Gram {
    g: [[f64; 6]; 6],
    size: usize,
    by_rows: bool,
    largest_diagonal: f64,
}

impl Gram {
    /// `None` when d > 6 (a residual has at most 6 rows, so only a Jacobian of an unusual shape).
    fn of(jac: &DMatrix<f64>) -> Option<Gram> {
        Gram::of_columns(jac.as_slice(), jac.nrows())
    }

    /// [`Gram::of`] for a Jacobian given by its columns of `m` entries one after another
    /// (column-major, as a `DMatrix` stores it).
    // Indices as in the formulas; with the size a constant the loops unroll.
    #[allow(clippy::needless_range_loop)]
    fn of_columns(cols: &[f64], m: usize) -> Option<Gram> {
        if m == 0 {
            return None;
        }
        let p = cols.len() / m;
        let by_rows = m <= p;
        let size = m.min(p);
        if size > 6 || size == 0 {
            return None;
        }
        let g = if by_rows {
            rows_gram_of(cols, m)
        } else if m == 6 {
            with_size!(p, columns_gram_6(cols))
        } else {
            let mut g = [[0.0; 6]; 6];
            let column = |i: usize| &cols[i * m..(i + 1) * m];
            for i in 0..p {
                for j in 0..=i {
                    g[i][j] = dot(column(i), column(j));
                }
            }
            g
        };
        let largest_diagonal = (0..size).map(|i| g[i][i]).fold(0.0, f64::max);
        Some(Gram {
            g,
            size,
            by_rows,
            largest_diagonal,
        })
    }

    /// Whether G + lambda^2 I = L D L^T factors: false if a pivot d_j is below
    /// [`WELL_CONDITIONED`] times the largest diagonal entry of G (then sigma_min / sigma_max is
    /// below about 1e-4 and the SVD decides instead).
    fn factors(&self, lambda2: f64) -> bool {
        with_size!(self.size, factors_of(self, lambda2))
    }

    /// dx from (G + lambda^2 I) y = rhs by Cholesky, rhs = e (by rows, then dx = J^T y) or J^T e
    /// (dx = y); `None` if G + lambda^2 I does not factor ([`Gram::factors`]).
    #[cfg(test)]
    fn solve(&self, jac: &DMatrix<f64>, e: &DVector<f64>, lambda2: f64) -> Option<DVector<f64>> {
        let mut dx = DVector::zeros(jac.ncols());
        self.solve_into(
            jac.as_slice(),
            jac.nrows(),
            e.as_slice(),
            lambda2,
            dx.as_mut_slice(),
        )
        .then_some(dx)
    }

    /// [`Gram::solve`] for the columns `cols` of `m` entries each, into `dx` (one entry per
    /// column); false (and `dx` unspecified) if G + lambda^2 I does not factor
    /// ([`Gram::factors`]) or dx is not finite.
    fn solve_into(&self, cols: &[f64], m: usize, e: &[f64], lambda2: f64, dx: &mut [f64]) -> bool {
        with_size!(self.size, solve_with(self, cols, m, e, lambda2, dx))
    }

    /// The smallest eigenvalue of G (sigma_min(J)^2) when G is well conditioned (as
    /// [`Gram::factors`] decides), in closed form for d = 3 (the trigonometric solution of the
    /// characteristic cubic, absolute error ~ 1e-16 ||G||, so sigma_min to ~1e-8 relative at the
    /// worst conditioning accepted, far better above it); `None` otherwise.
    fn smallest_eigenvalue(&self) -> Option<f64> {
        if self.size != 3 {
            return None;
        }
        if !self.factors(0.0) {
            return None;
        }
        let g = &self.g;
        let (a, b, c) = (g[0][0], g[1][1], g[2][2]);
        let (x, y, z) = (g[1][0], g[2][0], g[2][1]);
        let off = x * x + y * y + z * z;
        let q = (a + b + c) / 3.0;
        let (da, db, dc) = (a - q, b - q, c - q);
        let p2 = da * da + db * db + dc * dc + 2.0 * off;
        if p2 <= 0.0 {
            return Some(q);
        }
        let p = (p2 / 6.0).sqrt();
        // det((G - q I) / p) / 2, clamped into [-1, 1] against rounding.
        let det = da * (db * dc - z * z) - x * (x * dc - z * y) + y * (x * z - db * y);
        let r = (det / (2.0 * p * p * p)).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        Some((q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos()).max(0.0))
    }
}

/// G = J J^T = sum over the columns c of J of c c^T (lower triangle), J with M rows.
// Indices as in the formulas; with the size a constant the loops unroll.
#[allow(clippy::needless_range_loop)]
fn rows_gram<const M: usize>(cols: &[f64]) -> [[f64; 6]; 6] {
    let mut g = [[0.0; 6]; 6];
    for c in cols.chunks_exact(M) {
        let c: &[f64; M] = c.try_into().unwrap_or(&[0.0; M]);
        for i in 0..M {
            for j in 0..=i {
                g[i][j] += c[i] * c[j];
            }
        }
    }
    g
}

/// G = J^T J (lower triangle) for P < 6 columns of 6 rows each (a pose target's Jacobian with
/// joints held), G_ij = c_i . c_j: [`Gram::of_columns`]'s loop with the sizes constants, so
/// that it unrolls (the same sums).
// Indices as in the formulas.
#[allow(clippy::needless_range_loop)]
fn columns_gram_6<const P: usize>(cols: &[f64]) -> [[f64; 6]; 6] {
    let mut g = [[0.0; 6]; 6];
    let column = |i: usize| -> &[f64; 6] { cols[i * 6..(i + 1) * 6].try_into().unwrap_or(&[0.0; 6]) };
    for_each_index!(P, i => {
        for j in 0..=i {
            g[i][j] = dot(column(i), column(j));
        }
    });
    g
}

/// [`rows_gram`] for `m` rows (1..=6): [`rows_gram_6`] for a full pose target.
fn rows_gram_of(cols: &[f64], m: usize) -> [[f64; 6]; 6] {
    if m == 6 {
        return rows_gram_6(cols);
    }
    with_size!(m, rows_gram(cols))
}

/// The (row i, first column j) of the lower triangle's entries taken in pairs along a row,
/// g[i][j] and g[i][j + 1] (the second dropped where j + 1 > i): twelve pairs hold the 21 entries of
/// a 6 x 6 lower triangle.
const GRAM_6_PAIRS: [(usize, usize); 12] = [
    (0, 0),
    (1, 0),
    (2, 0),
    (2, 2),
    (3, 0),
    (3, 2),
    (4, 0),
    (4, 2),
    (4, 4),
    (5, 0),
    (5, 2),
    (5, 4),
];

/// [`rows_gram`] for 6 rows with the sums in pairs: for each column c,
/// (g_ij, g_i,j+1) += c_i (c_j, c_j+1) over [`GRAM_6_PAIRS`], twelve two-lane sums that the
/// compiler keeps in (SIMD) registers across all the columns instead of 21 scalar sums in memory.
/// Every entry is the same products added in the same order as in [`rows_gram`], so the result is
/// the same to the bit.
fn rows_gram_6(cols: &[f64]) -> [[f64; 6]; 6] {
    let mut sums = [[0.0; 2]; 12];
    for c in cols.chunks_exact(6) {
        for (sum, &(i, j)) in sums.iter_mut().zip(&GRAM_6_PAIRS) {
            sum[0] += c[i] * c[j];
            sum[1] += c[i] * c[j + 1];
        }
    }
    let mut g = [[0.0; 6]; 6];
    for (sum, &(i, j)) in sums.iter().zip(&GRAM_6_PAIRS) {
        g[i][j] = sum[0];
        if j < i {
            g[i][j + 1] = sum[1];
        }
    }
    g
}

/// The square-root-free Cholesky factorisation G + lambda^2 I = L D L^T of size D: L unit lower
/// triangular (its strict lower triangle), and the reciprocals 1 / d_j of D, by which its column j
/// and the solve multiply. No square root and one division per column: both are several times
/// the latency of a product, and they are on the solve's chain of dependent operations (L L^T
/// with L_jj = sqrt(d_j) takes a square root and a division a column). Sized D rather than 6, so
/// that a solve neither clears nor copies a padded 6 x 6 array.
struct Ldl<const D: usize> {
    l: [[f64; D]; D],
    inverse_pivot: [f64; D],
}

/// [`Gram::factors`] for size D.
fn factors_of<const D: usize>(gram: &Gram, lambda2: f64) -> bool {
    ldl_of::<D>(gram, lambda2, false).is_some()
}

/// The factors L D L^T of G + lambda^2 I for size D, or `None` where [`Gram::factors`] says no:
///
/// ```text
/// d_j = G_jj + lambda^2 - sum_k<j L_jk^2 d_k,   L_ij = (G_ij - sum_k<j L_ik (L_jk d_k)) (1 / d_j)   (i > j)
/// ```
///
/// (d_j is the square of L L^T's pivot L_jj, so the conditioning test is the same). With
/// `set_aside_zero_rows`, a zero diagonal entry counts as the largest one (see [`Gram`]).
// Indices as in the formulas; with the size a constant the loops unroll.
#[allow(clippy::needless_range_loop)]
fn ldl_of<const D: usize>(gram: &Gram, lambda2: f64, set_aside_zero_rows: bool) -> Option<Ldl<D>> {
    if gram.largest_diagonal.is_nan() || gram.largest_diagonal <= 0.0 {
        return None;
    }
    let floor = WELL_CONDITIONED * gram.largest_diagonal;
    // L_ij and L_ij d_j (i > j).
    let mut l = [[0.0; D]; D];
    let mut scaled = [[0.0; D]; D];
    let mut inverse_pivot = [0.0; D];
    for_each_index!(D, j => {
        let mut known = 0.0;
        for k in 0..j {
            known += l[j][k] * scaled[j][k];
        }
        let diagonal = if set_aside_zero_rows && gram.g[j][j] == 0.0 {
            gram.largest_diagonal
        } else {
            gram.g[j][j]
        };
        let pivot = diagonal + lambda2 - known;
        if pivot.is_nan() || pivot < floor {
            return None;
        }
        let inverse = 1.0 / pivot;
        inverse_pivot[j] = inverse;
        for i in j + 1..D {
            let mut known = 0.0;
            for k in 0..j {
                known += l[i][k] * scaled[j][k];
            }
            let v = gram.g[i][j] - known;
            scaled[i][j] = v;
            l[i][j] = v * inverse;
        }
    });
    Some(Ldl { l, inverse_pivot })
}

/// [`Gram::solve_into`] for size D.
// Indices as in the formulas; with the size a constant the loops unroll.
#[allow(clippy::needless_range_loop)]
fn solve_with<const D: usize>(
    gram: &Gram,
    cols: &[f64],
    m: usize,
    e: &[f64],
    lambda2: f64,
    dx: &mut [f64],
) -> bool {
    let Some(Ldl { l, inverse_pivot }) = ldl_of::<D>(gram, lambda2, true) else {
        return false;
    };
    let columns = cols.chunks_exact(m);
    let mut y = [0.0; 6];
    if gram.by_rows {
        y[..D].copy_from_slice(&e[..D]);
    } else {
        for (r, c) in y.iter_mut().zip(columns.clone()) {
            *r = dot(c, e);
        }
    }
    // The rows set aside (exactly zero rows or columns of J) solve to 0.
    for i in 0..D {
        if gram.g[i][i] == 0.0 {
            y[i] = 0.0;
        }
    }
    // L z = rhs, then L^T y = D^-1 z, in place.
    for_each_index!(D, i => {
        let mut v = y[i];
        for k in 0..i {
            v -= l[i][k] * y[k];
        }
        y[i] = v;
    });
    for_each_index!(D, rev i => {
        let mut v = y[i] * inverse_pivot[i];
        for k in i + 1..D {
            v -= l[k][i] * y[k];
        }
        y[i] = v;
    });
    if gram.by_rows {
        for (out, c) in dx.iter_mut().zip(cols.chunks_exact(D)) {
            let c: &[f64; D] = c.try_into().unwrap_or(&[0.0; D]);
            let mut v = 0.0;
            for k in 0..D {
                v += c[k] * y[k];
            }
            *out = v;
        }
    } else {
        dx[..D].copy_from_slice(&y[..D]);
    }
    dx.iter().all(|v| v.is_finite())
}

/// a . b for slices of one length.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// J^+ e, singular values below `cutoff * sigma_max` dropped (`cutoff` in [0, 1)).
pub(super) fn pseudo_inverse_solve(jac: &DMatrix<f64>, e: &DVector<f64>, cutoff: f64) -> DVector<f64> {
    let mut dx = DVector::zeros(jac.ncols());
    let cols = jac.as_slice();
    ColumnSolver::new(cols, jac.nrows()).pseudo_inverse_into(cols, e.as_slice(), cutoff, dx.as_mut_slice());
    dx
}

/// The damped solutions J^T (J J^T + lambda^2 I)^-1 e for the lambdas a DLS step tries, sharing
/// one Gram matrix (and one SVD if a Cholesky factorisation fails).
pub(super) struct DampedSolver<'a> {
    jac: &'a DMatrix<f64>,
    inner: ColumnSolver,
}

impl<'a> DampedSolver<'a> {
    pub(super) fn new(jac: &'a DMatrix<f64>) -> Self {
        DampedSolver {
            jac,
            inner: ColumnSolver::new(jac.as_slice(), jac.nrows()),
        }
    }

    /// dx = J^T (J J^T + lambda^2 I)^-1 e.
    pub(super) fn solve(&mut self, e: &DVector<f64>, lambda: f64) -> DVector<f64> {
        let mut dx = DVector::zeros(self.jac.ncols());
        self.inner
            .damped_into(self.jac.as_slice(), e.as_slice(), lambda, dx.as_mut_slice());
        dx
    }
}

/// Both linear solves for an m x P Jacobian given by its columns of m entries one after another
/// (column-major, as a `DMatrix` stores it, or a solver's buffer on the stack), writing dx into a
/// slice: the Gram matrix is formed once, and the SVD only if a Cholesky factorisation refuses.
/// Every call passes the same columns as [`ColumnSolver::new`] (the solver keeps no borrow, so
/// that its owner may change other state between the trials of one step).
pub(super) struct ColumnSolver {
    m: usize,
    gram: Option<Gram>,
    svd: Option<SVD<f64, Dyn, Dyn>>,
}

impl ColumnSolver {
    pub(super) fn new(cols: &[f64], m: usize) -> Self {
        ColumnSolver {
            m,
            gram: Gram::of_columns(cols, m),
            svd: None,
        }
    }

    fn svd(&mut self, cols: &[f64]) -> &SVD<f64, Dyn, Dyn> {
        let m = self.m;
        self.svd
            .get_or_insert_with(|| jacobian_svd(&DMatrix::from_column_slice(m, cols.len() / m, cols)))
    }

    /// dx = J^T (J J^T + lambda^2 I)^-1 e.
    pub(super) fn damped_into(&mut self, cols: &[f64], e: &[f64], lambda: f64, dx: &mut [f64]) {
        dx.fill(0.0);
        if self.m == 0 || cols.is_empty() {
            return;
        }
        let l2 = lambda * lambda;
        if let Some(g) = &self.gram
            && g.solve_into(cols, self.m, e, l2, dx)
        {
            return;
        }
        dx.fill(0.0);
        filtered_solve(self.svd(cols), e, |s| s / (s * s + l2), dx);
    }

    /// dx = J^+ e, singular values below `cutoff * sigma_max` dropped (`cutoff` in [0, 1)).
    pub(super) fn pseudo_inverse_into(&mut self, cols: &[f64], e: &[f64], cutoff: f64, dx: &mut [f64]) {
        dx.fill(0.0);
        if self.m == 0 || cols.is_empty() {
            return;
        }
        if cutoff <= 1e-6
            && let Some(g) = &self.gram
            && g.solve_into(cols, self.m, e, 0.0, dx)
        {
            return;
        }
        dx.fill(0.0);
        let svd = self.svd(cols);
        let (_, sigma_max) = extreme_singular_values(&svd.singular_values);
        let cut = cutoff * sigma_max;
        filtered_solve(svd, e, |s| if s > cut && s > 0.0 { 1.0 / s } else { 0.0 }, dx);
    }
}

/// The smallest singular value of `jac` (0 for no columns): sqrt of the smallest eigenvalue of the
/// 3 x 3 Gram matrix J J^T where that is well conditioned (the usual position Jacobian away from a
/// singularity), else from the SVD.
pub(super) fn smallest_singular_value(jac: &DMatrix<f64>) -> f64 {
    if jac.ncols() == 0 {
        return 0.0;
    }
    if let Some(lambda) = Gram::of(jac).and_then(|g| g.smallest_eigenvalue()) {
        return lambda.sqrt();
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

/// sum_i f(sigma_i) (u_i . e) v_i over the singular triplets of J, added to `dx`: with f(s) = 1/s
/// the pseudo-inverse J^+ e, with f(s) = s / (s^2 + lambda^2) the damped solution
/// J^T (J J^T + lambda^2 I)^-1 e.
fn filtered_solve(
    svd: &SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    e: &[f64],
    f: impl Fn(f64) -> f64,
    dx: &mut [f64],
) {
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return;
    };
    for (i, &sigma) in svd.singular_values.iter().enumerate() {
        let weight = f(sigma) * u.column(i).iter().zip(e).map(|(a, b)| a * b).sum::<f64>();
        if weight != 0.0 {
            for (d, v) in dx.iter_mut().zip(v_t.row(i).iter()) {
                *d += weight * v;
            }
        }
    }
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

#[cfg(test)]
mod gram_tests {
    use super::*;

    /// A well-spread pseudo-random entry in [-1, 1) (shifted sinusoids would span only two
    /// dimensions).
    fn entry(seed: usize, i: usize, j: usize) -> f64 {
        let x = ((seed * 131 + i * 17 + j) as f64 * 12.9898).sin() * 43758.5453;
        2.0 * (x - x.floor()) - 1.0
    }

    /// The L D L^T solves, written out per size, against the SVD's damped solution at every shape
    /// a residual gives (m = 1 ..= 6 rows, 1 ..= 8 columns: J J^T for m <= P, J^T J below, the
    /// full 6-row J^T J of a pose target with joints held among them), undamped and damped.
    #[test]
    fn the_factored_solves_match_the_svd_at_every_size() {
        let mut checked = 0;
        for m in 1..=6 {
            for p in 1..=8 {
                let jac = DMatrix::from_fn(m, p, |i, j| entry(m * 10 + p, i, j));
                let e = DVector::from_fn(m, |i, _| (i as f64 * 0.9 + 0.3).sin());
                let svd = jac.clone().svd_unordered(true, true);
                for lambda in [0.0, 1e-2, 0.5] {
                    let l2: f64 = lambda * lambda;
                    let Some(got) = Gram::of(&jac).unwrap().solve(&jac, &e, l2) else {
                        // Refused as ill-conditioned: the SVD takes it (tested elsewhere).
                        continue;
                    };
                    let mut expected = DVector::zeros(p);
                    let f = |s: f64| if l2 > 0.0 { s / (s * s + l2) } else { 1.0 / s };
                    filtered_solve(&svd, e.as_slice(), f, expected.as_mut_slice());
                    let scale = expected.amax().max(1.0);
                    assert!(
                        (&got - &expected).amax() <= 1e-10 * scale,
                        "{m} x {p}, lambda {lambda}: {got} vs {expected}"
                    );
                    checked += 1;
                }
            }
        }
        // Nearly every shape factors (random entries are well conditioned).
        assert!(checked >= 130, "{checked} of 144 solved by the factor");
    }

    #[test]
    fn the_gram_eigenvalue_gives_the_svds_smallest_singular_value() {
        for seed in 0..50 {
            let jac = DMatrix::from_fn(3, 9, |i, j| entry(seed, i, j));
            let direct = jac
                .singular_values()
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            let gram = Gram::of(&jac).unwrap().smallest_eigenvalue().unwrap().sqrt();
            assert!(
                (gram - direct).abs() <= 1e-12 * direct.max(1.0),
                "{gram} vs {direct}"
            );
        }
        // Nearly singular: the Gram matrix refuses and the SVD answers, the tiny value intact.
        let mut jac = DMatrix::from_fn(3, 9, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
        let row = jac.row(0) * 2.0 + jac.row(1) * 1e-9;
        jac.set_row(2, &row);
        assert!(Gram::of(&jac).unwrap().smallest_eigenvalue().is_none());
        let direct = jac
            .singular_values()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        assert!((smallest_singular_value(&jac) - direct).abs() < 1e-14, "{direct}");
    }

    /// The paired Gram matrix is the scalar one to the bit, for Jacobians of 1 to 16 columns
    /// with entries of mixed sizes and signs.
    #[test]
    fn the_paired_gram_matrix_is_the_scalar_one_to_the_bit() {
        for p in 1..=16 {
            let cols: Vec<f64> = (0..6 * p)
                .map(|k| entry(p, k % 6, k / 6) * 10f64.powi((k % 5) as i32 - 2))
                .collect();
            let (paired, scalar) = (rows_gram_6(&cols), rows_gram::<6>(&cols));
            for i in 0..6 {
                for j in 0..=i {
                    assert_eq!(
                        paired[i][j].to_bits(),
                        scalar[i][j].to_bits(),
                        "{p} columns, ({i}, {j})"
                    );
                }
            }
        }
    }

    /// J with an exactly zero row (the straight rest pose: no column moves the tip along x): the
    /// Cholesky solve of the other rows gives the SVD's pseudo-inverse (the zero singular value
    /// dropped) and damped solutions, down to a damping far below the conditioning floor, while
    /// the smallest singular value still comes from the SVD (it is 0, not a pivot).
    #[test]
    fn a_zero_row_is_set_aside_and_the_other_rows_solved_by_cholesky() {
        let mut jac = DMatrix::from_fn(3, 9, |i, j| entry(300, i, j));
        jac.row_mut(0).fill(0.0);
        let e = DVector::from_column_slice(&[0.4, -0.3, 0.2]);
        let svd = jacobian_svd(&jac);
        let gram = Gram::of(&jac).unwrap();
        let (_, sigma_max) = extreme_singular_values(&svd.singular_values);
        let cut = 1e-9 * sigma_max;
        let mut expected = DVector::zeros(9);
        filtered_solve(
            &svd,
            e.as_slice(),
            |s| if s > cut { 1.0 / s } else { 0.0 },
            expected.as_mut_slice(),
        );
        let got = gram.solve(&jac, &e, 0.0).expect("the Cholesky path takes it");
        assert!((&got - &expected).amax() < 1e-13, "{got} vs {expected}");
        assert!((&jac * &got - DVector::from_column_slice(&[0.0, -0.3, 0.2])).amax() < 1e-13);
        // Damped: the SVD of the two other rows (the SVD of J itself has a singular value of
        // ~1e-17 for the zero row, which s / (s^2 + lambda^2) turns into noise at lambda = 1e-12).
        let reduced = jac.rows(1, 2).into_owned().svd_unordered(true, true);
        for lambda in [1e-12, 1e-3, 0.5] {
            let l2: f64 = lambda * lambda;
            let mut expected = DVector::zeros(9);
            filtered_solve(
                &reduced,
                &e.as_slice()[1..],
                |s| s / (s * s + l2),
                expected.as_mut_slice(),
            );
            let got = gram.solve(&jac, &e, l2).unwrap();
            assert!((got - expected).amax() < 1e-13, "lambda {lambda}");
        }
        assert!(gram.smallest_eigenvalue().is_none());
        assert!(smallest_singular_value(&jac) < 1e-15);
        // Two zero rows leave one to solve; a zero Jacobian has nothing to factor.
        jac.row_mut(1).fill(0.0);
        let got = Gram::of(&jac).unwrap().solve(&jac, &e, 0.0).unwrap();
        assert!(((jac.row(2) * &got)[0] - 0.2).abs() < 1e-14 && got.norm() > 0.0);
        jac.fill(0.0);
        assert!(Gram::of(&jac).unwrap().solve(&jac, &e, 0.0).is_none());
    }

    #[test]
    fn the_hand_written_cholesky_solves_match_the_svd() {
        let jac = DMatrix::from_fn(3, 9, |i, j| {
            ((i * 5 + j * 2) as f64 * 0.41).cos() + 0.1 * i as f64
        });
        let e = DVector::from_column_slice(&[0.3, -0.2, 0.7]);
        let svd = jacobian_svd(&jac);
        for lambda in [0.0, 1e-3, 0.5] {
            let l2: f64 = lambda * lambda;
            let mut expected = DVector::zeros(9);
            filtered_solve(&svd, e.as_slice(), |s| s / (s * s + l2), expected.as_mut_slice());
            let got = Gram::of(&jac).unwrap().solve(&jac, &e, l2).unwrap();
            assert!((got - expected).amax() < 1e-13, "lambda {lambda}");
        }
        // A tall Jacobian (6 rows, 4 parameters) goes through J^T J.
        let tall = DMatrix::from_fn(6, 4, |i, j| entry(200, i, j));
        let e6 = DVector::from_fn(6, |i, _| (i as f64 * 0.7).cos());
        let mut expected = DVector::zeros(4);
        filtered_solve(
            &tall.clone().svd_unordered(true, true),
            e6.as_slice(),
            |s| 1.0 / s,
            expected.as_mut_slice(),
        );
        let got = Gram::of(&tall).unwrap().solve(&tall, &e6, 0.0).unwrap();
        assert!((got - expected).amax() < 1e-12);
    }
}
