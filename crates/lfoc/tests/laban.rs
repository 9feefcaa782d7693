//! Labanotation shapes the arm (issue 16): two programs that differ only in their
//! Labanotation compile to different arm configurations, each with its limbs in the
//! demonstrated cells: on Fetch by the arm's redundancy, on Nextage (6 DOF, one in-limit
//! configuration per grasp pose) by the grasp candidate the Labanotation ranks first; where no
//! candidate reaches the cells the compile still succeeds and its report says how far the arm
//! is from the demonstration and which symbol it reaches instead.
//!
//! The threshold is the target, "every limb in its demonstrated cell": a limb in its
//! cell is at most [`CELL_RADIUS_DEG`] from the symbol's direction (the farthest point of a
//! Normal cell, its corner at zenith 67.5°/112.5° and azimuth ±22.5°; High and Low cells are
//! smaller), and the report must say `in_cell`.
#![allow(clippy::disallowed_methods)]

#[path = "common/compiled.rs"]
mod compiled;
#[path = "common/examples.rs"]
mod examples;

use compiled::compile;

use lfoc::laban::LabanDirection;
use lfoc::lower::pipeline::Output;
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;
use std::path::PathBuf;

/// Largest angle (degrees) between a limb in a cell and the cell's symbol direction.
const CELL_RADIUS_DEG: f64 = 31.4;

fn example(name: &str) -> String {
    examples::text(name)
}

/// `source` with its first `laban(...)` clause replaced by `upper`/`fore` (symbol names).
fn with_laban(source: &str, upper: &str, fore: &str) -> String {
    let k = source.find("laban(").expect("a laban clause");
    let close = k + source[k..].find(')').expect("closed") + 1;
    let (u, f) = (
        LabanDirection::parse(upper).expect("symbol").text(),
        LabanDirection::parse(fore).expect("symbol").text(),
    );
    format!(
        "{}laban(upper: {u}, fore: {f}){}",
        &source[..k],
        &source[close..]
    )
}

/// The arm's (upper arm, forearm) unit vectors at the first task's measured point.
fn limbs(retargeter: &Retargeter, out: &Output) -> (lfoc::geometry::Vec3, lfoc::geometry::Vec3) {
    let path = out.path.as_ref().expect("a joint path");
    let a = &path.laban[0];
    let t = retargeter.target();
    let q = &path.points[a.point].q[..path.arm_dof];
    let (u, f) = t.arm.as_ref().expect("[laban]").limb_vectors(&t.chain, q);
    (u.normalize(), f.normalize())
}

fn angle_deg(a: &lfoc::geometry::Vec3, b: &lfoc::geometry::Vec3) -> f64 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

/// The grasp of `out` has both limbs in the demonstrated cells, within the cell radius, and
/// the JSON says so.
fn assert_in_cells(out: &Output, what: &str) {
    let path = out.path.as_ref().expect("a joint path");
    assert!(!path.laban.is_empty(), "{what}: no Labanotation measured");
    for a in &path.laban {
        for (limb, r) in [("upper arm", &a.upper_arm), ("forearm", &a.forearm)] {
            assert!(
                r.in_cell() && r.angle.to_degrees() <= CELL_RADIUS_DEG,
                "{what}: task {} {limb} reaches {:?}, {:.1}° from {} (at most {CELL_RADIUS_DEG}° in the cell)",
                a.origin.index,
                r.achieved.map(|d| d.name()),
                r.angle.to_degrees(),
                r.demonstrated.name()
            );
        }
    }
    assert!(path.laban_respected, "{what}");
    let json: serde_json::Value = serde_json::from_str(&out.text()).expect("JSON output");
    assert_eq!(json["summary"]["laban_respected"], true, "{what}");
    assert_eq!(json["laban"][0]["upper_arm"]["in_cell"], true, "{what}");
    assert!(json["laban"][0]["note"].is_null(), "{what}");
}

