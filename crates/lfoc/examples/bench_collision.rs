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
//! median check time over many runs and the CPU time per run (this thread's, from
//! `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, so that a figure on a shared machine is still the work done),
//! with the trajectory's duration, the number of distance queries and the smallest clearance;
//! then the same for the exhaustive reference check (`collision::check_exhaustive`: every joint
//! at its limit in every interval, what `check_model` did before its per-interval bounds).
//!
//! Three variants per robot: `arm` is the trajectory of the arm's joints alone (the fingers stay
//! open) with the tool at the cup's centre, the hand deep in the cup (the demo as it was first
//! measured); `surface` the same with the grasp backed off until the open hand is on the cup's
//! surface, as `lfoc compile` grasps since issue 20 item 2 (`RobotModel::standoff`); `fingers`
//! adds the hand's finger joints, as `lfoc compile` checks it: the hand closes on the cup until
//! the fingers touch it (`RobotModel::close_on`) before the lift and opens after setting it
//! down, with the arm still (two more intervals, the hand touching the cup).

#[path = "common/cpu.rs"]
mod cpu;

use std::time::Instant;

use lfoc::checked::{
    Fixture, Grasped, Object, ObjectId, Scene, Shape, Support, Surface, SurfaceId, TaskOrigin,
};
use lfoc::collision::check_exhaustive;
use lfoc::collision::{check_model, Body, CollisionWorld, Held, Interval, RobotModel, Timeline};
use lfoc::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc::robot::hand::GraspType;
use lfoc::robot::ik::{IkRequest, IkSolver};
use lfoc::robot::target::Target;
use lfoc::span::Span;
use lfoc::timing::{parameterise, JointLimits, Waypoint};

const RUNS: usize = 201;
/// Runs of the (slower) exhaustive reference.
const REFERENCE_RUNS: usize = 21;

type Checked = Result<lfoc::collision::ClearanceReport, lfoc::collision::CollisionError>;

fn start(robot: &str) -> Vec<f64> {
    match robot {
        "fetch" => vec![0.35, 0.0, -0.3, 0.0, 1.2, 0.0, 0.67, 0.0],
        _ => vec![-0.010472, 0.0, -1.74533, 0.26529, 0.164061, 0.055851],
    }
}

/// The legs of the demo: tool offsets from the start (m), whether the cup is held, and whether
/// the fingers are closed at the leg's end; the two legs with `Some` are the closing and the
/// opening of the `fingers` variant (the arm still), left out of the `arm` variant.
const LEGS: [([f64; 3], bool, Option<bool>); 7] = [
    ([0.0, 0.0, -0.06], false, None),         // approach
    ([0.0, 0.0, -0.06], false, Some(true)),   // close on the cup
    ([0.0, 0.0, 0.02], true, None),           // lift
    ([0.14, 0.0, 0.02], true, None),          // carry over the bar
    ([0.14, 0.0, -0.06], true, None),         // set down
    ([0.14, 0.0, -0.06], false, Some(false)), // open
    ([0.14, 0.0, 0.0], false, None),          // depart
];

/// This thread's CPU time (s, [`cpu::thread_cpu_ns`]); `None` where the clock is missing.
fn cpu_seconds() -> Option<f64> {
    cpu::thread_cpu_ns().map(|ns| ns as f64 * 1e-9)
}

