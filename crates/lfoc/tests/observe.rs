//! `lfoc observe`: round trips (task sequence → synthetic Kinect recording → observe → task
//! sequence) for the place-on-plate, shelf and drawer demonstrations, and one test per bad-input
//! diagnostic. The demonstrations are the scenes in tests/data/observe/ plus the task lists in
//! observe_script/.

mod observe_script;

use observe_script::*;

use lfoc::checked::Laterality;
use lfoc::geometry::Vec3;
use lfoc::observe::{self, synth, DemoTexts, FileDiagnostic};

#[test]
fn place_on_plate_round_trips() {
    let (got, text) = round_trip(&place_on_plate(), &synth::SynthOptions::default());
    // The grasp type was not said: it is written as passive, with a warning.
    assert_eq!(got.warnings.len(), 1, "{:?}", got.warnings);
    assert!(text.contains("grasp box passive approach -z"), "{text}");
    assert!(text.contains("ptg11 +z 10 cm"), "{text}");
    assert!(text.contains("ptg13 onto plate"), "{text}");
    // The via points are the box's centre: the hand path lowered by the 7 cm between the hand
    // and the box's centre at the grasp (hand at z 0.12, box centre at z 0.05).
    let bring = &got.tasks[2];
    let offset = bring.held_offset.expect("the box is held");
    assert_close("held offset", offset, Vec3::new(0.0, 0.0, -0.07));
    assert_close(
        "last via point of the box",
        bring.via[bring.via.len() - 1] + offset,
        Vec3::new(0.05, 0.1, 0.13),
    );
    // The written list ends at the box's centre, not at the hand.
    let list = text.split("stg12 via [").nth(1).unwrap();
    let last = list[..list.find(']').unwrap()].rsplit('(').next().unwrap();
    let xyz: Vec<f64> = last
        .trim_end_matches(')')
        .split(',')
        .map(|n| n.trim().parse().unwrap())
        .collect();
    assert_close(
        "written last via point",
        Vec3::new(xyz[0], xyz[1], xyz[2]),
        Vec3::new(0.05, 0.1, 0.13),
    );
    assert!(text.contains("release depart +z"), "{text}");
    assert_eq!(text.matches("// t = ").count(), 5, "{text}");
}

#[test]
fn shelf_round_trip_keeps_the_detour() {
    let (got, text) = round_trip(
        &shelf(),
        &synth::SynthOptions {
            seed: 7,
            ..Default::default()
        },
    );
    let bring = &got.tasks[2];
    assert_eq!(
        bring.via.len(),
        3,
        "the detour up and across is kept: {text}"
    );
    assert!(got.warnings.is_empty(), "{:?}", got.warnings);
    assert!(text.contains("grasp cup passive approach +x"), "{text}");
}

#[test]
fn drawer_round_trips() {
    let (_, text) = round_trip(
        &drawer(),
        &synth::SynthOptions {
            seed: 3,
            ..Default::default()
        },
    );
    assert!(text.contains("grasp drawer lazy approach +x"), "{text}");
    // The pull overshoots the 10 cm travel by a millimetre or so: it is read as the full travel.
    assert!(text.contains("ptg3 -x 10 cm start"), "{text}");
}

#[test]
fn a_walking_bystander_does_not_take_over() {
    // The bystander has the lower body id and swings their arms more than the demonstrator moves.
    let options = synth::SynthOptions {
        seed: 11,
        demonstrator_id: 5,
        bystander_id: Some(2),
        ..Default::default()
    };
    round_trip(&place_on_plate(), &options);
}

#[test]
fn heavier_jitter_and_drops_are_tolerated() {
    let options = synth::SynthOptions {
        seed: 5,
        jitter: 0.005,
        drop_rate: 0.08,
        lost_rate: 0.03,
        ..Default::default()
    };
    round_trip(&shelf(), &options);
}

