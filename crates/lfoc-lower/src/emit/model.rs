//! The serialisable mirror types of the `lfoc.trajectory/1` document (`document.rs` builds it
//! from the IRs; `ros.rs` has the ROS message). These modules (with `text.rs`) are the only
//! ones that name `serde` for output.

use serde::{Serialize, Serializer};

use crate::trajectory::Trajectory;

/// The format tag of the JSON document.
pub const FORMAT: &str = "lfoc.trajectory/1";

/// `x` rounded to `digits` decimals, with negative zero (and anything rounding to it) as zero
/// and non-finite values as zero (the IRs guarantee finite numbers; this keeps output valid).
pub fn round(x: f64, digits: i32) -> f64 {
    if !x.is_finite() {
        return 0.0;
    }
    let k = 10f64.powi(digits);
    let r = (x * k).round() / k;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

pub(super) fn r9(x: f64) -> f64 {
    round(x, 9)
}

pub(super) fn r9s(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| r9(x)).collect()
}

pub(super) fn r6(x: f64) -> f64 {
    round(x, 6)
}

#[derive(Serialize)]
pub struct Document<'a> {
    pub format: &'static str,
    pub target: String,
    pub hand: String,
    pub units: Units,
    pub joint_names: Vec<String>,
    pub arm_joints: Vec<String>,
    pub hand_joints: Vec<String>,
    pub points: Points<'a>,
    pub segments: Vec<SegmentOut>,
    pub hand_postures: Vec<PostureEvent>,
    pub guarded: Vec<GuardedOut>,
    pub clearance: ClearanceOut,
    pub choice: ChoiceOut,
    /// The arm against each task's demonstrated Labanotation (tasks without one are absent).
    pub laban: Vec<LabanOut>,
    pub summary: Summary,
}

/// One task's demonstrated Labanotation against the arm at the task's end.
#[derive(Serialize)]
pub struct LabanOut {
    pub task: usize,
    pub line: usize,
    /// The instant measured (s): the task's last waypoint.
    pub time: f64,
    pub upper_arm: LimbOut,
    pub forearm: LimbOut,
    /// Set when a limb is outside its cell: its angle and the symbol it reaches instead.
    pub note: Option<String>,
}

#[derive(Serialize)]
pub struct LimbOut {
    /// The symbol's name (`right_forward_low`).
    pub demonstrated: String,
    /// The symbol the limb classifies into.
    pub achieved: Option<String>,
    /// Angle (degrees) between the limb and the demonstrated symbol's direction.
    pub angle: f64,
    pub in_cell: bool,
}

/// What the hand plan left to this robot and what was chosen (`pipeline::choose`).
#[derive(Serialize)]
pub struct ChoiceOut {
    /// The first configuration's variant: 0 is the rule's own (`Retargeter::retarget_from`).
    pub start: usize,
    pub grasps: Vec<GraspChoiceOut>,
    /// How each transit (the start from the home configuration, each move into a grasp) was
    /// lowered.
    pub transits: Vec<TransitOut>,
}

#[derive(Serialize)]
pub struct TransitOut {
    pub segment: usize,
    pub task: usize,
    pub step: String,
    /// `cartesian` (the plan's straight line), `joint` (the straight joint-space line) or
    /// `planned` (a collision-free path planned around what the straight one hits).
    pub how: &'static str,
    /// Joint-space waypoints between the two ends (0 unless planned).
    pub via: usize,
}

#[derive(Serialize)]
pub struct GraspChoiceOut {
    pub task: usize,
    pub line: usize,
    /// Roll (rad) of the hand about the approach axis, relative to the hand plan's grasp frame.
    pub roll: f64,
    /// True when the roll is one of the target's symmetries (the very same grasp).
    pub equivalent: bool,
    /// How far (m, world +z) the grasp is raised on the object from the hand plan's grasp point,
    /// so that the hand clears the object's support (0 when the plan's own point does).
    pub lift: f64,
    /// Tilt (rad) of the hand about the grasp point toward coming from above (0: as planned).
    pub tilt: f64,
    /// How far (m) the grasp backs off along its approach so that the open hand stays on the
    /// object's surface, not in it (0 when the plan's grasp point already does).
    pub standoff: f64,
}

