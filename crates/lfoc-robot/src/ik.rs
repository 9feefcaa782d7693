//! Inverse kinematics: a joint configuration of a [`Chain`] that puts its tip on a 6-D pose
//! target, within the joint limits (and optional per-joint ranges), or an error that says how
//! close the best attempt came.
//!
//! # Method
//!
//! Levenberg–Marquardt on the pose residual, in the form of T. Sugihara, "Solvability-unconcerned
//! inverse kinematics by the Levenberg–Marquardt method", IEEE Trans. Robotics 27(5), 2011:
//!
//! - The residual is the twist `e = [ω; v]` (base frame) that carries the tip onto the target:
//!   `ω = log(R_target · R_tipᵀ)` (the SO(3) logarithm, angle in [0, π]) and `v = p_target −
//!   p_tip`. Its cost is `E = ½ eᵀ W_E e`, with `W_E` weighting radians against metres.
//! - The Jacobian is the analytic geometric one: a revolute column is `[a; a × (p_tip − p_j)]`,
//!   a prismatic column `[0; a]`, from the joint axes `a` and axis points `p_j` that forward
//!   kinematics records on the way to the tip.
//! - The step minimises `‖e − J Δq‖²_{W_E} + λ‖Δq‖²`, computed as `Δq = Jᵀ(J Jᵀ + λ W_E⁻¹)⁻¹ e`,
//!   a 6×6 Cholesky for any number of joints. Sugihara's damping `λ = E + w̄` makes the step
//!   Gauss–Newton near a solution (quadratic convergence) and gradient-like far from one, where
//!   `E` is large, whether or not the target is reachable. We scale it by a factor `μ` that
//!   Marquardt's rule adapts: a step is taken only if it lowers `E` (then `μ` halves), otherwise
//!   `μ` grows fourfold and the step is recomputed from the same Jacobian.
//! - Joint limits are a box. A joint that sits on a bound and whose step points outward is
//!   pinned and the step recomputed without it (a small active-set loop, `kernel::damped_step`);
//!   the remaining step is clipped into the box. So every iterate, and every answer, is inside
//!   the limits. Continuous joints without a range have no box: they are wrapped to (−π, π].
//! - Restarts: an attempt stops when it converges, when `μ` grows beyond reach (no descent
//!   direction: a local minimum of `E` at a limit or a singularity), when the cost fell by less
//!   than 30% over the last four steps, or after a per-attempt cap. The next attempt starts at
//!   a configuration drawn uniformly from the box (continuous joints from [−π, π]) by a seeded
//!   SplitMix64, so the same request always gives the same answer. The first attempt starts at
//!   the caller's seed. Restarts continue within the [`IkBudget`] (iterations, restarts and an
//!   optional wall-clock limit); the best attempt is reported in [`IkError::NotReached`]. A
//!   target outside the chain's reach sphere (`reach_bound`: link offsets and prismatic
//!   travels summed from the first rotary joint) gets one attempt only, for the residual.
//!
//! Convergence is declared at [`IkTolerance`], by default ten times tighter than the 1e-5 m /
//! 1e-4 rad of the benchmark (`../shared/bench/ik/README.md`), which a Gauss–Newton step near the
//! solution reaches at the cost of one more iteration.
//!
//! Per-joint `ranges` (retargeting's limits shrunk by a margin; DESIGN.md §6's Labanotation
//! ranges were one use, now replaced by the posture objective below) intersect the limits; the
//! solver treats the intersection as the box.
//!
//! A secondary objective on redundant chains (the demonstrated arm posture) is
//! [`IkSolver::improve_posture`] (`ik/posture.rs`): descent along the self-motion that keeps the
//! pose.

mod kernel;
pub mod poses_csv;
pub mod posture;

use std::time::{Duration, Instant};

use nalgebra::Vector6;

use crate::chain::{Chain, JointKind};
use kernel::{Bounds, Frames, Kernel, Residual, Step};
use lfoc_core::geometry::{Pose, Quat, Vec3};
use lfoc_core::rng::SplitMix64;

