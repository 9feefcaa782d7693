//! Benchmark of the collision check on a demo-sized pick-carry-place on each bundled robot.
//!
//! `cargo run --release --example bench_collision`
//!
//! The demo, relative to where each arm's start configuration puts the tool (hand pointing
//! down): approach 6 cm down to a 16 cm cup standing on a table, lift it 8 cm, carry it 14 cm over a
//! low bar standing on the table, set it down, let go and depart 6 cm up. Five intervals with
//! the allowed contacts a timeline derives from such a plan (the hand with the cup it touches or
//! holds, the cup with the table it leaves and lands on). The joint path is cut into ≤ 2 cm
//! pieces solved by IK and timed by `timing::parameterise`, like lowering does. Prints the
//! median check time over many runs, with the trajectory's duration, the number of distance
//! queries and the smallest clearance.

use std::time::Instant;

use lfoc::checked::{
    Fixture, Grasped, Object, ObjectId, Scene, Shape, Support, Surface, SurfaceId, TaskOrigin,
};
use lfoc::collision::{check_model, Body, CollisionWorld, Held, Interval, RobotModel, Timeline};
use lfoc::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc::robot::ik::{IkRequest, IkSolver};
use lfoc::robot::target::Target;
use lfoc::span::Span;
use lfoc::timing::{parameterise, JointLimits, Waypoint};

const RUNS: usize = 201;

fn start(robot: &str) -> Vec<f64> {
    match robot {
        "fetch" => vec![0.35, 0.0, -0.3, 0.0, 1.2, 0.0, 0.67, 0.0],
        _ => vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
    }
}

/// The legs of the demo: tool offsets from the start (m), and whether the cup is held.
const LEGS: [([f64; 3], bool); 5] = [
    ([0.0, 0.0, -0.06], false), // approach
    ([0.0, 0.0, 0.02], true),   // lift
    ([0.14, 0.0, 0.02], true),  // carry over the bar
    ([0.14, 0.0, -0.06], true), // set down
    ([0.14, 0.0, 0.0], false),  // release and depart
];

fn main() {
    for robot in ["fetch", "nextage"] {
        let t = Target::bundled(robot).expect("bundled").expect("loads");
        let sign = if robot == "fetch" { -1.0 } else { 1.0 };
        let q0 = start(robot);
        let p0 = t.world_from_tool(&q0);
        let p = p0.translation.vector;
        let offset = |o: [f64; 3]| Vec3::new(sign * o[0], o[1], o[2]);
        let cup_at = |o: [f64; 3]| pose(p + offset(o), Quat::identity());
        let scene = Scene {
            surfaces: vec![Surface {
                name: "table".to_string(),
                normal: Unit::new_normalize(Vec3::z()),
                offset: p.z - 0.14,
            }],
            objects: vec![Object {
                name: "cup".to_string(),
                shape: Shape::Cylinder {
                    radius: 0.03,
                    height: 0.16,
                },
                world_from_object: cup_at(LEGS[0].0),
                support: Some(Support::Surface(SurfaceId(0))),
                upright: Unit::new_normalize(Vec3::z()),
            }],
            fixtures: vec![Fixture {
                name: "bar".to_string(),
                size: Vec3::new(0.02, 0.40, 0.04),
                world_from_fixture: pose(p + offset([0.07, 0.0, -0.12]), Quat::identity()),
            }],
            ..Scene::default()
        };
        let world = CollisionWorld::new(&scene).expect("scene");

        // Joint path: every leg cut into ≤ 2 cm pieces, solved by IK from the previous solution.
        let mut solver = IkSolver::new(&t.chain).expect("chain");
        let mut q = q0.clone();
        let mut waypoints = vec![Waypoint { q: q0, stop: true }];
        let mut leg_end = Vec::new();
        let mut from = Vec3::zeros();
        for (o, _) in LEGS {
            let to = offset(o);
            let n = (((to - from).norm() / 0.02).ceil() as usize).max(1);
            for k in 1..=n {
                let mut goal: Pose = p0;
                goal.translation.vector += from + (to - from) * (k as f64 / n as f64);
                let base_from_tip =
                    t.world_from_base().inverse() * goal * t.tip_from_tool().inverse();
                q = solver
                    .solve(&IkRequest::new(base_from_tip, &q))
                    .unwrap_or_else(|e| panic!("{robot}: IK: {e}"))
                    .q;
                waypoints.push(Waypoint {
                    q: q.clone(),
                    stop: k == n,
                });
            }
            leg_end.push(waypoints.len() - 1);
            from = to;
        }
        let limits: Vec<JointLimits> = t
            .joint_names()
            .iter()
            .enumerate()
            .map(|(j, name)| JointLimits {
                name: name.to_string(),
                velocity: t.velocity_limits()[j],
                acceleration: t.acceleration_limits()[j],
            })
            .collect();
        let trajectory = parameterise(&waypoints, &limits).expect("timed");
        let times = trajectory.waypoint_times();

        // The timeline, as `Timeline::from_plan` derives it for such a plan.
        let cup = Body::Object(ObjectId(0));
        let table = Body::Surface(SurfaceId(0));
        let mut intervals = Vec::new();
        let mut start_time = 0.0;
        for (i, (_, held)) in LEGS.iter().enumerate() {
            let end = times[leg_end[i]];
            let mut state = world.initial_state();
            if i == LEGS.len() - 1 {
                state.objects[0] = cup_at(LEGS[3].0);
            }
            let mut iv = Interval {
                start: start_time,
                end,
                segment: i,
                origin: TaskOrigin {
                    index: i,
                    span: Span::new(0, 1),
                    line: i + 1,
                },
                label: format!("leg{i}"),
                state,
                held: held.then(|| Held {
                    what: Grasped::Object(ObjectId(0)),
                    tool_from_object: Pose::identity(),
                }),
                allowed: Default::default(),
            };
            iv.allow(cup.clone(), Body::hand());
            if i == 1 || i == 3 {
                iv.allow(cup.clone(), table.clone());
            }
            intervals.push(iv);
            start_time = end;
        }
        let timeline = Timeline { intervals };

        let model = RobotModel::new(&t).expect("robot model");
        let report = check_model(&world, &model, &trajectory, &timeline);
        let mut samples = Vec::with_capacity(RUNS);
        for _ in 0..RUNS {
            let begin = Instant::now();
            let r = check_model(&world, &model, &trajectory, &timeline);
            samples.push(begin.elapsed().as_secs_f64());
            std::hint::black_box(r).ok();
        }
        samples.sort_by(f64::total_cmp);
        let median = samples[RUNS / 2];
        let (queries, clearance) = match &report {
            Ok(r) => {
                let c = r.minimum().expect("a clearance");
                (
                    r.queries,
                    format!(
                        "min clearance {:.4} m ({} / {})",
                        c.distance.unwrap(),
                        c.pair.as_ref().unwrap().0,
                        c.pair.as_ref().unwrap().1
                    ),
                )
            }
            Err(e) => (0, format!("NOT CLEAR: {:?}", e.to_diagnostics())),
        };
        println!(
            "{robot:8} {} waypoints, {:.2} s trajectory, {} robot elements: check median {:.3} ms \
             (p90 {:.3} ms) over {RUNS} runs, {queries} pair queries; {clearance}",
            waypoints.len(),
            trajectory.duration(),
            model.elements.len(),
            median * 1e3,
            samples[RUNS * 9 / 10] * 1e3,
        );
    }
}
