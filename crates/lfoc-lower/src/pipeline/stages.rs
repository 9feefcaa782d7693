//! The named stage functions of lowering, each from one IR to the next, which the search
//! (`choose`) runs per candidate and the benchmark times one by one.

use lfoc_check::checked;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Pose, Vec3};
use lfoc_robot as robot;
use lfoc_robot::target::Target;

use super::start::Ends;
use super::transits::{transit_stage, Corners};
use super::Options;
use crate::collision::{
    self, segment_end_times, ClearanceReport, CollisionError, CollisionWorld, Timeline, Until,
};
use crate::emit::{self, Lowered};
use crate::expand::{self, HandSpec, SkillLibrary, Sweep};
use crate::plan::{HandPlan, JointPath};
use crate::retarget::{
    path_pose, RetargetError, RetargetErrorKind, Retargeter, MAX_DEVIATION_ORIENTATION,
    MAX_DEVIATION_POSITION,
};
use crate::timing::{self, JointLimits, Waypoint};
use crate::trajectory::Trajectory;

/// Finger joints have no acceleration limit in the hand files: they may reach full speed in
/// 1/5 s (acceleration = 5 s⁻¹ × velocity limit).
pub const FINGER_ACCELERATION_PER_VELOCITY: f64 = 5.0;

/// Why one candidate failed: its diagnostics, the first plan segment at fault, and whether the
/// motion was found and timed (the failure is a collision).
pub(super) struct Failure {
    pub(super) diagnostics: Vec<Diagnostic>,
    pub(super) segment: usize,
    pub(super) timed: bool,
}

impl Failure {
    /// How far the candidate got: a collision is further than any retargeting or timing
    /// failure (the robot can make that motion), then by segment.
    pub(super) fn progress(&self) -> (bool, usize) {
        (self.timed, self.segment)
    }
}

/// The hand's posture names as expansion needs them, from the target's hand file.
pub fn hand_spec(target: &Target) -> HandSpec {
    let mut spec = HandSpec::with_standard_names(target.hand.name.clone());
    let name = |g: robot::hand::GraspType, fallback: &str| {
        target
            .hand
            .grasps
            .get(&g)
            .cloned()
            .unwrap_or_else(|| fallback.to_string())
    };
    spec.power = name(robot::hand::GraspType::Passive, &spec.power);
    spec.precision = name(robot::hand::GraspType::Active, &spec.precision);
    spec.hook = name(robot::hand::GraspType::Lazy, &spec.hook);
    let hand = &target.hand;
    spec.envelope = hand_envelope(hand, &hand.collisions_at(hand.open_posture()));
    for posture in hand.grasps.values() {
        let (open, closed) = (hand.open_posture(), &hand.postures[posture]);
        let mut sweep = Vec::new();
        for k in 0..=SWEEP_SAMPLES {
            let s = k as f64 / SWEEP_SAMPLES as f64;
            let q: Vec<f64> = open
                .iter()
                .zip(closed)
                .map(|(a, b)| a + s * (b - a))
                .collect();
            sweep.extend(hand_envelope(hand, &hand.collisions_at(&q)));
        }
        let closed = hand_envelope(hand, &hand.collisions_at(closed));
        spec.sweeps.insert(posture.clone(), Sweep { sweep, closed });
    }
    spec
}

/// How many steps the closing from the open posture to a grasp posture is sampled at, on the
/// straight line between them in joint space, for `HandSpec::sweeps` (a finger point moves at
/// most about 0.1 m × 1.2 rad / 24 = 5 mm between samples, and the lowest point of a smooth sweep
/// is missed by far less; the collision check still checks the closing itself).
const SWEEP_SAMPLES: usize = 24;

