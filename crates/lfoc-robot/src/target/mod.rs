//! A [`Target`] is what the lowering stage plans for: a chain with its limits, where the robot
//! stands in the world, the hand on its tip and where the hand's tool frame is, body roles, the
//! Labanotation rule, and collision bodies. It is assembled from a URDF plus a manifest
//! (`robots/<name>/`), checked against each other, and nothing else in the compiler names a robot.
//!
//! Frames: `base` is the chain's base link, `tip` its last link (the flange), `mount` the hand's
//! mount frame (`tip_from_mount` from the manifest), `tool` the hand's grasp centre
//! (`mount_from_tool` from the hand file), `world` the task's frame (`world_from_base` from the
//! manifest's placement).
//!
//! The bundled robots are embedded with `include_str!`, so the binary works anywhere; a user's
//! robot is a directory with a `manifest.toml`, read through `World`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::chain::Chain;
use crate::hand::{Hand, HandError};
use crate::laban::{self, ArmModel, LabanError, LabanRanges, LabanRule};
use crate::manifest::{ArmSide, Manifest, PoseSpec};
use crate::meshes::{self, LoadOptions, MeshError, MeshReport};
use crate::urdf::{self, Body, SearchPath, UrdfError};
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Pose;

mod assemble;
use crate::Shape;
use assemble::{home, limits, load_hand, pose, roles};
use lfoc_core::world::{FileError, MemoryWorld, World};

/// The robots shipped with lfoc: (name, manifest text, URDF text).
pub const BUNDLED: &[(&str, &str, &str)] = &[
    (
        "fetch",
        include_str!("../../../../robots/fetch/manifest.toml"),
        include_str!("../../../../robots/fetch/fetch.urdf"),
    ),
    (
        "nextage",
        include_str!("../../../../robots/nextage/manifest.toml"),
        include_str!("../../../../robots/nextage/nextage.urdf"),
    ),
];

/// Indices into the chain's joints, per role. A joint may serve more than one role.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BodyRoles {
    /// Place the arm (Fetch's torso lift): driven by the task goal.
    pub positional: Vec<usize>,
    /// Follow the demonstrated arm directions (shoulder, elbow).
    pub configurational: Vec<usize>,
    /// Meet the hand orientation (wrist).
    pub orientational: Vec<usize>,
}

/// A collision shape placed in the robot's base frame at some configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedShape<'a> {
    /// The link name, or `"hand"` for the mounted hand.
    pub body: &'a str,
    pub base_from_shape: Pose,
    pub shape: &'a Shape,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    pub name: String,
    pub description: String,
    /// Where the manifest came from (`robots/<name>/manifest.toml` for bundled robots).
    pub manifest_path: PathBuf,
    pub chain: Chain,
    /// Which arm the chain is (`[chain] arm`): which hands of a program it performs.
    pub arm_side: ArmSide,
    /// Planner limits per chain joint (rad/s, m/s; rad/s², m/s²).
    pub velocity: Vec<f64>,
    pub acceleration: Vec<f64>,
    pub world_from_base: Pose,
    /// Where `lfoc place` may move the base (`[placement_search]`, offsets from
    /// `world_from_base`).
    pub placement_search: PlacementRange,
    pub hand: Hand,
    pub tip_from_mount: Pose,
    pub roles: BodyRoles,
    pub laban_rule: LabanRule,
    pub arm: ArmModel,
    /// Every link of the URDF connected to the chain, placed on a chain frame.
    pub bodies: Vec<Body>,
    /// Link pairs excluded from self-collision checks, each sorted.
    pub ignored_pairs: BTreeSet<(String, String)>,
    /// The manifest's `[home]` configuration in chain joint order, if it has one: where the
    /// robot stands before a program starts.
    pub home: Option<Vec<f64>>,
    /// What became of each collision mesh of the URDF (empty for primitives only).
    pub meshes: Vec<MeshReport>,
}

/// The box of base placements `lfoc place` searches: offsets from the target's
/// `world_from_base`, each `(lo, hi)` with `lo ≤ hi` (m along world x, y, z; rad about world z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacementRange {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub z: (f64, f64),
    pub yaw: (f64, f64),
}

impl PlacementRange {
    /// The box when the manifest says nothing: 0.3 m either way in x and y, 45° either way in
    /// yaw, the height fixed.
    pub const DEFAULT: PlacementRange = PlacementRange {
        x: (-0.3, 0.3),
        y: (-0.3, 0.3),
        z: (0.0, 0.0),
        yaw: (-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4),
    };

    /// Largest offset (m) and turn (rad) a manifest may give: beyond them the robot stands in
    /// another room, not beside the same table.
    pub const MAX_OFFSET: f64 = 2.0;

