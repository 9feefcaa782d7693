//! Reading a URDF is a function `text -> Robot`: the one module that names `urdf_rs` (STYLE.md 13).
//! It converts the parsed XML into our own types at once, checks every number is finite, and
//! builds a [`Chain`] between two named links.
//!
//! Any user's URDF works: `package://pkg/rest` mesh paths resolve against a [`SearchPath`] the
//! way ROS finds packages ([`crate::package`]). Meshes are not read here: collision meshes are
//! kept as [`Shape::Mesh`] with the resolved path; loading a target turns them into convex
//! pieces ([`crate::meshes`]).
//!
//! Chain extraction walks from the tip up to the base through the unique parent joint of each
//! link. It fails, naming the file and the element, when a link is missing, a joint names a
//! link that does not exist, a link has two parent joints (the path branches: the links are not a
//! tree), the joints form a cycle, the tip is not below the base, or a movable joint of the
//! chain lacks the limits a planner needs.
//!
//! Convention: URDF `<collision name="capsule">` with a `<cylinder>` geometry is read as a
//! capsule whose segment is the cylinder's length (URDF 1.0 has no capsule element; plain URDF
//! tools still see a cylinder).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::chain::{Chain, ChainJoint, JointKind};
use crate::{Collision, Shape};
use lfoc_core::geometry::{self, Pose, Unit, Vec3};
use lfoc_core::world::{FileError, World};

pub use crate::package::SearchPath;

/// A robot description as read from a URDF file: links and joints in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    /// The file the text came from, for error messages.
    pub file: PathBuf,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    /// For each child link, the index of its parent joint.
    parent_joint: BTreeMap<String, usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub name: String,
    pub collisions: Vec<Collision>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Fixed,
    Revolute,
    Continuous,
    Prismatic,
    Floating,
    Planar,
    Spherical,
}

impl JointType {
    pub fn as_str(self) -> &'static str {
        match self {
            JointType::Fixed => "fixed",
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Spherical => "spherical",
        }
    }
}

/// A `<limit>` element: position limits (rad or m), velocity (rad/s or m/s), effort (N·m or N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limit {
    pub lower: f64,
    pub upper: f64,
    pub velocity: f64,
    pub effort: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointType,
    pub parent: String,
    pub child: String,
    /// The joint frame at q = 0 in the parent link frame (`<origin>`).
    pub parent_from_joint: Pose,
    /// Unit axis in the joint frame (URDF default x when absent).
    pub axis: Unit<Vec3>,
    /// `None` when the joint has no `<limit>` element.
    pub limit: Option<Limit>,
    /// The joint this one mimics, if any.
    pub mimic: Option<String>,
}

impl Joint {
    /// `parent_from_child` at joint value `q` (ignored for fixed joints).
    pub fn parent_from_child(&self, q: f64) -> Pose {
        match self.kind {
            JointType::Prismatic => {
                self.parent_from_joint
                    * geometry::pose(self.axis.into_inner() * q, geometry::Quat::identity())
            }
            JointType::Revolute | JointType::Continuous => {
                self.parent_from_joint
                    * geometry::pose(
                        Vec3::zeros(),
                        geometry::Quat::from_axis_angle(&self.axis, q),
                    )
            }
            _ => self.parent_from_joint,
        }
    }

    pub fn is_movable(&self) -> bool {
        self.kind != JointType::Fixed
    }
}

/// A link placed relative to a chain frame: frame 0 is the chain's base link, frame `k ≥ 1` the
/// child link of the chain's `k`-th movable joint (see [`Chain::link_poses`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub link: String,
    pub frame: usize,
    pub frame_from_link: Pose,
    pub collisions: Vec<Collision>,
}

