//! The serialisable mirror types of the output formats, and their construction from the IRs.
//! This is the only module (with `text.rs`) that names `serde` for output.

use serde::Serialize;

use super::{motion_kind, pick, segment_times, Lowered};
use crate::collision::Clearance;
use crate::plan::Motion;
use crate::trajectory::Knot;
use lfoc_core::geometry::Pose;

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

fn r9(x: f64) -> f64 {
    round(x, 9)
}

fn r9s(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| r9(x)).collect()
}

fn r6(x: f64) -> f64 {
    round(x, 6)
}

#[derive(Serialize)]
pub struct Document {
    pub format: &'static str,
    pub target: String,
    pub hand: String,
    pub units: Units,
    pub joint_names: Vec<String>,
    pub arm_joints: Vec<String>,
    pub hand_joints: Vec<String>,
    pub points: Vec<Point>,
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

fn limb_out(r: &lfoc_robot::laban::LimbReading) -> LimbOut {
    LimbOut {
        demonstrated: r.demonstrated.name(),
        achieved: r.achieved.map(|a| a.name()),
        angle: round(r.angle.to_degrees(), 3),
        in_cell: r.in_cell(),
    }
}

/// `the forearm is 41.2° from forward_normal; the nearest symbol lfoc reached is forward_low`.
fn laban_note(a: &crate::plan::LabanAgreement) -> Option<String> {
    let parts: Vec<String> = [("upper arm", &a.upper_arm), ("forearm", &a.forearm)]
        .into_iter()
        .filter(|(_, r)| !r.in_cell())
        .map(|(limb, r)| {
            format!(
                "the {limb} is {:.1}° from {}; the nearest symbol reached is {}",
                r.angle.to_degrees(),
                r.demonstrated.name(),
                r.achieved.map_or("none".to_string(), |d| d.name())
            )
        })
        .collect();
    (!parts.is_empty()).then(|| parts.join("; "))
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

fn segment_clearance(c: &Clearance) -> SegmentClearance {
    SegmentClearance {
        segment: c.segment,
        task: c.origin.index,
        distance: c.distance.map(r6),
        exact: c.exact,
        between: c.pair.as_ref().map(|(a, b)| [a.to_string(), b.to_string()]),
        time: r9(c.time),
    }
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

fn pose_out(p: &Pose) -> PoseOut {
    let q = p.rotation.coords;
    let q = if q.w < 0.0 { -q } else { q };
    let t = p.translation.vector;
    PoseOut {
        position: [r6(t.x), r6(t.y), r6(t.z)],
        orientation: [r6(q.x), r6(q.y), r6(q.z), r6(q.w)],
    }
}

pub fn document(lowered: &Lowered, knots: &[Knot]) -> Document {
    let path = lowered.path;
    let plan = lowered.plan;
    let points = knots
        .iter()
        .map(|k| Point {
            time: r9(k.time),
            positions: r9s(&k.positions),
            velocities: r9s(&k.velocities),
            accelerations: r9s(&k.accelerations),
        })
        .collect();
    let mut segments = Vec::with_capacity(plan.segments.len());
    let mut hand_postures = Vec::new();
    for (i, seg) in plan.segments.iter().enumerate() {
        let (start, end) = segment_times(lowered, i);
        segments.push(SegmentOut {
            index: i,
            task: seg.origin.index,
            task_kind: seg.task_kind.clone(),
            step: seg.step.clone(),
            motion: if path.in_joint_space(i) {
                "joint"
            } else {
                motion_kind(&seg.motion)
            },
            span: [seg.origin.span.start, seg.origin.span.end],
            line: seg.origin.line,
            start_time: r9(start),
            end_time: r9(end),
            rest_at_start: seg.rest_at_start,
            rest_at_end: seg.rest_at_end,
        });
        if let Motion::Posture(p) = &seg.motion {
            hand_postures.push(PostureEvent {
                segment: i,
                task: seg.origin.index,
                from: p.from.clone(),
                to: p.to.clone(),
                start_time: r9(start),
                end_time: r9(end),
            });
        }
    }
    let guarded = path
        .guarded
        .iter()
        .filter_map(|gj| {
            let seg = plan.segments.get(gj.segment)?;
            let Motion::Guarded(g) = &seg.motion else {
                return None;
            };
            let (start, end) = segment_times(lowered, gj.segment);
            let d = g.direction.into_inner();
            Some(GuardedOut {
                segment: gj.segment,
                task: seg.origin.index,
                start_time: r9(start),
                end_time: r9(end),
                start: pose_out(&g.start),
                direction: [r6(d.x), r6(d.y), r6(d.z)],
                step: r6(g.step),
                max_steps: g.max_steps,
                max_travel: r6(g.max_travel),
                stop: StopOut {
                    condition: g.stop.as_str(),
                    joints: lowered.contact_joints.to_vec(),
                },
                steps: g
                    .steps
                    .iter()
                    .zip(&gj.steps)
                    .map(|(pose, q)| GuardedStep {
                        pose: pose_out(pose),
                        positions: r9s(q),
                    })
                    .collect(),
            })
        })
        .collect();
    Document {
        format: FORMAT,
        target: path.target.clone(),
        hand: plan.hand_model.clone(),
        units: Units {
            time: "s",
            position: "rad or m per joint; velocities per s, accelerations per s²",
            cartesian: "m, world frame",
            quaternion: "xyzw",
        },
        joint_names: path.joint_names.clone(),
        arm_joints: path.joint_names[..path.arm_dof].to_vec(),
        hand_joints: path.joint_names[path.arm_dof..].to_vec(),
        points,
        segments,
        hand_postures,
        guarded,
        clearance: ClearanceOut {
            tolerance: r6(lowered.clearance.tolerance),
            minimum: lowered.clearance.minimum().map(segment_clearance),
            segments: lowered
                .clearance
                .segments
                .iter()
                .map(segment_clearance)
                .collect(),
            allowed: lowered
                .clearance
                .allowed
                .iter()
                .map(|c| AllowedOut {
                    segment: c.segment,
                    task: c.origin.index,
                    between: [c.a.to_string(), c.b.to_string()],
                    why: c.why,
                    allowance: c.allowance.is_finite().then(|| r6(c.allowance)),
                    depth: r6(c.depth),
                    time: r9(c.time),
                })
                .collect(),
            exempt: lowered
                .clearance
                .exempt
                .iter()
                .map(|(a, b)| [a.to_string(), b.to_string()])
                .collect(),
        },
        choice: ChoiceOut {
            start: path.start,
            grasps: plan
                .grasps
                .iter()
                .enumerate()
                .map(|(g, grasp)| {
                    let roll = plan.applied_rolls.get(g).copied().unwrap_or(0.0);
                    let tilt = plan.applied_tilts.get(g).copied().unwrap_or(0.0);
                    let k = grasp
                        .angles
                        .iter()
                        .position(|a| (a - roll).abs() < 1e-12)
                        .unwrap_or(0);
                    GraspChoiceOut {
                        task: grasp.origin.index,
                        line: grasp.origin.line,
                        roll: r9(roll),
                        equivalent: tilt == 0.0 && k < grasp.equivalent,
                        lift: r6(plan.applied_lifts.get(g).copied().unwrap_or(0.0)),
                        tilt: r9(tilt),
                    }
                })
                .collect(),
            transits: path
                .transits
                .iter()
                .filter_map(|t| {
                    let seg = plan.segments.get(t.segment)?;
                    Some(TransitOut {
                        segment: t.segment,
                        task: seg.origin.index,
                        step: seg.step.clone(),
                        how: t.how.as_str(),
                        via: t.via,
                    })
                })
                .collect(),
        },
        laban: path
            .laban
            .iter()
            .map(|a| LabanOut {
                task: a.origin.index,
                line: a.origin.line,
                time: r9(lowered
                    .trajectory
                    .waypoint_times()
                    .get(a.point)
                    .copied()
                    .unwrap_or(0.0)),
                upper_arm: limb_out(&a.upper_arm),
                forearm: limb_out(&a.forearm),
                note: laban_note(a),
            })
            .collect(),
        summary: Summary {
            duration: r9(lowered.trajectory.duration()),
            points: knots.len(),
            waypoints: path.points.len(),
            max_cartesian_deviation: Deviation {
                position: r6(lowered.deviation.0),
                orientation: r6(lowered.deviation.1),
            },
            laban_respected: path.laban_respected,
        },
    }
}

// ---------------------------------------------------------------------------------------------
// ROS 2 trajectory_msgs/JointTrajectory.

#[derive(Serialize)]
pub struct RosTrajectory {
    pub header: RosHeader,
    pub joint_names: Vec<String>,
    pub points: Vec<RosPoint>,
}

#[derive(Serialize)]
pub struct RosHeader {
    pub stamp: RosTime,
    pub frame_id: String,
}

/// `builtin_interfaces/Time` and `Duration` share this shape.
#[derive(Serialize, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
pub struct RosTime {
    pub sec: i32,
    pub nanosec: u32,
}

#[derive(Serialize)]
pub struct RosPoint {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub accelerations: Vec<f64>,
    pub effort: Vec<f64>,
    pub time_from_start: RosTime,
}

/// Seconds as `{sec, nanosec}`, rounded to the nanosecond.
pub fn ros_time(t: f64) -> RosTime {
    let ns = (t * 1e9).round().max(0.0) as u64;
    RosTime {
        sec: (ns / 1_000_000_000).min(i32::MAX as u64) as i32,
        nanosec: (ns % 1_000_000_000) as u32,
    }
}

pub fn ros(lowered: &Lowered, knots: &[Knot], columns: &[usize]) -> RosTrajectory {
    let names = columns
        .iter()
        .map(|&c| lowered.path.joint_names[c].clone())
        .collect();
    let last = knots.len().saturating_sub(1);
    let points = knots
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let mut velocities = r9s(&pick(&k.velocities, columns));
            if i == last {
                // The trajectory ends at rest exactly; say so in the message.
                velocities.iter_mut().for_each(|v| *v = 0.0);
            }
            RosPoint {
                positions: r9s(&pick(&k.positions, columns)),
                velocities,
                accelerations: r9s(&pick(&k.accelerations, columns)),
                effort: Vec::new(),
                time_from_start: ros_time(k.time),
            }
        })
        .collect();
    RosTrajectory {
        header: RosHeader {
            stamp: RosTime { sec: 0, nanosec: 0 },
            frame_id: lowered.base_frame.to_string(),
        },
        joint_names: names,
        points,
    }
}
