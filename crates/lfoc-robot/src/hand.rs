//! Hands as data: a hand file (`stdlib/hands/<name>.toml`) is parsed into a [`Hand`]: finger
//! joints and limits, couplings between them, named fixed frames ending in the tool frame,
//! postures per grasp type, the joints that sense contact, and primitive collision shapes.
//!
//! Frame convention, shared by every hand: `mount` is the frame bolted to the arm's flange. The
//! tool frame is the grasp centre, +z the approach direction out of the palm, +x the axis of an
//! enveloped cylinder, +y = z × x. The robot manifest places `mount` on the arm's tip link; the
//! skill library plans in the tool frame only, which is what makes hands swappable.
//!
//! Loading checks what a planner relies on: every posture names every joint, within limits and
//! satisfying every coupling; frames form a chain from `mount`; numbers are finite.
//!
//! Finger kinematics (`[[link]]`, `links.rs`): each finger link hangs on a fixed frame or an
//! earlier link and moves with one finger joint, so that the shapes on it (`[[collision]]` with
//! `frame` = the link) follow the posture; the fixed shapes (`frame` = `mount` or a `[[frame]]`)
//! do not move.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::Collision;
use lfoc_core::geometry::Pose;

/// The hands shipped with lfoc, embedded so the binary works anywhere.
pub const BUNDLED: &[(&str, &str)] = &[
    (
        "shadow_lite",
        include_str!("../../../stdlib/hands/shadow_lite.toml"),
    ),
    (
        "parallel_gripper",
        include_str!("../../../stdlib/hands/parallel_gripper.toml"),
    ),
];

/// The three grasp types of the skill library (DESIGN.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum GraspType {
    /// Enveloping power grasp.
    Passive,
    /// Fingertip precision grasp.
    Active,
    /// Hook or platform.
    Lazy,
}

impl GraspType {
    pub const ALL: [GraspType; 3] = [GraspType::Passive, GraspType::Active, GraspType::Lazy];

    pub fn as_str(self) -> &'static str {
        match self {
            GraspType::Passive => "passive",
            GraspType::Active => "active",
            GraspType::Lazy => "lazy",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FingerJointKind {
    Revolute,
    Prismatic,
}

/// One finger joint: limits (rad or m), velocity (rad/s or m/s), effort (N·m or N).
#[derive(Clone, Debug, PartialEq)]
pub struct FingerJoint {
    pub name: String,
    pub kind: FingerJointKind,
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
    pub senses_contact: bool,
}

/// A constraint between two finger joints (indices into [`Hand::joints`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Coupling {
    /// `q[joint] >= q[other]` (Shadow: J2 ≥ J1).
    AtLeast { joint: usize, other: usize },
    /// `q[joint] = multiplier · q[other] + offset`.
    Mimic {
        joint: usize,
        other: usize,
        multiplier: f64,
        offset: f64,
    },
}

/// A named fixed frame of the hand, placed in the mount frame.
#[derive(Clone, Debug, PartialEq)]
pub struct HandFrame {
    pub name: String,
    pub mount_from_frame: Pose,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Hand {
    pub name: String,
    pub description: String,
    /// The hand's own name for its mount frame (e.g. Shadow's `rh_forearm`).
    pub mount_frame: String,
    pub frames: Vec<HandFrame>,
    /// The grasp centre in the mount frame (see the module doc for the axis convention).
    pub mount_from_tool: Pose,
    pub joints: Vec<FingerJoint>,
    pub couplings: Vec<Coupling>,
    /// Posture name → one value per joint, in [`Hand::joints`] order.
    pub postures: BTreeMap<String, Vec<f64>>,
    /// Grasp type → posture name.
    pub grasps: BTreeMap<GraspType, String>,
    /// Collision shapes placed in the mount frame (the palm, the housing: what the finger
    /// joints do not move).
    pub collisions: Vec<Collision>,
    /// The finger links with their shapes, parent first ([`HandLink`]); empty for a hand file
    /// without `[[link]]`s, whose fingers are then among the fixed shapes.
    pub links: Vec<HandLink>,
}

/// Why a hand file was rejected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct HandError {
    pub file: PathBuf,
    pub reason: String,
}

impl Hand {
    /// A bundled hand by name, or `None` when lfoc ships no such hand.
    pub fn bundled(name: &str) -> Option<Result<Hand, HandError>> {
        BUNDLED
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| Hand::parse(text, Path::new(&format!("stdlib/hands/{n}.toml"))))
    }

    pub fn parse(text: &str, file: &Path) -> Result<Hand, HandError> {
        let err = |reason: String| HandError {
            file: file.to_owned(),
            reason,
        };
        let raw: HandFile = toml::from_str(text).map_err(|e| err(e.to_string()))?;
        raw.build().map_err(err)
    }

    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    pub fn posture(&self, name: &str) -> Option<&[f64]> {
        self.postures.get(name).map(Vec::as_slice)
    }

    pub fn open_posture(&self) -> &[f64] {
        &self.postures["open"]
    }

    /// The posture a grasp of this type closes to.
    pub fn grasp_posture(&self, grasp: GraspType) -> &[f64] {
        &self.postures[&self.grasps[&grasp]]
    }

    /// The joints whose effort signals contact (for guarded motions).
    pub fn contact_joints(&self) -> Vec<&str> {
        self.joints
            .iter()
            .filter(|j| j.senses_contact)
            .map(|j| j.name.as_str())
            .collect()
    }

    /// The pose of a named frame (`"mount"`, `"tool"` or one of [`Hand::frames`]) in the mount frame.
    pub fn mount_from(&self, frame: &str) -> Option<Pose> {
        match frame {
            "mount" => Some(Pose::identity()),
            "tool" => Some(self.mount_from_tool),
            _ => self
                .frames
                .iter()
                .find(|f| f.name == frame)
                .map(|f| f.mount_from_frame),
        }
    }

    /// Check a hand configuration: one finite value per joint, within limits, every coupling met
    /// (to `tolerance`). The error says which joint and by how much.
    pub fn check_configuration(&self, q: &[f64], tolerance: f64) -> Result<(), String> {
        if q.len() != self.joints.len() {
            return Err(format!(
                "{} values for {} finger joints",
                q.len(),
                self.joints.len()
            ));
        }
        for (j, &v) in self.joints.iter().zip(q) {
            if !v.is_finite() || v < j.lower - tolerance || v > j.upper + tolerance {
                return Err(format!(
                    "{} = {v} is outside {} … {}",
                    j.name, j.lower, j.upper
                ));
            }
        }
        for c in &self.couplings {
            match *c {
                Coupling::AtLeast { joint, other } if q[joint] < q[other] - tolerance => {
                    return Err(format!(
                        "{} = {} is below {} = {}; the coupling needs {0} ≥ {2}",
                        self.joints[joint].name, q[joint], self.joints[other].name, q[other]
                    ));
                }
                Coupling::Mimic {
                    joint,
                    other,
                    multiplier,
                    offset,
                } if (q[joint] - (multiplier * q[other] + offset)).abs() > tolerance => {
                    return Err(format!(
                        "{} = {} but mimics {} = {} (× {multiplier} + {offset})",
                        self.joints[joint].name, q[joint], self.joints[other].name, q[other]
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

mod file;
mod links;

pub(crate) use file::pose_of;
use file::HandFile;
pub use links::{HandLink, LinkParent};
