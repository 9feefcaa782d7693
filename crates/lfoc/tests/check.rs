//! The type checker on data: `tests/data/check/{ok,err}/*.lfo`. Each file carries its expected
//! diagnostics as `//~ SEVERITY CODE` annotations on the line of the primary span (the code
//! without its `lfoc::stage::` prefix); an `ok/` file must have none. Each rendered output is
//! also an insta snapshot with its source. One helper, [`run`], calls the compiler.

use std::path::Path;

use lfoc::check::{check, Options};
use lfoc::cli::render;
use lfoc::diag::Diagnostic;
use lfoc::library::Library;
use lfoc::span::line_col;
use lfoc::syntax;

/// Parse and check one program: every diagnostic, and the trace table.
fn run(source: &str, library: &Library) -> (Vec<Diagnostic>, Option<String>, bool) {
    let (program, mut diagnostics) = syntax::parse(source, library);
    if diagnostics.iter().any(Diagnostic::is_error) {
        return (diagnostics, None, false);
    }
    let checked = check(
        source,
        &program,
        library,
        Options {
            trace: true,
            ..Options::default()
        },
    );
    // `lfoc check` keeps only the diagnostics (no checked program): it must find the same.
    let lean = check(
        source,
        &program,
        library,
        Options {
            trace: true,
            diagnostics_only: true,
        },
    );
    assert_eq!(
        lean.diagnostics, checked.diagnostics,
        "diagnostics_only changed the diagnostics"
    );
    assert_eq!(
        lean.trace.map(|t| t.to_text()),
        checked.trace.as_ref().map(|t| t.to_text())
    );
    assert!(lean.program.is_none());
    diagnostics.extend(checked.diagnostics);
    diagnostics.sort_by_key(|d| d.primary_span().map(|s| (s.start, s.end)));
    let accepted = checked.program.is_some();
    (diagnostics, checked.trace.map(|t| t.to_text()), accepted)
}

/// `(line, "error not-free")` for every `//~` annotation.
fn expected(source: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in source.lines().enumerate() {
        for part in line.split("//~").skip(1) {
            out.push((i + 1, part.trim().to_owned()));
        }
    }
    out.sort();
    out
}

fn found(source: &str, diagnostics: &[Diagnostic]) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = diagnostics
        .iter()
        .map(|d| {
            let line = d.primary_span().map_or(0, |s| line_col(source, s.start).0);
            let code = d.code.rsplit("::").next().unwrap_or(d.code);
            (line, format!("{} {code}", d.severity.as_str()))
        })
        .collect();
    out.sort();
    out
}

fn snapshot_text(
    path: &Path,
    source: &str,
    diagnostics: &[Diagnostic],
    trace: Option<&str>,
) -> String {
    let name = Path::new(path.file_name().unwrap());
    let mut out = format!("----- SOURCE\n{source}\n----- DIAGNOSTICS\n");
    out.push_str(&render::human(name, source, diagnostics));
    if let Some(t) = trace {
        out.push_str("\n----- EXPLAIN\n");
        out.push_str(t);
    }
    out
}

fn read(path: &Path) -> String {
    use lfoc::world::World;
    lfoc::world::DiskWorld
        .read(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn accepted_programs() {
    let library = Library::standard();
    insta::glob!("data/check/ok/*.lfo", |path| {
        let source = read(path);
        let (diagnostics, trace, accepted) = run(&source, &library);
        assert!(accepted, "{}: {diagnostics:#?}", path.display());
        assert_eq!(
            found(&source, &diagnostics),
            expected(&source),
            "{}",
            path.display()
        );
        insta::assert_snapshot!(snapshot_text(path, &source, &diagnostics, trace.as_deref()));
    });
}

#[test]
fn rejected_programs() {
    let library = Library::standard();
    let mut mismatches = Vec::new();
    insta::glob!("data/check/err/*.lfo", |path| {
        let source = read(path);
        let (diagnostics, _, accepted) = run(&source, &library);
        let want = expected(&source);
        assert!(
            want.iter().any(|(_, w)| w.starts_with("error")),
            "{}: no expected error",
            path.display()
        );
        assert!(!accepted, "{}", path.display());
        let got = found(&source, &diagnostics);
        if got != want {
            mismatches.push(format!(
                "{}:\n  expected {want:?}\n  found    {got:?}",
                path.display()
            ));
        }
        insta::assert_snapshot!(snapshot_text(path, &source, &diagnostics, None));
    });
    assert!(mismatches.is_empty(), "{}", mismatches.join("\n"));
}

#[test]
fn enough_cases_and_every_rule_broken_twice() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/check");
    let count = |sub: &str| std::fs::read_dir(dir.join(sub)).unwrap().count();
    assert!(count("ok") >= 10 && count("err") >= 25);
    let mut codes: std::collections::BTreeMap<String, usize> = Default::default();
    for entry in std::fs::read_dir(dir.join("err")).unwrap() {
        for (_, e) in expected(&read(&entry.unwrap().path())) {
            *codes.entry(e).or_default() += 1;
        }
    }
    for rule in [
        "hand-not-empty",
        "not-graspable",
        "approach-through-support",
        "infeasible-displacement",
        "does-not-detach",
        "not-free",
        "would-fall",
        "beyond-travel",
        "beyond-range",
        "unknown-name",
        "duplicate-name",
        "wrong-unit",
        "zero-direction",
        "hand-empty",
    ] {
        let n = codes.get(&format!("error {rule}")).copied().unwrap_or(0);
        assert!(n >= 2, "rule {rule} is broken in {n} file(s)");
    }
}

#[test]
fn every_example_is_accepted() {
    let library = Library::standard();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "lfo") {
            let (diagnostics, _, accepted) = run(&read(&path), &library);
            assert!(
                accepted && diagnostics.is_empty(),
                "{}: {diagnostics:#?}",
                path.display()
            );
            n += 1;
        }
    }
    assert!(n >= 5);
}

