//! The lowering pipeline end to end, from checked programs (built as the checker would, in
//! `expand/programs.rs`) to emitted output on both bundled robots.
//! Tests read examples and write temporary files directly; the core reads through `World`.
#![allow(clippy::disallowed_methods)]

#[path = "expand/programs.rs"]
#[allow(dead_code)]
mod programs;

use lfoc::checked::Program;
use lfoc::emit::{Format, Joints};
use lfoc::library::Library;
use lfoc::lower::pipeline::{
    expand_stage, joint_limits, lower, EmitKind, Options, Output, SceneEstimates,
};
use lfoc::retarget::Retargeter;
use lfoc::robot::target::Target;
use lfoc::world::DiskWorld;

use lfoc::checked::{GraspType, Grasped, Laban, ObjectId, Scene, Shape, Value};
use lfoc::geometry::Vec3;
use lfoc::laban::{Azimuth, LabanDirection, Level};
use programs::{dir, hold, let_go, object, points, set_position, table, Builder};

/// `examples/place_on_plate.lfo` as the checker makes it.
fn place_on_plate() -> Program {
    place_on_plate_with([0.0; 3], [0.0, 0.0, 1.0], 0.10)
}

/// place_on_plate with the whole scene shifted by `offset` and the pick-up `distance` m along
/// `lift` (the bring and place then start from there).
fn place_on_plate_with(offset: [f64; 3], lift: [f64; 3], distance: f64) -> Program {
    let o = |p: [f64; 3]| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]];
    let scene = Scene {
        surfaces: vec![table()],
        objects: vec![
            object(
                "box",
                Shape::Box {
                    size: Vec3::new(0.06, 0.04, 0.10),
                },
                o([0.0, -0.1, 0.05]),
            ),
            object(
                "plate",
                Shape::Cylinder {
                    radius: 0.08,
                    height: 0.015,
                },
                o([0.05, 0.1, 0.0075]),
            ),
        ],
        ..Scene::default()
    };
    let lift_dir = Vec3::from(lift).normalize();
    let lifted = Vec3::from(o([0.0, -0.1, 0.05])) + lift_dir * distance;
    let the_box = Some(Grasped::Object(ObjectId(0)));
    let mut program = Builder::new(scene)
        .task(
            "grasp",
            vec![
                ("object", Value::Object(Grasped::Object(ObjectId(0)))),
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(0.0, 0.0, -1.0)),
            ],
            the_box,
            hold(0, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(lift[0], lift[1], lift[2])),
                ("distance", Value::Length(distance)),
            ],
            the_box,
            move |w| set_position(w, 0, [lifted.x, lifted.y, lifted.z]),
        )
        .task(
            "ptg12",
            vec![(
                "points",
                points(&[o([0.0, -0.02, 0.16]), o([0.05, 0.1, 0.13])]),
            )],
            the_box,
            move |w| set_position(w, 0, o([0.05, 0.1, 0.13])),
        )
        .task(
            "ptg13",
            vec![
                ("surface", Value::Object(Grasped::Object(ObjectId(1)))),
                ("axis", dir(0.0, 0.0, 1.0)),
            ],
            the_box,
            // Plate top at 1.5 cm, box half height 5 cm.
            move |w| set_position(w, 0, o([0.05, 0.1, 0.065])),
        )
        .task(
            "release",
            vec![("depart", dir(0.0, 0.0, 1.0))],
            the_box,
            let_go,
        )
        .build();
    program.tasks[2].spelling = "stg12".to_string();
    program.tasks[0].laban = Some(Laban {
        upper_arm: LabanDirection::Cell(Azimuth::RightForward, Level::Low),
        forearm: LabanDirection::Cell(Azimuth::Forward, Level::Normal),
    });
    program
}

/// `examples/shelf.lfo` as the checker makes it: the board's top (z 0.185) is the surface.
/// examples/shelf.lfo as the checker makes it.
fn shelf() -> Program {
    shelf_with(0.30)
}

