//! The arm posture: the first configuration of a grasp ranked by the demonstrated
//! Labanotation, the pull of path points toward it, and the reading of the arm against it.

use super::{
    start_seed, unreachable_kind, whole_plan, RetargetError, RetargetErrorKind, Retargeter,
    DISTINCT, POSTURE_DESCENTS, POSTURE_SEEDS, POSTURE_SEED_RESTARTS,
};
use crate::plan::{HandPlan, JointPoint, JointSegment, LabanAgreement};
use lfoc_core::geometry::Pose;
use lfoc_core::laban::LabanDirection;
use lfoc_robot::chain::JointKind;
use lfoc_robot::ik::posture::{Posture, PostureBudget};
use lfoc_robot::ik::{self, IkBudget, IkError, IkRequest};
use lfoc_robot::laban::PostureGoal;

impl Retargeter {
    /// The arm against every task's demonstrated Labanotation, at the task's last point.
    pub(super) fn agreement(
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

    pub(super) fn posture(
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
    pub(super) fn first_configuration(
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
    pub(super) fn posture_candidates(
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

    /// One step (at most `max_step` per joint) of `q`, which reaches `world_from_tool`, along the
    /// self-motion toward the demonstrated `pair` (step 2 of the module doc); `q` itself when no
    /// step helps or the chain has no self-motion.
    pub(super) fn pull_toward(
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
}

/// Sort `(cost, q)` by cost (ties by `q`, so the order is deterministic) and drop every entry
/// within [`DISTINCT`] of a better one.
pub(super) fn sort_distinct(found: &mut Vec<(f64, Vec<f64>)>) {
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