/// Why a URDF could not be read or a chain not built. Every variant names the file and the
/// element; the text says how to fix it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UrdfError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: not a valid URDF: {reason}")]
    Malformed { file: PathBuf, reason: String },
    #[error("{file}: {element}: {what} is {value}, not a finite number")]
    NonFinite {
        file: PathBuf,
        element: String,
        what: String,
        value: f64,
    },
    #[error("{file}: {element}: {what} is {value}; it must be positive")]
    NonPositive {
        file: PathBuf,
        element: String,
        what: String,
        value: f64,
    },
    #[error("{file}: two {kind} elements are named \"{name}\"; names must be unique")]
    Duplicate {
        file: PathBuf,
        kind: &'static str,
        name: String,
    },
    #[error("{file}: link \"{link}\" is not defined (links in the file: {known})")]
    MissingLink {
        file: PathBuf,
        link: String,
        known: String,
    },
    #[error("{file}: joint \"{joint}\": its {role} link \"{link}\" is not defined")]
    DanglingJoint {
        file: PathBuf,
        joint: String,
        role: &'static str,
        link: String,
    },
    #[error(
        "{file}: link \"{link}\" is the child of two joints, \"{first}\" and \"{second}\": the \
         path to it branches, so the links do not form a tree; remove one of the joints"
    )]
    Branching {
        file: PathBuf,
        link: String,
        first: String,
        second: String,
    },
    #[error("{file}: the joints form a cycle through link \"{link}\"; a URDF must be a tree")]
    Cycle { file: PathBuf, link: String },
    #[error(
        "{file}: no chain from \"{base}\" to \"{tip}\": walking up from \"{tip}\" reaches the root \
         \"{root}\" without passing \"{base}\"; choose a base that is an ancestor of the tip"
    )]
    NotConnected {
        file: PathBuf,
        base: String,
        tip: String,
        root: String,
    },
    #[error(
        "{file}: joint \"{joint}\" ({kind}) is in the chain but {why}; add \
         <limit lower=\"…\" upper=\"…\" effort=\"…\" velocity=\"…\"/>"
    )]
    MissingLimit {
        file: PathBuf,
        joint: String,
        kind: &'static str,
        why: String,
    },
    #[error("{file}: joint \"{joint}\" is {kind}; a serial chain supports revolute, continuous, prismatic and fixed joints")]
    Unsupported {
        file: PathBuf,
        joint: String,
        kind: &'static str,
    },
    #[error("{file}: joint \"{joint}\" mimics \"{mimicked}\"; a mimic joint cannot be part of the planned chain")]
    MimicInChain {
        file: PathBuf,
        joint: String,
        mimicked: String,
    },
    #[error("{file}: joint \"{joint}\": <axis> is the zero vector")]
    ZeroAxis { file: PathBuf, joint: String },
    #[error(
        "{file}: joint \"{joint}\" lies between the chain and link \"{link}\" and is movable; \
         give its value in the manifest's [held] table"
    )]
    NotHeld {
        file: PathBuf,
        joint: String,
        link: String,
    },
}

impl UrdfError {
    /// A stable short name of the error kind, for tests and JSON output.
    pub fn code(&self) -> &'static str {
        match self {
            UrdfError::File(_) => "file",
            UrdfError::Malformed { .. } => "malformed",
            UrdfError::NonFinite { .. } => "non-finite",
            UrdfError::NonPositive { .. } => "non-positive",
            UrdfError::Duplicate { .. } => "duplicate",
            UrdfError::MissingLink { .. } => "missing-link",
            UrdfError::DanglingJoint { .. } => "dangling-joint",
            UrdfError::Branching { .. } => "branching",
            UrdfError::Cycle { .. } => "cycle",
            UrdfError::NotConnected { .. } => "not-connected",
            UrdfError::MissingLimit { .. } => "missing-limit",
            UrdfError::Unsupported { .. } => "unsupported-joint",
            UrdfError::MimicInChain { .. } => "mimic-in-chain",
            UrdfError::ZeroAxis { .. } => "zero-axis",
            UrdfError::NotHeld { .. } => "not-held",
        }
    }
}

/// Read and parse a URDF file through `world`.
pub fn load(world: &dyn World, path: &Path, search: &SearchPath) -> Result<Robot, UrdfError> {
    let text = world.read(path)?;
    parse(&text, path, world, search)
}

/// Parse URDF text; `file` names it in errors and anchors relative mesh paths.
/// The deepest element nesting read (`robot` › `link` › `visual` › `geometry` › `mesh` is 5).
pub const MAX_XML_DEPTH: usize = 64;

/// The line (1-based) where the element nesting first passes [`MAX_XML_DEPTH`], and that depth;
/// one byte scan that skips comments, declarations, processing instructions and quoted values.
fn too_deep(text: &str) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let (mut depth, mut i) = (0usize, 0usize);
    while let Some(k) = bytes[i..].iter().position(|&b| b == b'<') {
        i += k;
        let rest = &text[i..];
        let skip_to = |end: &str| rest.find(end).map_or(bytes.len(), |e| i + e + end.len());
        if rest.starts_with("<!--") {
            i = skip_to("-->");
        } else if rest.starts_with("<![CDATA[") {
            i = skip_to("]]>");
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            i = skip_to(">");
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            i = skip_to(">");
        } else {
            // A start tag: find its end outside quoted attribute values.
            let mut quote = None;
            let mut j = i + 1;
            while j < bytes.len() {
                match (quote, bytes[j]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[j]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                j += 1;
            }
            if j >= bytes.len() || bytes[j - 1] != b'/' {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    let line = 1 + bytes[..i].iter().filter(|&&b| b == b'\n').count();
                    return Some((line, depth));
                }
            }
            i = (j + 1).min(bytes.len());
        }
    }
    None
}

