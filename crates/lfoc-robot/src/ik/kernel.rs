//! The numeric core of the solver: forward kinematics that also records every joint's axis and
//! position in the base frame, the pose residual, and one damped least-squares step restricted
//! to the joints that are not pinned against a limit. Nothing here allocates: the buffers live
//! in [`Frames`] and [`Step`], sized once per chain.

use crate::chain::{Chain, JointKind};
use lfoc_core::geometry::{Quat, Vec3};
use nalgebra::{Matrix6, Vector6};

/// One movable joint, reduced to what the kernel needs.
struct KernelJoint {
    /// Pose of the joint frame at q = 0 in the previous joint's moved frame.
    origin_translation: Vec3,
    origin_rotation: Quat,
    /// Unit axis in the joint frame.
    axis: Vec3,
    prismatic: bool,
}

/// A chain compiled for the inner loop.
pub(super) struct Kernel {
    joints: Vec<KernelJoint>,
    last_from_tip_translation: Vec3,
    last_from_tip_rotation: Quat,
}

/// Forward kinematics at one configuration, in the base frame.
#[derive(Clone)]
pub(super) struct Frames {
    /// World (base-frame) axis of each joint.
    axes: Vec<Vec3>,
    /// A point on each joint's axis: the joint frame origin.
    points: Vec<Vec3>,
    pub(super) tip_position: Vec3,
    pub(super) tip_rotation: Quat,
}

impl Frames {
    pub(super) fn new(dof: usize) -> Self {
        Frames {
            axes: vec![Vec3::zeros(); dof],
            points: vec![Vec3::zeros(); dof],
            tip_position: Vec3::zeros(),
            tip_rotation: Quat::identity(),
        }
    }
}

/// The pose error of one configuration: the twist `[ω; v]` (base frame) that would carry the
/// tip onto the target to first order, with its two norms.
#[derive(Clone, Copy, Debug)]
pub(super) struct Residual {
    pub(super) twist: Vector6<f64>,
    /// |target position − tip position| (m).
    pub(super) position: f64,
    /// Angle of `target_rotation · tip_rotationᵀ` (rad, in [0, π]).
    pub(super) orientation: f64,
    /// `½ eᵀ W_E e`, the quantity LM minimises.
    pub(super) cost: f64,
}

impl Kernel {
    pub(super) fn new(chain: &Chain) -> Self {
        let joints = chain
            .joints
            .iter()
            .map(|j| KernelJoint {
                origin_translation: j.parent_from_origin.translation.vector,
                origin_rotation: j.parent_from_origin.rotation,
                axis: j.axis.into_inner(),
                prismatic: j.kind == JointKind::Prismatic,
            })
            .collect();
        Kernel {
            joints,
            last_from_tip_translation: chain.last_from_tip.translation.vector,
            last_from_tip_rotation: chain.last_from_tip.rotation,
        }
    }

    pub(super) fn fk(&self, q: &[f64], out: &mut Frames) {
        let mut position = Vec3::zeros();
        let mut rotation = Quat::identity();
        for (i, (joint, &qi)) in self.joints.iter().zip(q).enumerate() {
            position += rotation * joint.origin_translation;
            rotation *= joint.origin_rotation;
            let axis = rotation * joint.axis;
            out.axes[i] = axis;
            out.points[i] = position;
            if joint.prismatic {
                position += axis * qi;
            } else {
                let (s, c) = (0.5 * qi).sin_cos();
                let v = joint.axis * s;
                rotation *= Quat::new_unchecked(nalgebra::Quaternion::new(c, v.x, v.y, v.z));
            }
        }
        out.tip_position = position + rotation * self.last_from_tip_translation;
        out.tip_rotation = rotation * self.last_from_tip_rotation;
    }
}

/// The residual of `frames` against the target, weighted by `weights` (`W_E`, `[ω; v]` order).
pub(super) fn residual(
    target_position: &Vec3,
    target_rotation: &Quat,
    frames: &Frames,
    weights: &Vector6<f64>,
) -> Residual {
    let v = target_position - frames.tip_position;
    // The rotation error as a rotation vector (the SO(3) logarithm) of target · tipᵀ, taken on
    // the hemisphere w ≥ 0 so that the angle lies in [0, π].
    let e = (target_rotation * frames.tip_rotation.inverse()).into_inner();
    let (w, imag) = if e.w < 0.0 {
        (-e.w, -e.imag())
    } else {
        (e.w, e.imag())
    };
    let s = imag.norm();
    let angle = 2.0 * s.atan2(w);
    let omega = if s > 1e-12 {
        imag * (angle / s)
    } else {
        imag * 2.0
    };
    let twist = Vector6::new(omega.x, omega.y, omega.z, v.x, v.y, v.z);
    let cost = 0.5 * twist.component_mul(&twist).dot(weights);
    Residual {
        twist,
        position: v.norm(),
        orientation: angle,
        cost,
    }
}

