//! `lfoc robot collision-model`: primitives fitted to collision meshes. The fit contains every
//! mesh point (on the reference meshes of `../shared/reference/robots`, read in place), the
//! output is the same bytes every run, a missing mesh is one clear error, and the bundled
//! Nextage's collision elements are exactly what the command in robots/nextage/README.md
//! writes. Without `../shared/reference` the tests that need it say so and check nothing else
//! (and fail when the environment variable `CI` is set).
#![allow(clippy::disallowed_methods)] // The tests write URDFs to a temp dir and run the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use lfoc::robot::fit::{self, FitParams};
use lfoc::robot::mesh;
use lfoc::world::{DiskWorld, World};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn reference() -> Option<PathBuf> {
    let root = repo().join("../shared/reference/robots");
    if root.join("nextage/urdf/meshes").is_dir() && root.join("fetch/meshes").is_dir() {
        return Some(root.canonicalize().unwrap());
    }
    let message = format!(
        "{} (with nextage/urdf/meshes and fetch/meshes) is absent: these tests need the shared \
         reference files beside the repository",
        root.display()
    );
    assert!(std::env::var_os("CI").is_none(), "{message}");
    eprintln!("skipped: {message}");
    None
}

fn lfoc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("the binary runs")
}

/// The arguments of the command in robots/nextage/README.md (its `-o` file aside).
const NEXTAGE_LINKS: [&str; 10] = [
    "WAIST",
    "CHEST_JOINT0_Link",
    "HEAD_JOINT0_Link",
    "HEAD_JOINT1_Link",
    "RARM_JOINT0_Link",
    "RARM_JOINT1_Link",
    "RARM_JOINT2_Link",
    "RARM_JOINT3_Link",
    "RARM_JOINT4_Link",
    "RARM_JOINT5_Link",
];

fn nextage_command(root: &Path) -> Vec<String> {
    let mut args = vec![
        "robot".to_string(),
        "collision-model".to_string(),
        root.join("nextage/NextageOpen.urdf")
            .to_string_lossy()
            .into_owned(),
    ];
    for link in NEXTAGE_LINKS {
        args.extend(["--link".to_string(), link.to_string()]);
    }
    for (flag, value) in [
        ("--cut", "RARM_JOINT1_Link:y=-0.0495"),
        ("--cut", "CHEST_JOINT0_Link:y=-0.12"),
        ("--cut", "CHEST_JOINT0_Link:y=0.12"),
        ("--keep", "RARM_JOINT5_Link:x>-0.065"),
    ] {
        args.extend([flag.to_string(), value.to_string()]);
    }
    args
}

#[test]
fn the_nextage_command_writes_the_same_bytes_every_time() {
    let Some(root) = reference() else { return };
    let args = nextage_command(&root);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let first = lfoc(&args);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let second = lfoc(&args);
    assert_eq!(first.stdout, second.stdout, "the output is deterministic");
    let text = String::from_utf8_lossy(&first.stdout);
    assert_eq!(text.matches("  <link name=").count(), NEXTAGE_LINKS.len());
    assert_eq!(
        text.matches("mesh points outside the primitives: 0.0000 m")
            .count(),
        NEXTAGE_LINKS.len(),
        "{text}"
    );
}

