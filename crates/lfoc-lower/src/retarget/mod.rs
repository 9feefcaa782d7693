//! Retargeting is a function `(plan::HandPlan, robot::Target) -> plan::JointPath`: it puts the
//! robot-agnostic hand plan onto one robot's joints, or says with numbers which point of which
//! task it cannot reach.
//!
//! # Algorithm
//!
//! 1. **First configuration.** The plan's initial tool pose is solved by IK on the chain from
//!    the robot base to the hand's tool frame. When the plan carries a demonstrated
//!    Labanotation (`HandPlan::demonstrated`; the first segment steers toward the first task's
//!    that has one, `HandPlan::posture_of_segment`), the arm posture is a secondary objective,
//!    not a box: the tool reaches the pose exactly and the limb directions come as close as they
//!    can to the symbols' directions (`robot::laban::PostureGoal`, the body-role division of
//!    lfo_theory.md §4: the joints that turn the upper arm and forearm follow the demonstration,
//!    the others meet the pose). The pose is solved from several seeds: the configuration that
//!    best matches the posture regardless of the tool (`PostureGoal::posture_only`), mid-range,
//!    and the first `POSTURE_SEEDS` points of [`start_seed`]'s sequence; the distinct solutions
//!    are ranked by the posture cost, and the best `POSTURE_DESCENTS` descend it along the
//!    chain's self-motion (`IkSolver::improve_posture`, null-space projected gradient). On a
//!    6-DOF arm there is no self-motion, and the ranking chooses the branch (elbow up or down,
//!    wrist flip, shoulder front or back). Start variant `k` is the `k`-th best distinct
//!    solution (further variants: the `k`-th seed alone). Without a Labanotation the solve
//!    starts mid-range (variant `k`: the `k`-th seed).
//! 2. **Cartesian segments** are cut into `n = max(⌈L / 5 cm⌉, ⌈θ / 10°⌉, 1)` equal pieces of
//!    path parameter (`L` the tool-origin path length, `θ` the turn). Each piece end is solved
//!    seeded from the previous solution. The piece is accepted when (a) no joint moves by more
//!    than `MAX_JOINT_STEP` (0.35 rad or 5 cm), and (b) the straight joint-space line between the
//!    two configurations stays within `MAX_DEVIATION_POSITION` (5 mm) and
//!    `MAX_DEVIATION_ORIENTATION` (2°) of the Cartesian path, checked by forward kinematics at a
//!    quarter, half and three quarters of the piece against `CartesianMotion::pose_at` at the
//!    same parameter. Otherwise the piece is halved and both halves are solved afresh, the
//!    second seeded from the first's end (so a point that landed on another IK branch is
//!    re-solved from its neighbour), down to `MAX_DEPTH` halvings; a piece still failing there
//!    is a `JointFlip` or `Deviation` error. On a redundant arm each solved point then takes
//!    one step of at most `PULL_STEP` (0.05 rad, halved with each halving of the piece) along
//!    the self-motion toward the segment's demonstrated posture, so the configurational joints
//!    do not drift between a grasp and its release.
//! 3. **Guarded descents** are the straight line from their start to the nominal landing, with a
//!    point at each precomputed 5 mm goal (pieces checked as above); the configurations at the
//!    goals are kept in `JointPath::guarded` for the emitter.
//! 4. **Posture changes** add one point: the arm where it is, the fingers at the target
//!    posture (values from the target's hand file).
//! 5. **Continuous joints** are unwrapped after every solve: `q = q_prev + wrap(q − q_prev)`.
//! 6. **Stops** are set at both ends of the path and wherever the plan's segments rest.
//! 7. **Measured.** For every task with a Labanotation, the arm at the task's last point is
//!    read against it (`JointPath::laban`: per limb the symbol reached, the angle from the
//!    demonstrated direction, whether it is in the cell); `JointPath::laban_respected` is true
//!    when every limb is in its cell at every such task.
//! 8. **Repeated poses.** Every tool pose solved in a run is remembered with its configuration
//!    (the first solution of a pose wins). A pose met again (cycle k of a repeated program) is
//!    first tried with that configuration, under the same step and deviation checks, and only
//!    solved from its neighbour when they fail; so a repeated cycle repeats its configurations
//!    instead of drifting along the null space of a redundant arm into a singularity.
//! 9. **Transits** (the plan's moves into a grasp after a release, `GraspRolls::transit`) carry
//!    nothing and no task fixes their path: when the transit's end pose was solved before, it
//!    is the joint-space line to that configuration; otherwise the plan's Cartesian line as in
//!    step 2, and where that cannot be followed, the joint-space line to the end pose solved
//!    from the start (`JointPath::transits` says which). The pipeline's transit stage checks
//!    them for collisions and plans the ones that collide.
//!
//! An unreachable point reports the best residual of the solver; when following the path from
//! the previous point ends with a joint pinned at a limit, that joint is named (the program asks
//! for more range than the robot has).

