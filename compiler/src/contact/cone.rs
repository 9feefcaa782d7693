//! Exact cone membership by non-negative least squares (Lawson & Hanson, *Solving Least Squares
//! Problems*, 1974, ch. 23): `min ‖A x − b‖ subject to x ≥ 0`. The columns of `A` generate a
//! polyhedral cone; `b` lies in it exactly when the optimum residual is zero.
//!
//! Why not an LP: the cones here have at most a few dozen generators in 3 or 6 dimensions, the
//! active-set method terminates after finitely many steps with the exact optimum (up to
//! floating point), needs no solver tolerances to tune and costs microseconds, so a 100,000-task
//! program stays fast. The tolerance that decides "zero" is stated where it is used
//! ([`in_cone`]).

use nalgebra::{DMatrix, DVector};

/// The residual below which `b` counts as inside the cone, relative to `max(‖b‖, 1)`. The
/// generators the contact module passes are unit vectors, so this is an absolute distance
/// in the same units as the rows.
pub const CONE_TOLERANCE: f64 = 1e-7;

/// True when `b` is a non-negative combination of the given generators (each of length `dim`).
pub fn in_cone(generators: &[Vec<f64>], b: &[f64]) -> bool {
    let scale = b.iter().map(|x| x * x).sum::<f64>().sqrt().max(1.0);
    residual(generators, b) <= CONE_TOLERANCE * scale
}

/// `min_{x ≥ 0} ‖A x − b‖` where the columns of `A` are `generators`.
pub fn residual(generators: &[Vec<f64>], b: &[f64]) -> f64 {
    let dim = b.len();
    let b = DVector::from_column_slice(b);
    if generators.is_empty() {
        return b.norm();
    }
    let k = generators.len();
    let a = DMatrix::from_fn(dim, k, |r, c| generators[c][r]);
    let x = nnls(&a, &b);
    (&a * x - b).norm()
}

/// The Lawson–Hanson active-set iteration. `passive[j]` marks the variables free to be
/// positive; the others are held at zero. Each outer step frees the variable with the largest
/// gradient; the inner loop steps back toward feasibility when the unconstrained solution on
/// the passive set has a non-positive entry. The iteration cap (3k outer steps) only guards
/// against floating-point cycling; the textbook bound is finite.
fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let k = a.ncols();
    let mut x = DVector::zeros(k);
    let mut passive = vec![false; k];
    let gradient_tol = 1e-12 * (1.0 + a.norm() * b.norm());
    for _ in 0..3 * k + 3 {
        let w = a.transpose() * (b - a * &x);
        let candidate = (0..k)
            .filter(|&j| !passive[j])
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(j) = candidate.filter(|&j| w[j] > gradient_tol) else {
            break;
        };
        passive[j] = true;
        loop {
            let s = solve_on(a, b, &passive);
            let bad: Vec<usize> = (0..k).filter(|&i| passive[i] && s[i] <= 0.0).collect();
            if bad.is_empty() {
                x = s;
                break;
            }
            let alpha = bad
                .iter()
                .map(|&i| x[i] / (x[i] - s[i]))
                .fold(f64::INFINITY, f64::min);
            x += (s - &x) * alpha;
            for i in 0..k {
                if passive[i] && x[i] <= 1e-15 {
                    passive[i] = false;
                    x[i] = 0.0;
                }
            }
            if !passive.iter().any(|&p| p) {
                break;
            }
        }
    }
    x
}

/// The least-squares solution on the passive columns, zero elsewhere.
fn solve_on(a: &DMatrix<f64>, b: &DVector<f64>, passive: &[bool]) -> DVector<f64> {
    let columns: Vec<usize> = (0..passive.len()).filter(|&j| passive[j]).collect();
    let sub = DMatrix::from_fn(a.nrows(), columns.len(), |r, c| a[(r, columns[c])]);
    let solution = sub
        .svd(true, true)
        .solve(b, 1e-12)
        .unwrap_or_else(|_| DVector::zeros(columns.len()));
    let mut out = DVector::zeros(passive.len());
    for (c, &j) in columns.iter().enumerate() {
        out[j] = solution[c];
    }
    out
}

/// The rank of the matrix whose rows are `rows` (each of length `dim`), by SVD with the
/// relative tolerance of APO (`σ < 1e-6 · σ_max` counts as zero).
pub fn rank(rows: &[Vec<f64>], dim: usize) -> usize {
    if rows.is_empty() {
        return 0;
    }
    let m = DMatrix::from_fn(rows.len(), dim, |r, c| rows[r][c]);
    let singular = m.singular_values();
    let max = singular.iter().cloned().fold(0.0, f64::max);
    if max <= 1e-12 {
        return 0;
    }
    singular.iter().filter(|&&s| s > 1e-6 * max).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn membership_in_simple_cones() {
        let quadrant = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        assert!(in_cone(&quadrant, &[2.0, 3.0]));
        assert!(in_cone(&quadrant, &[0.0, 0.0]));
        assert!(!in_cone(&quadrant, &[-1.0, 1.0]));
        assert!((residual(&quadrant, &[-1.0, 1.0]) - 1.0).abs() < 1e-12);
        // Three generators that positively span the plane contain everything.
        let spanning = vec![vec![1.0, 0.0], vec![-0.5, 0.8], vec![-0.5, -0.8]];
        assert!(in_cone(&spanning, &[-3.0, 0.1]));
        assert!(!in_cone(&[], &[0.0, 1.0]));
    }

    #[test]
    fn rank_ignores_tiny_singular_values() {
        let rows = vec![vec![1.0, 0.0, 0.0], vec![1.0, 1e-9, 0.0]];
        assert_eq!(rank(&rows, 3), 1);
        assert_eq!(rank(&[], 3), 0);
        assert_eq!(rank(&[vec![0.0, 0.0, 0.0]], 3), 0);
    }
}