/// The program of tests/data/laban: grasp a box from above, lift it, set it down, let go.
fn lift_and_set_down() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/laban/lift_and_set_down.lfo");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Two Labanotations for the same top-down grasp of `source` on `retargeter`'s robot: each
/// compiles with its limbs in its cells, and the arms differ by at least `apart` degrees in
/// their upper arms. Returns both outputs.
fn two_postures_of(
    retargeter: &mut Retargeter,
    source: &str,
    a: (&str, &str),
    b: (&str, &str),
    apart: f64,
) -> (Output, Output) {
    let name = retargeter.target().name.clone();
    let out_a = compile(retargeter, &with_laban(source, a.0, a.1));
    let out_b = compile(retargeter, &with_laban(source, b.0, b.1));
    assert_in_cells(&out_a, &format!("{name} {a:?}"));
    assert_in_cells(&out_b, &format!("{name} {b:?}"));
    let (ua, _) = limbs(retargeter, &out_a);
    let (ub, _) = limbs(retargeter, &out_b);
    let between = angle_deg(&ua, &ub);
    assert!(
        between >= apart,
        "{name}: the upper arms of {a:?} and {b:?} are only {between:.1}° apart"
    );
    (out_a, out_b)
}

/// [`two_postures_of`] place_on_plate.
fn two_postures(retargeter: &mut Retargeter, a: (&str, &str), b: (&str, &str), apart: f64) {
    two_postures_of(retargeter, &example("place_on_plate.lfo"), a, b, apart);
}

#[test]
fn fetch_follows_elbow_down_and_elbow_up_for_one_grasp() {
    let target = Target::load(&DiskWorld, "fetch").expect("fetch");
    let mut r = Retargeter::new(target).expect("chain");
    // Upper arm low (elbow down) against high (elbow up): two levels, 90° between the symbols;
    // two limbs in their cells are at least 90° − 2 × 22.5° = 45° apart.
    two_postures(
        &mut r,
        ("right_forward_low", "forward_normal"),
        ("right_forward_high", "right_forward_normal"),
        45.0,
    );
}

#[test]
fn fetch_from_a_directory_follows_the_labanotation_too() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/fetch");
    let target = Target::load(&DiskWorld, dir.to_str().expect("utf-8")).expect("fetch dir");
    let mut r = Retargeter::new(target).expect("chain");
    // Upper arm high and forearm low against the reverse: two levels apart again.
    two_postures(
        &mut r,
        ("right_forward_high", "forward_low"),
        ("right_forward_low", "forward_high"),
        45.0,
    );
}

/// The JSON `choice.grasps[0]` of an output: its roll and its place in the posture ranking.
fn chosen_grasp(out: &Output) -> serde_json::Value {
    let json: serde_json::Value = serde_json::from_str(&out.text()).expect("JSON output");
    json["choice"]["grasps"][0].clone()
}

/// Nextage's right arm (6 DOF) has one configuration within its limits at a grasp pose, so
/// the Labanotation chooses among the grasp's candidates instead (`pipeline::posture_rank`):
/// the hand turned 90° about the approach puts the elbow down, turned 45° puts it out to the
/// right. Both arms are in their cells, their upper arms 25° or more apart (28° here), and the output's choice says the
/// candidate ranked first lowered.
fn nextage_follows_elbow_down_and_elbow_out(target: Target) {
    let mut r = Retargeter::new(target).expect("chain");
    let (down, out) = two_postures_of(
        &mut r,
        &lift_and_set_down(),
        ("place_low", "forward_normal"),
        ("right_forward_low", "right_forward_normal"),
        25.0,
    );
    let (gd, go) = (chosen_grasp(&down), chosen_grasp(&out));
    assert_ne!(gd["roll"], go["roll"], "{gd} {go}");
    for g in [&gd, &go] {
        assert_eq!(g["laban"]["rank"], 0, "{g}");
        assert_eq!(g["laban"]["outside"], 0, "{g}");
    }
}

#[test]
fn nextage_follows_elbow_down_and_elbow_out_by_the_grasp_roll() {
    nextage_follows_elbow_down_and_elbow_out(Target::load(&DiskWorld, "nextage").expect("nextage"));
}