mod error;
mod path;
mod posture;
mod transit;

pub use error::{RetargetError, RetargetErrorKind};
pub use path::path_pose;

use crate::plan::{
    GuardedJoints, HandPlan, JointPath, JointPoint, JointSegment, Motion, Segment, TransitPath,
};
use lfoc_check::checked::TaskOrigin;
use lfoc_core::geometry::{Pose, Translation3};
use lfoc_core::laban::LabanDirection;
use lfoc_robot::chain::Chain;
use lfoc_robot::ik::{IkError, IkSolver};
use lfoc_robot::target::Target;

/// Longest piece of a Cartesian path between two IK points (m).
pub const MAX_PIECE_LENGTH: f64 = 0.05;
/// Largest turn of the tool between two IK points (rad, 10°).
pub const MAX_PIECE_ROTATION: f64 = 0.174_532_925_199_432_95;
/// Largest deviation of joint-space interpolation from the Cartesian path (m, and rad = 2°).
pub const MAX_DEVIATION_POSITION: f64 = 0.005;
pub const MAX_DEVIATION_ORIENTATION: f64 = 0.034_906_585_039_886_59;
/// Retargeting holds the straight joint-space line to this fraction of the deviation bounds:
/// time parameterisation joins the points by splines, not lines, and the rest of the bound is
/// theirs (the compile pipeline measures the timed motion and refines where it is exceeded).
pub const PLANNING_FRACTION: f64 = 0.5;
/// Bound on the change of one joint between neighbouring points (rad for rotary joints).
pub const MAX_JOINT_STEP: f64 = 0.35;
/// The same bound for prismatic joints (m).
pub const MAX_PRISMATIC_STEP: f64 = 0.05;
/// IK keeps every limited joint this far inside its limits (rad or m), so that the splines
/// through the points cannot overshoot a limit the points sit on.
pub const LIMIT_MARGIN: f64 = 1e-3;
/// Halvings of a piece before it is declared a flip or a deviation (5 cm / 2¹⁰ ≈ 0.05 mm).
pub const MAX_DEPTH: u32 = 10;
/// Seeds of the first configuration besides the demonstrated posture and mid-range: the first
/// points of [`start_seed`]'s sequence.
const POSTURE_SEEDS: usize = 6;
/// Restarts of each of those solves (a seed that does not lead to the pose is one of many).
const POSTURE_SEED_RESTARTS: usize = 2;
/// How many of the distinct first configurations, best first, are descended toward the posture.
const POSTURE_DESCENTS: usize = 2;
/// Largest joint change (rad) of the pull toward the demonstrated posture at one path point
/// (halved with each halving of the piece, so that a piece's pull shrinks with its length).
const PULL_STEP: f64 = 0.05;
/// Two first configurations closer than this in every joint (rad or m) are the same.
const DISTINCT: f64 = 1e-2;
/// Restarts allowed when solving a path point from its neighbour: a restart lands on a random
/// branch, which the step bound rejects, so many are useless.
const PATH_RESTARTS: usize = 20;

/// The `k`-th seed (k ≥ 1) of the other first configurations: joint `j` at the fraction
/// `frac(0.5 + k·α_j)` of its range (`inner`; ±π for continuous joints), with `α_j` the
/// fractional parts of the square roots of the primes (a Weyl sequence: deterministic, and its
/// points spread over the whole box).
pub fn start_seed(inner: &[(f64, f64)], k: usize) -> Vec<f64> {
    const PRIMES: [f64; 12] = [2., 3., 5., 7., 11., 13., 17., 19., 23., 29., 31., 37.];
    inner
        .iter()
        .enumerate()
        .map(|(j, &(lo, hi))| {
            let (lo, hi) = if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            };
            let alpha = PRIMES[j % PRIMES.len()].sqrt().fract();
            let f = (0.5 + k as f64 * alpha).fract();
            lo + f * (hi - lo)
        })
        .collect()
}

/// Retarget `plan` onto `target` (prepares a [`Retargeter`]; reuse one for many plans).
pub fn retarget(plan: &HandPlan, target: &Target) -> Result<JointPath, RetargetError> {
    Retargeter::new(target.clone())?.retarget(plan)
}

