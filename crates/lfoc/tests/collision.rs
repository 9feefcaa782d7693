//! Collision checking. Scenes are `checked::Scene` values: a shelf board, a table, a low wall,
//! and the place-on-plate scene of the expansion tests. Joint trajectories on both bundled robots
//! come from simple hand paths by IK and time parameterisation (`collision/lower.rs`): the tool
//! moves through offsets from where a comfortable start configuration puts it. The tests check
//! the verdicts (clear paths; collisions that name what they hit, when and how deep), the allowed
//! contacts the timeline derives from a hand plan, and bad input.

#[path = "expand/programs.rs"]
#[allow(dead_code)]
mod programs;

#[path = "collision/lower.rs"]
mod lower;

use lfoc::checked::{
    Fixture, Grasped, ObjectId, Program, Scene, Shape, Surface, SurfaceId, TaskOrigin,
};
use lfoc::collision::{
    check, segment_end_times, Body, ClearanceReport, CollisionError, CollisionWorld, Held,
    Interval, Timeline,
};
use lfoc::expand::{expand, HandSpec, SkillLibrary};
use lfoc::geometry::{pose, Quat, Unit, Vec3};
use lfoc::plan::HandPlan;
use lfoc::robot::target::Target;
use lfoc::span::Span;

use programs::*;

const ROBOTS: [&str; 2] = ["fetch", "nextage"];

fn target(name: &str) -> Target {
    Target::bundled(name).expect("bundled").expect("loads")
}

fn home_overlaps(t: &Target) -> Vec<(String, String, f64)> {
    lfoc::collision::RobotModel::new(t)
        .expect("model")
        .overlapping_pairs(&start(&t.name))
}

/// The start configuration of the simple paths: the arm in front of the body, elbow bent, the
/// hand pointing down (Fetch: the three pitches add to π/2; Nextage: its goInitial pose).
fn start(robot: &str) -> Vec<f64> {
    match robot {
        "fetch" => vec![0.35, 0.0, -0.3, 0.0, 1.2, 0.0, 0.67, 0.0],
        _ => vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
    }
}

fn plan_of(program: &Program) -> HandPlan {
    let skills = SkillLibrary::standard().expect("stdlib skills");
    expand(program, &skills, &HandSpec::with_standard_names(HAND)).expect("expands")
}

// ---------------------------------------------------------------------------------------------
// Simple hand paths: the tool frame moves through offsets from where a comfortable start
// configuration puts it, orientation kept, each pose solved by IK.

/// A path of the tool through `offsets` (world, m) from its pose at `start(robot)`, timed.
fn hand_path(t: &Target, offsets: &[[f64; 3]]) -> lower::Lowered {
    let q0 = start(&t.name);
    let p0 = t.world_from_tool(&q0);
    let mut solver = lfoc::robot::ik::IkSolver::new(&t.chain).expect("chain");
    let mut q = q0.clone();
    let mut waypoints = vec![lfoc::timing::Waypoint { q: q0, stop: true }];
    for o in offsets {
        let mut goal = p0;
        goal.translation.vector += Vec3::new(o[0], o[1], o[2]);
        q = lower::solve(&mut solver, t, &goal, &q);
        waypoints.push(lfoc::timing::Waypoint {
            q: q.clone(),
            stop: false,
        });
    }
    lower::lower_waypoints(waypoints, t)
}

/// The direction along world x the simple paths move in, where each arm has room: Fetch's hand
/// starts far out and moves back toward the robot, Nextage's starts close to its waist and moves
/// away from it.
fn ahead_sign(t: &Target) -> f64 {
    if t.name == "fetch" {
        -1.0
    } else {
        1.0
    }
}

/// The offset `[sign · a, 0, z]`.
fn ahead(t: &Target, a: f64, z: f64) -> [f64; 3] {
    [ahead_sign(t) * a, 0.0, z]
}

/// The tool position at the start of the simple paths (world, m).
fn tool_start(t: &Target) -> Vec3 {
    t.world_from_tool(&start(&t.name)).translation.vector
}

