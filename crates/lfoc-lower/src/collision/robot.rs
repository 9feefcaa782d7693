//! The robot side of the collision world: every collision element of the target's links and of
//! its hand, placed on a chain frame, with the lever arms that bound how fast any of its points
//! can move (see `check.rs` for how the bound is used).
//!
//! Frames: frame 0 is the chain's base link, frame `k` the child link of the chain's `k`-th
//! movable joint (as `urdf::Body::frame`); the hand and anything it holds ride on frame `dof`.
//! The shapes on the hand's finger links ride there too, placed by the finger joints when the
//! trajectory gives them (`RobotModel::shapes_on_frames`), at the open posture otherwise; their
//! levers bound their motion over every finger configuration, and per finger joint.

use lfoc_core::geometry::Pose;
use lfoc_robot::chain::{Chain, JointKind};
use lfoc_robot::target::Target;

use super::element::{Body, Element, ShapeProblem};
use super::parry::signed_distance;
use super::CONTACT_TOLERANCE;

/// One robot collision element on a chain frame.
#[derive(Clone, Debug)]
pub struct RobotElement {
    /// Index into `RobotModel::bodies`.
    pub body: usize,
    pub frame: usize,
    pub element: Element,
    /// `frame_from_shape` of the element.
    pub frame_from_shape: Pose,
    /// Per chain joint `j`, then per finger joint: the largest speed (m/s) of any point of the
    /// element per unit joint speed (rad/s or m/s) of that joint; zero for joints that do not
    /// move it. An element that no finger joint moves may stop after the chain's joints.
    pub levers: Vec<f64>,
    /// For a shape on a finger link: the link (index into the hand's `links`) and the shape's
    /// pose in it. `frame_from_shape` is then its pose at the hand's open posture.
    pub link: Option<(usize, Pose)>,
}

/// The robot's collision model, built once per target.
#[derive(Clone, Debug)]
pub struct RobotModel {
    /// Body names: URDF links in URDF order, then `"hand"`.
    pub bodies: Vec<String>,
    pub elements: Vec<RobotElement>,
    pub world_from_base: Pose,
    /// `frame_dof_from_tool`: the tool frame on the last chain frame.
    pub last_from_tool: Pose,
    /// Chain joint names, in the order a trajectory must give them.
    pub joint_names: Vec<String>,
    /// The hand's finger joints, which a trajectory may give after the chain's (`accepts`).
    pub hand_joint_names: Vec<String>,
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    /// The finger joints' limits: the hand file's velocities and the timed path's accelerations
    /// (`pipeline::FINGER_ACCELERATION_PER_VELOCITY` × velocity).
    pub finger_velocity: Vec<f64>,
    pub finger_acceleration: Vec<f64>,
    /// The hand (its finger links) and its mount on the last chain frame.
    pub(super) hand: lfoc_robot::hand::Hand,
    pub(super) last_from_mount: Pose,
    /// Distance bound (m) from frame `j + 1`'s origin to frame `k`'s origin, `reach[j][k]`,
    /// over every configuration (sums of the intermediate joint offsets and prismatic travel).
    reach: Vec<Vec<f64>>,
    kinds: Vec<JointKind>,
    /// The manifest's ignored pairs and the pairs of adjacent bodies, as body indices (a < b).
    skipped: std::collections::BTreeSet<(usize, usize)>,
    chain: Chain,
}

/// A robot collision element that cannot be built, naming the URDF element.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: link \"{link}\", collision element #{index}: {problem}")]
pub struct RobotShapeError {
    /// Which file: the target's URDF, or the hand file for the hand's shapes.
    pub file: String,
    pub link: String,
    /// 0-based position among the link's collision elements.
    pub index: usize,
    pub problem: ShapeProblem,
}

