//! Following the hand plan's paths: pieces solved from their neighbour and halved until they
//! neither flip nor deviate, and the measures that judge a piece.

use super::{
    unreachable_kind, PieceCheck, RetargetError, RetargetErrorKind, Retargeter, Run, MAX_DEPTH,
    MAX_DEVIATION_ORIENTATION, MAX_DEVIATION_POSITION, MAX_JOINT_STEP, MAX_PRISMATIC_STEP,
    PATH_RESTARTS, PLANNING_FRACTION, PULL_STEP,
};
use crate::plan::{HandPlan, JointPath, JointPoint, JointSegment, Motion};
use lfoc_core::geometry::{Pose, Translation3};
use lfoc_robot::chain::JointKind;
use lfoc_robot::ik::{self, IkBudget, IkError, IkRequest};

impl Retargeter {
    /// Extend the run from its last point (at `sa`) to `sb`, halving the piece as step 2 of the
    /// module doc says.
    pub(super) fn advance(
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

    /// IK for a world tool pose seeded from `seed`, with continuous joints unwrapped against it.
    pub(super) fn solve_from(
        &mut self,
        seed: &[f64],
        world_from_tool: &Pose,
    ) -> Result<Vec<f64>, IkError> {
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
    pub(super) fn limit_pinning(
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
    pub(super) fn largest_step(&self, a: &[f64], b: &[f64]) -> (usize, f64, f64) {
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
    pub(super) fn deviation(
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