/// The box of one request: per joint, `lower ≤ q ≤ upper`, or (`wrap`) a continuous joint
/// kept in (−π, π] whose `lower`/`upper` of ∓π only serve to sample restarts.
pub(super) struct Bounds {
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) wrap: Vec<bool>,
}

/// Scratch space for one step.
pub(super) struct Step {
    /// The geometric Jacobian's columns `[ω; v]`, one per joint.
    columns: Vec<Vector6<f64>>,
    /// Whether each joint takes part in this step (false: pinned at a limit).
    free: Vec<bool>,
    /// The step itself.
    pub(super) dq: Vec<f64>,
}

impl Step {
    pub(super) fn new(dof: usize) -> Self {
        Step {
            columns: vec![Vector6::zeros(); dof],
            free: vec![true; dof],
            dq: vec![0.0; dof],
        }
    }

    /// The Jacobian's columns as [`jacobian`] last filled them.
    pub(super) fn columns(&self) -> &[Vector6<f64>] {
        &self.columns
    }
}

/// Fill the geometric Jacobian of `frames`: a revolute column is `[a; a × (p_tip − p)]`, a
/// prismatic one `[0; a]`.
pub(super) fn jacobian(kernel: &Kernel, frames: &Frames, step: &mut Step) {
    for (i, joint) in kernel.joints.iter().enumerate() {
        let a = frames.axes[i];
        step.columns[i] = if joint.prismatic {
            Vector6::new(0.0, 0.0, 0.0, a.x, a.y, a.z)
        } else {
            let v = a.cross(&(frames.tip_position - frames.points[i]));
            Vector6::new(a.x, a.y, a.z, v.x, v.y, v.z)
        };
    }
}

/// One box-constrained damped least-squares step (the Jacobian must be filled).
///
/// Solves `min ‖e − J Δq‖²_{W_E} + λ‖Δq‖²` through its task-space form
/// `Δq = Jᵀ (J Jᵀ + λ W_E⁻¹)⁻¹ e` (a 6×6 Cholesky whatever the DOF), first with every joint
/// free; a joint that sits on a bound and whose step points out of the box is pinned (its
/// column removed) and the step recomputed, a small active-set loop. What still leaves the box
/// afterwards is clipped by the caller (wrapping joints are never pinned). Returns false when
/// the system is not positive definite.
pub(super) fn damped_step(
    step: &mut Step,
    residual: &Residual,
    weights: &Vector6<f64>,
    lambda: f64,
    q: &[f64],
    bounds: &Bounds,
) -> bool {
    let n = step.columns.len();
    step.free.iter_mut().for_each(|f| *f = true);
    for _pass in 0..n {
        let mut a = Matrix6::<f64>::zeros();
        for (col, &free) in step.columns.iter().zip(&step.free) {
            if free {
                a.ger(1.0, col, col, 1.0);
            }
        }
        for k in 0..6 {
            a[(k, k)] += lambda / weights[k];
        }
        let Some(cholesky) = a.cholesky() else {
            return false;
        };
        let y = cholesky.solve(&residual.twist);
        let mut pinned_any = false;
        // Six per-joint arrays in step: indexing reads better than a six-way zip.
        #[allow(clippy::needless_range_loop)]
        for i in 0..n {
            if !step.free[i] {
                step.dq[i] = 0.0;
                continue;
            }
            let d = step.columns[i].dot(&y);
            step.dq[i] = d;
            // A wrapping joint has no bound: ±π is where it wraps, not a limit.
            let at_lower = q[i] <= bounds.lower[i] && d < 0.0;
            let at_upper = q[i] >= bounds.upper[i] && d > 0.0;
            if !bounds.wrap[i] && (at_lower || at_upper) {
                step.free[i] = false;
                pinned_any = true;
            }
        }
        if !pinned_any {
            return true;
        }
    }
    true
}