pub fn parse(
    text: &str,
    file: &Path,
    world: &dyn World,
    search: &SearchPath,
) -> Result<Robot, UrdfError> {
    if let Some((line, depth)) = too_deep(text) {
        // The XML reader recurses per element: 50,000 nested `<link>` overflowed its stack.
        return Err(UrdfError::Malformed {
            file: file.to_owned(),
            reason: format!(
                "elements are nested {depth} deep at line {line}; a URDF needs about 6 levels \
                 and lfoc reads at most {MAX_XML_DEPTH}"
            ),
        });
    }
    let parsed = urdf_rs::read_from_string(text).map_err(|e| UrdfError::Malformed {
        file: file.to_owned(),
        reason: e.to_string(),
    })?;
    let ctx = Ctx {
        file,
        world,
        search,
    };
    let mut links = Vec::with_capacity(parsed.links.len());
    for link in &parsed.links {
        if links.iter().any(|l: &Link| l.name == link.name) {
            return Err(UrdfError::Duplicate {
                file: file.to_owned(),
                kind: "link",
                name: link.name.clone(),
            });
        }
        links.push(ctx.link(link)?);
    }
    if links.is_empty() {
        return Err(UrdfError::Malformed {
            file: file.to_owned(),
            reason: "the robot has no <link>".into(),
        });
    }
    let mut joints: Vec<Joint> = Vec::with_capacity(parsed.joints.len());
    let mut parent_joint = BTreeMap::new();
    for joint in &parsed.joints {
        if joints.iter().any(|j| j.name == joint.name) {
            return Err(UrdfError::Duplicate {
                file: file.to_owned(),
                kind: "joint",
                name: joint.name.clone(),
            });
        }
        let ours = ctx.joint(joint)?;
        for (role, link) in [("parent", &ours.parent), ("child", &ours.child)] {
            if !links.iter().any(|l| &l.name == link) {
                return Err(UrdfError::DanglingJoint {
                    file: file.to_owned(),
                    joint: ours.name.clone(),
                    role,
                    link: link.clone(),
                });
            }
        }
        if let Some(&first) = parent_joint.get(&ours.child) {
            let first: &Joint = &joints[first];
            return Err(UrdfError::Branching {
                file: file.to_owned(),
                link: ours.child.clone(),
                first: first.name.clone(),
                second: ours.name.clone(),
            });
        }
        parent_joint.insert(ours.child.clone(), joints.len());
        joints.push(ours);
    }
    Ok(Robot {
        name: parsed.name,
        file: file.to_owned(),
        links,
        joints,
        parent_joint,
    })
}

struct Ctx<'a> {
    file: &'a Path,
    world: &'a dyn World,
    search: &'a SearchPath,
}