/// The collision check's result on a collision-free trajectory.
#[derive(Serialize)]
pub struct ClearanceOut {
    /// Every `distance` is within this (m) above the segment's true minimum.
    pub tolerance: f64,
    /// The smallest clearance over all segments (`null` if nothing was checked).
    pub minimum: Option<SegmentClearance>,
    pub segments: Vec<SegmentClearance>,
    /// Every contact the task allowed and that happened (the hand on what it grasps, a held
    /// object on its support), with its deepest overlap.
    pub allowed: Vec<AllowedOut>,
    /// The pairs not checked, by construction of the surface cut at the robot's stationary body.
    pub exempt: Vec<[String; 2]>,
}

#[derive(Serialize)]
pub struct AllowedOut {
    pub segment: usize,
    pub task: usize,
    pub between: [String; 2],
    /// `grasp` or `rest`.
    pub why: &'static str,
    /// The deepest overlap allowed (m), `null` when unbounded.
    pub allowance: Option<f64>,
    /// The deepest overlap found (m, ≥ 0) and when (s).
    pub depth: f64,
    pub time: f64,
}

#[derive(Serialize)]
pub struct SegmentClearance {
    pub segment: usize,
    pub task: usize,
    /// Signed distance (m) of the closest checked pair; `null` if no pair was checked.
    pub distance: Option<f64>,
    /// False when only a lower bound was computed (every pair stayed far apart).
    pub exact: bool,
    /// The two bodies, as `link "name"`, `fixture "name"`, `the hand`, ….
    pub between: Option<[String; 2]>,
    /// The instant (s) of that distance.
    pub time: f64,
}

#[derive(Serialize)]
pub struct Units {
    pub time: &'static str,
    pub position: &'static str,
    pub cartesian: &'static str,
    pub quaternion: &'static str,
}

#[derive(Serialize)]
pub struct Point {
    pub time: f64,
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub accelerations: Vec<f64>,
}

/// The document's points, each sampled from the trajectory as it is serialised: written to a
/// file, the points are never in memory together (the text of a point is about 500 bytes, its
/// instant here 8).
pub struct Points<'a> {
    pub trajectory: &'a Trajectory,
    pub times: &'a [f64],
}

impl Serialize for Points<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.times.iter().map(|&t| {
            let k = self.trajectory.knot(t);
            Point {
                time: r9(k.time),
                positions: r9s(&k.positions),
                velocities: r9s(&k.velocities),
                accelerations: r9s(&k.accelerations),
            }
        }))
    }
}

#[derive(Serialize)]
pub struct SegmentOut {
    pub index: usize,
    pub task: usize,
    pub task_kind: String,
    pub step: String,
    pub motion: &'static str,
    /// Byte range `[start, end)` of the task in the source file.
    pub span: [usize; 2],
    pub line: usize,
    pub start_time: f64,
    pub end_time: f64,
    pub rest_at_start: bool,
    pub rest_at_end: bool,
}

#[derive(Serialize)]
pub struct PostureEvent {
    pub segment: usize,
    pub task: usize,
    pub from: String,
    pub to: String,
    pub start_time: f64,
    pub end_time: f64,
}

#[derive(Serialize)]
pub struct PoseOut {
    /// World frame, m.
    pub position: [f64; 3],
    /// World frame, `[x, y, z, w]`, `w ≥ 0`.
    pub orientation: [f64; 4],
}

#[derive(Serialize)]
pub struct GuardedStep {
    pub pose: PoseOut,
    /// Every joint, in `joint_names` order.
    pub positions: Vec<f64>,
}

#[derive(Serialize)]
pub struct GuardedOut {
    pub segment: usize,
    pub task: usize,
    pub start_time: f64,
    pub end_time: f64,
    pub start: PoseOut,
    pub direction: [f64; 3],
    pub step: f64,
    pub max_steps: u32,
    pub max_travel: f64,
    pub stop: StopOut,
    pub steps: Vec<GuardedStep>,
}

#[derive(Serialize)]
pub struct StopOut {
    pub condition: &'static str,
    pub joints: Vec<String>,
}

#[derive(Serialize)]
pub struct Summary {
    pub duration: f64,
    pub points: usize,
    pub waypoints: usize,
    pub max_cartesian_deviation: Deviation,
    pub laban_respected: bool,
}

#[derive(Serialize)]
pub struct Deviation {
    pub position: f64,
    pub orientation: f64,
}
