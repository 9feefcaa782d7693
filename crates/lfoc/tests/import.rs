//! The importers' tests (`lfoc::import`), one helper per question:
//! - every real plan in `../shared/reference/external/` imports into a program that parses and
//!   is in canonical form; the programs are snapshot (skipped, with a message, when the
//!   folder is absent);
//! - the ChatGPT shelf plan with `tests/data/import/shelf_scene.lfo` imports with no hole,
//!   every point inside the examples' workspace;
//!   and checks clean (`import::check`), and the program compiles on Fetch;
//! - mutated plans (steps swapped, dropped, doubled), generated here from the shelf plan,
//!   still import, the snapshot shows which step each task came from, and the checker rejects
//!   each with the codes its physics calls for, every diagnostic noting its plan step (the
//!   rendered diagnostics are snapshot);
//! - bad input (not JSON, not the named format, an unknown action, an object absent from the
//!   scene) is one diagnostic, rendered and snapshot with its source;
//! - an ITES sequence written for this test (values, inheritance, a camera-frame value, END);
//! - the `lfoc import` binary's exit codes and its `-o` file (a program with holes is written
//!   and exits 1; one the checker rejects otherwise is not written).

// A test harness reads its data files and writes scratch files directly; the pure-core rule is
// for the library.
#![allow(clippy::disallowed_methods)]

use lfoc::rng::SplitMix64;
use std::path::{Path, PathBuf};
use std::process::Command;

use lfoc::cli::render;
use lfoc::diag::Diagnostic;
use lfoc::import::{self, error, Format, Imported};
use lfoc::library::Library;
use lfoc::lower::pipeline as compile;
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::syntax::{self, ast};
use lfoc::world::DiskWorld;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared");
const SHELF: &str = "chatgpt_robot_manipulation_prompts/task_decomposition/shelf/0.json";

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The external plans folder, or `None` (with the reason printed) when it is absent.
fn external() -> Option<PathBuf> {
    let dir = PathBuf::from(SHARED).join("reference/external");
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "skipped: {} is absent (the shared reference files are not checked out here)",
            dir.display()
        );
        None
    }
}

fn json_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("dir entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            json_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "json") {
            out.push(p);
        }
    }
}

/// The format of an external file, from its top folder.
fn format_of(rel: &str) -> Format {
    match rel.split('/').next() {
        Some(d) if d.starts_with("chatgpt") => Format::ChatGpt,
        Some(d) if d.starts_with("gpt4v") => Format::Gpt4v,
        Some(d) if d.starts_with("ites") => Format::Ites,
        other => panic!("no importer for the folder {other:?}"),
    }
}

fn scene(rel: &str) -> ast::Scene {
    scene_text(&read(&PathBuf::from(ROOT).join(rel)))
}

fn scene_text(text: &str) -> ast::Scene {
    let (program, diagnostics) = syntax::parse(text, &Library::standard());
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
    program.scene.expect("a scene block")
}

fn import(
    format: Format,
    name: &str,
    text: &str,
    scene: Option<&ast::Scene>,
) -> Result<Imported, Vec<Diagnostic>> {
    import::import(format, name, text, scene, &Library::standard())
}

/// The program is what `lfoc fmt` prints and names only the holes the warnings report.
fn assert_well_formed(imported: &Imported, what: &str) {
    let library = Library::standard();
    let (program, diagnostics) = syntax::parse(&imported.text, &library);
    assert!(diagnostics.is_empty(), "{what}: {diagnostics:#?}");
    assert_eq!(
        syntax::format(&program, &library),
        imported.text,
        "{what}: not canonical"
    );
    assert_eq!(imported.origins.len(), program.tasks.len(), "{what}");
    let warned: Vec<String> = imported
        .warnings
        .iter()
        .filter(|d| d.code == error::HOLE)
        .map(|d| d.message.clone())
        .collect();
    let holes = imported.holes();
    assert_eq!(
        warned.len(),
        holes.len(),
        "{what}: {warned:#?} vs {holes:?}"
    );
    for (h, w) in holes.iter().zip(&warned) {
        assert!(
            w.contains(&format!("`{h}`")),
            "{what}: {w} does not name {h}"
        );
    }
    // Every task's origin comment is in the text, just before it.
    for step in &imported.origins {
        assert!(
            imported.text.contains(&format!("// {}", step.describe())),
            "{what}: no comment for {}",
            step.describe()
        );
    }
}