/// What retargeting prepares once per target: the chain to the tool frame, the IK solver and
/// (on first need) the Labanotation ranges.
pub struct Retargeter {
    target: Target,
    chain: Chain,
    solver: IkSolver,
    base_from_world: Pose,
    /// The joint limits shrunk by `LIMIT_MARGIN` (continuous joints unbounded).
    inner: Vec<(f64, f64)>,
    /// Whether path points are pulled toward the demonstrated posture (on by default; the
    /// lowering search turns it off as its fallback, see `pipeline::choose`).
    pull_posture: bool,
    /// Every tool pose solved in the current run with its arm configuration, the first solution
    /// of a pose first: a pose visited again starts from it (step 8 of the module doc).
    seen: Vec<(Pose, Vec<f64>)>,
}

/// Two tool poses closer than this (m, and rad) are the same pose to `Retargeter::recall`.
pub const SAME_POSE: f64 = 1e-9;

/// The outcome of the checks on one piece (`Retargeter::piece_check`).
struct PieceCheck {
    /// The joint that moves most relative to its bound, its step and the bound.
    joint: usize,
    step: f64,
    bound: f64,
    /// Deviation (m, rad) of the joint-space line from the Cartesian path.
    position: f64,
    orientation: f64,
    ok: bool,
}

/// The state of one retargeting run.
struct Run<'p> {
    points: Vec<JointPoint>,
    /// The demonstrated posture this segment steers toward (`HandPlan::posture_of_segment`).
    posture: Option<(LabanDirection, LabanDirection)>,
    max_deviation: (f64, f64),
    seg_index: usize,
    seg: &'p Segment,
}

impl Retargeter {
    /// Turn the pull of path points toward the demonstrated posture on or off; returns the
    /// previous setting. The first configuration follows the posture either way.
    pub fn set_posture_pull(&mut self, on: bool) -> bool {
        std::mem::replace(&mut self.pull_posture, on)
    }

    pub fn new(target: Target) -> Result<Self, RetargetError> {
        let mut chain = target.chain.clone();
        chain.last_from_tip *= target.tip_from_tool();
        let solver = IkSolver::new(&chain).map_err(|e| whole_target(e.to_string()))?;
        let inner = chain
            .joints
            .iter()
            .map(|j| {
                if !j.is_limited() {
                    (f64::NEG_INFINITY, f64::INFINITY)
                } else if j.upper - j.lower > 4.0 * LIMIT_MARGIN {
                    (j.lower + LIMIT_MARGIN, j.upper - LIMIT_MARGIN)
                } else {
                    (j.lower, j.upper)
                }
            })
            .collect();
        Ok(Retargeter {
            pull_posture: true,
            inner,
            base_from_world: target.world_from_base.inverse(),
            target,
            chain,
            solver,
            seen: Vec::new(),
        })
    }

    pub fn target(&self) -> &Target {
        &self.target
    }

    /// The chain from the robot base to the hand's tool frame.
    pub fn tool_chain(&self) -> &Chain {
        &self.chain
    }

    /// World pose of the tool frame at arm configuration `q` (arm joints only, or more).
    pub fn world_from_tool(&self, q: &[f64]) -> Pose {
        self.target.world_from_base * self.chain.base_from_tip(&q[..self.chain.dof()])
    }

    pub fn retarget(&mut self, plan: &HandPlan) -> Result<JointPath, RetargetError> {
        self.retarget_from(plan, 0)
    }

