//! The reference classifier's LPs, with clarabel (the tests' own boundary to it, separate from
//! `lfoc::contact::lp`).
//!
//! Which rows of `{x : A x ≥ 0}` are implicit equalities: repeatedly maximise `Σ tⱼ` over the
//! rows not yet known to be lifted, subject to `A x ≥ 0`, `tⱼ ≤ aⱼ · x`, `0 ≤ tⱼ ≤ 1`,
//! `‖x‖∞ ≤ 1`. Every row the optimum lifts (`aᵢ · x > LIFT`) is not implicit; when an optimum
//! lifts none of the candidates, the rest are implicit. The cone is closed under sums, so a row
//! that some feasible direction lifts is never left out for long.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

const LIFT: f64 = 1e-7;

/// `min qᵀz s.t. G z ≤ h` (dense); the optimal `z`.
fn solve(q: &[f64], g: &[Vec<f64>], h: &[f64]) -> Vec<f64> {
    let n = q.len();
    let p = CscMatrix::<f64>::zeros((n, n));
    let a = CscMatrix::from(g);
    let cones = [SupportedConeT::NonnegativeConeT(h.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, q, &a, h, &cones, settings).unwrap();
    solver.solve();
    assert!(
        matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ),
        "reference LP: {:?}",
        solver.solution.status
    );
    solver.solution.x.clone()
}

/// For each row, whether it is an implicit equality of `{x : A x ≥ 0}`.
pub fn implicit_rows(rows: &[Vec<f64>], dim: usize) -> Vec<bool> {
    let k = rows.len();
    let mut lifted = vec![false; k];
    loop {
        let candidates: Vec<usize> = (0..k).filter(|&i| !lifted[i]).collect();
        if candidates.is_empty() {
            return vec![false; k];
        }
        let n = dim + candidates.len();
        let mut g: Vec<Vec<f64>> = Vec::new();
        let mut h: Vec<f64> = Vec::new();
        for r in rows {
            // −a·x ≤ 0
            let mut row = vec![0.0; n];
            for j in 0..dim {
                row[j] = -r[j];
            }
            g.push(row);
            h.push(0.0);
        }
        for (c, &i) in candidates.iter().enumerate() {
            // t − a·x ≤ 0, t ≤ 1, −t ≤ 0
            let mut row = vec![0.0; n];
            for j in 0..dim {
                row[j] = -rows[i][j];
            }
            row[dim + c] = 1.0;
            g.push(row);
            h.push(0.0);
            let mut up = vec![0.0; n];
            up[dim + c] = 1.0;
            g.push(up);
            h.push(1.0);
            let mut low = vec![0.0; n];
            low[dim + c] = -1.0;
            g.push(low);
            h.push(0.0);
        }
        for j in 0..dim {
            for s in [1.0, -1.0] {
                let mut row = vec![0.0; n];
                row[j] = s;
                g.push(row);
                h.push(1.0);
            }
        }
        let mut q = vec![0.0; n];
        for c in 0..candidates.len() {
            q[dim + c] = -1.0;
        }
        let z = solve(&q, &g, &h);
        let mut any = false;
        for &i in &candidates {
            let rate: f64 = (0..dim).map(|j| rows[i][j] * z[j]).sum();
            if rate > LIFT {
                lifted[i] = true;
                any = true;
            }
        }
        if !any {
            return lifted.iter().map(|l| !l).collect();
        }
    }
}
