//! The independent physics replay (tests/replay/README.md, issue 20 item 5): every example,
//! compiled by this build of lfoc on every bundled robot, replayed in MuJoCo by Python code that
//! shares nothing with the compiler, judged case by case from its JSON report against
//! `REPLAY_KNOWN_FAILING`; and the replay's own self-tests, which plant faults and require them
//! caught (they must always pass). When the replay cannot run on this machine (no Python 3 with
//! `mujoco`, or no upstream reference files in ../shared/reference, which the Shadow Lite's
//! fingers are read from) the tests say so and pass, unless `CI` is set, where that is a failure.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The exit status of replay.py and test_replay.py when they cannot run on this machine (mujoco
/// is not importable, or the upstream reference is absent); their stderr says which.
const CANNOT_RUN: i32 = 3;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Passes saying why the replay is skipped, or fails when `CI` is set (CI installs mujoco and
/// provides the reference).
fn skip(why: &str) {
    assert!(
        std::env::var_os("CI").is_none(),
        "the physics replay cannot run: {why}"
    );
    eprintln!("replay skipped: {why}");
}

/// Runs `python3 ARGS` in the repository root with `LFOC` set to this build's binary and echoes
/// its output; `None` when the replay cannot run here (after `skip`).
fn python(args: &[&str]) -> Option<Output> {
    match Command::new("python3")
        .args(["-c", "import mujoco"])
        .output()
    {
        Err(e) => {
            skip(&format!("python3 cannot be run: {e}"));
            return None;
        }
        Ok(out) if !out.status.success() => {
            let why = String::from_utf8_lossy(&out.stderr);
            skip(&format!(
                "Python 3 with mujoco is not available (pip install -r tests/replay/requirements.txt): {}",
                why.trim()
            ));
            return None;
        }
        Ok(_) => {}
    }
    let out = Command::new("python3")
        .args(args)
        .current_dir(repo_root())
        .env("LFOC", env!("CARGO_BIN_EXE_lfoc"))
        .output()
        .expect("python3 runs");
    print!("{}", String::from_utf8_lossy(&out.stdout));
    eprint!("{}", String::from_utf8_lossy(&out.stderr));
    if out.status.code() == Some(CANNOT_RUN) {
        skip(String::from_utf8_lossy(&out.stderr).trim());
        return None;
    }
    Some(out)
}

/// The cases (example/robot) today's compiler lowers but fails the replay on, each with its
/// deepest collision (December 2026). Every other case that compiles must pass, and every case
/// here must still fail: when the compiler is fixed, the test says so and the entry goes.
/// (The wipe on both robots was here, its fingertips 21.1 mm into the table while closing and
/// opening, until the hand file's fingers followed the posture and the grasp from above was
/// raised to keep them above the table: issue 20, item 2.)
const REPLAY_KNOWN_FAILING: &[&str] = &[];

/// The cases the compiler refuses (no collision-free lowering: `KNOWN_UNREACHABLE` in
/// tests/examples_compile.rs says why). The replay must report them as not compiled; one that
/// compiles again must leave this list (and then pass the replay or be listed above).
const REPLAY_NOT_COMPILED: &[&str] = &["drawer/fetch", "drawer/nextage"];

/// Every example on every bundled robot: the cases replay.py must report.
fn expected_cases() -> BTreeSet<String> {
    let examples = repo_root().join("examples");
    let mut cases = BTreeSet::new();
    for entry in std::fs::read_dir(&examples).expect("examples/ is readable") {
        let path = entry.expect("examples/ entry").path();
        if path.extension().is_some_and(|e| e == "lfo") {
            let stem = path.file_stem().unwrap().to_string_lossy().to_string();
            for robot in ["fetch", "nextage"] {
                cases.insert(format!("{stem}/{robot}"));
            }
        }
    }
    cases
}

/// What went wrong with one case of the replay's JSON, if anything.
fn judge(case: &Value) -> Option<String> {
    let name = case["case"].as_str().unwrap_or("?");
    let passed = case["pass"].as_bool() == Some(true);
    let failures = case["failures"]
        .as_array()
        .map(|f| {
            f.iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join("; ")
        })
        .unwrap_or_default();
    let known = REPLAY_KNOWN_FAILING.contains(&name);
    let refused =
        case["replayed"].as_bool() != Some(true) && failures.contains("lfoc compile failed");
    if REPLAY_NOT_COMPILED.contains(&name) {
        return (!refused).then(|| {
            format!("case {name} compiles now: remove it from REPLAY_NOT_COMPILED ({failures})")
        });
    }
    if known && passed {
        Some(format!(
            "case {name} now passes the replay: remove it from REPLAY_KNOWN_FAILING"
        ))
    } else if known && case["replayed"].as_bool() != Some(true) {
        Some(format!(
            "case {name} (known to fail the replay) could not be replayed at all: {failures}"
        ))
    } else if !known && !passed {
        let deepest = &case["deepest"];
        let text = |key: &str| deepest[key].as_str().unwrap_or("-").to_string();
        Some(format!(
            "case {name} fails the replay (deepest: {} in {} {} mm at {} s, {}): {failures}",
            text("part"),
            text("body"),
            deepest["depth_mm"],
            deepest["time_s"],
            text("task")
        ))
    } else {
        None
    }
}

#[test]
#[allow(clippy::disallowed_methods)] // reads the replay's own JSON report
fn every_example_replays_in_mujoco() {
    let json = Path::new(env!("CARGO_TARGET_TMPDIR")).join("replay.json");
    let _ = std::fs::remove_file(&json);
    let json_arg = json.to_string_lossy().to_string();
    let args = [
        "tests/replay/replay.py",
        "--lfoc",
        env!("CARGO_BIN_EXE_lfoc"),
        "--json",
        &json_arg,
    ];
    let Some(out) = python(&args) else { return };
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "python3 {} ended with {} (0: all pass, 1: some fail)",
        args.join(" "),
        out.status
    );
    let text = std::fs::read_to_string(&json).expect("replay.py --json wrote its report");
    let report: Value = serde_json::from_str(&text).expect("the replay's report is JSON");
    assert_eq!(report["format"], "lfoc.replay/1");
    let cases = report["cases"].as_array().expect("cases");
    let names: BTreeSet<String> = cases
        .iter()
        .filter_map(|c| c["case"].as_str().map(str::to_string))
        .collect();
    assert_eq!(
        names,
        expected_cases(),
        "the replay reports every example on every robot"
    );
    let mut problems: Vec<String> = cases.iter().filter_map(judge).collect();
    for known in REPLAY_KNOWN_FAILING.iter().chain(REPLAY_NOT_COMPILED) {
        if !names.contains(*known) {
            problems.push(format!(
                "REPLAY_KNOWN_FAILING names {known}, which is no case of the replay"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let failed = cases.iter().any(|c| c["pass"].as_bool() != Some(true));
    assert_eq!(
        out.status.code(),
        Some(i32::from(failed)),
        "the exit status agrees with the cases"
    );
}

#[test]
fn the_replay_catches_planted_faults() {
    let Some(out) = python(&["tests/replay/test_replay.py"]) else {
        return;
    };
    assert!(
        out.status.success(),
        "the replay's self-tests fail (tests/replay/test_replay.py)"
    );
}
