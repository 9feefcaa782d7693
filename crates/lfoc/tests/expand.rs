//! Skill expansion: `checked::Program` → `plan::HandPlan`. The programs are built directly as
//! checked values (the checker is another stage); each task's `before`/`after` states are what the
//! checker computes for it, written out by the builder in `expand/programs.rs`. The tests assert geometry (the
//! lowering constants of lfo_theory.md §9) and snapshot the printed plan.

#[path = "expand/programs.rs"]
mod programs;

use lfoc::checked::{GraspType, Grasped, ObjectId, Program, Shape, SurfaceId, Value};
use lfoc::expand::{expand, ExpandErrorKind, HandSpec, SkillLibrary};
use lfoc::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc::plan::{HandPlan, Motion, OrientationRule, Path, Segment, StopCondition};
use programs::*;

const EPS: f64 = 1e-9;

fn hand() -> HandSpec {
    HandSpec::with_standard_names(HAND)
}

fn standard() -> SkillLibrary {
    SkillLibrary::standard().expect("the embedded stdlib/skills.toml loads")
}

fn plan_of(program: &Program) -> HandPlan {
    expand(program, &standard(), &hand()).expect("expands")
}

fn error_of(program: &Program) -> ExpandErrorKind {
    *expand(program, &standard(), &hand())
        .expect_err("expansion fails")
        .kind
}

// ---------------------------------------------------------------------------------------------
// Geometry helpers.

fn position(p: &Pose) -> Vec3 {
    p.translation.vector
}

fn tool_z(p: &Pose) -> Vec3 {
    p.rotation * Vec3::z()
}

fn assert_close(a: Vec3, b: Vec3, what: &str) {
    assert!((a - b).norm() < EPS, "{what}: {a:?} != {b:?}");
}

fn segments_of(plan: &HandPlan, task: usize) -> Vec<&Segment> {
    plan.segments
        .iter()
        .filter(|s| s.origin.index == task)
        .collect()
}

fn cartesian(seg: &Segment) -> &lfoc::plan::CartesianMotion {
    match &seg.motion {
        Motion::Cartesian(m) => m,
        other => panic!("expected a Cartesian segment, got {other:?}"),
    }
}

/// Each segment starts exactly where the previous ended; origins never go back.
fn assert_continuous(plan: &HandPlan) {
    let mut pose = plan.initial_pose;
    let mut task = 0;
    let mut posture = plan.initial_posture.clone();
    for (i, seg) in plan.segments.iter().enumerate() {
        assert_eq!(
            seg.motion.start(),
            pose,
            "segment {i} does not start where {} ended",
            i.max(1) - 1
        );
        assert!(
            seg.origin.index >= task,
            "segment {i} goes back to an earlier task"
        );
        if let Motion::Posture(p) = &seg.motion {
            assert_eq!(p.from, posture, "segment {i}: posture does not chain");
            posture = p.to.clone();
        }
        pose = seg.motion.end();
        task = seg.origin.index;
    }
}

/// The held object's upright axis, in the world, at fraction `s` of a segment.
fn held_upright(seg: &Segment, s: f64, upright: Vec3) -> Vec3 {
    let h = seg.holding.expect("holds something");
    (cartesian(seg).pose_at(s) * h.tool_from_object).rotation * upright
}

// ---------------------------------------------------------------------------------------------
// place_on_plate.

