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

use crate::Collision;
use lfoc_core::geometry::{self, Pose, Unit, Vec3};
use lfoc_core::world::World;

mod chain;
mod error;
mod read;

pub use crate::package::SearchPath;
pub use error::UrdfError;
use read::Ctx;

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
