//! Vendor URDFs as users' targets, unmodified: Fetch (`fetch.urdf`, STL meshes) and Nextage
//! (`NextageOpen.urdf`, xacro macros and Collada meshes) read in place from
//! `../shared/reference/robots`, and the Shadow Hand Lite's expanded URDF. Each test writes a
//! manifest of its own to a temp directory (the bundled robot's manifest with `urdf` pointing at
//! the vendor file): the targets load with every collision mesh as convex pieces, their FK
//! matches `fk_oracles.json`, and the seed demonstrations compile on them, with clearances
//! compared with the bundled primitive models. Nothing of `../shared` is copied into the
//! project. When `../shared/reference` is absent these tests say so and check nothing else, and
//! fail when the environment variable `CI` is set.
#![allow(clippy::disallowed_methods)] // The tests write their manifests to a temp dir.

use std::path::{Path, PathBuf};
use std::time::Instant;

use lfoc::geometry::{Pose, Quat, Vec3};
use lfoc::lower::pipeline::{compile, Options, Request};
use lfoc::robot::meshes::{LoadOptions, MemoryCache};
use lfoc::robot::target::Target;
use lfoc::robot::urdf::{self, SearchPath};
use lfoc::robot::Shape;
use lfoc::world::{DiskWorld, World};
use serde_json::Value;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The reference robots' folder, or `None` (said on stderr) when the checkout lacks it; with
/// `CI` set its absence is a failure.
fn reference() -> Option<PathBuf> {
    let root = repo().join("../shared/reference/robots");
    if root.join("fetch/meshes").is_dir() && root.join("nextage/urdf/meshes").is_dir() {
        return Some(root.canonicalize().unwrap());
    }
    let message = format!(
        "{} (with fetch/meshes and nextage/urdf/meshes) is absent: the vendor-robot tests need \
         the shared reference files beside the repository",
        root.display()
    );
    assert!(std::env::var_os("CI").is_none(), "{message}");
    eprintln!("skipped: {message}");
    None
}

/// A vendor robot as a user would set it up: a directory of its own holding `manifest.toml`,
/// which is the bundled robot's manifest with `urdf` (and `search_path`, `hand_links`, the
/// extra held joints) for the vendor's file. Returns the directory.
struct Vendor {
    dir: PathBuf,
}

