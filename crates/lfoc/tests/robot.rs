//! Robot targets: the bundled URDFs against the reference FK values and the upstream URDFs,
//! broken URDFs and manifests (data under tests/data/robot/), hands, placement reachability and
//! the Labanotation ranges.

use lfoc::rng::SplitMix64;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lfoc::geometry::{Pose, Quat, Vec3};
use lfoc::laban::{classify, margin, LabanDirection};
use lfoc::robot::chain::Chain;
use lfoc::robot::hand::{GraspType, Hand};
use lfoc::robot::target::{Target, BUNDLED};
use lfoc::robot::urdf::{self, SearchPath};
use lfoc::robot::Shape;
use lfoc::world::{DiskWorld, MemoryWorld, World};
use serde_json::Value;

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared");
const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/robot");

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
/// A configuration uniformly within the limits (continuous joints within ±π).
fn configuration(rng: &mut SplitMix64, chain: &Chain) -> Vec<f64> {
    chain
        .joints
        .iter()
        .map(|j| {
            if j.is_limited() {
                rng.uniform(j.lower, j.upper)
            } else {
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)
            }
        })
        .collect()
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
    let mut rng = SplitMix64::new(7);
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
                let q = configuration(&mut rng, &a);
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
    // The base's mesh (a 200 × 200 × 80 mm box in millimetres, scale 0.001) is read and
    // becomes one convex piece centred on its box.
    assert_eq!(t.meshes.len(), 1);
    assert_eq!(
        t.meshes[0].path,
        dir.join("pkgs/toy_description/meshes/base.stl")
    );
    let base = t.bodies.iter().find(|b| b.link == "base").unwrap();
    match &base.collisions[0].shape {
        Shape::Convex { points } => {
            assert_eq!(points.len(), 8);
            for p in points {
                assert!(
                    (p[0].abs() - 0.1).abs() < 1e-9 && (p[2].abs() - 0.04).abs() < 1e-9,
                    "{p:?}"
                );
            }
            let centre = base.collisions[0].body_from_shape.translation.vector;
            assert!(
                (centre - Vec3::new(0.0, 0.0, 0.04)).norm() < 1e-9,
                "{centre}"
            );
        }
        other => panic!("expected a convex piece, got {other:?}"),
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
fn reach(
    t: &Target,
    world_point: Vec3,
    world_approach: Vec3,
    rng: &mut SplitMix64,
) -> Option<Vec<f64>> {
    reach_from(t, world_point, world_approach, None, rng)
}

/// As `reach`; with a `seed`, the first attempt starts there and the restarts within ±0.3 of it
/// (rad or m), so the solution stays in the seed's branch.
fn reach_from(
    t: &Target,
    world_point: Vec3,
    world_approach: Vec3,
    seed: Option<&[f64]>,
    rng: &mut SplitMix64,
) -> Option<Vec<f64>> {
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
        let mut q: Vec<f64> = if let Some(seed) = seed {
            t.chain
                .joints
                .iter()
                .zip(seed)
                .map(|(j, s)| {
                    let d = if attempt == 0 {
                        0.0
                    } else {
                        rng.uniform(-0.3, 0.3)
                    };
                    (s + d).clamp(j.lower, j.upper)
                })
                .collect()
        } else if attempt == 0 {
            t.chain.mid_range()
        } else {
            configuration(rng, &t.chain)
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
    let mut rng = SplitMix64::new(11);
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
                // flange against the Shadow hand's 0.25 m; even from its own placement
                // (`[placement_with.parallel_gripper]`) the 6-DOF arm misses some far and low
                // parts of the box. Hold the line on what it reaches today.
                println!(
                    "{name} with {hand}: {} of 54 unreachable: {}",
                    unreachable.len(),
                    unreachable.join(", ")
                );
                assert!(
                    unreachable.len() <= 12,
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
    let mut rng = SplitMix64::new(3);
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
    let mut rng = SplitMix64::new(5);
    for name in ["fetch", "nextage"] {
        let t = target(name);
        let ranges = t.laban_ranges().expect("[laban]");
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
                    t.arm.as_ref().expect("[laban]").classify(&t.chain, &q),
                    Some((upper, fore)),
                    "{name} at {q:?}"
                );
            }
        }
        // Most directions the arm actually takes have a range.
        let mut seen = BTreeMap::new();
        for _ in 0..2000 {
            let q = configuration(&mut rng, &t.chain);
            let pair = t
                .arm
                .as_ref()
                .expect("[laban]")
                .classify(&t.chain, &q)
                .unwrap();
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
        fetch
            .arm
            .as_ref()
            .expect("[laban]")
            .classify(&fetch.chain, &[0.0; 8]),
        Some((fwd, fwd))
    );
    assert!(fetch
        .laban_ranges()
        .expect("[laban]")
        .get(fwd, fwd)
        .is_some());
}

// ---------------------------------------------------------------------------------------------
// Self-collision of the primitive collision models (robots/*/*.urdf, `[self_collision]`).

/// Poses the real robots rest in, so their primitive models must not overlap there: Fetch's
/// ready pose (arm in front, elbow bent, hand down; the collision tests start from it) and its
/// zero pose (arm straight ahead, where the old torso box came within 3.5 mm of the shoulder);
/// Nextage's goInitial (`right_arm_initial_pose` of NextageOpen.srdf) and `init_rtm_factory`.
fn home_poses(name: &str) -> Vec<(&'static str, Vec<f64>)> {
    match name {
        "fetch" => vec![
            ("ready", vec![0.35, 0.0, -0.3, 0.0, 1.2, 0.0, 0.67, 0.0]),
            ("zero", vec![0.0; 8]),
        ],
        _ => vec![
            (
                "goInitial",
                vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
            ),
            ("init_rtm_factory", vec![0.0, 0.0, -2.268928, 0.0, 0.0, 0.0]),
        ],
    }
}

/// The target with no manifest-disabled pairs: only adjacent links (on the same or neighbouring
/// chain frames) are left out of the checks.
fn with_every_pair_checked(name: &str) -> Target {
    let mut t = target(name);
    t.ignored_pairs.clear();
    t
}

fn self_overlaps(t: &Target, q: &[f64]) -> Vec<(String, String, f64)> {
    lfoc::collision::RobotModel::new(t)
        .expect("collision model")
        .overlapping_pairs(q)
}

fn sorted_pair(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_string(), b.to_string())
    } else {
        (b.to_string(), a.to_string())
    }
}

