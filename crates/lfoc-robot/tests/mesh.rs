//! The mesh boundary: reading STL (ASCII, binary), OBJ and Collada, the convex approximation and
//! how far it lies outside the mesh, the cache text, and every kind of bad input as one
//! `MeshProblem` (never a panic).

use std::path::{Path, PathBuf};

use lfoc_core::world::{DiskWorld, World};
use lfoc_robot::mesh::{self, HullParams, MeshProblem, TriMesh};
use parry3d_f64::math::Point;
use parry3d_f64::shape::SharedShape;

/// The 12 triangles of an axis-aligned box from `lo` to `hi`, outward-facing.
fn cube(lo: [f64; 3], hi: [f64; 3]) -> Vec<[[f64; 3]; 3]> {
    let v = |i: usize| {
        [
            if i & 1 == 0 { lo[0] } else { hi[0] },
            if i & 2 == 0 { lo[1] } else { hi[1] },
            if i & 4 == 0 { lo[2] } else { hi[2] },
        ]
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    quads
        .iter()
        .flat_map(|q| [[v(q[0]), v(q[1]), v(q[2])], [v(q[0]), v(q[2]), v(q[3])]])
        .collect()
}

fn ascii_stl(triangles: &[[[f64; 3]; 3]]) -> Vec<u8> {
    let mut s = String::from("solid test\n");
    for t in triangles {
        s.push_str("facet normal 0 0 0\nouter loop\n");
        for p in t {
            s.push_str(&format!("vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("endloop\nendfacet\n");
    }
    s.push_str("endsolid test\n");
    s.into_bytes()
}

fn binary_stl(triangles: &[[[f64; 3]; 3]], declared: u32) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend(declared.to_le_bytes());
    for t in triangles {
        b.extend([0u8; 12]);
        for p in t {
            for c in p {
                b.extend((*c as f32).to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

fn approximate(
    bytes: &[u8],
    name: &str,
    scale: [f64; 3],
) -> Result<mesh::Approximation, MeshProblem> {
    let m = mesh::read(bytes, Path::new(name))?;
    mesh::approximate(&m, scale, &HullParams::default())
}

/// The largest distance (m) of a mesh vertex outside every piece: 0 when the pieces contain
/// the mesh.
fn uncovered(m: &TriMesh, scale: [f64; 3], pieces: &[Vec<[f64; 3]>]) -> f64 {
    let shapes: Vec<SharedShape> = pieces
        .iter()
        .map(|p| {
            let pts: Vec<Point<f64>> = p.iter().map(|v| Point::new(v[0], v[1], v[2])).collect();
            SharedShape::convex_hull(&pts).expect("a piece has volume")
        })
        .collect();
    m.vertices
        .iter()
        .map(|v| {
            let p = Point::new(v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]);
            shapes
                .iter()
                .map(|s| s.distance_to_local_point(&p, true))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_box_reads_alike_from_ascii_and_binary_stl_and_obj() {
    let tris = cube([-0.1, -0.2, -0.3], [0.1, 0.2, 0.3]);
    let obj = "v -100 -200 -300\nv 100 -200 -300\nv -100 200 -300\nv 100 200 -300\n\
               v -100 -200 300\nv 100 -200 300\nv -100 200 300\nv 100 200 300\n\
               f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    for (bytes, name, scale) in [
        (ascii_stl(&tris), "box.stl", [1.0; 3]),
        (binary_stl(&tris, 12), "box.STL", [1.0; 3]),
        (obj.as_bytes().to_vec(), "box.obj", [0.001; 3]),
    ] {
        let a = approximate(&bytes, name, scale).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(a.pieces.len(), 1, "{name}");
        assert_eq!(
            a.pieces[0].len(),
            8,
            "{name}: a box's hull has its 8 corners"
        );
        assert!(
            a.excess < 1e-6,
            "{name}: a convex mesh is its own hull ({})",
            a.excess
        );
        assert_eq!((a.open_edges, a.non_manifold_edges), (0, 0), "{name}");
        for p in &a.pieces[0] {
            assert!(
                (p[0].abs() - 0.1).abs() < 1e-6 && (p[2].abs() - 0.3).abs() < 1e-6,
                "{p:?}"
            );
        }
    }
}

#[test]
fn a_concave_mesh_is_decomposed_and_the_pieces_still_contain_it() {
    // Two 0.1 m cubes 0.5 m apart: the hull spans the gap, 0.25 m from either.
    let mut tris = cube([0.0; 3], [0.1; 3]);
    tris.extend(cube([0.6, 0.0, 0.0], [0.7, 0.1, 0.1]));
    let bytes = ascii_stl(&tris);
    let m = mesh::read(&bytes, Path::new("dumbbell.stl")).unwrap();
    let a = mesh::approximate(&m, [1.0; 3], &HullParams::default()).unwrap();
    assert!(
        a.hull_excess > 0.2,
        "the hull lies far outside: {}",
        a.hull_excess
    );
    assert!(a.pieces.len() >= 2, "decomposed: {} pieces", a.pieces.len());
    assert!(
        a.excess <= HullParams::default().max_excess,
        "the pieces lie at most max_excess outside: {}",
        a.excess
    );
    assert!(uncovered(&m, [1.0; 3], &a.pieces) < 1e-6);
}

#[test]
fn bad_meshes_are_one_problem_each() {
    let tris = cube([0.0; 3], [0.1; 3]);
    let flat = [[[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0]]];
    let cases: Vec<(Vec<u8>, &str, [f64; 3], &str)> = vec![
        (Vec::new(), "empty.stl", [1.0; 3], "the file is empty"),
        (
            b"solid x\nendsolid x\n".to_vec(),
            "none.stl",
            [1.0; 3],
            "no triangles",
        ),
        (
            b"\x00\x01garbage".to_vec(),
            "junk.dae",
            [1.0; 3],
            "not a readable",
        ),
        (
            b"<COLLADA><oops".to_vec(),
            "broken.dae",
            [1.0; 3],
            "not a readable",
        ),
        (
            binary_stl(&tris, 10_000_000),
            "huge.stl",
            [1.0; 3],
            "10000000 triangles",
        ),
        (
            binary_stl(&tris, 13),
            "short.stl",
            [1.0; 3],
            "declares 13 triangles",
        ),
        (ascii_stl(&flat), "flat.stl", [1.0; 3], "flat mesh"),
        (ascii_stl(&tris), "big.stl", [1000.0; 3], "m across"),
        (ascii_stl(&tris), "tiny.stl", [1e-6; 3], "m across"),
        (ascii_stl(&tris), "zero.stl", [1.0, 0.0, 1.0], "m across"),
        (
            b"v 0 0 0\nv 1 0 0\nf 1 2 9\n".to_vec(),
            "bad.obj",
            [1.0; 3],
            "",
        ),
    ];
    for (bytes, name, scale, expected) in cases {
        let e = approximate(&bytes, name, scale).expect_err(name);
        assert!(e.to_string().contains(expected), "{name}: {e}");
    }
}

#[test]
fn the_cache_text_round_trips_and_the_key_follows_content_and_parameters() {
    let tris = cube([0.0; 3], [0.1; 3]);
    let bytes = ascii_stl(&tris);
    let a = approximate(&bytes, "c.stl", [1.0; 3]).unwrap();
    assert_eq!(mesh::decode(&mesh::encode(&a)), Some(a.clone()));
    assert_eq!(mesh::decode("lfoc-hull 0\n"), None);
    assert_eq!(
        mesh::decode(&mesh::encode(&a).replace("piece 8", "piece 9")),
        None
    );
    let p = HullParams::default();
    let key = mesh::cache_key(&bytes, [1.0; 3], &p);
    assert_eq!(key.len(), 32);
    assert_eq!(key, mesh::cache_key(&bytes, [1.0; 3], &p));
    assert_ne!(key, mesh::cache_key(&bytes, [1.0, 1.0, 0.5], &p));
    assert_ne!(key, mesh::cache_key(&bytes[1..], [1.0; 3], &p));
    let q = HullParams {
        max_excess: 0.01,
        ..p
    };
    assert_ne!(key, mesh::cache_key(&bytes, [1.0; 3], &q));
}

/// The reference meshes of `../shared/reference/robots` (Fetch STL, Nextage Collada), when the
/// checkout has them: every one approximates, the pieces contain every vertex, and the
/// approximation's sampled excess is reported and bounded.
#[test]
fn every_reference_mesh_approximates_within_its_bound() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/reference/robots");
    let dirs = [root.join("fetch/meshes"), root.join("nextage/urdf/meshes")];
    if !dirs.iter().all(|d| d.is_dir()) {
        let message = format!("{} is absent", root.display());
        assert!(std::env::var_os("CI").is_none(), "{message}");
        eprintln!("skipped: {message}");
        return;
    }
    // Meshes whose approximation lies further than BOUND outside, listed so that the list stays
    // true (the test fails when one of them meets the bound). Nextage's waist and stand was
    // here (one hull, 0.23 m out) while mesh-loader's merge scrambled its 4 geometries' faces;
    // read apart and merged by lfoc it decomposes to 0.135 m.
    const BOUND: f64 = 0.14;
    const KNOWN_COARSE: &[&str] = &[];
    let mut coarse = Vec::new();
    let mut count = 0;
    for dir in dirs {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for path in files {
            let bytes = DiskWorld.read_bytes(&path, mesh::MAX_MESH_BYTES).unwrap();
            let m = mesh::read(&bytes, &path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let a = mesh::approximate(&m, [1.0; 3], &HullParams::default())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let name = path.file_name().unwrap().to_string_lossy();
            let out = uncovered(&m, [1.0; 3], &a.pieces);
            assert!(
                out < mesh::CONTAINMENT_TOLERANCE,
                "{name}: a vertex is {out} m outside"
            );
            assert!(a.excess <= a.hull_excess, "{name}");
            eprintln!(
                "{name}: {} triangles, {} piece(s), {:.4} m outside (hull {:.4} m)",
                a.triangles,
                a.pieces.len(),
                a.excess,
                a.hull_excess
            );
            if a.excess >= BOUND {
                coarse.push(name.to_string());
            }
            if a.hull_excess <= HullParams::default().max_excess {
                assert_eq!(a.pieces.len(), 1, "{name}: a close hull is kept");
            }
            count += 1;
        }
    }
    assert_eq!(count, 23 + 16);
    assert_eq!(
        coarse, KNOWN_COARSE,
        "meshes further than {BOUND} m outside"
    );
}