/// examples/shelf.lfo with the last via point at height `last_z` (the example has 0.30, 5.5 cm
/// above the landing at z 0.245), parsed and checked.
fn shelf_with(last_z: f64) -> Program {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/shelf.lfo"
    ))
    .unwrap();
    let last = "stg12 via [(0.09, 0.08, 0.3)]";
    assert!(source.contains(last), "the example's last via point moved");
    let source = source.replace(last, &format!("stg12 via [(0.09, 0.08, {last_z})]"));
    let library = Library::standard();
    let (ast, diagnostics) = lfoc::syntax::parse(&source, &library);
    assert!(!lfoc::diag::has_errors(&diagnostics), "{diagnostics:?}");
    let checked = lfoc::check::check(&source, &ast, &library, lfoc::check::Options::default());
    assert!(
        !lfoc::diag::has_errors(&checked.diagnostics),
        "{:?}",
        checked.diagnostics
    );
    checked.program.expect("checks")
}

fn retargeter(name: &str) -> Retargeter {
    Retargeter::new(Target::load(&DiskWorld, name).expect("bundled target loads")).expect("chain")
}

fn lowered(program: &Program, target: &str, format: Format) -> Output {
    let options = Options {
        format,
        ..Options::default()
    };
    match lower(program, &mut retargeter(target), &options) {
        Ok(o) => o,
        Err(d) => panic!("{target}: {d:#?}"),
    }
}

/// The two seed demonstrations on both robots, each compiling collision-free.
fn cases() -> Vec<(&'static str, Program, &'static str)> {
    vec![
        ("place_on_plate", place_on_plate(), "fetch"),
        ("place_on_plate", place_on_plate(), "nextage"),
        ("shelf", shelf(), "fetch"),
        ("shelf", shelf(), "nextage"),
    ]
}

#[test]
fn the_robot_chooses_the_grasp_roll_and_says_so() {
    // On Nextage the hand plan's own roll for the top-down grasp of the box is out of reach at
    // the end of the approach (by 5.6 mm); the search takes the next roll that is reachable and
    // collision-free, and the output records it.
    let program = place_on_plate();
    let mut r = retargeter("nextage");
    let plan = lfoc::lower::pipeline::expand_stage(&program, r.target()).unwrap();
    let chosen = lfoc::lower::pipeline::choose(&program, &mut r, &plan).expect("collision-free");
    assert_eq!(plan.grasps.len(), 1);
    let angles = chosen.choice.angles(&plan);
    assert_ne!(
        angles[0], 0.0,
        "the rule's own roll is out of Nextage's reach"
    );
    assert!(r.retarget(&plan).is_err());
    // The executed plan is the hand plan turned by the chosen roll about the approach axis:
    // same positions (but for the standoff that keeps the open hand on the box's surface, along
    // the approach), orientation turned, the held object moving exactly as in the hand plan
    // (between the start and end transits, which it adds: from and back to the home
    // configuration).
    let standoff = chosen
        .plan
        .applied_standoffs
        .first()
        .copied()
        .unwrap_or(0.0);
    let tasks = &chosen.plan.segments;
    assert_eq!(tasks.first().map(|s| s.step.as_str()), Some("start"));
    assert_eq!(tasks.last().map(|s| s.step.as_str()), Some("end"));
    assert_eq!(tasks.len(), plan.segments.len() + 2);
    for (a, b) in plan.segments.iter().zip(&tasks[1..tasks.len() - 1]) {
        let (pa, pb) = (a.motion.end(), b.motion.end());
        let moved = (pa.translation.vector - pb.translation.vector).norm();
        assert!(
            moved < 1e-12 || (moved - standoff).abs() < 1e-9,
            "moved {moved}"
        );
        let turn = pa.rotation.angle_to(&pb.rotation);
        assert!(
            (turn - angles[0].abs()).abs() < 1e-9,
            "{turn} vs {angles:?}"
        );
        if let (Some(ha), Some(hb)) = (a.holding, b.holding) {
            let oa = pa * ha.tool_from_object;
            let ob = pb * hb.tool_from_object;
            assert!((oa.translation.vector - ob.translation.vector).norm() < 1e-9);
            assert!(oa.rotation.angle_to(&ob.rotation) < 1e-9);
        }
    }
    let out = lowered(&program, "nextage", Format::Json);
    let doc: serde_json::Value = serde_json::from_str(&out.text()).unwrap();
    let grasps = doc["choice"]["grasps"].as_array().expect("choice.grasps");
    assert_eq!(grasps.len(), 1);
    let roll = grasps[0]["roll"].as_f64().unwrap();
    assert!((roll - angles[0]).abs() < 1e-9, "{roll} vs {angles:?}");
    assert_eq!(grasps[0]["line"], program.tasks[0].origin.line);
}

