//! The small dense algebra under the contact cones, generic over the dimension `D` (3 for
//! translations, 6 for twists) and allocation-free apart from the NNLS coefficient vector.
//!
//! - `triangular_factor` folds any number of rows into a `D×D` upper-triangular `R` with
//!   `RᵀR = AᵀA` by Givens rotations, so `R` has the same singular values and null space as
//!   the `k×D` row stack `A` without ever forming `AᵀA` (which would square the condition).
//! - `svd` is a one-sided Jacobi (Hestenes) SVD of that `D×D` factor: it rotates column pairs
//!   until they are orthogonal; the column norms are the singular values and the accumulated
//!   rotations the right singular vectors. For `D ≤ 6` it converges in a handful of sweeps.
//! - `nnls` is Lawson–Hanson non-negative least squares, `min ‖Gλ − b‖, λ ≥ 0`, an active-set
//!   method that terminates after finitely many steps in exact arithmetic. The callers use it
//!   for cone membership (`b ∈ cone(G)` iff the residual is zero), for projection onto the
//!   feasible cone (Moreau: the residual of `d` against the polar cone is `P_F(d)`), and for
//!   implicit equalities (module `index`).

use lfoc_core::geometry::{SMatrix, SVector};

pub(crate) type V<const D: usize> = SVector<f64, D>;

/// A singular value counts as zero below this fraction of the largest one (APO's rule).
pub(crate) const RANK_TOL: f64 = 1e-6;
/// A unit target is in a cone when its NNLS residual is at most this (≈ an angle in radians);
/// the same 1e-6 that APO uses for `row · s ≥ −1e-6`.
pub(crate) const CONE_TOL: f64 = 1e-6;
/// Two unit rows are the same direction when their cosine exceeds this (APO's duplicate rule);
/// its square-root angle is ≈ 1.4 mrad.
pub(crate) const DUPLICATE_COS: f64 = 1.0 - 1e-6;

/// Upper-triangular `R` (`D×D`) with `RᵀR = Σ rowᵢ rowᵢᵀ`, by Givens rotations.
pub(crate) fn triangular_factor<'a, const D: usize>(
    rows: impl IntoIterator<Item = &'a V<D>>,
) -> SMatrix<f64, D, D> {
    let mut r = SMatrix::<f64, D, D>::zeros();
    for row in rows {
        let mut x = *row;
        for j in 0..D {
            if x[j] == 0.0 {
                continue;
            }
            let a = r[(j, j)];
            // Rows are unit vectors, so the plain formula cannot overflow (and is 3× cheaper
            // than `hypot`).
            let h = (a * a + x[j] * x[j]).sqrt();
            let (c, s) = (a / h, x[j] / h);
            for l in j..D {
                let (rl, xl) = (r[(j, l)], x[l]);
                r[(j, l)] = c * rl + s * xl;
                x[l] = c * xl - s * rl;
            }
        }
    }
    r
}

/// Singular values (unsorted, one per column) and right singular vectors (columns of `v`).
pub(crate) struct Svd<const D: usize> {
    pub sigma: [f64; D],
    pub v: SMatrix<f64, D, D>,
}

impl<const D: usize> Svd<D> {
    pub fn max(&self) -> f64 {
        self.sigma.iter().fold(0.0, |m, &s| m.max(s))
    }

    /// The number of singular values above an absolute threshold.
    pub fn rank_above(&self, threshold: f64) -> usize {
        self.sigma.iter().filter(|&&s| s > threshold).count()
    }

    /// Right singular vectors whose singular value is at most `RANK_TOL · σ_max`: an
    /// orthonormal basis of the null space, in column order (deterministic).
    pub fn null_space(&self) -> Vec<V<D>> {
        let threshold = RANK_TOL * self.max();
        (0..D)
            .filter(|&j| self.sigma[j] <= threshold)
            .map(|j| self.v.column(j).into_owned())
            .collect()
    }
}

