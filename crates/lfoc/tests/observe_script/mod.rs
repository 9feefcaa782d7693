//! The demonstration scripts and the round-trip harness that `observe.rs` and
//! `observe_hands.rs` share: a script is the observation a perfect observer would make; the
//! harness renders it (`observe::synth`), observes it and compares.

#![allow(dead_code)]

use lfoc::checked::{GraspType, Laban, Laterality};
use lfoc::geometry::{Unit, Vec3};
use lfoc::laban::{Azimuth, LabanDirection, Level};
use lfoc::observe::{self, synth, FileDiagnostic, Observation, ObservedTask, TaskKind, TimeRange};

pub const PLACE_SCENE: &str =
    include_str!("../../../../tests/data/observe/place_on_plate.scene.lfo");
pub const SHELF_SCENE: &str = include_str!("../../../../tests/data/observe/shelf.scene.lfo");
pub const DRAWER_SCENE: &str = include_str!("../../../../tests/data/observe/drawer.scene.lfo");

/// A cell by azimuth index (45° steps counter-clockwise from forward) and level (1 high, 0
/// middle, −1 low).
pub fn c(azimuth: usize, level: i8) -> LabanDirection {
    let level = match level {
        1 => Level::High,
        0 => Level::Normal,
        _ => Level::Low,
    };
    LabanDirection::Cell(Azimuth::ALL[azimuth], level)
}

pub fn laban(upper: LabanDirection, fore: LabanDirection) -> Laban {
    Laban {
        upper_arm: upper,
        forearm: fore,
    }
}

/// One task of a demonstration script: kind, utterance, end position, via points (bring), the
/// arm's cells at the end, the grasp type said, the landing surface.
pub struct Step {
    pub kind: TaskKind,
    pub say: &'static str,
    pub end: [f64; 3],
    pub via: Vec<[f64; 3]>,
    pub arm: Laban,
    pub grasp: Option<GraspType>,
    pub onto: Option<&'static str>,
    /// The hand that makes the motion (the right one unless said).
    pub hand: Laterality,
}

pub fn step(kind: TaskKind, say: &'static str, end: [f64; 3], arm: Laban) -> Step {
    Step {
        kind,
        say,
        end,
        via: Vec::new(),
        arm,
        grasp: None,
        onto: None,
        hand: Laterality::Right,
    }
}

pub fn v([x, y, z]: [f64; 3]) -> Vec3 {
    Vec3::new(x, y, z)
}

/// The observation a perfect observer would make of this script.
pub fn script(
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
            hand: s.hand,
        });
        at = end;
        arm = s.arm;
        if s.kind == TaskKind::Release {
            held_offset = None;
        }
    }
    let laterality = tasks
        .iter()
        .find(|t| t.kind == TaskKind::Grasp)
        .map_or(Laterality::Right, |t| t.hand);
    Observation {
        scene_text: scene.trim_end().to_owned(),
        hand_model: "shadow_lite".into(),
        laterality,
        tasks,
        world_from_camera: synth::default_camera(),
        warnings: Vec::new(),
    }
}

pub fn place_on_plate() -> Observation {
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

pub fn shelf() -> Observation {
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

pub fn drawer() -> Observation {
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

pub fn angle_deg(a: Unit<Vec3>, b: Unit<Vec3>) -> f64 {
    a.dot(&b).clamp(-1.0, 1.0).acos().to_degrees()
}

pub fn assert_close(what: &str, got: Vec3, want: Vec3) {
    let e = (got - want).norm();
    assert!(
        e < 0.01,
        "{what}: got {got:?}, want {want:?} ({:.1} mm off)",
        e * 1000.0
    );
}

/// The observed sequence matches the script: kinds, objects, positions within 1 cm, directions
/// within 5°, the same Labanotation cells, the same grasp types and landing surfaces.
pub fn assert_matches(got: &Observation, want: &Observation, motions: &[TimeRange]) {
    assert_eq!(got.laterality, want.laterality);
    let kinds = |o: &Observation| o.tasks.iter().map(|t| t.kind).collect::<Vec<_>>();
    assert_eq!(kinds(got), kinds(want));
    for (i, (g, w)) in got.tasks.iter().zip(&want.tasks).enumerate() {
        let at = format!("task {i} ({})", w.kind.keyword());
        assert_eq!(g.object, w.object, "{at}");
        assert_eq!(g.hand, w.hand, "{at} hand");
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

pub fn round_trip(want: &Observation, options: &synth::SynthOptions) -> (Observation, String) {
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

pub fn messages(problems: &[FileDiagnostic]) -> String {
    problems
        .iter()
        .map(|p| format!("{}: {}", p.path.display(), p.diagnostic.message))
        .collect::<Vec<_>>()
        .join("\n")
}
