//! The front end's data-driven tests (STYLE.md 9–10). One helper per question calls the API:
//! - `tests/data/parse/ok/*.lfo` parse without any diagnostic; their canonical form is snapshot;
//! - `tests/data/parse/err/*.lfo` produce at least one diagnostic; the rendered diagnostics are
//!   snapshot together with the source;
//! - `fmt` is idempotent over every example and ok file and keeps the AST (up to spans);
//! - every ```lfo block of docs/language.md parses;
//! - seeded random mutations of the examples never make parse, fmt or rendering panic;
//! - the fast statement lexer agrees with the pest grammar (identical atoms or a deferral) on
//!   all of the above and on seeded random mutations of it;
//! - a task kind from extra TOML text parses with no compiler change;
//! - the `lfoc` binary's exit codes and outputs for check and fmt.

// A test harness reads its data files and writes scratch files directly; the pure-core rule is
// for the library.
#![allow(clippy::disallowed_methods)]

use lfoc::rng::SplitMix64;
use std::path::{Path, PathBuf};
use std::process::Command;

use lfoc::cli::render;
use lfoc::diag::Diagnostic;
use lfoc::library::Library;
use lfoc::syntax::{self, ast::Program};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn root() -> PathBuf {
    PathBuf::from(ROOT)
        .canonicalize()
        .expect("the repository root exists")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A path relative to the repository root, with `/`, for stable snapshot text.
fn shown(path: &Path) -> PathBuf {
    let rel = path.strip_prefix(root()).unwrap_or(path);
    PathBuf::from(rel.to_string_lossy().replace('\\', "/"))
}

fn parse(source: &str) -> (Program, Vec<Diagnostic>) {
    syntax::parse(source, &Library::standard())
}

fn fmt(program: &Program) -> String {
    syntax::format(program, &Library::standard())
}

fn lfo_files(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "lfo"))
        .collect();
    files.sort();
    files
}

#[test]
fn ok_files_parse_cleanly() {
    insta::glob!("../../../tests/data/parse", "ok/*.lfo", |path| {
        let source = read(path);
        let (program, diagnostics) = parse(&source);
        assert!(
            diagnostics.is_empty(),
            "{} should parse cleanly:\n{}",
            path.display(),
            render::human(&shown(path), &source, &diagnostics)
        );
        let mut params = String::new();
        for task in &program.tasks {
            let names: Vec<&str> = task.params.iter().map(|p| p.name.as_str()).collect();
            params.push_str(&format!("{}: {}\n", task.keyword.name, names.join(" ")));
        }
        let snapshot = format!(
            "----- SOURCE\n{source}----- FORMATTED\n{}----- TASK PARAMETERS\n{params}",
            fmt(&program)
        );
        insta::assert_snapshot!(snapshot);
    });
}

#[test]
fn err_files_report_diagnostics() {
    insta::glob!("../../../tests/data/parse", "err/*.lfo", |path| {
        // Some error files are deliberately not UTF-8 text in places; read them as the CLI does.
        let bytes = std::fs::read(path).expect("readable");
        let source = String::from_utf8_lossy(&bytes).into_owned();
        let (_, diagnostics) = parse(&source);
        assert!(
            !diagnostics.is_empty(),
            "{} should have diagnostics",
            path.display()
        );
        let mut positions = String::new();
        for d in &diagnostics {
            let span = d
                .primary_span()
                .expect("every syntax diagnostic has a label");
            assert!(span.end <= source.len() && source.is_char_boundary(span.start));
            assert!(d.help.is_some(), "{}: no help line", d.code);
            assert!(
                !d.message.contains("Rule::"),
                "pest rule name leaked: {}",
                d.message
            );
            let (line, column) = lfoc::span::line_col(&source, span.start);
            positions.push_str(&format!("{line}:{column} {}\n", d.code));
        }
        let snapshot = format!(
            "----- SOURCE\n{source}----- POSITIONS\n{positions}----- DIAGNOSTICS\n{}",
            render::human(&shown(path), &source, &diagnostics)
        );
        insta::assert_snapshot!(snapshot);
    });
}