fn rounded(x: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    let r = (x * k).round() / k;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// A JSON value with every number rounded to 4 decimals and `points` thinned to every 40th
/// (plus the last), for snapshots that survive the last-digit noise of IK.
fn condensed(mut v: serde_json::Value) -> serde_json::Value {
    fn walk(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Number(n) => {
                if let Some(x) = n.as_f64() {
                    if !n.is_i64() && !n.is_u64() {
                        *v = serde_json::json!(rounded(x, 4));
                    }
                }
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(walk),
            serde_json::Value::Object(map) => map.values_mut().for_each(walk),
            _ => {}
        }
    }
    if let Some(serde_json::Value::Array(points)) = v.get_mut("points") {
        let last = points.len() - 1;
        let kept: Vec<serde_json::Value> = points
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 40 == 0 || *i == last)
            .map(|(_, p)| p.clone())
            .collect();
        *points = kept;
    }
    walk(&mut v);
    v
}

#[test]
fn demonstrations_compile_and_snapshot() {
    for (name, program, target) in cases() {
        let out = lowered(&program, target, Format::Json);
        let doc: serde_json::Value = serde_json::from_str(&out.text()).expect("valid JSON");
        assert_eq!(doc["format"], "lfoc.trajectory/1");
        assert_eq!(doc["target"], target);
        let summary = &doc["summary"];
        assert!(summary["duration"].as_f64().unwrap() > 1.0);
        assert!(
            summary["max_cartesian_deviation"]["position"]
                .as_f64()
                .unwrap()
                <= 0.005
        );
        insta::assert_json_snapshot!(format!("{name}_{target}_json"), condensed(doc));
        let ros: serde_json::Value =
            serde_json::from_str(&lowered(&program, target, Format::Ros).text()).expect("JSON");
        insta::assert_json_snapshot!(format!("{name}_{target}_ros"), condensed(ros));
        for (format, suffix) in [(Format::Csv, "csv"), (Format::RosYaml, "ros_yaml")] {
            let text = lowered(&program, target, format).text();
            let head: Vec<&str> = text.lines().take(3).collect();
            let tail: Vec<&str> = text.lines().rev().take(2).collect();
            let sample = format!(
                "{}\n...\n{}",
                head.join("\n"),
                tail.into_iter().rev().collect::<Vec<_>>().join("\n")
            );
            // Rounded: numbers printed to 9 decimals are cut to 4 for the snapshot.
            let sample = round_text(&sample);
            insta::assert_snapshot!(format!("{name}_{target}_{suffix}"), sample);
        }
    }
}

/// Every decimal number in `text` rounded to 4 places.
fn round_text(text: &str) -> String {
    let mut out = String::new();
    let mut token = String::new();
    let flush = |token: &mut String, out: &mut String| {
        if token.contains('.') {
            if let Ok(x) = token.parse::<f64>() {
                out.push_str(&format!("{:.4}", rounded(x, 4)));
                token.clear();
                return;
            }
        }
        out.push_str(token);
        token.clear();
    };
    for c in text.chars() {
        if c.is_ascii_digit()
            || c == '.'
            || (c == '-' && token.is_empty())
            || c == 'e' && !token.is_empty()
        {
            token.push(c);
        } else {
            flush(&mut token, &mut out);
            out.push(c);
        }
    }
    flush(&mut token, &mut out);
    out.replace("-0.0000", "0.0000")
}

#[test]
fn hand_plan_is_identical_across_targets() {
    for program in [place_on_plate(), shelf()] {
        let plans: Vec<String> = ["fetch", "nextage"]
            .iter()
            .map(|t| {
                let target = Target::load(&DiskWorld, t).unwrap();
                expand_stage(&program, &target).expect("expands").to_text()
            })
            .collect();
        assert_eq!(plans[0], plans[1]);
        let options = Options {
            emit: EmitKind::HandPlan,
            ..Options::default()
        };
        let emitted = lower(&program, &mut retargeter("nextage"), &options).expect("hand plan");
        let text = emitted.text();
        // The plan, then the contacts the task allows per segment (robot-agnostic too).
        let allowed = text
            .strip_prefix(plans[0].as_str())
            .expect("the emitted hand plan starts with the plan");
        assert!(!allowed.is_empty());
        assert!(
            allowed.lines().all(|l| l.starts_with("allowed seg ")),
            "{allowed}"
        );
        assert!(allowed.contains("(grasp, any depth)"), "{allowed}");
        assert!(emitted.path.is_none());
    }
}