/// The hand's collision shapes `collisions` (mount frame) in the tool frame as points swept by a
/// radius (`HandSpec::envelope`):
/// the 8 corners of a box, the two ends of a capsule, 16 points on each rim of a cylinder, the
/// centre of a sphere, the vertices of a convex piece. A mesh shape contributes nothing here (the
/// collision check still sees it).
fn hand_envelope(hand: &robot::hand::Hand, collisions: &[robot::Collision]) -> Vec<(Vec3, f64)> {
    use robot::Shape;
    let tool_from_mount = hand.mount_from_tool.inverse();
    let mut out = Vec::new();
    for c in collisions {
        let tool_from_shape = tool_from_mount * c.body_from_shape;
        let mut put = |v: Vec3, r: f64| {
            out.push((tool_from_shape.transform_point(&v.into()).coords, r));
        };
        match c.shape {
            Shape::Box { size } => {
                for k in 0..8 {
                    let s = |bit: usize, i: usize| {
                        if k & bit == 0 {
                            -size[i] / 2.0
                        } else {
                            size[i] / 2.0
                        }
                    };
                    put(Vec3::new(s(1, 0), s(2, 1), s(4, 2)), 0.0);
                }
            }
            Shape::Capsule { radius, length } => {
                put(Vec3::new(0.0, 0.0, -length / 2.0), radius);
                put(Vec3::new(0.0, 0.0, length / 2.0), radius);
            }
            Shape::Cylinder { radius, length } => {
                for k in 0..16 {
                    let a = k as f64 * std::f64::consts::PI / 8.0;
                    for z in [-length / 2.0, length / 2.0] {
                        // Rim points of a circumscribed polygon, so that the points contain the rim.
                        let r = radius / (std::f64::consts::PI / 16.0).cos();
                        put(Vec3::new(r * a.cos(), r * a.sin(), z), 0.0);
                    }
                }
            }
            Shape::Sphere { radius } => put(Vec3::zeros(), radius),
            Shape::Convex { ref points } => {
                for p in points {
                    put(Vec3::new(p[0], p[1], p[2]), 0.0);
                }
            }
            Shape::Mesh { .. } => {}
        }
    }
    out
}

/// Skill expansion with the standard skills and the target's hand.
pub fn expand_stage(
    program: &checked::Program,
    target: &Target,
) -> Result<HandPlan, Vec<Diagnostic>> {
    let skills = SkillLibrary::standard()
        .map_err(|e| vec![Diagnostic::error("lfoc::stdlib::skills", e.to_string())])?;
    expand::expand(program, &skills, &hand_spec(target)).map_err(|e| vec![e.to_diagnostic()])
}

pub fn retarget_stage(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
) -> Result<JointPath, Vec<Diagnostic>> {
    retargeter
        .retarget_from(plan, start)
        .map_err(|e| vec![retarget_diagnostic(program, &e, retargeter.target())])
}

/// A retargeting error as a diagnostic, with the help naming the task parameter to change.
fn retarget_diagnostic(
    program: &checked::Program,
    e: &RetargetError,
    target: &Target,
) -> Diagnostic {
    e.to_diagnostic(parameter_help(program, e, &target.name))
}

/// Which task parameter to change, for a retargeting error.
fn parameter_help(program: &checked::Program, e: &RetargetError, target: &str) -> Option<String> {
    let task = program.tasks.get(e.task?.index)?;
    let params: Vec<String> = task
        .params
        .keys()
        .filter(|k| !matches!(k.as_str(), "laban" | "start" | "end" | "hand"))
        .map(|k| format!("`{k}`"))
        .collect();
    let what = if params.is_empty() {
        "the poses of the objects it acts on".to_string()
    } else {
        format!("its {}", params.join(", "))
    };
    Some(match &*e.kind {
        RetargetErrorKind::Unreachable { at_limit: Some((joint, ..)), .. } => format!(
            "this {} asks for more travel of `{joint}` than {target} has: change {what} so the motion needs less (or split it into shorter tasks)",
            task.spelling
        ),
        RetargetErrorKind::Unreachable { .. } => format!(
            "move this {} within {target}'s reach: change {what}, or place the robot with --base",
            task.spelling
        ),
        RetargetErrorKind::JointFlip { .. } | RetargetErrorKind::Deviation { .. } => format!(
            "the path of this {} passes a singularity of {target}: change {what} so it passes further from it",
            task.spelling
        ),
        RetargetErrorKind::HandMismatch { .. } | RetargetErrorKind::UnknownPosture { .. } => {
            "declare the hand the target carries (`lfoc targets` lists them)".to_string()
        }
        RetargetErrorKind::Ik(_) => return None,
    })
}