#[test]
fn no_self_overlap_at_the_home_poses() {
    // With the manifest's list and without it: a pair in collision at a rest pose is a model
    // defect, not a pair to disable.
    for name in ["fetch", "nextage"] {
        for t in [target(name), with_every_pair_checked(name)] {
            for (pose, q) in home_poses(name) {
                assert_eq!(self_overlaps(&t, &q), vec![], "{name} at {pose}");
            }
        }
    }
}

#[test]
fn no_self_overlap_at_ik_solutions_in_the_workspace() {
    // Tool positions spread over the example workspace (table-top frame, m), each top-down and
    // from the side. The IK here knows nothing of collisions (the compiler's planner rejects a
    // colliding solution and tries another), so the property is that the model leaves a
    // self-collision-free solution near the home pose: seeds are the home pose, then the home
    // pose perturbed by up to ±0.3 per joint; the first solution from the home pose itself is
    // free for most poses, and none may need more than a few seeds.
    let points = [
        [0.0, -0.05, 0.10],
        [0.15, -0.25, 0.02],
        [0.15, 0.20, 0.02],
        [-0.10, 0.0, 0.35],
        [0.10, 0.15, 0.20],
        [-0.05, -0.20, 0.05],
    ];
    let mut rng = SplitMix64::new(5);
    for name in ["fetch", "nextage"] {
        let t = target(name);
        let home = home_poses(name).remove(0).1;
        let (mut first_free, mut blocked) = (0, Vec::new());
        for p in points {
            for (label, approach) in [("top-down", -Vec3::z()), ("side", Vec3::x())] {
                let point = Vec3::new(p[0], p[1], p[2]);
                let mut found = None;
                for k in 0..8 {
                    let seed: Vec<f64> = t
                        .chain
                        .joints
                        .iter()
                        .zip(&home)
                        .map(|(j, h)| {
                            let d = if k == 0 { 0.0 } else { rng.uniform(-0.3, 0.3) };
                            (h + d).clamp(j.lower, j.upper)
                        })
                        .collect();
                    let Some(q) = reach_from(&t, point, approach, Some(&seed), &mut rng) else {
                        continue;
                    };
                    let overlaps = self_overlaps(&t, &q);
                    if overlaps.is_empty() {
                        found = Some(k);
                        break;
                    }
                    println!("{name} {p:?} {label}: seed {k} gives {overlaps:?}");
                }
                match found {
                    Some(k) => first_free += usize::from(k == 0),
                    None => blocked.push(format!("{p:?} {label}")),
                }
            }
        }
        println!(
            "{name}: {first_free} of 12 poses free at the first solution; blocked: {blocked:?}"
        );
        // Measured: Fetch 10 of 12, Nextage 5 of 12 (its arm folds close in front of its body
        // for the near and high poses). Hold the line.
        let least = if name == "nextage" { 5 } else { 10 };
        assert!(
            first_free >= least,
            "{name}: only {first_free} of 12 first solutions free"
        );
        // Known shortfall (docs/targets.md, "Collision models"): Nextage's right arm reaching
        // across the body to the far-left edge from the side passes in front of the waist
        // column, whose depth the published bounds do not give (the model keeps it at the
        // chest's depth), and the low right-hand pose top-down turns the upper arm's shoulder
        // housing into the chest's trunk box. Every other pose must have a free solution.
        let allowed: &[&str] = if name == "nextage" {
            &["[0.15, 0.2, 0.02] side", "[-0.05, -0.2, 0.05] top-down"]
        } else {
            &[]
        };
        assert!(
            blocked.iter().all(|b| allowed.contains(&b.as_str())),
            "{name}: no self-collision-free IK solution for {blocked:?}"
        );
    }
}