#[test]
fn every_external_plan_imports() {
    let Some(dir) = external() else { return };
    let mut files = Vec::new();
    json_files(&dir, &mut files);
    assert!(
        files.len() >= 20,
        "only {} files under {}",
        files.len(),
        dir.display()
    );
    for path in files {
        let rel = path
            .strip_prefix(&dir)
            .expect("under the folder")
            .to_string_lossy()
            .replace('\\', "/");
        let imported = import(format_of(&rel), &rel, &read(&path), None)
            .unwrap_or_else(|d| panic!("{rel}: {d:#?}"));
        assert_well_formed(&imported, &rel);
        let name = rel.trim_end_matches(".json").replace('/', "__");
        insta::assert_snapshot!(format!("external__{name}"), imported.text);
    }
}

#[test]
fn the_shelf_plan_with_its_scene_imports_without_holes() {
    let Some(dir) = external() else { return };
    let scene = scene("tests/data/import/shelf_scene.lfo");
    let imported = import(
        Format::ChatGpt,
        SHELF,
        &read(&dir.join(SHELF)),
        Some(&scene),
    )
    .unwrap_or_else(|d| panic!("{d:#?}"));
    assert_well_formed(&imported, SHELF);
    assert!(imported.holes().is_empty(), "{:?}", imported.holes());
    assert!(imported.warnings.is_empty(), "{:#?}", imported.warnings);
    // Eight steps; the first move_hand is the grasp's approach.
    let steps: Vec<usize> = imported.origins.iter().map(|s| s.index).collect();
    assert_eq!(steps, [1, 2, 3, 4, 5, 6, 7]);
    let keywords: Vec<&str> = imported
        .program
        .tasks
        .iter()
        .map(|t| t.keyword.name.as_str())
        .collect();
    assert_eq!(
        keywords,
        ["grasp", "ptg11", "stg12", "stg12", "stg12", "ptg13", "release"]
    );
    // Every point the importer derived lies in the examples' workspace in x and y; in z up to
    // 0.40 m: the scene's top board is at z 0.27 to leave the Shadow hand room around the juice,
    // and the carry over it is 3 cm above the 20 cm carton's landing height (shelf_scene.lfo).
    for task in &imported.program.tasks {
        if let Some(ast::Value::Points(list)) = task.param("points").map(|p| &p.value) {
            for p in &list.points {
                let v = p.si();
                assert!(
                    (-0.10..=0.15).contains(&v.x)
                        && (-0.25..=0.20).contains(&v.y)
                        && (0.0..=0.40).contains(&v.z),
                    "{v:?} outside the workspace"
                );
            }
        }
    }
    insta::assert_snapshot!("shelf_with_scene", imported.text);
}

/// An edit of a plan's step list.
type Edit = fn(&mut Vec<serde_json::Value>);

/// The shelf plan with its task sequence (and instructions) rearranged by `edit`.
fn mutated(text: &str, edit: impl Fn(&mut Vec<serde_json::Value>)) -> String {
    let mut plan: serde_json::Value = serde_json::from_str(text).expect("the shelf plan is JSON");
    for key in ["task_sequence", "step_instructions"] {
        let list = plan["task_cohesion"][key].as_array_mut().expect("an array");
        edit(list);
    }
    serde_json::to_string_pretty(&plan).expect("serialises")
}

