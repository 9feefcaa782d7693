//! `lfoc.scene/1` scene files (docs/scene.md, issue 19 item 3): the format round-trips with the
//! scene block on every example and test scene, observation and import read it as they read
//! the block, and each bad file is one located diagnostic with its own code.

use std::path::{Path, PathBuf};

use lfoc::library::Library;
use lfoc::observe::{self, synth};
use lfoc::syntax::{self, scene_json as sj};

mod observe_script;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

#[allow(clippy::disallowed_methods)] // tests read their data directly
fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every scene block of the examples and the test data.
fn scene_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["examples", "tests/data/observe", "tests/data/import"] {
        #[allow(clippy::disallowed_methods)]
        let entries = std::fs::read_dir(Path::new(ROOT).join(dir)).unwrap();
        let mut here: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "lfo"))
            .collect();
        here.sort();
        files.extend(here);
    }
    assert!(files.len() >= 10, "{files:?}");
    files
}

fn doc_of_lfo(text: &str) -> sj::SceneDoc {
    let (program, diagnostics) = syntax::parse(text, &Library::standard());
    assert!(
        !diagnostics.iter().any(|d| d.is_error()),
        "{diagnostics:#?}"
    );
    sj::SceneDoc::from_ast(
        program.scene.as_ref().expect("a scene"),
        program.hand.as_ref(),
    )
}

#[test]
fn every_scene_round_trips_through_json() {
    for path in scene_files() {
        let doc = doc_of_lfo(&read(&path));
        let json = doc.to_json();
        let (back, lfo) = sj::SceneDoc::json_to_lfo(&json)
            .unwrap_or_else(|d| panic!("{}: {d:#?}\n{json}", path.display()));
        assert_eq!(back, doc, "{}", path.display());
        // block → JSON → block is the same scene; JSON → block → JSON the same bytes.
        assert_eq!(doc_of_lfo(&lfo), doc, "{}", path.display());
        assert_eq!(doc_of_lfo(&lfo).to_json(), json, "{}", path.display());
    }
}

#[test]
fn a_good_json_scene_reads_and_writes_back_byte_for_byte() {
    let text = read(&Path::new(ROOT).join("tests/data/scene/kitchen.scene.json"));
    let (doc, lfo) = sj::SceneDoc::json_to_lfo(&text).unwrap_or_else(|d| panic!("{d:#?}"));
    assert_eq!(doc.to_json(), text);
    assert_eq!(doc.items.len(), 7);
    let library = Library::standard();
    let (program, _) = syntax::parse(&lfo, &library);
    let canonical = syntax::format(&program, &library);
    // Items are aligned at `=`; compare with runs of spaces as one.
    let words = canonical.split_whitespace().collect::<Vec<_>>().join(" ");
    for line in [
        "table = surface plane +z 0 m;",
        "box = object box(0.06 m, 0.04 m, 0.1 m) at (0, -0.1, 0.05) on table yaw 0.2 rad upright +z;",
        "drawer = drawer box(0.14 m, 0.3 m, 0.08 m) at (0.08, -0.4, 0.04) rails -x travel 0.1 m open 0.02 m handle (0, -0.4, 0.05);",
        "hand right shadow_lite;",
    ] {
        assert!(words.contains(line), "{line}\n{canonical}");
    }
    // The checker accepts the scene as a program with no tasks.
    let checked = lfoc::check::check(&lfo, &program, &library, Default::default());
    let errors: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(errors.is_empty(), "{errors:#?}");
}

/// A bad scene file: its diagnostics' codes, and the text at the first one's label.
fn rejected(text: &str) -> Vec<(&'static str, String)> {
    let problems = sj::SceneDoc::json_to_lfo(text).expect_err("a bad scene file");
    problems
        .iter()
        .map(|d| {
            let s = d.primary_span().expect("every diagnostic is located");
            (d.code, text[s.start..s.end].to_owned())
        })
        .collect()
}