#[test]
fn disabled_pairs_are_adjacent_or_never_collide() {
    // docs/targets.md "Self-collision pairs": a listed pair is adjacent (the model leaves it out
    // anyway) or one that never overlaps; re-checked here on random configurations other than
    // the 100,000 of the survey that derived the list.
    for name in ["fetch", "nextage"] {
        let t = target(name);
        let open = with_every_pair_checked(name);
        let model = lfoc::collision::RobotModel::new(&open).expect("model");
        let index = |n: &str| model.body_index(n).expect("listed link exists");
        let never: Vec<(String, String)> = t
            .ignored_pairs
            .iter()
            .filter(|(a, b)| model.checks_pair(index(a), index(b)))
            .cloned()
            .collect();
        for (a, b) in &never {
            assert!(
                a != "hand" && b != "hand",
                "{name}: ({a}, {b}) is not adjacent, and pairs with the swappable hand stay checked"
            );
        }
        let mut rng = SplitMix64::new(23);
        for _ in 0..1000 {
            let q = configuration(&mut rng, &t.chain);
            for (a, b, depth) in model.overlapping_pairs(&q) {
                let pair = sorted_pair(&a, &b);
                assert!(
                    !never.contains(&pair),
                    "{name}: disabled pair {pair:?} overlaps by {depth:.4} m at {q:?}"
                );
            }
        }
    }
}