#[test]
fn mutated_shelf_plans_import_and_keep_their_steps() {
    let Some(dir) = external() else { return };
    let text = read(&dir.join(SHELF));
    let scene = scene("tests/data/import/shelf_scene.lfo");
    // What each mutation does to the physics, for the checker: carrying before the pick-up
    // moves the juice while it rests on the board; without the place the release is in mid-air;
    // a doubled grasp grasps while holding.
    // The checker's codes (deduplicated, sorted) for each.
    let cases: [(&str, Edit, &str, &[&str]); 4] = [
        (
            "swap_detach_and_move",
            |l| l.swap(2, 3),
            "stg12",
            &["lfoc::check::does-not-detach", "lfoc::check::not-free"],
        ),
        (
            "drop_detach",
            |l| {
                l.remove(2);
            },
            "stg12",
            &["lfoc::check::not-free"],
        ),
        (
            "drop_attach",
            |l| {
                l.remove(6);
            },
            "release",
            &["lfoc::check::would-fall"],
        ),
        (
            "double_grasp",
            |l| {
                let g = l[1].clone();
                l.insert(2, g);
            },
            "grasp",
            &["lfoc::check::hand-not-empty"],
        ),
    ];
    let library = Library::standard();
    for (name, edit, changed, codes) in cases {
        let plan = mutated(&text, edit);
        let imported = import(Format::ChatGpt, name, &plan, Some(&scene))
            .unwrap_or_else(|d| panic!("{name}: {d:#?}"));
        assert_well_formed(&imported, name);
        assert!(
            imported
                .program
                .tasks
                .iter()
                .any(|t| t.keyword.name == changed),
            "{name}"
        );
        insta::assert_snapshot!(format!("mutated__{name}"), imported.text);

        let verdict = import::check(&imported, name, &library);
        let mut found: Vec<&str> = verdict
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect();
        found.sort_unstable();
        found.dedup();
        assert_eq!(found, codes, "{name}: {:#?}", verdict.diagnostics);
        assert!(!verdict.is_clean() && !verdict.to_finish, "{name}");
        // Every diagnostic on a task says which plan step it came from.
        for d in &verdict.diagnostics {
            assert!(
                d.notes
                    .iter()
                    .any(|n| n.starts_with(&format!("from the plan {name}, step "))),
                "{name}: no plan step on {d:#?}"
            );
        }
        let rendered = render::human(
            Path::new(&format!("{name}.lfo")),
            &imported.text,
            &verdict.diagnostics,
        );
        insta::assert_snapshot!(format!("mutated__{name}__checked"), rendered);
    }
}

#[test]
fn the_shelf_plan_checks_clean_and_compiles_on_both_robots() {
    let Some(dir) = external() else { return };
    let library = Library::standard();
    let scene = scene("tests/data/import/shelf_scene.lfo");
    let imported = import(
        Format::ChatGpt,
        SHELF,
        &read(&dir.join(SHELF)),
        Some(&scene),
    )
    .unwrap_or_else(|d| panic!("{d:#?}"));
    let verdict = import::check(&imported, SHELF, &library);
    assert!(verdict.diagnostics.is_empty(), "{:#?}", verdict.diagnostics);
    assert!(verdict.is_clean() && verdict.to_finish);
    for (target, first_joint) in [("fetch", "shoulder_pan_joint"), ("nextage", "RARM_JOINT0")] {
        let mut retargeter =
            Retargeter::new(Target::load(&DiskWorld, target).expect("the bundled target loads"))
                .expect("the target's arm chain");
        let output = compile::compile_with(
            &imported.text,
            &mut retargeter,
            &compile::Options::default(),
        )
        .unwrap_or_else(|d| panic!("{target}: {d:#?}"));
        let trajectory = output.trajectory.as_ref().expect("a trajectory is emitted");
        assert!(trajectory.waypoint_times().len() > 1 && trajectory.duration() > 0.0);
        assert!(trajectory.joint_names().iter().any(|j| j == first_joint));
        assert!(output
            .text()
            .starts_with("{\"format\":\"lfoc.trajectory/1\""));
        // Collision-free: the clearance summary is there and positive.
        let clearance = output.clearance.as_ref().expect("checked");
        let minimum = clearance
            .minimum()
            .and_then(|c| c.distance)
            .expect("a distance");
        assert!(minimum > 0.0, "{target}: {minimum}");
    }
}

