//! What the sampled motion does in space: the guarded descents against the file's Cartesian
//! record, collisions against the robot itself and the program's scene, and where held objects
//! end.

use std::collections::BTreeMap;

use lfoc_check::checked::{Grasped, Program, Scene, WorldState};
use lfoc_core::geometry::Pose;
use lfoc_lower::collision::{Body, CollisionWorld, Probe, RobotModel, CONTACT_TOLERANCE};
use lfoc_robot::target::Target;

use crate::{
    File, Motion, Segment, Violation, COLLISION_DT, ORIENTATION_BOUND, POSITION_BOUND, REST_DEPTH,
    SAMPLE_DT,
};

fn arm_positions(q: &[f64], arm: &[usize]) -> Vec<f64> {
    arm.iter().map(|&c| q[c]).collect()
}

/// Position (m) and angle (rad) between two poses.
fn pose_error(a: &Pose, b: &Pose) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

/// Guarded descents: each goal's pose against the forward kinematics of its positions, and the
/// sampled motion against the straight line from the start with the start's orientation.
pub(crate) fn cartesian(
    file: &File,
    motion: &Motion,
    target: &Target,
    arm: &[usize],
    out: &mut Vec<Violation>,
) {
    for g in &file.guarded {
        let mut worst: Option<(f64, f64, f64, String)> = None;
        let mut keep = |t: f64, d: f64, angle: f64, what: String| {
            let excess = (d / POSITION_BOUND).max(angle / ORIENTATION_BOUND);
            if excess > 1.0 && worst.as_ref().map_or(true, |w| excess > w.0) {
                worst = Some((excess, t, d, what));
            }
        };
        for (k, (pose, positions)) in g.steps.iter().enumerate() {
            if positions.len() != file.points.names.len() {
                continue;
            }
            let fk = target.world_from_tool(&arm_positions(positions, arm));
            let (d, angle) = pose_error(&fk, pose);
            keep(
                g.start_time,
                d,
                angle,
                format!(
                    "goal {k}'s positions put the tool {:.1} mm and {:.2}° from its recorded pose",
                    d * 1e3,
                    angle.to_degrees()
                ),
            );
        }
        let n = ((g.end_time - g.start_time) / SAMPLE_DT).ceil().max(1.0) as usize;
        let dir = g.direction.normalize();
        let o = g.start.translation.vector;
        for k in 0..=n {
            let t = g.start_time + (g.end_time - g.start_time) * k as f64 / n as f64;
            let (q, _, _) = motion.sample(t);
            let tool = target.world_from_tool(&arm_positions(&q, arm));
            let r = tool.translation.vector - o;
            let along = r.dot(&dir).max(0.0);
            let d = (r - dir * along).norm();
            let angle = tool.rotation.angle_to(&g.start.rotation);
            keep(
                t,
                d,
                angle,
                format!(
                    "the tool is {:.1} mm off the descent's line and turned {:.2}° from its start",
                    d * 1e3,
                    angle.to_degrees()
                ),
            );
        }
        if let Some((_, t, _, what)) = worst {
            out.push(Violation::new(
                "lfoc::verify::cartesian",
                Some(t),
                format!(
                    "guarded descent of segment {}: {what} (bounds {} mm, {}°)",
                    g.segment,
                    POSITION_BOUND * 1e3,
                    ORIENTATION_BOUND.to_degrees()
                ),
            ));
        }
    }
}

/// The task the file's segments put instant `t` in (the segment that starts at a junction).
fn task_at(file: &File, t: f64) -> Option<usize> {
    file.segments
        .iter()
        .rev()
        .find(|s| s.start_time <= t && s.end_time > s.start_time)
        .or(file.segments.first())
        .map(|s| s.task)
}

/// The time span of task `index` on the file's segments.
fn task_span(file: &File, index: usize) -> Option<(f64, f64)> {
    let segs: Vec<&Segment> = file.segments.iter().filter(|s| s.task == index).collect();
    let start = segs
        .iter()
        .map(|s| s.start_time)
        .fold(f64::INFINITY, f64::min);
    let end = segs
        .iter()
        .map(|s| s.end_time)
        .fold(f64::NEG_INFINITY, f64::max);
    (start <= end).then_some((start, end))
}

/// Where the program's state puts a grasped thing.
fn grasped_pose(world: &CollisionWorld, g: Grasped, state: &WorldState) -> Pose {
    world.place(&Body::of_grasped(g), state)
}

/// What the hand carries from the end of each grasp to the start of its release: the thing and
/// its pose on the tool, fixed where the hand closed (the forward kinematics at the grasp's
/// end), per task index that holds it throughout.
fn carried(
    file: &File,
    motion: &Motion,
    target: &Target,
    arm: &[usize],
    program: &Program,
    world: &CollisionWorld,
) -> BTreeMap<usize, (Grasped, Pose)> {
    let mut out = BTreeMap::new();
    let mut holding: Option<(Grasped, Pose)> = None;
    for (i, task) in program.tasks.iter().enumerate() {
        match (task.before.held, task.after.held) {
            (None, Some((g, _))) => {
                holding = task_span(file, i).map(|(_, end)| {
                    let (q, _, _) = motion.sample(end);
                    let tool = target.world_from_tool(&arm_positions(&q, arm));
                    (g, tool.inverse() * grasped_pose(world, g, &task.before))
                });
            }
            (Some((g, _)), Some(_)) => {
                if let Some(h) = holding.filter(|h| h.0 == g) {
                    out.insert(i, h);
                }
            }
            _ => {}
        }
    }
    out
}