impl Ctx<'_> {
    fn finite(&self, element: &str, what: &str, values: &[f64]) -> Result<(), UrdfError> {
        match values.iter().find(|v| !v.is_finite()) {
            Some(&value) => Err(UrdfError::NonFinite {
                file: self.file.to_owned(),
                element: element.to_owned(),
                what: what.to_owned(),
                value,
            }),
            None => Ok(()),
        }
    }

    fn positive(&self, element: &str, what: &str, values: &[f64]) -> Result<(), UrdfError> {
        self.finite(element, what, values)?;
        match values.iter().find(|v| **v <= 0.0) {
            Some(&value) => Err(UrdfError::NonPositive {
                file: self.file.to_owned(),
                element: element.to_owned(),
                what: what.to_owned(),
                value,
            }),
            None => Ok(()),
        }
    }

    fn origin(&self, element: &str, origin: &urdf_rs::Pose) -> Result<Pose, UrdfError> {
        self.finite(element, "<origin xyz>", &origin.xyz.0)?;
        self.finite(element, "<origin rpy>", &origin.rpy.0)?;
        let [x, y, z] = origin.xyz.0;
        let [r, p, yaw] = origin.rpy.0;
        Ok(geometry::pose(Vec3::new(x, y, z), geometry::rpy(r, p, yaw)))
    }

    fn link(&self, link: &urdf_rs::Link) -> Result<Link, UrdfError> {
        let mut collisions = Vec::with_capacity(link.collision.len());
        for (i, c) in link.collision.iter().enumerate() {
            let element = format!("link \"{}\" <collision> {}", link.name, i + 1);
            let body_from_shape = self.origin(&element, &c.origin)?;
            let capsule_hint = c.name.as_deref() == Some("capsule");
            let shape = match &c.geometry {
                urdf_rs::Geometry::Box { size } => {
                    self.positive(&element, "<box size>", &size.0)?;
                    Shape::Box { size: size.0 }
                }
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    self.positive(&element, "<cylinder radius length>", &[*radius, *length])?;
                    if capsule_hint {
                        Shape::Capsule {
                            radius: *radius,
                            length: *length,
                        }
                    } else {
                        Shape::Cylinder {
                            radius: *radius,
                            length: *length,
                        }
                    }
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    self.positive(&element, "<capsule radius length>", &[*radius, *length])?;
                    Shape::Capsule {
                        radius: *radius,
                        length: *length,
                    }
                }
                urdf_rs::Geometry::Sphere { radius } => {
                    self.positive(&element, "<sphere radius>", &[*radius])?;
                    Shape::Sphere { radius: *radius }
                }
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
                    self.finite(&element, "<mesh scale>", &scale)?;
                    Shape::Mesh {
                        uri: filename.clone(),
                        path: crate::package::resolve(self.world, self.search, self.file, filename)
                            .path,
                        scale,
                    }
                }
            };
            collisions.push(Collision {
                body_from_shape,
                shape,
            });
        }
        Ok(Link {
            name: link.name.clone(),
            collisions,
        })
    }

    fn joint(&self, joint: &urdf_rs::Joint) -> Result<Joint, UrdfError> {
        let element = format!("joint \"{}\"", joint.name);
        let kind = match joint.joint_type {
            urdf_rs::JointType::Fixed => JointType::Fixed,
            urdf_rs::JointType::Revolute => JointType::Revolute,
            urdf_rs::JointType::Continuous => JointType::Continuous,
            urdf_rs::JointType::Prismatic => JointType::Prismatic,
            urdf_rs::JointType::Floating => JointType::Floating,
            urdf_rs::JointType::Planar => JointType::Planar,
            urdf_rs::JointType::Spherical => JointType::Spherical,
        };
        let parent_from_joint = self.origin(&element, &joint.origin)?;
        self.finite(&element, "<axis xyz>", &joint.axis.xyz.0)?;
        let [ax, ay, az] = joint.axis.xyz.0;
        let axis = Vec3::new(ax, ay, az);
        let axis = if kind == JointType::Fixed {
            Unit::try_new(axis, 1e-12).unwrap_or_else(Vec3::x_axis)
        } else {
            Unit::try_new(axis, 1e-12).ok_or_else(|| UrdfError::ZeroAxis {
                file: self.file.to_owned(),
                joint: joint.name.clone(),
            })?
        };
        let l = &joint.limit;
        self.finite(
            &element,
            "<limit lower upper effort velocity>",
            &[l.lower, l.upper, l.effort, l.velocity],
        )?;
        // urdf-rs fills an absent <limit> with zeros; a present one must carry a velocity.
        let absent = l.lower == 0.0 && l.upper == 0.0 && l.effort == 0.0 && l.velocity == 0.0;
        let limit = (!absent).then_some(Limit {
            lower: l.lower,
            upper: l.upper,
            velocity: l.velocity,
            effort: l.effort,
        });
        Ok(Joint {
            name: joint.name.clone(),
            kind,
            parent: joint.parent.link.clone(),
            child: joint.child.link.clone(),
            parent_from_joint,
            axis,
            limit,
            mimic: joint.mimic.as_ref().map(|m| m.joint.clone()),
        })
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_past_comments_quotes_and_empty_elements() {
        let ok = "<?xml version=\"1.0\"?>\n<!-- <a><a> -->\n<robot name=\"r>\"><link name=\"a\"><visual/></link></robot>";
        assert_eq!(too_deep(ok), None);
        let deep = format!(
            "<robot>\n{}{}</robot>",
            "<link>".repeat(50_000),
            "</link>".repeat(50_000)
        );
        assert_eq!(too_deep(&deep), Some((2, MAX_XML_DEPTH + 1)));
        let flat = format!(
            "<robot>{}</robot>",
            "<link name=\"x\"></link>".repeat(10_000)
        );
        assert_eq!(too_deep(&flat), None);
    }
}
