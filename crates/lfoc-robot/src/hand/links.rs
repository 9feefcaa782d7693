//! The hand's finger kinematics: `[[link]]`s, each moved by one finger joint (or fixed) about
//! or along an axis, as in a URDF, so that the collision shapes on the fingers follow the hand's
//! posture (issue 20, item 2). Forward kinematics and the bounds a motion check needs.
//!
//! A link's pose: `mount_from_link(q) = mount_from_parent(q) · origin · motion(axis, q[joint])`,
//! where the parent is a fixed frame (`mount` or a `[[frame]]`) or an earlier link, `origin` the
//! link's `xyz`/`rpy`, and the motion a rotation by `q` about `axis` (revolute joint) or a
//! translation by `q` along it (prismatic), both in the link's frame; no joint: no motion.

use crate::Collision;
use lfoc_core::geometry::{Pose, Quat, Translation3, Unit, Vec3};

use super::{FingerJointKind, Hand};

/// Where a link hangs.
#[derive(Clone, Debug, PartialEq)]
pub enum LinkParent {
    /// A fixed frame of the hand, given by its pose in the mount frame.
    Frame(Pose),
    /// An earlier link (index into [`Hand::links`]).
    Link(usize),
}

/// One finger link.
#[derive(Clone, Debug, PartialEq)]
pub struct HandLink {
    pub name: String,
    pub parent: LinkParent,
    /// `parent_from_origin`, before the joint's motion.
    pub origin: Pose,
    /// The finger joint that moves the link (index into [`Hand::joints`]); `None`: fixed.
    pub joint: Option<usize>,
    /// Unit axis of that joint, in the link frame.
    pub axis: Unit<Vec3>,
    /// Collision shapes placed in the link frame.
    pub collisions: Vec<Collision>,
}

impl Hand {
    /// `mount_from_link` of every link at finger configuration `q` (one value per joint, in
    /// [`Hand::joints`] order).
    pub fn link_poses(&self, q: &[f64]) -> Vec<Pose> {
        let mut poses: Vec<Pose> = Vec::with_capacity(self.links.len());
        for link in &self.links {
            let parent = match link.parent {
                LinkParent::Frame(p) => p,
                LinkParent::Link(k) => poses[k],
            };
            let motion = match link.joint {
                None => Pose::identity(),
                Some(j) => {
                    let v = q.get(j).copied().unwrap_or(0.0);
                    match self.joints[j].kind {
                        FingerJointKind::Revolute => Pose::from_parts(
                            Translation3::identity(),
                            Quat::from_axis_angle(&link.axis, v),
                        ),
                        FingerJointKind::Prismatic => Pose::from_parts(
                            Translation3::from(link.axis.into_inner() * v),
                            Quat::identity(),
                        ),
                    }
                }
            };
            poses.push(parent * link.origin * motion);
        }
        poses
    }

    /// Every collision shape of the hand in the mount frame at finger configuration `q`: the
    /// fixed shapes, then those of each link in link order.
    pub fn collisions_at(&self, q: &[f64]) -> Vec<Collision> {
        let poses = self.link_poses(q);
        let mut out = self.collisions.clone();
        for (link, pose) in self.links.iter().zip(&poses) {
            out.extend(link.collisions.iter().map(|c| Collision {
                body_from_shape: pose * c.body_from_shape,
                shape: c.shape.clone(),
            }));
        }
        out
    }

    /// The links from the root to `link`, root first (indices into [`Hand::links`]).
    pub fn link_chain(&self, link: usize) -> Vec<usize> {
        let mut chain = vec![link];
        while let LinkParent::Link(p) = self.links[*chain.last().expect("non-empty")].parent {
            chain.push(p);
        }
        chain.reverse();
        chain
    }

