//! A serial kinematic chain and its forward kinematics: the robot-side IR shared by URDF
//! loading (which builds it), inverse kinematics and retargeting (which use it).
//!
//! Convention (URDF semantics): each joint's transform is
//! `parent_from_child(q) = parent_from_joint_origin · M(q)`, where `M(q)` rotates by `q` about
//! `axis` (revolute, continuous) or translates by `q · axis` (prismatic). Fixed joints between
//! movable ones are folded into the next joint's origin when the chain is built, so `joints`
//! holds only movable joints; `tip_from_last` carries what follows the last one.

use lfoc_core::geometry::{Pose, Quat, Translation3, Unit, Vec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    /// A revolute joint without position limits.
    Continuous,
    Prismatic,
}

/// One movable joint of a chain.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainJoint {
    pub name: String,
    pub kind: JointKind,
    /// Pose of the joint frame at q = 0 in the frame of the previous movable joint's child link
    /// (or the chain's base link for the first joint), with any fixed joints in between folded in.
    pub parent_from_origin: Pose,
    /// Unit joint axis in the joint frame.
    pub axis: Unit<Vec3>,
    /// Position limits (rad or m); `-inf..inf` for continuous joints.
    pub lower: f64,
    pub upper: f64,
    /// Velocity limit from the URDF (rad/s or m/s); the manifest may tighten it.
    pub velocity: f64,
}

impl ChainJoint {
    /// The joint's motion `M(q)` in its own frame.
    pub fn motion(&self, q: f64) -> Pose {
        match self.kind {
            JointKind::Prismatic => Pose::from_parts(
                Translation3::from(self.axis.into_inner() * q),
                Quat::identity(),
            ),
            JointKind::Revolute | JointKind::Continuous => Pose::from_parts(
                Translation3::identity(),
                Quat::from_axis_angle(&self.axis, q),
            ),
        }
    }

    pub fn is_limited(&self) -> bool {
        self.kind != JointKind::Continuous
    }
}

/// A serial chain from `base_link` to `tip_link`.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    pub base_link: String,
    pub tip_link: String,
    pub joints: Vec<ChainJoint>,
    /// Pose of the tip link in the child link of the last movable joint (fixed joints after it).
    pub last_from_tip: Pose,
}

impl Chain {
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The middle of every joint's limits, 0 for a continuous joint: the cold IK seed (the
    /// benchmark README's), the fallback first configuration and the centre of the Labanotation
    /// range search.
    pub fn mid_range(&self) -> Vec<f64> {
        self.joints
            .iter()
            .map(|j| {
                if j.is_limited() {
                    0.5 * (j.lower + j.upper)
                } else {
                    0.0
                }
            })
            .collect()
    }

    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Pose of the tip link in the base link frame at configuration `q` (one value per joint).
    pub fn base_from_tip(&self, q: &[f64]) -> Pose {
        debug_assert_eq!(q.len(), self.joints.len());
        let mut base_from_link = Pose::identity();
        for (joint, &qi) in self.joints.iter().zip(q) {
            base_from_link = base_from_link * joint.parent_from_origin * joint.motion(qi);
        }
        base_from_link * self.last_from_tip
    }

    /// Pose of every movable joint's child link in the base frame, then the tip: `dof + 1` poses.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Pose> {
        let mut poses = Vec::with_capacity(self.joints.len() + 1);
        let mut base_from_link = Pose::identity();
        for (joint, &qi) in self.joints.iter().zip(q) {
            base_from_link = base_from_link * joint.parent_from_origin * joint.motion(qi);
            poses.push(base_from_link);
        }
        poses.push(base_from_link * self.last_from_tip);
        poses
    }

    /// True when `q` has one finite value per joint, each within its limits (plus `tolerance`).
    pub fn within_limits(&self, q: &[f64], tolerance: f64) -> bool {
        q.len() == self.joints.len()
            && self.joints.iter().zip(q).all(|(j, &qi)| {
                qi.is_finite() && qi >= j.lower - tolerance && qi <= j.upper + tolerance
            })
    }
}
