//! Seeded mutation harness (issue 15, item 7): the stable-toolchain stand-in for the fuzz
//! targets, kept in the normal suite. Each test mutates real inputs with a fixed seed (cut a
//! run of characters, insert a troublesome piece, duplicate a run) and feeds them to one
//! reader: parse + check, compile, the import JSON readers and observe's recording reader.
//! Every result must be a value or diagnostics whose labels lie inside the text, and rendering
//! them must not panic. A panic anywhere fails the test with the seed's iteration in the name
//! of the input. `LFOC_MUTATIONS=N` raises the number of mutations per input for longer runs;
//! `LFOC_FUZZ_SECONDS=S` instead mutates each input for S seconds (a time-boxed long run, as
//! fuzz/README.md reports; the default suite is count-bound and deterministic).
#![allow(clippy::disallowed_methods)]

use std::path::{Path, PathBuf};

use lfoc::cli::render;
use lfoc::diag::Diagnostic;
use lfoc::import::{self, Format};
use lfoc::library::Library;
use lfoc::lower::pipeline::{compile_with, Options};
use lfoc::observe;
use lfoc::retarget::Retargeter;
use lfoc::rng::SplitMix64;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Pieces that have broken readers before: brackets, quotes, numbers at the edge of `f64`,
/// non-ASCII, a BOM, control characters.
const PIECES: [&str; 20] = [
    ",", "\"", "}", "{", "]", "[", "(", ")", ";", "é", "\u{feff}", "\u{1b}", "null", "1e308",
    "1e-300", "-0", "NaN", "\n", "//", "[[[[",
];

/// How many mutations of one input to run: `default`, `LFOC_MUTATIONS`, or as many as fit in
/// `LFOC_FUZZ_SECONDS` (the count then grows until the time is spent).
struct Budget {
    count: usize,
    until: Option<std::time::Instant>,
}

impl Budget {
    /// Whether mutation `i` (0-based) of this input runs.
    fn more(&self, i: usize) -> bool {
        match self.until {
            Some(until) => std::time::Instant::now() < until,
            None => i < self.count,
        }
    }
}

fn mutations(default: usize) -> Budget {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    Budget {
        count: env("LFOC_MUTATIONS").map_or(default, |n| n as usize),
        until: env("LFOC_FUZZ_SECONDS")
            .map(|s| std::time::Instant::now() + std::time::Duration::from_secs(s)),
    }
}

/// One to three edits of `text` drawn from `rng`.
fn mutate(text: &str, rng: &mut SplitMix64) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for _ in 0..1 + rng.below(3) {
        let at = rng.below(chars.len().max(1));
        match rng.below(3) {
            0 if !chars.is_empty() => {
                let end = (at + 1 + rng.below(12)).min(chars.len());
                chars.drain(at..end);
            }
            1 | 0 => {
                let piece = PIECES[rng.below(PIECES.len())];
                for (k, c) in piece.chars().enumerate() {
                    chars.insert((at + k).min(chars.len()), c);
                }
            }
            _ => {
                let end = (at + 1 + rng.below(40)).min(chars.len());
                let copy: Vec<char> = chars[at.min(end)..end].to_vec();
                for (k, c) in copy.into_iter().enumerate() {
                    chars.insert(end + k, c);
                }
            }
        }
    }
    chars.into_iter().collect()
}

/// Labels inside the text on character boundaries, and both renderings complete.
fn assert_renders(what: &str, text: &str, diagnostics: &[Diagnostic]) {
    for d in diagnostics {
        for l in &d.labels {
            assert!(
                l.span.start <= l.span.end
                    && l.span.end <= text.len()
                    && text.is_char_boundary(l.span.start)
                    && text.is_char_boundary(l.span.end),
                "{what}: label {:?} outside the text ({} bytes): {}",
                l.span,
                text.len(),
                d.message
            );
        }
    }
    let _ = render::human(Path::new("m"), text, diagnostics);
    let _ = render::document(Path::new("m"), text, diagnostics);
}

fn examples() -> Vec<(String, String)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "lfo"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(p).unwrap())
        })
        .collect()
}

#[test]
fn mutated_programs_parse_and_check_without_panicking() {
    let library = Library::standard();
    let mut rng = SplitMix64::new(15);
    let mut runs = 0;
    for (name, text) in examples() {
        let budget = mutations(200);
        for i in (0..).take_while(|&i| budget.more(i)) {
            let mutated = mutate(&text, &mut rng);
            let what = format!("{name} mutation {i}");
            let (diagnostics, _) = lfoc::cli::check::check_text(&mutated, &library, true);
            assert_renders(&what, &mutated, &diagnostics);
            runs += 1;
        }
    }
    println!("{runs} mutated programs checked");
}

