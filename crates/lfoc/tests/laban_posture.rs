//! The Labanotation along the path and on bad input (issue 16, items 2 and 5): the arm's limbs
//! hold the demonstrated posture between a grasp and its release, a posture no configuration
//! approaches is a note with the angles (never a failure of a reachable pose).
#![allow(clippy::disallowed_methods)]

#[path = "common/compiled.rs"]
mod compiled;
#[path = "common/examples.rs"]
mod examples;

use compiled::compile;

use lfoc::geometry::Vec3;
use lfoc::laban::LabanDirection;
use lfoc::lower::pipeline::Output;
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;
use std::path::PathBuf;

fn example(name: &str) -> String {
    examples::text(name)
}

fn angle_deg(a: &Vec3, b: &Vec3) -> f64 {
    (a.dot(b) / (a.norm() * b.norm()))
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// Over every point of the path from the end of the grasp to the release's first (the
/// pick-up, the bring, the place), the largest angle (degrees) of the upper arm and of the
/// forearm from the demonstrated symbol, and the largest turn of each from the arm at the grasp:
/// how far the configurational joints drift while the hand holds the object.
fn drift_while_held(retargeter: &Retargeter, out: &Output) -> ((f64, f64), (f64, f64)) {
    let path = out.path.as_ref().expect("a joint path");
    let plan = &out.plan;
    let t = retargeter.target();
    let a = &path.laban[0];
    let (su, sf) = (
        a.upper_arm.demonstrated.vector(),
        a.forearm.demonstrated.vector(),
    );
    let release = plan
        .segments
        .iter()
        .position(|s| s.task_kind == "release")
        .expect("a release");
    let last = path.segments[release].first;
    let limbs = |k: usize| {
        t.arm
            .as_ref()
            .expect("[laban]")
            .limb_vectors(&t.chain, &path.points[k].q[..path.arm_dof])
    };
    let (u0, f0) = limbs(a.point);
    (a.point..=last).fold(
        ((0.0_f64, 0.0_f64), (0.0_f64, 0.0_f64)),
        |(from, turn), k| {
            let (u, f) = limbs(k);
            (
                (
                    from.0.max(angle_deg(&u, &su)),
                    from.1.max(angle_deg(&f, &sf)),
                ),
                (
                    turn.0.max(angle_deg(&u, &u0)),
                    turn.1.max(angle_deg(&f, &f0)),
                ),
            )
        },
    )
}

/// Largest angle (degrees) between a limb in a cell and the cell's symbol direction (as in
/// tests/laban.rs).
const CELL_RADIUS_DEG: f64 = 31.4;

/// Item 2: on Fetch (8 DOF with the torso) the configurational joints hold the demonstrated
/// posture between the grasp and the release of place_on_plate (the pick-up, a bring of
/// 0.24 m, the place): at every point both limbs stay within a cell's radius of their symbols
/// (24.6° and 31.0°; the arm turns 12.5° and 27.7° from its grasp configuration as the hand
/// moves), and closer than the same path followed without the pull toward the posture (26.5°
/// and 35.9°: the forearm leaves its cell).
#[test]
fn fetch_limbs_do_not_drift_between_grasp_and_release() {
    let target = Target::load(&DiskWorld, "fetch").expect("fetch");
    let mut r = Retargeter::new(target).expect("chain");
    let plate = example("place_on_plate.lfo");
    let pulled = compile(&mut r, &plate);
    let (from, turn) = drift_while_held(&r, &pulled);
    r.set_posture_pull(false);
    let free = compile(&mut r, &plate);
    r.set_posture_pull(true);
    let (free_from, free_turn) = drift_while_held(&r, &free);
    eprintln!(
        "fetch place_on_plate while held: from the symbols upper arm {:.1}°, forearm {:.1}°, \
         turned {:.1}°, {:.1}° (without the pull {:.1}°, {:.1}°, turned {:.1}°, {:.1}°)",
        from.0, from.1, turn.0, turn.1, free_from.0, free_from.1, free_turn.0, free_turn.1
    );
    assert!(
        from.0 <= CELL_RADIUS_DEG && from.1 <= CELL_RADIUS_DEG,
        "while held the limbs came {:.1}° and {:.1}° from their symbols (a limb in its cell is \
         at most {CELL_RADIUS_DEG}° from it)",
        from.0,
        from.1
    );
    assert!(
        from.0 <= free_from.0 && from.1 <= free_from.1,
        "the pull holds the limbs no closer: {from:?} against {free_from:?} without it"
    );
}

/// `source` with every `laban(...)` clause replaced by `upper`/`fore` (symbol names).
fn with_every_laban(source: &str, upper: &str, fore: &str) -> String {
    let clause = format!(
        "laban(upper: {}, fore: {})",
        LabanDirection::parse(upper).expect("symbol").text(),
        LabanDirection::parse(fore).expect("symbol").text()
    );
    let mut out = String::new();
    let mut rest = source;
    while let Some(k) = rest.find("laban(") {
        let close = k + rest[k..].find(')').expect("closed") + 1;
        out.push_str(&rest[..k]);
        out.push_str(&clause);
        rest = &rest[close..];
    }
    out + rest
}

/// Item 5: both limbs pointing back for a grasp in front of the robot is no failure: both seed
/// demonstrations compile on both robots, and every task's report says how far each limb is,
/// with the symbol it reaches.
#[test]
fn a_posture_no_configuration_approaches_is_a_note_with_the_angles() {
    for robot in ["fetch", "nextage"] {
        let target = Target::load(&DiskWorld, robot).expect("target");
        let mut r = Retargeter::new(target).expect("chain");
        for file in ["place_on_plate", "shelf"] {
            let source = with_every_laban(
                &example(&format!("{file}.lfo")),
                "backward_normal",
                "backward_normal",
            );
            let out = compile(&mut r, &source);
            let json: serde_json::Value = serde_json::from_str(&out.text()).expect("JSON");
            let entries = json["laban"].as_array().expect("laban");
            assert_eq!(
                entries.len(),
                source.matches("laban(").count(),
                "{robot} {file}"
            );
            assert_eq!(json["summary"]["laban_respected"], false, "{robot} {file}");
            for entry in entries {
                let note = entry["note"].as_str().expect("a note");
                for part in ["upper arm is", "forearm is", "backward_normal", "°"] {
                    assert!(note.contains(part), "{robot} {file}: {part} in {note}");
                }
                for limb in ["upper_arm", "forearm"] {
                    let angle = entry[limb]["angle"].as_f64().expect("an angle");
                    assert!(
                        angle > 45.0,
                        "{robot} {file} {limb}: {angle}° from backward"
                    );
                }
            }
        }
    }
}

/// Item 5: a robot whose manifest has no `[laban]` section loads, and compiles a program with
/// Labanotation clauses with exactly one warning for the whole program (shelf has two clauses),
/// naming the lines; the arm moves as without the clauses, and nothing is measured.
#[test]
fn a_robot_without_a_laban_section_is_one_warning() {
    use lfoc::world::{MemoryWorld, World};
    let robots = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/nextage");
    let manifest = DiskWorld.read(&robots.join("manifest.toml")).unwrap();
    let start = manifest.find("[laban]\n").expect("a [laban] section");
    let end = start + manifest[start..].find("\n\n").expect("its end");
    let stripped = format!("{}{}", &manifest[..start], &manifest[end..]);
    assert!(!stripped.contains("[laban]") && !stripped.contains("upper_arm ="));
    let world = MemoryWorld {
        files: vec![
            (PathBuf::from("plain/manifest.toml"), stripped),
            (
                PathBuf::from("plain/nextage.urdf"),
                DiskWorld.read(&robots.join("nextage.urdf")).unwrap(),
            ),
        ],
    };
    let target = Target::load(&world, "plain").expect("a manifest without [laban] loads");
    assert!(target.arm.is_none());
    let mut r = Retargeter::new(target).expect("chain");
    let shelf = example("shelf.lfo");
    let lines: Vec<usize> = shelf
        .lines()
        .enumerate()
        .filter(|(_, l)| l.split("//").next().unwrap_or("").contains("laban("))
        .map(|(k, _)| k + 1)
        .collect();
    assert_eq!(lines.len(), 2, "shelf's clauses");
    let out = compile(&mut r, &shelf);
    let warnings: Vec<_> = out
        .notes
        .iter()
        .filter(|d| d.code == "lfoc::lower::laban-unread")
        .collect();
    assert_eq!(warnings.len(), 1, "{:?}", out.notes);
    let message = &warnings[0].message;
    for part in [
        "no [laban] section",
        "2 tasks",
        &format!("lines {}, {}", lines[0], lines[1]),
    ] {
        assert!(message.contains(part), "{part} in {message}");
    }
    let json: serde_json::Value = serde_json::from_str(&out.text()).expect("JSON");
    assert_eq!(json["laban"].as_array().map(Vec::len), Some(0));
    assert!(json["choice"]["grasps"][0].get("laban").is_none());
    // The same arm as the program without its clauses.
    let mut plain = String::new();
    let mut rest = shelf.as_str();
    while let Some(k) = rest.find(" laban(") {
        plain.push_str(&rest[..k]);
        rest = &rest[k + rest[k..].find(')').expect("closed") + 1..];
    }
    plain.push_str(rest);
    let without = compile(&mut r, &plain);
    assert!(without
        .notes
        .iter()
        .all(|d| d.code != "lfoc::lower::laban-unread"));
    let points = |o: &Output| -> serde_json::Value {
        serde_json::from_str::<serde_json::Value>(&o.text()).expect("JSON")["points"].clone()
    };
    assert_eq!(
        points(&out),
        points(&without),
        "the clauses changed the arm"
    );
}