/// The clearance (m) below which the collision check measures pairs exactly.
const RANGE: f64 = 0.05;

/// Sampled collisions: self always, the program's scene when given. Returns the number of
/// samples and the smallest clearance of pairs not meant to touch.
#[allow(clippy::type_complexity)]
pub(crate) fn collisions(
    file: &File,
    motion: &Motion,
    target: &Target,
    arm: &[usize],
    program: Option<&Program>,
    out: &mut Vec<Violation>,
) -> Result<(usize, Option<(f64, String, String)>), Violation> {
    let fail = |m: String| Violation::new("lfoc::verify::model", None, m);
    let robot = RobotModel::new(target).map_err(|e| fail(e.to_string()))?;
    let empty = Scene::default();
    let scene = program.map_or(&empty, |p| &p.scene);
    let world = CollisionWorld::new(scene).map_err(|e| fail(format!("{e:?}")))?;
    let probe = Probe::new(&world, &robot);
    let carried = program.map_or_else(BTreeMap::new, |p| {
        carried(file, motion, target, arm, p, &world)
    });
    let hand = Body::hand();
    let mut found: BTreeMap<(String, String), (f64, f64, f64)> = BTreeMap::new();
    let mut clearance: Option<(f64, String, String)> = None;
    let initial = world.initial_state();
    let instants = motion.instants(COLLISION_DT);
    for &t in &instants {
        let (q, _, _) = motion.sample(t);
        let q = arm_positions(&q, arm);
        let task = program
            .zip(task_at(file, t))
            .and_then(|(p, i)| p.tasks.get(i).map(|k| (i, k)));
        let state = task.map_or(&initial, |(_, k)| &k.before);
        let held = task.and_then(|(i, _)| carried.get(&i));
        let held_body = held.map(|(g, _)| Body::of_grasped(*g));
        // What the task's hand may touch at any depth: what it holds, or what it grasps or lets go.
        let touched = task.and_then(|(_, k)| k.target.map(Body::of_grasped));
        // Only pairs that could beat the smallest clearance so far, or overlap, need their exact
        // distance: the clearance and every violation (an overlap, below 0) come out the same.
        let range = clearance.as_ref().map_or(RANGE, |c| c.0.clamp(0.0, RANGE));
        let pairs = probe.distances(&q, state, held_body.as_ref().zip(held.map(|h| h.1)), range);
        for pair in pairs {
            let a_held = held_body.as_ref() == Some(&pair.a.body);
            let grasp = (pair.a.body == hand && Some(&pair.b.body) == touched.as_ref())
                || (a_held && pair.b.body == hand);
            let rest = a_held && !pair.b.body.is_robot();
            let limit = if grasp {
                continue;
            } else if rest {
                REST_DEPTH
            } else {
                CONTACT_TOLERANCE
            };
            if !rest && clearance.as_ref().map_or(true, |c| pair.distance < c.0) {
                clearance = Some((pair.distance, pair.a.to_string(), pair.b.to_string()));
            }
            if pair.distance < -limit {
                let key = (pair.a.to_string(), pair.b.to_string());
                let e = found.entry(key).or_insert((t, t, -pair.distance));
                if -pair.distance > e.2 {
                    e.1 = t;
                    e.2 = -pair.distance;
                }
            }
        }
    }
    for ((a, b), (first, deepest_t, depth)) in found {
        out.push(Violation::new(
            "lfoc::verify::collision",
            Some(first),
            format!(
                "{a} and {b} overlap, {:.1} mm deep at {deepest_t:.3} s (allowed: {:.1} mm)",
                depth * 1e3,
                if a.starts_with("object") || a.starts_with("articulated") {
                    REST_DEPTH * 1e3
                } else {
                    CONTACT_TOLERANCE * 1e3
                }
            ),
        ));
    }
    Ok((instants.len(), clearance))
}

/// Each object the hand lets go of is where the program puts it.
pub(crate) fn objects(
    file: &File,
    motion: &Motion,
    target: &Target,
    arm: &[usize],
    program: &Program,
    out: &mut Vec<Violation>,
) {
    let Ok(world) = CollisionWorld::new(&program.scene) else {
        return; // reported by the collision check
    };
    let carried = carried(file, motion, target, arm, program, &world);
    for (i, task) in program.tasks.iter().enumerate() {
        let (Some((Grasped::Object(id), _)), None) = (task.before.held, task.after.held) else {
            continue;
        };
        // The carry before the release, and the instant the release starts.
        let Some((_, tool_from_object)) = (0..i)
            .rev()
            .find_map(|k| carried.get(&k).filter(|h| h.0 == Grasped::Object(id)))
        else {
            continue;
        };
        let Some((start, _)) = task_span(file, i) else {
            continue;
        };
        let (q, _, _) = motion.sample(start);
        let tool = target.world_from_tool(&arm_positions(&q, arm));
        let at = tool * tool_from_object;
        let want = task.before.objects[id.0];
        let (d, angle) = pose_error(&at, &want);
        if d > POSITION_BOUND || angle > ORIENTATION_BOUND {
            let name = &program.scene.objects[id.0].name;
            out.push(Violation::new(
                "lfoc::verify::object-pose",
                Some(start),
                format!(
                    "task {} (line {}) lets go of object \"{name}\" {:.1} mm and {:.2}° from where the program puts it (bounds {} mm, {}°)",
                    i,
                    task.origin.line,
                    d * 1e3,
                    angle.to_degrees(),
                    POSITION_BOUND * 1e3,
                    ORIENTATION_BOUND.to_degrees()
                ),
            ));
        }
    }
}