    fn from_manifest(spec: &crate::manifest::PlacementSearch) -> Result<Self, String> {
        let d = PlacementRange::DEFAULT;
        let range = |key: &str, given: Option<[f64; 2]>, default: (f64, f64), max: f64| match given
        {
            None => Ok(default),
            Some([lo, hi])
                if lo.is_finite() && hi.is_finite() && lo <= hi && lo >= -max && hi <= max =>
            {
                Ok((lo, hi))
            }
            Some([lo, hi]) => Err(format!(
                "[placement_search] {key} = [{lo}, {hi}] must be two finite numbers, the first \
                 not above the second, within ±{max}"
            )),
        };
        Ok(PlacementRange {
            x: range("x", spec.x, d.x, Self::MAX_OFFSET)?,
            y: range("y", spec.y, d.y, Self::MAX_OFFSET)?,
            z: range("z", spec.z, d.z, Self::MAX_OFFSET)?,
            yaw: range("yaw", spec.yaw, d.yaw, std::f64::consts::PI)?,
        })
    }
}

/// Why a target could not be loaded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TargetError {
    #[error("no robot target named \"{name}\" (bundled: {known}); give a bundled name or a directory holding manifest.toml")]
    Unknown { name: String, known: String },
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: {reason}")]
    Manifest { file: PathBuf, reason: String },
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    #[error(transparent)]
    Hand(#[from] HandError),
    #[error(transparent)]
    Mesh(#[from] Box<MeshError>),
    #[error("{file}: {error}")]
    Laban { file: PathBuf, error: LabanError },
}

impl TargetError {
    /// The error as a user-facing diagnostic (no span: target files are not task sources).
    pub fn to_diagnostic(&self) -> Diagnostic {
        let (code, help) = match self {
            TargetError::Unknown { .. } => (
                "lfoc::target::unknown",
                Some("`lfoc targets` lists the bundled robots"),
            ),
            TargetError::File(_) => ("lfoc::target::file", None),
            TargetError::Manifest { .. } => (
                "lfoc::target::manifest",
                Some("docs/targets.md documents every manifest field"),
            ),
            TargetError::Urdf(_) => ("lfoc::target::urdf", None),
            TargetError::Mesh(_) => (
                "lfoc::target::mesh",
                Some("docs/targets.md, \"Collision meshes\", says how meshes are found and read"),
            ),
            TargetError::Hand(_) => (
                "lfoc::target::hand",
                Some("docs/targets.md documents the hand file format"),
            ),
            TargetError::Laban { .. } => (
                "lfoc::target::laban",
                Some("see [laban] in docs/targets.md"),
            ),
        };
        let d = Diagnostic::error(code, self.to_string());
        match help {
            Some(h) => d.with_help(h),
            None => d,
        }
    }
}

impl Target {
    /// The names of the bundled robots.
    pub fn bundled_names() -> Vec<&'static str> {
        BUNDLED.iter().map(|(n, _, _)| *n).collect()
    }

    /// A bundled robot by name, or a user's robot from a directory holding `manifest.toml`.
    pub fn load(world: &dyn World, name_or_dir: &str) -> Result<Target, TargetError> {
        Target::load_with(world, name_or_dir, &LoadOptions::default())
    }

    /// [`Target::load`] with package paths and a hull cache for a user's collision meshes.
    pub fn load_with(
        world: &dyn World,
        name_or_dir: &str,
        options: &LoadOptions,
    ) -> Result<Target, TargetError> {
        if let Some(target) = Target::bundled(name_or_dir) {
            return target;
        }
        let dir = Path::new(name_or_dir);
        match world.read(&dir.join("manifest.toml")) {
            Ok(_) => Target::from_dir_with(world, dir, options),
            // Neither a bundled name nor a directory with a manifest: the name is wrong (a usage
            // error, whether it looks like a name or a path).
            Err(FileError::NotFound { .. }) => Err(TargetError::Unknown {
                name: name_or_dir.to_owned(),
                known: Target::bundled_names().join(", "),
            }),
            Err(e) => Err(e.into()),
        }
    }

    /// A bundled robot, or `None` when lfoc ships no robot of that name.
    pub fn bundled(name: &str) -> Option<Result<Target, TargetError>> {
        let (n, manifest, urdf_text) = BUNDLED.iter().find(|(n, _, _)| *n == name)?;
        let dir = PathBuf::from(format!("robots/{n}"));
        let none = MemoryWorld::default();
        Some(Target::build(
            &none,
            &dir,
            manifest,
            Some(urdf_text),
            &LoadOptions::default(),
        ))
    }

    /// A user's robot: `dir/manifest.toml` and the URDF it names, read through `world`.
    pub fn from_dir(world: &dyn World, dir: &Path) -> Result<Target, TargetError> {
        Target::from_dir_with(world, dir, &LoadOptions::default())
    }

    pub fn from_dir_with(
        world: &dyn World,
        dir: &Path,
        options: &LoadOptions,
    ) -> Result<Target, TargetError> {
        let text = world.read(&dir.join("manifest.toml"))?;
        Target::build(world, dir, &text, None, options)
    }

    fn build(
        world: &dyn World,
        dir: &Path,
        manifest_text: &str,
        urdf_text: Option<&str>,
        options: &LoadOptions,
    ) -> Result<Target, TargetError> {
        let file = dir.join("manifest.toml");
        let bad = |reason: String| TargetError::Manifest {
            file: file.clone(),
            reason,
        };
        let m = Manifest::parse(manifest_text).map_err(&bad)?;
        let search = SearchPath {
            roots: m
                .search_path
                .iter()
                .map(|p| dir.join(p))
                .chain(options.roots.iter().cloned())
                .collect(),
            packages: options.packages.clone(),
        };
        let urdf_path = dir.join(&m.urdf);
        let mut robot = match urdf_text {
            Some(text) => urdf::parse(text, &urdf_path, world, &search)?,
            None => urdf::load(world, &urdf_path, &search)?,
        };
        for name in &m.hand_links {
            let Some(link) = robot.links.iter_mut().find(|l| &l.name == name) else {
                return Err(bad(format!(
                    "hand_links names \"{name}\", not a link of the URDF"
                )));
            };
            link.collisions.clear(); // The hand file's shapes stand for it.
        }
        let meshes = meshes::convert(world, &mut robot, &search, options)?;
        let chain = robot.chain(&m.chain.base, &m.chain.tip)?;
        if chain.dof() == 0 {
            return Err(bad(format!(
                "the chain {} → {} has no movable joint",
                m.chain.base, m.chain.tip
            )));
        }
        for (joint, &v) in &m.held {
            let Some(j) = robot.joint(joint) else {
                return Err(bad(format!("[held] {joint}: the URDF has no such joint")));
            };
            if chain.joints.iter().any(|c| &c.name == joint) {
                return Err(bad(format!(
                    "[held] {joint} is a chain joint; only joints outside the chain are held"
                )));
            }
            let within = match j.limit {
                Some(l) if l.lower < l.upper => v >= l.lower && v <= l.upper,
                _ => true,
            };
            if !v.is_finite() || !within {
                return Err(bad(format!(
                    "[held] {joint} = {v} is not a finite value within the joint's limits"
                )));
            }
        }
        let bodies = robot.bodies(&m.chain.base, &m.chain.tip, &m.held)?;
        let home = home(&m, &chain).map_err(&bad)?;
        let (velocity, acceleration) = limits(&m, &chain).map_err(&bad)?;
        let roles = roles(&m, &chain).map_err(&bad)?;
        let hand = load_hand(world, dir, &m.hand)?;
        for name in m.placement_with.keys() {
            if !m.mount.contains_key(name) {
                return Err(bad(format!(
                    "[placement_with.{name}] names a hand with no [mount.{name}]"
                )));
            }
        }
        let world_from_base = match m.placement_with.get(&hand.name) {
            Some(p) => pose(p, &format!("[placement_with.{}]", hand.name)),
            None => pose(&m.placement, "[placement]"),
        }
        .map_err(&bad)?;
        let mount = m.mount.get(&hand.name).ok_or_else(|| {
            bad(format!(
                "hand = \"{}\" but there is no [mount.{}] giving where it sits on {}",
                hand.name, hand.name, m.chain.tip
            ))
        })?;
        let tip_from_mount = pose(mount, &format!("[mount.{}]", hand.name)).map_err(&bad)?;
        let laban_rule = LabanRule {
            body_link: m.laban.body_link.clone(),
            link_from_body: pose(
                &PoseSpec {
                    xyz: [0.0; 3],
                    rpy: m.laban.body_rpy,
                },
                "[laban] body_rpy",
            )
            .map_err(&bad)?,
            upper_arm: (m.laban.upper_arm[0].clone(), m.laban.upper_arm[1].clone()),
            forearm: (m.laban.forearm[0].clone(), m.laban.forearm[1].clone()),
        };
        let frame_of = |link: &str| {
            bodies
                .iter()
                .find(|b| b.link == link)
                .map(|b| (b.frame, b.frame_from_link))
        };
        let arm =
            ArmModel::new(&chain, &laban_rule, &frame_of).map_err(|error| TargetError::Laban {
                file: file.clone(),
                error,
            })?;
        let placement_search = PlacementRange::from_manifest(&m.placement_search).map_err(&bad)?;
        let mut ignored_pairs = BTreeSet::new();
        for [a, b] in &m.self_collision.ignore {
            for link in [a, b] {
                if link != "hand" && !bodies.iter().any(|body| &body.link == link) {
                    return Err(bad(format!("[self_collision] ignore names \"{link}\", which is not a link of the robot or \"hand\"")));
                }
            }
            ignored_pairs.insert(if a <= b {
                (a.clone(), b.clone())
            } else {
                (b.clone(), a.clone())
            });
        }
        Ok(Target {
            name: m.name,
            description: m.description,
            manifest_path: file,
            chain,
            arm_side: m.chain.arm,
            velocity,
            acceleration,
            world_from_base,
            placement_search,
            hand,
            tip_from_mount,
            roles,
            laban_rule,
            arm,
            bodies,
            ignored_pairs,
            home,
            meshes,
        })
    }

    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    pub fn joint_names(&self) -> Vec<&str> {
        self.chain.joint_names()
    }

    /// Planner velocity limits per joint (rad/s or m/s).
    pub fn velocity_limits(&self) -> &[f64] {
        &self.velocity
    }

    /// Planner acceleration limits per joint (rad/s² or m/s²).
    pub fn acceleration_limits(&self) -> &[f64] {
        &self.acceleration
    }

    pub fn world_from_base(&self) -> Pose {
        self.world_from_base
    }

    /// The hand's tool frame in the tip link: `tip_from_mount · mount_from_tool`.
    pub fn tip_from_tool(&self) -> Pose {
        self.tip_from_mount * self.hand.mount_from_tool
    }

    pub fn base_from_tip(&self, q: &[f64]) -> Pose {
        self.chain.base_from_tip(q)
    }

    /// Forward kinematics to the hand's tool frame, in the base frame.
    pub fn base_from_tool(&self, q: &[f64]) -> Pose {
        self.chain.base_from_tip(q) * self.tip_from_tool()
    }

    pub fn world_from_tool(&self, q: &[f64]) -> Pose {
        self.world_from_base * self.base_from_tool(q)
    }

    /// Pose in the base frame of every link connected to the chain, in URDF order.
    pub fn link_poses(&self, q: &[f64]) -> Vec<(&str, Pose)> {
        let frames = self.frames(q);
        self.bodies
            .iter()
            .map(|b| (b.link.as_str(), frames[b.frame] * b.frame_from_link))
            .collect()
    }

    /// Every collision shape of the robot and its hand (its fingers open), in the base frame at `q`.
    pub fn collision_shapes(&self, q: &[f64]) -> Vec<PlacedShape<'_>> {
        let frames = self.frames(q);
        let mut shapes = Vec::new();
        for b in &self.bodies {
            let base_from_body = frames[b.frame] * b.frame_from_link;
            shapes.extend(b.collisions.iter().map(|c| PlacedShape {
                body: b.link.as_str(),
                base_from_shape: base_from_body * c.body_from_shape,
                shape: &c.shape,
            }));
        }
        let base_from_mount = frames[self.dof()] * self.chain.last_from_tip * self.tip_from_mount;
        shapes.extend(self.hand.collisions.iter().map(|c| PlacedShape {
            body: "hand",
            base_from_shape: base_from_mount * c.body_from_shape,
            shape: &c.shape,
        }));
        // The fingers at the open posture.
        let links = self.hand.link_poses(self.hand.open_posture());
        for (link, mount_from_link) in self.hand.links.iter().zip(links) {
            shapes.extend(link.collisions.iter().map(|c| PlacedShape {
                body: "hand",
                base_from_shape: base_from_mount * mount_from_link * c.body_from_shape,
                shape: &c.shape,
            }));
        }
        shapes
    }

    /// True when self-collision between links `a` and `b` is not checked.
    pub fn ignores_pair(&self, a: &str, b: &str) -> bool {
        let key = if a <= b {
            (a.to_owned(), b.to_owned())
        } else {
            (b.to_owned(), a.to_owned())
        };
        self.ignored_pairs.contains(&key)
    }

    /// Derive the Labanotation joint ranges (see `laban`; `lfoc compile` no longer uses them, it
    /// steers toward the symbols with `laban::PostureGoal`). Tens of milliseconds: call once per
    /// target and keep the result.
    pub fn laban_ranges(&self) -> LabanRanges {
        laban::derive_ranges(&self.chain, &self.arm)
    }

    /// Chain frame poses in the base frame: frame 0 the base, frame k the child of joint k−1.
    fn frames(&self, q: &[f64]) -> Vec<Pose> {
        let mut frames = vec![Pose::identity()];
        let mut links = self.chain.link_poses(q);
        links.pop();
        frames.extend(links);
        frames
    }
}
