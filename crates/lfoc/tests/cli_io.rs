//! The command line with bad input and hostile outputs (issue 15, docs/cli.md): `-o` never
//! destroys an input or a special file, write errors and closed pipes never panic, huge or
//! deeply nested input ends in a bounded diagnostic, and `-`, a BOM and an empty program behave
//! the same in every command. Each case runs the built binary.
#![allow(clippy::disallowed_methods)]

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const EXAMPLE: &str = "examples/place_on_plate.lfo";

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn lfoc_with(args: &[&str], stdin: &[u8]) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .current_dir(ROOT)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lfoc runs");
    let mut input = child.stdin.take().expect("stdin");
    let _ = input.write_all(stdin);
    drop(input);
    let out = child.wait_with_output().expect("lfoc ends");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn lfoc(args: &[&str]) -> Run {
    lfoc_with(args, b"")
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lfoc-cli-io-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 temp path")
}

#[test]
fn output_onto_an_input_is_refused_and_the_input_kept() {
    let dir = scratch("onto-input");
    let program = dir.join("p.lfo");
    let original = std::fs::read_to_string(Path::new(ROOT).join(EXAMPLE)).unwrap();
    std::fs::write(&program, &original).unwrap();
    let link = dir.join("link.lfo");
    std::os::unix::fs::symlink(&program, &link).unwrap();
    let hard = dir.join("hard.lfo");
    std::fs::hard_link(&program, &hard).unwrap();
    for target in [&program, &link, &hard] {
        let run = lfoc(&["compile", "--target", "fetch", s(&program), "-o", s(target)]);
        assert_eq!(run.code, 1, "{}: {}", target.display(), run.stderr);
        assert!(run.stderr.contains("is the input"), "{}", run.stderr);
        assert_eq!(std::fs::read_to_string(&program).unwrap(), original);
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    // import and observe keep their inputs too.
    let plan = dir.join("plan.json");
    std::fs::copy(
        Path::new(ROOT).join("tests/data/import/ites_place_on_plate.json"),
        &plan,
    )
    .unwrap();
    let before = std::fs::read(&plan).unwrap();
    let run = lfoc(&["import", "--from", "ites", s(&plan), "-o", s(&plan)]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert_eq!(std::fs::read(&plan).unwrap(), before);
}

#[test]
fn output_onto_a_link_a_fifo_a_directory_or_a_device_is_refused() {
    let dir = scratch("special");
    let elsewhere = dir.join("elsewhere.json");
    std::fs::write(&elsewhere, "keep").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&elsewhere, &link).unwrap();
    let fifo = dir.join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    let mut targets = vec![link.clone(), dir.clone(), PathBuf::from("/dev/full")];
    if made.is_ok_and(|s| s.success()) {
        targets.push(fifo.clone());
    }
    for target in &targets {
        let run = lfoc(&["compile", "--target", "fetch", EXAMPLE, "-o", s(target)]);
        assert_eq!(run.code, 1, "{}: {}", target.display(), run.stderr);
        assert!(
            run.stderr.contains("symbolic link") || run.stderr.contains("regular file"),
            "{}",
            run.stderr
        );
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), "keep");
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_full_disk_on_stdout_is_exit_1_with_a_message() {
    let full = std::fs::File::create("/dev/full").expect("/dev/full");
    for args in [
        &["targets"][..],
        &["check", "--format", "json", EXAMPLE],
        &["fmt", EXAMPLE],
        &["compile", "--target", "fetch", EXAMPLE],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_lfoc"))
            .args(args)
            .current_dir(ROOT)
            .stdout(full.try_clone().unwrap())
            .stderr(Stdio::piped())
            .output()
            .expect("lfoc runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot write to standard output"),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn a_closed_pipe_on_stdout_is_a_quiet_exit_in_every_subcommand() {
    for args in [
        &["targets"][..],
        &[
            "fk", "--target", "nextage", "0", "-0.7", "-1.4", "-0.5", "0", "0",
        ],
        &["fmt", EXAMPLE],
        &["check", "--explain", EXAMPLE],
        &["check", "--format", "json", EXAMPLE],
        &["compile", "--target", "fetch", EXAMPLE],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_lfoc"))
            .args(args)
            .current_dir(ROOT)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("lfoc runs");
        // Close the read end before the command writes.
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("lfoc ends");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[test]
fn deep_nesting_is_one_diagnostic_not_a_stack_overflow() {
    let program = format!("ptg12 via {};\n", "[".repeat(20_000));
    for args in [
        &["check", "-"][..],
        &["fmt", "-"],
        &["compile", "--target", "fetch", "-"],
    ] {
        let run = lfoc_with(args, program.as_bytes());
        assert_eq!(run.code, 1, "{args:?}: {}", run.stderr);
        assert!(
            run.stderr.contains("lfoc::parse::too-deep"),
            "{args:?}: {}",
            run.stderr
        );
    }
}

#[test]
fn many_errors_on_one_long_line_are_bounded() {
    let program = "{".repeat(100_000);
    let started = std::time::Instant::now();
    let run = lfoc_with(&["check", "-"], program.as_bytes());
    assert_eq!(run.code, 1);
    assert!(
        run.stderr.contains("more diagnostics not shown"),
        "{}",
        &run.stderr[..2000.min(run.stderr.len())]
    );
    assert!(
        run.stderr.len() < 100_000,
        "{} bytes of diagnostics",
        run.stderr.len()
    );
    assert!(started.elapsed().as_secs() < 30, "{:?}", started.elapsed());
    let json = lfoc_with(&["check", "--format", "json", "-"], program.as_bytes());
    let doc: serde_json::Value = serde_json::from_str(&json.stdout).expect("one JSON document");
    let items = doc["diagnostics"].as_array().unwrap();
    assert_eq!(items.len(), 51);
    assert_eq!(items[50]["code"], "lfoc::limit::more-diagnostics");
}

#[test]
fn the_input_limit_is_a_diagnostic_and_a_flag_raises_it() {
    let program = std::fs::read(Path::new(ROOT).join(EXAMPLE)).unwrap();
    let run = lfoc_with(&["check", "--max-input-size", "100", "-"], &program);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("lfoc::io::too-large"), "{}", run.stderr);
    assert!(run.stderr.contains("--max-input-size"), "{}", run.stderr);
    let run = lfoc_with(&["check", "--max-input-size", "1M", "-"], &program);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = lfoc(&["check", "--max-input-size", "lots", EXAMPLE]);
    assert_eq!(run.code, 2, "{}", run.stderr);
}

#[test]
fn standard_input_a_bom_and_bad_bytes_are_read_the_same_everywhere() {
    let program = std::fs::read(Path::new(ROOT).join(EXAMPLE)).unwrap();
    let mut bom = b"\xEF\xBB\xBF".to_vec();
    bom.extend_from_slice(&program);
    for args in [
        &["check", "-"][..],
        &["fmt", "--check", "-"],
        &["compile", "--target", "fetch", "-"],
    ] {
        let run = lfoc_with(args, &bom);
        assert_eq!(run.code, 0, "{args:?}: {}", run.stderr);
    }
    let fmt = lfoc_with(&["fmt", "-"], &program);
    assert_eq!(fmt.code, 0, "{}", fmt.stderr);
    assert_eq!(fmt.stdout.as_bytes(), &program[..]);
    let mut bad = program.clone();
    bad.splice(0..0, b"\x1b[31m\xff\xfe".iter().copied());
    for args in [&["check", "-"][..], &["compile", "--target", "fetch", "-"]] {
        let run = lfoc_with(args, &bad);
        assert_eq!(run.code, 1, "{args:?}: {}", run.stderr);
        assert!(run.stderr.contains("lfoc::io::not-utf8"), "{}", run.stderr);
        assert!(
            !run.stderr.contains('\u{1b}'),
            "raw bytes echoed: {:?}",
            run.stderr
        );
    }
    let run = lfoc(&["fmt", "--write", "-"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
}

#[test]
fn an_empty_program_is_an_error_for_compile_and_a_warning_for_check() {
    for source in ["", "scene {\n  table = surface plane +z 0 m;\n}\n"] {
        let run = lfoc_with(&["compile", "--target", "fetch", "-"], source.as_bytes());
        assert_eq!(run.code, 1, "{source:?}: {}", run.stderr);
        assert!(
            run.stderr.contains("lfoc::program::no-tasks"),
            "{}",
            run.stderr
        );
        assert!(run.stdout.is_empty());
        let run = lfoc_with(&["check", "-"], source.as_bytes());
        assert_eq!(run.code, 0, "{source:?}: {}", run.stderr);
        assert!(
            run.stderr.contains("lfoc::program::no-tasks"),
            "{}",
            run.stderr
        );
    }
}

#[test]
fn compile_diagnostics_as_json_are_the_one_schema() {
    let run = lfoc_with(
        &[
            "compile",
            "--target",
            "fetch",
            "--message-format",
            "json",
            "-",
        ],
        b"grasp box passive;\n",
    );
    assert_eq!(run.code, 1, "{}", run.stderr);
    let doc: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON document");
    assert_eq!(doc["schema"], "lfoc.diagnostics/1");
    assert!(doc["diagnostics"].as_array().is_some_and(|d| !d.is_empty()));
}

#[test]
fn flags_that_do_not_apply_are_usage_errors() {
    for args in [
        &[
            "compile",
            "--target",
            "fetch",
            "--emit",
            "hand-plan",
            "--format",
            "ros",
            EXAMPLE,
        ][..],
        &["compile", "--target", "fetch", "--joints", "arm", EXAMPLE],
        &[
            "compile",
            "--target",
            "fetch",
            "--emit",
            "hand-plan",
            "--joints",
            "arm",
            "--format",
            "json",
            EXAMPLE,
        ],
    ] {
        let run = lfoc(args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
    }
}