/// The joint limits of the timed path: the arm's from the manifest, the fingers' from the
/// hand file (acceleration `FINGER_ACCELERATION_PER_VELOCITY` × velocity).
pub fn joint_limits(target: &Target) -> Vec<JointLimits> {
    let mut limits: Vec<JointLimits> = target
        .joint_names()
        .iter()
        .zip(
            target
                .velocity_limits()
                .iter()
                .zip(target.acceleration_limits()),
        )
        .map(|(name, (&v, &a))| JointLimits {
            name: name.to_string(),
            velocity: v,
            acceleration: a,
        })
        .collect();
    limits.extend(target.hand.joints.iter().map(|j| JointLimits {
        name: j.name.clone(),
        velocity: j.velocity,
        acceleration: FINGER_ACCELERATION_PER_VELOCITY * j.velocity,
    }));
    limits
}

pub fn time_stage(
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
) -> Result<Trajectory, Vec<Diagnostic>> {
    let waypoints: Vec<Waypoint> = path
        .points
        .iter()
        .map(|p| Waypoint {
            q: p.q.clone(),
            stop: p.stop,
        })
        .collect();
    timing::parameterise(&waypoints, &joint_limits(target)).map_err(|e| {
        let waypoint = match &e {
            timing::TimingError::LengthMismatch { waypoint, .. }
            | timing::TimingError::NonFinite { waypoint, .. } => Some(*waypoint),
            _ => None,
        };
        let segment = waypoint.and_then(|w| path.points.get(w)).map(|p| p.segment);
        let mut d = Diagnostic::error(
            "lfoc::timing",
            format!("time parameterisation on {} failed: {e}", target.name),
        );
        if let Some(seg) = segment.and_then(|s| plan.segments.get(s)) {
            d = d.with_label(
                seg.origin.span,
                format!("while timing this {}", seg.task_kind),
            );
        }
        vec![d]
    })
}

/// Spacing (s) of the position-limit samples between two path points (`interval_deviations`):
/// the 1 ms `lfoc verify` samples at.
pub const LIMIT_DT: f64 = 1e-3;

/// How often the pipeline refines the joint path where the timed motion leaves the Cartesian
/// path by more than the bounds, before it reports the deviation as an error.
pub const MAX_REFINEMENTS: usize = 4;

/// Retarget from start variant `start`, lower the transits (`transits::transit_stage`: the
/// start and end `ends` asks for, planned motions where the straight ones collide, resting at
/// their corners as `corners` says), time, and refine until the timed tool motion stays within
/// the deviation bounds: the plan the robot executes (with its start and end segments), the
/// joint path, its trajectory and the largest deviation (m, rad) measured on it. A failure's
/// segment is one of `plan` (without the start segment).
pub(super) fn refine_and_time(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
    (ends, corners): (&Ends, Corners),
) -> Result<(HandPlan, JointPath, Trajectory, (f64, f64)), Failure> {
    let retarget_failure = |e: RetargetError, retargeter: &Retargeter| Failure {
        segment: e.segment,
        timed: false,
        diagnostics: vec![retarget_diagnostic(program, &e, retargeter.target())],
    };
    let path = retargeter
        .retarget_from(plan, start)
        .map_err(|e| retarget_failure(e, retargeter))?;
    // The transit stage adds the start segment when there is a start state.
    let shift = usize::from(ends.start.is_some() && !plan.segments.is_empty());
    let unshift = |mut f: Failure| {
        f.segment = f.segment.saturating_sub(shift);
        f
    };
    let (executed, path) =
        transit_stage(program, retargeter.target(), plan, path, ends, corners).map_err(unshift)?;
    let (path, trajectory, deviation) =
        refine_timed(program, retargeter, &executed, path).map_err(unshift)?;
    Ok((executed, path, trajectory, deviation))
}

