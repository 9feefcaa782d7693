//! The independent physics replay (tests/replay/README.md, issue 20 item 5): every example,
//! compiled by this build of lfoc on every bundled robot, replayed in MuJoCo by Python code that
//! shares nothing with the compiler; and the replay's own self-tests, which plant faults and
//! require them caught. When the replay cannot run on this machine (no Python 3 with `mujoco`, or
//! no upstream reference files in ../shared/reference, which the Shadow Lite's fingers are read
//! from) the tests say so and pass, unless `CI` is set, where that is a failure.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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

#[test]
fn every_example_replays_in_mujoco() {
    let args = [
        "tests/replay/replay.py",
        "--lfoc",
        env!("CARGO_BIN_EXE_lfoc"),
    ];
    let Some(out) = python(&args) else { return };
    assert!(out.status.success(), "python3 {} failed", args.join(" "));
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
