//! What the check finds, as data (STYLE.md 7): collisions with their time, bodies and depth,
//! and the clearance summary per segment. `to_diagnostic` is the one place with their words.

use lfoc_check::checked::TaskOrigin;
use lfoc_core::diag::Diagnostic;

use super::element::Named;
use super::robot::RobotShapeError;
use super::scene::SceneError;
use super::CONTACT_TOLERANCE;

/// Two bodies that overlap by more than the contact tolerance during one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    /// First instant (s) at which the overlap was found.
    pub time: f64,
    /// The instant (s) of the deepest overlap found, and its depth (m, positive).
    pub deepest_time: f64,
    pub depth: f64,
    /// The moving body (a robot link, the hand, or what the hand holds) and what it hits.
    pub a: Named,
    pub b: Named,
    pub segment: usize,
    /// `task_kind:step` of the segment.
    pub label: String,
    pub origin: TaskOrigin,
}

impl Collision {
    /// The collision as a diagnostic on the span of the task it happens in.
    pub fn to_diagnostic(&self) -> Diagnostic {
        Diagnostic::error(
            "lfoc::collision::contact",
            format!(
                "{} collides with {} at t = {:.3} s (penetration {:.4} m)",
                self.a, self.b, self.time, self.depth
            ),
        )
        .with_label(
            self.origin.span,
            format!("the motion of this task ({}) collides", self.label),
        )
        .with_note(format!(
            "deepest overlap {:.4} m at t = {:.3} s in segment {}; overlaps up to {} m are \
             treated as contact",
            self.depth, self.deepest_time, self.segment, CONTACT_TOLERANCE
        ))
        .with_help(COLLISION_HELP)
    }

    /// The collision as the lowering search's finding ([`super::Until::FirstCollision`]):
    /// where it begins, and no depth, which that check does not look for.
    pub fn to_first_diagnostic(&self) -> Diagnostic {
        Diagnostic::error(
            "lfoc::collision::contact",
            format!(
                "{} collides with {} at t = {:.3} s",
                self.a, self.b, self.time
            ),
        )
        .with_label(
            self.origin.span,
            format!("the motion of this task ({}) collides", self.label),
        )
        .with_help(COLLISION_HELP)
    }
}

const COLLISION_HELP: &str = "add via points that keep the hand and what it holds clear of the \
                              obstacle, or change the approach direction";

/// The smallest distance found during one segment, and between which bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Clearance {
    pub segment: usize,
    pub label: String,
    pub origin: TaskOrigin,
    /// Signed distance (m) of the closest pair over the segment, within the report's tolerance
    /// above the true minimum (allowed contacts are reported apart); negative when they
    /// overlap. `None` when no pair was checked (everything allowed or nothing to check).
    pub distance: Option<f64>,
    /// True when `distance` was measured exactly; false when every pair stayed so far apart that
    /// only the bounding-sphere lower bound was computed (the true clearance is at least this).
    pub exact: bool,
    pub pair: Option<(Named, Named)>,
    pub time: f64,
}

/// A contact the task allows (the timeline's `Allowance`), as the check measured it: the deepest
/// overlap in one segment between two bodies that touched there.
#[derive(Clone, Debug, PartialEq)]
pub struct AllowedContact {
    pub segment: usize,
    pub origin: TaskOrigin,
    /// `task_kind:step` of the segment.
    pub label: String,
    pub a: Named,
    pub b: Named,
    /// `grasp` (the hand on what it grasps or touches) or `rest` (a held object on its support).
    pub why: &'static str,
    /// The depth allowed (m; infinite when unbounded).
    pub allowance: f64,
    /// The deepest overlap found (m, ≥ 0; 0 when the two only touched within the contact
    /// tolerance) and when.
    pub depth: f64,
    pub time: f64,
}

/// The clearance summary of a collision-free trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceReport {
    pub segments: Vec<Clearance>,
    /// Every allowed contact that happened, in segment order.
    pub allowed: Vec<AllowedContact>,
    /// The pairs not checked: the robot's stationary body (chain frame 0) against each surface,
    /// which is cut at that body's front, so they touch by construction.
    pub exempt: Vec<(Named, Named)>,
    /// Each segment's reported distance is within this (m) above its true minimum.
    pub tolerance: f64,
    /// How many pair distances were evaluated (exactly or by bound), for benchmarks.
    pub queries: usize,
}

impl ClearanceReport {
    /// The smallest clearance over all segments.
    pub fn minimum(&self) -> Option<&Clearance> {
        self.segments
            .iter()
            .filter(|c| c.distance.is_some())
            .min_by(|a, b| a.distance.unwrap().total_cmp(&b.distance.unwrap()))
    }
}

/// Why a trajectory is not collision-free, or could not be checked.
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionError {
    /// The motion collides: every collision found, in time order.
    Collisions(Vec<Collision>),
    /// A robot collision element could not be built.
    Robot(RobotShapeError),
    /// The scene is unusable before any motion is looked at.
    Scene(Vec<SceneError>),
    /// The trajectory's joints are not the target's.
    Joints {
        expected: Vec<String>,
        found: Vec<String>,
    },
}

impl CollisionError {
    pub fn to_diagnostics(&self) -> Vec<Diagnostic> {
        match self {
            // One diagnostic per root cause (`causes`), not per pair and segment.
            CollisionError::Collisions(list) => super::causes::causes(list)
                .iter()
                .map(super::causes::Cause::to_diagnostic)
                .collect(),
            CollisionError::Robot(e) => vec![Diagnostic::error(
                "lfoc::collision::robot-shape",
                e.to_string(),
            )
            .with_help(
                "give the link a box, cylinder, capsule or sphere collision element of positive, \
                 finite size",
            )],
            CollisionError::Scene(errors) => errors.iter().map(scene_diagnostic).collect(),
            CollisionError::Joints { expected, found } => vec![Diagnostic::error(
                "lfoc::collision::joints",
                format!(
                    "the trajectory's joints ({}) are not the target's ({})",
                    found.join(", "),
                    expected.join(", ")
                ),
            )],
        }
    }
}

pub fn scene_diagnostic(e: &SceneError) -> Diagnostic {
    let help = match e {
        SceneError::Intersecting { .. } => {
            "move the object so that it rests on its support instead of inside another body"
        }
        SceneError::Shape { .. } => "give every size a positive, finite number of metres",
        SceneError::NonFinitePose { .. } => "give the pose finite numbers",
    };
    Diagnostic::error("lfoc::collision::scene", e.to_string()).with_help(help)
}

impl From<RobotShapeError> for CollisionError {
    fn from(e: RobotShapeError) -> Self {
        CollisionError::Robot(e)
    }
}
