//! `lfoc observe` on the failure modes of recordings nobody tuned it to (issue 19), each a
//! synthetic recording (`observe::synth`) round-tripped through observation:
//! - a resting hand with heavy tracker jitter beside the working (left) hand;
//! - a demonstration with both hands in turn: each task gets its hand;
//! - a hand that waves, faster than the other reaches for the box, beside words that name the
//!   wrong side: the hand at the box grasps;
//! - two shelf boards over the same centre at different heights, named partly ("the upper
//!   board"), by synonyms ("the top shelf", "the mug"), ambiguously ("the board") or wrongly
//!   ("the lower board": geometry wins, with a warning);
//! - a recording in which no hand moves: the diagnostic names both hands.

mod observe_script;

use observe_script::*;

use lfoc::checked::{GraspType, Laterality};
use lfoc::geometry::Vec3;
use lfoc::observe::{self, synth, Observation, TaskKind};

const BOARDS_SCENE: &str = include_str!("../../../tests/data/observe/boards.scene.lfo");
const TWO_HANDS_SCENE: &str = include_str!("../../../tests/data/observe/two_hands.scene.lfo");

fn left(mut o: Observation) -> Observation {
    o.laterality = Laterality::Left;
    for t in &mut o.tasks {
        t.hand = Laterality::Left;
    }
    o
}

#[test]
fn a_resting_jittering_hand_never_hides_the_working_one() {
    // The left hand opens the drawer; the right hand lies on the table beside it, seen with
    // 4 mm of extra jitter: over the recording it travels several times the working hand's path.
    let want = left(drawer());
    let options = synth::SynthOptions {
        seed: 19,
        idle_rest: Some(Vec3::new(0.05, -0.45, 0.02)),
        idle_jitter: 0.004,
        ..Default::default()
    };
    let demo = synth::render(&want, &options);
    let track = {
        let r = observe::recording::parse(&demo.texts.body).unwrap();
        let cam = observe::camera::parse(&demo.texts.camera).unwrap();
        observe::track::build(&r, &cam, &[]).unwrap()
    };
    let path = |joint: usize| -> f64 {
        track
            .world_joints
            .windows(2)
            .map(|w| (w[1][joint] - w[0][joint]).norm())
            .sum()
    };
    let (resting, working) = (
        path(observe::hands::hand_joint(Laterality::Right)),
        path(observe::hands::hand_joint(Laterality::Left)),
    );
    assert!(
        resting > 1.5 * working,
        "the resting hand should travel further: {resting:.2} m vs {working:.2} m"
    );
    let (got, text) = round_trip(&want, &options);
    assert_eq!(got.laterality, Laterality::Left);
    assert!(text.contains("hand left shadow_lite;"), "{text}");
    assert!(!text.contains(" hand right"), "{text}");
}

/// The left hand puts the box on the plate (two-hands scene).
fn box_to_plate_left() -> Observation {
    use TaskKind::*;
    let mut bring = step(
        Bring,
        "bring it over the plate",
        [0.05, 0.35, 0.2],
        laban(c(1, -1), c(1, 0)),
    );
    bring.via = vec![[0.0, 0.23, 0.28]];
    let mut place = step(
        Place,
        "place it on the plate",
        [0.05, 0.35, 0.1],
        laban(c(0, -1), c(1, -1)),
    );
    place.onto = Some("plate");
    let mut first = script(
        TWO_HANDS_SCENE,
        "box",
        [0.0, 0.15, 0.26],
        laban(c(1, -1), c(0, 0)),
        vec![
            step(
                Grasp,
                "grab the box",
                [0.0, 0.15, 0.12],
                laban(c(0, -1), c(0, -1)),
            ),
            step(
                PickUp,
                "pick it up",
                [0.0, 0.15, 0.22],
                laban(c(0, -1), c(0, 0)),
            ),
            bring,
            place,
            step(
                Release,
                "and release it",
                [0.05, 0.35, 0.25],
                laban(c(0, -1), c(0, 0)),
            ),
        ],
    );
    for t in &mut first.tasks {
        t.hand = Laterality::Left;
    }
    first.laterality = Laterality::Left;
    first
}

