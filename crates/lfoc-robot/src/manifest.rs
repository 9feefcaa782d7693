//! The robot manifest file (`robots/<name>/manifest.toml`) as data: a direct serde mirror of the
//! TOML, documented field by field in `docs/targets.md`. Nothing here knows the URDF; checking the
//! manifest against it (joint names, limits, roles, the Labanotation rule) is `target`'s job.

use std::collections::BTreeMap;

use serde::Deserialize;

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub name: String,
    pub description: String,
    /// The URDF file, relative to the manifest's directory.
    pub urdf: String,
    /// A bundled hand name (`stdlib/hands/<hand>.toml`), or a `.toml` path relative to the
    /// manifest's directory.
    pub hand: String,
    /// Directories (relative to the manifest's directory) searched for `package://` paths.
    #[serde(default)]
    pub search_path: Vec<String>,
    /// URDF links that are the hand the `hand` file describes (a vendor URDF that includes
    /// its gripper): their collision geometry is left out, the hand file's shapes stand for it.
    #[serde(default)]
    pub hand_links: Vec<String>,
    pub chain: ChainSpec,
    /// Values of movable joints outside the chain (rad or m), to place the links they carry.
    #[serde(default)]
    pub held: BTreeMap<String, f64>,
    /// `[home]`: the configuration the robot stands in before a program starts, per chain joint
    /// (rad or m); every chain joint or none. The trajectory starts there.
    #[serde(default)]
    pub home: BTreeMap<String, f64>,
    /// Per chain joint: the velocity and acceleration limits the planner enforces.
    pub limits: BTreeMap<String, JointLimits>,
    /// `world_from_base`: the robot's base link in the world frame of the task.
    pub placement: PoseSpec,
    /// `[placement_with.<hand>]`: where the robot stands when it carries that hand, instead of
    /// `[placement]` (a shorter tool reaches less far, so the cell is set up closer).
    #[serde(default)]
    pub placement_with: BTreeMap<String, PoseSpec>,
    /// `[placement_search]`: how far from its placement `lfoc place` may move the robot.
    #[serde(default)]
    pub placement_search: PlacementSearch,
    /// `tip_from_mount` for each hand this robot can carry, keyed by hand name.
    pub mount: BTreeMap<String, PoseSpec>,
    pub roles: Roles,
    pub laban: LabanSpec,
    #[serde(default)]
    pub self_collision: SelfCollision,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    pub base: String,
    pub tip: String,
    /// Which of the robot's arms the chain is: which hand of a program (`hand left|right`) it
    /// can perform.
    pub arm: ArmSide,
}

/// Where the planned arm sits on the robot, seen from behind it (its own left and right).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum ArmSide {
    /// The left arm of a two-armed robot: performs a program's left hand.
    Left,
    /// The right arm: performs a program's right hand.
    Right,
    /// A single arm on the body's centre line (Fetch): performs either hand.
    Centre,
}

impl ArmSide {
    /// The word of the manifest (`left`, `right`, `centre`).
    pub fn name(self) -> &'static str {
        match self {
            ArmSide::Left => "left",
            ArmSide::Right => "right",
            ArmSide::Centre => "centre",
        }
    }

    /// Whether this arm performs a program's left (`true`) or right (`false`) hand.
    pub fn performs(self, left: bool) -> bool {
        match self {
            ArmSide::Centre => true,
            ArmSide::Left => left,
            ArmSide::Right => !left,
        }
    }
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct JointLimits {
    /// rad/s or m/s; at most the URDF's velocity limit.
    pub velocity: f64,
    /// rad/s² or m/s².
    pub acceleration: f64,
}

/// `[placement_search]`: the box `lfoc place` searches, as offsets from the placement in use
/// (`[placement]` or `[placement_with.<hand>]`); each key optional (docs/targets.md gives the
/// defaults).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlacementSearch {
    /// Offsets (m) along world x and y from the placement in use, `[lo, hi]`.
    pub x: Option<[f64; 2]>,
    pub y: Option<[f64; 2]>,
    /// Offset (m) of the base's height; absent: the height is fixed.
    pub z: Option<[f64; 2]>,
    /// Turn (rad) about world z from the placement's yaw.
    pub yaw: Option<[f64; 2]>,
}

/// A pose as `xyz` (m) and URDF fixed-axis `rpy` (rad).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoseSpec {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// Body-role division (Sasabuchi et al. 2021): a joint may serve more than one role.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Roles {
    pub positional: Vec<String>,
    pub configurational: Vec<String>,
    pub orientational: Vec<String>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LabanSpec {
    /// The link the body frame is fixed to.
    pub body_link: String,
    /// The body frame (x forward, y left, z up) in `body_link`, as URDF rpy (rad).
    #[serde(default)]
    pub body_rpy: [f64; 3],
    /// `[shoulder link, elbow link]`: the upper arm runs between their origins.
    pub upper_arm: [String; 2],
    /// `[elbow link, wrist link]`.
    pub forearm: [String; 2],
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SelfCollision {
    /// Link pairs never checked against each other; `"hand"` names the mounted hand.
    #[serde(default)]
    pub ignore: Vec<[String; 2]>,
}

impl Manifest {
    pub fn parse(text: &str) -> Result<Manifest, String> {
        toml::from_str(text).map_err(|e| e.to_string())
    }
}