#[test]
fn nextage_from_a_directory_follows_the_labanotation_too() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots/nextage");
    let target = Target::load(&DiskWorld, dir.to_str().expect("utf-8")).expect("nextage dir");
    nextage_follows_elbow_down_and_elbow_out(target);
}

/// Where no candidate puts the arm in the cells (elbow up for place_on_plate's grasp on
/// Nextage: the 90° roll that puts the elbow down collides with the waist on the bring, and
/// no roll lifts the upper arm), the compile still succeeds and its report says how far the
/// arm is from the demonstration and which symbol it reaches instead.
#[test]
fn nextage_says_how_far_an_unreachable_posture_is() {
    let target = Target::load(&DiskWorld, "nextage").expect("nextage");
    let mut r = Retargeter::new(target).expect("chain");
    let plate = example("place_on_plate.lfo");
    let up = compile(
        &mut r,
        &with_laban(&plate, "right_forward_high", "forward_low"),
    );
    let path = up.path.as_ref().expect("path");
    assert!(!path.laban_respected);
    let json: serde_json::Value = serde_json::from_str(&up.text()).expect("JSON");
    let note = json["laban"][0]["note"].as_str().expect("a note");
    assert!(
        note.contains("upper arm is") && note.contains("right_forward_high") && note.contains('°'),
        "{note}"
    );
    assert_eq!(json["laban"][0]["upper_arm"]["in_cell"], false);
    let angle = json["laban"][0]["upper_arm"]["angle"]
        .as_f64()
        .expect("angle");
    assert!(angle > CELL_RADIUS_DEG, "{angle}");
}

/// Both seed demonstrations on both robots compile and report every task that carries a
/// Labanotation, with the angles; which of them are in their cells is listed here (and the
/// test fails when that changes, so the list stays true). Why the others are not: on Nextage
/// the candidates ranked above the one that lowers collide (the 90° roll that would turn the
/// forearm forward puts the elbow through the waist on the bring), and the one that lowers
/// leaves the forearm pointing right forward, 37–39° from forward; on shelf, Fetch's hand must come from the side of the cup with the hand rolled
/// −45° and tilted 20° to clear the table (the first candidates collide), which turns its
/// wrist and upper arm away from the demonstration; shelf's second clause (both limbs forward
/// at the bring's end, over the board) asks for an arm straight ahead at shoulder height while
/// the hand is 0.30 m above the table, which neither arm reaches with the hand oriented as
/// the grasp holds the cup.
#[test]
fn the_seed_demonstrations_report_their_labanotation() {
    // (target, example, in cells per Labanotation task)
    let expected: &[(&str, &str, &[bool])] = &[
        ("fetch", "place_on_plate", &[true]),
        ("fetch", "shelf", &[false, false]),
        ("nextage", "place_on_plate", &[false]),
        ("nextage", "shelf", &[false, false]),
    ];
    for &(name, file, cells) in expected {
        let target = Target::load(&DiskWorld, name).expect("target");
        let mut r = Retargeter::new(target).expect("chain");
        let out = compile(&mut r, &example(&format!("{file}.lfo")));
        let path = out.path.as_ref().expect("path");
        let got: Vec<bool> = path.laban.iter().map(|a| a.in_cells()).collect();
        for a in &path.laban {
            eprintln!(
                "{name} {file} task {}: upper arm {:?} {:.1}°, forearm {:?} {:.1}°",
                a.origin.index,
                a.upper_arm.achieved.map(|d| d.name()),
                a.upper_arm.angle.to_degrees(),
                a.forearm.achieved.map(|d| d.name()),
                a.forearm.angle.to_degrees()
            );
        }
        assert_eq!(got, cells, "{name} {file}");
        let json: serde_json::Value = serde_json::from_str(&out.text()).expect("JSON");
        for (k, entry) in json["laban"].as_array().expect("laban").iter().enumerate() {
            assert_eq!(entry["note"].is_null(), cells[k], "{name} {file}: {entry}");
        }
    }
}