#[test]
fn each_bad_scene_file_is_a_located_diagnostic() {
    let head = r#"{"format": "lfoc.scene/1", "items": ["#;
    let item = |body: &str| format!("{head}{body}]}}");
    let table = r#"{"name": "table", "kind": "surface", "normal": [0, 0, 1], "offset": 0}"#;
    let cases: Vec<(String, &str, &str)> = vec![
        ("{\"format\": \"lfoc.scene/1\", \"items\": [,]}".into(), sj::JSON, ","),
        (r#"{"format": "lfoc.scene/1", "items": [1e999]}"#.into(), sj::JSON, "1e999"),
        (r#"{"items": []}"#.into(), sj::FORMAT_CODE, "{"),
        (r#"{"format": "lfoc.scene/2", "items": []}"#.into(), sj::FORMAT_CODE, "\"lfoc.scene/2\""),
        (r#"{"format": "lfoc.scene/1"}"#.into(), sj::FIELD, "{"),
        (r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [0, 0, 0]}}}"#.into(), sj::FIELD, "\"objects\""),
        (item(r#"{"name": "box", "kind": "objet"}"#), sj::FIELD, "\"objet\""),
        (item(r#"{"name": "box", "kind": "object", "shape": {"box": [0.1, 0.1]}, "at": [0, 0, 0]}"#), sj::FIELD, "[0.1, 0.1]"),
        (item(r#"{"name": "box", "kind": "object", "shape": {"box": [0.1, 0, 0.1]}, "at": [0, 0, 0]}"#), sj::FIELD, "[0.1, 0, 0.1]"),
        (item(r#"{"name": "box", "kind": "object", "shape": {"sphere": 1}, "at": [0, 0, 0]}"#), sj::FIELD, "\"sphere\""),
        (item(r#"{"name": "box", "kind": "object", "shape": {"box": [0.1, 0.1, 0.1]}, "at": "here"}"#), sj::FIELD, "\"here\""),
        (item(r#"{"name": "box", "kind": "object", "shape": {"box": [0.1, 0.1, 0.1]}, "at": [0, 0, 0], "colour": "red"}"#), sj::FIELD, "\"colour\""),
        (item(r#"{"name": "box", "kind": "object", "shape": {"box": [0.1, 0.1, 0.1]}, "at": [0, 0, 0], "on": "tabel"}"#), sj::NAME, "{\"name\": \"box\", \"kind\": \"object\", \"shape\": {\"box\": [0.1, 0.1, 0.1]}, \"at\": [0, 0, 0], \"on\": \"tabel\"}"),
        (item(&format!("{table}, {table}")), sj::NAME, table),
        (item(r#"{"name": "upper board", "kind": "surface", "normal": [0, 0, 1], "offset": 0}"#), sj::NAME, "\"upper board\""),
        (item(r#"{"name": "table", "kind": "surface", "normal": [0, 0, 0], "offset": 0}"#), sj::FIELD, "[0, 0, 0]"),
        (item(r#"{"name": "tray", "kind": "surface", "normal": [0, 0, 1], "offset": 0.7, "size": [0.4, 0.3]}"#), sj::NOT_IN_LANGUAGE, "\"size\""),
        (item(r#"{"name": "drawer", "kind": "drawer", "shape": {"box": [0.1, 0.3, 0.1]}, "at": [0, 0, 0], "rails": [-1, 0, 0], "travel": 0.1, "yaw": 0.21, "handle": {"at": [0, 0, 0]}}"#), sj::NOT_IN_LANGUAGE, "\"yaw\""),
        (item(r#"{"name": "drawer", "kind": "drawer", "shape": {"box": [0.1, 0.3, 0.1]}, "at": [0, 0, 0], "rails": [-1, 0, 0], "travel": 0.1, "handle": {"name": "drawer_handle", "at": [0, 0, 0]}}"#), sj::NOT_IN_LANGUAGE, "\"name\""),
        (item(r#"{"name": "drawer", "kind": "drawer", "shape": {"box": [0.1, 0.3, 0.1]}, "at": [0, 0, 0], "rails": [-1, 0, 0], "travel": -0.1, "handle": {"at": [0, 0, 0]}}"#), sj::FIELD, "-0.1"),
        (item(r#"{"name": "door", "kind": "door", "shape": {"box": [0.02, 0.2, 0.2]}, "at": [0, 0, 0], "hinge": {"axis": [0, 0, 1], "at": [0, 0.1, 0]}, "range": [1, 0], "handle": {"at": [0, 0, 0]}}"#), sj::FIELD, "[1, 0]"),
    ];
    for (text, code, at) in &cases {
        let got = rejected(text);
        let first = &got[0];
        assert_eq!(first.0, *code, "{text}: {got:?}");
        assert_eq!(first.1, *at, "{text}: {got:?}");
    }
    // Several problems are all reported.
    let two = item(
        r#"{"name": "a", "kind": "object", "shape": {"box": [0.1, 0.1, 0.1]}, "at": [0, 0, 0], "colour": 1, "weight": 2}"#,
    );
    assert_eq!(rejected(&two).len(), 2, "{:?}", rejected(&two));
}

#[test]
fn observation_reads_scene_json_as_it_reads_scene_lfo() {
    use observe_script::place_on_plate;
    let demo = synth::render(&place_on_plate(), &synth::SynthOptions::default());
    let from_lfo = observe::observe(&demo.texts).expect("observes");
    let mut texts = demo.texts.clone();
    texts.scene = doc_of_lfo(&texts.scene).to_json();
    assert_eq!(texts.scene_file(), observe::SCENE_JSON_FILE);
    let from_json = observe::observe(&texts).expect("observes with scene.json");
    let (a, b) = (
        observe::write::program_text(&from_lfo).unwrap(),
        observe::write::program_text(&from_json).unwrap(),
    );
    // The same tasks, word for word, and the same scene in SI units.
    let tasks = |t: &str| t[t.find("\n}\n").expect("a scene block")..].to_owned();
    assert_eq!(tasks(&a), tasks(&b));
    assert_eq!(doc_of_lfo(&a).items, doc_of_lfo(&b).items);
    // A bad scene.json is reported against scene.json.
    texts.scene = "{\"format\": \"lfoc.scene/1\", \"items\": [{\"name\": 1}]}".into();
    let problems = observe::observe(&texts).expect_err("a bad scene");
    assert!(problems
        .iter()
        .any(|p| p.path.ends_with("scene.json") && p.diagnostic.code == sj::FIELD));
}

#[test]
fn import_with_a_json_scene_writes_the_same_tasks() {
    let plan_path = Path::new(ROOT).join("../shared/reference/external/chatgpt_robot_manipulation_prompts/task_decomposition/shelf/0.json");
    if !plan_path.exists() {
        if std::env::var_os("CI").is_some() {
            panic!("{} is missing", plan_path.display());
        }
        eprintln!("skipped: {} is absent", plan_path.display());
        return;
    }
    let plan = read(&plan_path);
    let library = Library::standard();
    let lfo_text = read(&Path::new(ROOT).join("tests/data/import/shelf_scene.lfo"));
    let (lfo_program, _) = syntax::parse(&lfo_text, &library);
    let json = doc_of_lfo(&lfo_text).to_json();
    let (_, converted) = sj::SceneDoc::json_to_lfo(&json).unwrap();
    let (json_program, _) = syntax::parse(&converted, &library);
    let run = |scene| {
        lfoc::import::import(
            lfoc::import::Format::ChatGpt,
            "shelf/0.json",
            &plan,
            Some(scene),
            &library,
        )
        .unwrap_or_else(|d| panic!("{d:#?}"))
        .text
    };
    let (a, b) = (
        run(lfo_program.scene.as_ref().unwrap()),
        run(json_program.scene.as_ref().unwrap()),
    );
    let tasks = |t: &str| t[t.find("\n}\n").expect("a scene block")..].to_owned();
    assert_eq!(tasks(&a), tasks(&b));
}

#[test]
#[allow(clippy::disallowed_methods)] // the test writes its own temporary files
fn lfoc_scene_converts_both_ways_and_reports_where() {
    let dir = std::env::temp_dir().join(format!("lfoc-scene-json-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json_in = Path::new(ROOT).join("tests/data/scene/kitchen.scene.json");
    let lfo = dir.join("kitchen.lfo");
    let lfoc = |args: &[&std::ffi::OsStr]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = lfoc(&[
        "scene".as_ref(),
        json_in.as_os_str(),
        "-o".as_ref(),
        lfo.as_os_str(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let back = lfoc(&[
        "scene".as_ref(),
        "--to".as_ref(),
        "json".as_ref(),
        lfo.as_os_str(),
    ]);
    assert!(
        back.status.success(),
        "{}",
        String::from_utf8_lossy(&back.stderr)
    );
    assert_eq!(String::from_utf8_lossy(&back.stdout), read(&json_in));
    // The block is canonical: `lfoc fmt --check` accepts it.
    let fmt = lfoc(&["fmt".as_ref(), "--check".as_ref(), lfo.as_os_str()]);
    assert!(
        fmt.status.success(),
        "{}",
        String::from_utf8_lossy(&fmt.stdout)
    );
    // A bad file: exit 1, the place as line:column, nothing written.
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        "{\"format\": \"lfoc.scene/1\",\n \"items\": [\n  {\"name\": \"tray\", \"kind\": \"surface\", \"normal\": [0, 0, 1], \"offset\": 0.7, \"size\": [0.4, 0.3]}\n ]}\n",
    )
    .unwrap();
    let out_path = dir.join("bad.lfo");
    let out = lfoc(&[
        "scene".as_ref(),
        bad.as_os_str(),
        "-o".as_ref(),
        out_path.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("lfoc::scene::not-in-language"), "{stderr}");
    assert!(stderr.contains("bad.json:3:"), "{stderr}");
    assert!(!out_path.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
