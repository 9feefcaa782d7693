//! The joint-space planner (`lower::planner`): toy 2-D spaces with walls, where the answer can be
//! checked by hand, and the collision world of the bundled robots through
//! `collision::ConfigurationSpace`, where a straight joint-space motion between two
//! collision-free configurations sweeps the arm through the robot's own body or the table and
//! the planned one does not (re-checked densely and by the collision check over time).

use lfoc::checked::{Scene, Surface, TaskOrigin};
use lfoc::collision::{
    self, CollisionError, CollisionWorld, ConfigurationSpace, Interval, RobotModel, Timeline,
};
use lfoc::geometry::{Unit, Vec3};
use lfoc::lower::planner::{
    self, motion_valid_by_clearance, plan, ConfigSpace, Conflict, Invalid, Options, Path, PlanError,
};
use lfoc::rng::SplitMix64;
use lfoc::robot::target::Target;
use lfoc::span::Span;
use lfoc::timing::{parameterise, Waypoint};

// ---------------------------------------------------------------------------------------------
// Toy spaces: the unit square with axis-aligned rectangular walls.

struct Walls {
    bounds: Vec<(f64, f64)>,
    /// `[x0, y0, x1, y1]`
    walls: Vec<[f64; 4]>,
}

impl Walls {
    fn new(walls: &[[f64; 4]]) -> Walls {
        Walls {
            bounds: vec![(0.0, 1.0), (0.0, 1.0)],
            walls: walls.to_vec(),
        }
    }

    /// Signed distance of point `q` to wall `w`: negative inside.
    fn signed(q: &[f64], w: &[f64; 4]) -> f64 {
        let dx = (w[0] - q[0]).max(q[0] - w[2]);
        let dy = (w[1] - q[1]).max(q[1] - w[3]);
        if dx <= 0.0 && dy <= 0.0 {
            dx.max(dy)
        } else {
            dx.max(0.0).hypot(dy.max(0.0))
        }
    }

    /// Exact Euclidean clearance: moving the point by `r` changes it by at most `r` (L = 1).
    fn clearance(&self, q: &[f64]) -> f64 {
        self.walls
            .iter()
            .map(|w| Walls::signed(q, w))
            .fold(f64::INFINITY, f64::min)
    }
}

impl ConfigSpace for Walls {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }
    fn valid(&self, q: &[f64]) -> bool {
        self.clearance(q) > 0.0
    }
    fn motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        motion_valid_by_clearance(a, b, 0.0, 1.0, |q| self.clearance(q))
    }
    fn conflict(&self, q: &[f64]) -> Option<Conflict> {
        let (k, d) = self
            .walls
            .iter()
            .map(|w| Walls::signed(q, w))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (d <= 0.0).then(|| Conflict {
            a: "the point".to_string(),
            b: format!("wall {k}"),
            depth: -d,
        })
    }
}

/// A wall from the floor up to y = 0.8 between the start and the goal.
fn one_wall() -> Walls {
    Walls::new(&[[0.45, 0.0, 0.55, 0.8]])
}

/// Two walls leaving a zig-zag: over the first, under the second.
fn zig_zag() -> Walls {
    Walls::new(&[[0.3, 0.0, 0.36, 0.85], [0.64, 0.15, 0.7, 1.0]])
}

/// Every edge of `path`, sampled every `resolution` along its length, is valid.
fn densely_valid<S: ConfigSpace + ?Sized>(space: &S, path: &Path, resolution: f64) -> bool {
    path.waypoints.windows(2).all(|w| {
        let n = (planner::distance(&w[0], &w[1]) / resolution)
            .ceil()
            .max(1.0) as usize;
        (0..=n).all(|k| space.valid(&planner::lerp(&w[0], &w[1], k as f64 / n as f64)))
    })
}

