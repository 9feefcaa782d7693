//! `lfoc verify`: an independent re-check of a trajectory file against the robot target and,
//! when given, the program. It reads the file, not the compiler's IRs, and shares with the
//! compiler only the robot model (URDF, manifest, hand), the checked program (the scene and the
//! states between tasks) and the collision geometry (`collision::Probe`); nothing of expansion,
//! retargeting or timing. What it checks, each violation a diagnostic with its own code:
//!
//! - the timing rules a controller applies: strictly increasing times from 0 or later
//!   (`time-order`), the first and last points at rest (`not-at-rest`), every joint named once
//!   and known to the target and every arm joint present (`joint-unknown`, `joint-duplicate`,
//!   `joint-missing`), every point complete and finite (`point-shape`);
//! - every joint's position, velocity and acceleration limit (`position-limit`,
//!   `velocity-limit`, `acceleration-limit`), sampled every [`SAMPLE_DT`] on the interpolation
//!   the points define (the quintic through positions, velocities and accelerations; the cubic
//!   without accelerations); finger joints have no acceleration limit in the hand file, so only
//!   their positions and velocities are checked;
//! - the forward kinematics of the sampled motion against the Cartesian record of the file
//!   (`cartesian`): each guarded descent's goals and its straight tool line, within
//!   [`POSITION_BOUND`] and [`ORIENTATION_BOUND`];
//! - collisions of states sampled every [`COLLISION_DT`] (`collision`): the robot against
//!   itself always, and with the program against its scene, the held object riding on the tool
//!   from the end of its grasp to the start of its release, with the contacts the program means
//!   (the hand on what the task grasps or holds; what it holds on the scene within
//!   [`REST_DEPTH`]); nothing else may overlap by more than `CONTACT_TOLERANCE`;
//! - with the program: the held object, carried rigidly from where the hand closed on it, is
//!   where the program puts it when the hand releases it, within [`POSITION_BOUND`] and
//!   [`ORIENTATION_BOUND`] (`object-pose`).
//!
//! The collision sampling is a cross-check, not a proof: an overlap that lasts less than
//! `COLLISION_DT` can fall between samples; the compiler's own check (conservative advancement)
//! is the proof.

mod interp;
mod read;

use std::collections::BTreeMap;

use lfoc_check::checked::{Grasped, Program, Scene, WorldState};
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Pose;
use lfoc_lower::collision::{Body, CollisionWorld, Probe, RobotModel, CONTACT_TOLERANCE};
use lfoc_robot::target::Target;

pub use interp::{Motion, Poly};
pub use read::{read, File, Guarded, Points, Segment};

/// Sampling step (s) of the limit and Cartesian checks.
pub const SAMPLE_DT: f64 = 1e-3;
/// Sampling step (s) of the collision check.
pub const COLLISION_DT: f64 = 5e-3;
/// The Cartesian bounds the compiler states (docs/output.md): 5 mm and 2°.
pub const POSITION_BOUND: f64 = 5e-3;
pub const ORIENTATION_BOUND: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// How far (m) a held object may sink into the scene: a resting contact (the compiler's 2 mm
/// allowance) plus the contact tolerance.
pub const REST_DEPTH: f64 = 3e-3;
/// Limits hold up to this slack: the file's 1e-9 rounding (the compiler keeps 3 % of every
/// limit for the quintic's difference from its own pieces; docs/verify.md).
pub const LIMIT_SLACK: f64 = 1e-6;
/// The rest tolerance of the first and last velocities (the file's resolution).
pub const REST_SLACK: f64 = 1e-9;

/// One violation: what, when, and by how much, with its stable code.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub code: &'static str,
    /// The instant (s) it is located at, when it has one.
    pub time: Option<f64>,
    pub message: String,
}

impl Violation {
    fn new(code: &'static str, time: Option<f64>, message: String) -> Violation {
        Violation {
            code,
            time,
            message,
        }
    }

    pub fn to_diagnostic(&self) -> Diagnostic {
        let message = match self.time {
            Some(t) => format!("at {t:.3} s: {}", self.message),
            None => self.message.clone(),
        };
        let d = Diagnostic::error(self.code, message);
        match self.code {
            "lfoc::verify::collision" | "lfoc::verify::object-pose" => {
                d.with_help("recompile the program; a file edited after compiling no longer holds what the compiler proved")
            }
            _ => d,
        }
    }
}

/// What was checked, for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Verified {
    pub format: &'static str,
    pub points: usize,
    pub duration: f64,
    /// Instants sampled for limits and for collisions.
    pub samples: usize,
    pub collision_samples: usize,
    /// Whether the program's scene and held objects were checked.
    pub with_program: bool,
    /// The smallest distance (m) between pairs not meant to touch, and the pair.
    pub clearance: Option<(f64, String, String)>,
}

