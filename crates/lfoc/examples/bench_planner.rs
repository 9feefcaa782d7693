//! Benchmark of the joint-space planner on each bundled robot at a table.
//!
//! `taskset -c 1 nice cargo run --release -p lfoc --example bench_planner`
//!
//! Transits: pairs of collision-free configurations drawn from a seeded SplitMix64 (uniform in
//! the joint limits, continuous joints within ±3.2 rad), with the tool above the table top
//! (z = 0, the manifests' world frame) and at least 0.3 m in front of the robot's base, nothing
//! held. `blocked` transits are the first `PAIRS` consecutive pairs whose straight joint-space
//! line goes through the robot or the table (so RRT-Connect, shortcutting and smoothing run);
//! `straight` ones the first `PAIRS` whose line is free (one conservative motion check). Prints
//! per robot and kind the median and p90 of `planner::plan` over `RUNS` runs of every pair, with
//! the waypoints, RRT samples and edge checks of a typical one. `from home` transits go from the
//! target's `[home]` (Fetch's tucked arm) to the first `PAIRS` such configurations whose
//! straight line from home is blocked: what a program's start and end transits are. Times are
//! this thread's CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`), so that a loaded machine does not
//! inflate them; `failed` counts the transits with no path. Building the `ConfigurationSpace`
//! (once per transit in a pipeline) is timed separately.

#[path = "common/cpu.rs"]
mod cpu;

use std::time::Instant;

use lfoc::checked::{Scene, Surface, TaskOrigin};
use lfoc::collision::{CollisionWorld, ConfigurationSpace, Interval, RobotModel};
use lfoc::geometry::{Unit, Vec3};
use lfoc::lower::planner::{plan, ConfigSpace, Options};
use lfoc::rng::SplitMix64;
use lfoc::robot::target::Target;
use lfoc::span::Span;

const PAIRS: usize = 10;

/// CPU time of this thread so far (s, [`cpu::thread_cpu_ns`]); wall time where the clock is
/// missing.
fn cpu_seconds(wall: &Instant) -> f64 {
    cpu::thread_cpu_ns().map_or_else(|| wall.elapsed().as_secs_f64(), |ns| ns as f64 * 1e-9)
}

/// The first `PAIRS` valid configurations with the tool in front whose straight line from
/// `home` is blocked, each paired with `home`.
fn from_home(t: &Target, space: &ConfigurationSpace, home: &[f64]) -> Vec<Ends> {
    let mut rng = SplitMix64::new(0x5eed);
    let base = t.world_from_base().translation.vector;
    let mut out = Vec::new();
    while out.len() < PAIRS {
        let q: Vec<f64> = space
            .bounds()
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo.max(-3.2), hi.min(3.2)))
            .collect();
        let tool = t.world_from_tool(&q).translation.vector;
        if tool.z < 0.05 || tool.x < base.x + 0.3 || !space.valid(&q) {
            continue;
        }
        if !space.motion_valid(home, &q) {
            out.push([home.to_vec(), q]);
        }
    }
    out
}
const RUNS: usize = 11;

fn quantile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// A transit's two ends.
type Ends = [Vec<f64>; 2];

/// Consecutive valid samples as pairs, split by whether the straight line between them is free.
fn pairs(t: &Target, space: &ConfigurationSpace) -> (Vec<Ends>, Vec<Ends>) {
    let mut rng = SplitMix64::new(0x5eed);
    let base = t.world_from_base().translation.vector;
    let (mut blocked, mut straight) = (Vec::new(), Vec::new());
    let mut previous: Option<Vec<f64>> = None;
    while blocked.len() < PAIRS || straight.len() < PAIRS {
        let q: Vec<f64> = space
            .bounds()
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo.max(-3.2), hi.min(3.2)))
            .collect();
        let tool = t.world_from_tool(&q).translation.vector;
        if tool.z < 0.05 || tool.x < base.x + 0.3 || !space.valid(&q) {
            continue;
        }
        if let Some(p) = previous.take() {
            let into = if space.motion_valid(&p, &q) {
                &mut straight
            } else {
                &mut blocked
            };
            if into.len() < PAIRS {
                into.push([p, q.clone()]);
            }
        }
        previous = Some(q);
    }
    (blocked, straight)
}

fn main() {
    let scene = Scene {
        surfaces: vec![Surface {
            name: "table".to_string(),
            normal: Unit::new_normalize(Vec3::z()),
            offset: 0.0,
        }],
        ..Scene::default()
    };
    let world = CollisionWorld::new(&scene).expect("scene");
    let moment = Interval {
        start: 0.0,
        end: 1.0,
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
    };
    // As the pipeline plans transits (`pipeline::transits`): no corner cutting.
    let options = Options {
        smoothing: 0,
        ..Options::default()
    };
    println!(
        "| robot | transit | pairs | failed | plan (median CPU) | p90 | waypoints | samples | nodes | space build |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for robot in ["fetch", "nextage"] {
        let t = Target::bundled(robot).expect("bundled").expect("loads");
        let model = RobotModel::new(&t).expect("model");
        let build = {
            let mut times = Vec::new();
            for _ in 0..RUNS {
                let clock = Instant::now();
                let space = ConfigurationSpace::new(&world, &t, &model, &moment);
                times.push(clock.elapsed().as_secs_f64());
                assert!(space.is_ok());
            }
            quantile(times, 0.5)
        };
        let space = ConfigurationSpace::new(&world, &t, &model, &moment).expect("space");
        let (blocked, straight) = pairs(&t, &space);
        let home = t
            .home
            .clone()
            .map_or_else(Vec::new, |h| from_home(&t, &space, &h));
        for (kind, set) in [
            ("blocked", &blocked),
            ("straight", &straight),
            ("from home", &home),
        ] {
            let mut times = Vec::new();
            let mut shape = Vec::new();
            let mut failed = 0;
            for [a, b] in set {
                let mut path = None;
                for _ in 0..RUNS {
                    let wall = Instant::now();
                    let before = cpu_seconds(&wall);
                    let p = plan(&space, a, b, &options);
                    times.push(cpu_seconds(&wall) - before);
                    path = Some(p);
                }
                match path.expect("ran") {
                    Ok(p) => {
                        shape.push((p.waypoints.len() as f64, p.samples as f64, p.nodes as f64))
                    }
                    Err(_) => failed += 1,
                }
            }
            if shape.is_empty() {
                shape.push((0.0, 0.0, 0.0));
            }
            let typical =
                |f: fn(&(f64, f64, f64)) -> f64| quantile(shape.iter().map(f).collect(), 0.5);
            println!(
                "| {robot} | {kind} | {} | {failed} | {:.3} ms | {:.3} ms | {} | {} | {} | {:.3} ms |",
                set.len(),
                1e3 * quantile(times.clone(), 0.5),
                1e3 * quantile(times, 0.9),
                typical(|s| s.0),
                typical(|s| s.1),
                typical(|s| s.2),
                1e3 * build,
            );
        }
    }
}