/// How far the solver may go before it gives up. Iterations count forward-kinematics
/// evaluations (accepted and rejected steps alike); with no `time` limit the result is
/// deterministic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkBudget {
    pub max_iterations: usize,
    /// Random restarts after the attempt from the seed.
    pub max_restarts: usize,
    /// Iterations of one attempt before it is abandoned for a restart.
    pub max_attempt_iterations: usize,
    /// Optional wall-clock limit, checked between attempts.
    pub time: Option<Duration>,
    /// Seed of the restart sampler.
    pub random_seed: u64,
}

impl Default for IkBudget {
    fn default() -> Self {
        IkBudget {
            max_iterations: 5_000,
            max_restarts: 1_000,
            max_attempt_iterations: 60,
            time: None,
            random_seed: 0x1f0c_1c0d_e5ee_d5ed,
        }
    }
}

/// When a configuration counts as reaching the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkTolerance {
    /// Distance between tip and target positions (m).
    pub position: f64,
    /// Angle between tip and target orientations (rad).
    pub orientation: f64,
}

impl Default for IkTolerance {
    fn default() -> Self {
        IkTolerance {
            position: 1e-6,
            orientation: 1e-5,
        }
    }
}

/// One IK problem.
#[derive(Clone, Copy, Debug)]
pub struct IkRequest<'a> {
    /// The target pose of the chain's tip link in its base link frame.
    pub base_from_tip: Pose,
    /// Start configuration, one value per joint (clipped into the box, continuous joints wrapped).
    pub seed: &'a [f64],
    /// Optional `(lo, hi)` per joint, intersected with the joint limits.
    pub ranges: Option<&'a [(f64, f64)]>,
    pub budget: IkBudget,
    pub tolerance: IkTolerance,
}

impl<'a> IkRequest<'a> {
    /// A request with the default budget and tolerance and no ranges.
    pub fn new(base_from_tip: Pose, seed: &'a [f64]) -> Self {
        IkRequest {
            base_from_tip,
            seed,
            ranges: None,
            budget: IkBudget::default(),
            tolerance: IkTolerance::default(),
        }
    }
}

/// A configuration that reaches the target.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    pub q: Vec<f64>,
    /// Residual at `q`: position (m) and orientation (rad).
    pub position_error: f64,
    pub orientation_error: f64,
    pub iterations: usize,
    pub restarts: usize,
}

/// Why IK gave no solution. The math stage carries numbers; the caller adds the source span.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IkError {
    #[error("the {what} is not finite (component {index} is {value})")]
    NotFinite {
        what: &'static str,
        index: usize,
        value: f64,
    },
    #[error("the {what} has {found} values but the chain has {expected} joints")]
    WrongLength {
        what: &'static str,
        expected: usize,
        found: usize,
    },
    #[error(
        "the range [{lo}, {hi}] of joint `{joint}` does not meet its limits [{lower}, {upper}]"
    )]
    EmptyRange {
        joint: String,
        lo: f64,
        hi: f64,
        lower: f64,
        upper: f64,
    },
    #[error("the target orientation is a quaternion of norm {norm}, not a unit quaternion")]
    NotUnitQuaternion { norm: f64 },
    #[error("the chain has no movable joint")]
    NoJoints,
    #[error(
        "no configuration within the limits reaches the target: the best attempt is {position_error:.3e} m \
         and {orientation_error:.3e} rad away (after {iterations} iterations and {restarts} restarts)"
    )]
    NotReached {
        position_error: f64,
        orientation_error: f64,
        iterations: usize,
        restarts: usize,
        /// The best configuration found (within the box).
        best: Vec<f64>,
    },
}

