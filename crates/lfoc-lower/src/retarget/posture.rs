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

/// Restarts of each pose solve of [`Retargeter::posture_score`].
const SCORE_RESTARTS: usize = 1;
/// The descent of [`Retargeter::posture_score`] on a redundant arm: short, since it ranks.
const SCORE_DESCENT: PostureBudget = PostureBudget {
    steps: 8,
    max_step: 0.2,
};

/// How close an arm came to a demonstrated posture at one tool pose
/// ([`Retargeter::posture_score`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PostureScore {
    /// Limbs outside their demonstrated cells (0, 1 or 2).
    pub outside: usize,
    /// The posture cost (`PostureGoal`: `(1 − cos α_u) + (1 − cos α_f)`).
    pub cost: f64,
    /// The angles (rad) of the upper arm and the forearm from their symbols.
    pub angles: (f64, f64),
    /// The symbols the upper arm and the forearm reach there.
    pub achieved: (Option<LabanDirection>, Option<LabanDirection>),
}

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
                let arm = self.target.arm.as_ref()?;
                let (upper_arm, forearm) = arm.read(&self.target.chain, q, pair);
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
        // Without a `[laban]` rule the target cannot read a posture (the pipeline warned).
        let Some((pair, arm)) = plan
            .posture_of_segment(0)
            .map(|d| (d.laban.upper_arm, d.laban.forearm))
            .zip(self.target.arm.clone())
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
            let goal = PostureGoal::new(&self.target.chain, &arm, pair);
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
        let Some(arm) = &self.target.arm else {
            return Vec::new();
        };
        let goal = PostureGoal::new(&self.target.chain, arm, pair);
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

    /// How close the arm can come to the demonstrated postures of a grasp, cheaply (the
    /// pipeline ranks grasp candidates by it, `pipeline::posture_rank`), the way retargeting
    /// gets there: the tool at `start` (the grasp's pre-pose) solved from the first posture's
    /// own seed and from mid-range, the better kept; then each measured pose solved from the
    /// configuration before it; on a redundant arm each solution descends a few steps along
    /// the self-motion toward its posture. The limbs are read at each measured pose and summed.
    /// `None` when a solve does not reach its pose.
    pub fn posture_score(
        &mut self,
        start: &Pose,
        measured: &[(Pose, (LabanDirection, LabanDirection))],
    ) -> Option<PostureScore> {
        let &(_, first) = measured.first()?;
        let arm = self.target.arm.clone()?;
        let mid = self.chain.mid_range();
        let seed = match self.posture_seeds.iter().find(|(p, _)| *p == first) {
            Some((_, q)) => q.clone(),
            None => {
                let goal = PostureGoal::new(&self.target.chain, &arm, first);
                let q = goal.posture_only(&mid, &self.inner);
                self.posture_seeds.push((first, q.clone()));
                q
            }
        };
        let mut q = {
            let mut best: Option<(f64, Vec<f64>)> = None;
            for seed in [&seed, &mid] {
                if let Some(q) = self.score_solve(start, seed, first) {
                    let goal = PostureGoal::new(&self.target.chain, &arm, first);
                    let cost = goal.cost(&q);
                    if best.as_ref().map_or(true, |b| cost < b.0) {
                        best = Some((cost, q));
                    }
                }
            }
            best?.1
        };
        let mut total = PostureScore {
            outside: 0,
            cost: 0.0,
            angles: (0.0, 0.0),
            achieved: (None, None),
        };
        for (i, (pose, pair)) in measured.iter().enumerate() {
            q = self.score_solve(pose, &q, *pair)?;
            let goal = PostureGoal::new(&self.target.chain, &arm, *pair);
            let (upper_arm, forearm) = arm.read(&self.target.chain, &q, *pair);
            total.outside += usize::from(!upper_arm.in_cell()) + usize::from(!forearm.in_cell());
            total.cost += goal.cost(&q);
            if i == 0 {
                total.angles = (upper_arm.angle, forearm.angle);
                total.achieved = (upper_arm.achieved, forearm.achieved);
            }
        }
        Some(total)
    }

    /// One solve of [`Retargeter::posture_score`]: `world_from_tool` from `seed`, then on a
    /// redundant arm a short descent toward `pair`.
    fn score_solve(
        &mut self,
        world_from_tool: &Pose,
        seed: &[f64],
        pair: (LabanDirection, LabanDirection),
    ) -> Option<Vec<f64>> {
        let base_from_tool = self.base_from_world * world_from_tool;
        let mut request = IkRequest::new(base_from_tool, seed);
        request.ranges = Some(&self.inner);
        request.budget = IkBudget {
            max_restarts: SCORE_RESTARTS,
            ..IkBudget::default()
        };
        let q = self.solver.solve(&request).ok()?.q;
        if self.chain.dof() <= 6 {
            return Some(q);
        }
        let mut request = IkRequest::new(base_from_tool, &q);
        request.ranges = Some(&self.inner);
        let Some(arm) = &self.target.arm else {
            return Some(q);
        };
        let goal = PostureGoal::new(&self.target.chain, arm, pair);
        match self
            .solver
            .improve_posture(&request, &q, &goal, SCORE_DESCENT)
        {
            Ok((better, _)) => Some(better),
            Err(_) => Some(q),
        }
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
        let Some(arm) = &self.target.arm else {
            return q;
        };
        if self.chain.dof() <= 6 {
            return q;
        }
        let goal = PostureGoal::new(&self.target.chain, arm, pair);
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