#[test]
fn both_hands_in_turn_give_each_task_its_hand() {
    use TaskKind::*;
    // The left hand puts the box on the plate, then the right hand the cup on the serving tray.
    let first = box_to_plate_left();
    let mut grasp = step(
        Grasp,
        "now grab the mug with a power grasp",
        [0.0, -0.15, 0.11],
        laban(c(0, -1), c(0, -1)),
    );
    grasp.grasp = Some(GraspType::Passive);
    let mut carry = step(
        Bring,
        "bring it over the tray",
        [0.08, -0.35, 0.22],
        laban(c(7, -1), c(7, 0)),
    );
    carry.via = vec![[0.0, -0.25, 0.27]];
    let mut onto = step(
        Place,
        "put it on the tray",
        [0.08, -0.35, 0.13],
        laban(c(7, -1), c(7, -1)),
    );
    onto.onto = Some("serving_tray");
    let second = script(
        TWO_HANDS_SCENE,
        "cup",
        [0.0, -0.15, 0.25],
        laban(c(7, -1), c(0, 0)),
        vec![
            grasp,
            step(
                PickUp,
                "pick it up",
                [0.0, -0.15, 0.2],
                laban(c(0, -1), c(0, 0)),
            ),
            carry,
            onto,
            step(
                Release,
                "release it",
                [0.08, -0.35, 0.25],
                laban(c(7, -1), c(7, 0)),
            ),
        ],
    );
    let mut want = first;
    want.laterality = Laterality::Left;
    want.tasks.extend(second.tasks);
    let options = synth::SynthOptions {
        seed: 7,
        idle_rest: Some(Vec3::new(0.0, -0.15, 0.25)),
        ..Default::default()
    };
    let (got, text) = round_trip(&want, &options);
    let hands: Vec<Laterality> = got.tasks.iter().map(|t| t.hand).collect();
    assert_eq!(hands[..5], [Laterality::Left; 5]);
    assert_eq!(hands[5..], [Laterality::Right; 5]);
    assert!(text.contains("hand left shadow_lite;"), "{text}");
    assert_eq!(text.matches(" hand right;").count(), 5, "{text}");
    assert!(text.contains("grasp cup passive"), "{text}");
    assert!(text.contains("ptg13 onto serving_tray"), "{text}");
}

#[test]
fn the_hand_at_the_object_grasps_though_the_other_moves_faster() {
    // The left hand reaches down for the box while the right hand, resting on the table, waves:
    // it rises 30 cm and comes back over the same 0.8 s, about 3.5 times as fast as the reach.
    // The words mislead too: "with my right hand". Which hand grasps is the one that stops at
    // the box, under the tracker's noise (3 mm on every joint, 4 mm more on the waving hand),
    // whatever the seed.
    let mut want = box_to_plate_left();
    want.tasks[0].utterance = "grab the box with my right hand".into();
    for seed in [23, 24, 25] {
        hand_at_the_box_grasps(&want, seed);
    }
}

fn hand_at_the_box_grasps(want: &Observation, seed: u64) {
    let options = synth::SynthOptions {
        seed,
        idle_rest: Some(Vec3::new(0.05, -0.55, 0.02)),
        idle_jitter: 0.004,
        idle_gesture: Some((0, 0.3)),
        ..Default::default()
    };
    let demo = synth::render(want, &options);
    let r = observe::recording::parse(&demo.texts.body).unwrap();
    let cam = observe::camera::parse(&demo.texts.camera).unwrap();
    let track = observe::track::build(&r, &cam, &[]).unwrap();
    // The wave is a motion of its own at the time of the grasp, and by speed alone it wins.
    let by_speed = observe::hands::working_segments(&track, &[]).unwrap();
    let at_grasp = |segments: &[observe::segment::Segment]| {
        let grasp = demo.motions[0];
        segments
            .iter()
            .filter(|s| s.motion.overlap(grasp) > 0.5 * (grasp.end - grasp.start))
            .map(|s| s.side)
            .collect::<Vec<_>>()
    };
    assert_eq!(
        at_grasp(&by_speed),
        [Laterality::Right],
        "seed {seed}: without the scene the faster wave should take the grasp's time"
    );
    let box_at = Vec3::new(0.0, 0.15, 0.05);
    let right = by_speed
        .iter()
        .find(|s| s.side == Laterality::Right)
        .unwrap();
    let wave_reach = observe::hands::reach(&track, right, &[box_at]);
    assert!(
        wave_reach > 0.5,
        "seed {seed}: the waving hand stays far from the box: {wave_reach:.2} m"
    );
    // With the scene the hand at the box takes it, and every task is the left hand's.
    let by_reach = observe::hands::working_segments(&track, &[box_at]).unwrap();
    assert_eq!(at_grasp(&by_reach), [Laterality::Left], "seed {seed}");
    let (got, text) = round_trip(want, &options);
    let hands: Vec<Laterality> = got.tasks.iter().map(|t| t.hand).collect();
    assert_eq!(hands, [Laterality::Left; 5], "seed {seed}: {text}");
    assert_eq!(got.tasks[0].kind, TaskKind::Grasp);
    assert_eq!(got.tasks[0].object.as_deref(), Some("box"));
    assert!(text.contains("hand left shadow_lite;"), "{text}");
    assert!(!text.contains(" hand right"), "{text}");
}

