//! Why a hand plan could not be retargeted: data with numbers plus the task it happened in.
//! `RetargetError::to_diagnostic` is the one place with their words; the compile pipeline adds
//! which task parameter to change (it knows the task's parameters, this stage does not).

use lfoc_check::checked::TaskOrigin;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;

#[derive(Clone, Debug, PartialEq)]
pub struct RetargetError {
    /// The task whose segment failed; `None` for problems of the target as a whole.
    pub task: Option<TaskOrigin>,
    pub task_kind: String,
    /// Plan segment index and its skill step (`approach`, `through`, …).
    pub segment: usize,
    pub step: String,
    pub kind: Box<RetargetErrorKind>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum RetargetErrorKind {
    /// The plan was made for another hand than the one the target carries.
    HandMismatch { plan: String, target: String },
    /// A posture the plan names is not in the target's hand file.
    UnknownPosture { posture: String, hand: String },
    /// No configuration puts the tool on the pose at path parameter `s` of the segment.
    Unreachable {
        /// Tool position asked for (world, m).
        point: Vec3,
        s: f64,
        position_error: f64,
        orientation_error: f64,
        /// When following the path from the previous point stops at a joint limit: the joint,
        /// its value and its limits.
        at_limit: Option<(String, f64, f64, f64)>,
    },
    /// Neighbouring configurations stay further apart than the step bound even on the
    /// shortest pieces: the arm would flip between IK branches.
    JointFlip {
        joint: String,
        step: f64,
        bound: f64,
        s: f64,
    },
    /// Joint-space interpolation cannot follow the Cartesian path within the bounds even on
    /// the shortest pieces.
    Deviation {
        position: f64,
        orientation: f64,
        s: f64,
    },
    /// The IK solver rejected the request itself (non-finite pose, bad chain).
    Ik(String),
}

impl RetargetError {
    pub fn message(&self) -> String {
        match &*self.kind {
            RetargetErrorKind::HandMismatch { plan, target } => format!(
                "the program is for hand `{plan}` but the target carries `{target}`"
            ),
            RetargetErrorKind::UnknownPosture { posture, hand } => {
                format!("hand `{hand}` has no posture `{posture}`")
            }
            RetargetErrorKind::Unreachable {
                point,
                s,
                position_error,
                orientation_error,
                at_limit,
            } => {
                let limit = match at_limit {
                    Some((joint, value, lo, hi)) => format!(
                        "; following the path, joint `{joint}` stops at its limit ({value:.4}; limits [{lo:.4}, {hi:.4}])"
                    ),
                    None => String::new(),
                };
                format!(
                    "{} ({} step, {:.0}% along): the tool pose at ({:.4}, {:.4}, {:.4}) m is out of reach; the closest configuration misses it by {:.4} m and {:.2}°{limit}",
                    self.task_kind,
                    self.step,
                    s * 100.0,
                    point.x,
                    point.y,
                    point.z,
                    position_error,
                    orientation_error.to_degrees()
                )
            }
            RetargetErrorKind::JointFlip {
                joint,
                step,
                bound,
                s,
            } => format!(
                "{} ({} step, {:.0}% along): joint `{joint}` jumps by {step:.3} between neighbouring points (bound {bound:.3}): the arm would flip between IK branches",
                self.task_kind,
                self.step,
                s * 100.0
            ),
            RetargetErrorKind::Deviation {
                position,
                orientation,
                s,
            } => format!(
                "{} ({} step, {:.0}% along): joint-space motion leaves the Cartesian path by {position:.4} m and {:.2}° even on the shortest pieces",
                self.task_kind,
                self.step,
                s * 100.0,
                orientation.to_degrees()
            ),
            RetargetErrorKind::Ik(reason) => format!("inverse kinematics failed: {reason}"),
        }
    }

    pub fn code(&self) -> &'static str {
        match &*self.kind {
            RetargetErrorKind::HandMismatch { .. } => "lfoc::retarget::hand-mismatch",
            RetargetErrorKind::UnknownPosture { .. } => "lfoc::retarget::unknown-posture",
            RetargetErrorKind::Unreachable {
                at_limit: Some(_), ..
            } => "lfoc::retarget::joint-limit",
            RetargetErrorKind::Unreachable { .. } => "lfoc::retarget::unreachable",
            RetargetErrorKind::JointFlip { .. } => "lfoc::retarget::joint-flip",
            RetargetErrorKind::Deviation { .. } => "lfoc::retarget::deviation",
            RetargetErrorKind::Ik(_) => "lfoc::retarget::ik",
        }
    }

    /// The error as a diagnostic on the task's span, with `help` saying what to change.
    pub fn to_diagnostic(&self, help: Option<String>) -> Diagnostic {
        let mut d = Diagnostic::error(self.code(), self.message());
        if let Some(task) = self.task {
            d = d.with_label(
                task.span,
                format!("plan segment {} ({}) of this task", self.segment, self.step),
            );
        }
        if let Some(h) = help {
            d = d.with_help(h);
        }
        d
    }
}