/// Weight of rotation (rad) against translation (m) in the cost: a radian counts as 0.5 m of
/// error, about half the reach of the arms this is tuned on.
const ROTATION_WEIGHT: f64 = 0.25;
/// Sugihara's bias `w̄` in `λ = μ (E + w̄)`: keeps the system well posed at singularities.
const DAMPING_BIAS: f64 = 1e-6;
const MU_MAX: f64 = 1e6;
/// An attempt that lowered its cost by less than 30% over the last 4 accepted steps is in a
/// basin whose floor is not a solution (a local minimum, often against a limit): restarting is
/// cheaper than crawling. Measured on the shared sets (BENCHMARKS.md), where windows of 4–5
/// steps halve the Nextage p95 against 10, at an unchanged success rate.
const STALL_WINDOW: usize = 4;
const STALL_RATIO: f64 = 0.7;
const MU_MIN: f64 = 1e-3;

/// A solver for one chain, holding every buffer the iterations use (so `solve` allocates only
/// the answer).
pub struct IkSolver {
    kernel: Kernel,
    names: Vec<String>,
    limits: Vec<(f64, f64)>,
    continuous: Vec<bool>,
    weights: Vector6<f64>,
    /// The tip stays within `reach` (m) of `reach_center` (base frame); see [`reach_bound`].
    reach_center: Vec3,
    reach: f64,
    // Per-request state.
    bounds: Bounds,
    q: Vec<f64>,
    candidate: Vec<f64>,
    best: Vec<f64>,
    frames: Frames,
    candidate_frames: Frames,
    step: Step,
}

enum Attempt {
    Converged,
    Stalled,
}

impl IkSolver {
    pub fn new(chain: &Chain) -> Result<Self, IkError> {
        let n = chain.dof();
        if n == 0 {
            return Err(IkError::NoJoints);
        }
        let w = ROTATION_WEIGHT;
        let (reach_center, reach) = reach_bound(chain);
        Ok(IkSolver {
            kernel: Kernel::new(chain),
            names: chain.joints.iter().map(|j| j.name.clone()).collect(),
            limits: chain.joints.iter().map(|j| (j.lower, j.upper)).collect(),
            continuous: chain
                .joints
                .iter()
                .map(|j| j.kind == JointKind::Continuous)
                .collect(),
            weights: Vector6::new(w, w, w, 1.0, 1.0, 1.0),
            reach_center,
            reach,
            bounds: Bounds {
                lower: vec![0.0; n],
                upper: vec![0.0; n],
                wrap: vec![false; n],
            },
            q: vec![0.0; n],
            candidate: vec![0.0; n],
            best: vec![0.0; n],
            frames: Frames::new(n),
            candidate_frames: Frames::new(n),
            step: Step::new(n),
        })
    }

    pub fn dof(&self) -> usize {
        self.names.len()
    }

    /// Solve one request; see the module documentation for the method.
    pub fn solve(&mut self, request: &IkRequest) -> Result<IkSolution, IkError> {
        self.validate_and_set_box(request)?;
        let target_position = request.base_from_tip.translation.vector;
        let target_rotation = Quat::new_normalize(request.base_from_tip.rotation.into_inner());
        let started = request.budget.time.map(|limit| (Instant::now(), limit));

        for i in 0..self.dof() {
            self.q[i] = self.project(i, request.seed[i]);
        }
        // Beyond the reach bound no restart can help: one attempt (for the residual) is enough.
        let out_of_reach =
            (target_position - self.reach_center).norm() > self.reach + request.tolerance.position;
        let mut rng = SplitMix64::new(request.budget.random_seed);
        let mut best_cost = f64::INFINITY;
        let mut best_residual = None;
        let mut iterations = 0;
        let mut restarts = 0;
        loop {
            let (attempt, residual) =
                self.descend(&target_position, &target_rotation, request, &mut iterations);
            if residual.cost < best_cost {
                best_cost = residual.cost;
                best_residual = Some(residual);
                self.best.copy_from_slice(&self.q);
            }
            if let Attempt::Converged = attempt {
                return Ok(IkSolution {
                    q: self.q.clone(),
                    position_error: residual.position,
                    orientation_error: residual.orientation,
                    iterations,
                    restarts,
                });
            }
            let out_of_time = started.is_some_and(|(t0, limit)| t0.elapsed() >= limit);
            if out_of_reach
                || iterations >= request.budget.max_iterations
                || restarts >= request.budget.max_restarts
                || out_of_time
            {
                let best = best_residual.unwrap_or(residual);
                return Err(IkError::NotReached {
                    position_error: best.position,
                    orientation_error: best.orientation,
                    iterations,
                    restarts,
                    best: self.best.clone(),
                });
            }
            restarts += 1;
            for i in 0..self.dof() {
                self.q[i] = if self.bounds.wrap[i] {
                    rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                } else {
                    rng.uniform(self.bounds.lower[i], self.bounds.upper[i])
                };
            }
        }
    }

