//! The collision check against its exhaustive reference (issue 20): `collision::check_model`
//! bounds each joint's motion per interval by what the trajectory does there (a finger that does
//! not move adds nothing), `collision::check_exhaustive` by the joint limits everywhere, as the
//! check did before. Both are sound, so on any trajectory they must agree: the same collisions
//! (pair, segment, depth within the tolerances), the same allowed contacts, and each segment's
//! minimum clearance within `REPORT_TOLERANCE`. Compared on every example that compiles on each
//! bundled robot and on seeded random trajectories with the fingers opening and closing through
//! a small scene.
#![allow(clippy::disallowed_methods)] // reads the examples

#[path = "common/examples.rs"]
mod examples;

use std::collections::BTreeMap;

use lfoc::checked::{Grasped, Object, ObjectId, Scene, Shape, Support, Surface, SurfaceId};
use lfoc::collision::{
    check_exhaustive, check_model, check_model_until, segment_end_times, Body, ClearanceReport,
    CollisionError, CollisionWorld, Held, Interval, RobotModel, Timeline, Until, CONTACT_TOLERANCE,
    DEPTH_STEP, REPORT_TOLERANCE,
};
use lfoc::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc::library::Library;
use lfoc::lower::pipeline::{joint_limits, lower, Options};
use lfoc::retarget::Retargeter;
use lfoc::rng::SplitMix64;
use lfoc::robot::hand::GraspType;
use lfoc::robot::target::Target;
use lfoc::span::Span;
use lfoc::timing::{parameterise, Waypoint};
use lfoc::trajectory::Trajectory;

type Checked = Result<ClearanceReport, CollisionError>;

/// Collision depths are the deepest sampled overlap, sampled at least every contact tolerance of
/// motion and inside a collision every `DEPTH_STEP` of its depth: two sound checks may differ by
/// that step plus the reporting tolerance.
fn depth_tolerance(depth: f64) -> f64 {
    (depth * DEPTH_STEP).max(CONTACT_TOLERANCE) + REPORT_TOLERANCE + 1e-9
}

/// Compare the fast check's verdict with the reference's; the differences, one line each.
fn compare(case: &str, fast: &Checked, reference: &Checked) -> Vec<String> {
    let mut out = Vec::new();
    match (fast, reference) {
        (Ok(f), Ok(r)) => {
            for (a, b) in f.segments.iter().zip(&r.segments) {
                if let (Some(da), Some(db), true, true) = (a.distance, b.distance, a.exact, b.exact)
                {
                    if (da - db).abs() > REPORT_TOLERANCE + 1e-9 {
                        out.push(format!(
                            "{case} segment {}: clearance {da:.6} m at {:.4} s ({}), reference {db:.6} m at {:.4} s ({})",
                            a.segment, a.time, a.pair.as_ref().map_or(String::new(), |(x, y)| format!("{} / {}", x.name, y.name)),
                            b.time, b.pair.as_ref().map_or(String::new(), |(x, y)| format!("{} / {}", x.name, y.name)),
                        ));
                    }
                }
            }
            let key = |c: &lfoc::collision::AllowedContact| {
                (c.segment, c.a.body.clone(), c.b.body.clone())
            };
            let fa: BTreeMap<_, f64> = f.allowed.iter().map(|c| (key(c), c.depth)).collect();
            let ra: BTreeMap<_, f64> = r.allowed.iter().map(|c| (key(c), c.depth)).collect();
            if fa.keys().ne(ra.keys()) {
                out.push(format!(
                    "{case}: allowed contacts {:?}, reference {:?}",
                    fa.keys().collect::<Vec<_>>(),
                    ra.keys().collect::<Vec<_>>()
                ));
            }
            for (k, d) in &fa {
                if let Some(e) = ra.get(k) {
                    if (d - e).abs() > REPORT_TOLERANCE + 1e-9 {
                        out.push(format!(
                            "{case} {k:?}: contact depth {d:.6}, reference {e:.6}"
                        ));
                    }
                }
            }
            if f.segments.len() != r.segments.len() {
                out.push(format!("{case}: segment counts differ"));
            }
        }
        (Err(CollisionError::Collisions(f)), Err(CollisionError::Collisions(r))) => {
            let key =
                |c: &lfoc::collision::Collision| (c.segment, c.a.body.clone(), c.b.body.clone());
            let fc: BTreeMap<_, f64> = f.iter().map(|c| (key(c), c.depth)).collect();
            let rc: BTreeMap<_, f64> = r.iter().map(|c| (key(c), c.depth)).collect();
            for (k, e) in &rc {
                match fc.get(k) {
                    None => out.push(format!("{case}: missed {k:?} ({e:.6} m deep)")),
                    Some(d) if (d - e).abs() > depth_tolerance(d.max(*e)) => {
                        out.push(format!("{case} {k:?}: depth {d:.6}, reference {e:.6}"))
                    }
                    Some(_) => {}
                }
            }
            for k in fc.keys().filter(|k| !rc.contains_key(*k)) {
                out.push(format!("{case}: {k:?} found, not by the reference"));
            }
        }
        (f, r) => out.push(format!(
            "{case}: verdicts differ: {:?} / reference {:?}",
            f.as_ref()
                .map(|_| "clear")
                .map_err(|e| format!("{:?}", e.to_diagnostics().first().map(|d| &d.message))),
            r.as_ref()
                .map(|_| "clear")
                .map_err(|e| format!("{:?}", e.to_diagnostics().first().map(|d| &d.message)))
        )),
    }
    out
}

