//! Transits and repeated poses of a retargeting run (steps 8 and 9 of the module doc): the
//! run's memory of solved poses, and how a motion no task fixes is lowered.

use super::{RetargetError, Retargeter, Run, MAX_PIECE_LENGTH, MAX_PIECE_ROTATION, SAME_POSE};
use crate::plan::{CartesianMotion, JointPoint, TransitKind};
use lfoc_core::geometry::Pose;
use lfoc_robot::chain::JointKind;
use lfoc_robot::ik;

impl Retargeter {
    /// Lower a transit (a motion no task fixes) from the run's last point: when its end pose
    /// was solved before in this run, the straight joint-space line to that configuration;
    /// otherwise the plan's Cartesian line, and when that cannot be followed (a point out of
    /// reach, a flip), the straight joint-space line to the end pose solved from the start.
    /// The pipeline replaces a joint-space line that collides by a planned path.
    pub(super) fn transit(
        &mut self,
        run: &mut Run,
        m: &CartesianMotion,
    ) -> Result<TransitKind, RetargetError> {
        let dof = self.chain.dof();
        let previous = run.points[run.points.len() - 1].q.clone();
        let jump = |q: Vec<f64>, run: &mut Run| {
            let mut q = q;
            q.extend_from_slice(&previous[dof..]);
            run.points.push(JointPoint {
                q,
                stop: true,
                segment: run.seg_index,
                s: 1.0,
            });
            let last = run.points.len() - 2;
            run.points[last].stop = true;
            TransitKind::Joint
        };
        if let Some(q) = self.recall(&m.end) {
            let q = self.unwrapped(&previous[..dof], q);
            return Ok(jump(q, run));
        }
        let (kept, deviation) = (run.points.len(), run.max_deviation);
        let n = self.pieces(m);
        let pose_at = |s: f64| m.pose_at(s);
        let mut along = Ok(());
        for k in 1..=n {
            let sa = (k - 1) as f64 / n as f64;
            let sb = k as f64 / n as f64;
            along = self.advance(run, &pose_at, sa, sb, 0);
            if along.is_err() {
                break;
            }
        }
        let Err(e) = along else {
            return Ok(TransitKind::Cartesian);
        };
        run.points.truncate(kept);
        run.max_deviation = deviation;
        match self.solve_from(&previous[..dof], &m.end) {
            Ok(q) => {
                self.remember(&m.end, &q);
                Ok(jump(q, run))
            }
            Err(_) => Err(e),
        }
    }

    /// How many pieces a Cartesian segment is cut into (step 2 of the module doc).
    pub(super) fn pieces(&self, m: &CartesianMotion) -> usize {
        let turn = match &m.path {
            crate::plan::Path::Arc { angle, .. } => angle.abs(),
            _ => m.start.rotation.angle_to(&m.end.rotation),
        };
        ((m.length() / MAX_PIECE_LENGTH).ceil())
            .max((turn / MAX_PIECE_ROTATION).ceil())
            .max(1.0) as usize
    }

    /// The configuration this run first solved `pose` with (within `SAME_POSE`), if any.
    pub(super) fn recall(&self, pose: &Pose) -> Option<Vec<f64>> {
        self.seen
            .iter()
            .find(|(p, _)| {
                (p.translation.vector - pose.translation.vector).norm() <= SAME_POSE
                    && p.rotation.angle_to(&pose.rotation) <= SAME_POSE
            })
            .map(|(_, q)| q.clone())
    }

    pub(super) fn remember(&mut self, pose: &Pose, q: &[f64]) {
        if self.recall(pose).is_none() {
            self.seen.push((*pose, q[..self.chain.dof()].to_vec()));
        }
    }

    /// `q` with its continuous joints unwrapped against `near`.
    pub(super) fn unwrapped(&self, near: &[f64], mut q: Vec<f64>) -> Vec<f64> {
        for (j, joint) in self.chain.joints.iter().enumerate() {
            if joint.kind == JointKind::Continuous {
                q[j] = near[j] + ik::wrap_angle(q[j] - near[j]);
            }
        }
        q
    }
}
