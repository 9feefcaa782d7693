//! With a demonstrated Labanotation, the grasp candidates in the order of how close the arm can
//! come to it (issue 16, item 1).
//!
//! What the hand plan leaves free at a grasp (the roll about the approach, the tilt of the
//! approach, the raise along the object: `plan::GraspRolls`) is the redundancy a 6-DOF arm
//! lacks: at one grasp pose such an arm has one configuration within its limits, but another
//! candidate's pose can put its elbow elsewhere. So before any candidate is lowered, each
//! grasp's candidates are scored by a few cheap solves (`Retargeter::posture_score`): the
//! grasp's pre-pose, where retargeting chooses the arm, then from there each pose where a
//! Labanotation within the grasp is measured (the end of its task; the grasp pose when no task
//! of the grasp carries one, with the posture the grasp steers toward), and
//! `choose` walks them best first: limbs outside their cells summed over those tasks, then the
//! posture cost, then the expansion's own order. A candidate no solve reaches goes last, in
//! that order. Without a Labanotation nothing is scored and the expansion's order stands.

use crate::plan::HandPlan;
use crate::retarget::{PostureScore, Retargeter};

/// One grasp's candidates ranked by the demonstrated posture.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspRank {
    /// Candidate indices (into `GraspRolls::angles`) in the order `choose` tries them.
    pub order: Vec<usize>,
    /// Per candidate index, its score (summed over the measured tasks), `None` when a solve
    /// did not reach a measured pose.
    pub scores: Vec<Option<PostureScore>>,
}

impl GraspRank {
    /// Where candidate `k` stands in the order (0: tried first).
    pub fn rank_of(&self, k: usize) -> usize {
        self.order.iter().position(|&c| c == k).unwrap_or(k)
    }
}

/// Every grasp's ranking, or an empty list when the plan carries no Labanotation (or the
/// target has no `[laban]` rule to read one with).
pub fn rank_grasps(retargeter: &mut Retargeter, plan: &HandPlan) -> Vec<GraspRank> {
    if plan.demonstrated.is_empty() || retargeter.target().arm.is_none() {
        return Vec::new();
    }
    (0..plan.grasps.len())
        .map(|g| rank_grasp(retargeter, plan, g))
        .collect()
}

fn rank_grasp(retargeter: &mut Retargeter, plan: &HandPlan, g: usize) -> GraspRank {
    let grasp = &plan.grasps[g];
    let n = plan.segments.len();
    let end = plan
        .grasps
        .get(g + 1)
        .map_or(n, |next| next.transit.unwrap_or(next.first));
    // (segment whose end is measured, the pair measured there)
    let mut measured: Vec<(usize, _)> = plan
        .demonstrated
        .iter()
        .filter_map(|d| {
            let last = plan.last_segment_of_task(d.origin.index)?;
            (grasp.first..end)
                .contains(&last)
                .then_some((last, (d.laban.upper_arm, d.laban.forearm)))
        })
        .collect();
    if measured.is_empty() {
        if let Some(d) = plan.posture_of_segment(grasp.first) {
            measured.push((grasp.first, (d.laban.upper_arm, d.laban.forearm)));
        }
    }
    let count = grasp.angles.len().max(1);
    let scores: Vec<Option<PostureScore>> = (0..count)
        .map(|k| {
            let one = |values: &[f64]| {
                let mut v = vec![0.0; plan.grasps.len()];
                v[g] = values.get(k).copied().unwrap_or(0.0);
                v
            };
            let (rolls, lifts, tilts) = (one(&grasp.angles), one(&grasp.lifts), one(&grasp.tilts));
            let adjusted = plan.adjusted(&rolls, &lifts, &tilts);
            let at: Vec<_> = measured
                .iter()
                .map(|&(segment, pair)| (adjusted.segments[segment].motion.end(), pair))
                .collect();
            retargeter.posture_score(&adjusted.segments[grasp.first].motion.start(), &at)
        })
        .collect();
    let mut order: Vec<usize> = (0..count).collect();
    order.sort_by(|&a, &b| match (&scores[a], &scores[b]) {
        (Some(x), Some(y)) => x
            .outside
            .cmp(&y.outside)
            .then(x.cost.total_cmp(&y.cost))
            .then(a.cmp(&b)),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => a.cmp(&b),
    });
    GraspRank { order, scores }
}