/// Verify the trajectory file `text` for `target`, against `program` when given.
pub fn verify(
    text: &str,
    target: &Target,
    program: Option<&Program>,
) -> Result<Verified, Vec<Violation>> {
    let file = read(text).map_err(|m| vec![Violation::new("lfoc::verify::unreadable", None, m)])?;
    let mut out = Vec::new();
    let columns = joints(&file.points, target, &mut out);
    shape(&file.points, &mut out);
    if !out.is_empty() {
        return Err(out); // the points cannot be read as motion
    }
    let Some(arm) = columns else {
        return Err(out);
    };
    let p = &file.points;
    if timing(p, &mut out) {
        return Err(out);
    }
    let motion = Motion::new(&p.times, &p.positions, &p.velocities, &p.accelerations);
    let samples = limits(p, &motion, target, &mut out);
    cartesian(&file, &motion, target, &arm, &mut out);
    let (collision_samples, clearance) =
        match collisions(&file, &motion, target, &arm, program, &mut out) {
            Ok(c) => c,
            Err(d) => {
                out.push(d);
                (0, None)
            }
        };
    if let Some(program) = program {
        objects(&file, &motion, target, &arm, program, &mut out);
    }
    if out.is_empty() {
        Ok(Verified {
            format: file.format,
            points: p.times.len(),
            duration: motion.duration(),
            samples,
            collision_samples,
            with_program: program.is_some(),
            clearance,
        })
    } else {
        Err(out)
    }
}

/// Names against the target: the file's column of every arm joint, `None` when one is missing.
fn joints(p: &Points, target: &Target, out: &mut Vec<Violation>) -> Option<Vec<usize>> {
    let arm: Vec<&str> = target.chain.joint_names();
    let hand: Vec<&str> = target.hand.joint_names();
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, name) in p.names.iter().enumerate() {
        if let Some(first) = seen.insert(name, i) {
            out.push(Violation::new(
                "lfoc::verify::joint-duplicate",
                None,
                format!("joint \"{name}\" is named twice, in columns {first} and {i}"),
            ));
        }
        if !arm.contains(&name.as_str()) && !hand.contains(&name.as_str()) {
            out.push(Violation::new(
                "lfoc::verify::joint-unknown",
                None,
                format!(
                    "column {i}: joint \"{name}\" is not a joint of target {} (arm: {}; hand: {})",
                    target.name,
                    arm.join(", "),
                    hand.join(", ")
                ),
            ));
        }
    }
    let columns: Vec<Option<usize>> = arm
        .iter()
        .map(|j| p.names.iter().position(|n| n == j))
        .collect();
    for (j, c) in arm.iter().zip(&columns) {
        if c.is_none() {
            out.push(Violation::new(
                "lfoc::verify::joint-missing",
                None,
                format!(
                    "arm joint \"{j}\" of target {} is not in the file",
                    target.name
                ),
            ));
        }
    }
    columns.into_iter().collect()
}

/// Every point has one finite position and velocity per joint, and accelerations everywhere or
/// nowhere.
fn shape(p: &Points, out: &mut Vec<Violation>) {
    let n = p.names.len();
    let with_acc = p.accelerations.iter().any(|a| !a.is_empty());
    if p.times.len() < 2 {
        out.push(Violation::new(
            "lfoc::verify::point-shape",
            None,
            format!("{} points: a trajectory needs at least two", p.times.len()),
        ));
    }
    for i in 0..p.times.len() {
        if !p.times[i].is_finite() {
            out.push(Violation::new(
                "lfoc::verify::point-shape",
                None,
                format!("point {i}: its time is {}, not a finite number", p.times[i]),
            ));
        }
        let rows = [
            ("positions", &p.positions[i]),
            ("velocities", &p.velocities[i]),
            ("accelerations", &p.accelerations[i]),
        ];
        for (what, row) in rows {
            let want = if what == "accelerations" && !with_acc {
                0
            } else {
                n
            };
            if row.len() != want || row.iter().any(|x| !x.is_finite()) {
                out.push(Violation::new(
                    "lfoc::verify::point-shape",
                    Some(p.times[i]),
                    format!(
                        "point {i}: {} {what} for {n} joints, or a non-finite one",
                        row.len()
                    ),
                ));
            }
        }
    }
}