#[test]
fn forward_kinematics_at_segment_ends_matches_the_plan() {
    for (name, program, target) in cases() {
        let r = retargeter(target);
        let out = lowered(&program, target, Format::Json);
        let path = out.path.as_ref().unwrap();
        let trajectory = out.trajectory.as_ref().unwrap();
        let times = trajectory.waypoint_times();
        for (i, seg) in out.plan.segments.iter().enumerate() {
            for (k, want) in [
                (path.segments[i].first, seg.motion.start()),
                (path.segments[i].last, seg.motion.end()),
            ] {
                let (q, _, _) = trajectory.sample(times[k]);
                let got = r.world_from_tool(&q[..path.arm_dof]);
                let dp = (got.translation.vector - want.translation.vector).norm();
                let da = got.rotation.angle_to(&want.rotation);
                assert!(
                    dp <= 1e-3 && da <= 0.5f64.to_radians(),
                    "{name} on {target}, segment {i}: {dp} m, {da} rad"
                );
            }
        }
        // Guarded goals: the recorded joint configurations put the tool on the goals.
        for g in &path.guarded {
            let lfoc::plan::Motion::Guarded(m) = &out.plan.segments[g.segment].motion else {
                panic!("guarded joints for a non-guarded segment");
            };
            for (goal, q) in m.steps.iter().zip(&g.steps) {
                let got = r.world_from_tool(&q[..path.arm_dof]);
                assert!((got.translation.vector - goal.translation.vector).norm() < 1e-4);
            }
        }
    }
}

#[test]
fn every_limit_holds_sampled_every_millisecond() {
    for (name, program, target) in cases() {
        let t = Target::load(&DiskWorld, target).unwrap();
        let limits = joint_limits(&t);
        let out = lowered(&program, target, Format::Json);
        let trajectory = out.trajectory.as_ref().unwrap();
        let path = out.path.as_ref().unwrap();
        let steps = (trajectory.duration() / 1e-3).ceil() as usize;
        for k in 0..=steps {
            let time = (k as f64 * 1e-3).min(trajectory.duration());
            let (q, v, a) = trajectory.sample(time);
            for (j, joint) in t.chain.joints.iter().enumerate() {
                if joint.is_limited() {
                    assert!(
                        q[j] >= joint.lower - 1e-9 && q[j] <= joint.upper + 1e-9,
                        "{name}/{target} {} at {time}: {} not in [{}, {}]",
                        joint.name,
                        q[j],
                        joint.lower,
                        joint.upper
                    );
                }
            }
            for (j, joint) in t.hand.joints.iter().enumerate() {
                let x = q[path.arm_dof + j];
                assert!(
                    x >= joint.lower - 1e-9 && x <= joint.upper + 1e-9,
                    "{name}/{target} {}",
                    joint.name
                );
            }
            for (j, l) in limits.iter().enumerate() {
                assert!(
                    v[j].abs() <= l.velocity * (1.0 + 1e-6),
                    "{name}/{target} {} velocity {} at {time}",
                    l.name,
                    v[j]
                );
                assert!(
                    a[j].abs() <= l.acceleration * (1.0 + 1e-6),
                    "{name}/{target} {} acceleration {} at {time}",
                    l.name,
                    a[j]
                );
            }
        }
        let (_, v_end, _) = trajectory.sample(trajectory.duration());
        assert!(v_end.iter().all(|&v| v == 0.0));
    }
}