#[test]
fn place_on_plate_geometry() {
    let program = place_on_plate();
    let plan = plan_of(&program);
    assert_continuous(&plan);
    let steps: Vec<&str> = plan.segments.iter().map(|s| s.step.as_str()).collect();
    assert_eq!(
        steps,
        [
            "approach",
            "posture",
            "translate",
            "through",
            "place-short",
            "guarded",
            "posture",
            "depart"
        ]
    );

    // Grasp: pre-grasp 0.15 m back along the approach (−z), straight in to the box's centre,
    // tool +z along the approach, tool +x across the box's 4 cm side (its y axis).
    let seg = cartesian(&plan.segments[0]);
    assert_close(
        position(&seg.end),
        Vec3::new(0.0, -0.10, 0.05),
        "grasp point",
    );
    assert_close(
        position(&seg.start) - position(&seg.end),
        Vec3::new(0.0, 0.0, 0.15),
        "pre-grasp",
    );
    assert_eq!(plan.initial_pose, seg.start);
    assert_close(tool_z(&seg.end), -Vec3::z(), "tool z = approach");
    // The 6 × 4 cm box from above wraps along its 6 cm side (world x), the fingers close across
    // the 4 cm, and the fingertips point toward world +y.
    assert_close(
        seg.end.rotation * Vec3::x(),
        -Vec3::x(),
        "tool x along the long side",
    );
    assert_close(seg.end.rotation * Vec3::y(), Vec3::y(), "fingertips");
    assert_eq!(seg.orientation, OrientationRule::Keep);
    assert_eq!(
        plan.segments[0].touching,
        Some(Grasped::Object(ObjectId(BOX)))
    );
    match &plan.segments[1].motion {
        Motion::Posture(p) => assert_eq!((p.from.as_str(), p.to.as_str()), ("open", "power")),
        other => panic!("{other:?}"),
    }

    // ptg11: 10 cm straight up, orientation kept.
    let lift = cartesian(&plan.segments[2]);
    assert_eq!(lift.orientation, OrientationRule::Keep);
    assert_eq!(lift.start.rotation, lift.end.rotation);
    assert_close(
        position(&lift.end) - position(&lift.start),
        Vec3::new(0.0, 0.0, 0.10),
        "lift",
    );

    // ptg12: the box's centre passes through the via points, its upright kept throughout.
    let bring = &plan.segments[3];
    let m = cartesian(bring);
    let h = bring.holding.expect("holds the box");
    let centre = |p: &Pose| position(&(p * h.tool_from_object));
    match &m.path {
        Path::Polyline { via } => {
            assert_eq!(via.len(), 1);
            let via_pose = pose(via[0], m.start.rotation);
            assert_close(centre(&via_pose), Vec3::new(0.0, 0.05, 0.20), "via point");
        }
        other => panic!("{other:?}"),
    }
    assert_close(centre(&m.end), Vec3::new(0.05, 0.20, 0.18), "bring end");
    for k in 0..=20 {
        assert_close(
            held_upright(bring, k as f64 / 20.0, Vec3::z()),
            Vec3::z(),
            "upright",
        );
    }

    // ptg13: straight to 2 cm above the landing, then 4 guarded 5 mm steps down to it.
    let landing = Vec3::new(0.05, 0.20, 0.065);
    let short = cartesian(&plan.segments[4]);
    assert_close(
        centre(&short.end),
        landing + Vec3::new(0.0, 0.0, 0.02),
        "2 cm short",
    );
    assert!(
        plan.segments[4].rest_at_end,
        "stop before the guarded segment"
    );
    let Motion::Guarded(g) = &plan.segments[5].motion else {
        panic!("not guarded")
    };
    assert_eq!(g.start, short.end);
    assert_close(g.direction.into_inner(), -Vec3::z(), "descent");
    assert_eq!(g.step, 0.005);
    assert_eq!(g.steps.len(), 4);
    for (k, step) in g.steps.iter().enumerate() {
        let expected = position(&g.start) - Vec3::z() * (0.005 * (k + 1) as f64);
        assert_close(position(step), expected, "guarded step");
        assert_eq!(step.rotation, g.start.rotation);
    }
    assert_close(centre(g.steps.last().unwrap()), landing, "landing");
    assert_eq!((g.max_steps, g.stop), (100, StopCondition::Contact));
    assert!((g.max_travel - 0.5).abs() < EPS);

    // release: open at the landing, then 0.15 m along +z, holding nothing.
    let depart = &plan.segments[7];
    assert!(depart.holding.is_none());
    let d = cartesian(depart);
    assert_close(
        position(&d.end) - position(&d.start),
        Vec3::new(0.0, 0.0, 0.15),
        "depart",
    );
    assert_eq!(depart.touching, Some(Grasped::Object(ObjectId(BOX))));

    // Stops only where a task needs one.
    let rests: Vec<(bool, bool)> = plan
        .segments
        .iter()
        .map(|s| (s.rest_at_start, s.rest_at_end))
        .collect();
    assert_eq!(
        rests,
        [
            (true, true),   // approach: starts the plan, ends at the grasp
            (true, true),   // close
            (true, false),  // lift
            (false, false), // bring flows through
            (false, true),  // to 2 cm short: stop before the guarded descent
            (true, true),   // guarded
            (true, true),   // open
            (true, true),   // depart: ends the plan
        ]
    );

    assert_eq!(plan.initial_hint.start, Some(Vec3::new(0.0, -0.3, 0.3)));
    assert!(plan.initial_hint.laban.is_some());
    insta::assert_snapshot!("place_on_plate", plan.to_text());
}