/// One interval over the whole trajectory, holding `held` (object id, `tool_from_object`).
fn whole(
    trajectory: &lfoc::trajectory::Trajectory,
    world: &CollisionWorld,
    held: Option<(usize, lfoc::geometry::Pose)>,
) -> Timeline {
    let mut interval = Interval {
        start: 0.0,
        end: trajectory.duration(),
        segment: 0,
        origin: TaskOrigin {
            index: 0,
            span: Span::new(10, 20),
            line: 3,
        },
        label: "ptg12:through".to_string(),
        state: world.initial_state(),
        held: held.map(|(id, tool_from_object)| Held {
            what: Grasped::Object(ObjectId(id)),
            tool_from_object,
        }),
        allowed: Default::default(),
    };
    if let Some((id, _)) = held {
        interval.allow(Body::Object(ObjectId(id)), Body::hand());
    }
    Timeline {
        intervals: vec![interval],
    }
}

fn collisions(r: Result<ClearanceReport, CollisionError>) -> Vec<lfoc::collision::Collision> {
    match r {
        Err(CollisionError::Collisions(list)) => list,
        other => panic!("expected collisions, got {other:?}"),
    }
}

fn names(c: &lfoc::collision::Collision) -> String {
    format!("{} / {}", c.a, c.b)
}

/// A shelf board 0.12 × 0.4 × 0.02 m whose top is 0.10 m below the tool's start, 0.10 m ahead,
/// and a cup (r 0.03, h 0.08) held with its centre at the tool frame's origin.
fn board_scene(t: &Target) -> Scene {
    let p = tool_start(t);
    Scene {
        objects: vec![object(
            "cup",
            Shape::Cylinder {
                radius: 0.03,
                height: 0.08,
            },
            // Where it stands before it is grasped: well to the side, out of the way.
            [p.x, p.y + 1.0, p.z],
        )],
        fixtures: vec![Fixture {
            name: "shelf_board".to_string(),
            size: Vec3::new(0.12, 0.40, 0.02),
            world_from_fixture: pose(
                Vec3::new(p.x + ahead_sign(t) * 0.10, p.y, p.z - 0.11),
                Quat::identity(),
            ),
        }],
        ..Scene::default()
    }
}

#[test]
fn a_held_cup_carried_over_the_shelf_board_is_clear_and_through_it_collides() {
    for robot in ROBOTS {
        let t = target(robot);
        let world = CollisionWorld::new(&board_scene(&t)).expect("scene");
        let held = Some((0, lfoc::geometry::Pose::identity()));
        let over = hand_path(
            &t,
            &[
                ahead(&t, 0.05, 0.0),
                ahead(&t, 0.10, 0.0),
                ahead(&t, 0.15, 0.0),
            ],
        );
        let report = check(
            &world,
            &t,
            &over.trajectory,
            &whole(&over.trajectory, &world, held),
        )
        .unwrap_or_else(|e| panic!("{robot}: {:?}", e.to_diagnostics()));
        let c = report.minimum().expect("a clearance");
        let d = c.distance.expect("measured");
        assert!(d > 0.0, "{robot}: clearance {d}");
        println!("{robot}: over the board, clearance {d:.4} m ({:?})", c.pair);

        let through = hand_path(
            &t,
            &[
                ahead(&t, 0.0, -0.05),
                ahead(&t, 0.05, -0.09),
                ahead(&t, 0.10, -0.09),
            ],
        );
        let found = collisions(check(
            &world,
            &t,
            &through.trajectory,
            &whole(&through.trajectory, &world, held),
        ));
        let hit = found
            .iter()
            .find(|c| c.b.name == "shelf_board")
            .unwrap_or_else(|| {
                panic!("{robot}: {:?}", found.iter().map(names).collect::<Vec<_>>())
            });
        assert!(hit.depth > lfoc::collision::CONTACT_TOLERANCE);
        assert!(hit.time > 0.0 && hit.time <= through.trajectory.duration());
        let d = hit.to_diagnostic();
        assert_eq!(d.primary_span(), Some(Span::new(10, 20)));
        assert!(
            d.message.contains("fixture \"shelf_board\""),
            "{}",
            d.message
        );
        println!("{robot}: {}", d.message);
    }
}