/// 1 when `executed` begins with a start segment (`HandPlan::with_start`), else 0: how far its
/// segment indices are from the plan's.
pub(super) fn start_shift(executed: &HandPlan) -> usize {
    usize::from(
        executed
            .segments
            .first()
            .is_some_and(|s| s.step == crate::plan::START_STEP),
    )
}

/// Time `path` and refine it until the timed tool motion stays within the deviation bounds.
fn refine_timed(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    mut path: JointPath,
) -> Result<(JointPath, Trajectory, (f64, f64)), Failure> {
    let retarget_failure = |e: RetargetError, retargeter: &Retargeter| Failure {
        segment: e.segment,
        timed: false,
        diagnostics: vec![retarget_diagnostic(program, &e, retargeter.target())],
    };
    let mut round = 0;
    loop {
        // The grasp postures close on what they grasp, not past it (issue 20, item 2).
        super::closing::close_grasps(program, retargeter.target(), plan, &mut path);
        let trajectory =
            time_stage(retargeter.target(), plan, &path).map_err(|diagnostics| Failure {
                diagnostics,
                segment: 0,
                timed: false,
            })?;
        let deviations = interval_deviations(retargeter, plan, &path, &trajectory);
        let worst = deviations
            .iter()
            .fold((0.0_f64, 0.0_f64), |w, d| (w.0.max(d.1), w.1.max(d.2)));
        let over: Vec<usize> = deviations
            .iter()
            .filter(|d| d.1 > MAX_DEVIATION_POSITION || d.2 > MAX_DEVIATION_ORIENTATION || d.3)
            .map(|d| d.0)
            .collect();
        if over.is_empty() {
            return Ok((path, trajectory, worst));
        }
        if round == MAX_REFINEMENTS {
            let k = over[0];
            let segment = path.points[k + 1].segment;
            let seg = &plan.segments[segment];
            let d = deviations.iter().find(|d| d.0 == k).copied();
            let (position, orientation, beyond) = d.map_or((0.0, 0.0, false), |d| (d.1, d.2, d.3));
            let within =
                position <= MAX_DEVIATION_POSITION && orientation <= MAX_DEVIATION_ORIENTATION;
            let message = if beyond && within {
                format!(
                    "{} ({} step): between two path points the timed motion takes an arm joint past its position limit, still after {MAX_REFINEMENTS} refinements",
                    seg.task_kind, seg.step
                )
            } else {
                format!(
                    "{} ({} step): the timed motion leaves the Cartesian path by {:.4} m and {:.2}° (bounds {} m, {:.1}°) after {MAX_REFINEMENTS} refinements",
                    seg.task_kind, seg.step, position, orientation.to_degrees(), MAX_DEVIATION_POSITION, MAX_DEVIATION_ORIENTATION.to_degrees()
                )
            };
            return Err(Failure {
                segment,
                timed: false,
                diagnostics: vec![Diagnostic::error("lfoc::retarget::deviation", message)
                    .with_label(seg.origin.span, "in this task")
                    .with_help(
                        "the path passes close to a joint limit or a singularity here; move the task's positions or change its direction",
                    )],
            });
        }
        path = retargeter
            .refine(plan, &path, &over)
            .map_err(|e| retarget_failure(e, retargeter))?;
        round += 1;
    }
}