impl RobotModel {
    pub fn new(target: &Target) -> Result<RobotModel, RobotShapeError> {
        let dof = target.dof();
        let chain = &target.chain;
        let mut bodies = Vec::new();
        let mut raw = Vec::new();
        let urdf = format!("the URDF of target \"{}\"", target.name);
        for b in &target.bodies {
            let body = bodies.len();
            bodies.push(b.link.clone());
            for (index, c) in b.collisions.iter().enumerate() {
                let element = Element::from_robot(c).map_err(|problem| RobotShapeError {
                    file: urdf.clone(),
                    link: b.link.clone(),
                    index,
                    problem,
                })?;
                raw.push((
                    body,
                    b.frame,
                    b.frame_from_link * c.body_from_shape,
                    element,
                    None,
                ));
            }
        }
        let hand = bodies.len();
        bodies.push("hand".to_string());
        let last_from_mount = chain.last_from_tip * target.tip_from_mount;
        for (index, c) in target.hand.collisions.iter().enumerate() {
            let element = Element::from_robot(c).map_err(|problem| RobotShapeError {
                file: format!("hand {}", target.hand.name),
                link: "hand".to_string(),
                index,
                problem,
            })?;
            raw.push((
                hand,
                dof,
                last_from_mount * c.body_from_shape,
                element,
                None,
            ));
        }
        let open = target.hand.link_poses(target.hand.open_posture());
        let mut index = target.hand.collisions.len();
        for (l, link) in target.hand.links.iter().enumerate() {
            for c in &link.collisions {
                let element = Element::from_robot(c).map_err(|problem| RobotShapeError {
                    file: format!("hand {}", target.hand.name),
                    link: format!("hand link {}", link.name),
                    index,
                    problem,
                })?;
                index += 1;
                let at_open = last_from_mount * open[l] * c.body_from_shape;
                raw.push((hand, dof, at_open, element, Some((l, c.body_from_shape))));
            }
        }
        let kinds: Vec<JointKind> = chain.joints.iter().map(|j| j.kind).collect();
        let mut reach = vec![vec![0.0; dof + 1]; dof];
        for (j, row) in reach.iter_mut().enumerate() {
            let mut sum = 0.0;
            for (k, cell) in row.iter_mut().enumerate().skip(j + 1) {
                *cell = sum;
                if let Some(joint) = chain.joints.get(k) {
                    sum += joint.parent_from_origin.translation.vector.norm();
                    if joint.kind == JointKind::Prismatic {
                        sum += joint.lower.abs().max(joint.upper.abs());
                    }
                }
            }
        }
        let mut model = RobotModel {
            bodies,
            elements: Vec::new(),
            world_from_base: target.world_from_base(),
            last_from_tool: last_from_mount * target.hand.mount_from_tool,
            joint_names: chain.joints.iter().map(|j| j.name.clone()).collect(),
            hand_joint_names: target.hand.joints.iter().map(|j| j.name.clone()).collect(),
            velocity: target.velocity_limits().to_vec(),
            acceleration: target.acceleration_limits().to_vec(),
            finger_velocity: target.hand.joints.iter().map(|j| j.velocity).collect(),
            finger_acceleration: target
                .hand
                .joints
                .iter()
                .map(|j| crate::pipeline::FINGER_ACCELERATION_PER_VELOCITY * j.velocity)
                .collect(),
            hand: target.hand.clone(),
            last_from_mount,
            reach,
            kinds,
            skipped: Default::default(),
            chain: chain.clone(),
        };
        model.elements = raw
            .into_iter()
            .map(|(body, frame, frame_from_shape, element, link)| {
                let levers = match link {
                    None => model.levers(frame, &frame_from_shape, element.radius),
                    Some((l, link_from_shape)) => model.finger_levers(
                        frame,
                        l,
                        link_from_shape.translation.vector.norm() + element.radius,
                    ),
                };
                RobotElement {
                    body,
                    frame,
                    element,
                    frame_from_shape,
                    levers,
                    link,
                }
            })
            .collect();
        model.skipped = model.skipped_pairs(target);
        Ok(model)
    }

