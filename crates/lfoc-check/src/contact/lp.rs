//! The boundary to clarabel (STYLE.md 13): the only file that names it. Two small LPs, the
//! general fallback of the exact active-set tests in `index`:
//!
//! - `is_implicit`: `max aᵢ · x  s.t.  A x ≥ 0, ‖x‖∞ ≤ 1`. The box makes the LP bounded; row
//!   `i` is an implicit equality iff the optimum is ≤ `LP_TOL` (the cone has no point that
//!   lifts it). Clarabel's default accuracy (1e-8) sits well below that tolerance.
//! - `in_cone`: is `b = Σ λⱼ cⱼ` for some `λ ≥ 0`? Solved as `min t  s.t.  ‖Σ λⱼ cⱼ − b‖∞ ≤ t,
//!   λ ≥ 0`; in the cone iff `t ≤ CONE_TOL · ‖b‖`.

use super::cone::{CONE_TOL, V};
use super::ContactError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Above this optimum, a row is lifted by some feasible direction of unit box size.
pub(crate) const LP_TOL: f64 = 1e-6;

/// `min qᵀx  s.t.  A x + s = b, s ≥ 0` for dense `A`; the optimal `x` or a solver error.
fn solve_lp(
    q: &[f64],
    a: &[Vec<f64>],
    b: &[f64],
    what: (usize, usize, usize),
) -> Result<Vec<f64>, ContactError> {
    let (row, rows, dimension) = what;
    let failed = |status: String| ContactError::Solver {
        row,
        rows,
        dimension,
        status,
    };
    let n = q.len();
    let p = CscMatrix::<f64>::zeros((n, n));
    let a = CscMatrix::from(a);
    let cones = [SupportedConeT::NonnegativeConeT(b.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .map_err(|e| failed(e.to_string()))?;
    let mut solver =
        DefaultSolver::new(&p, q, &a, b, &cones, settings).map_err(|e| failed(e.to_string()))?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(solver.solution.x.clone()),
        other => Err(failed(format!("{other:?}"))),
    }
}

/// Is row `i` of the unit rows `rows` an implicit equality of `{x : A x ≥ 0}`?
pub(crate) fn is_implicit<const D: usize>(rows: &[V<D>], i: usize) -> Result<bool, ContactError> {
    // −A x ≤ 0, x ≤ 1, −x ≤ 1.
    let mut a: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| r.iter().map(|v| -v).collect())
        .collect();
    let mut b = vec![0.0; rows.len()];
    for sign in [1.0, -1.0] {
        for axis in 0..D {
            let mut line = vec![0.0; D];
            line[axis] = sign;
            a.push(line);
            b.push(1.0);
        }
    }
    let q: Vec<f64> = rows[i].iter().map(|v| -v).collect();
    let x = solve_lp(&q, &a, &b, (i, rows.len(), D))?;
    let lift: f64 = rows[i].iter().zip(&x).map(|(r, x)| r * x).sum();
    Ok(lift <= LP_TOL)
}

/// Is `b` in the cone of `cols`?
pub(crate) fn in_cone<const D: usize>(cols: &[V<D>], b: &V<D>) -> Result<bool, ContactError> {
    // Variables (λ₁ … λ_k, t). Rows: ±(Σ λⱼ cⱼ − b) − t ≤ 0 per axis, −λ ≤ 0.
    let k = cols.len();
    let mut a = Vec::new();
    let mut rhs = Vec::new();
    for sign in [1.0, -1.0] {
        for axis in 0..D {
            let mut line: Vec<f64> = cols.iter().map(|c| sign * c[axis]).collect();
            line.push(-1.0);
            a.push(line);
            rhs.push(sign * b[axis]);
        }
    }
    for j in 0..k {
        let mut line = vec![0.0; k + 1];
        line[j] = -1.0;
        a.push(line);
        rhs.push(0.0);
    }
    let mut q = vec![0.0; k + 1];
    q[k] = 1.0;
    let x = solve_lp(&q, &a, &rhs, (0, k, D))?;
    Ok(x[k] <= CONE_TOL * b.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lp_finds_the_opposed_pair_and_the_lifted_row() {
        let rows = [
            V::<3>::new(0.0, 0.0, 1.0),
            V::<3>::new(0.0, 0.0, -1.0),
            V::<3>::new(1.0, 0.0, 0.0),
        ];
        assert!(is_implicit(&rows, 0).unwrap());
        assert!(is_implicit(&rows, 1).unwrap());
        assert!(!is_implicit(&rows, 2).unwrap());
        assert!(in_cone(&rows, &V::<3>::new(1.0, 0.0, 2.0)).unwrap());
        assert!(!in_cone(&rows, &V::<3>::new(-1.0, 0.0, 0.0)).unwrap());
    }
}