/// One-sided Jacobi SVD of a square matrix; the right singular vectors are accumulated only
/// when `WITH_V` (ranks need the singular values alone).
pub(crate) fn svd<const D: usize, const WITH_V: bool>(m: &SMatrix<f64, D, D>) -> Svd<D> {
    let mut u = *m;
    let mut v = SMatrix::<f64, D, D>::identity();
    // Columns below roundoff of the whole matrix are numerically zero: rotating them against
    // the others only shuffles noise, and would keep a rank-deficient matrix sweeping forever.
    let negligible = (1e-15 * m.norm()).powi(2);
    for _sweep in 0..60 {
        let mut rotated = false;
        for p in 0..D {
            for q in p + 1..D {
                let alpha = u.column(p).norm_squared();
                let beta = u.column(q).norm_squared();
                let gamma = u.column(p).dot(&u.column(q));
                if alpha <= negligible
                    || beta <= negligible
                    || gamma.abs() <= 1e-15 * (alpha * beta).sqrt()
                {
                    continue;
                }
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                if t == 0.0 || !t.is_finite() {
                    continue;
                }
                rotated = true;
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for i in 0..D {
                    let (up, uq) = (u[(i, p)], u[(i, q)]);
                    u[(i, p)] = c * up - s * uq;
                    u[(i, q)] = s * up + c * uq;
                }
                if WITH_V {
                    for i in 0..D {
                        let (vp, vq) = (v[(i, p)], v[(i, q)]);
                        v[(i, p)] = c * vp - s * vq;
                        v[(i, q)] = s * vp + c * vq;
                    }
                }
            }
        }
        if !rotated {
            break;
        }
    }
    let mut sigma = [0.0; D];
    for (j, s) in sigma.iter_mut().enumerate() {
        *s = u.column(j).norm();
    }
    Svd { sigma, v }
}

/// The singular values of a stack of rows (through its triangular factor); `v` is not set.
pub(crate) fn singular_values_of_rows<'a, const D: usize>(
    rows: impl IntoIterator<Item = &'a V<D>>,
) -> Svd<D> {
    svd::<D, false>(&triangular_factor(rows))
}

/// The SVD of a stack of rows, with right singular vectors.
pub(crate) fn svd_of_rows<'a, const D: usize>(rows: impl IntoIterator<Item = &'a V<D>>) -> Svd<D> {
    svd::<D, true>(&triangular_factor(rows))
}

/// Unit rows with near-duplicates dropped and near-opposites snapped to exact opposites, so
/// that measurement noise below the APO duplicate angle neither splits a plane contact into a
/// wedge nor turns two parallel guides into a sliver. Returns the rows and how many merged.
pub(crate) fn distinct<const D: usize>(rows: &[V<D>]) -> (Vec<V<D>>, usize) {
    let mut out: Vec<V<D>> = Vec::with_capacity(rows.len());
    let mut merged = 0;
    for row in rows {
        // One pass: a duplicate anywhere wins over an opposite found earlier.
        let mut opposite: Option<V<D>> = None;
        let mut duplicate = false;
        for kept in &out {
            let cos = kept.dot(row);
            if cos > DUPLICATE_COS {
                duplicate = true;
                break;
            }
            if cos < -DUPLICATE_COS && opposite.is_none() {
                opposite = Some(-*kept);
            }
        }
        if duplicate {
            merged += 1;
        } else {
            out.push(opposite.unwrap_or(*row));
        }
    }
    (out, merged)
}

/// The result of `nnls`: coefficients, the residual `b − Gλ`, and whether the active-set
/// iteration finished (it gives up on numerically dependent columns or after `3k + 10` steps,
/// and the caller then falls back to the LP).
pub(crate) struct Nnls<const D: usize> {
    pub lambda: Vec<f64>,
    pub residual: V<D>,
    pub converged: bool,
}

/// Lawson–Hanson NNLS over the columns `cols` (skipping `skip`), target `b`.
pub(crate) fn nnls<const D: usize>(cols: &[V<D>], skip: Option<usize>, b: &V<D>) -> Nnls<D> {
    const W_TOL: f64 = 1e-13;
    let k = cols.len();
    let mut x = vec![0.0; k];
    let mut passive: Vec<usize> = Vec::with_capacity(D);
    let mut residual = *b;
    let max_steps = 3 * k + 10;
    let mut steps = 0;
    let give_up = |x: Vec<f64>, residual: V<D>| Nnls {
        lambda: x,
        residual,
        converged: false,
    };
    loop {
        // The most violated optimality condition among the columns held at zero.
        let mut best: Option<usize> = None;
        let mut best_w = W_TOL * b.norm().max(1e-300);
        for (j, col) in cols.iter().enumerate() {
            if Some(j) == skip || passive.contains(&j) {
                continue;
            }
            let w = col.dot(&residual);
            if w > best_w {
                best_w = w;
                best = Some(j);
            }
        }
        let Some(entering) = best else {
            return Nnls {
                lambda: x,
                residual,
                converged: true,
            };
        };
        if passive.len() == D {
            return give_up(x, residual);
        }
        passive.push(entering);
        loop {
            steps += 1;
            if steps > max_steps {
                return give_up(x, residual);
            }
            let Some(z) = least_squares(cols, &passive, b) else {
                return give_up(x, residual);
            };
            if z[..passive.len()].iter().all(|&zi| zi > 0.0) {
                for (i, &p) in passive.iter().enumerate() {
                    x[p] = z[i];
                }
                break;
            }
            // Step from x towards z until the first coefficient reaches zero, then drop it.
            let mut alpha = 1.0_f64;
            for (i, &p) in passive.iter().enumerate() {
                if z[i] <= 0.0 {
                    alpha = alpha.min(x[p] / (x[p] - z[i]));
                }
            }
            for (i, &p) in passive.iter().enumerate() {
                x[p] += alpha * (z[i] - x[p]);
            }
            passive.retain(|&p| {
                if x[p] <= 1e-15 {
                    x[p] = 0.0;
                    false
                } else {
                    true
                }
            });
            if passive.is_empty() {
                break;
            }
        }
        residual = *b;
        for &p in &passive {
            residual -= cols[p] * x[p];
        }
    }
}

