//! `lfoc observe`: round trips (task sequence → synthetic Kinect recording → observe → task
//! sequence) for the place-on-plate, shelf and drawer demonstrations, and one test per bad-input
//! diagnostic. The demonstrations are the scenes in tests/data/observe/ plus the task lists below.

use lfoc::checked::{GraspType, Laban, Laterality};
use lfoc::geometry::{Unit, Vec3};
use lfoc::laban::{Azimuth, LabanDirection, Level};
use lfoc::observe::{
    self, synth, DemoTexts, FileDiagnostic, Observation, ObservedTask, TaskKind, TimeRange,
};

const PLACE_SCENE: &str = include_str!("../../../tests/data/observe/place_on_plate.scene.lfo");
const SHELF_SCENE: &str = include_str!("../../../tests/data/observe/shelf.scene.lfo");
const DRAWER_SCENE: &str = include_str!("../../../tests/data/observe/drawer.scene.lfo");

/// A cell by azimuth index (45° steps counter-clockwise from forward) and level (1 high, 0
/// middle, −1 low).
fn c(azimuth: usize, level: i8) -> LabanDirection {
    let level = match level {
        1 => Level::High,
        0 => Level::Normal,
        _ => Level::Low,
    };
    LabanDirection::Cell(Azimuth::ALL[azimuth], level)
}

fn laban(upper: LabanDirection, fore: LabanDirection) -> Laban {
    Laban {
        upper_arm: upper,
        forearm: fore,
    }
}

/// One task of a demonstration script: kind, utterance, end position, via points (bring), the
/// arm's cells at the end, the grasp type said, the landing surface.
struct Step {
    kind: TaskKind,
    say: &'static str,
    end: [f64; 3],
    via: Vec<[f64; 3]>,
    arm: Laban,
    grasp: Option<GraspType>,
    onto: Option<&'static str>,
}

fn step(kind: TaskKind, say: &'static str, end: [f64; 3], arm: Laban) -> Step {
    Step {
        kind,
        say,
        end,
        via: Vec::new(),
        arm,
        grasp: None,
        onto: None,
    }
}

fn v([x, y, z]: [f64; 3]) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The observation a perfect observer would make of this script.
fn script(
    scene: &str,
    object: &str,
    start: [f64; 3],
    start_arm: Laban,
    steps: Vec<Step>,
) -> Observation {
    let mut tasks = Vec::new();
    let mut at = v(start);
    let mut arm = start_arm;
    // The object's centre, from the scene: the offset from the hand is fixed at the grasp.
    let centre = observe::scene::SceneIndex::parse(scene)
        .unwrap()
        .item(object)
        .and_then(|i| i.position);
    let mut held_offset = None;
    for s in steps {
        let end = v(s.end);
        if s.kind == TaskKind::Grasp {
            held_offset = centre.map(|c| c - end);
        }
        let mut via: Vec<Vec3> = s.via.iter().map(|p| v(*p)).collect();
        if s.kind == TaskKind::Bring {
            via.push(end);
        }
        tasks.push(ObservedTask {
            kind: s.kind,
            time: TimeRange {
                start: 0.0,
                end: 0.0,
            },
            utterance: s.say.into(),
            verb: String::new(),
            object: Some(object.into()),
            start: at,
            end,
            direction: Unit::new_normalize(end - at),
            distance: (end - at).norm(),
            via,
            held_offset,
            grasp_type: s.grasp,
            surface: s.onto.map(str::to_owned),
            rotation: None,
            start_laban: arm,
            end_laban: s.arm,
        });
        at = end;
        arm = s.arm;
        if s.kind == TaskKind::Release {
            held_offset = None;
        }
    }
    Observation {
        scene_text: scene.trim_end().to_owned(),
        hand_model: "shadow_lite".into(),
        laterality: Laterality::Right,
        tasks,
        world_from_camera: synth::default_camera(),
        warnings: Vec::new(),
    }
}

