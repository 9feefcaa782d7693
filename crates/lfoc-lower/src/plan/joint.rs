//! The joint path: the hand plan retargeted onto one robot (`retarget::retarget`), before timing.

use lfoc_check::checked::TaskOrigin;

/// The hand plan on one target: a sequence of joint configurations (arm joints, then the hand's
/// finger joints) that time parameterisation turns into a trajectory.
///
/// Invariants (established by `retarget::retarget`, relied on by timing, the emitter and the
/// compile tests):
/// - **Shape.** Every `points[k].q` has `joint_names.len()` values: the target's chain joints in
///   chain order (`arm_dof` of them), then the hand's finger joints in hand-file order.
/// - **Segments.** `segments[i]` covers plan segment `i` as the points
///   `first..=last`; consecutive segments share their junction point
///   (`segments[i].last == segments[i + 1].first`), and `points[0]` is the plan's initial
///   pose. Within a segment `points[k].s` is non-decreasing from 0 to 1 (the path parameter of
///   `CartesianMotion::pose_at`, or the fraction of the guarded descent, or of the posture
///   change).
/// - **Accuracy.** Forward kinematics of every point is the plan's pose at `s` within the IK
///   tolerance (1 µm, 10 µrad); the straight joint-space line between neighbours of one Cartesian
///   or guarded segment deviates from the Cartesian path by at most `MAX_DEVIATION_*` of
///   `retarget` (checked at quarter points); `max_deviation` is the largest found. Transits in
///   `transits` whose `how` is not `Cartesian` are exempt: only their two ends are the plan's
///   poses (the first point of a start transit is the robot's start state, the last point of
///   an end transit its end configuration), and their points are joint-space waypoints, at
///   rest at the transit's two ends (and at every waypoint when a planned transit timed as one
///   smooth motion collided: `pipeline` lowers it again resting at its corners).
/// - **No flips.** Neighbouring points differ by at most `retarget::MAX_JOINT_STEP` per joint
///   (outside joint-space transits); continuous joints are unwrapped (no jump of 2π between
///   neighbours).
/// - **Rest.** `points[k].stop` is set where the plan needs rest: both ends of the path, both
///   ends of every posture change and guarded descent, and every `rest_at_*` junction.
/// - During a posture change the arm joints are constant; elsewhere the finger joints are.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPath {
    pub target: String,
    /// The first configuration's variant (`Retargeter::retarget_from`; 0 = the rule's own).
    pub start: usize,
    pub joint_names: Vec<String>,
    pub arm_dof: usize,
    pub points: Vec<JointPoint>,
    pub segments: Vec<JointSegment>,
    /// Arm configurations of each guarded segment's precomputed goals, by plan segment index.
    pub guarded: Vec<GuardedJoints>,
    /// Largest deviation (m, rad) of joint-space interpolation from the Cartesian path.
    pub max_deviation: (f64, f64),
    /// True when at every task that carries a Labanotation both limbs lie in the demonstrated
    /// cells (`laban`); false when no task carries one.
    pub laban_respected: bool,
    /// The achieved against the demonstrated Labanotation, one entry per task that carries one,
    /// measured at the task's last point.
    pub laban: Vec<LabanAgreement>,
    /// The plan's transits (the start and each one into a grasp) and how each was lowered, in
    /// segment order.
    pub transits: Vec<TransitPath>,
}

/// How one transit (a motion no task fixes: from the home configuration to the first
/// pre-grasp, or from a release to the next pre-grasp) was lowered.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitPath {
    pub segment: usize,
    pub how: TransitKind,
    /// Joint-space waypoints between its two ends (0 unless planned).
    pub via: usize,
    /// RRT-Connect samples drawn (0 unless planned).
    pub samples: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransitKind {
    /// The plan's straight Cartesian line, retargeted like any segment (it was collision-free).
    Cartesian,
    /// The straight joint-space line between its two ends.
    Joint,
    /// A path planned around what the straight lines hit (`planner::plan`).
    Planned,
}

impl TransitKind {
    pub fn as_str(self) -> &'static str {
        match self {
            TransitKind::Cartesian => "cartesian",
            TransitKind::Joint => "joint",
            TransitKind::Planned => "planned",
        }
    }
}

impl JointPath {
    /// How plan segment `segment` was lowered, when it is a transit.
    pub fn transit(&self, segment: usize) -> Option<&TransitPath> {
        self.transits.iter().find(|t| t.segment == segment)
    }

    /// True when segment `segment` is a transit moved in joint space (not along the plan's
    /// Cartesian line): its points are not the plan's poses.
    pub fn in_joint_space(&self, segment: usize) -> bool {
        self.transit(segment)
            .is_some_and(|t| t.how != TransitKind::Cartesian)
    }
}

/// The arm at the end of a task against the task's demonstrated Labanotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabanAgreement {
    pub origin: TaskOrigin,
    /// The path point measured (the task's last).
    pub point: usize,
    pub upper_arm: lfoc_robot::laban::LimbReading,
    pub forearm: lfoc_robot::laban::LimbReading,
}

impl LabanAgreement {
    pub fn in_cells(&self) -> bool {
        self.upper_arm.in_cell() && self.forearm.in_cell()
    }
}

/// One configuration of the joint path.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPoint {
    pub q: Vec<f64>,
    pub stop: bool,
    /// Plan segment the point belongs to (a junction point: the earlier one).
    pub segment: usize,
    /// Path parameter within that segment, in [0, 1].
    pub s: f64,
}

/// The points of one plan segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointSegment {
    pub first: usize,
    pub last: usize,
}

/// The joint configurations (all joints) at a guarded segment's precomputed goals.
#[derive(Clone, Debug, PartialEq)]
pub struct GuardedJoints {
    pub segment: usize,
    pub steps: Vec<Vec<f64>>,
}