    /// Reject non-finite input and mismatched lengths; intersect ranges with the limits.
    fn validate_and_set_box(&mut self, request: &IkRequest) -> Result<(), IkError> {
        let n = self.dof();
        let t = &request.base_from_tip.translation.vector;
        let r = request.base_from_tip.rotation.coords;
        let pose_components = t.iter().chain(r.iter());
        for (index, &value) in pose_components.enumerate() {
            if !value.is_finite() {
                return Err(IkError::NotFinite {
                    what: "target pose",
                    index,
                    value,
                });
            }
        }
        if (r.norm() - 1.0).abs() > 1e-6 {
            return Err(IkError::NotUnitQuaternion { norm: r.norm() });
        }
        check_values("seed", request.seed, n, |v| v.is_finite())?;
        if let Some(ranges) = request.ranges {
            if ranges.len() != n {
                return Err(IkError::WrongLength {
                    what: "range list",
                    expected: n,
                    found: ranges.len(),
                });
            }
            let flat = ranges.iter().flat_map(|&(lo, hi)| [lo, hi]);
            if let Some(k) = flat.clone().position(f64::is_nan) {
                return Err(IkError::NotFinite {
                    what: "range list",
                    index: k / 2,
                    value: f64::NAN,
                });
            }
        }
        let pi = std::f64::consts::PI;
        for i in 0..n {
            let (lower, upper) = self.limits[i];
            let (lo, hi) = request
                .ranges
                .map_or((f64::NEG_INFINITY, f64::INFINITY), |r| r[i]);
            let (a, b) = (lower.max(lo), upper.min(hi));
            if a > b {
                return Err(IkError::EmptyRange {
                    joint: self.names[i].clone(),
                    lo,
                    hi,
                    lower,
                    upper,
                });
            }
            let bounded = a.is_finite() && b.is_finite();
            // A continuous joint without a range has no box and wraps; with one, the range is
            // its box. A limited joint with an infinite bound (a malformed chain) gets ±π.
            self.bounds.wrap[i] = self.continuous[i] && !bounded;
            (self.bounds.lower[i], self.bounds.upper[i]) = if bounded { (a, b) } else { (-pi, pi) };
        }
        Ok(())
    }

    /// Bring a value of joint `i` into its box (clip) or onto (−π, π] (wrap).
    fn project(&self, i: usize, value: f64) -> f64 {
        if self.bounds.wrap[i] {
            wrap_angle(value)
        } else {
            value.clamp(self.bounds.lower[i], self.bounds.upper[i])
        }
    }