impl Drop for Vendor {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl Vendor {
    fn path(&self) -> String {
        self.dir.to_string_lossy().into_owned()
    }
}

fn vendor(root: &Path, robot: &str, tag: &str) -> Vendor {
    let bundled = DiskWorld
        .read(&repo().join("robots").join(robot).join("manifest.toml"))
        .unwrap();
    let quote = |p: &Path| format!("{:?}", p.to_string_lossy());
    let (urdf_line, extra, held) = match robot {
        "fetch" => (
            "urdf = \"fetch.urdf\"",
            format!(
                "urdf = {}\nsearch_path = [{}]\nhand_links = [\"gripper_link\", \
                 \"l_gripper_finger_link\", \"r_gripper_finger_link\"]",
                quote(&root.join("fetch/fetch.urdf")),
                quote(&root.join("fetch")),
            ),
            // The vendor's gripper fingers and the torso bellows, absent from the bundled URDF.
            "l_gripper_finger_joint = 0.05\nr_gripper_finger_joint = 0.05\nbellows_joint = 0.0\nl_wheel_joint = 0.0\nr_wheel_joint = 0.0\n",
        ),
        "nextage" => (
            "urdf = \"nextage.urdf\"",
            // package://nextage_description is passed as --package-path (LoadOptions::packages).
            format!("urdf = {}", quote(&root.join("nextage/NextageOpen.urdf"))),
            // The left arm, absent from the bundled URDF, rests at the vendor's init pose
            // (rtmros_nextage: 0.6, 0, -100, 15.2, 9.4, -3.2 degrees).
            "LARM_JOINT0 = 0.010472\nLARM_JOINT1 = 0.0\nLARM_JOINT2 = -1.745329\n\
             LARM_JOINT3 = 0.265290\nLARM_JOINT4 = 0.164061\nLARM_JOINT5 = -0.055851\n",
        ),
        _ => unreachable!(),
    };
    assert!(bundled.contains(urdf_line) && bundled.contains("\n[held]\n"));
    let mut manifest = bundled
        .replace(urdf_line, &extra)
        .replace("\n[held]\n", &format!("\n[held]\n{held}"));
    if robot == "nextage" {
        // NextageOpen.urdf's velocity limit is its 0.5 rad/s placeholder, which the manifest may
        // only tighten: the bundled model's MoveIt 1.0 rad/s becomes 0.5.
        assert!(manifest.contains("velocity = 1.0\n"));
        manifest = manifest.replace("velocity = 1.0\n", "velocity = 0.5\n");
    }
    let dir =
        std::env::temp_dir().join(format!("lfoc-vendor-{robot}-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("manifest.toml"), manifest).unwrap();
    Vendor { dir }
}

fn options<'a>(root: &Path, cache: &'a MemoryCache) -> LoadOptions<'a> {
    LoadOptions {
        packages: vec![("nextage_description".into(), root.join("nextage"))],
        cache,
        ..LoadOptions::default()
    }
}

#[test]
fn vendor_robots_load_with_every_mesh_as_convex_pieces() {
    let Some(root) = reference() else { return };
    let cache = MemoryCache::default();
    // Fetch: 21 collision meshes, less the 3 of the gripper links the hand file stands for.
    for (robot, meshes) in [("fetch", 18), ("nextage", 16)] {
        let v = vendor(&root, robot, "load");
        let cold = Instant::now();
        let t = Target::load_with(&DiskWorld, &v.path(), &options(&root, &cache))
            .unwrap_or_else(|e| panic!("{robot}: {e}"));
        let cold = cold.elapsed();
        assert_eq!(t.meshes.len(), meshes, "{robot}: collision meshes read");
        // A mesh comes from the cache on the first load only when an earlier link named the
        // same file (Fetch's two bellows links share one).
        for (k, m) in t.meshes.iter().enumerate() {
            let seen = t.meshes[..k].iter().any(|e| e.path == m.path);
            assert_eq!(m.cached, seen, "{robot}: {} of link {}", m.uri, m.link);
        }
        for b in &t.bodies {
            for c in &b.collisions {
                assert!(
                    !matches!(c.shape, Shape::Mesh { .. }),
                    "{robot}: link {} kept a mesh",
                    b.link
                );
            }
        }
        let pieces: usize = t.meshes.iter().map(|m| m.pieces).sum();
        let worst = t.meshes.iter().map(|m| m.excess).fold(0.0, f64::max);
        assert!(pieces >= meshes);
        let warm = Instant::now();
        let again = Target::load_with(&DiskWorld, &v.path(), &options(&root, &cache)).unwrap();
        let warm = warm.elapsed();
        assert!(
            again.meshes.iter().all(|m| m.cached),
            "{robot}: the second load is from the cache"
        );
        assert_eq!(
            again.bodies, t.bodies,
            "{robot}: the cache gives the same pieces"
        );
        eprintln!(
            "{robot}: {meshes} meshes → {pieces} pieces, at most {worst:.3} m outside; load cold \
             {cold:?}, from the cache {warm:?} (debug build; release: examples/bench_mesh.rs)"
        );
    }
}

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
            .unwrap_or_else(|| panic!("{key} in {entry}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (p, q) = (v("pos"), v("quat_xyzw"));
    let rotation = Quat::from_quaternion(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]));
    lfoc::geometry::pose(Vec3::new(p[0], p[1], p[2]), rotation)
}

fn oracles(root: &Path) -> Value {
    serde_json::from_str(&DiskWorld.read(&root.join("fk_oracles.json")).unwrap()).unwrap()
}

