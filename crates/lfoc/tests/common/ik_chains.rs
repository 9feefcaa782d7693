//! STAND-IN CHAINS for the IK tests and benchmark, built from the published joint tables in
//! `../shared/reference/robots/README.md` §1–2 (origins, axes, limits, velocities). They exist
//! only until the project's own URDFs and the urdf-rs loader land on main; then the tests and
//! the benchmark should load `robots/fetch` and `robots/nextage` instead. The solver itself
//! depends only on `Chain`.

#![allow(dead_code)]
// The tables give the upstream numbers as printed (1.0472 is the URDF value, not π/3).
#![allow(clippy::approx_constant)]

use lfoc::geometry::{pose, rpy, Pose, Unit, Vec3};
use lfoc::robot::chain::{Chain, ChainJoint, JointKind};

const INF: f64 = f64::INFINITY;

/// (name, kind, origin xyz, origin rpy, axis, lower, upper, velocity)
type Row = (
    &'static str,
    JointKind,
    [f64; 3],
    [f64; 3],
    [f64; 3],
    f64,
    f64,
    f64,
);

#[rustfmt::skip]
const FETCH: [Row; 8] = [
    ("torso_lift_joint", JointKind::Prismatic, [-0.086875, 0.0, 0.37743], [-6.123e-17, 0.0, 0.0], [0.0, 0.0, 1.0], 0.0, 0.38615, 0.1),
    ("shoulder_pan_joint", JointKind::Revolute, [0.119525, 0.0, 0.34858], [0.0; 3], [0.0, 0.0, 1.0], -1.6056, 1.6056, 1.256),
    ("shoulder_lift_joint", JointKind::Revolute, [0.117, 0.0, 0.06], [0.0; 3], [0.0, 1.0, 0.0], -1.221, 1.518, 1.454),
    ("upperarm_roll_joint", JointKind::Continuous, [0.219, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0], -INF, INF, 1.571),
    ("elbow_flex_joint", JointKind::Revolute, [0.133, 0.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0], -2.251, 2.251, 1.521),
    ("forearm_roll_joint", JointKind::Continuous, [0.197, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0], -INF, INF, 1.571),
    ("wrist_flex_joint", JointKind::Revolute, [0.1245, 0.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0], -2.16, 2.16, 2.268),
    ("wrist_roll_joint", JointKind::Continuous, [0.1385, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0], -INF, INF, 2.268),
];

#[rustfmt::skip]
const NEXTAGE_RIGHT_ARM: [Row; 6] = [
    ("RARM_JOINT0", JointKind::Revolute, [0.0, -0.145, 0.370296], [0.261799, 0.0, 0.0], [0.0, 0.0, 1.0], -1.53589, 1.53589, 0.5),
    ("RARM_JOINT1", JointKind::Revolute, [0.0, 0.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0], -2.44346, 1.0472, 0.5),
    ("RARM_JOINT2", JointKind::Revolute, [0.0, -0.095, -0.25], [0.0; 3], [0.0, 1.0, 0.0], -2.75762, 0.0, 0.5),
    ("RARM_JOINT3", JointKind::Revolute, [-0.03, 0.0, 0.0], [0.0; 3], [0.0, 0.0, 1.0], -2.87979, 1.8326, 0.5),
    ("RARM_JOINT4", JointKind::Revolute, [0.0, 0.0, -0.235], [0.0; 3], [0.0, 1.0, 0.0], -1.74533, 1.74533, 0.5),
    ("RARM_JOINT5", JointKind::Revolute, [-0.047, 0.0, -0.09], [0.0; 3], [1.0, 0.0, 0.0], -2.84489, 2.84489, 0.5),
];

fn chain(base: &str, tip: &str, rows: &[Row], last_from_tip: Pose) -> Chain {
    let joints = rows
        .iter()
        .map(
            |&(name, kind, xyz, r, axis, lower, upper, velocity)| ChainJoint {
                name: name.to_string(),
                kind,
                parent_from_origin: pose(Vec3::from(xyz), rpy(r[0], r[1], r[2])),
                axis: Unit::new_normalize(Vec3::from(axis)),
                lower,
                upper,
                velocity,
            },
        )
        .collect();
    Chain {
        base_link: base.to_string(),
        tip_link: tip.to_string(),
        joints,
        last_from_tip,
    }
}

fn gripper_axis() -> Pose {
    pose(Vec3::new(0.16645, 0.0, 0.0), rpy(0.0, 0.0, 0.0))
}

/// Fetch `base_link` → `gripper_link`: torso lift + 7 arm joints (bench set `fetch8`).
pub fn fetch8() -> Chain {
    chain("base_link", "gripper_link", &FETCH, gripper_axis())
}

/// Fetch `torso_lift_link` → `gripper_link`: the 7 arm joints (bench set `fetch7`).
pub fn fetch7() -> Chain {
    chain(
        "torso_lift_link",
        "gripper_link",
        &FETCH[1..],
        gripper_axis(),
    )
}

/// Nextage `CHEST_JOINT0_Link` → `RARM_JOINT5_Link`, waist fixed (bench set `nextage6`).
pub fn nextage6() -> Chain {
    chain(
        "CHEST_JOINT0_Link",
        "RARM_JOINT5_Link",
        &NEXTAGE_RIGHT_ARM,
        Pose::identity(),
    )
}

/// The chain of a bench set by name.
pub fn by_set(set: &str) -> Option<Chain> {
    match set {
        "fetch8" => Some(fetch8()),
        "fetch7" => Some(fetch7()),
        "nextage6" => Some(nextage6()),
        _ => None,
    }
}
