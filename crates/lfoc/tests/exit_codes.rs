//! One exit-code rule for every subcommand (issue 15, item 5; docs/cli.md "Exit codes"): 0 done,
//! 1 the input is wrong or the output cannot be written, 2 the command line is wrong. The table
//! below gives each fault once with its code and every subcommand it can happen in, so the same
//! fault cannot get two codes: a new subcommand or reader joins the rows it can meet. Each case
//! runs the built binary.
#![allow(clippy::disallowed_methods)]

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const EXAMPLE: &str = "examples/place_on_plate.lfo";
const PLAN: &str = "tests/data/import/ites_place_on_plate.json";

/// The scratch files the rows name (`{dir}` in an argument is this test's scratch directory).
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lfoc-exit-codes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bad_bytes: &[u8] = b"grasp \xff\xfe box passive;\n";
    for name in ["bad.lfo", "bad.json", "bad.csv"] {
        std::fs::write(dir.join(name), bad_bytes).unwrap();
    }
    // A program whose scene has no `box`: a checker error.
    std::fs::write(dir.join("wrong.lfo"), "grasp box passive;\n").unwrap();
    std::fs::write(dir.join("wrong.json"), "{\"not\": \"a plan\"}").unwrap();
    std::fs::write(dir.join("wrong.csv"), "a,b\n1,2\n").unwrap();
    // Copies that `-o` must refuse to overwrite.
    std::fs::copy(Path::new(ROOT).join(EXAMPLE), dir.join("p.lfo")).unwrap();
    std::fs::copy(Path::new(ROOT).join(PLAN), dir.join("plan.json")).unwrap();
    // A demonstration folder whose recording is not UTF-8, and one whose recording is malformed.
    for (name, body) in [
        ("demo_bad", bad_bytes),
        ("demo_wrong", b"{\"frames\": [".as_slice()),
    ] {
        let demo = dir.join(name);
        std::fs::create_dir_all(&demo).unwrap();
        std::fs::write(demo.join("body.json"), body).unwrap();
        std::fs::write(demo.join("transcript.json"), "[]").unwrap();
        std::fs::write(demo.join("camera.json"), "{}").unwrap();
        std::fs::copy(
            Path::new(ROOT).join("tests/data/observe/place_on_plate.scene.lfo"),
            demo.join("scene.lfo"),
        )
        .unwrap();
    }
    dir
}

struct Run {
    code: Option<i32>,
    stderr: String,
}

fn lfoc(args: &[String], stdin: &[u8]) -> Run {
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
        code: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The tool pose of Nextage at a configuration, as `ik --pose` takes it (`x,y,z,qx,qy,qz,qw`),
/// straight from `fk`'s JSON: one quaternion order in and out.
fn nextage_tool_pose() -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args([
            "--format", "json", "fk", "--target", "nextage", "0.1", "-0.7", "-1.4", "-0.5", "0.2",
            "0.1",
        ])
        .current_dir(ROOT)
        .output()
        .expect("fk runs");
    assert_eq!(out.status.code(), Some(0));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("fk JSON");
    let base = &doc["tool"]["base"];
    let numbers: Vec<String> = ["xyz", "quat_xyzw"]
        .iter()
        .flat_map(|k| base[k].as_array().expect("fk pose").clone())
        .map(|v| v.as_f64().expect("a number").to_string())
        .collect();
    assert_eq!(numbers.len(), 7, "{base}");
    numbers.join(",")
}

/// One fault, its code, and every command line (with standard input) it appears in.
struct Row {
    fault: &'static str,
    code: i32,
    cases: Vec<(Vec<&'static str>, &'static [u8])>,
}