/// Signed distance (m) between two placed primitive shapes (negative: penetration depth), for the
/// survey below; the compiler's own measure is `collision::RobotModel`.
fn shape_distance(
    a: &lfoc::robot::target::PlacedShape,
    b: &lfoc::robot::target::PlacedShape,
) -> f64 {
    use parry3d_f64::na;
    use parry3d_f64::shape::SharedShape;
    let placed = |s: &lfoc::robot::target::PlacedShape| -> (SharedShape, na::Isometry3<f64>) {
        let (shape, turn) = match s.shape {
            Shape::Box { size } => (
                SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
                false,
            ),
            Shape::Cylinder { radius, length } => {
                (SharedShape::cylinder(length / 2.0, *radius), true)
            }
            Shape::Capsule { radius, length } => {
                (SharedShape::capsule_z(length / 2.0, *radius), false)
            }
            Shape::Sphere { radius } => (SharedShape::ball(*radius), false),
            Shape::Mesh { .. } | Shape::Convex { .. } => {
                panic!("the bundled robots have no meshes")
            }
        };
        let mut pose = s.base_from_shape;
        if turn {
            // parry's cylinders run along y, ours along z.
            pose *= Pose::from_parts(
                nalgebra::Translation3::identity(),
                Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::FRAC_PI_2),
            );
        }
        let (t, q) = (pose.translation.vector, pose.rotation.coords);
        let iso = na::Isometry3::from_parts(
            na::Translation3::new(t.x, t.y, t.z),
            na::UnitQuaternion::new_unchecked(na::Quaternion::new(q.w, q.x, q.y, q.z)),
        );
        (shape, iso)
    };
    let ((sa, pa), (sb, pb)) = (placed(a), placed(b));
    let d = parry3d_f64::query::distance(&pa, sa.as_ref(), &pb, sb.as_ref()).expect("supported");
    if d > 0.0 {
        return d;
    }
    parry3d_f64::query::contact(&pa, sa.as_ref(), &pb, sb.as_ref(), 0.0)
        .expect("supported")
        .map_or(0.0, |c| c.dist)
}

/// The survey that derives the "never" pairs of `[self_collision] ignore` (docs/targets.md):
/// 100,000 random in-limit configurations per robot (10,000 missed the closest approach of
/// two near-miss pairs by 1–2 cm); per non-adjacent pair, how many overlap
/// (deeper than the contact tolerance) and the smallest distance. A pair is "never" when none
/// overlaps and the smallest distance is at least 0.01 m, and it has no hand in it. Run with
/// `cargo test -p lfoc --test robot -- --ignored self_collision_survey --nocapture`; it fails
/// when the manifest's list differs from what it derives.
#[test]
#[ignore = "a survey (about 45 s in a debug build); run by hand after editing a robot model"]
fn self_collision_survey() {
    const SAMPLES: usize = 100_000;
    const MARGIN: f64 = 0.01;
    for name in ["fetch", "nextage"] {
        let t = target(name);
        let model =
            lfoc::collision::RobotModel::new(&with_every_pair_checked(name)).expect("model");
        let index = |n: &str| model.body_index(n).expect("body");
        let mut stats: BTreeMap<(String, String), (usize, f64)> = BTreeMap::new();
        let mut rng = SplitMix64::new(2026);
        for _ in 0..SAMPLES {
            let q = configuration(&mut rng, &t.chain);
            let shapes = t.collision_shapes(&q);
            let mut nearest: BTreeMap<(String, String), f64> = BTreeMap::new();
            for (i, a) in shapes.iter().enumerate() {
                for b in &shapes[i + 1..] {
                    if !model.checks_pair(index(a.body), index(b.body)) {
                        continue;
                    }
                    let d = shape_distance(a, b);
                    let e = nearest.entry(sorted_pair(a.body, b.body)).or_insert(d);
                    *e = e.min(d);
                }
            }
            for (pair, d) in nearest {
                let e = stats.entry(pair).or_insert((0, f64::INFINITY));
                e.0 += usize::from(d < -lfoc::collision::CONTACT_TOLERANCE);
                e.1 = e.1.min(d);
            }
        }
        println!("{name}: {SAMPLES} configurations; pair, overlapping, smallest distance (m)");
        let mut derived = Vec::new();
        for ((a, b), (count, d)) in &stats {
            let never = *count == 0 && *d >= MARGIN && a != "hand" && b != "hand";
            println!(
                "  {a:<20} {b:<20} {count:>5} {d:+.4}{}",
                if never { "  never" } else { "" }
            );
            if never {
                derived.push((a.clone(), b.clone()));
            }
        }
        let listed: Vec<(String, String)> = t
            .ignored_pairs
            .iter()
            .filter(|(a, b)| model.checks_pair(index(a), index(b)))
            .cloned()
            .collect();
        assert_eq!(listed, derived, "{name}: the manifest's never-pairs");
    }
}