    /// One Levenberg–Marquardt attempt from `self.q`, which it leaves at the attempt's end.
    fn descend(
        &mut self,
        target_position: &Vec3,
        target_rotation: &Quat,
        request: &IkRequest,
        iterations: &mut usize,
    ) -> (Attempt, Residual) {
        let tolerance = request.tolerance;
        let budget = request.budget;
        self.kernel.fk(&self.q, &mut self.frames);
        let mut residual = kernel::residual(
            target_position,
            target_rotation,
            &self.frames,
            &self.weights,
        );
        *iterations += 1;
        let mut attempt_iterations = 1;
        let mut mu: f64 = 1.0;
        let mut accepted = 0usize;
        let mut window_cost = residual.cost;
        loop {
            if residual.position <= tolerance.position
                && residual.orientation <= tolerance.orientation
            {
                return (Attempt::Converged, residual);
            }
            if *iterations >= budget.max_iterations
                || attempt_iterations >= budget.max_attempt_iterations
            {
                return (Attempt::Stalled, residual);
            }
            kernel::jacobian(&self.kernel, &self.frames, &mut self.step);
            loop {
                let lambda = mu * (residual.cost + DAMPING_BIAS);
                let ok = kernel::damped_step(
                    &mut self.step,
                    &residual,
                    &self.weights,
                    lambda,
                    &self.q,
                    &self.bounds,
                );
                if !ok {
                    return (Attempt::Stalled, residual);
                }
                for i in 0..self.q.len() {
                    self.candidate[i] = self.project(i, self.q[i] + self.step.dq[i]);
                }
                self.kernel.fk(&self.candidate, &mut self.candidate_frames);
                let trial = kernel::residual(
                    target_position,
                    target_rotation,
                    &self.candidate_frames,
                    &self.weights,
                );
                *iterations += 1;
                attempt_iterations += 1;
                if trial.cost < residual.cost {
                    std::mem::swap(&mut self.q, &mut self.candidate);
                    std::mem::swap(&mut self.frames, &mut self.candidate_frames);
                    residual = trial;
                    mu = (mu * 0.5).max(MU_MIN);
                    break;
                }
                mu *= 4.0;
                if mu > MU_MAX
                    || *iterations >= budget.max_iterations
                    || attempt_iterations >= budget.max_attempt_iterations
                {
                    return (Attempt::Stalled, residual);
                }
            }
            accepted += 1;
            if accepted % STALL_WINDOW == 0 {
                if residual.cost > STALL_RATIO * window_cost {
                    return (Attempt::Stalled, residual);
                }
                window_cost = residual.cost;
            }
        }
    }
}

/// A sphere that contains every tip position: centred on the first rotary joint's axis point
/// with the prismatic joints before it at mid-range; its radius adds their half-travel, the
/// lengths of every later offset and the full travel of every later prismatic joint (rotations
/// about an axis through the centre keep distances to it; the triangle inequality does the
/// rest). A chain of prismatic joints only is centred at its tip at mid-range.
pub fn reach_bound(chain: &Chain) -> (Vec3, f64) {
    let mut base_from_link = Pose::identity();
    let mut radius = 0.0;
    let mut joints = chain.joints.iter();
    let mut center = None;
    for joint in joints.by_ref() {
        base_from_link *= joint.parent_from_origin;
        if joint.kind == JointKind::Prismatic {
            let mid = 0.5 * (joint.lower + joint.upper);
            base_from_link *= joint.motion(if mid.is_finite() { mid } else { 0.0 });
            radius += 0.5 * (joint.upper - joint.lower);
        } else {
            center = Some(base_from_link.translation.vector);
            break;
        }
    }
    for joint in joints {
        radius += joint.parent_from_origin.translation.vector.norm();
        if joint.kind == JointKind::Prismatic {
            radius += joint.lower.abs().max(joint.upper.abs());
        }
    }
    radius += chain.last_from_tip.translation.vector.norm();
    let center = center.unwrap_or((base_from_link * chain.last_from_tip).translation.vector);
    (center, radius)
}

fn check_values(
    what: &'static str,
    values: &[f64],
    expected: usize,
    ok: impl Fn(f64) -> bool,
) -> Result<(), IkError> {
    if values.len() != expected {
        return Err(IkError::WrongLength {
            what,
            expected,
            found: values.len(),
        });
    }
    match values.iter().position(|&v| !ok(v)) {
        Some(index) => Err(IkError::NotFinite {
            what,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// The angle equal to `a` modulo 2π in (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

/// Solve one request with a fresh solver (convenient; reuse an [`IkSolver`] for many).
pub fn solve(chain: &Chain, request: &IkRequest) -> Result<IkSolution, IkError> {
    IkSolver::new(chain)?.solve(request)
}
