//! The robot's start state and end (issue 13, item 1; docs/output.md "Start state"): the
//! trajectory starts at `--start` / `--start-from` or the target's `[home]`, ends back there
//! with `--end home` or where the last task leaves it with `--end stay`; a start outside the
//! limits or in collision is an error naming the joint or the two bodies. Each case runs the
//! built binary.
#![allow(clippy::disallowed_methods)]

use std::path::PathBuf;
use std::process::Command;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const PROGRAM: &str = "crates/lfoc/tests/data/compile/0001_small_cube_top.lfo";

/// Nextage's `[home]` (robots/nextage/manifest.toml).
const NEXTAGE_HOME: [f64; 6] = [0.0, -0.6, -2.268928, 0.0, 0.0, 0.0];

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn lfoc(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("lfoc runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn compile(extra: &[&str]) -> Run {
    let mut args = vec!["compile", "--target", "nextage", PROGRAM];
    args.extend_from_slice(extra);
    lfoc(&args)
}

/// The arm joints (the first six) of the trajectory's first and last points.
fn ends(stdout: &str) -> (Vec<f64>, Vec<f64>) {
    let doc: serde_json::Value = serde_json::from_str(stdout).expect("trajectory JSON");
    let points = doc["points"].as_array().expect("points");
    let arm = |p: &serde_json::Value| -> Vec<f64> {
        p["positions"].as_array().expect("positions")[..6]
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect()
    };
    (arm(&points[0]), arm(&points[points.len() - 1]))
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lfoc-start-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

#[test]
fn the_trajectory_starts_at_home_and_ends_there_unless_told_to_stay() {
    let home = compile(&[]);
    assert_eq!(home.code, 0, "{}", home.stderr);
    let (first, last) = ends(&home.stdout);
    assert!(close(&first, &NEXTAGE_HOME), "first point {first:?}");
    assert!(close(&last, &NEXTAGE_HOME), "last point {last:?}");
    // Byte-identical on a second run.
    assert_eq!(compile(&[]).stdout, home.stdout);

    let stay = compile(&["--end", "stay"]);
    assert_eq!(stay.code, 0, "{}", stay.stderr);
    let (first, last) = ends(&stay.stdout);
    assert!(close(&first, &NEXTAGE_HOME), "first point {first:?}");
    assert!(
        !close(&last, &NEXTAGE_HOME),
        "--end stay ends at home: {last:?}"
    );
}

#[test]
fn start_and_start_from_a_joint_state_give_the_same_trajectory() {
    let start = [0.1, -0.7, -2.0, 0.1, 0.0, 0.0];
    let text: Vec<String> = start.iter().map(|v| v.to_string()).collect();
    let given = compile(&["--start", &text.join(","), "--end", "stay"]);
    assert_eq!(given.code, 0, "{}", given.stderr);
    let (first, _) = ends(&given.stdout);
    assert!(close(&first, &start), "first point {first:?}");

    // A robot's /joint_states names every joint it has, in its own order.
    let dir = scratch("joint-state");
    let file = dir.join("joint_states.json");
    let names = [
        "HEAD_JOINT0",
        "RARM_JOINT5",
        "RARM_JOINT4",
        "RARM_JOINT3",
        "RARM_JOINT2",
        "RARM_JOINT1",
        "RARM_JOINT0",
        "CHEST_JOINT0",
    ];
    let positions = [
        0.0, start[5], start[4], start[3], start[2], start[1], start[0], 0.0,
    ];
    let state = serde_json::json!({
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
        "name": names,
        "position": positions,
        "velocity": [],
        "effort": [],
    });
    std::fs::write(&file, state.to_string()).unwrap();
    let from = compile(&[
        "--start-from",
        file.to_str().expect("UTF-8 path"),
        "--end",
        "stay",
    ]);
    assert_eq!(from.code, 0, "{}", from.stderr);
    assert_eq!(from.stdout, given.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_start_in_collision_outside_the_limits_or_of_the_wrong_size_is_an_error() {
    // The arm folded down into the robot's waist (the hand 0.30 m below the table top).
    let inside = compile(&["--start", "0,0.3,-1.0,0,0,0"]);
    assert_eq!(inside.code, 1, "{}", inside.stderr);
    assert!(
        inside.stderr.contains("lfoc::start::collision")
            && inside
                .stderr
                .contains("link \"WAIST\" overlaps the hand by"),
        "{}",
        inside.stderr
    );
    // Checked once, before the search: no list of candidates tried.
    assert!(
        !inside.stderr.contains("candidates tried"),
        "{}",
        inside.stderr
    );
    println!("{}", inside.stderr);

    // Values that do not fit the chain are a bad flag value (exit 2, docs/cli.md).
    let beyond = compile(&["--start", "0,-0.6,-2.268928,0,0,9"]);
    assert_eq!(beyond.code, 2, "{}", beyond.stderr);
    assert!(
        beyond.stderr.contains("outside its limits") && beyond.stderr.contains("RARM_JOINT5"),
        "{}",
        beyond.stderr
    );

    let short = compile(&["--start", "0,-0.6,-2.268928"]);
    assert_eq!(short.code, 2, "{}", short.stderr);
    assert!(
        short.stderr.contains("has 3 values") && short.stderr.contains("6 joints"),
        "{}",
        short.stderr
    );

    let words = compile(&["--start", "zero"]);
    assert_eq!(words.code, 2, "{}", words.stderr);
}
