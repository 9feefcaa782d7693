//! Lookups on a read robot and the extraction of a [`Chain`] between two links.

use std::collections::BTreeMap;

use super::{Body, Joint, JointType, Link, Robot, UrdfError};
use crate::chain::{Chain, ChainJoint, JointKind};
use lfoc_core::geometry::Pose;

impl Robot {
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }

    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    fn require_link(&self, name: &str) -> Result<&Link, UrdfError> {
        self.link(name).ok_or_else(|| UrdfError::MissingLink {
            file: self.file.clone(),
            link: name.to_owned(),
            known: self
                .links
                .iter()
                .map(|l| l.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
    }

    /// The joints from `link` up to the root, nearest first, and the root link's name.
    fn path_to_root<'a>(&'a self, link: &'a str) -> Result<(Vec<usize>, &'a str), UrdfError> {
        let mut path = Vec::new();
        let mut current = link;
        while let Some(&j) = self.parent_joint.get(current) {
            if path.len() > self.joints.len() {
                return Err(UrdfError::Cycle {
                    file: self.file.clone(),
                    link: link.to_owned(),
                });
            }
            path.push(j);
            current = &self.joints[j].parent;
        }
        Ok((path, current))
    }

    /// The joints from `base` down to `tip`, in order.
    fn path_between(&self, base: &str, tip: &str) -> Result<Vec<usize>, UrdfError> {
        self.require_link(base)?;
        self.require_link(tip)?;
        let mut path = Vec::new();
        let mut current = tip;
        while current != base {
            match self.parent_joint.get(current) {
                Some(&j) if path.len() <= self.joints.len() => {
                    path.push(j);
                    current = &self.joints[j].parent;
                }
                Some(_) => {
                    return Err(UrdfError::Cycle {
                        file: self.file.clone(),
                        link: tip.to_owned(),
                    })
                }
                None => {
                    return Err(UrdfError::NotConnected {
                        file: self.file.clone(),
                        base: base.to_owned(),
                        tip: tip.to_owned(),
                        root: current.to_owned(),
                    })
                }
            }
        }
        path.reverse();
        Ok(path)
    }

    /// The serial chain from `base` to `tip`, fixed joints folded into the next movable joint.
    pub fn chain(&self, base: &str, tip: &str) -> Result<Chain, UrdfError> {
        let mut joints = Vec::new();
        let mut pending = Pose::identity();
        for j in self.path_between(base, tip)? {
            let joint = &self.joints[j];
            let kind = match joint.kind {
                JointType::Fixed => {
                    pending *= joint.parent_from_joint;
                    continue;
                }
                JointType::Revolute => JointKind::Revolute,
                JointType::Continuous => JointKind::Continuous,
                JointType::Prismatic => JointKind::Prismatic,
                other => {
                    return Err(UrdfError::Unsupported {
                        file: self.file.clone(),
                        joint: joint.name.clone(),
                        kind: other.as_str(),
                    })
                }
            };
            if let Some(mimicked) = &joint.mimic {
                return Err(UrdfError::MimicInChain {
                    file: self.file.clone(),
                    joint: joint.name.clone(),
                    mimicked: mimicked.clone(),
                });
            }
            let (lower, upper, velocity) = self.chain_limits(joint, kind)?;
            joints.push(ChainJoint {
                name: joint.name.clone(),
                kind,
                parent_from_origin: pending * joint.parent_from_joint,
                axis: joint.axis,
                lower,
                upper,
                velocity,
            });
            pending = Pose::identity();
        }
        Ok(Chain {
            base_link: base.to_owned(),
            tip_link: tip.to_owned(),
            joints,
            last_from_tip: pending,
        })
    }

    fn chain_limits(&self, joint: &Joint, kind: JointKind) -> Result<(f64, f64, f64), UrdfError> {
        let missing = |why: String| UrdfError::MissingLimit {
            file: self.file.clone(),
            joint: joint.name.clone(),
            kind: joint.kind.as_str(),
            why,
        };
        let limit = joint
            .limit
            .ok_or_else(|| missing("has no <limit>".into()))?;
        if limit.velocity <= 0.0 {
            return Err(missing(format!(
                "its velocity limit is {} (a planner needs a positive one)",
                limit.velocity
            )));
        }
        if kind == JointKind::Continuous {
            return Ok((f64::NEG_INFINITY, f64::INFINITY, limit.velocity));
        }
        if limit.lower >= limit.upper {
            return Err(missing(format!(
                "its position range lower = {} … upper = {} is empty",
                limit.lower, limit.upper
            )));
        }
        Ok((limit.lower, limit.upper, limit.velocity))
    }

    /// Every link connected to the chain `base → tip`, placed on the chain frame it moves with.
    /// Movable joints off the chain take their value from `held`.
    pub fn bodies(
        &self,
        base: &str,
        tip: &str,
        held: &BTreeMap<String, f64>,
    ) -> Result<Vec<Body>, UrdfError> {
        // Chain-path links and their frames: base is frame 0, each movable joint opens a frame.
        let mut on_chain: BTreeMap<&str, (usize, Pose)> = BTreeMap::new();
        on_chain.insert(base, (0, Pose::identity()));
        let (mut frame, mut frame_from_link) = (0, Pose::identity());
        for j in self.path_between(base, tip)? {
            let joint = &self.joints[j];
            if joint.is_movable() {
                frame += 1;
                frame_from_link = Pose::identity();
            } else {
                frame_from_link *= joint.parent_from_joint;
            }
            on_chain.insert(&joint.child, (frame, frame_from_link));
        }
        let (_, base_root) = self.path_to_root(base)?;
        let mut bodies = Vec::with_capacity(self.links.len());
        for link in &self.links {
            let (path, root) = self.path_to_root(&link.name)?;
            if root != base_root {
                continue; // A separate tree: nothing places it relative to the robot.
            }
            // The nearest joint (walking up) whose parent lies on the chain anchors the link.
            let anchor = path
                .iter()
                .position(|&j| on_chain.contains_key(self.joints[j].parent.as_str()));
            let placed = if let Some(&on) = on_chain.get(link.name.as_str()) {
                on
            } else if let Some(k) = anchor {
                let (frame, frame_from_anchor) = on_chain[self.joints[path[k]].parent.as_str()];
                (
                    frame,
                    frame_from_anchor * self.held_pose(&path[..=k], &link.name, held)?,
                )
            } else {
                // Above or beside the base: go up to the root and back down to the base.
                let (base_path, _) = self.path_to_root(base)?;
                let root_from_base = self.held_pose(&base_path, &link.name, held)?;
                let root_from_link = self.held_pose(&path, &link.name, held)?;
                (0, root_from_base.inverse() * root_from_link)
            };
            bodies.push(Body {
                link: link.name.clone(),
                frame: placed.0,
                frame_from_link: placed.1,
                collisions: link.collisions.clone(),
            });
        }
        Ok(bodies)
    }

    /// Pose of the lower end of `path` (joints nearest-first, as from `path_to_root`) in the
    /// parent of its last joint, with movable joints at their held values.
    fn held_pose(
        &self,
        path: &[usize],
        link: &str,
        held: &BTreeMap<String, f64>,
    ) -> Result<Pose, UrdfError> {
        let mut upper_from_lower = Pose::identity();
        for &j in path.iter().rev() {
            let joint = &self.joints[j];
            let q = match joint.kind {
                JointType::Fixed => 0.0,
                JointType::Revolute | JointType::Continuous | JointType::Prismatic => {
                    *held.get(&joint.name).ok_or_else(|| UrdfError::NotHeld {
                        file: self.file.clone(),
                        joint: joint.name.clone(),
                        link: link.to_owned(),
                    })?
                }
                other => {
                    return Err(UrdfError::Unsupported {
                        file: self.file.clone(),
                        joint: joint.name.clone(),
                        kind: other.as_str(),
                    })
                }
            };
            upper_from_lower *= joint.parent_from_child(q);
        }
        Ok(upper_from_lower)
    }
}