/// Debug text of the program's statements with every span removed.
fn without_spans(program: &Program) -> String {
    let text = format!("{:?} {:?} {:?}", program.scene, program.hand, program.tasks);
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(i) = rest.find("Span { start: ") {
        out.push_str(&rest[..i]);
        let after = &rest[i..];
        let end = after.find('}').expect("span text closes");
        out.push_str("Span");
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    out
}

#[test]
fn fmt_is_idempotent_and_keeps_the_program() {
    let mut files = lfo_files("examples");
    files.extend(lfo_files("tests/data/parse/ok"));
    assert!(
        files.len() >= 25,
        "examples and ok files found: {}",
        files.len()
    );
    for path in files {
        let source = read(&path);
        let (program, diagnostics) = parse(&source);
        assert!(diagnostics.is_empty(), "{}", path.display());
        let once = fmt(&program);
        let (again, diagnostics) = parse(&once);
        assert!(
            diagnostics.is_empty(),
            "{}: fmt output does not parse:\n{once}\n{}",
            path.display(),
            render::human(Path::new("fmt"), &once, &diagnostics)
        );
        assert_eq!(
            fmt(&again),
            once,
            "{}: fmt is not idempotent",
            path.display()
        );
        assert_eq!(
            without_spans(&again),
            without_spans(&program),
            "{}",
            path.display()
        );
        let texts = |p: &Program| {
            p.comments
                .iter()
                .map(|c| c.text.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            texts(&again),
            texts(&program),
            "{}: comments",
            path.display()
        );
    }
}

#[test]
fn examples_are_already_in_canonical_form() {
    for path in lfo_files("examples") {
        let source = read(&path);
        let (program, _) = parse(&source);
        assert_eq!(
            fmt(&program),
            source,
            "{}: run `lfoc fmt -w`",
            path.display()
        );
    }
}

#[test]
fn examples_stay_inside_the_reachable_box() {
    // x in [-0.10, 0.15], y in [-0.25, 0.20], z in [0, 0.35] (metres, world frame): the box the
    // robot placements are chosen to reach, for every object, fixture, handle and task
    // position. Objects rest on the table top at z = 0.
    use lfoc::syntax::ast::{SceneItemKind, Value};
    let inside = |v: lfoc::geometry::Vec3, what: &str| {
        assert!(
            (-0.10..=0.15).contains(&v.x)
                && (-0.25..=0.20).contains(&v.y)
                && (0.0..=0.35).contains(&v.z),
            "{what} at {v:?} is outside the reachable box"
        );
    };
    for path in lfo_files("examples") {
        let (program, _) = parse(&read(&path));
        let name = path.display().to_string();
        for item in &program.scene.as_ref().expect("examples have a scene").items {
            let what = format!("{name}: {}", item.name.name);
            match &item.kind {
                SceneItemKind::Object(o) => {
                    inside(o.at.si(), &what);
                    if o.on.as_ref().is_some_and(|s| s.name == "table") {
                        let rest = o.at.si().z - o.shape.kind.half_height();
                        assert!(rest.abs() < 1e-9, "{what} floats {rest} m above the table");
                    }
                }
                SceneItemKind::Fixture(f) => inside(f.at.si(), &what),
                // An articulated fixture's body and hinge may lie past the box (the robot never
                // reaches them); its handle, what the hand touches, may not.
                SceneItemKind::Drawer(d) => inside(d.handle.si(), &what),
                SceneItemKind::Door(d) => inside(d.handle.si(), &what),
                SceneItemKind::Surface(_) => {}
            }
        }
        for task in &program.tasks {
            for p in &task.params {
                match &p.value {
                    Value::Position(v) => inside(v.si(), &name),
                    Value::Points(list) => list.points.iter().for_each(|v| inside(v.si(), &name)),
                    _ => {}
                }
            }
        }
    }
}

#[test]
fn every_lfo_block_of_the_language_reference_parses() {
    let doc = read(&root().join("docs/language.md"));
    let mut blocks = 0;
    let mut rest = doc.as_str();
    while let Some(start) = rest.find("```lfo\n") {
        let body = &rest[start + 7..];
        let end = body.find("```").expect("code block closes");
        let block = &body[..end];
        let (_, diagnostics) = parse(block);
        assert!(
            diagnostics.is_empty(),
            "docs/language.md block {}:\n{block}\n{}",
            blocks + 1,
            render::human(Path::new("docs/language.md"), block, &diagnostics)
        );
        blocks += 1;
        rest = &body[end + 3..];
    }
    assert!(blocks >= 15, "only {blocks} lfo blocks in docs/language.md");

    // Every signature is quoted as it is in stdlib/tasks.toml.
    let library = Library::standard();
    for task in library.tasks() {
        let quoted = format!("`{} {}`", task.name, task.syntax);
        assert!(doc.contains(&quoted), "docs/language.md lacks {quoted}");
    }
    let common = format!("`common {}`", library.common());
    assert!(doc.contains(&common), "docs/language.md lacks {common}");
}

fn mutate(rng: &mut SplitMix64, text: &str) -> String {
    const PIECES: [&str; 24] = [
        ";", "{", "}", "(", ")", "[", "]", ",", ":", "=", "//", "\n", " ", "-", "+", "1e999",
        "laban(", "cm", "é", "grasp", "scene {", "(0, 0)", "0.", "\u{0}",
    ];
    let mut s = text.to_owned();
    for _ in 0..1 + rng.below(4) {
        let mut at = rng.below(s.len() + 1);
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        match rng.below(3) {
            0 => s.insert_str(at, PIECES[rng.below(PIECES.len())]),
            1 => {
                let mut end = (at + 1 + rng.below(12)).min(s.len());
                while !s.is_char_boundary(end) {
                    end += 1;
                }
                s.replace_range(at..end, "");
            }
            _ => {
                let mut end = (at + rng.below(30)).min(s.len());
                while !s.is_char_boundary(end) {
                    end += 1;
                }
                let copy = s[at..end].to_owned();
                let mut to = rng.below(s.len() + 1);
                while !s.is_char_boundary(to) {
                    to -= 1;
                }
                s.insert_str(to, &copy);
            }
        }
    }
    s
}

#[test]
fn mutated_programs_never_panic() {
    let mut rng = SplitMix64::new(0x5EED_1F0C);
    let library = Library::standard();
    let sources: Vec<String> = lfo_files("examples").iter().map(|p| read(p)).collect();
    for round in 0..3000 {
        let input = mutate(&mut rng, &sources[round % sources.len()]);
        let (program, diagnostics) = syntax::parse(&input, &library);
        for d in &diagnostics {
            let span = d.primary_span().expect("labelled");
            assert!(
                span.end <= input.len()
                    && input.is_char_boundary(span.start)
                    && input.is_char_boundary(span.end),
                "bad span {span:?} for {input:?}"
            );
        }
        if diagnostics.is_empty() {
            let once = syntax::format(&program, &library);
            let (again, d2) = syntax::parse(&once, &library);
            assert!(
                d2.is_empty(),
                "fmt output of {input:?} does not parse:\n{once}"
            );
            assert_eq!(
                syntax::format(&again, &library),
                once,
                "not idempotent for {input:?}"
            );
        } else if round % 10 == 0 {
            let _ = render::human(Path::new("m.lfo"), &input, &diagnostics);
            let _ = render::json(Path::new("m.lfo"), &input, &diagnostics);
        }
    }
}

/// Every text the differential test starts from: the parse test data (all of
/// `tests/data/parse/**`), the examples and every ```lfo block of docs/language.md.
fn corpus() -> Vec<(String, String)> {
    let mut texts = Vec::new();
    for dir in [
        "tests/data/parse/ok",
        "tests/data/parse/err",
        "tests/data/parse/library",
        "examples",
    ] {
        for path in lfo_files(dir) {
            texts.push((shown(&path).display().to_string(), read(&path)));
        }
    }
    let doc = read(&root().join("docs/language.md"));
    for (n, block) in doc.split("```lfo\n").skip(1).enumerate() {
        let block = &block[..block.find("```").expect("code block closes")];
        texts.push((
            format!("docs/language.md block {}", n + 1),
            block.to_owned(),
        ));
    }
    texts
}

/// Mutations aimed at the lexer's edges: number forms, units glued to words, signs, labels,
/// whitespace other than space, comments inside statements, brackets and separators.
fn mutate_tokens(rng: &mut SplitMix64, text: &str) -> String {
    const PIECES: [&str; 40] = [
        "1.", ".5", "1e", "1e+", "1E-3", "+.5", "-.", "+x", "-q", "+_a", "cm", "mm", "m2", "mx",
        "deg", "rad", "\u{b}", "\u{c}", "\t", "\r\n", " // c\n", "//", ",", ", ,", ":", " :", "(",
        ")", "()", "(,)", "[", "]", "[]", "f(", "laban(", "=", " = ", "1e999", "é", "_",
    ];
    let mut s = text.to_owned();
    for _ in 0..1 + rng.below(3) {
        let mut at = rng.below(s.len() + 1);
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        if rng.below(4) == 0 {
            let mut end = (at + 1 + rng.below(3)).min(s.len());
            while !s.is_char_boundary(end) {
                end += 1;
            }
            s.replace_range(at..end, "");
        } else {
            s.insert_str(at, PIECES[rng.below(PIECES.len())]);
        }
    }
    s
}

/// The fast lexer and the pest grammar give identical atoms, or the lexer defers to pest.
/// `LFOC_DIFF_ROUNDS=N` runs N random mutations instead of 4,000, for a longer local run.
#[test]
fn fast_lexer_agrees_with_the_grammar() {
    let library = Library::standard();
    let texts = corpus();
    assert!(texts.len() >= 60, "only {} texts", texts.len());
    let mut total = syntax::LexerAgreement::default();
    let mut add = |name: &str, text: &str, clean: bool| {
        let a = syntax::lexer_agreement(text, &library);
        assert!(
            a.disagreements.is_empty(),
            "{name}: the lexer and the grammar disagree:\n{}",
            a.disagreements.join("\n")
        );
        // On clean input the fast path must be the one that runs.
        if clean {
            assert_eq!(
                a.deferred_accepted, 0,
                "{name}: the lexer deferred on a good statement"
            );
        }
        total.statements += a.statements;
        total.identical += a.identical;
        total.deferred_errors += a.deferred_errors;
        total.deferred_accepted += a.deferred_accepted;
    };
    for (name, text) in &texts {
        add(name, text, !name.contains("/err/"));
    }
    // The corners of the grammar where pest's behaviour shows in spans or is easy to get
    // wrong by hand, each on its own as a statement (most do not bind; only atoms matter).
    const EDGES: [&str; 34] = [
        "a (1 , 2 ,) cm",
        "a (1 cm , 2) x",
        "a ( ) ( , )",
        "a [ ] [ , ] [1,]",
        "a 1.5.3 .5 1. 1.e5",
        "a 1e 1e+ x",
        "a 1E-3m 10cmx 1m2 2 mm_x",
        "a +x -y +z -q +_a",
        "a - 1",
        "a +.x",
        "a f(1) g () h(,) k(a: 1, b : 2 cm,)",
        "a laban(upper: f(1))",
        "a laban(x 1 , y)",
        "a f(1 2 3 ,)",
        "a f(a:)",
        "a [f(1), [2], (3, 4) m, +z]",
        "a [1 2]",
        "a = = b",
        "a =b c",
        "a// c\n= b",
        "a\u{b}b\u{c}c",
        "a 1e999",
        "a (1e999)",
        "a [1e999]",
        "a é",
        "a b_1 _c C9",
        "a (1, 2) // c\n by",
        "a 6 // c\n, 7",
        "a f(6 // c\n)",
        "a f(r 1 // c\n)",
        "a 0 deg 1 rad 2 m 3 mm 4 cm",
        "a 1 2 3",
        "a .",
        "a f(",
    ];
    for edge in EDGES {
        add(&format!("edge {edge:?}"), edge, false);
    }
    let rounds = std::env::var("LFOC_DIFF_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(4000);
    let mut rng = SplitMix64::new(0xD1FF_1E55);
    for round in 0..rounds {
        let (name, text) = &texts[round % texts.len()];
        let input = if round % 2 == 0 {
            mutate_tokens(&mut rng, text)
        } else {
            mutate(&mut rng, text)
        };
        add(
            &format!("mutation {round} of {name}: {input:?}"),
            &input,
            false,
        );
    }
    // The comparison must have had both kinds of statement to compare.
    assert!(total.identical > 10_000, "{total:?}");
    assert!(total.deferred_errors > 1_000, "{total:?}");
    println!("{total:?}");
}

#[test]
fn a_new_task_kind_is_data() {
    let dir = root().join("tests/data/parse/library");
    let toml = read(&dir.join("pour.toml"));
    let program_text = read(&dir.join("pour.lfo"));
    let (_, diagnostics) = parse(&program_text);
    assert!(diagnostics
        .iter()
        .any(|d| d.code == "lfoc::parse::unknown-task"));
    let library = Library::standard_with("pour.toml", &toml).expect("pour.toml loads");
    let (program, diagnostics) = syntax::parse(&program_text, &library);
    assert!(diagnostics.is_empty(), "{diagnostics:?}");
    let pour = &program.tasks[1];
    assert_eq!(pour.keyword.name, "pour");
    let names: Vec<&str> = pour.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["target", "angle", "laban"]);
    let formatted = syntax::format(&program, &library);
    assert!(
        formatted.contains("pour into cup by 1.2 rad for 3 hand right;"),
        "{formatted}"
    );
}

#[test]
fn json_diagnostics_carry_file_line_column_and_span() {
    let source = "grasp box passive;\nptg11 up 10 km;\n";
    let (_, diagnostics) = parse(source);
    let value: serde_json::Value =
        serde_json::from_str(&render::json(Path::new("a.lfo"), source, &diagnostics)).unwrap();
    let first = &value[0];
    assert_eq!(first["file"], "a.lfo");
    assert_eq!(first["line"], 2);
    assert_eq!(first["column"], 13);
    assert_eq!(first["span"]["start"], 31);
    assert_eq!(first["span"]["end"], 33);
    assert_eq!(first["severity"], "error");
    assert_eq!(first["code"], "lfoc::parse::unknown-unit");
    assert_eq!(first["message"], "unknown unit `km`");
}

// ---------------------------------------------------------------------------------------------
// The binary

fn lfoc(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("lfoc runs");
    (
        out.status.code().expect("exit code"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("parse-cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn check_exit_codes() {
    let (code, _, _) = lfoc(&["check", "examples/place_on_plate.lfo", "examples/shelf.lfo"]);
    assert_eq!(code, 0);
    let (code, _, err) = lfoc(&["check", "tests/data/parse/err/0001_missing_semicolon.lfo"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("tests/data/parse/err/0001_missing_semicolon.lfo:1:"),
        "{err}"
    );
    let (code, _, err) = lfoc(&["check", "no/such/file.lfo"]);
    assert_eq!(code, 2);
    assert!(err.contains("no/such/file.lfo: file not found"), "{err}");
    let (code, _, _) = lfoc(&["check", "--no-such-flag"]);
    assert_eq!(code, 2);
}

#[test]
fn check_reports_non_utf8_with_a_position() {
    let path = scratch("latin1.lfo");
    std::fs::write(&path, b"grasp box passive;\nrelease \xE9;\n").unwrap();
    let (code, out, _) = lfoc(&["--format", "json", "check", path.to_str().unwrap()]);
    assert_eq!(code, 1);
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let d = &doc["diagnostics"][0];
    assert_eq!(d["code"], "lfoc::io::not-utf8");
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(2), Some(9))
    );
}

#[test]
fn fmt_check_and_write() {
    let (code, out, _) = lfoc(&[
        "fmt",
        "--check",
        "examples/place_on_plate.lfo",
        "examples/door.lfo",
    ]);
    assert_eq!((code, out.as_str()), (0, ""));

    let messy = scratch("messy.lfo");
    std::fs::write(&messy, "grasp   box passive ;\n\n\n\nptg11 up 10cm;").unwrap();
    let messy_arg = messy.to_str().unwrap();
    let (code, out, _) = lfoc(&["fmt", "--check", messy_arg]);
    assert_eq!(code, 1);
    assert!(out.contains("messy.lfo"), "{out}");
    let (code, out, _) = lfoc(&["fmt", messy_arg]);
    assert_eq!(code, 0);
    assert_eq!(out, "grasp box passive;\n\nptg11 up 10 cm;\n");
    let (code, _, _) = lfoc(&["fmt", "-w", messy_arg]);
    assert_eq!(code, 0);
    assert_eq!(read(&messy), out);

    // A file with errors is never written, and neither is any other file of the same run.
    let broken = scratch("broken.lfo");
    std::fs::write(&broken, "ptg11 up 10\n").unwrap();
    std::fs::write(&messy, "release ;").unwrap();
    let (code, _, err) = lfoc(&["fmt", "--write", messy_arg, broken.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("a length needs a unit"), "{err}");
    assert_eq!(read(&broken), "ptg11 up 10\n");
    assert_eq!(read(&messy), "release ;");
}
