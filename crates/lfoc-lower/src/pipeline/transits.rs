//! The transit stage: the motions no task fixes the path of, between retargeting and timing.
//! It is a function `(plan::HandPlan, plan::JointPath) -> (HandPlan, JointPath)` on one target
//! and one scene, or a [`Failure`] naming the transit, the bodies and the numbers.
//!
//! # Algorithm
//!
//! 1. **Start.** When the target has a home configuration (`[home]` in its manifest), the robot
//!    stands there before the program starts: the plan gets a first segment, step `start` of the
//!    first task (`HandPlan::with_start`), and the joint path a first point, the home
//!    configuration with the fingers in the plan's initial posture; the start transit is the
//!    joint-space line from there to the first configuration retargeting chose. A home that
//!    collides with the scene or the robot itself is an error naming the two bodies. Without a
//!    `[home]` the trajectory starts at the first pre-grasp, as if the robot were already there.
//! 2. **Straight first.** Every transit (the start, and the one into each grasp after a
//!    release) is checked as it is, in the collision world of its own segment
//!    (`collision::ConfigurationSpace` at that segment's timeline interval: the scene as the
//!    task finds it, nothing held, no contact allowed): each joint-space line between
//!    neighbouring points must be collision-free (`ConfigSpace::motion_valid`, conservative).
//!    Most transits pass, and keep retargeting's points (the plan's Cartesian line, or the
//!    joint-space line `Retargeter` left where it could not follow the line).
//! 3. **Planned otherwise.** A transit that fails is planned between its two ends with
//!    `planner::plan` (RRT-Connect, shortcutting, corner cutting; seeded, so the output is
//!    the same on every run). Its points become the planned waypoints, each a stop, so that the
//!    timed motion is exactly the collision-free polyline; timing then times it like any other
//!    segment and the collision check over time checks it again.
//!
//! Accepted: on Nextage, a transit whose straight line sweeps the forearm through the waist is
//! replaced by a planned path around it (tests/planner.rs). Rejected: a home configuration with
//! the hand inside the table is `lfoc::transit::home` naming the hand and the table.

use lfoc_check::checked;
use lfoc_core::diag::Diagnostic;
use lfoc_robot::target::Target;

use super::stages::Failure;
use crate::collision::{CollisionWorld, ConfigurationSpace, RobotModel, Timeline};
use crate::plan::{HandPlan, JointPath, JointPoint, JointSegment, TransitKind};
use crate::planner::{self, ConfigSpace, Conflict, Options};

/// Samples along a straight transit at which the deepest overlap is looked for, for the error.
const CONFLICT_SAMPLES: usize = 64;