#[test]
fn ros_output_obeys_the_controller_rules() {
    for (name, program, target) in cases() {
        let t = Target::load(&DiskWorld, target).unwrap();
        for joints in [Joints::All, Joints::Arm, Joints::Hand] {
            let options = Options {
                format: Format::Ros,
                joints,
                ..Options::default()
            };
            let out = lower(&program, &mut retargeter(target), &options).unwrap();
            let msg: serde_json::Value = serde_json::from_str(&out.text()).unwrap();
            let names: Vec<&str> = msg["joint_names"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_str().unwrap())
                .collect();
            let mut known: Vec<&str> = match joints {
                Joints::Hand => Vec::new(),
                _ => t.joint_names(),
            };
            if joints != Joints::Arm {
                known.extend(t.hand.joint_names());
            }
            assert_eq!(names, known, "{name}/{target}");
            let points = msg["points"].as_array().unwrap();
            assert!(!points.is_empty());
            let mut previous: Option<(u64, u64)> = None;
            for p in points {
                let time = (
                    p["time_from_start"]["sec"].as_u64().unwrap(),
                    p["time_from_start"]["nanosec"].as_u64().unwrap(),
                );
                assert!(time.1 < 1_000_000_000);
                if let Some(prev) = previous {
                    assert!(
                        time > prev,
                        "{name}/{target}: time_from_start not strictly increasing"
                    );
                }
                previous = Some(time);
                assert_eq!(p["positions"].as_array().unwrap().len(), names.len());
                assert!(p["effort"].as_array().unwrap().is_empty());
            }
            let last = points.last().unwrap();
            assert!(last["velocities"]
                .as_array()
                .unwrap()
                .iter()
                .all(|v| v.as_f64() == Some(0.0)));
        }
    }
}

/// A writer that records the size of every write it is given, and fails once `fail_after`
/// bytes have arrived.
struct Recorder {
    bytes: Vec<u8>,
    writes: Vec<usize>,
    fail_after: usize,
}

impl std::io::Write for Recorder {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if self.bytes.len() >= self.fail_after {
            return Err(std::io::Error::other("disk full"));
        }
        self.writes.push(buf.len());
        self.bytes.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The output is written as it is made (docs/output.md, "Streaming"): in buffer-sized writes,
/// the same bytes as the whole text, in every form; a writer's error ends the write with that
/// error instead of being swallowed.
#[test]
fn output_streams_in_bounded_writes_and_reports_write_errors() {
    let (_, program, target) = cases().remove(0);
    for format in [Format::Json, Format::Ros, Format::RosYaml, Format::Csv] {
        let output = lowered(&program, target, format);
        let text = output.text();
        let mut sink = Recorder {
            bytes: Vec::new(),
            writes: Vec::new(),
            fail_after: usize::MAX,
        };
        output.write_to(&mut sink).expect("writes");
        assert!(
            sink.bytes == text.as_bytes(),
            "{format:?}: streamed bytes differ"
        );
        let largest = sink.writes.iter().copied().max().unwrap_or(0);
        assert!(
            text.len() > 200_000 && sink.writes.len() >= text.len() / 65_536 && largest <= 65_536,
            "{format:?}: {} bytes in {} writes, the largest {largest}",
            text.len(),
            sink.writes.len()
        );
        let mut full = Recorder {
            bytes: Vec::new(),
            writes: Vec::new(),
            fail_after: 100_000,
        };
        let error = output.write_to(&mut full).expect_err("the disk fills");
        assert_eq!(error.to_string(), "disk full", "{format:?}");
        assert!(full.bytes.len() < text.len(), "{format:?}");
    }
}

#[test]
fn two_runs_are_byte_identical() {
    for (_, program, target) in cases() {
        for format in [Format::Json, Format::Ros, Format::RosYaml, Format::Csv] {
            let a = lowered(&program, target, format).text();
            let b = lowered(&program, target, format).text();
            assert!(a == b, "{target} {format:?} differs between runs");
        }
    }
}

#[test]
fn csv_has_the_documented_columns() {
    let out = lowered(&place_on_plate(), "fetch", Format::Csv).text();
    let header = out.lines().next().unwrap();
    let t = Target::load(&DiskWorld, "fetch").unwrap();
    let mut names: Vec<String> = t.joint_names().iter().map(|s| s.to_string()).collect();
    names.extend(t.hand.joint_names().iter().map(|s| s.to_string()));
    let mut expected = vec!["time".to_string()];
    for suffix in ["", ".vel", ".acc"] {
        expected.extend(names.iter().map(|n| format!("{n}{suffix}")));
    }
    expected.push("segment".to_string());
    assert_eq!(header, expected.join(","));
    let rows: Vec<&str> = out.lines().skip(1).collect();
    assert!(rows.iter().all(|r| r.split(',').count() == expected.len()));
    assert!(rows[0].starts_with("0.000000000,"));
    // The first row is the start state, at the start of the transit from home.
    assert!(rows[0].ends_with(",0:grasp/start"));
}

#[test]
fn an_unreachable_program_names_the_task_and_the_residual() {
    // The whole scene 1.2 m further from the robot.
    let program = place_on_plate_with([1.2, 0.0, 0.0], [0.0, 0.0, 1.0], 0.10);
    let errors =
        lower(&program, &mut retargeter("fetch"), &Options::default()).expect_err("unreachable");
    assert_eq!(errors.len(), 1);
    let d = &errors[0];
    assert_eq!(d.code, "lfoc::retarget::unreachable");
    assert_eq!(d.primary_span(), Some(program.tasks[0].origin.span));
    assert!(
        d.message.contains("out of reach") && d.message.contains("misses it by"),
        "{}",
        d.message
    );
    let help = d.help.as_deref().unwrap();
    assert!(
        help.contains("`approach`") && help.contains("--base"),
        "{help}"
    );
    insta::assert_snapshot!(format!("{}\nhelp: {help}", d.message));
}

#[test]
fn a_program_beyond_a_joint_limit_names_the_joint() {
    // Pulling the box 0.5 m back toward Nextage's chest drives a shoulder joint into its limit
    // (which one depends on the grasp roll the search ends with).
    let program = place_on_plate_with([0.0; 3], [-1.0, 0.0, 0.0], 0.5);
    let errors =
        lower(&program, &mut retargeter("nextage"), &Options::default()).expect_err("limit");
    let d = &errors[0];
    assert_eq!(d.code, "lfoc::retarget::joint-limit");
    assert_eq!(d.primary_span(), Some(program.tasks[1].origin.span));
    assert!(
        d.message.contains("RARM_JOINT") && d.message.contains("limits"),
        "{}",
        d.message
    );
    assert!(d.help.as_deref().unwrap().contains("`distance`"));
    insta::assert_snapshot!(format!(
        "{}\nhelp: {}",
        d.message,
        d.help.as_deref().unwrap()
    ));
}

#[test]
fn a_guarded_place_too_short_is_an_expansion_diagnostic() {
    // examples/shelf.lfo with its last via point 1 cm above the landing.
    let program = shelf_with(0.255);
    let errors =
        lower(&program, &mut retargeter("fetch"), &Options::default()).expect_err("too short");
    assert!(
        errors[0].code.starts_with("lfoc::expand"),
        "{:?}",
        errors[0]
    );
    assert_eq!(errors[0].primary_span(), Some(program.tasks[5].origin.span));
}

// ---------------------------------------------------------------------------------------------
// Scene estimates.

fn example_program() -> lfoc::syntax::ast::Program {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/place_on_plate.lfo"
    ))
    .unwrap();
    let (program, diagnostics) = lfoc::syntax::parse(&source, &Library::standard());
    assert!(!lfoc::diag::has_errors(&diagnostics), "{diagnostics:?}");
    program
}

