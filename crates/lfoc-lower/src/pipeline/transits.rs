//! The transit stage: the motions no task fixes the path of, between retargeting and timing.
//! It is a function `(plan::HandPlan, plan::JointPath) -> (HandPlan, JointPath)` on one target
//! and one scene, or a [`Failure`] naming the transit, the bodies and the numbers.
//!
//! # Algorithm
//!
//! 1. **Start and end.** The robot starts in the start state (`Ends::start`: `--start`, or the
//!    target's `[home]`): the plan gets a first segment, step `start` of the first task
//!    (`HandPlan::with_start`), and the joint path a first point, that configuration with the
//!    fingers in the plan's initial posture; the start transit is the joint-space line from
//!    there to the first configuration retargeting chose. With an end configuration
//!    (`--end home`, the default) the plan gets a last segment, step `end` of the last task
//!    (`HandPlan::with_end`), the joint-space line back to it. A start or end that collides
//!    with the scene or the robot itself is an error naming the two bodies and the depth.
//!    Without either the trajectory starts at the first pre-grasp, as if the robot were already
//!    there, and ends where the last task leaves the arm.
//! 2. **Straight first.** Every transit (the start, the one into each grasp after a release,
//!    the end) is checked as it is, in the collision world of its own segment
//!    (`collision::ConfigurationSpace` at that segment's timeline interval: the scene as the
//!    task finds it, what the segment holds attached to the hand): each joint-space line
//!    between neighbouring points must be collision-free (`ConfigSpace::motion_valid`,
//!    conservative). Most transits pass, and keep retargeting's points (the plan's Cartesian
//!    line, or the joint-space line `Retargeter` left where it could not follow the line).
//!    A transit whose end is a task's own pose that collides (the last pose of the task
//!    before, the first of the task after) is left as it is: the collision check over time
//!    reports that collision with its task, as one cause.
//! 3. **Planned otherwise.** A transit that fails is planned between its two ends with
//!    `planner::plan` (RRT-Connect and shortcutting, no corner cutting; seeded, so the output
//!    is the same on every run): a handful of waypoints. The robot rests at every waypoint
//!    (`Corners::Stop`, what `choose` lowers with), so that the executed motion is the planner's
//!    polyline, which its conservative motion check proved collision-free; a spline through
//!    the waypoints (`Corners::Pass`, at rest only at the two ends) leaves that polyline, and
//!    the collision check over time, which samples it, was seen to miss a 1.6 mm overlap of the
//!    hand with the table on such a spline (shelf on Fetch; `lfoc verify` found it).
//!
//! Accepted: on Nextage, a transit whose straight line sweeps the forearm through the waist is
//! replaced by a planned path around it (tests/planner.rs). Rejected: a start state with the
//! hand inside the table is `lfoc::start::collision` naming the hand and the table.

use lfoc_check::checked;
use lfoc_core::diag::Diagnostic;
use lfoc_robot::target::Target;

use super::stages::Failure;
use super::start::Ends;
use crate::collision::{CollisionWorld, ConfigurationSpace, RobotModel, Timeline};
use crate::plan::{HandPlan, JointPath, JointPoint, JointSegment, TransitKind, TransitPath};
use crate::planner::{self, ConfigSpace, Conflict, Options, Search};

/// Samples along a straight transit at which the deepest overlap is looked for, for the error.
const CONFLICT_SAMPLES: usize = 64;

/// Where the robot rests in a planned transit (step 3 of the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Corners {
    /// Only at its two ends: one smooth motion through the waypoints.
    Pass,
    /// At every waypoint: the executed motion is the planned polyline.
    Stop,
}

/// The searches of a transit (joint-space step, samples), each on the same sample sequence: a
/// short first search with the planner's step; then, for a narrow end (Fetch's tucked home
/// rejects most 0.6 rad extensions: no path in 2000 samples where 0.2 rad steps found one in
/// 129-269), short steps; then the whole first search. Before, the two searches of 2000 spent
/// the first whole on an end it could not leave; the cost of no path at all is 10% more.
const SEARCHES: [(f64, usize); 3] = [(0.6, 400), (0.2, 2000), (0.6, 2000)];

/// The planner's budgets in the pipeline: the searches above, without corner cutting, which
/// would multiply the waypoints the smooth timing passes through (step 3 of the module doc).
fn planner_options() -> Options {
    let [(step, samples), rest @ ..] = SEARCHES;
    Options {
        step,
        samples,
        smoothing: 0,
        then: rest
            .iter()
            .map(|&(step, samples)| Search { step, samples })
            .collect(),
        ..Options::default()
    }
}

