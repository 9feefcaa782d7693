//! The independent physics replay (tests/replay/README.md, issue 20 item 5): every example,
//! compiled by this build of lfoc on every bundled robot, replayed in MuJoCo by Python code that
//! shares nothing with the compiler; and the replay's own self-tests, which plant faults and
//! require them caught. Without the `mujoco` Python package the tests say so and pass, unless
//! `CI` is set (CI installs it), where that is a failure.

use std::path::Path;
use std::process::Command;

/// Runs `python3 ARGS` in the repository root with `LFOC` set to this build's binary.
fn python(args: &[&str]) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let probe = Command::new("python3")
        .args(["-c", "import mujoco"])
        .output();
    let missing = match probe {
        Err(e) => Some(format!("python3 cannot be run: {e}")),
        Ok(out) if !out.status.success() => {
            Some(String::from_utf8_lossy(&out.stderr).trim().to_string())
        }
        Ok(_) => None,
    };
    if let Some(why) = missing {
        assert!(
            std::env::var_os("CI").is_none(),
            "the physics replay needs Python 3 with mujoco (pip install mujoco): {why}"
        );
        eprintln!("replay skipped: Python 3 with mujoco is not available ({why})");
        return;
    }
    let status = Command::new("python3")
        .args(args)
        .current_dir(root)
        .env("LFOC", env!("CARGO_BIN_EXE_lfoc"))
        .status()
        .expect("python3 runs");
    assert!(status.success(), "python3 {} failed", args.join(" "));
}

#[test]
fn every_example_replays_in_mujoco() {
    python(&[
        "tests/replay/replay.py",
        "--lfoc",
        env!("CARGO_BIN_EXE_lfoc"),
    ]);
}

#[test]
fn the_replay_catches_planted_faults() {
    python(&["tests/replay/test_replay.py"]);
}