/// Compiling is the slow reader: few mutations, on the shortest examples, one test each (so
/// that the harness runs them side by side), each with its own seed.
fn mutated_example_compiles_or_fails_without_panicking(example: &str, seed: u64) {
    let target = Target::load(&DiskWorld, "fetch").unwrap();
    let mut retargeter = Retargeter::new(target).unwrap();
    let mut rng = SplitMix64::new(seed);
    let (mut compiled, mut runs) = (0, 0);
    for (name, text) in examples().into_iter().filter(|(n, _)| n == example) {
        let budget = mutations(12);
        for i in (0..).take_while(|&i| budget.more(i)) {
            let mutated = mutate(&text, &mut rng);
            let what = format!("{name} mutation {i}");
            match compile_with(&mutated, &mut retargeter, &Options::default()) {
                Ok(_) => compiled += 1,
                Err(diagnostics) => assert_renders(&what, &mutated, &diagnostics),
            }
            runs += 1;
        }
    }
    assert!(runs > 0, "no example named {example}");
    println!("{compiled} of {runs} mutated programs compiled");
}

#[test]
fn mutated_place_on_plate_compiles_or_fails_without_panicking() {
    mutated_example_compiles_or_fails_without_panicking("place_on_plate", 16);
}

#[test]
fn mutated_drawer_compiles_or_fails_without_panicking() {
    mutated_example_compiles_or_fails_without_panicking("drawer", 17);
}

#[test]
fn mutated_plans_import_or_fail_without_panicking() {
    let library = Library::standard();
    let plan =
        std::fs::read_to_string(Path::new(ROOT).join("tests/data/import/ites_place_on_plate.json"))
            .unwrap();
    let mut rng = SplitMix64::new(17);
    let mut runs = 0;
    let budget = mutations(150);
    for i in (0..).take_while(|&i| budget.more(i)) {
        let mutated = mutate(&plan, &mut rng);
        for format in [Format::ChatGpt, Format::Gpt4v, Format::Ites] {
            let what = format!("{format:?} mutation {i}");
            match import::import(format, "m.json", &mutated, None, &library) {
                Ok(imported) => assert_renders(&what, &mutated, &imported.warnings),
                Err(diagnostics) => assert_renders(&what, &mutated, &diagnostics),
            }
            runs += 1;
        }
    }
    println!("{runs} mutated plans imported");
}

/// A small Azure Kinect body-tracking file (docs/observe.md): five frames of one body.
fn recording() -> String {
    let joint =
        |k: usize, f: usize| format!("[{}.5, {}.25, {}.0]", 10 * k + f, -5 * k as i64, 900 + k);
    let frames: Vec<String> = (0..5)
        .map(|f| {
            let positions: Vec<String> = (0..32).map(|k| joint(k, f)).collect();
            let orientations = vec!["[1.0, 0.0, 0.0, 0.0]"; 32].join(", ");
            format!(
                "{{\"frame_id\": {f}, \"timestamp_usec\": {}, \"bodies\": [{{\"body_id\": 1, \
                 \"joint_positions\": [{}], \"joint_orientations\": [{orientations}]}}]}}",
                f * 33_333,
                positions.join(", ")
            )
        })
        .collect();
    format!("{{\"frames\": [{}]}}", frames.join(",\n"))
}

#[test]
fn mutated_recordings_read_or_fail_without_panicking() {
    let text = recording();
    observe::recording::parse(&text).expect("the unmutated recording reads");
    let mut rng = SplitMix64::new(18);
    let mut runs = 0;
    let budget = mutations(300);
    for i in (0..).take_while(|&i| budget.more(i)) {
        let mutated = mutate(&text, &mut rng);
        if let Err(d) = observe::recording::parse(&mutated) {
            assert_renders(&format!("recording mutation {i}"), &mutated, &[d]);
        }
        runs += 1;
    }
    println!("{runs} mutated recordings read");
}