/// The start state against the scene as the first task finds it and the robot itself, before
/// any candidate is lowered (it is the same for every candidate): `lfoc::start::collision`
/// naming the two bodies and the depth when they overlap.
pub(super) fn check_start(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    ends: &Ends,
) -> Result<(), Vec<Diagnostic>> {
    let (Some(start), Some(first)) = (&ends.start, plan.segments.first()) else {
        return Ok(());
    };
    let world = CollisionWorld::new(&program.scene)
        .map_err(|e| crate::collision::CollisionError::Scene(e).to_diagnostics())?;
    let model = RobotModel::new(target)
        .map_err(|e| crate::collision::CollisionError::Robot(e).to_diagnostics())?;
    let started = plan.with_start(target.world_from_tool(start));
    let times: Vec<f64> = (1..=started.segments.len()).map(|k| k as f64).collect();
    let timeline = Timeline::from_plan(program, &started, &times, &world).map_err(|e| {
        vec![Diagnostic::error(
            "lfoc::collision::timeline",
            format!("cannot build the collision timeline: {e}"),
        )]
    })?;
    let space = ConfigurationSpace::new(&world, target, &model, &timeline.intervals[0])
        .map_err(|e| vec![Diagnostic::error("lfoc::transit::space", e.to_string())])?;
    match space.conflict(start) {
        None => Ok(()),
        Some(c) => {
            let e = planner::PlanError::StartInvalid(planner::Invalid::Collides(c));
            Err(vec![plan_error(
                &e,
                target,
                first,
                (true, false),
                ends.start_given,
            )])
        }
    }
}

