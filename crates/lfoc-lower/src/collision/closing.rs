//! Closing the fingers on what they grasp (issue 20, item 2): a hand file's grasp posture is a
//! preshape that closes past any real object (the controller stops the fingers at its surface
//! under effort control), so the posture a plan emits for a grasp is where each finger first
//! touches the object on its way from the posture before, not the preshape itself.
//!
//! The fingers are the hand's link trees, each hung on a fixed frame, joined where a coupling
//! ties joints of two trees (a parallel gripper's mimicked jaws close as one). Each such group
//! moves on the straight line from `from` to `to` in joint space, which keeps every coupling (both
//! ends satisfy them, and they are linear), and stops at the largest fraction at which none of
//! its shapes is more than `CLOSING_DEPTH` inside the object: a finger that meets the object
//! rests on its surface, one that misses it closes fully.

use lfoc_core::geometry::Pose;

use super::element::Element;
use super::parry::signed_distance;
use super::robot::RobotModel;

/// How deep (m) a closing finger may end inside what it grasps: half the contact tolerance, so
/// that the contact the collision check measures (within its reporting tolerance) stays within
/// the tolerance.
pub const CLOSING_DEPTH: f64 = 0.5e-3;

/// Samples of the closing before the first contact is bisected.
const SCAN: usize = 48;
/// Bisection steps of the first contact (the fraction to 2⁻²⁴ of the closing, far below 1 µm).
const BISECT: usize = 24;