/// The controller's timing rules; true when the times do not increase (nothing further can be
/// sampled).
fn timing(p: &Points, out: &mut Vec<Violation>) -> bool {
    let mut broken = false;
    if p.times[0] < 0.0 {
        out.push(Violation::new(
            "lfoc::verify::time-order",
            Some(p.times[0]),
            "the first point is before 0 s".to_string(),
        ));
        broken = true;
    }
    for i in 1..p.times.len() {
        if p.times[i] <= p.times[i - 1] {
            out.push(Violation::new(
                "lfoc::verify::time-order",
                Some(p.times[i]),
                format!(
                    "point {i} at {} s does not come after point {} at {} s",
                    p.times[i],
                    i - 1,
                    p.times[i - 1]
                ),
            ));
            broken = true;
        }
    }
    for (which, i) in [("first", 0), ("last", p.times.len() - 1)] {
        for (j, v) in p.velocities[i].iter().enumerate() {
            if v.abs() > REST_SLACK {
                out.push(Violation::new(
                    "lfoc::verify::not-at-rest",
                    Some(p.times[i]),
                    format!(
                        "the {which} point moves joint \"{}\" at {v} per s; a trajectory starts and ends at rest",
                        p.names[j]
                    ),
                ));
            }
        }
    }
    broken
}

/// One column's limits: the position range when limited, the velocity limit, the acceleration
/// limit when the target gives one.
type JointLimit = (Option<(f64, f64)>, f64, Option<f64>);

/// Position, velocity and acceleration limits on the interpolation; the number of instants.
fn limits(p: &Points, motion: &Motion, target: &Target, out: &mut Vec<Violation>) -> usize {
    // Per column: (lower, upper) when limited, velocity, acceleration when known.
    let limits: Vec<JointLimit> = p
        .names
        .iter()
        .map(|name| {
            if let Some(j) = target.chain.joints.iter().position(|j| &j.name == name) {
                let joint = &target.chain.joints[j];
                (
                    joint.is_limited().then_some((joint.lower, joint.upper)),
                    target.velocity_limits()[j],
                    Some(target.acceleration_limits()[j]),
                )
            } else if let Some(f) = target.hand.joints.iter().find(|f| &f.name == name) {
                (Some((f.lower, f.upper)), f.velocity, None)
            } else {
                (None, f64::INFINITY, None)
            }
        })
        .collect();
    // Per (column, kind): the worst excess, its instant and value.
    let mut worst: BTreeMap<(usize, usize), (f64, f64, f64)> = BTreeMap::new();
    let instants = motion.instants(SAMPLE_DT);
    for &t in &instants {
        let (q, qd, qdd) = motion.sample(t);
        for (j, (range, v, a)) in limits.iter().enumerate() {
            let mut note = |kind: usize, excess: f64, value: f64| {
                if excess > LIMIT_SLACK {
                    let e = worst.entry((j, kind)).or_insert((excess, t, value));
                    if excess > e.0 {
                        *e = (excess, t, value);
                    }
                }
            };
            if let Some((lo, hi)) = range {
                note(0, (lo - q[j]).max(q[j] - hi), q[j]);
            }
            note(1, qd[j].abs() - v * (1.0 + LIMIT_SLACK), qd[j]);
            if let Some(a) = a {
                note(2, qdd[j].abs() - a * (1.0 + LIMIT_SLACK), qdd[j]);
            }
        }
    }
    for ((j, kind), (excess, t, value)) in worst {
        let name = &p.names[j];
        let (range, v, a) = limits[j];
        let (code, message) = match kind {
            0 => {
                let (lo, hi) = range.unwrap_or_default();
                (
                    "lfoc::verify::position-limit",
                    format!("joint \"{name}\" is at {value:.6}, {excess:.6} outside its range [{lo}, {hi}]"),
                )
            }
            1 => (
                "lfoc::verify::velocity-limit",
                format!("joint \"{name}\" moves at {value:.6} per s, {excess:.6} over its limit {v}"),
            ),
            _ => (
                "lfoc::verify::acceleration-limit",
                format!(
                    "joint \"{name}\" accelerates at {value:.4} per s², {excess:.4} over its limit {}",
                    a.unwrap_or_default()
                ),
            ),
        };
        out.push(Violation::new(code, Some(t), message));
    }
    instants.len()
}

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
fn cartesian(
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

/// Sampled collisions: self always, the program's scene when given. Returns the number of
/// samples and the smallest clearance of pairs not meant to touch.
#[allow(clippy::type_complexity)]
fn collisions(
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
    let instants = motion.instants(COLLISION_DT);
    for &t in &instants {
        let (q, _, _) = motion.sample(t);
        let q = arm_positions(&q, arm);
        let task = program
            .zip(task_at(file, t))
            .and_then(|(p, i)| p.tasks.get(i).map(|k| (i, k)));
        let state = task.map_or_else(|| world.initial_state(), |(_, k)| k.before.clone());
        let held = task.and_then(|(i, _)| carried.get(&i));
        let held_body = held.map(|(g, _)| Body::of_grasped(*g));
        // What the task's hand may touch at any depth: what it holds, or what it grasps or lets go.
        let touched = task.and_then(|(_, k)| k.target.map(Body::of_grasped));
        let pairs = probe.distances(&q, &state, held_body.as_ref().zip(held.map(|h| h.1)), 0.05);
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
fn objects(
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
