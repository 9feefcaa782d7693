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
mod transit;

pub use error::{RetargetError, RetargetErrorKind};

use crate::plan::{
    GuardedJoints, HandPlan, JointPath, JointPoint, JointSegment, LabanAgreement, Motion, Segment,
    TransitPath,
};
use lfoc_check::checked::TaskOrigin;
use lfoc_core::geometry::{Pose, Translation3};
use lfoc_core::laban::LabanDirection;
use lfoc_robot::chain::{Chain, JointKind};
use lfoc_robot::ik::posture::{Posture, PostureBudget};
use lfoc_robot::ik::{self, IkBudget, IkError, IkRequest, IkSolver};
use lfoc_robot::laban::PostureGoal;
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

    /// The arm against every task's demonstrated Labanotation, at the task's last point.
    fn agreement(
        &self,
        plan: &HandPlan,
        points: &[JointPoint],
        segments: &[JointSegment],
    ) -> Vec<LabanAgreement> {
        let dof = self.chain.dof();
        plan.demonstrated
            .iter()
            .filter_map(|d| {
                let seg = plan.last_segment_of_task(d.origin.index)?;
                let point = segments.get(seg)?.last;
                let q = &points.get(point)?.q[..dof];
                let pair = (d.laban.upper_arm, d.laban.forearm);
                let (upper_arm, forearm) = self.target.arm.read(&self.target.chain, q, pair);
                Some(LabanAgreement {
                    origin: d.origin,
                    point,
                    upper_arm,
                    forearm,
                })
            })
            .collect()
    }

    fn posture(
        &self,
        plan: &HandPlan,
        name: &str,
        segment: usize,
    ) -> Result<Vec<f64>, RetargetError> {
        let hand = &self.target.hand;
        hand.posture(name).map(|p| p.to_vec()).ok_or_else(|| {
            let mut e = whole_plan(
                plan,
                RetargetErrorKind::UnknownPosture {
                    posture: name.to_string(),
                    hand: hand.name.clone(),
                },
            );
            if let Some(seg) = plan.segments.get(segment) {
                e.task = Some(seg.origin);
                e.task_kind = seg.task_kind.clone();
                e.segment = segment;
                e.step = seg.step.clone();
            }
            e
        })
    }

    /// The first arm configuration (step 1 of the module doc).
    fn first_configuration(
        &mut self,
        plan: &HandPlan,
        start: usize,
    ) -> Result<Vec<f64>, RetargetError> {
        let base_from_tool = self.base_from_world * plan.initial_pose;
        let mid = self.chain.mid_range();
        let fail = |e: IkError, plan: &HandPlan| -> RetargetError {
            let seg = plan.segments.first();
            RetargetError {
                task: seg.map(|s| s.origin),
                task_kind: seg.map_or(String::new(), |s| s.task_kind.clone()),
                segment: 0,
                step: seg.map_or("start".to_string(), |s| s.step.clone()),
                kind: Box::new(unreachable_kind(e, &plan.initial_pose, 0.0, None)),
            }
        };
        let plain = |this: &mut Self, seed: &[f64]| {
            let mut request = IkRequest::new(base_from_tool, seed);
            request.ranges = Some(&this.inner);
            this.solver.solve(&request).map(|s| s.q)
        };
        let Some(pair) = plan
            .posture_of_segment(0)
            .map(|d| (d.laban.upper_arm, d.laban.forearm))
        else {
            let seed = if start > 0 {
                start_seed(&self.inner, start)
            } else {
                mid
            };
            return plain(self, &seed).map_err(|e| fail(e, plan));
        };
        let candidates = self.posture_candidates(base_from_tool, pair);
        if let Some((_, q)) = candidates.get(start) {
            return Ok(q.clone());
        }
        // Fewer distinct solutions than the variant asks for: the plain seed sequence, which
        // lands elsewhere when there is an elsewhere.
        let seed = if start > 0 {
            start_seed(&self.inner, start)
        } else {
            let goal = PostureGoal::new(&self.target.chain, &self.target.arm, pair);
            goal.posture_only(&mid, &self.inner)
        };
        plain(self, &seed).map_err(|e| fail(e, plan))
    }

    /// The distinct configurations reaching `base_from_tool` found from the demonstrated
    /// posture's seeds (step 1 of the module doc), each descended toward the posture, best
    /// first: `(cost, q)`.
    fn posture_candidates(
        &mut self,
        base_from_tool: Pose,
        pair: (LabanDirection, LabanDirection),
    ) -> Vec<(f64, Vec<f64>)> {
        let goal = PostureGoal::new(&self.target.chain, &self.target.arm, pair);
        let mid = self.chain.mid_range();
        let mut seeds = vec![goal.posture_only(&mid, &self.inner), mid];
        seeds.extend((1..=POSTURE_SEEDS).map(|k| start_seed(&self.inner, k)));
        let mut found: Vec<(f64, Vec<f64>)> = Vec::new();
        for seed in &seeds {
            let mut request = IkRequest::new(base_from_tool, seed);
            request.ranges = Some(&self.inner);
            request.budget = IkBudget {
                max_restarts: POSTURE_SEED_RESTARTS,
                ..IkBudget::default()
            };
            if let Ok(solution) = self.solver.solve(&request) {
                found.push((goal.cost(&solution.q), solution.q));
            }
        }
        sort_distinct(&mut found);
        // Descend from the most promising few; the rest keep their cost.
        for entry in found.iter_mut().take(POSTURE_DESCENTS) {
            let mut request = IkRequest::new(base_from_tool, &entry.1);
            request.ranges = Some(&self.inner);
            if let Ok(better) =
                self.solver
                    .improve_posture(&request, &entry.1, &goal, PostureBudget::default())
            {
                *entry = (better.1, better.0);
            }
        }
        sort_distinct(&mut found);
        found
    }

    /// Extend the run from its last point (at `sa`) to `sb`, halving the piece as step 2 of the
    /// module doc says.
    fn advance(
        &mut self,
        run: &mut Run,
        pose_at: &dyn Fn(f64) -> Pose,
        sa: f64,
        sb: f64,
        depth: u32,
    ) -> Result<(), RetargetError> {
        let dof = self.chain.dof();
        let previous = run.points[run.points.len() - 1].q.clone();
        let qa = &previous[..dof];
        let want = pose_at(sb);
        // A pose seen before is first tried with the configuration it had then, so that a
        // repeated cycle repeats its configurations instead of drifting along the null space
        // (step 8 of the module doc; that configuration was pulled toward the posture already).
        let recalled = self
            .recall(&want)
            .map(|q| self.unwrapped(qa, q))
            .map(|q| {
                let check = self.piece_check(qa, &q, pose_at, sa, sb);
                (q, check)
            })
            .filter(|(_, check)| check.ok);
        let (qb, check) = match recalled {
            Some(found) => found,
            None => {
                let qb = self.solve_from(qa, &want).map_err(|e| {
                    let at_limit = self.limit_pinning(qa, &want);
                    self.error(run, unreachable_kind(e, &want, sb, at_limit))
                })?;
                let qb = match run.posture {
                    Some(pair) if self.pull_posture => {
                        self.pull_toward(pair, &want, qb, PULL_STEP * 0.5f64.powi(depth as i32))
                    }
                    _ => qb,
                };
                let check = self.piece_check(qa, &qb, pose_at, sa, sb);
                (qb, check)
            }
        };
        let PieceCheck {
            joint,
            step,
            bound,
            position,
            orientation,
            ok,
        } = check;
        if ok {
            self.remember(&want, &qb);
            run.max_deviation.0 = run.max_deviation.0.max(position);
            run.max_deviation.1 = run.max_deviation.1.max(orientation);
            let mut q = qb;
            q.extend_from_slice(&previous[dof..]);
            run.points.push(JointPoint {
                q,
                stop: false,
                segment: run.seg_index,
                s: sb,
            });
            return Ok(());
        }
        if depth >= MAX_DEPTH {
            let kind = if step > bound {
                RetargetErrorKind::JointFlip {
                    joint: self.chain.joints[joint].name.clone(),
                    step,
                    bound,
                    s: sb,
                }
            } else {
                RetargetErrorKind::Deviation {
                    position,
                    orientation,
                    s: sb,
                }
            };
            return Err(self.error(run, kind));
        }
        let sm = 0.5 * (sa + sb);
        self.advance(run, pose_at, sa, sm, depth + 1)?;
        self.advance(run, pose_at, sm, sb, depth + 1)
    }

    /// The step and deviation checks of step 2 of the module doc on the piece `qa → qb`.
    fn piece_check(
        &self,
        qa: &[f64],
        qb: &[f64],
        pose_at: &dyn Fn(f64) -> Pose,
        sa: f64,
        sb: f64,
    ) -> PieceCheck {
        let (joint, step, bound) = self.largest_step(qa, qb);
        let (position, orientation) = if step <= bound {
            self.deviation(qa, qb, pose_at, sa, sb)
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        let ok = step <= bound
            && position <= PLANNING_FRACTION * MAX_DEVIATION_POSITION
            && orientation <= PLANNING_FRACTION * MAX_DEVIATION_ORIENTATION;
        PieceCheck {
            joint,
            step,
            bound,
            position,
            orientation,
            ok,
        }
    }

    /// `path` with one more point in the middle (by path parameter) of each interval
    /// `k → k + 1` named in `intervals`, solved seeded from point `k`: what the compile pipeline
    /// asks for where the timed motion leaves the Cartesian path by more than the bounds.
    /// Intervals inside posture changes are ignored.
    pub fn refine(
        &mut self,
        plan: &HandPlan,
        path: &JointPath,
        intervals: &[usize],
    ) -> Result<JointPath, RetargetError> {
        let dof = self.chain.dof();
        let mut points = Vec::with_capacity(path.points.len() + intervals.len());
        let mut new_index = Vec::with_capacity(path.points.len());
        for (k, point) in path.points.iter().enumerate() {
            new_index.push(points.len());
            points.push(point.clone());
            if !intervals.contains(&k) || k + 1 >= path.points.len() {
                continue;
            }
            let next = &path.points[k + 1];
            let seg_index = next.segment;
            let seg = &plan.segments[seg_index];
            let sa = if point.segment == seg_index {
                point.s
            } else {
                0.0
            };
            let sm = 0.5 * (sa + next.s);
            let Some(want) = path_pose(&seg.motion, sm) else {
                continue;
            };
            let q = self
                .solve_from(&point.q[..dof], &want)
                .map_err(|e| RetargetError {
                    task: Some(seg.origin),
                    task_kind: seg.task_kind.clone(),
                    segment: seg_index,
                    step: seg.step.clone(),
                    kind: Box::new(unreachable_kind(e, &want, sm, None)),
                })?;
            let mut full = q;
            full.extend_from_slice(&next.q[dof..]);
            points.push(JointPoint {
                q: full,
                stop: false,
                segment: seg_index,
                s: sm,
            });
        }
        let segments = path
            .segments
            .iter()
            .map(|s| JointSegment {
                first: new_index[s.first],
                last: new_index[s.last],
            })
            .collect();
        Ok(JointPath {
            points,
            segments,
            ..path.clone()
        })
    }

    /// One step (at most `max_step` per joint) of `q`, which reaches `world_from_tool`, along the
    /// self-motion toward the demonstrated `pair` (step 2 of the module doc); `q` itself when no
    /// step helps or the chain has no self-motion.
    fn pull_toward(
        &mut self,
        pair: (LabanDirection, LabanDirection),
        world_from_tool: &Pose,
        q: Vec<f64>,
        max_step: f64,
    ) -> Vec<f64> {
        if self.chain.dof() <= 6 {
            return q;
        }
        let goal = PostureGoal::new(&self.target.chain, &self.target.arm, pair);
        let mut request = IkRequest::new(self.base_from_world * world_from_tool, &q);
        request.ranges = Some(&self.inner);
        let budget = PostureBudget { steps: 1, max_step };
        let Ok((mut pulled, _)) = self.solver.improve_posture(&request, &q, &goal, budget) else {
            return q;
        };
        for (j, joint) in self.chain.joints.iter().enumerate() {
            if joint.kind == JointKind::Continuous {
                pulled[j] = q[j] + ik::wrap_angle(pulled[j] - q[j]);
            }
        }
        pulled
    }

    /// IK for a world tool pose seeded from `seed`, with continuous joints unwrapped against it.
    fn solve_from(&mut self, seed: &[f64], world_from_tool: &Pose) -> Result<Vec<f64>, IkError> {
        let mut request = IkRequest::new(self.base_from_world * world_from_tool, seed);
        request.ranges = Some(&self.inner);
        request.budget = IkBudget {
            max_restarts: PATH_RESTARTS,
            ..IkBudget::default()
        };
        let mut q = self.solver.solve(&request)?.q;
        for (j, joint) in self.chain.joints.iter().enumerate() {
            if joint.kind == JointKind::Continuous {
                q[j] = seed[j] + ik::wrap_angle(q[j] - seed[j]);
            }
        }
        Ok(q)
    }

    /// When the path cannot be followed from `seed`: the joint pinned at a limit by the attempt
    /// from the seed alone, if any.
    fn limit_pinning(
        &mut self,
        seed: &[f64],
        world_from_tool: &Pose,
    ) -> Option<(String, f64, f64, f64)> {
        let mut request = IkRequest::new(self.base_from_world * world_from_tool, seed);
        request.ranges = Some(&self.inner);
        request.budget = IkBudget {
            max_restarts: 0,
            ..IkBudget::default()
        };
        let best = match self.solver.solve(&request) {
            Err(IkError::NotReached { best, .. }) => best,
            _ => return None,
        };
        self.chain
            .joints
            .iter()
            .zip(&best)
            .zip(&self.inner)
            .find(|((j, &q), &(lo, hi))| {
                j.is_limited() && ((q - lo).abs() < 1e-6 || (q - hi).abs() < 1e-6)
            })
            .map(|((j, q), _)| (j, q))
            .map(|(j, &q)| (j.name.clone(), q, j.lower, j.upper))
    }

    /// The joint that moves most between `a` and `b` relative to its bound: (index, step, bound).
    fn largest_step(&self, a: &[f64], b: &[f64]) -> (usize, f64, f64) {
        let mut worst = (0, 0.0, MAX_JOINT_STEP);
        let mut worst_ratio = -1.0;
        for (j, joint) in self.chain.joints.iter().enumerate() {
            let bound = if joint.kind == JointKind::Prismatic {
                MAX_PRISMATIC_STEP
            } else {
                MAX_JOINT_STEP
            };
            let step = (b[j] - a[j]).abs();
            if step / bound > worst_ratio {
                worst_ratio = step / bound;
                worst = (j, step, bound);
            }
        }
        worst
    }

    /// Largest deviation (m, rad) of the joint-space line from `a` to `b` from the Cartesian
    /// path between `sa` and `sb`, at a quarter, half and three quarters.
    fn deviation(
        &self,
        a: &[f64],
        b: &[f64],
        pose_at: &dyn Fn(f64) -> Pose,
        sa: f64,
        sb: f64,
    ) -> (f64, f64) {
        let mut q = vec![0.0; a.len()];
        let mut worst = (0.0_f64, 0.0_f64);
        for t in [0.25, 0.5, 0.75] {
            for j in 0..a.len() {
                q[j] = a[j] + t * (b[j] - a[j]);
            }
            let got = self.world_from_tool(&q);
            let want = pose_at(sa + t * (sb - sa));
            worst.0 = worst
                .0
                .max((got.translation.vector - want.translation.vector).norm());
            worst.1 = worst.1.max(got.rotation.angle_to(&want.rotation));
        }
        worst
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

/// Sort `(cost, q)` by cost (ties by `q`, so the order is deterministic) and drop every entry
/// within [`DISTINCT`] of a better one.
fn sort_distinct(found: &mut Vec<(f64, Vec<f64>)>) {
    found.sort_by(|a, b| {
        a.0.total_cmp(&b.0).then_with(|| {
            a.1.iter()
                .zip(&b.1)
                .map(|(x, y)| x.total_cmp(y))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    });
    let mut kept: Vec<(f64, Vec<f64>)> = Vec::with_capacity(found.len());
    for entry in found.drain(..) {
        let same = kept.iter().any(|k| {
            k.1.iter()
                .zip(&entry.1)
                .all(|(x, y)| (x - y).abs() < DISTINCT)
        });
        if !same {
            kept.push(entry);
        }
    }
    *found = kept;
}

/// The tool pose at parameter `s` of a Cartesian segment or a guarded descent (the straight line
/// from its start to the nominal landing); `None` for a posture change.
pub fn path_pose(motion: &Motion, s: f64) -> Option<Pose> {
    match motion {
        Motion::Cartesian(m) => Some(m.pose_at(s)),
        Motion::Guarded(g) => {
            let travel = motion.end().translation.vector - g.start.translation.vector;
            Some(Pose::from_parts(
                Translation3::from(g.start.translation.vector + travel * s.clamp(0.0, 1.0)),
                g.start.rotation,
            ))
        }
        Motion::Posture(_) => None,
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