/// Add the start and end transits `ends` asks for, and plan every transit whose straight
/// motion collides (module doc).
pub(super) fn transit_stage(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    path: JointPath,
    ends: &Ends,
    corners: Corners,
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
    let (plan, path) = match &ends.start {
        Some(start) if !plan.segments.is_empty() => with_start(plan, path, target, start),
        _ => (plan.clone(), path),
    };
    let (plan, mut path) = match &ends.end {
        Some(end) if !plan.segments.is_empty() => with_end(&plan, path, target, end),
        _ => (plan, path),
    };
    let times: Vec<f64> = (1..=plan.segments.len()).map(|k| k as f64).collect();
    let timeline = Timeline::from_plan(program, &plan, &times, &world).map_err(|e| {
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
        let first = segment == 0 && ends.start.is_some();
        let last = segment + 1 == plan.segments.len() && ends.end.is_some();
        // An end that is a task's own pose (the previous task's last, the next task's first)
        // and collides: no motion to it is free, and the collision is the task's. The straight
        // motion stays, so that the collision check over time reports it with its task, as one
        // cause over every segment it shows in.
        if (!first && !space.valid(&start)) || (!last && !space.valid(&goal)) {
            continue;
        }
        let planned = plan_from_the_narrow_end(&space, &start, &goal, last).map_err(|e| {
            let d = plan_error(&e, target, seg, (first, last), ends.start_given);
            let d = match deepest_conflict(&space, &start, &goal) {
                Some(c)
                    if !matches!(
                        e,
                        planner::PlanError::StartInvalid(_) | planner::PlanError::GoalInvalid(_)
                    ) =>
                {
                    d.with_note(format!("the straight motion collides: {c}"))
                }
                _ => d,
            };
            failure(vec![d], segment)
        })?;
        let via = planned.waypoints.len() - 2;
        replace_points(&mut path, segment, &planned.waypoints, corners);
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
    for a in &mut path.laban {
        a.point += 1;
    }
    path.transits.insert(
        0,
        TransitPath {
            segment: 0,
            how: TransitKind::Joint,
            via: 0,
            samples: 0,
        },
    );
    (plan, path)
}

/// `planner::plan` from `start` to `goal`; for the end transit (`reverse`) planned from the end
/// configuration back and reversed: the home configuration is the narrow end (Fetch's arm is
/// tucked beside its torso), and RRT-Connect grows its first tree from the start of the query,
/// as it does for the start transit from the same configuration. The error is in the order
/// `start → goal` either way.
fn plan_from_the_narrow_end(
    space: &ConfigurationSpace,
    start: &[f64],
    goal: &[f64],
    reverse: bool,
) -> Result<planner::Path, planner::PlanError> {
    use planner::PlanError::{GoalInvalid, StartInvalid};
    let plan = |a: &[f64], b: &[f64]| planner::plan(space, a, b, &planner_options());
    if !reverse {
        return plan(start, goal);
    }
    match plan(goal, start) {
        Ok(mut path) => {
            path.waypoints.reverse();
            Ok(path)
        }
        Err(StartInvalid(why)) => Err(GoalInvalid(why)),
        Err(GoalInvalid(why)) => Err(StartInvalid(why)),
        Err(e) => Err(e),
    }
}

/// The plan and path ending at `end` (step 1 of the module doc).
fn with_end(
    plan: &HandPlan,
    mut path: JointPath,
    target: &Target,
    end: &[f64],
) -> (HandPlan, JointPath) {
    let plan = plan.with_end(target.world_from_tool(end));
    let segment = plan.segments.len() - 1;
    let k = path.points.len() - 1;
    path.points[k].stop = true;
    let mut last = path.points[k].clone();
    last.q[..end.len()].copy_from_slice(end);
    last.segment = segment;
    last.s = 1.0;
    path.points.push(last);
    path.segments.push(JointSegment {
        first: k,
        last: k + 1,
    });
    path.transits.push(TransitPath {
        segment,
        how: TransitKind::Joint,
        via: 0,
        samples: 0,
    });
    (plan, path)
}

/// The error of a transit the planner found no path for: a start or end state in collision
/// names the two bodies; otherwise no path.
fn plan_error(
    e: &planner::PlanError,
    target: &Target,
    seg: &crate::plan::Segment,
    (first, last): (bool, bool),
    start_given: bool,
) -> Diagnostic {
    let state = if start_given {
        "the start state (--start)".to_string()
    } else {
        format!(
            "{}'s home configuration ([home] in its manifest)",
            target.name
        )
    };
    match e {
        planner::PlanError::StartInvalid(why) if first => Diagnostic::error(
            "lfoc::start::collision",
            format!("{state} cannot start this program: {why}"),
        )
        .with_label(
            seg.origin.span,
            "the robot starts here from its start state",
        )
        .with_help(
            "start the robot clear of the scene and of itself (--start, --start-from), or move \
             what is in the way",
        ),
        planner::PlanError::GoalInvalid(why) if last => Diagnostic::error(
            "lfoc::end::collision",
            format!(
                "the program cannot end at {}'s home configuration: {why}",
                target.name
            ),
        )
        .with_label(seg.origin.span, "the robot goes home after this task")
        .with_help(
            "end where the last task leaves the arm (--end stay), or move what is in the way",
        ),
        // An end that is a task's own pose (the previous task's last, the next task's first)
        // collides: the task collides there, whatever the transit does; a collision, not a
        // planning failure.
        planner::PlanError::StartInvalid(planner::Invalid::Collides(c))
        | planner::PlanError::GoalInvalid(planner::Invalid::Collides(c)) => {
            let at = if matches!(e, planner::PlanError::StartInvalid(_)) {
                "where the previous task leaves the arm, before this task's transit"
            } else {
                "at this task's first pose, where its transit ends"
            };
            Diagnostic::error(
                "lfoc::collision::contact",
                format!(
                    "{} ({} step): {c} {at} (overlaps up to {:.3} m are contact)",
                    seg.task_kind,
                    seg.step,
                    crate::collision::CONTACT_TOLERANCE
                ),
            )
            .with_label(seg.origin.span, "this task's pose collides")
            .with_help(
                "the pose itself collides, so no motion to it is free: leave more room around                  the object, or change the approach direction",
            )
        }
        _ => Diagnostic::error(
            "lfoc::transit::no-path",
            format!(
                "{} ({} step): no collision-free motion of {} to this task: {e}",
                seg.task_kind, seg.step, target.name
            ),
        )
        .with_label(seg.origin.span, "on the way to this task")
        .with_help(
            "the robot cannot get there without touching the scene: leave more room around the \
             object, or change the approach direction",
        ),
    }
}

/// Replace the points of `segment` by `waypoints` (arm configurations, both ends included; the
/// fingers stay as they are), at rest at both ends and, with `Corners::Stop`, at every waypoint;
/// and move the later segments' indices.
fn replace_points(path: &mut JointPath, segment: usize, waypoints: &[Vec<f64>], corners: Corners) {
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
                stop: k == 0 || k + 1 == n || corners == Corners::Stop,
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
    for a in &mut path.laban {
        if a.point > span.last {
            a.point = a.point + n - old;
        }
    }
}

/// The deepest overlap along the straight line `a → b`, for the error.
fn deepest_conflict(space: &ConfigurationSpace, a: &[f64], b: &[f64]) -> Option<Conflict> {
    (0..=CONFLICT_SAMPLES)
        .filter_map(|k| space.conflict(&planner::lerp(a, b, k as f64 / CONFLICT_SAMPLES as f64)))
        .max_by(|x, y| x.depth.total_cmp(&y.depth))
}