fn scene_error(text: &str) -> lfoc::diag::Diagnostic {
    match SceneEstimates::parse(text, "scene.json") {
        Err(d) => d,
        Ok(s) => s
            .apply(&mut example_program())
            .expect_err("the scene file is rejected"),
    }
}

#[test]
fn scene_estimates_replace_object_poses() {
    let text = r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [0.01, -0.12, 0.05], "orientation": [0, 0, 0.3826834323650898, 0.9238795325112867]}}}"#;
    let scene = SceneEstimates::parse(text, "scene.json").unwrap();
    let mut program = example_program();
    scene.apply(&mut program).unwrap();
    let item = program
        .scene
        .as_ref()
        .unwrap()
        .items
        .iter()
        .find(|i| i.name.name == "box")
        .unwrap();
    let lfoc::syntax::ast::SceneItemKind::Object(o) = &item.kind else {
        panic!()
    };
    assert!((o.at.si() - Vec3::new(0.01, -0.12, 0.05)).norm() < 1e-12);
    assert!((o.yaw.as_ref().unwrap().si() - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
}

#[test]
fn bad_scene_files_are_diagnostics() {
    let cases = [
        (
            r#"{"format": "lfoc.scene/1", "objects": {"cup": {"position": [0, 0, 0]}}}"#,
            "lfoc::scene::unknown-object",
            "no object `cup`",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"table": {"position": [0, 0, 0]}}}"#,
            "lfoc::scene::unknown-object",
            "not an object",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [NaN, 0, 0]}}}"#,
            "lfoc::scene::invalid",
            "not valid JSON",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [1e999, 0, 0]}}}"#,
            "lfoc::scene::invalid",
            "finite",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [0, 0, 0], "orientation": [0, 0, 0, 2]}}}"#,
            "lfoc::scene::invalid",
            "not a unit quaternion",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [0, 0, 0], "orientation": [0.7071067811865476, 0, 0, 0.7071067811865476]}}}"#,
            "lfoc::scene::tilted",
            "tilts it by 90.00°",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"orientation": [0, 0, 0, 1]}}}"#,
            "lfoc::scene::invalid",
            "no \"position\"",
        ),
        (
            r#"{"format": "lfoc.scene/1", "objects": {"box": {"position": [0, 0]}}}"#,
            "lfoc::scene::invalid",
            "array of 3 numbers",
        ),
        (
            r#"{"objects": {}}"#,
            "lfoc::scene::invalid",
            "missing \"format\"",
        ),
        (
            r#"{"format": "lfoc.scene/1"}"#,
            "lfoc::scene::invalid",
            "missing \"objects\"",
        ),
    ];
    for (text, code, words) in cases {
        let d = scene_error(text);
        assert_eq!(d.code, code, "{text}: {}", d.message);
        assert!(d.message.contains(words), "{text}: {}", d.message);
    }
}