#[test]
fn a_left_handed_demonstration_is_seen_as_left() {
    let mut want = drawer();
    want.laterality = Laterality::Left;
    for t in &mut want.tasks {
        t.hand = Laterality::Left;
    }
    let (got, text) = round_trip(&want, &synth::SynthOptions::default());
    assert_eq!(got.laterality, Laterality::Left);
    assert!(text.contains("hand left shadow_lite;"), "{text}");
}

#[test]
fn output_is_deterministic() {
    let demo = synth::render(&place_on_plate(), &synth::SynthOptions::default());
    let again = synth::render(&place_on_plate(), &synth::SynthOptions::default());
    assert_eq!(demo.texts.body, again.texts.body);
    let a = observe::write::program_text(&observe::observe(&demo.texts).unwrap()).unwrap();
    let b = observe::write::program_text(&observe::observe(&again.texts).unwrap()).unwrap();
    assert_eq!(a, b);
}

// ---------------------------------------------------------------------------------------------
// Bad input: each a diagnostic, never a panic.

fn demo() -> DemoTexts {
    synth::render(&place_on_plate(), &synth::SynthOptions::default()).texts
}

fn failure(texts: &DemoTexts) -> Vec<FileDiagnostic> {
    match observe::observe(texts) {
        Ok(o) => panic!("expected a failure, got {} tasks", o.tasks.len()),
        Err(problems) => problems,
    }
}

#[test]
fn malformed_json_names_line_and_column() {
    let mut texts = demo();
    // Break the 40th line: drop its closing bracket.
    let mut lines: Vec<String> = texts.body.lines().map(str::to_owned).collect();
    let line = lines
        .iter()
        .position(|l| l.trim_end().ends_with("],"))
        .unwrap();
    lines[line] = lines[line].replace("],", ",");
    texts.body = lines.join("\n");
    let problems = failure(&texts);
    assert_eq!(problems.len(), 1);
    let d = &problems[0].diagnostic;
    assert_eq!(d.code, "lfoc::observe::json");
    assert!(problems[0].path.ends_with("body.json"));
    assert!(d.message.contains("malformed JSON"), "{}", d.message);
    // The reported line is the broken one or the next (where the parser notices).
    let reported: usize = d
        .message
        .split("line ")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        reported == line + 1 || reported == line + 2,
        "{} vs line {}",
        d.message,
        line + 1
    );
    assert!(d.primary_span().is_some());
}

#[test]
fn malformed_transcript_and_camera_are_each_reported() {
    let mut texts = demo();
    texts.transcript = "{\"recognized_text\": [\"grab\"".into();
    texts.camera = "{}".into();
    let problems = failure(&texts);
    let codes: Vec<_> = problems
        .iter()
        .map(|p| {
            (
                p.path.file_name().unwrap().to_str().unwrap().to_owned(),
                p.diagnostic.code,
            )
        })
        .collect();
    assert_eq!(
        codes,
        [
            ("transcript.json".to_owned(), "lfoc::observe::json"),
            ("camera.json".to_owned(), "lfoc::observe::json")
        ]
    );
    assert!(
        problems[0].diagnostic.message.contains("ends early"),
        "{}",
        problems[0].diagnostic.message
    );
    assert!(
        problems[1].diagnostic.message.contains("world_from_camera"),
        "{}",
        problems[1].diagnostic.message
    );
}

#[test]
fn a_recording_without_bodies_is_reported() {
    let mut texts = demo();
    texts.body = r#"{"frames": [{"timestamp_usec": 1, "frame_id": 0, "num_bodies": 0, "bodies": []},
                               {"timestamp_usec": 33334, "frame_id": 1, "num_bodies": 0, "bodies": []}]}"#
        .into();
    let problems = failure(&texts);
    assert_eq!(problems[0].diagnostic.code, "lfoc::observe::no-body");
    assert!(problems[0].diagnostic.message.contains("2 frames"));
    texts.body = r#"{"frames": []}"#.into();
    assert_eq!(
        failure(&texts)[0].diagnostic.code,
        "lfoc::observe::no-frames"
    );
}