fn place_on_plate() -> Observation {
    use TaskKind::*;
    let mut place = step(
        Place,
        "place it on the plate",
        [0.05, 0.1, 0.1],
        laban(c(0, -1), c(1, -1)),
    );
    place.onto = Some("plate");
    let mut bring = step(
        Bring,
        "bring it over the plate",
        [0.05, 0.1, 0.2],
        laban(c(1, -1), c(1, 0)),
    );
    bring.via = vec![[0.0, -0.02, 0.28]];
    script(
        PLACE_SCENE,
        "box",
        [0.0, -0.1, 0.26],
        laban(c(7, -1), c(0, 0)),
        vec![
            step(
                Grasp,
                "Now grab the box.",
                [0.0, -0.1, 0.12],
                laban(c(0, -1), c(0, -1)),
            ),
            step(
                PickUp,
                "pick it up",
                [0.0, -0.1, 0.22],
                laban(c(0, -1), c(0, 0)),
            ),
            bring,
            place,
            step(
                Release,
                "and release it",
                [0.05, 0.1, 0.25],
                laban(LabanDirection::PlaceLow, c(0, 0)),
            ),
        ],
    )
}

fn shelf() -> Observation {
    use TaskKind::*;
    let mut grasp = step(
        Grasp,
        "grasp the cup with a power grasp",
        [0.02, -0.15, 0.075],
        laban(c(7, -1), c(0, 0)),
    );
    grasp.grasp = Some(GraspType::Passive);
    let mut bring = step(
        Bring,
        "carry it up and around the shelf",
        [0.07, 0.09, 0.33],
        laban(c(0, 0), c(0, 0)),
    );
    bring.via = vec![[0.02, -0.15, 0.33], [0.02, 0.06, 0.33]];
    let mut place = step(
        Place,
        "put the cup on the shelf",
        [0.07, 0.09, 0.25],
        laban(c(0, 0), c(0, -1)),
    );
    place.onto = Some("shelf");
    script(
        SHELF_SCENE,
        "cup",
        [-0.08, -0.15, 0.075],
        laban(c(6, -1), c(7, 0)),
        vec![
            grasp,
            step(
                PickUp,
                "picking it up",
                [0.02, -0.15, 0.125],
                laban(c(7, -1), c(0, 1)),
            ),
            bring,
            place,
            step(
                Release,
                "release",
                [-0.05, 0.09, 0.25],
                laban(c(0, -1), c(0, 0)),
            ),
        ],
    )
}

fn drawer() -> Observation {
    use TaskKind::*;
    let mut grasp = step(
        Grasp,
        "grab the drawer with a hook grasp",
        [0.14, -0.08, 0.05],
        laban(c(0, -1), c(0, 0)),
    );
    grasp.grasp = Some(GraspType::Lazy);
    script(
        DRAWER_SCENE,
        "drawer",
        [0.05, -0.08, 0.05],
        laban(c(7, -1), c(7, 0)),
        vec![
            grasp,
            step(
                Slide,
                "open the drawer",
                [0.04, -0.08, 0.05],
                laban(LabanDirection::PlaceLow, c(0, 0)),
            ),
            step(
                Release,
                "release it",
                [0.04, -0.08, 0.15],
                laban(LabanDirection::PlaceLow, c(0, 1)),
            ),
        ],
    )
}

fn angle_deg(a: Unit<Vec3>, b: Unit<Vec3>) -> f64 {
    a.dot(&b).clamp(-1.0, 1.0).acos().to_degrees()
}

fn assert_close(what: &str, got: Vec3, want: Vec3) {
    let e = (got - want).norm();
    assert!(
        e < 0.01,
        "{what}: got {got:?}, want {want:?} ({:.1} mm off)",
        e * 1000.0
    );
}

