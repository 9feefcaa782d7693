//! Why a checked program cannot be expanded into a hand plan. The kinds are data with numbers
//! (STYLE.md 6, 7); `ExpandError` adds which task, and `to_diagnostic` is the one place that turns
//! them into words and attaches the task's span.

use lfoc_check::checked::TaskOrigin;
use lfoc_core::diag::Diagnostic;

/// An expansion failure in one task.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("task {} (`{task_kind}`, line {}): {kind}", .task.index + 1, .task.line)]
pub struct ExpandError {
    pub task: TaskOrigin,
    pub task_kind: String,
    /// Boxed: the error travels up through `Result`s and should stay small.
    pub kind: Box<ExpandErrorKind>,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExpandErrorKind {
    #[error("the program's hand is `{program}` but the hand given to expansion is `{spec}`")]
    HandMismatch { program: String, spec: String },
    #[error("no skill for task kind `{kind}` in the skill library")]
    NoSkill { kind: String },
    #[error("the `{primitive}` step of the skill takes parameter `{param}`, which the task does not have")]
    MissingParameter {
        primitive: &'static str,
        param: String,
    },
    #[error("the `{primitive}` step of the skill expects parameter `{param}` to be {expected}, but it is {found}")]
    ParameterType {
        primitive: &'static str,
        param: String,
        expected: &'static str,
        found: &'static str,
    },
    #[error("the `{primitive}` step's `{field}` is a zero vector (length {norm:.3e})")]
    ZeroDirection {
        primitive: &'static str,
        field: &'static str,
        norm: f64,
    },
    #[error(
        "the `{primitive}` step needs a task target (an object or handle), but the task has none"
    )]
    NoTarget { primitive: &'static str },
    #[error("the `{primitive}` step needs the hand to hold {needs}, but it holds {holds}")]
    Holding {
        primitive: &'static str,
        needs: &'static str,
        holds: &'static str,
    },
    #[error(
        "the `{primitive}` step needs to know where the hand is, but no earlier step placed it"
    )]
    NoHandPose { primitive: &'static str },
    #[error("the `{primitive}` step has no via points")]
    NoViaPoints { primitive: &'static str },
    #[error("the descent to the landing is {descent:.4} m along the place direction, shorter than the {short:.4} m the guarded place starts before it")]
    GuardedTooShort { descent: f64, short: f64 },
    #[error("the guarded descent needs {steps} steps of {step:.4} m but the skill allows at most {max_steps}")]
    TooManySteps {
        steps: usize,
        step: f64,
        max_steps: u32,
    },
    #[error("the hand ends the task holding {found}, but the checked state says {expected}")]
    HeldMismatch { expected: String, found: String },
    #[error("{what} ends the task {position_error:.6} m and {angle_error:.6} rad away from the pose the checker computed ({moment} the task)")]
    StateMismatch {
        what: String,
        moment: &'static str,
        position_error: f64,
        angle_error: f64,
    },
}

impl ExpandError {
    /// The user-facing diagnostic, labelled at the task that failed.
    pub fn to_diagnostic(&self) -> Diagnostic {
        let (code, help) = match self.kind.as_ref() {
            ExpandErrorKind::HandMismatch { .. } => (
                "lfoc::expand::hand-mismatch",
                "load the hand model the program declares",
            ),
            ExpandErrorKind::NoSkill { .. } => (
                "lfoc::expand::no-skill",
                "add a `[skills.<kind>]` table to the skill library",
            ),
            ExpandErrorKind::MissingParameter { .. } => (
                "lfoc::expand::missing-parameter",
                "give the task that parameter, or give the skill argument a `default`",
            ),
            ExpandErrorKind::ParameterType { .. } => (
                "lfoc::expand::parameter-type",
                "make the skill and the task signature agree on the parameter's type",
            ),
            ExpandErrorKind::ZeroDirection { .. } => (
                "lfoc::expand::zero-direction",
                "give a non-zero direction",
            ),
            ExpandErrorKind::NoTarget { .. } => (
                "lfoc::expand::no-target",
                "name the object or handle the task acts on",
            ),
            ExpandErrorKind::Holding { .. } => (
                "lfoc::expand::holding",
                "grasp the right object or handle before this task",
            ),
            ExpandErrorKind::NoHandPose { .. } => (
                "lfoc::expand::no-hand-pose",
                "start the program with a grasp, which places the hand",
            ),
            ExpandErrorKind::NoViaPoints { .. } => {
                ("lfoc::expand::no-via-points", "give at least one via point")
            }
            ExpandErrorKind::GuardedTooShort { .. } => (
                "lfoc::expand::guarded-too-short",
                "end the bring step higher above the landing (at least the guarded distance)",
            ),
            ExpandErrorKind::TooManySteps { .. } => (
                "lfoc::expand::too-many-steps",
                "raise the skill's `max_steps` or shorten its `short` distance",
            ),
            ExpandErrorKind::HeldMismatch { .. } | ExpandErrorKind::StateMismatch { .. } => (
                "lfoc::expand::state-mismatch",
                "the skill and the checker disagree about this task's effect; fix the skill or the task signature",
            ),
        };
        Diagnostic::error(code, self.kind.to_string())
            .with_label(
                self.task.span,
                format!("while expanding this `{}`", self.task_kind),
            )
            .with_help(help)
    }
}