#[test]
fn the_same_fault_has_the_same_exit_code_in_every_subcommand() {
    let dir = scratch();
    let pose = nextage_tool_pose();
    let csv = dir.join("poses.csv");
    let header = "x,y,z,qx,qy,qz,qw";
    std::fs::write(&csv, format!("{header}\n{pose}\n")).unwrap();
    let program = std::fs::read(Path::new(ROOT).join(EXAMPLE)).unwrap();
    let program: &'static [u8] = Box::leak(program.into_boxed_slice());
    let nextage_q = ["0.1", "-0.7", "-1.4", "-0.5", "0.2", "0.1"];
    let fk: Vec<&'static str> = ["fk", "--target", "nextage"]
        .into_iter()
        .chain(nextage_q)
        .collect();
    let pose: &'static str = Box::leak(pose.into_boxed_str());
    let no_stdin: &[u8] = b"";
    let rows = vec![
        Row {
            fault: "none: the command does its work",
            code: 0,
            cases: vec![
                (vec!["check", EXAMPLE], no_stdin),
                (vec!["check", "-"], program),
                (vec!["fmt", EXAMPLE], no_stdin),
                (vec!["fmt", "-"], program),
                (
                    vec!["compile", "--target", "fetch", "--emit", "hand-plan", "-"],
                    program,
                ),
                (vec!["targets"], no_stdin),
                (fk.clone(), no_stdin),
                (vec!["ik", "--target", "nextage", "--pose", pose], no_stdin),
                (
                    vec!["ik", "--target", "nextage", "--csv", "{dir}/poses.csv"],
                    no_stdin,
                ),
            ],
        },
        Row {
            fault: "a file named on the command line does not exist",
            code: 2,
            cases: vec![
                (vec!["check", "{dir}/none.lfo"], no_stdin),
                (vec!["fmt", "{dir}/none.lfo"], no_stdin),
                (
                    vec!["compile", "--target", "fetch", "{dir}/none.lfo"],
                    no_stdin,
                ),
                (
                    vec!["place", "--target", "fetch", "{dir}/none.lfo"],
                    no_stdin,
                ),
                (
                    vec![
                        "compile",
                        "--target",
                        "fetch",
                        "--scene",
                        "{dir}/none.json",
                        EXAMPLE,
                    ],
                    no_stdin,
                ),
                (
                    vec!["import", "--from", "ites", "{dir}/none.json"],
                    no_stdin,
                ),
                (vec!["observe", "{dir}/no_demo"], no_stdin),
                (
                    vec!["ik", "--target", "nextage", "--csv", "{dir}/none.csv"],
                    no_stdin,
                ),
            ],
        },
        Row {
            fault: "a --target that names no robot",
            code: 2,
            cases: vec![
                (vec!["compile", "--target", "nobot", EXAMPLE], no_stdin),
                (vec!["place", "--target", "nobot", EXAMPLE], no_stdin),
                (
                    vec!["compile", "--target", "{dir}/nobot", EXAMPLE],
                    no_stdin,
                ),
                (vec!["fk", "--target", "nobot", "0"], no_stdin),
                (vec!["ik", "--target", "nobot", "--pose", pose], no_stdin),
            ],
        },
        Row {
            fault: "an unknown flag",
            code: 2,
            cases: [
                "check", "fmt", "compile", "place", "targets", "fk", "ik", "observe", "import",
            ]
            .into_iter()
            .map(|c| (vec![c, "--no-such-flag"], no_stdin))
            .collect(),
        },
        Row {
            fault: "a bad flag value or a flag that does not apply",
            code: 2,
            cases: vec![
                (vec!["--format", "ros", "check", EXAMPLE], no_stdin),
                (vec!["--format", "csv", "fmt", EXAMPLE], no_stdin),
                (vec!["--format", "yaml", "targets"], no_stdin),
                (vec!["--max-input-size", "lots", "check", EXAMPLE], no_stdin),
                (
                    vec!["compile", "--target", "fetch", "--joints", "arm", EXAMPLE],
                    no_stdin,
                ),
                (
                    vec!["compile", "--target", "fetch", "--base", "1,2", EXAMPLE],
                    no_stdin,
                ),
                (
                    vec![
                        "compile",
                        "--target",
                        "fetch",
                        "--base",
                        "auto",
                        "--emit",
                        "hand-plan",
                        EXAMPLE,
                    ],
                    no_stdin,
                ),
                (
                    vec!["place", "--target", "fetch", "--best", "0", EXAMPLE],
                    no_stdin,
                ),
                (
                    vec!["--format", "ros", "place", "--target", "fetch", EXAMPLE],
                    no_stdin,
                ),
                (vec!["import", "--from", "nowhere", PLAN], no_stdin),
                (vec!["fk", "--target", "nextage", "0", "0"], no_stdin),
                (
                    vec!["ik", "--target", "nextage", "--pose", "1,2,3"],
                    no_stdin,
                ),
                (
                    vec!["ik", "--target", "nextage", "--pose", "0,0,0,0,0,0,2"],
                    no_stdin,
                ),
                (vec!["fmt", "--write", "-"], no_stdin),
            ],
        },
        Row {
            fault: "a file that is not UTF-8",
            code: 1,
            cases: vec![
                (vec!["check", "{dir}/bad.lfo"], no_stdin),
                (vec!["fmt", "{dir}/bad.lfo"], no_stdin),
                (
                    vec!["compile", "--target", "fetch", "{dir}/bad.lfo"],
                    no_stdin,
                ),
                (
                    vec!["place", "--target", "fetch", "{dir}/bad.lfo"],
                    no_stdin,
                ),
                (
                    vec![
                        "compile",
                        "--target",
                        "fetch",
                        "--scene",
                        "{dir}/bad.json",
                        EXAMPLE,
                    ],
                    no_stdin,
                ),
                (vec!["import", "--from", "ites", "{dir}/bad.json"], no_stdin),
                (vec!["observe", "{dir}/demo_bad"], no_stdin),
                (
                    vec!["ik", "--target", "nextage", "--csv", "{dir}/bad.csv"],
                    no_stdin,
                ),
            ],
        },
        Row {
            fault: "a file larger than the input limit",
            code: 1,
            cases: vec![
                (vec!["--max-input-size", "64", "check", EXAMPLE], no_stdin),
                (vec!["--max-input-size", "64", "fmt", "-"], program),
                (
                    vec![
                        "--max-input-size",
                        "64",
                        "compile",
                        "--target",
                        "fetch",
                        EXAMPLE,
                    ],
                    no_stdin,
                ),
                (
                    vec!["--max-input-size", "64", "import", "--from", "ites", PLAN],
                    no_stdin,
                ),
                (
                    vec!["--max-input-size", "64", "observe", "{dir}/demo_wrong"],
                    no_stdin,
                ),
                (
                    vec![
                        "--max-input-size",
                        "16",
                        "ik",
                        "--target",
                        "nextage",
                        "--csv",
                        "{dir}/poses.csv",
                    ],
                    no_stdin,
                ),
            ],
        },
        Row {
            fault: "the input has errors",
            code: 1,
            cases: vec![
                (vec!["check", "{dir}/wrong.lfo"], no_stdin),
                (vec!["fmt", "-"], b"ptg11 up 10 km;\n"),
                (
                    vec!["compile", "--target", "fetch", "{dir}/wrong.lfo"],
                    no_stdin,
                ),
                (
                    vec!["place", "--target", "fetch", "{dir}/wrong.lfo"],
                    no_stdin,
                ),
                (
                    vec![
                        "compile",
                        "--target",
                        "fetch",
                        "--scene",
                        "{dir}/wrong.json",
                        EXAMPLE,
                    ],
                    no_stdin,
                ),
                (
                    vec!["import", "--from", "ites", "{dir}/wrong.json"],
                    no_stdin,
                ),
                // The plan lacks geometry: the program is written with holes (docs/import.md).
                (vec!["import", "--from", "ites", PLAN], no_stdin),
                (vec!["observe", "{dir}/demo_wrong"], no_stdin),
                (
                    vec!["ik", "--target", "nextage", "--csv", "{dir}/wrong.csv"],
                    no_stdin,
                ),
                (
                    vec!["ik", "--target", "nextage", "--pose", "3,0,0,0,0,0,1"],
                    no_stdin,
                ),
            ],
        },
        Row {
            fault: "-o cannot be written (a device, or the input itself)",
            code: 1,
            cases: vec![
                (
                    vec!["compile", "--target", "fetch", EXAMPLE, "-o", "/dev/full"],
                    no_stdin,
                ),
                (
                    vec![
                        "compile",
                        "--target",
                        "fetch",
                        "{dir}/p.lfo",
                        "-o",
                        "{dir}/p.lfo",
                    ],
                    no_stdin,
                ),
                (
                    vec!["import", "--from", "ites", PLAN, "-o", "/dev/full"],
                    no_stdin,
                ),
                (
                    vec![
                        "import",
                        "--from",
                        "ites",
                        "{dir}/plan.json",
                        "-o",
                        "{dir}/plan.json",
                    ],
                    no_stdin,
                ),
            ],
        },
    ];
    let dir_text = dir.to_str().expect("UTF-8 temp path");
    let mut wrong = Vec::new();
    let mut cases = 0;
    for row in &rows {
        for (args, stdin) in &row.cases {
            let args: Vec<String> = args.iter().map(|a| a.replace("{dir}", dir_text)).collect();
            let run = lfoc(&args, stdin);
            cases += 1;
            if run.stderr.contains("panicked") || run.code != Some(row.code) {
                wrong.push(format!(
                    "{}: `lfoc {}` exits {:?}, expected {}: {}",
                    row.fault,
                    args.join(" "),
                    run.code,
                    row.code,
                    run.stderr.lines().take(3).collect::<Vec<_>>().join(" / ")
                ));
            } else if row.code != 0 && run.stderr.trim().is_empty() {
                wrong.push(format!(
                    "{}: `lfoc {}` exits {} without a word",
                    row.fault,
                    args.join(" "),
                    row.code
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {cases} cases:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
    // `-o` kept what it refused.
    assert_eq!(
        std::fs::read(dir.join("p.lfo")).unwrap(),
        std::fs::read(Path::new(ROOT).join(EXAMPLE)).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