#[test]
fn place_on_plate_is_deterministic() {
    let program = place_on_plate();
    assert_eq!(plan_of(&program).to_text(), plan_of(&program).to_text());
}

// ---------------------------------------------------------------------------------------------
// shelf.

#[test]
fn shelf_geometry() {
    let program = shelf();
    let plan = plan_of(&program);
    assert_continuous(&plan);

    // Approached from the front along +x: tool z = +x; the cup is 8 cm across and 10 cm tall,
    // so the wrap axis is vertical: tool x = −z, and tool y = z × x = +y (the fingertips
    // horizontal, the forearm from the side, not from below).
    let grasp = cartesian(&plan.segments[0]);
    assert_close(tool_z(&grasp.end), Vec3::x(), "tool z");
    assert_close(grasp.end.rotation * Vec3::x(), -Vec3::z(), "tool x");
    assert_close(grasp.end.rotation * Vec3::y(), Vec3::y(), "tool y");
    assert_close(
        position(&grasp.end),
        Vec3::new(0.45, 0.0, 0.46),
        "power grasp at the centre",
    );
    assert_close(
        position(&grasp.start),
        Vec3::new(0.30, 0.0, 0.46),
        "pre-grasp 0.15 m back",
    );

    // Three stg12, each a straight line to its via point, upright kept, no stops between them.
    let cup_upright = Vec3::z();
    for task in 2..5 {
        let segs = segments_of(&plan, task);
        assert_eq!(segs.len(), 1);
        let m = cartesian(segs[0]);
        assert_eq!(m.path, Path::Line);
        assert_eq!(m.orientation, OrientationRule::Keep);
        for k in 0..=10 {
            assert_close(
                held_upright(segs[0], k as f64 / 10.0, cup_upright),
                cup_upright,
                "upright",
            );
        }
        let h = segs[0].holding.unwrap();
        let expected = program.tasks[task].after.objects[CUP];
        assert_close(
            position(&(m.end * h.tool_from_object)),
            position(&expected),
            "stg12 end",
        );
        assert!(
            !segs[0].rest_at_start || task == 2,
            "no stop between stg12 steps"
        );
    }

    // Place: 3 cm above the lower board's landing → straight to 2 cm, then 4 guarded steps.
    let place = segments_of(&plan, 5);
    let Motion::Guarded(g) = &place[1].motion else {
        panic!("not guarded")
    };
    assert_eq!(g.steps.len(), 4);
    let release = segments_of(&plan, 6);
    let depart = cartesian(release[1]);
    assert_close(
        position(&depart.end) - position(&depart.start),
        Vec3::new(-0.15, 0.0, 0.0),
        "depart",
    );
    insta::assert_snapshot!("shelf", plan.to_text());
}

// ---------------------------------------------------------------------------------------------
// Two grasp…release blocks: the hand transits from the first departure to the second pre-grasp.

/// place_on_plate, then a precision grasp of the plate (with the box on it) from the side.
fn two_grasps() -> Program {
    let base = place_on_plate();
    let mut builder = Builder::new(base.scene.clone());
    for t in &base.tasks {
        let after = t.after.clone();
        builder = builder.task(
            &t.kind,
            t.params.clone().into_iter().collect(),
            t.target,
            move |w| *w = after,
        );
    }
    // Grasp the plate (with the box on it) from the side with a precision grasp.
    let plate = Some(Grasped::Object(ObjectId(PLATE)));
    builder
        .task(
            "grasp",
            vec![
                ("grasp_type", Value::GraspType(GraspType::Active)),
                ("approach", dir(0.0, 1.0, 0.0)),
            ],
            plate,
            hold(PLATE, GraspType::Active),
        )
        .build()
}

