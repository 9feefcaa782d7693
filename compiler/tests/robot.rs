//! Robot targets: the bundled URDFs against the reference FK values and the upstream URDFs,
//! broken URDFs and manifests (data under tests/data/robot/), hands, placement reachability and
//! the Labanotation ranges.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lfoc::geometry::{Pose, Quat, Vec3};
use lfoc::robot::chain::Chain;
use lfoc::robot::hand::{GraspType, Hand};
use lfoc::robot::laban::{classify, margin, LabanDirection};
use lfoc::robot::target::{Target, BUNDLED};
use lfoc::robot::urdf::{self, SearchPath};
use lfoc::robot::Shape;
use lfoc::world::{DiskWorld, MemoryWorld, World};
use serde_json::Value;

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared");
const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/robot");

/// The shared reference directory, or `None` (with the reason printed) when it is absent.
fn shared(rel: &str) -> Option<PathBuf> {
    let path = Path::new(SHARED).join(rel);
    if path.exists() {
        Some(path)
    } else {
        println!(
            "skipped: {} is absent (the shared reference files are not checked out here)",
            path.display()
        );
        None
    }
}

/// SplitMix64: a small deterministic generator, so every run tests the same configurations.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
    /// A configuration uniformly within the limits (continuous joints within ±π).
    fn configuration(&mut self, chain: &Chain) -> Vec<f64> {
        chain
            .joints
            .iter()
            .map(|j| {
                if j.is_limited() {
                    self.uniform(j.lower, j.upper)
                } else {
                    self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect()
    }
}

fn target(name: &str) -> Target {
    Target::load(&DiskWorld, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn bundled_urdf(name: &str) -> urdf::Robot {
    let (_, _, text) = BUNDLED.iter().find(|(n, _, _)| *n == name).unwrap();
    urdf::parse(
        text,
        Path::new(name),
        &MemoryWorld::default(),
        &SearchPath::default(),
    )
    .unwrap()
}

/// Largest position difference (m) and rotation angle between two poses (rad).
fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

fn oracle_pose(entry: &Value) -> Pose {
    let v = |key: &str| -> Vec<f64> {
        entry[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (p, q) = (v("pos"), v("quat_xyzw"));
    let rotation = Quat::from_quaternion(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]));
    lfoc::geometry::pose(Vec3::new(p[0], p[1], p[2]), rotation)
}

fn oracles() -> Option<Value> {
    let path = shared("reference/robots/fk_oracles.json")?;
    let text = DiskWorld.read(&path).unwrap();
    Some(serde_json::from_str(&text).unwrap())
}

// ---------------------------------------------------------------------------------------------
// Bundled targets and forward kinematics.

#[test]
fn bundled_targets_load_with_the_documented_chains() {
    let fetch = target("fetch");
    assert_eq!(fetch.dof(), 8);
    assert_eq!(
        fetch.joint_names(),
        [
            "torso_lift_joint",
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "upperarm_roll_joint",
            "elbow_flex_joint",
            "forearm_roll_joint",
            "wrist_flex_joint",
            "wrist_roll_joint"
        ]
    );
    assert_eq!(
        fetch.velocity_limits()[2],
        1.0,
        "MoveIt's shoulder_lift speed, below the URDF's"
    );
    assert_eq!(fetch.acceleration_limits()[0], 0.5);
    let nextage = target("nextage");
    assert_eq!(nextage.dof(), 6);
    assert_eq!(nextage.chain.base_link, "CHEST_JOINT0_Link");
    assert!(nextage.velocity_limits().iter().all(|&v| v == 1.0));
    for t in [&fetch, &nextage] {
        assert_eq!(t.hand.name, "shadow_lite");
        assert!(t.ignores_pair("hand", &t.chain.tip_link));
        assert!(!t.ignores_pair("hand", &t.chain.base_link));
        let every_joint: Vec<usize> = [
            &t.roles.positional,
            &t.roles.configurational,
            &t.roles.orientational,
        ]
        .iter()
        .flat_map(|r| r.iter().copied())
        .collect();
        assert!((0..t.dof()).all(|j| every_joint.contains(&j)));
        // Collision shapes: every link's primitives plus the hand, no meshes.
        let shapes = t.collision_shapes(&vec![0.0; t.dof()]);
        assert!(shapes.iter().any(|s| s.body == "hand"));
        assert!(shapes
            .iter()
            .all(|s| !matches!(s.shape, Shape::Mesh { .. })));
        assert!(shapes
            .iter()
            .any(|s| matches!(s.shape, Shape::Capsule { .. })));
    }
    assert_eq!(fetch.roles.positional, [0]);
}

#[test]
fn fk_matches_the_reference_values() {
    let Some(oracles) = oracles() else { return };
    let fetch = bundled_urdf("fetch");
    let nextage = bundled_urdf("nextage");
    let mut checked = 0;
    for (robot, model, base) in [
        ("fetch", &fetch, "base_link"),
        ("nextage", &nextage, "WAIST"),
    ] {
        for (config, frames) in oracles["arms"][robot].as_object().unwrap() {
            for (tip, entry) in frames.as_object().unwrap() {
                let chain = model.chain(base, tip).unwrap();
                let mut q: Vec<f64> = entry["q"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                if robot == "nextage" {
                    q.insert(0, 0.0); // CHEST_JOINT0 held at 0
                }
                let (dp, dr) = pose_error(&chain.base_from_tip(&q), &oracle_pose(entry));
                assert!(
                    dp <= 1e-9 && dr <= 1e-9,
                    "{robot} {config} {tip}: {dp} m, {dr} rad"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 9);
}

#[test]
fn fk_matches_the_upstream_urdfs_at_random_configurations() {
    let cases = [
        (
            "fetch",
            "reference/robots/fetch/fetch.urdf",
            "base_link",
            ["wrist_roll_link", "gripper_link"],
        ),
        (
            "nextage",
            "reference/robots/nextage/derived/NextageOpen_expanded.urdf",
            "CHEST_JOINT0_Link",
            ["RARM_JOINT5_Link", "RARM_JOINT3_Link"],
        ),
    ];
    let mut rng = Rng(7);
    for (name, rel, base, tips) in cases {
        let Some(path) = shared(rel) else { return };
        let upstream = urdf::load(&DiskWorld, &path, &SearchPath::default()).unwrap();
        let ours = bundled_urdf(name);
        for tip in tips {
            let (a, b) = (
                upstream.chain(base, tip).unwrap(),
                ours.chain(base, tip).unwrap(),
            );
            assert_eq!(a.joint_names(), b.joint_names());
            for (ja, jb) in a.joints.iter().zip(&b.joints) {
                assert_eq!(
                    (ja.kind, ja.lower, ja.upper),
                    (jb.kind, jb.lower, jb.upper),
                    "{}",
                    ja.name
                );
            }
            for _ in 0..150 {
                let q = rng.configuration(&a);
                for (pa, pb) in a.link_poses(&q).iter().zip(b.link_poses(&q)) {
                    let (dp, dr) = pose_error(pa, &pb);
                    assert!(
                        dp <= 1e-9 && dr <= 1e-9,
                        "{name} {tip} at {q:?}: {dp} m, {dr} rad"
                    );
                }
            }
        }
    }
}

#[test]
fn the_tool_frame_follows_the_chain_mount_and_hand() {
    let Some(oracles) = oracles() else { return };
    // Arm + Shadow Hand composites under the mounts the manifests use.
    for (robot, config, q) in [
        ("fetch", "zero", vec![0.0; 8]),
        (
            "fetch",
            "test_a",
            vec![0.2, 0.5, -0.4, 0.3, 1.2, -0.6, 0.9, 0.25],
        ),
        ("nextage", "zero", vec![0.0; 6]),
        (
            "nextage",
            "init_pose",
            vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
        ),
    ] {
        let t = target(robot);
        let base_from_mount = t.base_from_tip(&q) * t.tip_from_mount;
        for (frame, ours) in [
            ("rh_forearm", "mount"),
            ("rh_palm", "rh_palm"),
            ("rh_manipulator", "rh_manipulator"),
        ] {
            let expected = oracle_pose(
                &oracles["arm_plus_hand_proposed_mounts"][format!("{robot}/{config}/{frame}")],
            );
            let got = base_from_mount * t.hand.mount_from(ours).unwrap();
            let (dp, dr) = pose_error(&got, &expected);
            // The reference rows are printed to 6 decimals.
            assert!(
                dp < 2e-6 && dr < 2e-5,
                "{robot} {config} {frame}: {dp} m, {dr} rad"
            );
        }
        let tool = t.base_from_tool(&q);
        let via_mount = base_from_mount * t.hand.mount_from_tool;
        assert!(pose_error(&tool, &via_mount).0 < 1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Hands.

#[test]
fn shadow_hand_frames_match_the_reference_and_the_tool_axes_follow_the_convention() {
    let hand = Hand::bundled("shadow_lite").unwrap().unwrap();
    if let Some(oracles) = oracles() {
        for frame in ["rh_palm", "rh_manipulator"] {
            let expected = oracle_pose(&oracles["shadow_hand_lite"]["results"]["open"][frame]);
            let (dp, dr) = pose_error(&hand.mount_from(frame).unwrap(), &expected);
            assert!(dp < 1e-6 && dr < 1e-6, "{frame}: {dp} m, {dr} rad");
        }
    }
    // Tool +z is the approach out of the palm (the palm's -y); +y runs toward the fingertips.
    let palm_from_tool = hand.mount_from("rh_palm").unwrap().inverse() * hand.mount_from_tool;
    assert!((palm_from_tool.rotation * Vec3::z() - (-Vec3::y())).norm() < 1e-12);
    assert!((palm_from_tool.rotation * Vec3::y() - Vec3::z()).norm() < 1e-12);
    let centre = palm_from_tool.translation.vector;
    assert!(
        centre.y < -0.022,
        "the grasp centre is in front of the palm surface: {centre:?}"
    );
}

#[test]
fn hand_postures_respect_limits_and_couplings() {
    for (name, _) in lfoc::robot::hand::BUNDLED {
        let hand = Hand::bundled(name).unwrap().unwrap();
        assert!(hand.open_posture().len() == hand.joints.len());
        for grasp in GraspType::ALL {
            let q = hand.grasp_posture(grasp);
            hand.check_configuration(q, 0.0).unwrap();
            assert_ne!(
                q,
                hand.open_posture(),
                "{name} {}: a grasp closes the hand",
                grasp.as_str()
            );
        }
        assert!(
            !hand.contact_joints().is_empty(),
            "{name}: some joint must sense contact"
        );
        assert!(!hand.collisions.is_empty());
    }
    let shadow = Hand::bundled("shadow_lite").unwrap().unwrap();
    assert_eq!(shadow.joints.len(), 16);
    let distinct: std::collections::BTreeSet<_> = GraspType::ALL
        .iter()
        .map(|&g| shadow.grasps[&g].clone())
        .collect();
    assert_eq!(
        distinct.len(),
        3,
        "the Shadow hand has one posture per grasp type"
    );
    // J2 >= J1 is enforced.
    let mut q = shadow.open_posture().to_vec();
    q[shadow.joint_index("rh_MFJ1").unwrap()] = 0.4;
    let err = shadow.check_configuration(&q, 1e-9).unwrap_err();
    assert!(err.contains("rh_MFJ2") && err.contains("rh_MFJ1"), "{err}");
    // The gripper's jaws mirror each other.
    let gripper = Hand::bundled("parallel_gripper").unwrap().unwrap();
    assert!(gripper.check_configuration(&[0.01, 0.02], 1e-9).is_err());
    assert!(gripper.check_configuration(&[0.02, 0.02], 1e-9).is_ok());
}

#[test]
fn one_manifest_line_switches_the_hand() {
    for robot in ["fetch", "nextage"] {
        let (_, manifest, urdf_text) = BUNDLED.iter().find(|(n, _, _)| *n == robot).unwrap();
        let file = if robot == "fetch" {
            "fetch.urdf"
        } else {
            "nextage.urdf"
        };
        let switched =
            manifest.replacen("hand = \"shadow_lite\"", "hand = \"parallel_gripper\"", 1);
        assert_ne!(&switched, manifest);
        let world = MemoryWorld {
            files: vec![
                (PathBuf::from("mine/manifest.toml"), switched),
                (PathBuf::from(format!("mine/{file}")), urdf_text.to_string()),
            ],
        };
        let t = Target::load(&world, "mine").unwrap();
        assert_eq!(t.hand.name, "parallel_gripper");
        let shadow = target(robot);
        let q = vec![0.0; t.dof()];
        // Same flange, different tool: the gripper's grasp centre is on the flange axis.
        assert!(pose_error(&t.base_from_tip(&q), &shadow.base_from_tip(&q)).0 < 1e-12);
        assert!(pose_error(&t.base_from_tool(&q), &shadow.base_from_tool(&q)).0 > 0.01);
    }
}

// ---------------------------------------------------------------------------------------------
// Loading a user's robot, and errors.

#[test]
fn user_robot_from_directory_resolves_package_paths() {
    let dir = Path::new(DATA).join("user_robot");
    let t = Target::load(&DiskWorld, dir.to_str().unwrap()).unwrap();
    assert_eq!(t.joint_names(), ["yaw", "shoulder", "elbow", "roll"]);
    let base = t.bodies.iter().find(|b| b.link == "base").unwrap();
    match &base.collisions[0].shape {
        Shape::Mesh { path, scale, .. } => {
            assert_eq!(
                path.as_deref(),
                Some(dir.join("pkgs/toy_description/meshes/base.stl").as_path())
            );
            assert_eq!(scale, &[0.001; 3]);
        }
        other => panic!("expected a mesh, got {other:?}"),
    }
    // The lamp hangs off the turret (frame 1) and moves with the yaw joint.
    let lamp = t
        .link_poses(&[1.0, 0.0, 0.0, 0.0])
        .into_iter()
        .find(|(n, _)| *n == "lamp")
        .unwrap()
        .1;
    assert!((lamp.translation.vector - Vec3::new(0.0, 0.0, 0.3)).norm() < 1e-12);
    let upper = t.bodies.iter().find(|b| b.link == "upper").unwrap();
    assert!(
        matches!(upper.collisions[0].shape, Shape::Capsule { radius, length } if radius == 0.04 && length == 0.3)
    );
    // Without the search path the mesh stays unresolved but the robot loads.
    let robot = urdf::load(&DiskWorld, &dir.join("robot.urdf"), &SearchPath::default()).unwrap();
    assert!(matches!(
        &robot.link("base").unwrap().collisions[0].shape,
        Shape::Mesh { path: None, .. }
    ));
}

/// `<!-- expect: CODE; chain: BASE -> TIP -->` in the second line of each broken URDF.
#[test]
fn broken_urdfs_give_the_right_error() {
    let dir = Path::new(DATA).join("urdf_err");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cases.sort();
    assert!(cases.len() >= 15);
    for path in cases {
        let text = DiskWorld.read(&path).unwrap();
        let header = text.lines().nth(1).unwrap();
        let spec = header
            .trim_start_matches("<!-- expect:")
            .trim_end_matches("-->");
        let (code, chain) = spec.split_once("; chain:").unwrap();
        let (base, tip) = chain.split_once("->").unwrap();
        let result = urdf::load(&DiskWorld, &path, &SearchPath::default())
            .and_then(|robot| robot.chain(base.trim(), tip.trim()).map(|_| ()));
        let err = result.expect_err(&format!("{}: expected {code}", path.display()));
        assert_eq!(err.code(), code.trim(), "{}: {err}", path.display());
        let message = err.to_string();
        assert!(
            message.contains(path.to_str().unwrap()),
            "the message names the file: {message}"
        );
    }
}

/// `# expect: TEXT` on the first line of each broken manifest; the URDF is the bundled Fetch's.
#[test]
fn broken_manifests_give_the_right_error() {
    let dir = Path::new(DATA).join("manifest_err");
    let mut cases: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    cases.sort();
    assert!(cases.len() >= 10);
    let (_, _, fetch_urdf) = BUNDLED.iter().find(|(n, _, _)| *n == "fetch").unwrap();
    for path in cases {
        let text = DiskWorld.read(&path).unwrap();
        let expect = text
            .lines()
            .next()
            .unwrap()
            .trim_start_matches("# expect:")
            .trim();
        let world = MemoryWorld {
            files: vec![
                (PathBuf::from("case/manifest.toml"), text.clone()),
                (PathBuf::from("case/robot.urdf"), fetch_urdf.to_string()),
            ],
        };
        let err = Target::load(&world, "case")
            .expect_err(&format!("{}: expected an error", path.display()));
        let message = err.to_string();
        assert!(
            message.contains(expect),
            "{}: expected \"{expect}\" in: {message}",
            path.display()
        );
        assert!(err.to_diagnostic().is_error());
    }
}

#[test]
fn unknown_target_names_the_bundled_ones() {
    let err = Target::load(&MemoryWorld::default(), "pr2").unwrap_err();
    let message = err.to_string();
    assert!(
        message.contains("fetch") && message.contains("nextage"),
        "{message}"
    );
}

// ---------------------------------------------------------------------------------------------
// Placement: the example workspace is reachable.

/// Damped least-squares IK on position + approach axis (rotation about the approach is free),
/// numerical Jacobian, random restarts. A check of reachability only, not the compiler's IK.
fn reach(t: &Target, world_point: Vec3, world_approach: Vec3, rng: &mut Rng) -> Option<Vec<f64>> {
    let base_from_world = t.world_from_base().inverse();
    let (p_goal, z_goal) = (
        base_from_world * nalgebra::Point3::from(world_point),
        base_from_world.rotation * world_approach,
    );
    let residual = |q: &[f64]| -> [f64; 6] {
        let tool = t.base_from_tool(q);
        let (p, z) = (
            tool.translation.vector - p_goal.coords,
            tool.rotation * Vec3::z() - z_goal,
        );
        [p.x, p.y, p.z, 0.3 * z.x, 0.3 * z.y, 0.3 * z.z]
    };
    let n = t.dof();
    for attempt in 0..40 {
        let mut q: Vec<f64> = if attempt == 0 {
            t.chain
                .joints
                .iter()
                .map(|j| {
                    if j.is_limited() {
                        0.5 * (j.lower + j.upper)
                    } else {
                        0.0
                    }
                })
                .collect()
        } else {
            rng.configuration(&t.chain)
        };
        for _ in 0..300 {
            let r = residual(&q);
            let err = nalgebra::Vector6::from_row_slice(&r);
            if err.norm() < 1e-5 {
                return Some(q);
            }
            let mut jac = nalgebra::DMatrix::<f64>::zeros(6, n);
            for j in 0..n {
                let mut qh = q.clone();
                qh[j] += 1e-6;
                let rh = residual(&qh);
                for i in 0..6 {
                    jac[(i, j)] = (rh[i] - r[i]) / 1e-6;
                }
            }
            let lambda2 = 1e-3;
            let jjt = &jac * jac.transpose() + nalgebra::DMatrix::<f64>::identity(6, 6) * lambda2;
            let Some(inv) = jjt.try_inverse() else { break };
            let e = nalgebra::DVector::from_row_slice(&r);
            let dq = jac.transpose() * inv * e;
            for (j, joint) in t.chain.joints.iter().enumerate() {
                q[j] = (q[j] - dq[j].clamp(-0.3, 0.3)).clamp(joint.lower, joint.upper);
            }
        }
    }
    None
}

#[test]
fn placement_reaches_the_workspace() {
    // x ∈ [-0.10, 0.15], y ∈ [-0.25, 0.20], z ∈ [0, 0.35] in the table-top frame: corners, edge
    // midpoints, face centres and centre, each top-down (tool +z = world -z) and from the side
    // (tool +z = world +x, away from the robot).
    let axis = |lo: f64, hi: f64| [lo, 0.5 * (lo + hi), hi];
    let mut rng = Rng(11);
    for name in ["fetch", "nextage"] {
        for hand in ["shadow_lite", "parallel_gripper"] {
            let t = with_hand(name, hand);
            let mut unreachable = Vec::new();
            for x in axis(-0.10, 0.15) {
                for y in axis(-0.25, 0.20) {
                    for z in axis(0.0, 0.35) {
                        for (label, approach) in [("top-down", -Vec3::z()), ("side", Vec3::x())] {
                            match reach(&t, Vec3::new(x, y, z), approach, &mut rng) {
                                Some(q) => assert!(t.chain.within_limits(&q, 0.0)),
                                None => {
                                    unreachable.push(format!("({x:.3}, {y:.3}, {z:.3}) {label}"))
                                }
                            }
                        }
                    }
                }
            }
            if (name, hand) == ("nextage", "parallel_gripper") {
                // Known shortfall (docs/targets.md): the gripper's tool frame is 0.12 m from the
                // flange against the Shadow hand's 0.25 m, and the 6-DOF arm then misses the far
                // and low parts of the box. Hold the line on what it reaches today.
                println!(
                    "{name} with {hand}: {} of 54 unreachable: {}",
                    unreachable.len(),
                    unreachable.join(", ")
                );
                assert!(
                    unreachable.len() <= 27,
                    "{name} with {hand}: {} of 54 unreachable",
                    unreachable.len()
                );
            } else {
                assert!(
                    unreachable.is_empty(),
                    "{name} with {hand} cannot reach: {}",
                    unreachable.join(", ")
                );
            }
        }
    }
}

fn with_hand(robot: &str, hand: &str) -> Target {
    let (_, manifest, urdf_text) = BUNDLED.iter().find(|(n, _, _)| *n == robot).unwrap();
    let file = format!("{robot}.urdf");
    let world = MemoryWorld {
        files: vec![
            (
                PathBuf::from("mine/manifest.toml"),
                manifest.replacen("hand = \"shadow_lite\"", &format!("hand = \"{hand}\""), 1),
            ),
            (PathBuf::from(format!("mine/{file}")), urdf_text.to_string()),
        ],
    };
    Target::load(&world, "mine").unwrap()
}

// ---------------------------------------------------------------------------------------------
// Labanotation.

#[test]
fn classify_follows_the_laban_thresholds() {
    let all = LabanDirection::all();
    assert_eq!(all.len(), 26);
    for d in &all {
        assert_eq!(classify(&d.vector()), Some(*d), "{d}");
        assert_eq!(LabanDirection::parse(&d.name()), Some(*d));
    }
    let deg = std::f64::consts::PI / 180.0;
    let at = |theta: f64, phi: f64| {
        Vec3::new(
            (theta * deg).sin() * (phi * deg).cos(),
            (theta * deg).sin() * (phi * deg).sin(),
            (theta * deg).cos(),
        )
    };
    assert_eq!(classify(&at(22.4, 0.0)), Some(LabanDirection::PlaceHigh));
    assert_eq!(classify(&at(22.6, 0.0)).unwrap().name(), "forward_high");
    assert_eq!(classify(&at(90.0, 22.4)).unwrap().name(), "forward_normal");
    assert_eq!(
        classify(&at(90.0, 22.6)).unwrap().name(),
        "left_forward_normal"
    );
    assert_eq!(
        classify(&at(90.0, -22.6)).unwrap().name(),
        "right_forward_normal"
    );
    assert_eq!(classify(&at(120.0, 179.0)).unwrap().name(), "backward_low");
    assert_eq!(classify(&at(120.0, -179.0)).unwrap().name(), "backward_low");
    assert_eq!(classify(&at(100.0, -90.0)).unwrap().name(), "right_normal");
    assert_eq!(classify(&at(158.0, 40.0)), Some(LabanDirection::PlaceLow));
    assert_eq!(classify(&Vec3::zeros()), None);
    assert_eq!(classify(&Vec3::new(f64::NAN, 0.0, 1.0)), None);
    assert_eq!(
        LabanDirection::parse("leftforward_middle").unwrap().name(),
        "left_forward_normal"
    );
    assert_eq!(LabanDirection::parse("sideways"), None);
}

#[test]
fn margin_is_a_safe_distance_to_the_cell_boundary() {
    let mut rng = Rng(3);
    for _ in 0..3000 {
        let v = Vec3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        let Some(cell) = classify(&v) else { continue };
        let m = margin(&v, cell);
        assert!(m >= 0.0);
        // Turning v by just under its margin, about any axis, keeps it in the cell.
        let axis = nalgebra::Unit::new_normalize(Vec3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ));
        let turned = Quat::from_axis_angle(&axis, 0.999 * m) * v;
        assert_eq!(classify(&turned), Some(cell), "v {v:?} margin {m}");
    }
}

#[test]
fn laban_ranges_keep_the_arm_in_its_cells() {
    let mut rng = Rng(5);
    for name in ["fetch", "nextage"] {
        let t = target(name);
        let ranges = t.laban_ranges();
        println!(
            "{name}: {} (upper arm, forearm) pairs with ranges",
            ranges.boxes.len()
        );
        assert!(
            ranges.boxes.len() >= 40,
            "{name}: only {} reachable pairs",
            ranges.boxes.len()
        );
        for (&(upper, fore), b) in &ranges.boxes {
            assert!(
                b.ranges.iter().all(|&(_, lo, hi)| hi > lo),
                "{name} {upper}/{fore}: empty range"
            );
            let bounds = b.bounds(&t.chain);
            for _ in 0..40 {
                let q: Vec<f64> = bounds.iter().map(|&(lo, hi)| rng.uniform(lo, hi)).collect();
                assert!(b.contains(&q));
                assert_eq!(
                    t.arm.classify(&t.chain, &q),
                    Some((upper, fore)),
                    "{name} at {q:?}"
                );
            }
        }
        // Most directions the arm actually takes have a range.
        let mut seen = BTreeMap::new();
        for _ in 0..2000 {
            let q = rng.configuration(&t.chain);
            let pair = t.arm.classify(&t.chain, &q).unwrap();
            *seen
                .entry(ranges.get(pair.0, pair.1).is_some())
                .or_insert(0) += 1;
        }
        let covered = seen.get(&true).copied().unwrap_or(0);
        println!("{name}: {covered} of 2000 random configurations fall in a pair with ranges");
        assert!(
            covered >= 1900,
            "{name}: {covered} of 2000 random configurations fall in a pair with ranges"
        );
    }
    // The arm straight ahead is in the forward/forward cell for Fetch.
    let fetch = target("fetch");
    let fwd = LabanDirection::parse("forward_normal").unwrap();
    assert_eq!(
        fetch.arm.classify(&fetch.chain, &[0.0; 8]),
        Some((fwd, fwd))
    );
    assert!(fetch.laban_ranges().get(fwd, fwd).is_some());
}