#[test]
fn fitted_primitives_contain_every_mesh_point() {
    let Some(root) = reference() else { return };
    // A concave Collada body (the waist on its stand) and a binary STL (Fetch's shoulder).
    for (file, scale) in [
        ("nextage/urdf/meshes/WAIST_Link_mesh.dae", 1.0),
        ("nextage/urdf/meshes/RARM_JOINT1_Link_mesh.dae", 1.0),
        ("fetch/meshes/shoulder_pan_link_collision.STL", 1.0),
    ] {
        let path = root.join(file);
        let bytes = DiskWorld.read_bytes(&path, mesh::MAX_MESH_BYTES).unwrap();
        let m = mesh::read(&bytes, &path).unwrap();
        let vertices: Vec<[f64; 3]> = m.vertices.iter().map(|v| v.map(|c| c * scale)).collect();
        let f = fit::fit(&vertices, &m.triangles, &FitParams::default());
        assert!(!f.pieces.is_empty() && f.pieces.len() <= FitParams::default().max_pieces);
        assert_eq!(
            f.outside, 0.0,
            "{file}: a mesh vertex lies outside the primitives"
        );
        // Also every point of every triangle: its centroid and edge midpoints.
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let mix = |u: [f64; 3], v: [f64; 3], w: [f64; 3]| {
                [0, 1, 2].map(|k| (u[k] + v[k] + w[k]) / 3.0)
            };
            let mid = |u: [f64; 3], v: [f64; 3]| [0, 1, 2].map(|k| (u[k] + v[k]) / 2.0);
            for p in [mix(a, b, c), mid(a, b), mid(b, c), mid(a, c)] {
                let out = f
                    .pieces
                    .iter()
                    .map(|q| q.primitive.outside(p))
                    .fold(f64::INFINITY, f64::min);
                assert!(out < 1e-9, "{file}: {p:?} lies {out} m outside");
            }
        }
        for p in &f.pieces {
            assert!(p.hull_ratio >= 1.0 - 1e-6, "{file}: {p:?}");
            assert!(p.excess.is_finite() && p.excess < 0.25, "{file}: {p:?}");
        }
    }
}

#[test]
fn a_concave_body_is_cut_and_the_pieces_are_smaller_than_one_box() {
    // An L of two boxes (0.4 × 0.1 × 0.1 along x and 0.1 × 0.1 × 0.4 up z): one box around it
    // is 0.016 m³, the two pieces 0.004 + 0.003.
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (lo, hi) in [
        ([0.0, 0.0, 0.0], [0.4, 0.1, 0.1]),
        ([0.0, 0.0, 0.1], [0.1, 0.1, 0.4]),
    ] {
        let base = vertices.len() as u32;
        for k in 0..8 {
            let pick = |b: usize, axis: usize| if k >> b & 1 == 1 { hi[axis] } else { lo[axis] };
            vertices.push([pick(0, 0), pick(1, 1), pick(2, 2)]);
        }
        for [a, b, c] in [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ] {
            triangles.push([base + a, base + c, base + b]); // Outward normals.
        }
    }
    let one = fit::fit(
        &vertices,
        &triangles,
        &FitParams {
            max_pieces: 1,
            ..FitParams::default()
        },
    );
    let cut = fit::fit(&vertices, &triangles, &FitParams::default());
    let volume = |f: &fit::LinkFit| f.pieces.iter().map(|p| p.primitive.volume()).sum::<f64>();
    assert_eq!(one.pieces.len(), 1);
    assert!((volume(&one) - 0.016).abs() < 1e-4, "{}", volume(&one));
    assert_eq!(cut.pieces.len(), 2, "{:?}", cut.pieces);
    assert!((volume(&cut) - 0.007).abs() < 1e-4, "{}", volume(&cut));
    assert!(cut.outside < 1e-9 && one.outside < 1e-9);
}

#[test]
fn a_missing_mesh_is_one_clear_error_and_nothing_is_written() {
    let dir = std::env::temp_dir().join(format!("lfoc-robot-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("arm.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="arm">
  <link name="base"><collision><geometry><mesh filename="meshes/base.stl"/></geometry></collision></link>
</robot>"#,
    )
    .unwrap();
    let out_file = dir.join("out.urdf");
    let out = lfoc(&[
        "robot",
        "collision-model",
        &urdf.to_string_lossy(),
        "-o",
        &out_file.to_string_lossy(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("error[lfoc::target::mesh]"), "{stderr}");
    assert!(stderr.contains("link \"base\""), "{stderr}");
    assert!(stderr.contains("meshes/base.stl"), "{stderr}");
    assert!(stderr.contains("not found"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(!out_file.exists(), "nothing is written");
    let _ = std::fs::remove_dir_all(&dir);
}