/// Add the start transit when the target has a home configuration, and plan every transit
/// whose straight motion collides (module doc).
pub(super) fn transit_stage(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    path: JointPath,
) -> Result<(HandPlan, JointPath), Failure> {
    let failure = |diagnostics: Vec<Diagnostic>, segment: usize| Failure {
        diagnostics,
        segment,
        timed: true,
    };
    let world = CollisionWorld::new(&program.scene).map_err(|e| {
        failure(
            crate::collision::CollisionError::Scene(e).to_diagnostics(),
            0,
        )
    })?;
    let model = RobotModel::new(target).map_err(|e| {
        failure(
            crate::collision::CollisionError::Robot(e).to_diagnostics(),
            0,
        )
    })?;
    let (plan, mut path) = match &target.home {
        Some(home) if !plan.segments.is_empty() => with_start(plan, path, target, home),
        _ => (plan.clone(), path),
    };
    let ends: Vec<f64> = (1..=plan.segments.len()).map(|k| k as f64).collect();
    let timeline = Timeline::from_plan(program, &plan, &ends, &world).map_err(|e| {
        let d = Diagnostic::error(
            "lfoc::collision::timeline",
            format!("cannot build the collision timeline: {e}"),
        );
        failure(vec![d], 0)
    })?;
    let dof = path.arm_dof;
    for k in 0..path.transits.len() {
        let segment = path.transits[k].segment;
        let space = ConfigurationSpace::new(&world, target, &model, &timeline.intervals[segment])
            .map_err(|e| {
            let d = Diagnostic::error("lfoc::transit::space", e.to_string());
            failure(vec![d], segment)
        })?;
        let span = path.segments[segment];
        let arm: Vec<&[f64]> = path.points[span.first..=span.last]
            .iter()
            .map(|p| &p.q[..dof])
            .collect();
        if arm.windows(2).all(|w| space.motion_valid(w[0], w[1])) {
            continue;
        }
        let (start, goal) = (arm[0].to_vec(), arm[arm.len() - 1].to_vec());
        let seg = &plan.segments[segment];
        let home = segment == 0 && target.home.is_some();
        let planned = planner::plan(&space, &start, &goal, &Options::default()).map_err(|e| {
            let mut d = match (&e, home) {
                (planner::PlanError::StartInvalid(why), true) => Diagnostic::error(
                    "lfoc::transit::home",
                    format!(
                        "{}'s home configuration ([home] in its manifest) cannot start this \
                         program: {why}",
                        target.name
                    ),
                )
                .with_label(seg.origin.span, "the robot starts here from its home")
                .with_help(
                    "move what is in the way, or give the target a [home] clear of the scene",
                ),
                _ => Diagnostic::error(
                    "lfoc::transit::no-path",
                    format!(
                        "{} ({} step): no collision-free motion of {} to this task: {e}",
                        seg.task_kind, seg.step, target.name
                    ),
                )
                .with_label(seg.origin.span, "on the way to this task")
                .with_help(
                    "the robot cannot get there without touching the scene: leave more room \
                     around the object, or change the approach direction",
                ),
            };
            if let Some(c) = deepest_conflict(&space, &start, &goal) {
                d = d.with_note(format!("the straight motion collides: {c}"));
            }
            failure(vec![d], segment)
        })?;
        let via = planned.waypoints.len() - 2;
        replace_points(&mut path, segment, &planned.waypoints);
        let transit = &mut path.transits[k];
        transit.how = TransitKind::Planned;
        transit.via = via;
        transit.samples = planned.samples;
    }
    Ok((plan, path))
}

/// The plan and path starting from `home` (step 1 of the module doc).
fn with_start(
    plan: &HandPlan,
    mut path: JointPath,
    target: &Target,
    home: &[f64],
) -> (HandPlan, JointPath) {
    let plan = plan.with_start(target.world_from_tool(home));
    let mut first = path.points[0].clone();
    first.q[..home.len()].copy_from_slice(home);
    first.stop = true;
    path.points[0].s = 1.0;
    for p in &mut path.points[1..] {
        p.segment += 1;
    }
    path.points.insert(0, first);
    for s in &mut path.segments {
        s.first += 1;
        s.last += 1;
    }
    path.segments.insert(0, JointSegment { first: 0, last: 1 });
    for g in &mut path.guarded {
        g.segment += 1;
    }
    for t in &mut path.transits {
        t.segment += 1;
    }
    path.transits.insert(
        0,
        crate::plan::TransitPath {
            segment: 0,
            how: TransitKind::Joint,
            via: 0,
            samples: 0,
        },
    );
    (plan, path)
}

/// Replace the points of `segment` by `waypoints` (arm configurations, both ends included; the
/// fingers stay as they are), each a stop, and move the later segments' indices.
fn replace_points(path: &mut JointPath, segment: usize, waypoints: &[Vec<f64>]) {
    let span = path.segments[segment];
    let template = path.points[span.first].clone();
    let n = waypoints.len();
    let new: Vec<JointPoint> = waypoints
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let mut q = template.q.clone();
            q[..w.len()].copy_from_slice(w);
            JointPoint {
                q,
                stop: true,
                // The first point is the junction with the segment before (it keeps its own).
                segment: if k == 0 { template.segment } else { segment },
                s: if k == 0 {
                    template.s
                } else {
                    k as f64 / (n - 1) as f64
                },
            }
        })
        .collect();
    let old = span.last - span.first + 1;
    path.points.splice(span.first..=span.last, new);
    path.segments[segment].last = span.first + n - 1;
    for s in &mut path.segments[segment + 1..] {
        s.first = s.first + n - old;
        s.last = s.last + n - old;
    }
}

/// The deepest overlap along the straight line `a → b`, for the error.
fn deepest_conflict(space: &ConfigurationSpace, a: &[f64], b: &[f64]) -> Option<Conflict> {
    (0..=CONFLICT_SAMPLES)
        .filter_map(|k| space.conflict(&planner::lerp(a, b, k as f64 / CONFLICT_SAMPLES as f64)))
        .max_by(|x, y| x.depth.total_cmp(&y.depth))
}
