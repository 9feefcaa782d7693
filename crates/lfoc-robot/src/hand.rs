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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::{Collision, Shape};
use lfoc_core::geometry::{self, Pose, Vec3};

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
    /// Collision shapes placed in the mount frame.
    pub collisions: Vec<Collision>,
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

// ---- The file format (serde), converted to the types above by `build`. ----

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HandFile {
    name: String,
    description: String,
    mount_frame: String,
    tool: String,
    #[serde(default)]
    frame: Vec<FrameFile>,
    joint: Vec<JointFile>,
    #[serde(default)]
    coupling: Vec<CouplingFile>,
    grasp: BTreeMap<String, String>,
    posture: BTreeMap<String, BTreeMap<String, f64>>,
    #[serde(default)]
    collision: Vec<ShapeFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameFile {
    name: String,
    parent: String,
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointFile {
    name: String,
    #[serde(default = "revolute")]
    kind: String,
    lower: f64,
    upper: f64,
    velocity: f64,
    effort: f64,
    #[serde(default)]
    senses_contact: bool,
}

fn revolute() -> String {
    "revolute".into()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CouplingFile {
    kind: String,
    joint: String,
    other: String,
    multiplier: Option<f64>,
    offset: Option<f64>,
}

/// A collision shape in a TOML file: a frame, a placement, and exactly one of the shape keys.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ShapeFile {
    pub frame: String,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    #[serde(rename = "box")]
    pub box_: Option<[f64; 3]>,
    /// `[radius, length]`.
    pub cylinder: Option<[f64; 2]>,
    /// `[radius, segment length]`.
    pub capsule: Option<[f64; 2]>,
    pub sphere: Option<f64>,
}

impl ShapeFile {
    /// The shape and its pose in `frame`.
    pub(crate) fn to_collision(&self) -> Result<Collision, String> {
        let mut shapes = Vec::new();
        if let Some(size) = self.box_ {
            shapes.push(("box", size.to_vec(), Shape::Box { size }));
        }
        if let Some([radius, length]) = self.cylinder {
            shapes.push((
                "cylinder",
                vec![radius, length],
                Shape::Cylinder { radius, length },
            ));
        }
        if let Some([radius, length]) = self.capsule {
            shapes.push((
                "capsule",
                vec![radius, length],
                Shape::Capsule { radius, length },
            ));
        }
        if let Some(radius) = self.sphere {
            shapes.push(("sphere", vec![radius], Shape::Sphere { radius }));
        }
        if shapes.len() != 1 {
            return Err(format!(
                "a collision entry in frame \"{}\" needs exactly one of box, cylinder, capsule, sphere (it has {})",
                self.frame,
                shapes.len()
            ));
        }
        let (kind, dims, shape) = shapes.pop().expect("one shape");
        if let Some(bad) = dims.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
            return Err(format!(
                "collision {kind} in frame \"{}\": dimension {bad} must be a positive number",
                self.frame
            ));
        }
        Ok(Collision {
            body_from_shape: pose_of(&self.xyz, &self.rpy, "collision placement")?,
            shape,
        })
    }
}

/// A pose from TOML `xyz` (m) and URDF-convention `rpy` (rad), rejecting non-finite numbers.
pub(crate) fn pose_of(xyz: &[f64; 3], rpy: &[f64; 3], what: &str) -> Result<Pose, String> {
    if let Some(bad) = xyz.iter().chain(rpy).find(|v| !v.is_finite()) {
        return Err(format!("{what}: {bad} is not a finite number"));
    }
    Ok(geometry::pose(
        Vec3::new(xyz[0], xyz[1], xyz[2]),
        geometry::rpy(rpy[0], rpy[1], rpy[2]),
    ))
}

impl HandFile {
    fn build(self) -> Result<Hand, String> {
        let mut frames: Vec<HandFrame> = Vec::new();
        for f in &self.frame {
            if f.name == "mount" || f.name == "tool" || frames.iter().any(|g| g.name == f.name) {
                return Err(format!(
                    "frame \"{}\" is defined twice or uses a reserved name",
                    f.name
                ));
            }
            let mount_from_parent = match f.parent.as_str() {
                "mount" => Pose::identity(),
                p => frames
                    .iter()
                    .find(|g| g.name == p)
                    .map(|g| g.mount_from_frame)
                    .ok_or_else(|| {
                        format!(
                            "frame \"{}\": parent \"{p}\" is not \"mount\" or an earlier frame",
                            f.name
                        )
                    })?,
            };
            let parent_from_frame = pose_of(&f.xyz, &f.rpy, &format!("frame \"{}\"", f.name))?;
            frames.push(HandFrame {
                name: f.name.clone(),
                mount_from_frame: mount_from_parent * parent_from_frame,
            });
        }
        let mount_from_tool = match self.tool.as_str() {
            "mount" => Pose::identity(),
            t => frames
                .iter()
                .find(|f| f.name == t)
                .map(|f| f.mount_from_frame)
                .ok_or_else(|| format!("tool = \"{t}\" names no [[frame]]"))?,
        };
        let joints = self.joints()?;
        let index = |name: &str| {
            joints
                .iter()
                .position(|j| j.name == name)
                .ok_or_else(|| format!("no finger joint \"{name}\""))
        };
        let mut couplings = Vec::new();
        for c in &self.coupling {
            let (joint, other) = (index(&c.joint)?, index(&c.other)?);
            couplings.push(match c.kind.as_str() {
                "at_least" => Coupling::AtLeast { joint, other },
                "mimic" => Coupling::Mimic {
                    joint,
                    other,
                    multiplier: c.multiplier.unwrap_or(1.0),
                    offset: c.offset.unwrap_or(0.0),
                },
                k => {
                    return Err(format!(
                        "coupling kind \"{k}\" is not \"at_least\" or \"mimic\""
                    ))
                }
            });
        }
        let mut hand = Hand {
            name: self.name,
            description: self.description,
            mount_frame: self.mount_frame,
            frames,
            mount_from_tool,
            joints,
            couplings,
            postures: BTreeMap::new(),
            grasps: BTreeMap::new(),
            collisions: Vec::new(),
        };
        for (name, values) in &self.posture {
            let mut q = vec![f64::NAN; hand.joints.len()];
            for (joint, &v) in values {
                q[hand.joint_index(joint).ok_or_else(|| {
                    format!("posture \"{name}\" names no finger joint \"{joint}\"")
                })?] = v;
            }
            if let Some(j) = q.iter().position(|v| v.is_nan()) {
                return Err(format!(
                    "posture \"{name}\" does not give {}",
                    hand.joints[j].name
                ));
            }
            hand.check_configuration(&q, 0.0)
                .map_err(|e| format!("posture \"{name}\": {e}"))?;
            hand.postures.insert(name.clone(), q);
        }
        if !hand.postures.contains_key("open") {
            return Err("the hand needs a posture named \"open\"".into());
        }
        for grasp in GraspType::ALL {
            let posture = self
                .grasp
                .get(grasp.as_str())
                .ok_or_else(|| format!("[grasp] has no {} posture", grasp.as_str()))?;
            if !hand.postures.contains_key(posture) {
                return Err(format!(
                    "[grasp] {} = \"{posture}\" names no [posture.{posture}]",
                    grasp.as_str()
                ));
            }
            hand.grasps.insert(grasp, posture.clone());
        }
        if let Some(extra) = self
            .grasp
            .keys()
            .find(|k| !GraspType::ALL.iter().any(|g| g.as_str() == k.as_str()))
        {
            return Err(format!(
                "[grasp] {extra}: grasp types are passive, active and lazy"
            ));
        }
        for s in &self.collision {
            let c = s.to_collision()?;
            let mount_from_frame = hand.mount_from(&s.frame).ok_or_else(|| {
                format!("collision frame \"{}\" is not a frame of the hand", s.frame)
            })?;
            hand.collisions.push(Collision {
                body_from_shape: mount_from_frame * c.body_from_shape,
                shape: c.shape,
            });
        }
        Ok(hand)
    }

    fn joints(&self) -> Result<Vec<FingerJoint>, String> {
        let mut joints: Vec<FingerJoint> = Vec::new();
        for j in &self.joint {
            if joints.iter().any(|k| k.name == j.name) {
                return Err(format!("finger joint \"{}\" is defined twice", j.name));
            }
            let kind = match j.kind.as_str() {
                "revolute" => FingerJointKind::Revolute,
                "prismatic" => FingerJointKind::Prismatic,
                k => {
                    return Err(format!(
                        "finger joint \"{}\": kind \"{k}\" is not revolute or prismatic",
                        j.name
                    ))
                }
            };
            let numbers = [j.lower, j.upper, j.velocity, j.effort];
            if numbers.iter().any(|v| !v.is_finite())
                || j.lower > j.upper
                || j.velocity <= 0.0
                || j.effort <= 0.0
            {
                return Err(format!(
                    "finger joint \"{}\": needs finite lower ≤ upper and positive velocity and effort (got {} … {}, {}, {})",
                    j.name, j.lower, j.upper, j.velocity, j.effort
                ));
            }
            joints.push(FingerJoint {
                name: j.name.clone(),
                kind,
                lower: j.lower,
                upper: j.upper,
                velocity: j.velocity,
                effort: j.effort,
                senses_contact: j.senses_contact,
            });
        }
        if joints.is_empty() {
            return Err("the hand has no [[joint]]".into());
        }
        Ok(joints)
    }
}