/// The recording with every frame between `from` and `to` seconds removed.
fn cut(body: &str, from: f64, to: f64) -> String {
    let mut value: serde_json::Value = serde_json::from_str(body).unwrap();
    let frames = value["frames"].as_array_mut().unwrap();
    let t0 = frames[0]["timestamp_usec"].as_u64().unwrap();
    frames.retain(|f| {
        let t = (f["timestamp_usec"].as_u64().unwrap() - t0) as f64 * 1e-6;
        !(from..to).contains(&t)
    });
    serde_json::to_string(&value).unwrap()
}

#[test]
fn a_gap_in_the_recording_is_reported_with_its_times() {
    let mut texts = demo();
    texts.body = cut(&texts.body, 3.0, 3.6);
    let problems = failure(&texts);
    let d = &problems[0].diagnostic;
    assert_eq!(d.code, "lfoc::observe::gap");
    assert!(
        d.message.contains("from t = 2.9") && d.message.contains("to t = 3.6"),
        "{}",
        d.message
    );
}

#[test]
fn a_transcript_from_another_take_does_not_line_up() {
    let mut texts = demo();
    let mut value: serde_json::Value = serde_json::from_str(&texts.transcript).unwrap();
    for key in ["segment_time_start", "segment_time_end"] {
        for t in value[key].as_array_mut().unwrap() {
            *t = serde_json::json!(t.as_f64().unwrap() + 60.0);
        }
    }
    texts.transcript = value.to_string();
    let problems = failure(&texts);
    assert!(problems
        .iter()
        .all(|p| p.diagnostic.code == "lfoc::observe::transcript-mismatch"));
    assert!(
        problems[0]
            .diagnostic
            .message
            .contains("comes after the last motion"),
        "{}",
        problems[0].diagnostic.message
    );
    assert!(problems
        .iter()
        .any(|p| p.diagnostic.message.contains("motion 1 (t = ")));
}

#[test]
fn a_missing_utterance_is_reported_for_its_motion() {
    let mut texts = demo();
    let mut value: serde_json::Value = serde_json::from_str(&texts.transcript).unwrap();
    for key in ["recognized_text", "segment_time_start", "segment_time_end"] {
        value[key].as_array_mut().unwrap().remove(1);
    }
    texts.transcript = value.to_string();
    let problems = failure(&texts);
    assert_eq!(problems.len(), 1, "{}", messages(&problems));
    assert!(
        problems[0].diagnostic.message.contains("motion 2 (t = "),
        "{}",
        problems[0].diagnostic.message
    );
}

#[test]
fn an_unknown_verb_names_the_time_and_the_known_verbs() {
    let mut texts = demo();
    texts.transcript = texts.transcript.replace("pick it up", "wiggle it up");
    let problems = failure(&texts);
    assert_eq!(problems.len(), 1);
    let d = &problems[0].diagnostic;
    assert_eq!(d.code, "lfoc::observe::unknown-verb");
    assert!(
        d.message.contains("`wiggle`") && d.message.contains(" s"),
        "{}",
        d.message
    );
    assert!(
        d.notes[0].contains("grab, grasp, open, pick, place"),
        "{:?}",
        d.notes
    );
}

#[test]
fn a_missing_file_is_named() {
    let world = lfoc::world::MemoryWorld::default();
    let problems = observe::observe_dir(&world, std::path::Path::new("demo")).unwrap_err();
    assert_eq!(problems.len(), 4);
    assert!(problems
        .iter()
        .all(|p| p.diagnostic.code == "lfoc::observe::missing-file"));
}