// ---------------------------------------------------------------------------------------------
// The command.

#[test]
fn nothing_is_written_on_error() {
    let dir = std::env::temp_dir().join(format!("lfoc-compile-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.json");
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/place_on_plate.lfo"
    );
    // Outside `dir`, which must stay empty.
    let far_lfo = std::env::temp_dir().join(format!("lfoc-compile-far-{}.lfo", std::process::id()));
    let far = std::fs::read_to_string(example)
        .unwrap()
        .replace("at (0, -0.1, 0.05)", "at (2.5, -0.1, 0.05)");
    assert!(far.contains("(2.5, -0.1, 0.05)"), "the example's box moved");
    std::fs::write(&far_lfo, far).unwrap();
    for args in [
        vec!["compile", "--target", "no_such_robot", example, "-o"],
        vec![
            "compile",
            "--target",
            "fetch",
            "--base",
            "1,2,nan,0",
            example,
            "-o",
        ],
        // Type-checks but cannot be lowered: the box is 2.5 m away from the robot.
        vec![
            "compile",
            "--target",
            "fetch",
            far_lfo.to_str().unwrap(),
            "-o",
        ],
    ] {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"));
        command.args(&args).arg(&out);
        let status = command.output().unwrap().status;
        assert!(
            matches!(status.code(), Some(1) | Some(2)),
            "{args:?}: {status:?}"
        );
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "no temporary file is left"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn format_chooses_the_output_form_and_to_is_its_alias() {
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/place_on_plate.lfo"
    );
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_lfoc"))
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).to_string(),
        )
    };
    let (code, csv) = run(&["compile", "--target", "fetch", "--format", "csv", example]);
    assert_eq!(code, Some(0));
    assert!(
        csv.starts_with("time,torso_lift_joint,"),
        "{}",
        &csv[..80.min(csv.len())]
    );
    let (code, alias) = run(&["compile", "--target", "fetch", "--to", "csv", example]);
    assert_eq!(code, Some(0));
    assert_eq!(alias, csv);
    let (code, yaml) = run(&[
        "--format", "ros-yaml", "compile", "--target", "fetch", example,
    ]);
    assert_eq!(code, Some(0));
    // One message per controller group (issue 15): the arm's, then the hand's.
    assert!(
        yaml.starts_with("arm:\n  header:") && yaml.contains("\nhand:\n  header:"),
        "{}",
        &yaml[..80.min(yaml.len())]
    );
    let (code, arm) = run(&[
        "--format", "ros-yaml", "compile", "--target", "fetch", "--group", "arm", example,
    ]);
    assert_eq!(code, Some(0));
    assert!(arm.starts_with("header:"), "{}", &arm[..80.min(arm.len())]);
    // Disagreeing forms, `human` as an output, and output forms elsewhere are usage errors.
    let (code, _) = run(&[
        "compile", "--target", "fetch", "--format", "ros", "--to", "csv", example,
    ]);
    assert_eq!(code, Some(2));
    let (code, _) = run(&["compile", "--target", "fetch", "--format", "human", example]);
    assert_eq!(code, Some(2));
    let (code, _) = run(&["check", "--format", "csv", example]);
    assert_eq!(code, Some(2));
    // Diagnostics of compile as JSON.
    let (code, json) = run(&[
        "compile",
        "--target",
        "no_such_robot",
        "--message-format",
        "json",
        example,
    ]);
    assert_eq!(
        code,
        Some(2),
        "a --target that names no robot is a bad flag value"
    );
    let value: serde_json::Value = serde_json::from_str(&json).expect("JSON diagnostics");
    assert!(json.contains("lfoc::target::unknown"), "{value}");
}

