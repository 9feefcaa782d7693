//! The placement search (issue 13, item 5: `lfoc place`, `lfoc compile --base auto`,
//! `lfoc_lower::placement`) and one diagnostic per root cause (item 6), end to end through the
//! built binary and the library.
#![allow(clippy::disallowed_methods)]

use std::process::Command;

use lfoc::lower::placement::{self, PlaceOptions};
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const FAR: &str = "crates/lfoc/tests/data/place/far_box_nextage.lfo";
const WAIST: &str = "crates/lfoc/tests/data/causes/arm_through_waist_nextage.lfo";

struct Run {
    code: Option<i32>,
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
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn a_far_box_on_nextage_compiles_with_base_auto_and_not_without() {
    let default = lfoc(&["--format", "json", "compile", "--target", "nextage", FAR]);
    assert_eq!(default.code, Some(1), "{}", default.stderr);
    assert!(
        default.stderr.contains("lfoc::retarget::unreachable"),
        "{}",
        default.stderr
    );
    let auto = lfoc(&[
        "compile",
        "--target",
        "nextage",
        "--base",
        "auto",
        FAR,
        "--message-format",
        "json",
    ]);
    assert_eq!(auto.code, Some(0), "{}", auto.stderr);
    assert!(
        auto.stderr.contains("lfoc::place::moved"),
        "{}",
        auto.stderr
    );
    let doc: serde_json::Value = serde_json::from_str(&auto.stdout).expect("trajectory JSON");
    assert_eq!(
        doc["format"],
        "lfoc.trajectory/1",
        "{}",
        &auto.stdout[..200]
    );
    // The placement `compile --base auto` used is the first `lfoc place` prints, and compiling
    // with it as an explicit --base gives the same trajectory.
    let place = lfoc(&["--format", "json", "place", "--target", "nextage", FAR]);
    assert_eq!(place.code, Some(0), "{}", place.stderr);
    let found: serde_json::Value = serde_json::from_str(&place.stdout).expect("placement JSON");
    let base = found["placements"][0]["base"]
        .as_str()
        .expect("a base")
        .to_string();
    assert!(auto.stderr.contains(&base), "{base} not in {}", auto.stderr);
    let explicit = lfoc(&["compile", "--target", "nextage", "--base", &base, FAR]);
    assert_eq!(explicit.code, Some(0), "{}", explicit.stderr);
    assert_eq!(explicit.stdout, auto.stdout);
}

#[test]
fn placement_output_is_stable() {
    let human = lfoc(&["place", "--target", "nextage", FAR]);
    assert_eq!(human.code, Some(0), "{}", human.stderr);
    insta::assert_snapshot!("place_far_box_nextage_human", human.stdout);
    let json = lfoc(&[
        "--format", "json", "place", "--target", "nextage", "--best", "2", FAR,
    ]);
    assert_eq!(json.code, Some(0), "{}", json.stderr);
    let doc: serde_json::Value = serde_json::from_str(&json.stdout).expect("placement JSON");
    assert_eq!(doc["schema"], "lfoc.placement/1");
    assert_eq!(doc["placements"].as_array().map(Vec::len), Some(2));
    insta::assert_snapshot!(
        "place_far_box_nextage_json",
        serde_json::to_string_pretty(&doc).unwrap()
    );
}

#[test]
fn the_search_is_deterministic_and_a_library_call() {
    let source = std::fs::read_to_string(format!("{ROOT}/{FAR}")).unwrap();
    let target = Target::load(&DiskWorld, "nextage").unwrap();
    let options = PlaceOptions::default();
    let a = placement::place_with(&source, &target, &options).expect("a placement");
    let b = placement::place_with(&source, &target, &options).expect("a placement");
    assert_eq!(a.placements.len(), placement::DEFAULT_BEST);
    let key = |s: &placement::Search| -> Vec<String> {
        s.placements
            .iter()
            .map(|p| {
                format!(
                    "{:?} {:?} {} {:?}",
                    p.xyz_yaw, p.clearance, p.reach_margin, p.choice
                )
            })
            .collect()
    };
    assert_eq!(key(&a), key(&b));
    assert_eq!(
        (a.tested, a.compiled, a.solves),
        (b.tested, b.compiled, b.solves)
    );
    // Best first, each placement within the manifest's box and reaching past the grasp.
    let r = target.placement_search;
    for w in a.placements.windows(2) {
        assert!(w[0].score >= w[1].score);
    }
    for p in &a.placements {
        let [dx, dy, dz, dyaw] = p.offset;
        assert!(r.x.0 <= dx && dx <= r.x.1 && r.y.0 <= dy && dy <= r.y.1);
        assert!(r.z.0 <= dz && dz <= r.z.1 && r.yaw.0 <= dyaw && dyaw <= r.yaw.1);
        assert!(p.reach_margin > 0.0, "{p:?}");
    }
    // The manifest's own placement does not reach the box.
    assert_eq!(a.default_lowers, None);
}

#[test]
fn no_placement_and_bad_flags_are_clear() {
    let dir = std::env::temp_dir().join(format!("lfoc-place-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let far = std::fs::read_to_string(format!("{ROOT}/{FAR}")).unwrap();
    // 1.5 m out: beyond every placement of the box.
    let beyond = far
        .replace("(0.35, -0.30, 0.05)", "(1.85, -0.30, 0.05)")
        .replace(
            "(0.35, -0.20, 0.16), (0.30, -0.20, 0.13)",
            "(1.85, -0.20, 0.16), (1.80, -0.20, 0.13)",
        );
    let file = dir.join("beyond.lfo");
    std::fs::write(&file, beyond).unwrap();
    let none = lfoc(&["place", "--target", "nextage", file.to_str().unwrap()]);
    assert_eq!(none.code, Some(1), "{}", none.stderr);
    assert!(none.stderr.contains("lfoc::place::none"), "{}", none.stderr);
    assert!(
        none.stderr.contains("[placement_search]"),
        "{}",
        none.stderr
    );
    let auto = lfoc(&[
        "compile",
        "--target",
        "nextage",
        "--base",
        "auto",
        file.to_str().unwrap(),
    ]);
    assert_eq!(auto.code, Some(1), "{}", auto.stderr);
    assert!(auto.stderr.contains("lfoc::place::none"), "{}", auto.stderr);
    for bad in [
        vec!["--best", "0"],
        vec!["--best", "21"],
        vec!["--best", "many"],
    ] {
        let mut args = vec!["place", "--target", "nextage"];
        args.extend(bad.iter().copied());
        args.push(FAR);
        let run = lfoc(&args);
        assert_eq!(run.code, Some(2), "{bad:?}: {}", run.stderr);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_root_cause_is_one_diagnostic() {
    // At -0.2 m the grasp search now finds a raised hold that clears the waist (the fingers'
    // sweep is modelled), so the robot stands 5 cm further back, where no choice does.
    let base = "--base=-0.25,-0.3,0.05,0";
    let json = lfoc(&[
        "compile",
        "--target",
        "nextage",
        base,
        "--message-format",
        "json",
        WAIST,
    ]);
    assert_eq!(json.code, Some(1), "{}", json.stderr);
    let doc: serde_json::Value = serde_json::from_str(&json.stdout).expect("diagnostics JSON");
    let diagnostics = doc["diagnostics"].as_array().expect("a list");
    // Before grouping: 8 `lfoc::collision::contact` diagnostics (WAIST against RARM_JOINT1_Link
    // and RARM_JOINT2_Link in five segments of four tasks).
    assert_eq!(diagnostics.len(), 1, "{}", json.stdout);
    let d = &diagnostics[0];
    assert_eq!(d["code"], "lfoc::collision::contact");
    let message = d["message"].as_str().unwrap();
    assert!(
        message.contains("WAIST") && message.contains("deepest penetration"),
        "{message}"
    );
    let human = lfoc(&["compile", "--target", "nextage", base, WAIST]);
    assert_eq!(human.code, Some(1));
    insta::assert_snapshot!("one_cause_arm_through_waist_nextage", human.stderr);
}
