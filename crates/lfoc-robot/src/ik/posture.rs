//! A secondary objective for redundant chains: among the configurations that reach a pose,
//! move toward the one a [`Posture`] cost prefers, without leaving the pose.
//!
//! # Method
//!
//! Projected gradient descent on the self-motion manifold. At a configuration `q` that reaches
//! the request's target, the cost's gradient `g` is projected into the null space of the tip
//! Jacobian, `d = −(I − J⁺J) g` with `J⁺ = Jᵀ(J Jᵀ + εI)⁻¹` (joints at a bound whose step points
//! out of the box are pinned and their columns removed, as in the pose step); a step of at most
//! `max_step` (rad or m, the largest joint change) along `d` moves the tip only to second order,
//! and a pose solve from there (no restarts) puts it back on the target. The step is taken when
//! the pose is reached again and the cost fell; otherwise it is halved, up to four times. On a
//! non-redundant chain the null space is empty and the configuration is returned unchanged:
//! there the objective chooses among the branches a caller solved from several seeds.

use super::{IkBudget, IkError, IkRequest, IkSolver};
use nalgebra::{DMatrix, DVector};

/// A cost on joint configurations (smaller is better) and its gradient.
pub trait Posture {
    fn cost(&self, q: &[f64]) -> f64;
    /// `∂cost/∂q`, one value per joint, into `out`.
    fn gradient(&self, q: &[f64], out: &mut [f64]);
}

/// How far [`IkSolver::improve_posture`] may go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PostureBudget {
    /// Accepted steps at most.
    pub steps: usize,
    /// Largest change of any joint in one step (rad or m).
    pub max_step: f64,
}

impl Default for PostureBudget {
    fn default() -> Self {
        PostureBudget {
            steps: 40,
            max_step: 0.2,
        }
    }
}

/// Regularisation of `J Jᵀ` (relative to its largest diagonal entry).
const EPSILON: f64 = 1e-9;
/// Halvings of a rejected step before the descent stops.
const HALVINGS: usize = 4;
/// Iterations of the pose solve that puts a stepped configuration back on the target.
const RESTORE_ITERATIONS: usize = 40;

impl IkSolver {
    /// From `start`, which must reach `request`'s target, descend `posture` along the
    /// self-motion of the chain (module doc) and return the configuration reached and its cost.
    /// Deterministic; never worse than `start`, which is returned when no step helps.
    pub fn improve_posture(
        &mut self,
        request: &IkRequest,
        start: &[f64],
        posture: &dyn Posture,
        budget: PostureBudget,
    ) -> Result<(Vec<f64>, f64), IkError> {
        self.validate_and_set_box(request)?;
        let n = self.dof();
        let mut q: Vec<f64> = (0..n).map(|i| self.project(i, start[i])).collect();
        let mut cost = posture.cost(&q);
        let mut gradient = vec![0.0; n];
        let mut step = budget.max_step;
        for _ in 0..budget.steps {
            posture.gradient(&q, &mut gradient);
            let Some(d) = self.null_space_direction(&q, &gradient) else {
                break;
            };
            let largest = d.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            if largest < 1e-9 {
                break;
            }
            let mut accepted = false;
            let mut t = step;
            for _ in 0..=HALVINGS {
                let scale = t / largest;
                let candidate: Vec<f64> = (0..n)
                    .map(|i| self.project(i, q[i] + scale * d[i]))
                    .collect();
                let restore = IkRequest {
                    seed: &candidate,
                    budget: IkBudget {
                        max_iterations: RESTORE_ITERATIONS,
                        max_restarts: 0,
                        ..request.budget
                    },
                    ..*request
                };
                if let Ok(solution) = self.solve(&restore) {
                    let c = posture.cost(&solution.q);
                    if c < cost - 1e-12 {
                        (q, cost, accepted) = (solution.q, c, true);
                        break;
                    }
                }
                t *= 0.5;
            }
            if !accepted {
                break;
            }
            step = (2.0 * t).min(budget.max_step);
            // `solve` reset the box from the restore request: the same as the caller's.
        }
        Ok((q, cost))
    }

    /// `−(I − J⁺J) g` at `q`, with the joints that sit on a bound and would leave the box
    /// pinned; `None` when `J Jᵀ` is not positive definite.
    fn null_space_direction(&mut self, q: &[f64], gradient: &[f64]) -> Option<Vec<f64>> {
        let n = self.dof();
        self.kernel.fk(q, &mut self.frames);
        super::kernel::jacobian(&self.kernel, &self.frames, &mut self.step);
        let columns = self.step.columns().to_vec();
        let mut free = vec![true; n];
        let mut d = vec![0.0; n];
        for _pass in 0..=n {
            let mut j = DMatrix::<f64>::zeros(6, n);
            for (i, col) in columns.iter().enumerate() {
                if free[i] {
                    j.set_column(i, col);
                }
            }
            let g =
                DVector::from_iterator(n, (0..n).map(|i| if free[i] { gradient[i] } else { 0.0 }));
            let mut jjt = &j * j.transpose();
            let scale = (0..6)
                .map(|k| jjt[(k, k)])
                .fold(0.0_f64, f64::max)
                .max(1e-12);
            for k in 0..6 {
                jjt[(k, k)] += EPSILON * scale;
            }
            let cholesky = jjt.cholesky()?;
            let y = cholesky.solve(&(&j * &g));
            let projected = &g - j.transpose() * y;
            let mut pinned_any = false;
            for i in 0..n {
                d[i] = if free[i] { -projected[i] } else { 0.0 };
                let at_lower = q[i] <= self.bounds.lower[i] && d[i] < 0.0;
                let at_upper = q[i] >= self.bounds.upper[i] && d[i] > 0.0;
                if free[i] && !self.bounds.wrap[i] && (at_lower || at_upper) {
                    free[i] = false;
                    pinned_any = true;
                }
            }
            if !pinned_any {
                return Some(d);
            }
        }
        Some(d)
    }
}