    /// Bounds on how far a point at `offset` (m) from the origin of `link`'s frame can be, over
    /// every finger configuration within limits: `(from the mount origin, per finger joint
    /// from that joint's axis)`. The second is the lever of the joint (1 for a prismatic one),
    /// zero for the joints that do not move the link; a motion check multiplies it by the
    /// joint's speed (`collision/robot.rs`).
    pub fn link_reach(&self, link: usize, offset: f64) -> (f64, Vec<f64>) {
        let chain = self.link_chain(link);
        let travel = |l: &HandLink| match l.joint {
            Some(j) if self.joints[j].kind == FingerJointKind::Prismatic => {
                self.joints[j].lower.abs().max(self.joints[j].upper.abs())
            }
            _ => 0.0,
        };
        let mut levers = vec![0.0; self.joints.len()];
        // Walking from the link toward the root: `below` is the reach from the current link's
        // origin (after its motion) to the point.
        let mut below = offset;
        for &k in chain.iter().rev() {
            let l = &self.links[k];
            if let Some(j) = l.joint {
                levers[j] += match self.joints[j].kind {
                    FingerJointKind::Revolute => below,
                    FingerJointKind::Prismatic => 1.0,
                };
            }
            below += travel(l) + l.origin.translation.vector.norm();
        }
        let root = match self.links[chain[0]].parent {
            LinkParent::Frame(p) => p.translation.vector.norm(),
            LinkParent::Link(_) => 0.0,
        };
        (below + root, levers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lfoc_core::rng::SplitMix64;

    fn shadow() -> Hand {
        Hand::bundled("shadow_lite").unwrap().unwrap()
    }

    /// The fingers' shapes follow the posture: at the power posture the first finger's tip has
    /// curled toward the palm's front (palm −y) and back down the palm, the palm does not move.
    #[test]
    fn finger_shapes_follow_the_posture() {
        let hand = shadow();
        let distal = hand
            .links
            .iter()
            .position(|l| l.name == "rh_ffdistal")
            .unwrap();
        let palm = hand.mount_from("rh_palm").unwrap();
        let tip = |q: &[f64]| {
            (palm.inverse() * hand.link_poses(q)[distal])
                .translation
                .vector
        };
        let (open, power) = (
            tip(hand.open_posture()),
            tip(hand.posture("power").unwrap()),
        );
        // Open: the distal joint at (0.033, 0, 0.095 + 0.045 + 0.025) in the palm frame.
        assert!(
            (open - Vec3::new(0.033, 0.0, 0.165)).norm() < 1e-9,
            "{open}"
        );
        assert!(power.y < -0.04 && power.z < 0.13, "{power}");
        let fixed = hand.collisions.len();
        let (a, b) = (
            hand.collisions_at(hand.open_posture()),
            hand.collisions_at(hand.posture("power").unwrap()),
        );
        assert_eq!(a.len(), b.len());
        assert_eq!(a[..fixed], b[..fixed]);
        assert!(a[fixed..] != b[fixed..]);
    }

    /// `link_reach`'s levers bound how far a point on a link moves for a small finger motion,
    /// and its reach bounds the point's distance from the mount, over random configurations.
    #[test]
    fn link_reach_bounds_the_motion_of_every_link() {
        for name in ["shadow_lite", "parallel_gripper"] {
            let hand = Hand::bundled(name).unwrap().unwrap();
            let mut rng = SplitMix64::new(7);
            for _ in 0..300 {
                let q: Vec<f64> = hand
                    .joints
                    .iter()
                    .map(|j| rng.uniform(j.lower, j.upper))
                    .collect();
                let dq: Vec<f64> = q.iter().map(|_| rng.uniform(-0.005, 0.005)).collect();
                let moved: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
                let (p0, p1) = (hand.link_poses(&q), hand.link_poses(&moved));
                let offset = Vec3::new(0.01, -0.02, 0.015);
                for l in 0..hand.links.len() {
                    let (reach, levers) = hand.link_reach(l, offset.norm());
                    let a = p0[l] * nalgebra::Point3::from(offset);
                    let b = p1[l] * nalgebra::Point3::from(offset);
                    let bound: f64 = levers.iter().zip(&dq).map(|(l, d)| l * d.abs()).sum();
                    // The chord is no longer than the arc the levers bound.
                    assert!((a - b).norm() <= bound + 1e-9, "{name} link {l}");
                    assert!(a.coords.norm() <= reach + 1e-12, "{name} link {l}");
                }
            }
        }
    }

    #[test]
    fn bad_links_are_rejected_with_the_reason() {
        let base = crate::hand::BUNDLED
            .iter()
            .find(|(n, _)| *n == "parallel_gripper")
            .unwrap()
            .1;
        let cases = [
            (
                "parent = \"mount\"\njoint = \"gripper_left_jaw\"",
                "parent = \"nowhere\"\njoint = \"gripper_left_jaw\"",
                "is not \"mount\", a frame or an earlier link",
            ),
            (
                "joint = \"gripper_left_jaw\"",
                "joint = \"gripper_middle_jaw\"",
                "no finger joint \"gripper_middle_jaw\"",
            ),
            (
                "axis = [0.0, 1.0, 0.0]",
                "axis = [0.0, 0.0, 0.0]",
                "must be a finite non-zero vector",
            ),
        ];
        for (from, to, why) in cases {
            let text = base.replacen(from, to, 1);
            assert_ne!(text, base, "{from}");
            let e = Hand::parse(&text, std::path::Path::new("h.toml")).unwrap_err();
            assert!(e.reason.contains(why), "{}", e.reason);
        }
    }
}