/// Deviation (m, rad) of the timed tool motion from the Cartesian path per interval
/// `k → k + 1` of neighbouring path points in a Cartesian or guarded segment (not a transit
/// moved in joint space, which follows no Cartesian path): the tool pose at a quarter, half and
/// three quarters of the time between them against the nearest of nine samples of the path
/// between their parameters; and whether an arm joint left its position limits at those
/// instants or every `LIMIT_DT` between the points (the splines through points near a limit can
/// overshoot it).
pub fn interval_deviations(
    retargeter: &Retargeter,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
) -> Vec<(usize, f64, f64, bool)> {
    let chain = retargeter.tool_chain();
    let times = trajectory.waypoint_times();
    let dof = path.arm_dof;
    let mut out = Vec::new();
    for k in 0..path.points.len().saturating_sub(1) {
        let next = &path.points[k + 1];
        let motion = &plan.segments[next.segment].motion;
        if path_pose(motion, 0.0).is_none() || path.in_joint_space(next.segment) {
            continue;
        }
        let sa = if path.points[k].segment == next.segment {
            path.points[k].s
        } else {
            0.0
        };
        let samples: Vec<Pose> = (0..=8)
            .filter_map(|j| path_pose(motion, sa + (next.s - sa) * j as f64 / 8.0))
            .collect();
        let (ta, tb) = (times[k], times[k + 1]);
        let mut worst = (0.0_f64, 0.0_f64);
        let mut beyond = false;
        // The position limits every `LIMIT_DT`: past a limit between these instants a joint is
        // at most `a (LIMIT_DT / 2)² / 2` (0.2 µrad at 1.5 rad/s²), below what anyone measures.
        let steps = ((tb - ta) / LIMIT_DT).ceil().max(1.0) as usize;
        beyond |= (1..steps).any(|i| {
            let (q, _, _) = trajectory.sample(ta + (tb - ta) * i as f64 / steps as f64);
            !chain.within_limits(&q[..dof], 0.0)
        });
        for f in [0.25, 0.5, 0.75] {
            let (q, _, _) = trajectory.sample(ta + f * (tb - ta));
            beyond |= !chain.within_limits(&q[..dof], 0.0);
            let got = retargeter.world_from_tool(&q[..dof]);
            let nearest = samples
                .iter()
                .map(|p| ((p.translation.vector - got.translation.vector).norm(), p))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((d, p)) = nearest {
                worst.0 = worst.0.max(d);
                worst.1 = worst.1.max(p.rotation.angle_to(&got.rotation));
            }
        }
        out.push((k, worst.0, worst.1, beyond));
    }
    out
}

/// Check the timed trajectory against the program's scene and the robot itself
/// (`collision::check`, over the timeline built from the plan and the instant each segment ends
/// on the trajectory): the clearance summary, or every collision as a diagnostic on its task.
pub fn collision_stage(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
    until: Until,
) -> Result<ClearanceReport, (Vec<Diagnostic>, usize)> {
    let world = CollisionWorld::new(&program.scene)
        .map_err(|e| (CollisionError::Scene(e).to_diagnostics(), 0))?;
    let waypoint_segments: Vec<usize> = path.points.iter().map(|p| p.segment).collect();
    let ends = segment_end_times(
        plan.segments.len(),
        &waypoint_segments,
        trajectory.waypoint_times(),
    );
    let timeline = Timeline::from_plan(program, plan, &ends, &world).map_err(|e| {
        // The plan and the trajectory come from the same program: this is a compiler bug.
        let d = Diagnostic::error(
            "lfoc::collision::timeline",
            format!("cannot build the collision timeline: {e}"),
        );
        (vec![d], 0)
    })?;
    // The whole trajectory: the fingers' shapes follow the hand joints.
    collision::check_until(&world, target, trajectory, &timeline, until).map_err(|e| {
        let segment = match &e {
            CollisionError::Collisions(list) => list.iter().map(|c| c.segment).min().unwrap_or(0),
            _ => 0,
        };
        let diagnostics = match &e {
            CollisionError::Collisions(list) if until == Until::FirstCollision => list
                .first()
                .map(|c| c.to_first_diagnostic())
                .into_iter()
                .collect(),
            _ => e.to_diagnostics(),
        };
        (diagnostics, segment)
    })
}