fn main() {
    for (robot, fingers, on_surface) in [
        ("fetch", false, false),
        ("nextage", false, false),
        ("fetch", false, true),
        ("nextage", false, true),
        ("fetch", true, true),
        ("nextage", true, true),
    ] {
        let legs: Vec<([f64; 3], bool, bool)> = {
            let mut closed = false;
            LEGS.iter()
                .filter(|l| fingers || l.2.is_none())
                .map(|&(o, held, close)| {
                    closed = close.unwrap_or(closed);
                    (o, held, closed)
                })
                .collect()
        };
        let t = Target::bundled(robot).expect("bundled").expect("loads");
        let sign = if robot == "fetch" { -1.0 } else { 1.0 };
        let q0 = start(robot);
        let p0 = t.world_from_tool(&q0);
        let p = p0.translation.vector;
        let offset = |o: [f64; 3]| Vec3::new(sign * o[0], o[1], o[2]);
        // With the fingers closing, the hand holds the cup 3 cm above its centre (the cup, the
        // table and the bar that much lower), so that the curled fingertips stay above the table.
        // `on_surface`: as `lfoc compile` grasps (issue 20, item 2), the grasp backed off until
        // the open hand is on the cup's surface (`RobotModel::standoff`; here the cup, the table
        // and the bar move that far along the approach instead) and the fingers closed until
        // they touch it (`RobotModel::close_on`), not the hand sunk into the cup at its centre.
        let model = RobotModel::new(&t).expect("robot model");
        let grasp_at = pose(p + offset(LEGS[0].0), p0.rotation);
        let cup_shape = Shape::Cylinder {
            radius: 0.03,
            height: 0.16,
        };
        let cup_element = lfoc::collision::Element::from_object(&cup_shape).expect("cup");
        let approach = p0.rotation * Vec3::z();
        let mut shift = -Vec3::z() * if fingers { 0.03 } else { 0.0 };
        if on_surface {
            let cup = pose(p + offset(LEGS[0].0) + shift, Quat::identity());
            shift += approach * model.standoff(&grasp_at, &[(cup, &cup_element)]);
        }
        let closed_posture = {
            let cup = pose(p + offset(LEGS[0].0) + shift, Quat::identity());
            let (open, power) = (
                t.hand.open_posture(),
                t.hand.grasp_posture(GraspType::Passive),
            );
            let world_from_last = grasp_at * model.last_from_tool.inverse();
            if on_surface {
                model.close_on(&world_from_last, open, power, &[(cup, &cup_element)])
            } else {
                power.to_vec()
            }
        };
        let cup_at = |o: [f64; 3]| pose(p + offset(o) + shift, Quat::identity());
        let scene = Scene {
            surfaces: vec![Surface {
                name: "table".to_string(),
                normal: Unit::new_normalize(Vec3::z()),
                offset: p.z - 0.14 + shift.z,
            }],
            objects: vec![Object {
                name: "cup".to_string(),
                shape: cup_shape,
                world_from_object: cup_at(LEGS[0].0),
                support: Some(Support::Surface(SurfaceId(0))),
                upright: Unit::new_normalize(Vec3::z()),
            }],
            fixtures: vec![Fixture {
                name: "bar".to_string(),
                size: Vec3::new(0.02, 0.40, 0.04),
                world_from_fixture: pose(p + offset([0.07, 0.0, -0.12]) + shift, Quat::identity()),
            }],
            ..Scene::default()
        };
        let world = CollisionWorld::new(&scene).expect("scene");

        // Joint path: every leg cut into ≤ 2 cm pieces, solved by IK from the previous solution.
        let mut solver = IkSolver::new(&t.chain).expect("chain");
        let mut q = q0.clone();
        let hand = &t.hand;
        let posture = |closed: bool| -> Vec<f64> {
            if !fingers {
                vec![]
            } else if closed {
                closed_posture.clone()
            } else {
                hand.open_posture().to_vec()
            }
        };
        let with = |q: &[f64], closed: bool| [q, &posture(closed)[..]].concat();
        let mut waypoints = vec![Waypoint {
            q: with(&q0, false),
            stop: true,
        }];
        let mut leg_end = Vec::new();
        let mut from = Vec3::zeros();
        for &(o, _, closed) in &legs {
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
                    q: with(&q, closed),
                    stop: k == n,
                });
            }
            leg_end.push(waypoints.len() - 1);
            from = to;
        }
        let mut limits: Vec<JointLimits> = t
            .joint_names()
            .iter()
            .enumerate()
            .map(|(j, name)| JointLimits {
                name: name.to_string(),
                velocity: t.velocity_limits()[j],
                acceleration: t.acceleration_limits()[j],
            })
            .collect();
        if fingers {
            limits = lfoc::lower::pipeline::joint_limits(&t);
        }
        let trajectory = parameterise(&waypoints, &limits).expect("timed");
        let times = trajectory.waypoint_times();

        // The timeline, as `Timeline::from_plan` derives it for such a plan.
        let cup = Body::Object(ObjectId(0));
        let table = Body::Surface(SurfaceId(0));
        let mut intervals = Vec::new();
        let mut start_time = 0.0;
        let set_down = legs.len() - 1 - usize::from(fingers);
        for (i, (_, held, _)) in legs.iter().enumerate() {
            let end = times[leg_end[i]];
            let mut state = world.initial_state();
            if i > set_down {
                state.objects[0] = cup_at(legs[set_down].0);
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
                    tool_from_object: pose(p0.rotation.inverse() * shift, Quat::identity()),
                }),
                allowed: Default::default(),
            };
            iv.allow(cup.clone(), Body::hand());
            let lifting = i == usize::from(fingers) + 1;
            if lifting || i == set_down {
                iv.allow(cup.clone(), table.clone());
            }
            intervals.push(iv);
            start_time = end;
        }
        let timeline = Timeline { intervals };

        let variant = match (fingers, on_surface) {
            (true, _) => "fingers",
            (false, true) => "surface",
            (false, false) => "arm",
        };
        let line = |name: &str, runs: usize, check: &dyn Fn() -> Checked| {
            let report = check();
            let mut samples = Vec::with_capacity(runs);
            let cpu0 = cpu_seconds();
            for _ in 0..runs {
                let begin = Instant::now();
                let r = check();
                samples.push(begin.elapsed().as_secs_f64());
                std::hint::black_box(r).ok();
            }
            let cpu = cpu_seconds().zip(cpu0).map(|(b, a)| (b - a) / runs as f64);
            samples.sort_by(f64::total_cmp);
            let median = samples[runs / 2];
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
                "{robot:8} {variant:7} {name:10} {} waypoints, {:.2} s trajectory, {} robot elements: \
                 median {:.3} ms (p90 {:.3} ms), CPU {} per run over {runs} runs, {queries} pair \
                 queries; {clearance}",
                waypoints.len(),
                trajectory.duration(),
                model.elements.len(),
                median * 1e3,
                samples[runs * 9 / 10] * 1e3,
                cpu.map_or("-".to_string(), |c| format!("{:.3} ms", c * 1e3)),
            );
        };
        line("check", RUNS, &|| {
            check_model(&world, &model, &trajectory, &timeline)
        });
        line("exhaustive", REFERENCE_RUNS, &|| {
            check_exhaustive(&world, &model, &trajectory, &timeline)
        });
    }
}