#[test]
fn vendor_targets_fk_matches_the_reference_values() {
    let Some(root) = reference() else { return };
    let oracles = oracles(&root);
    let cache = MemoryCache::default();
    let mut checked = 0;
    for robot in ["fetch", "nextage"] {
        let v = vendor(&root, robot, "fk");
        let t = Target::load_with(&DiskWorld, &v.path(), &options(&root, &cache)).unwrap();
        for (config, frames) in oracles["arms"][robot].as_object().unwrap() {
            for (frame, entry) in frames.as_object().unwrap() {
                let q: Vec<f64> = entry["q"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                // The oracles' base is base_link (Fetch) and WAIST (Nextage); Nextage's chain
                // starts at CHEST_JOINT0_Link, which is WAIST with the waist held at 0.
                let got = if frame == &t.chain.tip_link {
                    t.base_from_tip(&q)
                } else {
                    t.link_poses(&q)
                        .into_iter()
                        .find(|(l, _)| l == frame)
                        .unwrap_or_else(|| panic!("{robot}: no link {frame}"))
                        .1
                };
                let (dp, dr) = pose_error(&got, &oracle_pose(entry));
                assert!(
                    dp <= 1e-9 && dr <= 1e-9,
                    "{robot} {config} {frame}: {dp} m, {dr} rad"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 9);
}

/// The Shadow Hand Lite as its vendor's xacro expands (sr_hand_lite_G1M5_right.urdf): every
/// fingertip, the palm and the manipulator frame against the reference FK at the open, packed and
/// test postures. Its meshes are not in `../shared`, so loading its collision geometry names the
/// missing mesh, its link and where it looked.
#[test]
fn the_vendor_shadow_hand_urdf_matches_the_reference_fk() {
    let Some(root) = reference() else { return };
    let oracles = oracles(&root);
    let shadow = &oracles["shadow_hand_lite"];
    let path = root.join("shadow_hand_lite/derived/sr_hand_lite_G1M5_right.urdf");
    let search = SearchPath {
        packages: vec![(
            "sr_description".into(),
            root.join("shadow_hand_lite/sr_description"),
        )],
        ..SearchPath::default()
    };
    let hand = urdf::load(&DiskWorld, &path, &search).unwrap();
    let mut checked = 0;
    for (config, q_of) in [
        ("open", None),
        ("pack", Some(&shadow["pack"])),
        ("test_h", Some(&shadow["test"])),
    ] {
        let frames = shadow["results"][config].as_object().unwrap();
        for (frame, entry) in frames {
            if frame.ends_with("_in_palm") {
                continue; // The same frames relative to the palm.
            }
            let chain = hand.chain("rh_forearm", frame).unwrap();
            let q: Vec<f64> = chain
                .joint_names()
                .iter()
                .map(|j| q_of.and_then(|m| m[*j].as_f64()).unwrap_or(0.0))
                .collect();
            let (dp, dr) = pose_error(&chain.base_from_tip(&q), &oracle_pose(entry));
            // The angle between two unit quaternions is resolved to about 1.5e-8 rad (an acos
            // near 1), hence the looser angle bound.
            assert!(
                dp <= 1e-9 && dr <= 1e-7,
                "shadow {config} {frame}: {dp} m, {dr} rad"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * 6);
    // Its collision meshes are not shipped in ../shared: one error naming link, URI and path.
    let mut robot = hand.clone();
    let e = lfoc::robot::meshes::convert(&DiskWorld, &mut robot, &search, &LoadOptions::default())
        .unwrap_err();
    let text = e.to_string();
    for part in [
        "link \"",
        "package://sr_description/meshes/",
        "no such file",
    ] {
        assert!(text.contains(part), "{part}: {text}");
    }
}

#[test]
fn a_mesh_package_nobody_names_is_one_error_listing_every_place_searched() {
    let Some(root) = reference() else { return };
    let v = vendor(&root, "nextage", "nopkg");
    let e = Target::load_with(&DiskWorld, &v.path(), &LoadOptions::default()).unwrap_err();
    let d = e.to_diagnostic();
    assert_eq!(d.code, "lfoc::target::mesh");
    for part in [
        "link \"WAIST\"",
        "package://nextage_description/urdf/meshes/WAIST_Link_mesh.dae",
        "--package-path nextage_description=DIR (not given)",
        "no search_path, ROS_PACKAGE_PATH or AMENT_PREFIX_PATH root",
    ] {
        assert!(d.message.contains(part), "{part}: {}", d.message);
    }
}

/// The smallest clearance (m) of a compile over its segments.
fn smallest_clearance(source: &str, target: &str, load: &LoadOptions) -> Result<f64, String> {
    let request = Request {
        source,
        target,
        base: None,
        options: Options::default(),
        load,
    };
    let out = compile(&DiskWorld, &request).map_err(|d| {
        d.iter()
            .map(|d| format!("{}: {}", d.code, d.message))
            .collect::<Vec<_>>()
            .join("\n")
    })?;
    let report = out.clearance.expect("a trajectory has a clearance report");
    Ok(report
        .segments
        .iter()
        .filter_map(|s| s.distance)
        .fold(f64::INFINITY, f64::min))
}

/// The seed demonstrations (examples/place_on_plate.lfo and examples/shelf.lfo) compile on the
/// vendor robots with their meshes; the smallest clearance of each is printed beside the
/// bundled model's. Known failures are listed: the test fails when a listed case compiles (so the
/// list stays true) or when an unlisted one does not.
#[test]
fn seed_demonstrations_compile_on_the_vendor_robots() {
    let Some(root) = reference() else { return };
    const KNOWN_FAILURES: &[(&str, &str)] = &[];
    let cache = MemoryCache::default();
    let load = options(&root, &cache);
    let mut unexpected = Vec::new();
    for robot in ["fetch", "nextage"] {
        let v = vendor(&root, robot, "compile");
        for example in ["place_on_plate", "shelf"] {
            let path = repo().join("examples").join(format!("{example}.lfo"));
            let source = DiskWorld.read(&path).unwrap();
            let ours = smallest_clearance(&source, robot, &load);
            let t0 = Instant::now();
            let theirs = smallest_clearance(&source, &v.path(), &load);
            eprintln!(
                "{example} on {robot}: bundled primitives {ours:?}, vendor meshes {theirs:?} \
                 ({:?})",
                t0.elapsed()
            );
            let known = KNOWN_FAILURES.contains(&(robot, example));
            match (&theirs, known) {
                (Err(e), false) => unexpected.push(format!("{example} on vendor {robot}: {e}")),
                (Ok(_), true) => {
                    unexpected.push(format!("{example} on vendor {robot} compiles: unlist it"))
                }
                _ => {}
            }
        }
    }
    assert!(unexpected.is_empty(), "{}", unexpected.join("\n\n"));
}

/// `lfoc robot check DIR` on a copy of the toy robot whose base mesh is `mesh`, a file named
/// `base.stl`: the exit code, stderr and stdout, and the cache directory's entries afterwards.
fn check_with_mesh(tag: &str, mesh: &[u8], runs: usize) -> (i32, String, String, usize) {
    check_with_mesh_file(tag, "base.stl", mesh, runs)
}

/// [`check_with_mesh`] with the mesh file named `name` (its extension picks the reader).
fn check_with_mesh_file(
    tag: &str,
    name: &str,
    mesh: &[u8],
    runs: usize,
) -> (i32, String, String, usize) {
    let dir = std::env::temp_dir().join(format!("lfoc-mesh-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let toy = repo().join("tests/data/robot/user_robot");
    let urdf = DiskWorld
        .read(&toy.join("robot.urdf"))
        .unwrap()
        .replace("package://toy_description/meshes/base.stl", name);
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    std::fs::write(dir.join(name), mesh).unwrap();
    let manifest = DiskWorld.read(&toy.join("manifest.toml")).unwrap();
    std::fs::write(dir.join("manifest.toml"), manifest).unwrap();
    let cache = dir.join("cache");
    let mut last = None;
    for _ in 0..runs {
        last = Some(
            std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
                .arg("--cache-dir")
                .arg(&cache)
                .args(["robot", "check", "--samples", "50"])
                .arg(&dir)
                .output()
                .unwrap(),
        );
    }
    let out = last.unwrap();
    let entries = std::fs::read_dir(&cache).map_or(0, |d| d.count());
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        entries,
    )
}

#[test]
fn a_bad_mesh_is_one_diagnostic_naming_file_and_link_exit_1_and_nothing_written() {
    let cases: [(&str, &[u8], &str); 4] = [
        ("garbage", b"\x00\x01\x02 not a mesh at all, binary or otherwise", "not a readable"),
        ("empty", b"", "the file is empty"),
        ("flat", b"solid f\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 100 0 0\nvertex 0 100 0\nendloop\nendfacet\nendsolid f\n", "flat mesh"),
        ("huge", b"solid h\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e9 0 0\nvertex 0 1e9 1e9\nendloop\nendfacet\nendsolid h\n", "m across"),
    ];
    for (tag, bytes, expected) in cases {
        let (code, stderr, _, entries) = check_with_mesh(tag, bytes, 1);
        assert_eq!(code, 1, "{tag}: {stderr}");
        assert_eq!(stderr.matches("error[").count(), 1, "{tag}: {stderr}");
        for part in ["lfoc::target::mesh", "link \"base\"", "base.stl", expected] {
            assert!(stderr.contains(part), "{tag}: {part} in {stderr}");
        }
        assert!(!stderr.contains("panicked"), "{tag}: {stderr}");
        assert_eq!(entries, 0, "{tag}: nothing is written to the cache");
    }
}

/// A Collada file whose vertices name a source it does not have: mesh-loader's reader panics
/// on it (an index by a missing id); lfoc contains the panic at its boundary and reports the
/// file as unreadable, one diagnostic, exit 1, no panic message.
#[test]
fn a_collada_mesh_naming_a_missing_source_is_a_diagnostic_not_a_crash() {
    let dae = br##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#nothere"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"##;
    let (code, stderr, _, entries) = check_with_mesh_file("dangling", "base.dae", dae, 1);
    assert_eq!(code, 1, "{stderr}");
    assert_eq!(stderr.matches("error[").count(), 1, "{stderr}");
    for part in [
        "lfoc::target::mesh",
        "link \"base\"",
        "base.dae",
        "not a readable",
        "the reader gave up",
    ] {
        assert!(stderr.contains(part), "{part} in {stderr}");
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(entries, 0, "nothing is written to the cache");
}

#[test]
fn robot_check_reports_the_mesh_and_a_second_run_reads_the_cache() {
    let toy = repo().join("tests/data/robot/user_robot/pkgs/toy_description/meshes/base.stl");
    let mesh = DiskWorld.read(&toy).unwrap();
    let (code, stderr, stdout, entries) = check_with_mesh("cached", mesh.as_bytes(), 2);
    assert_eq!(code, 0, "{stderr}{stdout}");
    assert_eq!(entries, 1, "one cache entry");
    for part in [
        "chain base → flange, 4 joints",
        "hand parallel_gripper on flange",
        "12 triangles →  1 piece(s),    8 points",
        "(cached)",
        "self-overlap at the middle of the joint ranges: 0",
        "proposed [self_collision] ignore",
    ] {
        assert!(stdout.contains(part), "{part} in {stdout}");
    }
}

/// A user's arm whose forearm ends at a link a few mm off the wrist's roll axis (vendor arms
/// often have one: a user's 7-DOF arm had 6 mm and 0.2 mm) loads: the limb's end is taken to
/// the nearest point on the axis (`laban::LIMB_AXIS_TOLERANCE`, 1 cm), so the forearm points
/// along the axis exactly as with an on-axis link. 2 cm off is still an error naming the joint,
/// the distance and the tolerance.
#[test]
fn an_arm_whose_limb_link_sits_a_few_mm_off_its_roll_axis_loads() {
    use lfoc::world::MemoryWorld;
    let toy = repo().join("tests/data/robot/user_robot");
    let urdf = DiskWorld.read(&toy.join("robot.urdf")).unwrap().replace(
        r#"<mesh filename="package://toy_description/meshes/base.stl" scale="0.001 0.001 0.001"/>"#,
        r#"<box size="0.2 0.2 0.08"/>"#,
    );
    let manifest = DiskWorld.read(&toy.join("manifest.toml")).unwrap();
    let load = |urdf: String, manifest: String| {
        let world = MemoryWorld {
            files: vec![
                (PathBuf::from("toy/manifest.toml"), manifest),
                (PathBuf::from("toy/robot.urdf"), urdf),
            ],
        };
        Target::load(&world, "toy")
    };
    let on_axis = load(urdf.clone(), manifest.clone()).expect("the toy loads");
    let q = vec![0.0; on_axis.dof()];
    let (_, reference) = on_axis
        .arm
        .as_ref()
        .expect("[laban]")
        .limb_vectors(&on_axis.chain, &q);
    let forearm_to_tool = manifest.replacen(
        r#"forearm = ["lower", "flange"]"#,
        r#"forearm = ["lower", "tool"]"#,
        1,
    );
    assert_ne!(forearm_to_tool, manifest);
    for (off, loads) in [(0.006, true), (0.0002, true), (0.02, false)] {
        let with_tool = urdf.replace(
            "</robot>",
            &format!(
                r#"<joint name="tool_mount" type="fixed"><origin xyz="0.05 {off} 0" rpy="0 0 0"/><parent link="flange"/><child link="tool"/></joint><link name="tool"/></robot>"#
            ),
        );
        match load(with_tool, forearm_to_tool.clone()) {
            Ok(t) => {
                assert!(loads, "{off} m off the axis loaded");
                let (_, forearm) = t.arm.as_ref().expect("[laban]").limb_vectors(&t.chain, &q);
                let angle = forearm.angle(&reference);
                assert!(angle < 1e-9, "{off} m: the forearm turned {angle} rad");
                // Along the arm, the wrist's roll turns the tool point but not the forearm.
                let mut rolled = q.clone();
                rolled[3] = 1.0;
                let (_, after) = t
                    .arm
                    .as_ref()
                    .expect("[laban]")
                    .limb_vectors(&t.chain, &rolled);
                assert!(after.angle(&forearm) < 1e-9, "{off} m: the roll moves it");
            }
            Err(e) => {
                assert!(!loads, "{off} m off the axis: {e}");
                let message = e.to_string();
                for part in ["\"roll\"", "0.0200 m off", "0.01 m"] {
                    assert!(message.contains(part), "{part} in {message}");
                }
            }
        }
    }
}

/// `lfoc robot check` gives a user the reach test the bundled robots get in the suite: the
/// example workspace's 27 points from above and from the side, by the compiler's IK. Both
/// bundled robots reach all of them; the toy 4-DOF arm (which cannot take an arbitrary tool
/// orientation) is told which points it misses, without failing the check.
#[test]
fn robot_check_reports_the_reach_of_the_example_workspace() {
    let toy = repo().join("tests/data/robot/user_robot");
    for (target, expected) in [
        ("fetch", ["top-down: 27 of 27", "from the side: 27 of 27"]),
        ("nextage", ["top-down: 27 of 27", "from the side: 27 of 27"]),
        (
            toy.to_str().unwrap(),
            [
                "top-down: 0 of 27; missed (-0.100, -0.250, 0.000)",
                "and 21 more",
            ],
        ),
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
            .args(["robot", "check", "--samples", "20", target])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{target}: {stdout}");
        assert!(
            stdout.contains("reach of the example workspace"),
            "{target}: {stdout}"
        );
        for part in expected {
            assert!(stdout.contains(part), "{target}: {part} in {stdout}");
        }
    }
}