/// Import text that must fail, and render the one diagnostic with its source.
fn rejected(
    format: Format,
    name: &str,
    text: &str,
    scene: Option<&ast::Scene>,
) -> (String, String) {
    let diagnostics = match import(format, name, text, scene) {
        Ok(imported) => panic!("{name} imported:\n{}", imported.text),
        Err(d) => d,
    };
    assert_eq!(diagnostics.len(), 1, "{name}: {diagnostics:#?}");
    let rendered = render::human(Path::new(name), text, &diagnostics);
    (diagnostics[0].code.to_owned(), rendered)
}

#[test]
fn bad_input_is_one_diagnostic_that_says_where() {
    let not_json = "{\n  \"task_cohesion\": {\n    \"task_sequence\": [\"move_hand()\",]\n  }\n}\n";
    let (code, out) = rejected(Format::ChatGpt, "trailing_comma.json", not_json, None);
    assert_eq!(code, error::NOT_JSON);
    assert!(out.contains("line 3, column 37"), "{out}");
    insta::assert_snapshot!("bad__not_json", out);

    let ites_template =
        r#"{"_task": "GRASP", "grasp_type": {"value": null, "default": "UNKNOWN"}}"#;
    let (code, out) = rejected(Format::ChatGpt, "grasp_template.json", ites_template, None);
    assert_eq!(code, error::NOT_FORMAT);
    insta::assert_snapshot!("bad__not_the_named_format", out);

    let gpt4v_as_ites = r#"{"task_cohesion": {"task_sequence": ["Grab(<can>)"]}}"#;
    let (code, _) = rejected(Format::Ites, "gpt4v_plan.json", gpt4v_as_ites, None);
    assert_eq!(code, error::NOT_FORMAT);

    let ites_unknown =
        r#"{"task_models": [{"_task": "GRASP"}, {"_task": "PTG99"}, {"_task": "END"}]}"#;
    let (code, out) = rejected(Format::Ites, "ptg99.json", ites_unknown, None);
    assert_eq!(code, error::UNKNOWN_ACTION);
    assert!(
        out.contains("PTG99") && out.contains("GRASP, PTG11"),
        "{out}"
    );

    let Some(dir) = external() else { return };
    let shelf = read(&dir.join(SHELF));
    let unknown = shelf.replacen("\"move_object()\"", "\"fly_object()\"", 1);
    let (code, out) = rejected(Format::ChatGpt, "fly.json", &unknown, None);
    assert_eq!(code, error::UNKNOWN_ACTION);
    assert!(
        out.contains("step 3") && out.contains("wipe_on_plane"),
        "{out}"
    );
    insta::assert_snapshot!("bad__unknown_action", out);

    let scene_text_without_juice: String =
        read(&PathBuf::from(ROOT).join("tests/data/import/shelf_scene.lfo"))
            .lines()
            .filter(|l| !l.trim_start().starts_with("juice"))
            .collect::<Vec<_>>()
            .join("\n");
    let no_juice = scene_text(&scene_text_without_juice);
    let (code, out) = rejected(Format::ChatGpt, "shelf.json", &shelf, Some(&no_juice));
    assert_eq!(code, error::ABSENT);
    assert!(out.contains("`juice`"), "{out}");
    insta::assert_snapshot!("bad__absent_from_scene", out);
}