/// One bundled target's share; each target has a test of its own below, so that the harness
/// runs them side by side.
fn the_check_agrees_with_the_exhaustive_reference_on_the_examples_on(name: &str) {
    let library = Library::standard();
    let mut compared = 0;
    let mut problems = Vec::new();
    let target = Target::bundled(name).expect("bundled").expect("loads");
    let model = RobotModel::new(&target).expect("robot model");
    let mut retargeter = Retargeter::new(target).expect("bundled chain");
    for file in examples::paths() {
        let source = std::fs::read_to_string(&file).expect("example readable");
        let (ast, _) = lfoc::syntax::parse(&source, &library);
        let checked = lfoc::check::check(&source, &ast, &library, Default::default());
        let program = checked.program.expect("the examples check");
        let Ok(output) = lower(&program, &mut retargeter, &Options::default()) else {
            continue; // tests/examples_compile.rs lists the examples that do not compile
        };
        let (path, trajectory) = (output.path.unwrap(), output.trajectory.unwrap());
        let world = CollisionWorld::new(&program.scene).expect("scene");
        let segments: Vec<usize> = path.points.iter().map(|p| p.segment).collect();
        let ends = segment_end_times(
            output.plan.segments.len(),
            &segments,
            trajectory.waypoint_times(),
        );
        let timeline = Timeline::from_plan(&program, &output.plan, &ends, &world).unwrap();
        let case = format!("{name} {}", file.display());
        let fast = check_model(&world, &model, &trajectory, &timeline);
        assert!(fast.is_ok(), "{case}: compiled, so the check passed it");
        let reference = check_exhaustive(&world, &model, &trajectory, &timeline);
        problems.extend(compare(&case, &fast, &reference));
        compared += 1;
    }
    assert!(
        compared >= 4,
        "{name}: only {compared} compiled examples compared"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_check_agrees_with_the_exhaustive_reference_on_every_compiled_example_on_fetch() {
    the_check_agrees_with_the_exhaustive_reference_on_the_examples_on("fetch");
}

#[test]
fn the_check_agrees_with_the_exhaustive_reference_on_every_compiled_example_on_nextage() {
    the_check_agrees_with_the_exhaustive_reference_on_the_examples_on("nextage");
}

#[test]
fn every_bundled_target_has_its_reference_test() {
    assert_eq!(
        Target::bundled_names(),
        ["fetch", "nextage"],
        "a new bundled target needs its own reference test here"
    );
}

/// A random joint path near the arm's comfortable start, the fingers moving between the open
/// posture and a grasp posture in some legs and still in others, timed with the finger joints.
fn random_trajectory(t: &Target, rng: &mut SplitMix64, reach: f64) -> Trajectory {
    let q0: Vec<f64> = match t.name.as_str() {
        "fetch" => vec![0.35, 0.0, -0.3, 0.0, 1.2, 0.0, 0.67, 0.0],
        _ => vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
    };
    let postures = [
        t.hand.open_posture().to_vec(),
        t.hand.grasp_posture(GraspType::Passive).to_vec(),
        t.hand.grasp_posture(GraspType::Active).to_vec(),
        t.hand.grasp_posture(GraspType::Lazy).to_vec(),
    ];
    let mut fingers = postures[0].clone();
    let mut waypoints = vec![Waypoint {
        q: [&q0[..], &fingers[..]].concat(),
        stop: true,
    }];
    for _ in 0..6 {
        let arm: Vec<f64> = t
            .chain
            .joints
            .iter()
            .zip(&q0)
            .map(|(j, q)| {
                let (lo, hi) = if j.is_limited() {
                    (j.lower, j.upper)
                } else {
                    (-3.0, 3.0)
                };
                (q + rng.uniform(-reach, reach)).clamp(lo, hi)
            })
            .collect();
        if rng.unit() < 0.5 {
            fingers = postures[rng.below(postures.len())].clone();
        }
        waypoints.push(Waypoint {
            q: [&arm[..], &fingers[..]].concat(),
            stop: rng.unit() < 0.3,
        });
    }
    waypoints.last_mut().unwrap().stop = true;
    parameterise(&waypoints, &joint_limits(t)).expect("times")
}

/// A table under the hand's start, a can beside the start of the tool and a box further off;
/// intervals: free, the hand touching the can, holding it, free again.
fn scene_and_timeline(t: &Target, trajectory: &Trajectory) -> (CollisionWorld, Timeline) {
    let q: Vec<f64> = trajectory.sample(0.0).0[..t.dof()].to_vec();
    let tool = t.world_from_tool(&q).translation.vector;
    let scene = Scene {
        surfaces: vec![Surface {
            name: "table".to_string(),
            normal: Unit::new_normalize(Vec3::z()),
            offset: tool.z - 0.25,
        }],
        objects: vec![
            Object {
                name: "can".to_string(),
                shape: Shape::Cylinder {
                    radius: 0.035,
                    height: 0.12,
                },
                world_from_object: pose(
                    Vec3::new(tool.x, tool.y + 0.10, tool.z - 0.19),
                    Quat::identity(),
                ),
                support: Some(Support::Surface(SurfaceId(0))),
                upright: Unit::new_normalize(Vec3::z()),
            },
            Object {
                name: "box".to_string(),
                shape: Shape::Box {
                    size: Vec3::new(0.08, 0.08, 0.10),
                },
                world_from_object: pose(
                    Vec3::new(tool.x + 0.15, tool.y - 0.12, tool.z - 0.20),
                    Quat::identity(),
                ),
                support: Some(Support::Surface(SurfaceId(0))),
                upright: Unit::new_normalize(Vec3::z()),
            },
        ],
        ..Scene::default()
    };
    let world = CollisionWorld::new(&scene).expect("scene");
    let d = trajectory.duration();
    let can = Body::Object(ObjectId(0));
    let mut intervals = Vec::new();
    for (i, (a, b)) in [(0.0, 0.25), (0.25, 0.5), (0.5, 0.75), (0.75, 1.0)]
        .iter()
        .enumerate()
    {
        let mut iv = Interval {
            start: a * d,
            end: b * d,
            segment: i,
            origin: lfoc::checked::TaskOrigin {
                index: i,
                span: Span::new(0, 1),
                line: i + 1,
            },
            label: format!("leg{i}"),
            state: world.initial_state(),
            held: (i == 2).then(|| Held {
                what: Grasped::Object(ObjectId(0)),
                tool_from_object: Pose::identity(),
            }),
            allowed: Default::default(),
        };
        if i == 1 || i == 2 {
            iv.allow(can.clone(), Body::hand());
        }
        intervals.push(iv);
    }
    (world, Timeline { intervals })
}

/// The check that stops at the first collision (the lowering search's) against the whole
/// check: the same report when clear; when not, one collision, in the whole check's first
/// colliding segment, between two bodies the whole check finds there, no deeper than it finds.
fn first_agrees(case: &str, first: &Checked, whole: &Checked) -> Vec<String> {
    match (first, whole) {
        (Ok(f), Ok(w)) if f == w => vec![],
        (Err(CollisionError::Collisions(f)), Err(CollisionError::Collisions(w))) => {
            let segment = w.iter().map(|c| c.segment).min();
            match f.as_slice() {
                [c] if Some(c.segment) == segment
                    && w.iter().any(|o| {
                        o.segment == c.segment
                            && o.a.body == c.a.body
                            && o.b.body == c.b.body
                            && c.depth <= o.depth + 1e-9
                    }) =>
                {
                    vec![]
                }
                _ => vec![format!(
                    "{case}: first collision {f:?}, the whole check's first segment {segment:?}"
                )],
            }
        }
        _ => vec![format!(
            "{case}: the check to the first collision gives another verdict"
        )],
    }
}

#[test]
fn the_check_agrees_with_the_exhaustive_reference_on_random_trajectories() {
    let mut problems = Vec::new();
    let mut verdicts = [0usize; 2];
    for name in Target::bundled_names() {
        let target = Target::bundled(name).expect("bundled").expect("loads");
        let model = RobotModel::new(&target).expect("robot model");
        let mut rng = SplitMix64::new(20);
        for seed in 0..6 {
            let reach = if seed < 3 { 0.08 } else { 0.35 };
            let trajectory = random_trajectory(&target, &mut rng, reach);
            let (world, timeline) = scene_and_timeline(&target, &trajectory);
            let fast = check_model(&world, &model, &trajectory, &timeline);
            let reference = check_exhaustive(&world, &model, &trajectory, &timeline);
            verdicts[usize::from(fast.is_ok())] += 1;
            // The comparison bites: a reference collision the check did not report is found.
            if let Err(CollisionError::Collisions(c)) = &fast {
                let fewer = Err(CollisionError::Collisions(c[1..].to_vec()));
                assert!(
                    compare("planted", &fewer, &reference)
                        .iter()
                        .any(|p| p.contains("missed")),
                    "{name} seed {seed}: a dropped collision goes unnoticed"
                );
            }
            problems.extend(compare(&format!("{name} seed {seed}"), &fast, &reference));
            let first = check_model_until(
                &world,
                &model,
                &trajectory,
                &timeline,
                Until::FirstCollision,
            );
            problems.extend(first_agrees(&format!("{name} seed {seed}"), &first, &fast));
        }
    }
    // The seeds give both verdicts, so both comparisons are exercised.
    assert!(
        verdicts[0] > 0 && verdicts[1] > 0,
        "verdicts (collides, clear): {verdicts:?}"
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