impl RobotModel {
    /// The finger configuration closing from `from` toward `to` stops at, per finger group, on
    /// `object` (its elements placed in the world), with the last chain frame at
    /// `world_from_last`. Values as `Hand::joints`.
    pub fn close_on(
        &self,
        world_from_last: &Pose,
        from: &[f64],
        to: &[f64],
        object: &[(Pose, &Element)],
    ) -> Vec<f64> {
        let mut q = from.to_vec();
        for group in self.finger_groups() {
            let at = |s: f64| -> Vec<f64> {
                let mut v = from.to_vec();
                for &j in &group {
                    v[j] = from[j] + s * (to[j] - from[j]);
                }
                v
            };
            let inside =
                |s: f64| self.finger_depth(world_from_last, &at(s), &group, object) > CLOSING_DEPTH;
            let mut s = 1.0;
            if inside(0.0) {
                s = 0.0;
            } else if let Some(k) = (1..=SCAN).find(|&k| inside(k as f64 / SCAN as f64)) {
                let (mut lo, mut hi) = ((k - 1) as f64 / SCAN as f64, k as f64 / SCAN as f64);
                for _ in 0..BISECT {
                    let mid = 0.5 * (lo + hi);
                    if inside(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                s = lo;
            }
            for &j in &group {
                q[j] = from[j] + s * (to[j] - from[j]);
            }
        }
        q
    }

    /// The deepest overlap (m, 0 when apart) of the shapes the joints `group` move, at finger
    /// configuration `fingers`, with `object`.
    fn finger_depth(
        &self,
        world_from_last: &Pose,
        fingers: &[f64],
        group: &[usize],
        object: &[(Pose, &Element)],
    ) -> f64 {
        let poses = self.hand.link_poses(fingers);
        let mut deepest = 0.0_f64;
        for e in &self.elements {
            let Some((l, link_from_shape)) = e.link else {
                continue;
            };
            let moved = self
                .hand
                .link_chain(l)
                .iter()
                .any(|&k| self.hand.links[k].joint.is_some_and(|j| group.contains(&j)));
            if !moved {
                continue;
            }
            let world_from_shape =
                world_from_last * self.last_from_mount * poses[l] * link_from_shape;
            for (world_from_object, o) in object {
                if let Ok(d) = signed_distance(
                    &world_from_shape,
                    &e.element.geometry,
                    world_from_object,
                    &o.geometry,
                ) {
                    deepest = deepest.max(-d);
                }
            }
        }
        deepest
    }

    /// The finger joints in groups that close together: the joints of one link tree (the links
    /// hung on one fixed frame), merged where a coupling ties two trees; sorted, deterministic.
    fn finger_groups(&self) -> Vec<Vec<usize>> {
        use lfoc_robot::hand::{Coupling, LinkParent};
        let n = self.hand.joints.len();
        let mut root: Vec<usize> = (0..n).collect();
        fn find(root: &mut [usize], mut i: usize) -> usize {
            while root[i] != i {
                root[i] = root[root[i]];
                i = root[i];
            }
            i
        }
        let union = |root: &mut Vec<usize>, a: usize, b: usize| {
            let (ra, rb) = (find(root, a), find(root, b));
            if ra != rb {
                root[ra.max(rb)] = ra.min(rb);
            }
        };
        // The joint nearest the root of each link's tree stands for the tree.
        let mut tree_joint: Vec<Option<usize>> = Vec::with_capacity(self.hand.links.len());
        for link in &self.hand.links {
            let parent = match link.parent {
                LinkParent::Link(p) => tree_joint[p],
                LinkParent::Frame(_) => None,
            };
            let here = match (parent, link.joint) {
                (Some(p), Some(j)) => {
                    union(&mut root, p, j);
                    Some(p)
                }
                (Some(p), None) => Some(p),
                (None, j) => j,
            };
            tree_joint.push(here);
        }
        for c in &self.hand.couplings {
            let (a, b) = match *c {
                Coupling::AtLeast { joint, other } => (joint, other),
                Coupling::Mimic { joint, other, .. } => (joint, other),
            };
            union(&mut root, a, b);
        }
        let moving: Vec<usize> = self.hand.links.iter().filter_map(|l| l.joint).collect();
        let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for j in 0..n {
            if moving.contains(&j) {
                let r = find(&mut root, j);
                groups.entry(r).or_default().push(j);
            }
        }
        groups.into_values().collect()
    }
}

/// How far (m) a standoff is searched for, and in what steps before the bisection.
const STANDOFF_RANGE: f64 = 0.15;
const STANDOFF_STEP: f64 = 0.005;

impl RobotModel {
    /// How far (m, ≥ 0) to back the tool off from `world_from_tool` along its −z (toward the
    /// hand) so that the open hand's shapes (the fixed ones and the fingers at the open posture)
    /// are at most `CLOSING_DEPTH` inside `object`: 0 when they already are, and 0 when no
    /// standoff within 15 cm clears (the collision check then judges the grasp as it is).
    pub fn standoff(&self, world_from_tool: &Pose, object: &[(Pose, &Element)]) -> f64 {
        let hand = self.hand();
        let tool_from_last = self.last_from_tool.inverse();
        let shapes: Vec<(Pose, &Element)> = self
            .elements
            .iter()
            .filter(|e| e.body == hand)
            .map(|e| (tool_from_last * e.frame_from_shape, &e.element))
            .collect();
        let depth = |t: f64| {
            let back = world_from_tool
                * Pose::from_parts(
                    lfoc_core::geometry::Translation3::new(0.0, 0.0, -t),
                    lfoc_core::geometry::Quat::identity(),
                );
            let mut deepest = 0.0_f64;
            for (tool_from_shape, e) in &shapes {
                let world_from_shape = back * tool_from_shape;
                for (world_from_object, o) in object {
                    if let Ok(d) = signed_distance(
                        &world_from_shape,
                        &e.geometry,
                        world_from_object,
                        &o.geometry,
                    ) {
                        deepest = deepest.max(-d);
                    }
                }
            }
            deepest
        };
        if depth(0.0) <= CLOSING_DEPTH {
            return 0.0;
        }
        let steps = (STANDOFF_RANGE / STANDOFF_STEP).round() as usize;
        let Some(k) = (1..=steps).find(|&k| depth(k as f64 * STANDOFF_STEP) <= CLOSING_DEPTH)
        else {
            return 0.0;
        };
        let (mut lo, mut hi) = ((k - 1) as f64 * STANDOFF_STEP, k as f64 * STANDOFF_STEP);
        for _ in 0..BISECT {
            let mid = 0.5 * (lo + hi);
            if depth(mid) <= CLOSING_DEPTH {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lfoc_check::checked::Shape;
    use lfoc_core::geometry::{pose, Quat, Vec3};
    use lfoc_robot::target::Target;

    /// A cylinder of radius `r` on the tool's wrap axis (tool x) through the tool origin, as a
    /// power grasp puts one, with the tool at the world origin.
    fn can(r: f64) -> (Pose, Element) {
        let axis_x = Quat::from_axis_angle(&Vec3::y_axis(), std::f64::consts::FRAC_PI_2);
        let shape = Shape::Cylinder {
            radius: r,
            height: 0.2,
        };
        (
            pose(Vec3::zeros(), axis_x),
            Element::from_object(&shape).unwrap(),
        )
    }

    /// Closing on a can stops every finger on its surface (none deeper than `CLOSING_DEPTH`),
    /// at least one finger short of the preshape; with nothing to close on, the preshape.
    #[test]
    fn the_fingers_close_on_the_surface_and_fully_on_nothing() {
        for robot in ["fetch", "nextage"] {
            let target = Target::bundled(robot).unwrap().unwrap();
            let model = RobotModel::new(&target).unwrap();
            let hand = &target.hand;
            let (open, power) = (
                hand.open_posture(),
                hand.grasp_posture(lfoc_robot::hand::GraspType::Passive),
            );
            let world_from_last = model.last_from_tool.inverse();
            assert_eq!(model.close_on(&world_from_last, open, power, &[]), power);
            let (at, e) = can(0.03);
            let object = [(at, &e)];
            let closed = model.close_on(&world_from_last, open, power, &object);
            assert_ne!(closed, power, "{robot}: the fingers stopped nowhere");
            let every: Vec<usize> = (0..hand.joints.len()).collect();
            let depth = model.finger_depth(&world_from_last, &closed, &every, &object);
            assert!(depth <= CLOSING_DEPTH, "{robot}: {depth} m deep");
            let power_depth = model.finger_depth(&world_from_last, power, &every, &object);
            assert!(
                power_depth > 0.01,
                "{robot}: the preshape {power_depth} m deep"
            );
        }
    }

    /// A can wider than the palm's distance from the tool origin backs the grasp off until the
    /// open hand is on its surface; a thin one needs no standoff.
    #[test]
    fn a_wide_can_backs_the_grasp_off_to_its_surface() {
        let target = Target::bundled("fetch").unwrap().unwrap();
        let model = RobotModel::new(&target).unwrap();
        let (at, e) = can(0.045);
        let t = model.standoff(&Pose::identity(), &[(at, &e)]);
        assert!(t > 0.01 && t < 0.05, "standoff {t}");
        let (at, e) = can(0.01);
        assert_eq!(model.standoff(&Pose::identity(), &[(at, &e)]), 0.0);
    }
}