#[test]
fn an_ites_sequence_uses_values_inheritance_and_the_scene() {
    let rel = "tests/data/import/ites_place_on_plate.json";
    let text = read(&PathBuf::from(ROOT).join(rel));
    let scene = scene("examples/place_on_plate.lfo");
    let imported =
        import(Format::Ites, rel, &text, Some(&scene)).unwrap_or_else(|d| panic!("{d:#?}"));
    assert_well_formed(&imported, rel);
    let tasks = &imported.program.tasks;
    // PTG11 inherits its start from the grasp's end; its distance is |detach_direction|.
    let lift = &tasks[1];
    assert_eq!(lift.keyword.name, "ptg11");
    match lift.param("start").map(|p| &p.value) {
        Some(ast::Value::Position(v)) => {
            assert_eq!(v.si(), lfoc::geometry::Vec3::new(0.0, -0.1, 0.1))
        }
        other => panic!("start: {other:?}"),
    }
    match lift.param("distance").map(|p| &p.value) {
        Some(ast::Value::Quantity(q)) => assert!((q.si() - 0.1).abs() < 1e-12),
        other => panic!("distance: {other:?}"),
    }
    // The place names no surface: the plate under the via point is found in the scene.
    assert!(
        imported.text.contains("ptg13 onto plate surface +z"),
        "{}",
        imported.text
    );
    // The release's end is in the camera frame: a hole, reported by name.
    assert_eq!(imported.holes(), ["end_step4"]);
    insta::assert_snapshot!("ites_place_on_plate", imported.text);
}

// ---------------------------------------------------------------------------------------------
// The binary