    pub fn dof(&self) -> usize {
        self.velocity.len()
    }

    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b == name)
    }

    pub fn hand(&self) -> usize {
        self.bodies.len() - 1
    }

    /// Per joint, the speed bound of a sphere of `radius` about `frame_from_centre`'s origin on
    /// `frame`: for a revolute joint the largest distance of such a point from the joint axis
    /// (bounded by its distance from the joint origin), for a prismatic joint 1.
    pub fn levers(&self, frame: usize, frame_from_centre: &Pose, radius: f64) -> Vec<f64> {
        self.chain_levers(frame, frame_from_centre.translation.vector.norm() + radius)
    }

    /// Per chain joint, the speed bound of any point within `offset` (m) of `frame`'s origin:
    /// 0 for joints after the frame, 1 for a prismatic joint, the frame's reach from a revolute
    /// joint's origin plus `offset`.
    fn chain_levers(&self, frame: usize, offset: f64) -> Vec<f64> {
        (0..self.dof())
            .map(|j| {
                if j >= frame {
                    0.0
                } else if self.kinds[j] == JointKind::Prismatic {
                    1.0
                } else {
                    self.reach[j][frame] + offset
                }
            })
            .collect()
    }

    /// The levers of a point within `offset` (m) of finger link `link`'s origin, over every
    /// finger configuration: the chain's joints see it at most the link's reach from the mount
    /// (`Hand::link_reach`) beyond the mount's origin; the finger joints by their own levers.
    fn finger_levers(&self, frame: usize, link: usize, offset: f64) -> Vec<f64> {
        let (reach, fingers) = self.hand.link_reach(link, offset);
        let offset = self.last_from_mount.translation.vector.norm() + reach;
        let mut levers = self.chain_levers(frame, offset);
        levers.extend(fingers);
        levers
    }

    /// True when a trajectory with joints `names` can be checked: the chain's joints, alone
    /// (the fingers then stay at the open posture) or followed by the hand's finger joints
    /// (the fingers' shapes follow them).
    pub fn accepts(&self, names: &[String]) -> bool {
        let dof = self.dof();
        names.len() >= dof
            && names[..dof] == self.joint_names[..]
            && (names.len() == dof || names[dof..] == self.hand_joint_names[..])
    }

    /// `frame_from_shape` of every element with the fingers at `hand_q` (one value per finger
    /// joint; `None`: the open posture, `RobotElement::frame_from_shape`).
    pub fn shapes_on_frames(&self, hand_q: Option<&[f64]>) -> Vec<Pose> {
        let links = hand_q.map(|q| self.hand.link_poses(q));
        self.elements
            .iter()
            .map(|e| match (e.link, &links) {
                (Some((l, link_from_shape)), Some(poses)) => {
                    self.last_from_mount * poses[l] * link_from_shape
                }
                _ => e.frame_from_shape,
            })
            .collect()
    }

    /// True when self-collision between bodies `a` and `b` is checked: not the same body, not
    /// a pair the manifest disables, and not adjacent (on the same or neighbouring chain
    /// frames, which a joint connects and whose primitives overlap at the joint by design).
    pub fn checks_pair(&self, a: usize, b: usize) -> bool {
        a != b && !self.skipped.contains(&(a.min(b), a.max(b)))
    }

    fn skipped_pairs(&self, target: &Target) -> std::collections::BTreeSet<(usize, usize)> {
        let frame_of = |body: usize| {
            self.elements
                .iter()
                .find(|e| e.body == body)
                .map(|e| e.frame)
        };
        let mut skipped = std::collections::BTreeSet::new();
        for a in 0..self.bodies.len() {
            for b in (a + 1)..self.bodies.len() {
                let adjacent = match (frame_of(a), frame_of(b)) {
                    (Some(fa), Some(fb)) => fa.abs_diff(fb) <= 1,
                    _ => true, // a body without geometry never collides
                };
                if adjacent || target.ignores_pair(&self.bodies[a], &self.bodies[b]) {
                    skipped.insert((a, b));
                }
            }
        }
        skipped
    }

    /// `base_from_frame` of every chain frame at `q` (`dof + 1` poses).
    pub fn frames(&self, q: &[f64]) -> Vec<Pose> {
        let mut frames = Vec::with_capacity(self.dof() + 1);
        frames.push(Pose::identity());
        let mut links = self.chain.link_poses(q);
        links.pop();
        frames.extend(links);
        frames
    }

    /// The checked self-collision pairs that overlap (by more than the contact tolerance) at
    /// configuration `q`, with the depth (m): at a configuration the real robot rests in (its
    /// vendor's home pose) these are defects of the collision model, to be fixed in the URDF's
    /// primitives or the manifest's `[self_collision] ignore`.
    pub fn overlapping_pairs(&self, q: &[f64]) -> Vec<(String, String, f64)> {
        let frames = self.frames(q);
        let placed: Vec<Pose> = self
            .elements
            .iter()
            .map(|e| frames[e.frame] * e.frame_from_shape)
            .collect();
        let mut found: Vec<(String, String, f64)> = Vec::new();
        for (i, a) in self.elements.iter().enumerate() {
            for (j, b) in self.elements.iter().enumerate().skip(i + 1) {
                if !self.checks_pair(a.body, b.body) {
                    continue;
                }
                let d = signed_distance(
                    &placed[i],
                    &a.element.geometry,
                    &placed[j],
                    &b.element.geometry,
                )
                .unwrap_or(f64::INFINITY);
                if d < -CONTACT_TOLERANCE {
                    let (na, nb) = (self.bodies[a.body].clone(), self.bodies[b.body].clone());
                    match found.iter_mut().find(|f| f.0 == na && f.1 == nb) {
                        Some(f) => f.2 = f.2.max(-d),
                        None => found.push((na, nb, -d)),
                    }
                }
            }
        }
        found
    }

    pub fn body_of(&self, element: &RobotElement) -> Body {
        Body::Link(self.bodies[element.body].clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lever bound the check relies on: for any configuration and any small joint motion,
    /// every element's origin moves at most `Σ_j levers_j |Δq_j|` (which also covers its points,
    /// since each lever includes the element's radius).
    #[test]
    fn levers_bound_how_far_every_element_moves() {
        for name in ["fetch", "nextage"] {
            let target = Target::bundled(name).unwrap().unwrap();
            let model = RobotModel::new(&target).unwrap();
            let mut state = 0x2545_f491_4f6c_dd1du64;
            let mut uniform = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            for _ in 0..200 {
                let q: Vec<f64> = target
                    .chain
                    .joints
                    .iter()
                    .map(|j| {
                        let (lo, hi) = if j.is_limited() {
                            (j.lower, j.upper)
                        } else {
                            (-3.1, 3.1)
                        };
                        lo + (hi - lo) * uniform()
                    })
                    .collect();
                let dq: Vec<f64> = (0..q.len()).map(|_| 0.02 * (uniform() - 0.5)).collect();
                let moved: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
                let (f0, f1) = (model.frames(&q), model.frames(&moved));
                for e in &model.elements {
                    let a = (f0[e.frame] * e.frame_from_shape).translation.vector;
                    let b = (f1[e.frame] * e.frame_from_shape).translation.vector;
                    let bound: f64 = e.levers.iter().zip(&dq).map(|(l, d)| l * d.abs()).sum();
                    assert!(
                        (a - b).norm() <= bound + 1e-12,
                        "{name} {}: moved {} > bound {bound}",
                        model.bodies[e.body],
                        (a - b).norm()
                    );
                }
            }
        }
    }

    #[test]
    fn adjacent_and_disabled_pairs_are_not_checked() {
        let target = Target::bundled("fetch").unwrap().unwrap();
        let model = RobotModel::new(&target).unwrap();
        let index = |n: &str| model.body_index(n).unwrap();
        assert!(!model.checks_pair(index("upperarm_roll_link"), index("elbow_flex_link")));
        assert!(!model.checks_pair(index("wrist_flex_link"), model.hand()));
        assert!(model.checks_pair(index("base_link"), index("forearm_roll_link")));
        assert!(model.checks_pair(index("torso_lift_link"), model.hand()));
    }
}