/// The observed sequence matches the script: kinds, objects, positions within 1 cm, directions
/// within 5°, the same Labanotation cells, the same grasp types and landing surfaces.
fn assert_matches(got: &Observation, want: &Observation, motions: &[TimeRange]) {
    assert_eq!(got.laterality, want.laterality);
    let kinds = |o: &Observation| o.tasks.iter().map(|t| t.kind).collect::<Vec<_>>();
    assert_eq!(kinds(got), kinds(want));
    for (i, (g, w)) in got.tasks.iter().zip(&want.tasks).enumerate() {
        let at = format!("task {i} ({})", w.kind.keyword());
        assert_eq!(g.object, w.object, "{at}");
        assert_close(&format!("{at} start"), g.start, w.start);
        assert_close(&format!("{at} end"), g.end, w.end);
        assert!((g.distance - w.distance).abs() < 0.01, "{at} distance");
        if !matches!(w.kind, TaskKind::Bring | TaskKind::Rotate) {
            let e = angle_deg(g.direction, w.direction);
            assert!(e < 5.0, "{at} direction {e:.2}° off");
        }
        assert_eq!(g.via.len(), w.via.len(), "{at} via points {:?}", g.via);
        for (k, (gv, wv)) in g.via.iter().zip(&w.via).enumerate() {
            assert_close(&format!("{at} via {k}"), *gv, *wv);
        }
        match (g.held_offset, w.held_offset) {
            (Some(go), Some(wo)) => assert_close(&format!("{at} held offset"), go, wo),
            (go, wo) => assert_eq!(go, wo, "{at} held offset"),
        }
        assert_eq!(g.start_laban, w.start_laban, "{at} start laban");
        assert_eq!(g.end_laban, w.end_laban, "{at} end laban");
        assert_eq!(g.grasp_type, w.grasp_type, "{at} grasp type");
        assert_eq!(g.surface, w.surface, "{at} surface");
        // The observed motion lies within a frame or two of the true one.
        let m = motions[i];
        assert!(
            (g.time.start - m.start).abs() < 0.35 && (g.time.end - m.end).abs() < 0.35,
            "{at} time {:?} vs {:?}",
            g.time,
            m
        );
    }
}

fn round_trip(want: &Observation, options: &synth::SynthOptions) -> (Observation, String) {
    let demo = synth::render(want, options);
    let got = observe::observe(&demo.texts).unwrap_or_else(|e| panic!("{}", messages(&e)));
    assert_matches(&got, want, &demo.motions);
    let text = observe::write::program_text(&got)
        .unwrap_or_else(|d| panic!("{:?}\n{}", d, observe::write::raw_program_text(&got)));
    // The written program parses cleanly and is already in canonical form.
    let library = lfoc::library::Library::standard();
    let (program, diagnostics) = lfoc::syntax::parse(&text, &library);
    assert!(diagnostics.is_empty(), "{diagnostics:?}\n{text}");
    assert_eq!(lfoc::syntax::format(&program, &library), text);
    assert_eq!(program.tasks.len(), want.tasks.len());
    // The checker accepts it: no errors (warnings are listed).
    let checked = lfoc::check::check(&text, &program, &library, lfoc::check::Options::default());
    let errors: Vec<_> = checked
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .collect();
    assert!(
        errors.is_empty(),
        "the checker rejects:\n{errors:#?}\n{text}"
    );
    for w in &checked.diagnostics {
        eprintln!("check warning: {}: {}", w.code, w.message);
    }
    assert!(checked.program.is_some());
    (got, text)
}

fn messages(problems: &[FileDiagnostic]) -> String {
    problems
        .iter()
        .map(|p| format!("{}: {}", p.path.display(), p.diagnostic.message))
        .collect::<Vec<_>>()
        .join("\n")
}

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

#[test]
fn observed_programs_compile_on_both_robots() {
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
        for target in Target::bundled_names() {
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
            if let Err(d) = result {
                let at = d[0].labels.first().map_or("", |l| l.message.as_str());
                failures.push(format!(
                    "{name} on {target}: {} ({at})\n{text}",
                    d[0].message
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