#[test]
fn a_straight_carry_through_the_shelf_board_names_the_shelf() {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/compile/shelf_without_via.lfo"
    ))
    .unwrap();
    // The checker judges the carry's straight path (issue 17), so the program is refused before
    // lowering, at the same task and naming the same board.
    let errors = lfoc::lower::compile_with(&source, &mut retargeter("fetch"), &Options::default())
        .expect_err("interference");
    let carry = source.find("stg12").unwrap();
    assert!(
        errors.iter().any(|d| d.code == "lfoc::check::interference"
            && d.message.contains("through `shelf`")
            && d.primary_span().map(|s| s.start) == Some(carry)),
        "{errors:#?}"
    );
}

#[test]
fn ros_groups_are_one_message_per_controller_on_one_time_base() {
    for (name, program, target) in cases() {
        let t = Target::load(&DiskWorld, target).unwrap();
        let text = |joints| {
            let options = Options {
                format: Format::Ros,
                joints,
                ..Options::default()
            };
            lower(&program, &mut retargeter(target), &options)
                .unwrap()
                .text()
        };
        let groups: serde_json::Value = serde_json::from_str(&text(Joints::Groups)).unwrap();
        let keys: Vec<&String> = groups.as_object().unwrap().keys().collect();
        assert_eq!(keys, ["arm", "hand"], "{name}/{target}");
        for (group, joints) in [("arm", Joints::Arm), ("hand", Joints::Hand)] {
            let alone: serde_json::Value = serde_json::from_str(&text(joints)).unwrap();
            assert_eq!(groups[group], alone, "{name}/{target} {group}");
        }
        let names = |g: &str| -> Vec<String> {
            groups[g]["joint_names"]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_str().unwrap().to_string())
                .collect()
        };
        assert_eq!(names("arm"), t.joint_names());
        assert_eq!(names("hand"), t.hand.joint_names());
        let times = |g: &str| {
            groups[g]["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p["time_from_start"].clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            times("arm"),
            times("hand"),
            "{name}/{target}: one time base"
        );
    }
}

#[test]
fn a_hand_the_target_has_no_arm_for_is_an_error_naming_its_arm() {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/place_on_plate.lfo"
    ))
    .unwrap();
    let left = source.replace("hand right shadow_lite;", "hand left shadow_lite;");
    assert_ne!(
        left, source,
        "the example declares `hand right shadow_lite;`"
    );
    // Nextage's chain is its right arm: the left hand is an error at the word `left`.
    let errors = lfoc::lower::compile_with(&left, &mut retargeter("nextage"), &Options::default())
        .expect_err("no left arm on nextage");
    assert_eq!(errors.len(), 1, "{errors:?}");
    let d = &errors[0];
    assert_eq!(d.code, "lfoc::target::no-arm-for-hand");
    assert!(
        d.message.contains("no left arm") && d.message.contains("the right arm"),
        "{}",
        d.message
    );
    assert!(d.message.contains("RARM_JOINT5_Link"), "{}", d.message);
    let at = left.find("hand left").unwrap() + "hand ".len();
    assert_eq!((d.labels[0].span.start, d.labels[0].span.end), (at, at + 4));
    assert!(d.help.as_deref().unwrap_or("").contains("`hand right`"));
    // A task's own `hand left` clause is caught the same way, at its word.
    let clause = source.replace("ptg11 up 10 cm;", "ptg11 up 10 cm hand left;");
    let errors =
        lfoc::lower::compile_with(&clause, &mut retargeter("nextage"), &Options::default())
            .expect_err("a task's left hand on nextage");
    assert_eq!(errors[0].code, "lfoc::target::no-arm-for-hand");
    let at = clause.find("hand left").unwrap() + "hand ".len();
    assert_eq!(errors[0].labels[0].span.start, at);
    // Fetch's one arm is on its centre line: it performs either hand.
    lfoc::lower::compile_with(&left, &mut retargeter("fetch"), &Options::default())
        .expect("fetch performs a left hand");
}