/// The cup onto the upper board, with `say` as the place's utterance.
fn boards(say: &'static str) -> Observation {
    use TaskKind::*;
    let mut bring = step(
        Bring,
        "bring it up over the shelf",
        [0.12, 0.1, 0.49],
        laban(c(0, 0), c(0, 0)),
    );
    bring.via = vec![[0.0, -0.15, 0.49]];
    // The place lowers the cup 8 cm onto the board: a shorter one, at the synthetic
    // demonstrator's 0.8 s per motion, peaks below the segmenter's go speed (0.08 m/s) and is
    // no motion at all.
    let mut place = step(Place, say, [0.12, 0.1, 0.41], laban(c(0, 0), c(0, -1)));
    place.onto = Some("shelf_upper_board");
    let mut grasp = step(
        Grasp,
        "grab the mug with a power grasp",
        [0.0, -0.15, 0.11],
        laban(c(7, -1), c(0, 0)),
    );
    grasp.grasp = Some(GraspType::Passive);
    script(
        BOARDS_SCENE,
        "cup",
        [-0.1, -0.15, 0.11],
        laban(c(6, -1), c(7, 0)),
        vec![
            grasp,
            step(
                PickUp,
                "pick it up",
                [0.0, -0.15, 0.21],
                laban(c(7, -1), c(0, 1)),
            ),
            bring,
            place,
            step(
                Release,
                "release",
                [0.12, 0.1, 0.52],
                laban(c(0, 0), c(0, 1)),
            ),
        ],
    )
}

fn words_and_geometry(o: &Observation) -> Vec<String> {
    o.warnings
        .iter()
        .filter(|w| w.diagnostic.code == "lfoc::observe::words-and-geometry")
        .map(|w| w.diagnostic.message.clone())
        .collect()
}

#[test]
fn the_place_surface_is_the_board_the_cup_reaches_height_counts() {
    // Partial names, synonyms and an ambiguous name: all land on the upper board, silently.
    for say in [
        "put the cup on the upper board",
        "put it on the top shelf",
        "place it on the board",
    ] {
        let (got, text) = round_trip(&boards(say), &synth::SynthOptions::default());
        assert!(
            text.contains("ptg13 onto shelf_upper_board"),
            "{say}: {text}"
        );
        assert!(
            words_and_geometry(&got).is_empty(),
            "{say}: {:?}",
            got.warnings
        );
    }
}

#[test]
fn when_words_and_geometry_disagree_geometry_wins_with_a_warning() {
    let (got, text) = round_trip(
        &boards("put it on the lower board"),
        &synth::SynthOptions::default(),
    );
    assert!(text.contains("ptg13 onto shelf_upper_board"), "{text}");
    let w = words_and_geometry(&got);
    assert_eq!(w.len(), 1, "{:?}", got.warnings);
    assert!(
        w[0].contains("`shelf_lower_board`") && w[0].contains("`shelf_upper_board` is written"),
        "{}",
        w[0]
    );
}

#[test]
fn a_recording_where_no_hand_moves_names_both_hands() {
    // The first 1.3 s of a demonstration: the hands rest before the first motion.
    let demo = synth::render(&place_on_plate(), &synth::SynthOptions::default());
    let mut texts = demo.texts.clone();
    let mut value: serde_json::Value = serde_json::from_str(&texts.body).unwrap();
    let frames = value["frames"].as_array_mut().unwrap();
    let t0 = frames[0]["timestamp_usec"].as_u64().unwrap();
    frames.retain(|f| (f["timestamp_usec"].as_u64().unwrap() - t0) as f64 * 1e-6 < 1.3);
    texts.body = serde_json::to_string(&value).unwrap();
    let problems = observe::observe(&texts).unwrap_err();
    let d = &problems
        .iter()
        .find(|p| p.diagnostic.code == "lfoc::observe::no-motion")
        .unwrap_or_else(|| panic!("{}", messages(&problems)))
        .diagnostic;
    assert!(
        d.message.contains("the left hand's speed peaks at")
            && d.message.contains("the right hand's speed peaks at"),
        "{}",
        d.message
    );
}
