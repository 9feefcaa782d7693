//! The hand file format (serde), converted to [`Hand`] by `HandFile::build`, with the checks
//! the module doc of `hand` lists.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::{
    Coupling, FingerJoint, FingerJointKind, GraspType, Hand, HandFrame, HandLink, LinkParent,
};
use crate::{Collision, Shape};
use lfoc_core::geometry::{self, Pose, Vec3};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HandFile {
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
    link: Vec<LinkFile>,
    #[serde(default)]
    collision: Vec<ShapeFile>,
}

/// A finger link (`links.rs`): its parent (`mount`, a `[[frame]]` or an earlier `[[link]]`),
/// its origin there, and the finger joint that moves it about or along `axis` (none: fixed).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkFile {
    name: String,
    parent: String,
    joint: Option<String>,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: Option<[f64; 3]>,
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
    pub(super) fn build(self) -> Result<Hand, String> {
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
            links: Vec::new(),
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
        HandFile::links(&self.link, &mut hand)?;
        for s in &self.collision {
            let c = s.to_collision()?;
            if let Some(link) = hand.links.iter_mut().find(|l| l.name == s.frame) {
                link.collisions.push(c);
                continue;
            }
            let mount_from_frame = hand.mount_from(&s.frame).ok_or_else(|| {
                format!(
                    "collision frame \"{}\" is not a frame or link of the hand",
                    s.frame
                )
            })?;
            hand.collisions.push(Collision {
                body_from_shape: mount_from_frame * c.body_from_shape,
                shape: c.shape,
            });
        }
        Ok(hand)
    }

    /// The `[[link]]`s, checked: unique names apart from the frames, parents defined first,
    /// known joints with a non-zero finite axis, no axis without a joint.
    fn links(links: &[LinkFile], hand: &mut Hand) -> Result<(), String> {
        for l in links {
            let taken = l.name == "mount"
                || l.name == "tool"
                || hand.frames.iter().any(|f| f.name == l.name)
                || hand.links.iter().any(|k| k.name == l.name);
            if taken {
                return Err(format!(
                    "link \"{}\" is defined twice, shares a frame's name or uses a reserved name",
                    l.name
                ));
            }
            let parent = match hand.links.iter().position(|k| k.name == l.parent) {
                Some(k) => LinkParent::Link(k),
                None => LinkParent::Frame(hand.mount_from(&l.parent).ok_or_else(|| {
                    format!(
                        "link \"{}\": parent \"{}\" is not \"mount\", a frame or an earlier link",
                        l.name, l.parent
                    )
                })?),
            };
            let origin = pose_of(&l.xyz, &l.rpy, &format!("link \"{}\"", l.name))?;
            let joint = match &l.joint {
                None => None,
                Some(j) => Some(
                    hand.joint_index(j)
                        .ok_or_else(|| format!("link \"{}\": no finger joint \"{j}\"", l.name))?,
                ),
            };
            let axis = match (joint, l.axis) {
                (None, None) => Vec3::z_axis(),
                (None, Some(_)) => {
                    return Err(format!(
                        "link \"{}\": an axis needs a joint (a fixed link has none)",
                        l.name
                    ))
                }
                (Some(_), None) => {
                    return Err(format!("link \"{}\": a moving link needs an axis", l.name))
                }
                (Some(_), Some(a)) => {
                    let v = Vec3::new(a[0], a[1], a[2]);
                    if !(v.iter().all(|x| x.is_finite()) && v.norm() > 1e-9) {
                        return Err(format!(
                            "link \"{}\": axis {a:?} must be a finite non-zero vector",
                            l.name
                        ));
                    }
                    nalgebra::Unit::new_normalize(v)
                }
            };
            hand.links.push(HandLink {
                name: l.name.clone(),
                parent,
                origin,
                joint,
                axis,
                collisions: Vec::new(),
            });
        }
        Ok(())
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