/// A unit tetrahedron (0.1 m) in each mesh format lfoc reads: ASCII and binary STL, OBJ, and
/// Collada, each with its file name (the extension picks the reader).
fn meshes() -> Vec<(&'static str, Vec<u8>)> {
    let v = [
        [0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.0, 0.1],
    ];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut ascii = String::from("solid t\n");
    let mut binary = vec![0u8; 80];
    binary.extend_from_slice(&(faces.len() as u32).to_le_bytes());
    for f in faces {
        ascii.push_str(" facet normal 0 0 0\n  outer loop\n");
        binary.extend_from_slice(&[0u8; 12]);
        for k in f {
            let p: [f64; 3] = v[k];
            ascii.push_str(&format!("   vertex {} {} {}\n", p[0], p[1], p[2]));
            for x in p {
                binary.extend_from_slice(&(x as f32).to_le_bytes());
            }
        }
        ascii.push_str("  endloop\n endfacet\n");
        binary.extend_from_slice(&[0u8; 2]);
    }
    ascii.push_str("endsolid t\n");
    let mut obj = String::new();
    for p in v {
        obj.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for f in faces {
        obj.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    let dae = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries>
    <geometry id="g"><mesh>
      <source id="p"><float_array id="pa" count="12">0 0 0 0.1 0 0 0 0.1 0 0 0 0.1</float_array>
        <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
      </source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
"##;
    vec![
        ("t.stl", ascii.into_bytes()),
        ("b.stl", binary),
        ("t.obj", obj.into_bytes()),
        ("t.dae", dae.as_bytes().to_vec()),
    ]
}

/// Byte pieces that have broken mesh readers: counts and indices at their limits, non-finite
/// and huge numbers, a truncated tag, NUL and non-UTF-8 bytes.
const MESH_PIECES: [&[u8]; 12] = [
    b"\xff\xff\xff\xff",
    b"\x00",
    b"\xc3(",
    b"nan",
    b"1e308",
    b"-1",
    b"4294967295",
    b"<",
    b"</mesh>",
    b"f 1 1 9999999\n",
    b"vertex 1e30 0 0\n",
    b"solid",
];

/// One to three byte edits of `bytes`: cut a run, insert a piece, duplicate a run, or
/// overwrite one byte.
fn mutate_bytes(bytes: &[u8], rng: &mut SplitMix64) -> Vec<u8> {
    let mut out = bytes.to_vec();
    for _ in 0..1 + rng.below(3) {
        let at = rng.below(out.len().max(1)).min(out.len());
        match rng.below(4) {
            0 if !out.is_empty() => {
                let end = (at + 1 + rng.below(16)).min(out.len());
                out.drain(at..end);
            }
            1 | 0 => {
                let piece = MESH_PIECES[rng.below(MESH_PIECES.len())];
                out.splice(at..at, piece.iter().copied());
            }
            2 => {
                let end = (at + 1 + rng.below(60)).min(out.len());
                let copy = out[at..end].to_vec();
                out.splice(end..end, copy);
            }
            _ if at < out.len() => out[at] = rng.below(256) as u8,
            _ => out.push(rng.below(256) as u8),
        }
    }
    out
}

/// The mesh readers' boundary (issue 14's fuzz target `fuzz/fuzz_targets/mesh_read.rs`, on the
/// stable toolchain): every mutated mesh is a mesh, whose approximation is pieces or a problem,
/// or a problem with a message; never a panic.
#[test]
fn mutated_meshes_read_or_fail_without_panicking() {
    use lfoc::robot::mesh::{self, HullParams};
    let mut rng = SplitMix64::new(14);
    let mut runs = 0;
    let mut read = 0;
    for (name, bytes) in meshes() {
        let m = mesh::read(&bytes, Path::new(name))
            .unwrap_or_else(|e| panic!("{name}: the unmutated mesh does not read: {e}"));
        mesh::approximate(&m, [1.0; 3], &HullParams::default())
            .unwrap_or_else(|e| panic!("{name}: the unmutated mesh does not approximate: {e}"));
        let budget = mutations(500);
        for i in (0..).take_while(|&i| budget.more(i)) {
            let mutated = mutate_bytes(&bytes, &mut rng);
            match mesh::read(&mutated, Path::new(name)) {
                Ok(m) => {
                    read += 1;
                    if m.triangles.len() <= 200 {
                        if let Err(e) = mesh::approximate(&m, [1.0; 3], &HullParams::default()) {
                            assert!(!e.to_string().is_empty(), "{name} mutation {i}");
                        }
                    }
                }
                Err(e) => assert!(!e.to_string().is_empty(), "{name} mutation {i}"),
            }
            runs += 1;
        }
    }
    println!("{runs} mutated meshes, {read} read as meshes");
}