#[test]
fn a_task_kind_from_a_data_file_is_checked_without_compiler_change() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/check");
    let library = Library::standard_with("pour.toml", &read(&dir.join("pour.toml"))).unwrap();
    for (file, accept) in [("pour/ok.lfo", true), ("pour/err.lfo", false)] {
        let source = read(&dir.join(file));
        let (diagnostics, trace, accepted) = run(&source, &library);
        assert_eq!(accepted, accept, "{file}: {diagnostics:#?}");
        assert_eq!(found(&source, &diagnostics), expected(&source), "{file}");
        if accept {
            // While pouring, the cup carries the upright semantic constraint (rotation (1,0,2)).
            let trace = trace.unwrap();
            let pour_row = trace.lines().find(|l| l.contains(" pour ")).unwrap();
            assert!(
                pour_row.contains("upright (semantic)") && pour_row.contains("(1,0,2)"),
                "{pour_row}"
            );
        }
    }
    // Without the data file, `pour` is not a task at all.
    let (d, _, _) = run(&read(&dir.join("pour/ok.lfo")), &Library::standard());
    assert!(d.iter().any(|d| d.code == "lfoc::parse::unknown-task"));
}

#[test]
fn a_typing_rule_naming_a_missing_slot_is_rejected_on_load() {
    let bad = "[task.pour]\nsyntax = \"into target:object\"\n[task.pour.typing]\nholds = \"object\"\nrequires = [{ rule = \"feasible\", param = \"direction\" }]\n";
    let err = Library::standard_with("bad.toml", bad)
        .unwrap_err()
        .to_string();
    assert!(err.contains("`direction`"), "{err}");
    let unknown_rule = "[task.pour]\nsyntax = \"into target:object\"\n[task.pour.typing]\nholds = \"object\"\nrequires = [{ rule = \"levitates\" }]\n";
    assert!(Library::standard_with("bad.toml", unknown_rule).is_err());
}

#[test]
fn checked_program_carries_states_and_si_values() {
    let library = Library::standard();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let source = read(&dir.join("place_on_plate.lfo"));
    let (program, _) = syntax::parse(&source, &library);
    let checked = check(&source, &program, &library, Options::default());
    let p = checked.program.expect("accepted");
    assert_eq!(p.tasks.len(), 5);
    assert_eq!(p.tasks[2].spelling, "stg12");
    assert_eq!(p.tasks[2].kind, "ptg12");
    // After the pick-up the box is 10 cm higher; after the place it rests on the plate top.
    let z = |w: &lfoc::checked::WorldState| w.objects[0].translation.vector.z;
    assert!((z(&p.tasks[1].after) - 0.15).abs() < 1e-12);
    assert!((z(&p.tasks[3].after) - (0.015 + 0.05)).abs() < 1e-12);
    assert!(p.tasks[4].after.held.is_none());
    for w in p.tasks.windows(2) {
        assert_eq!(w[0].after, w[1].before);
    }
    assert!(checked.trace.is_none());
}

#[test]
fn explain_json_from_the_command_line() {
    let manifest = env!("CARGO_MANIFEST_DIR");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(["--format", "json", "check", "--explain"])
        .arg(Path::new(manifest).join("../../examples/place_on_plate.lfo"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let steps = doc["explain"][0]["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 6);
    let class = |i: usize| steps[i]["bodies"][0]["class"].as_str().unwrap().to_owned();
    assert_eq!([class(0), class(2), class(4)], ["3d-a", "3d-s", "3d-a"]);
    assert_eq!(
        steps[2]["bodies"][0]["rotation"],
        serde_json::json!([3, 0, 0])
    );
}