#[test]
fn second_grasp_transits_from_the_departure() {
    let program = two_grasps();
    let plan = plan_of(&program);
    assert_continuous(&plan);
    let segs = segments_of(&plan, 5);
    let steps: Vec<&str> = segs.iter().map(|s| s.step.as_str()).collect();
    assert_eq!(steps, ["transit", "approach", "posture"]);
    // Precision grasp: 1.5 cm past the plate's near rim (10 cm from its centre).
    let approach = cartesian(segs[1]);
    assert_close(
        position(&approach.end),
        Vec3::new(0.05, 0.20 - 0.10 + 0.015, 0.0075),
        "precision point",
    );
    match &segs[2].motion {
        Motion::Posture(p) => assert_eq!(p.to, "precision"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn rolled_plans_keep_positions_continuity_and_the_held_motion() {
    let plan = plan_of(&two_grasps());
    assert_eq!(plan.grasps.len(), 2);
    assert_eq!(plan.grasps[0].transit, None);
    let transit = plan.grasps[1].transit.expect("the second grasp transits");
    assert_eq!(plan.segments[transit].step, "transit");
    assert_eq!(plan.grasps[1].first, transit + 1);
    for g in &plan.grasps {
        assert_eq!(g.angles[0], 0.0);
        assert!(g.equivalent >= 1 && g.equivalent <= g.angles.len());
    }
    let rolls = [std::f64::consts::FRAC_PI_4, std::f64::consts::PI];
    let rolled = plan.rolled(&rolls);
    assert_eq!(rolled.applied_rolls, rolls);
    assert_eq!(plan.rolled(&[]), plan);
    assert_continuous(&rolled);
    let turn = |r: f64| lfoc::geometry::Quat::from_axis_angle(&Vec3::z_axis(), r);
    for (i, (a, b)) in plan.segments.iter().zip(&rolled.segments).enumerate() {
        // Which roll each end takes: grasp 0's until the transit into grasp 1, whose end and
        // everything after take grasp 1's.
        let (r0, r1) = if i < transit {
            (rolls[0], rolls[0])
        } else if i == transit {
            (rolls[0], rolls[1])
        } else {
            (rolls[1], rolls[1])
        };
        for (pa, pb, r) in [
            (a.motion.start(), b.motion.start(), r0),
            (a.motion.end(), b.motion.end(), r1),
        ] {
            assert_close(position(&pa), position(&pb), "positions do not move");
            let want = pa.rotation * turn(r);
            assert!(
                pb.rotation.angle_to(&want) < 1e-12,
                "segment {i}: not turned by {r}"
            );
        }
        if let (Some(ha), Some(hb)) = (a.holding, b.holding) {
            for (pa, pb) in [
                (a.motion.start(), b.motion.start()),
                (a.motion.end(), b.motion.end()),
            ] {
                let (oa, ob) = (pa * ha.tool_from_object, pb * hb.tool_from_object);
                assert_close(
                    position(&oa),
                    position(&ob),
                    "the held object moves as before",
                );
                assert!(oa.rotation.angle_to(&ob.rotation) < 1e-12);
            }
        }
    }
    match &rolled.segments[transit].motion {
        Motion::Cartesian(m) => assert_eq!(m.orientation, lfoc::plan::OrientationRule::Slerp),
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Drawer (ptg3), door (ptg5) and wipe.

#[test]
fn drawer_slides_and_door_turns_with_the_hand() {
    let b = grasp_handle(Builder::new(drawer_and_door()), 0)
        .task(
            "ptg3",
            vec![
                ("direction", dir(-1.0, 0.0, 0.0)),
                ("distance", Value::Length(0.2)),
            ],
            handle(0),
            |w| w.articulated[0] = 0.2,
        )
        .task(
            "release",
            vec![("depart", dir(-1.0, 0.0, 0.0))],
            handle(0),
            let_go,
        );
    let angle = 0.5;
    let program = grasp_handle(b, 1)
        .task(
            "ptg5",
            vec![
                ("axis", dir(0.0, 0.0, 1.0)),
                ("center", Value::Position(Vec3::new(0.8, 0.75, 0.9))),
                ("angle", Value::Angle(angle)),
            ],
            handle(1),
            move |w| w.articulated[1] = angle,
        )
        .task("release", Vec::<(&str, Value)>::new(), handle(1), let_go)
        .build();
    let plan = plan_of(&program);
    assert_continuous(&plan);

    let slide = cartesian(segments_of(&plan, 1)[0]);
    assert_close(
        position(&slide.end) - position(&slide.start),
        Vec3::new(-0.2, 0.0, 0.0),
        "slide",
    );
    assert_eq!(slide.orientation, OrientationRule::Keep);
    // The hook grasp sits on the handle point.
    assert_close(
        position(&slide.start),
        Vec3::new(0.58, 0.0, 0.5),
        "handle point",
    );

    let turn_seg = segments_of(&plan, 4)[0];
    let turn = cartesian(turn_seg);
    assert_eq!(turn.orientation, OrientationRule::Rigid);
    let lever = Vec3::new(0.78, 0.3, 0.9) - Vec3::new(0.8, 0.75, 0.9);
    let expected =
        Vec3::new(0.8, 0.75, 0.9) + Quat::from_axis_angle(&Vec3::z_axis(), angle) * lever;
    assert_close(position(&turn.end), expected, "handle after the turn");
    assert!((turn.length() - lever.norm() * angle).abs() < 1e-12);
    // Halfway, the hand is on the arc and has turned half the angle.
    let mid = turn.pose_at(0.5);
    assert!(((position(&mid) - Vec3::new(0.8, 0.75, 0.9)).norm() - lever.norm()).abs() < 1e-12);
    assert!((mid.rotation.angle_to(&turn.start.rotation) - angle / 2.0).abs() < 1e-9);
    // The release after ptg5 has no depart parameter: the skill's default, +z.
    let depart = cartesian(segments_of(&plan, 5)[1]);
    assert_close(
        position(&depart.end) - position(&depart.start),
        Vec3::new(0.0, 0.0, 0.15),
        "default depart",
    );
    insta::assert_snapshot!("drawer_and_door", plan.to_text());
}

#[test]
fn wipe_keeps_the_sponge_on_the_table() {
    let sponge = Some(Grasped::Object(ObjectId(0)));
    let program = Builder::new(drawer_and_door())
        .task(
            "grasp",
            vec![("grasp_type", Value::GraspType(GraspType::Passive))],
            sponge,
            hold(0, GraspType::Passive),
        )
        .task(
            "wipe",
            vec![
                ("surface", Value::Surface(SurfaceId(0))),
                // Points on the table's plane: the sponge's centre stays 1.5 cm above it.
                (
                    "points",
                    points(&[[0.4, 0.0, 0.0], [0.4, 0.1, 0.0], [0.3, 0.1, 0.0]]),
                ),
            ],
            sponge,
            |w| set_position(w, 0, [0.3, 0.1, 0.015]),
        )
        .build();
    let plan = plan_of(&program);
    assert_continuous(&plan);
    let seg = segments_of(&plan, 1)[0];
    let h = seg.holding.unwrap();
    let m = cartesian(seg);
    assert!(matches!(&m.path, Path::Polyline { via } if via.len() == 2));
    for k in 0..=30 {
        let centre = position(&(m.pose_at(k as f64 / 30.0) * h.tool_from_object));
        assert!(
            (centre.z - 0.015).abs() < 1e-12,
            "sponge leaves the table: {centre:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// A new skill is data only.

#[test]
fn new_skill_from_data_only() {
    let mut skills = standard();
    skills
        .extend_from_toml(
            "pour.toml",
            r#"
            [skills.pour]
            doc = "Tilt the held object about an axis through a point."
            steps = [
              { primitive = "rotate", axis = { param = "axis", default = [1.0, 0.0, 0.0] }, centre = { param = "center" }, angle = { param = "angle" } },
            ]
            "#,
        )
        .expect("the pour skill loads");
    let cup = Some(Grasped::Object(ObjectId(CUP)));
    let base = shelf();
    let centre = Vec3::new(0.45, 0.0, 0.49);
    let tilt = std::f64::consts::FRAC_PI_2;
    let program = Builder::new(base.scene.clone())
        .task(
            "grasp",
            vec![
                ("grasp_type", Value::GraspType(GraspType::Passive)),
                ("approach", dir(1.0, 0.0, 0.0)),
            ],
            cup,
            hold(CUP, GraspType::Passive),
        )
        .task(
            "ptg11",
            vec![
                ("direction", dir(0.0, 0.0, 1.0)),
                ("distance", Value::Length(0.03)),
            ],
            cup,
            |w| set_position(w, CUP, [0.45, 0.0, 0.49]),
        )
        .task(
            "pour",
            vec![
                ("center", Value::Position(centre)),
                ("angle", Value::Angle(tilt)),
            ],
            cup,
            move |w| w.objects[CUP] = pose(centre, Quat::from_axis_angle(&Vec3::x_axis(), tilt)),
        )
        .build();
    let plan = expand(&program, &skills, &hand()).expect("a task of a new kind expands");
    assert_continuous(&plan);
    let seg = segments_of(&plan, 2)[0];
    assert_eq!(seg.task_kind, "pour");
    let m = cartesian(seg);
    assert!(matches!(m.path, Path::Arc { angle, .. } if angle == tilt));
    // The cup's upright ends along −y: tilted a quarter turn about +x.
    assert_close(held_upright(seg, 1.0, Vec3::z()), -Vec3::y(), "tilted");
    // And the standard library alone does not know `pour`.
    assert!(matches!(error_of(&program), ExpandErrorKind::NoSkill { kind } if kind == "pour"));
}

// ---------------------------------------------------------------------------------------------
// Errors carry numbers and the task.

#[test]
fn guarded_place_shorter_than_two_centimetres() {
    let mut program = place_on_plate();
    // End the bring 1 cm above the landing.
    let low = [0.05, 0.20, 0.075];
    program.tasks[2]
        .params
        .insert("points".to_string(), points(&[low]));
    set_position(&mut program.tasks[2].after, BOX, low);
    set_position(&mut program.tasks[3].before, BOX, low);
    let err = expand(&program, &standard(), &hand()).unwrap_err();
    assert_eq!(err.task.index, 3);
    match *err.kind {
        ExpandErrorKind::GuardedTooShort { descent, short } => {
            assert!((descent - 0.01).abs() < 1e-9, "{descent}");
            assert_eq!(short, 0.02);
        }
        ref other => panic!("{other:?}"),
    }
    let diagnostic = err.to_diagnostic();
    assert_eq!(diagnostic.code, "lfoc::expand::guarded-too-short");
    assert_eq!(
        diagnostic.primary_span(),
        Some(program.tasks[3].origin.span)
    );
    insta::assert_snapshot!(
        "guarded_too_short",
        format!("{err}\nhelp: {}", diagnostic.help.unwrap())
    );
}

#[test]
fn skill_names_a_parameter_the_task_lacks() {
    let mut program = place_on_plate();
    program.tasks[1].params.remove("distance");
    match error_of(&program) {
        ExpandErrorKind::MissingParameter { primitive, param } => {
            assert_eq!((primitive, param.as_str()), ("translate", "distance"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn parameter_of_the_wrong_type() {
    let mut program = place_on_plate();
    program.tasks[1]
        .params
        .insert("distance".to_string(), Value::Angle(0.1));
    match error_of(&program) {
        ExpandErrorKind::ParameterType {
            param,
            expected,
            found,
            ..
        } => assert_eq!(
            (param.as_str(), expected, found),
            ("distance", "a length", "an angle")
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn skill_and_checker_disagree() {
    let mut program = place_on_plate();
    // The checker says the lift went 12 cm; the skill moves 10 cm.
    set_position(&mut program.tasks[1].after, BOX, [0.0, -0.10, 0.17]);
    match error_of(&program) {
        ExpandErrorKind::StateMismatch {
            position_error,
            moment,
            ..
        } => {
            assert!((position_error - 0.02).abs() < 1e-9);
            assert_eq!(moment, "after");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn hand_model_must_match() {
    let err = expand(
        &place_on_plate(),
        &standard(),
        &HandSpec::with_standard_names("gripper"),
    )
    .unwrap_err();
    assert!(matches!(*err.kind, ExpandErrorKind::HandMismatch { .. }));
}

#[test]
fn program_must_start_by_placing_the_hand() {
    let mut program = place_on_plate();
    program.tasks.remove(0);
    // As if the box had been in the hand from the start: the lift has nowhere to start from.
    program.tasks[0].before.held = None;
    program.tasks[0].after.held = None;
    match error_of(&program) {
        ExpandErrorKind::NoHandPose { primitive } => assert_eq!(primitive, "translate"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn lowering_constants_are_data() {
    // The same place with 6 mm steps from 2.5 cm short: five goals, the last one shorter.
    let mut skills = standard();
    skills
        .extend_from_toml(
            "place.toml",
            r#"[skills.ptg13]
steps = [{ primitive = "guarded_place", face = [0.0, 0.0, 1.0], short = 0.025, step = 0.006, max_steps = 10, stop = "contact" }]"#,
        )
        .unwrap();
    let plan = expand(&place_on_plate(), &skills, &hand()).unwrap();
    let Motion::Guarded(g) = &segments_of(&plan, 3)[1].motion else {
        panic!("not guarded")
    };
    let heights: Vec<f64> = g.steps.iter().map(|p| position(p).z).collect();
    let expected = [0.084, 0.078, 0.072, 0.066, 0.065];
    for (h, e) in heights.iter().zip(expected) {
        assert!((h - e).abs() < 1e-12, "{heights:?}");
    }
    assert_eq!(heights.len(), 5);
    assert!((g.max_travel - 0.06).abs() < 1e-12);
    // Too few steps allowed for the distance is an error with the numbers.
    skills
        .extend_from_toml(
            "place.toml",
            r#"[skills.ptg13]
steps = [{ primitive = "guarded_place", face = [0.0, 0.0, 1.0], short = 0.025, step = 0.006, max_steps = 3, stop = "contact" }]"#,
        )
        .unwrap();
    let err = expand(&place_on_plate(), &skills, &hand()).unwrap_err();
    assert_eq!(
        *err.kind,
        ExpandErrorKind::TooManySteps {
            steps: 5,
            step: 0.006,
            max_steps: 3
        }
    );
}

// ---------------------------------------------------------------------------------------------
// The skill files themselves.

#[test]
fn standard_library_has_every_task_kind() {
    let library = standard();
    let kinds: Vec<&str> = library.kinds().collect();
    assert_eq!(
        kinds,
        ["grasp", "ptg11", "ptg12", "ptg13", "ptg3", "ptg5", "release", "wipe"]
    );
}

#[test]
fn bad_skill_files_are_rejected_with_reasons() {
    let cases = [
        (
            r#"[skills.x]
steps = [{ primitive = "juggle" }]"#,
            "unknown variant `juggle`",
        ),
        (
            r#"[skills.x]
steps = [{ primitive = "depart", direction = [0.0, 0.0, 0.0], distance = 0.15 }]"#,
            "`direction` must be a non-zero finite vector",
        ),
        (
            r#"[skills.x]
steps = [{ primitive = "guarded_place", face = [0.0, 0.0, 1.0], short = 0.02, step = -0.005, max_steps = 100, stop = "contact" }]"#,
            "`step` must be a positive length",
        ),
        (
            r#"[skills.x]
steps = [{ primitive = "translate", direction = { param = "d" }, distance = 0.1, speed = 2.0 }]"#,
            "unknown field `speed`",
        ),
        ("[skills.x]\nsteps = []", "skill `x` has no steps"),
    ];
    for (text, expected) in cases {
        let err = SkillLibrary::from_toml("bad.toml", text).expect_err(text);
        assert!(
            err.to_string().contains(expected),
            "{err} does not say {expected:?}"
        );
        assert!(err.to_string().starts_with("bad.toml: "), "{err}");
    }
}

// ---------------------------------------------------------------------------------------------
// The grasp frame rule on its own.

#[test]
fn grasp_frame_rule() {
    use lfoc::expand::grasp_frame::{grasp_pose, ray_extent, GraspTarget};
    let down = Unit::new_normalize(-Vec3::z());
    // A cylinder seen from above: its x and y axes tie, so it wraps along the one nearer world
    // y, horizontal, signed so the fingertips point toward world +y (+x when along world x).
    let cylinder = Shape::Cylinder {
        radius: 0.04,
        height: 0.1,
    };
    for yaw in [0.0, 0.3, 1.0, 2.5] {
        let world_from_object = pose(
            Vec3::new(0.1, 0.2, 0.05),
            Quat::from_axis_angle(&Vec3::z_axis(), yaw),
        );
        let target = GraspTarget::Object {
            shape: &cylinder,
            world_from_object: &world_from_object,
        };
        let p = grasp_pose(&down, target, GraspType::Passive, 0.015);
        let (x, y) = (p.rotation * Vec3::x(), p.rotation * Vec3::y());
        assert!(
            x.z.abs() < EPS && x.y.abs() >= x.x.abs() - EPS,
            "wrap axis {x:?}"
        );
        assert!(
            y.y > -EPS && (y.y.abs() > EPS || y.x > 0.0),
            "fingertips {y:?}"
        );
        assert_close(tool_z(&p), -Vec3::z(), "approach");
        // Precision: 1.5 cm below the top face; hook: on the top face.
        let q = grasp_pose(&down, target, GraspType::Active, 0.015);
        assert_close(
            position(&q),
            Vec3::new(0.1, 0.2, 0.05 + 0.05 - 0.015),
            "precision",
        );
        let r = grasp_pose(&down, target, GraspType::Lazy, 0.015);
        assert_close(position(&r), Vec3::new(0.1, 0.2, 0.10), "hook");
    }
    // A yawed box from above wraps along its long side (the fingers close across the narrow
    // one), signed so that the fingertips point toward world +y.
    let the_box = Shape::Box {
        size: Vec3::new(0.06, 0.04, 0.10),
    };
    let yaw = 0.4;
    let world_from_object = pose(Vec3::zeros(), Quat::from_axis_angle(&Vec3::z_axis(), yaw));
    let p = grasp_pose(
        &down,
        GraspTarget::Object {
            shape: &the_box,
            world_from_object: &world_from_object,
        },
        GraspType::Passive,
        0.015,
    );
    let long = world_from_object.rotation * Vec3::x(); // (cos 0.4, sin 0.4, 0)
    let narrow = world_from_object.rotation * Vec3::y(); // (−sin 0.4, cos 0.4, 0)
    assert_close(p.rotation * Vec3::x(), -long, "wrap axis");
    assert_close(p.rotation * Vec3::y(), narrow, "fingertips toward +y");
    // An upright cylinder taller than wide, approached from the side (the shelf's cup): the wrap
    // axis is vertical, the forearm comes from the side, never from below.
    let cup = Shape::Cylinder {
        radius: 0.035,
        height: 0.09,
    };
    let upright = pose(Vec3::new(0.06, -0.15, 0.045), Quat::identity());
    let side = Unit::new_normalize(Vec3::x());
    let p = grasp_pose(
        &side,
        GraspTarget::Object {
            shape: &cup,
            world_from_object: &upright,
        },
        GraspType::Passive,
        0.015,
    );
    assert_close(p.rotation * Vec3::x(), -Vec3::z(), "side wrap axis");
    assert_close(p.rotation * Vec3::y(), Vec3::y(), "side fingertips");
    // A flat box (10 × 8 × 2 cm) from the side: the wrap axis is horizontal, so the fingertips
    // point down and the forearm comes from above.
    let flat = Shape::Box {
        size: Vec3::new(0.10, 0.08, 0.02),
    };
    let p = grasp_pose(
        &side,
        GraspTarget::Object {
            shape: &flat,
            world_from_object: &upright,
        },
        GraspType::Passive,
        0.015,
    );
    assert_close(p.rotation * Vec3::x(), -Vec3::y(), "flat wrap axis");
    assert_close(p.rotation * Vec3::y(), -Vec3::z(), "fingertips down");
    // A handle approached from the side: the fingertips point down.
    let p = grasp_pose(
        &side,
        GraspTarget::Handle {
            point: Vec3::new(0.1, 0.0, 0.05),
        },
        GraspType::Lazy,
        0.015,
    );
    assert_close(p.rotation * Vec3::y(), -Vec3::z(), "handle fingertips down");
    // Every frame is right-handed and orthonormal, even for an oblique approach.
    let oblique = Unit::new_normalize(Vec3::new(1.0, -2.0, -3.0));
    let p = grasp_pose(
        &oblique,
        GraspTarget::Object {
            shape: &the_box,
            world_from_object: &world_from_object,
        },
        GraspType::Passive,
        0.015,
    );
    assert_close(tool_z(&p), oblique.into_inner(), "oblique approach");
    // Superquadric with e1 = e2 = 1 is an ellipsoid: a sphere of radius 3 cm here.
    let sphere = Shape::Superquadric {
        semi_axes: Vec3::new(0.03, 0.03, 0.03),
        e1: 1.0,
        e2: 1.0,
    };
    let u = Vec3::new(1.0, 2.0, -2.0).normalize();
    assert!((ray_extent(&sphere, &u) - 0.03).abs() < 1e-12);
    assert!((ray_extent(&the_box, &Vec3::x()) - 0.03).abs() < 1e-12);
}

#[test]
fn printer_writes_negative_zero_as_zero() {
    assert_eq!(lfoc::plan::num(-0.0), "0.0000");
    assert_eq!(lfoc::plan::num(-0.00001), "0.0000");
    assert_eq!(lfoc::plan::num(-0.5), "-0.5000");
    // A rotation and its negated quaternion print the same.
    let q = Quat::from_axis_angle(&Vec3::z_axis(), 0.7);
    let p = pose(Vec3::zeros(), q);
    let n = pose(Vec3::zeros(), Quat::new_unchecked(-q.into_inner()));
    assert_eq!(lfoc::plan::pose_text(&p), lfoc::plan::pose_text(&n));
}