/// The contacts the task allows in each segment of `plan` (the collision timeline's
/// allowances, which depend on the program and the plan only, so they are the same on every
/// robot), one line each, as `--emit hand-plan` prints them after the plan.
pub fn allowed_contacts_text(
    program: &checked::Program,
    plan: &HandPlan,
) -> Result<String, Vec<Diagnostic>> {
    use std::fmt::Write as _;
    let world = CollisionWorld::new(&program.scene)
        .map_err(|e| CollisionError::Scene(e).to_diagnostics())?;
    // The allowances do not depend on time: any non-decreasing ends will do.
    let ends = vec![0.0; plan.segments.len()];
    let timeline = Timeline::from_plan(program, plan, &ends, &world).map_err(|e| {
        vec![Diagnostic::error(
            "lfoc::collision::timeline",
            format!("cannot build the collision timeline: {e}"),
        )]
    })?;
    let name = |body: &collision::Body| match world.body(body) {
        Some(b) => b.named.to_string(),
        None if *body == collision::Body::hand() => "the hand".to_string(),
        None => format!("{body:?}"),
    };
    let mut out = String::new();
    for iv in &timeline.intervals {
        for ((a, b), allowance) in &iv.allowed {
            let depth = if allowance.depth.is_finite() {
                format!("up to {:.4} m", allowance.depth)
            } else {
                "any depth".to_string()
            };
            let _ = writeln!(
                out,
                "allowed seg {} {}: {} ~ {} ({}, {depth})",
                iv.segment,
                iv.label,
                name(a),
                name(b),
                allowance.why
            );
        }
    }
    Ok(out)
}

/// The trajectory of the first `dof` joints (the arm chain). The collision check takes the
/// whole trajectory (the fingers' shapes follow the hand joints); given this one, it holds the
/// fingers at the open posture.
pub fn arm_trajectory(trajectory: &Trajectory, dof: usize) -> Trajectory {
    let pieces = trajectory
        .pieces()
        .iter()
        .map(|p| crate::trajectory::Piece {
            start: p.start,
            duration: p.duration,
            joints: p.joints[..dof].to_vec(),
        })
        .collect();
    let (rest, _, _) = trajectory.sample(trajectory.duration());
    Trajectory::new(
        trajectory.joint_names()[..dof].to_vec(),
        trajectory.waypoint_times().to_vec(),
        pieces,
        rest[..dof].to_vec(),
    )
}

/// The hand's contact-sensing finger joints (the guarded stop condition of the output).
pub(crate) fn contact_joint_names(target: &Target) -> Vec<String> {
    target
        .hand
        .contact_joints()
        .iter()
        .map(|s| s.to_string())
        .collect()
}

#[allow(clippy::too_many_arguments)]
pub fn emit_stage(
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
    deviation: (f64, f64),
    clearance: &ClearanceReport,
    options: &Options,
) -> String {
    let contact = contact_joint_names(target);
    let lowered = Lowered {
        plan,
        path,
        trajectory,
        deviation,
        clearance,
        contact_joints: &contact,
        base_frame: &target.chain.base_link,
    };
    emit::emit(&lowered, options.format, options.joints)
}

/// The first robot-aware check: every hand the program names has an arm on the target. The
/// checker knows no robot, so `hand left` on a target whose chain is its right arm is caught
/// here, before expansion, naming the arm the target has. `hands` are the program's hands,
/// `true` for left, each with the span of its word when the source is at hand.
pub fn arm_stage(
    target: &Target,
    hands: &[(bool, Option<lfoc_core::span::Span>)],
) -> Result<(), Vec<Diagnostic>> {
    let side = target.arm_side;
    let problems: Vec<Diagnostic> = hands
        .iter()
        .filter(|(left, _)| !side.performs(*left))
        .map(|&(left, span)| {
            let wanted = if left { "left" } else { "right" };
            let mut d = Diagnostic::error(
                "lfoc::target::no-arm-for-hand",
                format!(
                    "`hand {wanted}`: the target `{}` has no {wanted} arm; its one planned arm \
                     is the {} arm (chain {} → {})",
                    target.name,
                    side.name(),
                    target.chain.base_link,
                    target.chain.tip_link
                ),
            )
            .with_help(format!(
                "write `hand {}` if that hand can do the task, or compile for a target whose \
                 arm performs a {wanted} hand (`lfoc targets` lists each target's arm; the \
                 manifest's `[chain] arm` says which it is)",
                side.name()
            ));
            if let Some(span) = span {
                d = d.with_label(span, format!("the {wanted} hand"));
            }
            d
        })
        .collect();
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems)
    }
}