#[test]
fn the_hand_pushed_into_the_table_collides_with_the_table() {
    for robot in ROBOTS {
        let t = target(robot);
        let p = tool_start(&t);
        let scene = Scene {
            surfaces: vec![Surface {
                name: "table".to_string(),
                normal: Unit::new_normalize(Vec3::z()),
                offset: p.z - 0.12,
            }],
            ..Scene::default()
        };
        let world = CollisionWorld::new(&scene).expect("scene");
        let clear = hand_path(&t, &[[0.0, 0.0, -0.03]]);
        check(
            &world,
            &t,
            &clear.trajectory,
            &whole(&clear.trajectory, &world, None),
        )
        .unwrap_or_else(|e| panic!("{robot}: {:?}", e.to_diagnostics()));
        let down = hand_path(&t, &[[0.0, 0.0, -0.08], [0.0, 0.0, -0.16]]);
        let found = collisions(check(
            &world,
            &t,
            &down.trajectory,
            &whole(&down.trajectory, &world, None),
        ));
        assert!(
            found
                .iter()
                .any(|c| c.a.name == "hand" && c.b.name == "table"),
            "{robot}: {:?}",
            found.iter().map(names).collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_held_box_hits_a_low_wall_the_hand_clears() {
    for robot in ROBOTS {
        let t = target(robot);
        let p = tool_start(&t);
        let scene = Scene {
            objects: vec![object(
                "box",
                Shape::Box {
                    size: Vec3::new(0.04, 0.04, 0.24),
                },
                [p.x, p.y + 1.0, p.z],
            )],
            fixtures: vec![Fixture {
                name: "wall".to_string(),
                size: Vec3::new(0.02, 0.40, 0.10),
                // Top 0.085 m below the tool; the box hangs 0.12 m below it.
                world_from_fixture: pose(
                    Vec3::new(p.x + ahead_sign(&t) * 0.07, p.y, p.z - 0.135),
                    Quat::identity(),
                ),
            }],
            ..Scene::default()
        };
        let world = CollisionWorld::new(&scene).expect("scene");
        let path = hand_path(&t, &[ahead(&t, 0.07, 0.0), ahead(&t, 0.14, 0.0)]);
        let held = Some((0, lfoc::geometry::Pose::identity()));
        let found = collisions(check(
            &world,
            &t,
            &path.trajectory,
            &whole(&path.trajectory, &world, held),
        ));
        let hit = found
            .iter()
            .find(|c| c.a.name == "box" && c.b.name == "wall")
            .unwrap_or_else(|| {
                panic!("{robot}: {:?}", found.iter().map(names).collect::<Vec<_>>())
            });
        assert!(
            hit.depth > lfoc::collision::CONTACT_TOLERANCE,
            "{robot}: depth {}",
            hit.depth
        );
        // Without the box in the hand the same motion is clear.
        check(
            &world,
            &t,
            &path.trajectory,
            &whole(&path.trajectory, &world, None),
        )
        .unwrap_or_else(|e| panic!("{robot}: {:?}", e.to_diagnostics()));
    }
}

#[test]
fn folding_the_fetch_arm_down_into_its_base_is_a_self_collision() {
    let t = target("fetch");
    let world = CollisionWorld::new(&Scene::default()).expect("empty scene");
    // From the start pose, the shoulder pitches the straight arm down past the base.
    let waypoints = vec![
        lfoc::timing::Waypoint {
            q: start("fetch"),
            stop: true,
        },
        lfoc::timing::Waypoint {
            q: vec![0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            stop: true,
        },
    ];
    let path = lower::lower_waypoints(waypoints, &t);
    let found = collisions(check(
        &world,
        &t,
        &path.trajectory,
        &whole(&path.trajectory, &world, None),
    ));
    assert!(
        found
            .iter()
            .all(|c| c.a.body.is_robot() && c.b.body.is_robot()),
        "{:?}",
        found.iter().map(names).collect::<Vec<_>>()
    );
    assert!(
        found
            .iter()
            .any(|c| c.b.name == "base_link" || c.a.name == "base_link"),
        "{:?}",
        found.iter().map(names).collect::<Vec<_>>()
    );
    // Adjacent links and the manifest's disabled pairs are never reported.
    for c in &found {
        assert!(!t.ignores_pair(&c.a.name, &c.b.name), "{}", names(c));
    }
}

#[test]
fn neither_robot_overlaps_itself_at_its_home_pose() {
    // The start configuration is Fetch's ready pose and Nextage's goInitial, where the real
    // robots rest: any overlap there is a defect of the primitive model in robots/.
    for name in ROBOTS {
        let t = target(name);
        assert_eq!(home_overlaps(&t), vec![], "{name}");
    }
}

// ---------------------------------------------------------------------------------------------
// Allowed contacts come from the task semantics.

#[test]
fn the_timeline_of_place_on_plate_allows_what_each_task_means_to_touch() {
    let program = place_on_plate();
    let plan = plan_of(&program);
    let world = CollisionWorld::new(&program.scene).expect("scene");
    let ends: Vec<f64> = (1..=plan.segments.len()).map(|k| k as f64).collect();
    let timeline = Timeline::from_plan(&program, &plan, &ends, &world).expect("timeline");
    let the_box = Body::Object(ObjectId(BOX));
    let table = Body::Surface(SurfaceId(0));
    let plate = Body::Object(ObjectId(PLATE));
    for iv in &timeline.intervals {
        let kind = iv.label.split(':').next().unwrap();
        let held = iv.held.is_some();
        assert_eq!(
            iv.allows(&the_box, &Body::hand()),
            held || kind == "grasp" || kind == "release",
            "{}",
            iv.label
        );
        // The box may touch the table only while it leaves it (ptg11), the plate only while it
        // lands on it (ptg13); never during the carry.
        assert_eq!(iv.allows(&the_box, &table), kind == "ptg11", "{}", iv.label);
        assert_eq!(iv.allows(&the_box, &plate), kind == "ptg13", "{}", iv.label);
        assert!(!iv.allows(&Body::hand(), &table), "{}", iv.label);
        assert_eq!(iv.end - iv.start, 1.0);
    }
    assert!(timeline
        .intervals
        .iter()
        .any(|iv| iv.label.starts_with("ptg12")));
    // Wrong number of end times is an error, not a panic.
    assert!(Timeline::from_plan(&program, &plan, &ends[1..], &world).is_err());
}

#[test]
fn segment_end_times_follow_the_waypoints() {
    // Waypoints 0..=4 belong to segments 0, 0, 1, 1, 3; segment 2 (a posture change at a rest)
    // has none of its own and ends where segment 1 did.
    let ends = segment_end_times(4, &[0, 0, 1, 1, 3], &[0.0, 1.0, 2.0, 3.0, 5.0]);
    assert_eq!(ends, vec![1.0, 3.0, 3.0, 5.0]);
}

// ---------------------------------------------------------------------------------------------
// Bad input: diagnostics that name the element, never a panic or a silent skip.

fn robot_error(t: &Target) -> lfoc::collision::RobotShapeError {
    lfoc::collision::RobotModel::new(t).expect_err("rejected")
}

fn first_link_with_geometry(t: &Target) -> usize {
    t.bodies
        .iter()
        .position(|b| !b.collisions.is_empty())
        .unwrap()
}

#[test]
fn a_degenerate_or_non_finite_robot_shape_names_its_link_and_element() {
    use lfoc::robot::Shape as RobotShape;
    for (shape, expect) in [
        (
            RobotShape::Box {
                size: [0.1, 0.0, 0.1],
            },
            "box size y is 0 m; it must be positive",
        ),
        (
            RobotShape::Cylinder {
                radius: f64::NAN,
                length: 0.2,
            },
            "cylinder radius is NaN, not a finite number",
        ),
        (
            RobotShape::Sphere {
                radius: f64::INFINITY,
            },
            "sphere radius is inf, not a finite number",
        ),
    ] {
        let mut t = Target::bundled("fetch").unwrap().unwrap();
        let k = first_link_with_geometry(&t);
        t.bodies[k].collisions[0].shape = shape;
        let link = t.bodies[k].link.clone();
        let e = robot_error(&t);
        assert_eq!(e.link, link);
        assert_eq!(e.index, 0);
        let text = e.to_string();
        assert!(text.contains(expect), "{text}");
        assert!(text.contains(&format!("link \"{link}\"")), "{text}");
        let d = &CollisionError::Robot(e).to_diagnostics()[0];
        assert_eq!(d.code, "lfoc::collision::robot-shape");
    }
}

#[test]
fn a_missing_mesh_is_a_diagnostic_naming_the_link() {
    let mut t = Target::bundled("nextage").unwrap().unwrap();
    let k = first_link_with_geometry(&t);
    t.bodies[k].collisions.push(lfoc::robot::Collision {
        body_from_shape: lfoc::geometry::Pose::identity(),
        shape: lfoc::robot::Shape::Mesh {
            uri: "package://nextage_description/meshes/WAIST_Link_mesh.dae".to_string(),
            path: None,
            scale: [1.0; 3],
        },
    });
    let e = robot_error(&t);
    assert_eq!(e.link, t.bodies[k].link);
    assert_eq!(e.index, t.bodies[k].collisions.len() - 1);
    assert!(
        e.to_string()
            .contains("WAIST_Link_mesh.dae\" did not resolve"),
        "{e}"
    );
    // Through the one-line entry point too.
    let world = CollisionWorld::new(&Scene::default()).unwrap();
    let path = lower::lower_waypoints(
        vec![lfoc::timing::Waypoint {
            q: start("nextage"),
            stop: true,
        }],
        &t,
    );
    let r = check(
        &world,
        &t,
        &path.trajectory,
        &whole(&path.trajectory, &world, None),
    );
    assert!(matches!(r, Err(CollisionError::Robot(_))), "{r:?}");
}

#[test]
fn a_non_finite_or_degenerate_scene_shape_names_the_object_or_fixture() {
    let mut scene = place_on_plate().scene;
    scene.objects[BOX].shape = Shape::Box {
        size: Vec3::new(0.06, f64::NAN, 0.10),
    };
    scene.fixtures.push(Fixture {
        name: "crate".to_string(),
        size: Vec3::new(0.3, -0.1, 0.3),
        world_from_fixture: pose(Vec3::new(1.0, 1.0, 0.15), Quat::identity()),
    });
    let errors = CollisionWorld::new(&scene).expect_err("rejected");
    let texts: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
    assert_eq!(texts.len(), 2, "{texts:?}");
    assert!(
        texts[0].contains("object \"box\"") && texts[0].contains("box size y is NaN"),
        "{texts:?}"
    );
    assert!(
        texts[1].contains("fixture \"crate\"") && texts[1].contains("size y is -0.1 m"),
        "{texts:?}"
    );
}

#[test]
fn an_object_inside_a_fixture_at_the_start_is_a_scene_error() {
    let mut scene = place_on_plate().scene;
    // A crate over the box's place: the box is 4 cm inside it.
    scene.fixtures.push(Fixture {
        name: "crate".to_string(),
        size: Vec3::new(0.3, 0.3, 0.3),
        world_from_fixture: pose(Vec3::new(0.0, -0.23, 0.15), Quat::identity()),
    });
    let errors = CollisionWorld::new(&scene).expect_err("rejected");
    assert_eq!(errors.len(), 1, "{errors:?}");
    let d = lfoc::collision::scene_diagnostic(&errors[0]);
    assert_eq!(d.code, "lfoc::collision::scene");
    assert!(
        d.message
            .contains("object \"box\" already intersects fixture \"crate\""),
        "{}",
        d.message
    );
    assert!(d.message.contains("penetration 0.0400 m"), "{}", d.message);
    // Resting on the table and the plate lying on it are not intersections.
    assert!(CollisionWorld::new(&place_on_plate().scene).is_ok());
}

#[test]
fn a_thin_sheet_crossed_at_speed_is_not_missed_between_checks() {
    // A held card (2 mm thick) crosses a 2 mm sheet: they overlap only over a few millimetres
    // of travel, which a fixed sampling grid can step over; conservative advancement cannot.
    for robot in ROBOTS {
        let t = target(robot);
        let p = tool_start(&t);
        let scene = Scene {
            objects: vec![object(
                "card",
                Shape::Box {
                    size: Vec3::new(0.002, 0.10, 0.10),
                },
                [p.x, p.y + 1.0, p.z],
            )],
            fixtures: vec![Fixture {
                name: "sheet".to_string(),
                size: Vec3::new(0.002, 0.40, 0.30),
                world_from_fixture: pose(
                    Vec3::new(p.x + ahead_sign(&t) * 0.07, p.y, p.z - 0.05),
                    Quat::identity(),
                ),
            }],
            ..Scene::default()
        };
        let world = CollisionWorld::new(&scene).expect("scene");
        let path = hand_path(&t, &[ahead(&t, 0.07, 0.0), ahead(&t, 0.14, 0.0)]);
        let held = Some((0, lfoc::geometry::Pose::identity()));
        let found = collisions(check(
            &world,
            &t,
            &path.trajectory,
            &whole(&path.trajectory, &world, held),
        ));
        assert!(
            found.iter().any(|c| c.b.name == "sheet"),
            "{robot}: {:?}",
            found.iter().map(names).collect::<Vec<_>>()
        );
    }
}