    /// [`Retargeter::retarget`] from another first configuration: `start = 0` is the rule of
    /// step 1 of the module doc; `start = k > 0` solves the first pose from the `k`-th point of
    /// a fixed low-discrepancy sequence over the joint ranges ([`start_seed`]), which lands on
    /// another IK branch when there is one. Deterministic for each `k`.
    pub fn retarget_from(
        &mut self,
        plan: &HandPlan,
        variant: usize,
    ) -> Result<JointPath, RetargetError> {
        let hand = self.target.hand.clone();
        if plan.hand_model != hand.name {
            return Err(whole_plan(
                plan,
                RetargetErrorKind::HandMismatch {
                    plan: plan.hand_model.clone(),
                    target: hand.name.clone(),
                },
            ));
        }
        let dof = self.chain.dof();
        let fingers = self.posture(plan, &plan.initial_posture, 0)?;
        let q0 = self.first_configuration(plan, variant)?;
        self.seen.clear();
        self.remember(&plan.initial_pose, &q0);
        let transit_segments = plan.transit_segments();
        let mut transits = Vec::new();
        let mut joint_names: Vec<String> = self
            .chain
            .joint_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        joint_names.extend(hand.joint_names().iter().map(|s| s.to_string()));
        let mut start = q0;
        start.extend_from_slice(&fingers);
        let mut points = vec![JointPoint {
            q: start,
            stop: true,
            segment: 0,
            s: 0.0,
        }];
        let mut segments = Vec::with_capacity(plan.segments.len());
        let mut guarded = Vec::new();
        let mut max_deviation = (0.0_f64, 0.0_f64);
        for (i, seg) in plan.segments.iter().enumerate() {
            let first = points.len() - 1;
            points[first].stop |= seg.rest_at_start;
            let mut run = Run {
                points,
                posture: plan
                    .posture_of_segment(i)
                    .map(|d| (d.laban.upper_arm, d.laban.forearm)),
                max_deviation,
                seg_index: i,
                seg,
            };
            match &seg.motion {
                Motion::Cartesian(m) if transit_segments.contains(&i) => {
                    let how = self.transit(&mut run, m)?;
                    transits.push(TransitPath {
                        segment: i,
                        how,
                        via: 0,
                        samples: 0,
                    });
                }
                Motion::Cartesian(m) => {
                    let n = self.pieces(m);
                    let pose_at = |s: f64| m.pose_at(s);
                    for k in 1..=n {
                        let sa = (k - 1) as f64 / n as f64;
                        let sb = k as f64 / n as f64;
                        self.advance(&mut run, &pose_at, sa, sb, 0)?;
                    }
                }
                Motion::Guarded(g) => {
                    let landing = seg.motion.end();
                    let travel = landing.translation.vector - g.start.translation.vector;
                    let total = travel.norm();
                    let start = g.start;
                    let pose_at = |s: f64| {
                        Pose::from_parts(
                            Translation3::from(start.translation.vector + travel * s),
                            start.rotation,
                        )
                    };
                    let mut steps = Vec::with_capacity(g.steps.len());
                    let mut sa = 0.0;
                    for goal in &g.steps {
                        let along = (goal.translation.vector - start.translation.vector).norm();
                        let sb = if total > 0.0 {
                            (along / total).min(1.0)
                        } else {
                            1.0
                        };
                        self.advance(&mut run, &pose_at, sa, sb, 0)?;
                        steps.push(run.points[run.points.len() - 1].q.clone());
                        sa = sb;
                    }
                    guarded.push(GuardedJoints { segment: i, steps });
                }
                Motion::Posture(p) => {
                    let to = self.posture(plan, &p.to, i)?;
                    let last = run.points.len() - 1;
                    run.points[last].stop = true;
                    let mut q = run.points[last].q.clone();
                    q[dof..].copy_from_slice(&to);
                    run.points.push(JointPoint {
                        q,
                        stop: true,
                        segment: i,
                        s: 1.0,
                    });
                }
            }
            points = run.points;
            max_deviation = run.max_deviation;
            let last = points.len() - 1;
            points[last].stop |= seg.rest_at_end;
            segments.push(JointSegment { first, last });
        }
        let last = points.len() - 1;
        points[last].stop = true;
        let laban = self.agreement(plan, &points, &segments);
        Ok(JointPath {
            target: self.target.name.clone(),
            start: variant,
            joint_names,
            arm_dof: dof,
            points,
            segments,
            guarded,
            max_deviation,
            laban_respected: !laban.is_empty() && laban.iter().all(|a| a.in_cells()),
            laban,
            transits,
        })
    }

    fn error(&self, run: &Run, kind: RetargetErrorKind) -> RetargetError {
        RetargetError {
            task: Some(run.seg.origin),
            task_kind: run.seg.task_kind.clone(),
            segment: run.seg_index,
            step: run.seg.step.clone(),
            kind: Box::new(kind),
        }
    }
}

fn unreachable_kind(
    e: IkError,
    want: &Pose,
    s: f64,
    at_limit: Option<(String, f64, f64, f64)>,
) -> RetargetErrorKind {
    match e {
        IkError::NotReached {
            position_error,
            orientation_error,
            ..
        } => RetargetErrorKind::Unreachable {
            point: want.translation.vector,
            s,
            position_error,
            orientation_error,
            at_limit,
        },
        other => RetargetErrorKind::Ik(other.to_string()),
    }
}

fn whole_target(reason: String) -> RetargetError {
    RetargetError {
        task: None,
        task_kind: String::new(),
        segment: 0,
        step: String::new(),
        kind: Box::new(RetargetErrorKind::Ik(reason)),
    }
}

fn whole_plan(plan: &HandPlan, kind: RetargetErrorKind) -> RetargetError {
    let first: Option<TaskOrigin> = plan.segments.first().map(|s| s.origin);
    RetargetError {
        task: first,
        task_kind: plan
            .segments
            .first()
            .map_or(String::new(), |s| s.task_kind.clone()),
        segment: 0,
        step: plan
            .segments
            .first()
            .map_or(String::new(), |s| s.step.clone()),
        kind: Box::new(kind),
    }
}