/// `argmin ‖G_P z − b‖` over the passive columns, by modified Gram–Schmidt with one
/// re-orthogonalisation; `None` when the columns are numerically dependent.
fn least_squares<const D: usize>(cols: &[V<D>], passive: &[usize], b: &V<D>) -> Option<[f64; D]> {
    let p = passive.len();
    let mut q = [V::<D>::zeros(); D];
    let mut r = SMatrix::<f64, D, D>::zeros();
    for (j, &c) in passive.iter().enumerate() {
        let mut w = cols[c];
        for _pass in 0..2 {
            for i in 0..j {
                let h = q[i].dot(&w);
                r[(i, j)] += h;
                w -= q[i] * h;
            }
        }
        let norm = w.norm();
        if norm <= 1e-12 * cols[c].norm().max(1e-300) {
            return None;
        }
        r[(j, j)] = norm;
        q[j] = w / norm;
    }
    let mut z = [0.0; D];
    for i in (0..p).rev() {
        let mut s = q[i].dot(b);
        for l in i + 1..p {
            s -= r[(i, l)] * z[l];
        }
        z[i] = s / r[(i, i)];
    }
    Some(z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svd_of_rows_finds_rank_and_null_space() {
        let rows = [V::<3>::new(1.0, 0.0, 0.0), V::<3>::new(0.0, 2.0, 0.0)];
        let svd = svd_of_rows(&rows);
        assert_eq!(svd.rank_above(RANK_TOL * svd.max()), 2);
        let mut sigma = svd.sigma;
        sigma.sort_by(|a, b| b.total_cmp(a));
        assert!((sigma[0] - 2.0).abs() < 1e-12 && (sigma[1] - 1.0).abs() < 1e-12);
        let null = svd.null_space();
        assert_eq!(null.len(), 1);
        assert!((null[0].z.abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn nnls_decides_cone_membership_and_projects() {
        let cols = [V::<3>::new(1.0, 0.0, 0.0), V::<3>::new(0.0, 1.0, 0.0)];
        let inside = nnls(&cols, None, &V::<3>::new(0.3, 0.4, 0.0));
        assert!(inside.converged && inside.residual.norm() < 1e-12);
        assert!((inside.lambda[0] - 0.3).abs() < 1e-12 && (inside.lambda[1] - 0.4).abs() < 1e-12);
        let outside = nnls(&cols, None, &V::<3>::new(-1.0, 0.5, 2.0));
        assert!(outside.converged);
        assert!((outside.residual - V::<3>::new(-1.0, 0.0, 2.0)).norm() < 1e-12);
        let skipped = nnls(&cols, Some(1), &V::<3>::new(0.3, 0.4, 0.0));
        assert!((skipped.residual - V::<3>::new(0.0, 0.4, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn distinct_merges_duplicates_and_snaps_opposites() {
        let tilt = 1e-4_f64;
        let rows = [
            V::<3>::new(0.0, 0.0, 1.0),
            V::<3>::new(0.0, tilt.sin(), tilt.cos()),
            V::<3>::new(0.0, tilt.sin(), -tilt.cos()),
        ];
        let (out, merged) = distinct(&rows);
        assert_eq!(merged, 1);
        assert_eq!(out.len(), 2);
        assert_eq!(out[1], V::<3>::new(0.0, 0.0, -1.0));
    }
}