#[test]
#[allow(clippy::disallowed_methods)] // the test writes a demonstration folder to disk
fn a_file_that_is_not_utf8_is_not_called_missing() {
    let dir = std::env::temp_dir().join(format!("lfoc-observe-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("body.json"), b"{\"frames\": [\xff]}").unwrap();
    let problems = observe::observe_dir(&lfoc::world::DiskWorld, &dir).unwrap_err();
    let codes: Vec<&str> = problems.iter().map(|p| p.diagnostic.code).collect();
    assert_eq!(
        codes,
        [
            "lfoc::observe::not-utf8",
            "lfoc::observe::missing-file",
            "lfoc::observe::missing-file",
            "lfoc::observe::missing-file"
        ]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn truncated_recordings_never_panic() {
    let texts = demo();
    for cut_at in [0, 1, 10, 500, texts.body.len() / 3, texts.body.len() - 2] {
        let mut t = texts.clone();
        t.body.truncate(cut_at);
        assert!(observe::observe(&t).is_err());
    }
}

#[test]
fn round_trips_hold_for_many_noise_draws() {
    for seed in 20..28 {
        let options = synth::SynthOptions {
            seed,
            ..Default::default()
        };
        for want in [place_on_plate(), shelf(), drawer()] {
            let demo = synth::render(&want, &options);
            let got = observe::observe(&demo.texts)
                .unwrap_or_else(|e| panic!("seed {seed}: {}", messages(&e)));
            assert_matches(&got, &want, &demo.motions);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The command line: exit codes, atomic output, nothing written on failure.

#[allow(clippy::disallowed_methods)] // the test writes a demonstration folder to disk
fn demo_dir(name: &str, texts: &DemoTexts) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lfoc-observe-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in [
        (observe::BODY_FILE, &texts.body),
        (observe::TRANSCRIPT_FILE, &texts.transcript),
        (observe::CAMERA_FILE, &texts.camera),
        (observe::SCENE_FILE, &texts.scene),
    ] {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

fn lfoc(args: &[&std::ffi::OsStr]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
#[allow(clippy::disallowed_methods)]
fn cli_writes_the_program_or_nothing() {
    let dir = demo_dir("ok", &demo());
    let out = dir.join("place_on_plate.lfo");
    let run = lfoc(&[
        "observe".as_ref(),
        dir.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("// place_on_plate"), "{text}");
    assert!(String::from_utf8_lossy(&run.stderr).contains("grasp-type-defaulted"));

    let mut bad = demo();
    bad.transcript = bad.transcript.replace("pick it up", "wiggle it up");
    let dir = demo_dir("bad", &bad);
    let out = dir.join("out.lfo");
    let run = lfoc(&[
        "--format".as_ref(),
        "json".as_ref(),
        "observe".as_ref(),
        dir.as_os_str(),
        "-o".as_ref(),
        out.as_os_str(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(!out.exists(), "nothing is written on failure");
    let doc: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(doc["diagnostics"][0]["code"], "lfoc::observe::unknown-verb");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());

    let mut broken = demo();
    broken.body.truncate(broken.body.len() / 2);
    let dir = demo_dir("broken", &broken);
    let run = lfoc(&["observe".as_ref(), dir.as_os_str()]);
    assert_eq!(run.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        stderr.contains("body.json:") && stderr.contains("lfoc::observe::json"),
        "{stderr}"
    );
    assert!(run.stdout.is_empty());

    let run = lfoc(&["observe".as_ref(), "no/such/folder".as_ref()]);
    assert_eq!(run.status.code(), Some(2));
    for name in ["ok", "bad", "broken"] {
        let _ = std::fs::remove_dir_all(
            std::env::temp_dir().join(format!("lfoc-observe-{name}-{}", std::process::id())),
        );
    }
}

/// One bundled target's share; each target has a test of its own below, so that the harness
/// runs them side by side.
fn observed_programs_compile_on(target: &str) {
    // What observation writes is what `lfoc compile` lowers: each round-tripped demonstration
    // compiles, reachable and collision-free, on every bundled target.
    use lfoc::lower::pipeline::{compile_with, Options};
    use lfoc::retarget::Retargeter;
    use lfoc::robot::target::Target;
    let demos = [
        (
            "place_on_plate",
            place_on_plate(),
            synth::SynthOptions::default(),
        ),
        (
            "shelf",
            shelf(),
            synth::SynthOptions {
                seed: 2,
                ..synth::SynthOptions::default()
            },
        ),
        (
            "drawer",
            drawer(),
            synth::SynthOptions {
                seed: 3,
                ..synth::SynthOptions::default()
            },
        ),
    ];
    // The examples these demonstrations follow that have no collision-free lowering yet
    // (`KNOWN_UNREACHABLE` in tests/examples_compile.rs says why); each must still fail here,
    // so that the list shrinks when lowering learns to compile them.
    const KNOWN_UNREACHABLE: &[(&str, &str)] = &[("drawer", "fetch"), ("drawer", "nextage")];
    let mut failures = Vec::new();
    for (name, want, options) in demos {
        let (_, text) = round_trip(&want, &options);
        let t = Target::load(&lfoc::world::DiskWorld, target).expect("bundled target");
        let mut r = Retargeter::new(t).expect("chain");
        let result = compile_with(&text, &mut r, &Options::default());
        if KNOWN_UNREACHABLE.contains(&(name, target)) {
            if result.is_ok() {
                failures.push(format!(
                    "{name} on {target} now compiles: remove it from KNOWN_UNREACHABLE"
                ));
            }
            continue;
        }
        match result {
            Err(d) => {
                let at = d[0].labels.first().map_or("", |l| l.message.as_str());
                failures.push(format!(
                    "{name} on {target}: {} ({at})\n{text}",
                    d[0].message
                ));
            }
            // The observed Labanotation reaches the arm (issue 16): every clause observation
            // wrote is measured on the compiled arm, symbol for symbol, and ranked every
            // grasp's candidates.
            Ok(out) => {
                let json: serde_json::Value =
                    serde_json::from_str(&out.text()).expect("JSON output");
                let measured: Vec<String> = json["laban"]
                    .as_array()
                    .expect("laban")
                    .iter()
                    .map(|e| {
                        let symbol = |limb: &str| {
                            let name = e[limb]["demonstrated"].as_str().expect("a symbol");
                            lfoc::laban::LabanDirection::parse(name)
                                .expect("a symbol name")
                                .text()
                        };
                        format!(
                            "laban(upper: {}, fore: {})",
                            symbol("upper_arm"),
                            symbol("forearm")
                        )
                    })
                    .collect();
                // The clauses of the tasks (a comment also quotes the arm at the start).
                let written: Vec<&str> = text
                    .lines()
                    .map(|line| line.split("//").next().unwrap_or(""))
                    .flat_map(|line| {
                        line.match_indices("laban(").map(move |(k, _)| {
                            &line[k..k + line[k..].find(')').expect("closed") + 1]
                        })
                    })
                    .collect();
                if measured != written {
                    failures.push(format!(
                        "{name} on {target}: measured {measured:?}, observed {written:?}"
                    ));
                }
                let grasps = json["choice"]["grasps"].as_array().expect("grasps");
                if !written.is_empty() && grasps.iter().any(|g| g["laban"]["rank"].is_null()) {
                    failures.push(format!(
                        "{name} on {target}: a grasp not ranked: {grasps:?}"
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn observed_programs_compile_on_fetch() {
    observed_programs_compile_on("fetch");
}

#[test]
fn observed_programs_compile_on_nextage() {
    observed_programs_compile_on("nextage");
}

#[test]
fn every_bundled_target_has_its_observed_programs_test() {
    use lfoc::robot::target::Target;
    assert_eq!(
        Target::bundled_names(),
        ["fetch", "nextage"],
        "a new bundled target needs its own observed-programs test here"
    );
}