fn lfoc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("lfoc runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_cli_writes_atomically_and_only_on_success_or_holes() {
    let scratch = std::env::temp_dir().join(format!("lfoc-import-test-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("scratch dir");
    let fixture = "tests/data/import/ites_place_on_plate.json";
    let out = scratch.join("out.lfo");
    let out_s = out.to_string_lossy().into_owned();
    let (code, stdout, stderr) = lfoc(&[
        "import",
        "--from",
        "ites",
        fixture,
        "--scene",
        "examples/place_on_plate.lfo",
        "-o",
        &out_s,
    ]);
    // Its only checker error is a hole: the program is written for the user to fill in, and
    // the command exits 1 with the checker's hole diagnostic, traced back to the plan step.
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.is_empty());
    assert!(
        stderr.contains("lfoc::import::hole") && stderr.contains("lfoc::check::hole"),
        "the hole is reported: {stderr}"
    );
    assert!(
        stderr.contains(&format!("from the plan {fixture}, step 4")),
        "{stderr}"
    );
    assert!(stderr.contains("1 hole to fill in"), "{stderr}");
    let written = read(&out);
    let library = Library::standard();
    let expected = import::import(
        Format::Ites,
        fixture,
        &read(&PathBuf::from(ROOT).join(fixture)),
        Some(&scene("examples/place_on_plate.lfo")),
        &library,
    )
    .expect("imports");
    assert_eq!(written, expected.text);

    // A failing import leaves no file (and no temporary file) behind.
    let bad = scratch.join("bad.json");
    std::fs::write(&bad, "{\"task_models\": [").expect("write");
    let never = scratch.join("never.lfo");
    let (code, _, stderr) = lfoc(&[
        "import",
        "--from",
        "ites",
        &bad.to_string_lossy(),
        "-o",
        &never.to_string_lossy(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("lfoc::import::not-json"), "{stderr}");
    assert!(!never.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&scratch)
        .expect("scratch")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "{leftovers:?}");

    // Usage problems exit 2.
    let (code, _, _) = lfoc(&["import", "--from", "ites", "no/such/plan.json"]);
    assert_eq!(code, 2);
    let (code, _, _) = lfoc(&["import", "--from", "palm", fixture]);
    assert_eq!(code, 2);
    // Without a scene only the checks that need no geometry run: the program is a draft with
    // holes, written, and exit 1.
    let draft = scratch.join("draft.lfo");
    let (code, _, stderr) = lfoc(&[
        "import",
        "--from",
        "ites",
        fixture,
        "-o",
        &draft.to_string_lossy(),
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("lfoc::import::no-geometry"), "{stderr}");
    assert!(stderr.contains("no scene (pass `--scene`)"), "{stderr}");
    assert!(read(&draft).contains("grasp "));
    // A scene file with errors is reported against that file.
    let broken_scene = scratch.join("scene.lfo");
    std::fs::write(
        &broken_scene,
        "scene { box = object box(1 cm) at (0, 0, 0); }",
    )
    .expect("write");
    let (code, _, stderr) = lfoc(&[
        "import",
        "--from",
        "ites",
        fixture,
        "--scene",
        &broken_scene.to_string_lossy(),
    ]);
    assert_eq!(code, 1);
    assert!(stderr.contains("scene.lfo"), "{stderr}");

    if let Some(dir) = external() {
        // The shelf plan checks clean: exit 0, the program on stdout.
        let shelf = dir.join(SHELF).to_string_lossy().into_owned();
        let scene = "tests/data/import/shelf_scene.lfo";
        let (code, stdout, stderr) =
            lfoc(&["import", "--from", "chatgpt", &shelf, "--scene", scene]);
        assert_eq!(code, 0, "{stderr}");
        assert!(stderr.is_empty(), "{stderr}");
        assert!(stdout.contains("ptg13 onto"), "{stdout}");
        // Without its place it would drop the juice: the checker's error, nothing written.
        let plan = scratch.join("no_place.json");
        let text = mutated(&read(&dir.join(SHELF)), |l| {
            l.remove(6);
        });
        std::fs::write(&plan, text).expect("write");
        let never = scratch.join("no_place.lfo");
        let (code, stdout, stderr) = lfoc(&[
            "import",
            "--from",
            "chatgpt",
            &plan.to_string_lossy(),
            "--scene",
            scene,
            "-o",
            &never.to_string_lossy(),
        ]);
        assert_eq!(code, 1, "{stderr}");
        assert!(stdout.is_empty());
        assert!(stderr.contains("lfoc::check::would-fall"), "{stderr}");
        assert!(stderr.contains("nothing was written"), "{stderr}");
        assert!(!never.exists());
    }
    std::fs::remove_dir_all(&scratch).expect("clean up");
}

#[test]
fn a_hole_binds_in_any_slot_and_formats_back() {
    let library = Library::standard();
    let text = "hand right shadow_lite;\n\ngrasp hole(object_step1) hole(grasp_type_step1) approach hole(approach_step1);\nptg11 hole(direction_step2) 5 cm;\nstg12 via hole(via_step3);\nptg13 onto hole(surface_step4);\nptg5 about +z at hole(center_step5) by hole(angle_step5);\n";
    let (program, diagnostics) = syntax::parse(text, &library);
    assert!(diagnostics.is_empty(), "{diagnostics:#?}");
    assert_eq!(syntax::format(&program, &library), text);
    let holes = program
        .tasks
        .iter()
        .flat_map(|t| &t.params)
        .filter(|p| matches!(p.value, ast::Value::Hole(_)))
        .count();
    assert_eq!(holes, 8);
    for bad in [
        "stg12 via hole(1, 2);",
        "stg12 via hole();",
        "stg12 via hole(a b);",
    ] {
        let (_, diagnostics) = syntax::parse(bad, &library);
        assert_eq!(diagnostics.len(), 1, "{bad}: {diagnostics:#?}");
    }
}

#[test]
fn mutated_plan_text_never_panics() {
    let Some(dir) = external() else { return };
    let mut files = Vec::new();
    json_files(&dir, &mut files);
    let scene = scene("tests/data/import/shelf_scene.lfo");
    let pieces = [
        ",", "\"", "}", "]", "(", ")", "<", "é", "null", "1e999", "\"x\": ", "\n",
    ];
    let mut rng = SplitMix64::new(7);
    let mut imported = 0;
    for path in &files {
        let text = read(path);
        for _ in 0..40 {
            let mut chars: Vec<char> = text.chars().collect();
            for _ in 0..1 + rng.below(3) {
                let at = rng.below(chars.len());
                match rng.below(3) {
                    0 => {
                        let end = (at + 1 + rng.below(12)).min(chars.len());
                        chars.drain(at..end);
                    }
                    1 => {
                        let piece = pieces[rng.below(pieces.len())];
                        for (k, c) in piece.chars().enumerate() {
                            chars.insert((at + k).min(chars.len()), c);
                        }
                    }
                    _ => {
                        let end = (at + 1 + rng.below(40)).min(chars.len());
                        let copy: Vec<char> = chars[at..end].to_vec();
                        for (k, c) in copy.into_iter().enumerate() {
                            chars.insert(end + k, c);
                        }
                    }
                }
            }
            let mutated: String = chars.into_iter().collect();
            for format in [Format::ChatGpt, Format::Gpt4v, Format::Ites] {
                for scene in [None, Some(&scene)] {
                    match import(format, "mutated.json", &mutated, scene) {
                        Ok(i) => {
                            imported += 1;
                            let _ = render::human(Path::new("m.json"), &mutated, &i.warnings);
                        }
                        Err(d) => {
                            let _ = render::human(Path::new("m.json"), &mutated, &d);
                        }
                    }
                }
            }
        }
    }
    println!("{imported} mutated imports succeeded");
}

#[test]
fn drawer_plans_slide_by_what_remains_and_set_the_drawer_state() {
    let Some(dir) = external() else { return };
    let scene = scene("examples/drawer.lfo");
    let base = "chatgpt_robot_manipulation_prompts/task_decomposition/drawer";
    // (plan, the slide it becomes, the drawer's opening the plan's initial state sets)
    let cases = [
        ("0.json", "ptg3 -x 10 cm;", "open 0 cm"),
        (
            "1.json",
            "ptg3 hole(direction_step2) hole(distance_step2);",
            "open 10 cm",
        ),
        ("2.json", "ptg3 +x 10 cm;", "open 10 cm"),
    ];
    for (file, slide, opening) in cases {
        let rel = format!("{base}/{file}");
        let imported = import(Format::ChatGpt, &rel, &read(&dir.join(&rel)), Some(&scene))
            .unwrap_or_else(|d| panic!("{rel}: {d:#?}"));
        assert_well_formed(&imported, &rel);
        assert!(imported.text.contains(slide), "{rel}:\n{}", imported.text);
        assert!(imported.text.contains(opening), "{rel}:\n{}", imported.text);
        assert!(imported.text.contains("grasp drawer lazy"), "{rel}");
    }
}

#[test]
fn the_gpt4v_plan_with_a_scene_carries_the_can_over_the_tray() {
    let Some(dir) = external() else { return };
    let rel = "gpt4v_robot_manipulation_prompts/sample_high-level_tasks.json";
    let scene = scene("tests/data/import/can_tray_scene.lfo");
    let imported = import(Format::Gpt4v, rel, &read(&dir.join(rel)), Some(&scene))
        .unwrap_or_else(|d| panic!("{d:#?}"));
    assert_well_formed(&imported, rel);
    assert!(imported.holes().is_empty(), "{:?}", imported.holes());
    // Tray top 0.02 + half the can 0.06 + 3 cm clearance = 0.11, over the tray's centre; the
    // 5 cm lift (0.06 + 0.05) already reaches that height, so the path is one point.
    assert!(
        imported.text.contains("stg12 via [(0.05, 0.1, 0.11)];"),
        "{}",
        imported.text
    );
    assert!(imported.text.contains("ptg13 onto tray;"));
    insta::assert_snapshot!("gpt4v_with_scene", imported.text);
}

#[test]
fn a_diagnostic_on_a_task_is_traced_back_to_its_plan_step() {
    let rel = "tests/data/import/ites_place_on_plate.json";
    let text = read(&PathBuf::from(ROOT).join(rel));
    let imported = import(
        Format::Ites,
        rel,
        &text,
        Some(&scene("examples/place_on_plate.lfo")),
    )
    .unwrap_or_else(|d| panic!("{d:#?}"));
    // A diagnostic on the third task (the STG12 of step 2), as the checker would give one.
    let task = &imported.program.tasks[2];
    let on_task = Diagnostic::error("lfoc::check::example", "something about this carry")
        .with_label(task.span, "here");
    let elsewhere = Diagnostic::error("lfoc::check::example", "no span");
    let traced = import::trace_back(vec![on_task, elsewhere], &imported, rel);
    assert_eq!(
        traced[0].notes,
        [format!(
            "from the plan {rel}, step 2 (task_models[2]) STG12"
        )]
    );
    assert!(traced[1].notes.is_empty());
}