fn bits(path: &Path) -> Vec<u64> {
    path.waypoints
        .iter()
        .flatten()
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn a_wall_blocks_the_straight_line_and_rrt_connect_goes_around_it() {
    for (name, space, start, goal) in [
        ("one wall", one_wall(), [0.2, 0.2], [0.8, 0.2]),
        ("zig-zag", zig_zag(), [0.1, 0.1], [0.9, 0.9]),
    ] {
        assert!(
            !space.motion_valid(&start, &goal),
            "{name}: the straight line is blocked"
        );
        let path = plan(&space, &start, &goal, &Options::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!path.straight && path.samples > 0, "{name}: {path:?}");
        assert_eq!(path.waypoints.first().unwrap(), &start.to_vec(), "{name}");
        assert_eq!(path.waypoints.last().unwrap(), &goal.to_vec(), "{name}");
        assert!(path.waypoints.len() >= 3, "{name}: a detour has a corner");
        assert!(densely_valid(&space, &path, 1e-4), "{name}: {path:?}");
        // Going around costs more than the straight line, but shortcutting keeps it within
        // reach of the shortest detour (one wall: over its top, ≈ 1.55).
        let straight = planner::distance(&start, &goal);
        assert!(path.length() > straight, "{name}");
        assert!(
            path.length() < 3.0 * straight + 1.0,
            "{name}: {}",
            path.length()
        );
        println!(
            "{name}: {} waypoints, length {:.3}, {} samples, {} nodes",
            path.waypoints.len(),
            path.length(),
            path.samples,
            path.nodes
        );
    }
}

#[test]
fn a_free_straight_line_is_returned_as_it_is() {
    let space = one_wall();
    let path = plan(&space, &[0.1, 0.9], &[0.9, 0.9], &Options::default()).expect("plans");
    assert!(path.straight);
    assert_eq!(path.waypoints, vec![vec![0.1, 0.9], vec![0.9, 0.9]]);
    assert_eq!((path.samples, path.nodes), (0, 0));
}

#[test]
fn the_same_seed_gives_the_same_path_bit_for_bit() {
    let space = zig_zag();
    let options = Options::default();
    let first = plan(&space, &[0.1, 0.1], &[0.9, 0.9], &options).expect("plans");
    for _ in 0..3 {
        let again = plan(&space, &[0.1, 0.1], &[0.9, 0.9], &options).expect("plans");
        assert_eq!(bits(&first), bits(&again));
        assert_eq!((first.samples, first.nodes), (again.samples, again.nodes));
    }
    // The seed is what the path depends on: another seed draws other samples.
    let other = Options {
        seed: options.seed ^ 1,
        ..options
    };
    let second = plan(&space, &[0.1, 0.1], &[0.9, 0.9], &other).expect("plans");
    assert!(densely_valid(&space, &second, 1e-4));
    assert_ne!(bits(&first), bits(&second));
}

#[test]
fn invalid_ends_are_rejected_with_what_is_wrong() {
    let space = one_wall();
    let options = Options::default();
    match plan(&space, &[0.5, 0.5], &[0.8, 0.2], &options) {
        Err(e @ PlanError::StartInvalid(Invalid::Collides(_))) => {
            let PlanError::StartInvalid(Invalid::Collides(c)) = &e else {
                unreachable!()
            };
            assert_eq!(c.b, "wall 0");
            assert!((c.depth - 0.05).abs() < 1e-12, "{c:?}");
            assert_eq!(
                e.to_string(),
                "the start configuration is invalid: the point overlaps wall 0 by 0.0500 m"
            );
        }
        other => panic!("{other:?}"),
    }
    match plan(&space, &[0.2, 0.2], &[0.8, 1.5], &options) {
        Err(PlanError::GoalInvalid(Invalid::OutOfBounds {
            joint,
            value,
            lower,
            upper,
        })) => assert_eq!((joint, value, lower, upper), (1, 1.5, 0.0, 1.0)),
        other => panic!("{other:?}"),
    }
    match plan(&space, &[0.2, 0.2, 0.0], &[0.8, 0.2], &options) {
        Err(PlanError::StartInvalid(Invalid::Dimension { expected, found })) => {
            assert_eq!((expected, found), (2, 3))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_goal_walled_in_gives_no_path_within_the_budget() {
    // The goal sits in a closed room.
    let space = Walls::new(&[
        [0.6, 0.6, 0.9, 0.62],
        [0.6, 0.88, 0.9, 0.9],
        [0.6, 0.6, 0.62, 0.9],
        [0.88, 0.6, 0.9, 0.9],
    ]);
    let options = Options {
        samples: 300,
        ..Options::default()
    };
    match plan(&space, &[0.1, 0.1], &[0.75, 0.75], &options) {
        Err(e @ PlanError::NoPath { .. }) => {
            let PlanError::NoPath {
                samples,
                start_nodes,
                goal_nodes,
                gap,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(samples, 300);
            assert!(start_nodes > 1 && goal_nodes >= 1);
            // The trees are separated by a wall 0.02 thick at least.
            assert!(gap >= 0.02, "{gap}");
            println!("{e}");
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// The bundled robots at a table (z = 0, the manifests' world frame), nothing held.

fn target(name: &str) -> Target {
    Target::bundled(name).expect("bundled").expect("loads")
}

fn table_scene() -> Scene {
    Scene {
        surfaces: vec![Surface {
            name: "table".to_string(),
            normal: Unit::new_normalize(Vec3::z()),
            offset: 0.0,
        }],
        ..Scene::default()
    }
}

/// A transit: the scene as it starts, nothing held, no contact allowed.
fn transit(world: &CollisionWorld, end: f64) -> Interval {
    Interval {
        start: 0.0,
        end,
        segment: 0,
        origin: TaskOrigin {
            index: 0,
            span: Span::new(0, 5),
            line: 1,
        },
        label: "grasp:transit".to_string(),
        state: world.initial_state(),
        held: None,
        allowed: Default::default(),
    }
}

/// The robot's own stationary body (what the arm must not sweep through).
fn own_body(robot: &str) -> &'static [&'static str] {
    match robot {
        "fetch" => &["base_link", "torso_fixed_link", "torso_lift_link"],
        _ => &["WAIST", "CHEST_JOINT0_Link"],
    }
}

/// The deepest overlap on the segment `a → b`, sampled every 5 mm of joint-space motion.
fn deepest_conflict(space: &ConfigurationSpace, a: &[f64], b: &[f64]) -> Option<Conflict> {
    let n = (planner::distance(a, b) / 0.005).ceil() as usize;
    (0..=n)
        .filter_map(|k| space.conflict(&planner::lerp(a, b, k as f64 / n as f64)))
        .max_by(|x, y| x.depth.total_cmp(&y.depth))
}

/// Seeded uniform samples (continuous joints within ±3.2 rad) that are collision-free with the
/// tool above the table top and at least 0.3 m in front of the robot's base.
fn valid_samples<'s>(
    t: &'s Target,
    space: &'s ConfigurationSpace,
) -> impl Iterator<Item = Vec<f64>> + 's {
    let mut rng = SplitMix64::new(0x5eed);
    let base = t.world_from_base().translation.vector;
    std::iter::repeat_with(move || {
        space
            .bounds()
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo.max(-3.2), hi.min(3.2)))
            .collect::<Vec<f64>>()
    })
    .take(200_000)
    .filter(move |q| {
        let tool = t.world_from_tool(q).translation.vector;
        tool.z >= 0.05 && tool.x >= base.x + 0.3 && space.valid(q)
    })
}

/// Two such configurations (consecutive samples) whose straight joint-space line sweeps the arm
/// at least 3 cm deep into one of the bodies `through`.
fn blocked_pair(
    t: &Target,
    space: &ConfigurationSpace,
    through: &[&str],
) -> (Vec<f64>, Vec<f64>, Conflict) {
    let mine = |c: &Conflict| {
        let named = |n: &str| c.a.contains(n) || c.b.contains(n);
        through.iter().any(|l| named(&format!("\"{l}\"")))
    };
    let mut previous: Option<Vec<f64>> = None;
    for q in valid_samples(t, space) {
        if let Some(p) = previous.take() {
            if let Some(c) = (!space.motion_valid(&p, &q))
                .then(|| deepest_conflict(space, &p, &q))
                .flatten()
            {
                if c.depth >= 0.03 && mine(&c) {
                    return (p, q, c);
                }
            }
        }
        previous = Some(q);
    }
    panic!(
        "{}: no pair blocked by {through:?} in 200,000 samples",
        t.name
    )
}

/// The path timed with a stop at every waypoint, so the motion is exactly the polyline.
fn timed(t: &Target, waypoints: &[Vec<f64>]) -> lfoc::trajectory::Trajectory {
    let mut limits = lfoc::lower::pipeline::joint_limits(t);
    limits.truncate(t.dof());
    let waypoints: Vec<Waypoint> = waypoints
        .iter()
        .map(|q| Waypoint {
            q: q.clone(),
            stop: true,
        })
        .collect();
    parameterise(&waypoints, &limits).expect("times")
}

#[test]
fn a_transit_through_the_robots_own_body_or_the_table_is_planned_around_it() {
    for robot in ["nextage", "fetch"] {
        let t = target(robot);
        let model = RobotModel::new(&t).expect("model");
        let world = CollisionWorld::new(&table_scene()).expect("scene");
        let moment = transit(&world, 1.0);
        let space = ConfigurationSpace::new(&world, &t, &model, &moment).expect("space");
        for through in [own_body(robot), &["table"]] {
            let (a, b, why) = blocked_pair(&t, &space, through);
            println!("{robot}: straight line blocked: {why}");
            assert!(!space.motion_valid(&a, &b), "{robot}");

            // The collision check over time agrees: the straight motion collides.
            let straight = timed(&t, &[a.clone(), b.clone()]);
            let timeline = Timeline {
                intervals: vec![transit(&world, straight.duration())],
            };
            match collision::check_model(&world, &model, &straight, &timeline) {
                Err(CollisionError::Collisions(list)) => {
                    println!("{robot}: checker: {}", list[0].to_diagnostic().message)
                }
                other => panic!("{robot}: the straight line should collide: {other:?}"),
            }

            let path = plan(&space, &a, &b, &Options::default())
                .unwrap_or_else(|e| panic!("{robot}: {e}"));
            assert!(!path.straight);
            assert_eq!(path.waypoints.first(), Some(&a));
            assert_eq!(path.waypoints.last(), Some(&b));
            assert!(densely_valid(&space, &path, 0.002), "{robot}: {path:?}");
            let planned = timed(&t, &path.waypoints);
            let timeline = Timeline {
                intervals: vec![transit(&world, planned.duration())],
            };
            let report = collision::check_model(&world, &model, &planned, &timeline)
                .unwrap_or_else(|e| panic!("{robot}: {:?}", e.to_diagnostics()));
            let min = report
                .minimum()
                .and_then(|c| c.distance)
                .expect("a clearance");
            println!(
            "{robot}: planned {} waypoints, length {:.3} (straight {:.3}), {} samples, {} nodes, \
             {} pairs; checked over time: smallest clearance {min:.4} m",
            path.waypoints.len(),
            path.length(),
            planner::distance(&a, &b),
            path.samples,
            path.nodes,
            space.pairs()
        );
        }
    }
}

#[test]
fn a_start_inside_the_table_is_rejected_naming_the_bodies() {
    let t = target("nextage");
    let model = RobotModel::new(&t).expect("model");
    let world = CollisionWorld::new(&table_scene()).expect("scene");
    let moment = transit(&world, 1.0);
    let space = ConfigurationSpace::new(&world, &t, &model, &moment).expect("space");
    // A collision-free configuration, and the first seeded sample with the hand or an arm link
    // more than 5 cm deep in the table.
    let home = valid_samples(&t, &space)
        .next()
        .expect("a valid configuration");
    let mut rng = SplitMix64::new(7);
    let inside = std::iter::repeat_with(|| {
        t.chain
            .joints
            .iter()
            .map(|j| rng.uniform(j.lower, j.upper))
            .collect::<Vec<f64>>()
    })
    .take(100_000)
    .find(|q| {
        space
            .conflict(q)
            .is_some_and(|c| c.b == "surface \"table\"" && c.depth > 0.05)
    })
    .expect("a configuration in the table");
    match plan(&space, &inside, &home, &Options::default()) {
        Err(e @ PlanError::StartInvalid(Invalid::Collides(_))) => {
            let message = e.to_string();
            assert!(message.contains("surface \"table\""), "{message}");
            let PlanError::StartInvalid(Invalid::Collides(c)) = e else {
                unreachable!()
            };
            assert!(c.depth > 0.05, "{c:?}");
            println!("{message}");
        }
        other => panic!("{other:?}"),
    }
}
