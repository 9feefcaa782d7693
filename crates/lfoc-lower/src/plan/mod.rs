//! `plan::HandPlan`: what the hand does over the whole task sequence, before any robot is chosen.
//! Skill expansion (`expand::expand`) produces it from a `checked::Program`; retargeting cuts its
//! Cartesian segments into ≤ 5 cm pieces, solves IK on one target and hands the joint path to time
//! parameterisation. The plan is identical for every target: it depends only on the program, the
//! skill library and the hand model.
//!
//! The pose of the hand is always the pose of its **tool frame** in the world, `world_from_tool`
//! (metres, world frame z up). Tool +z is the approach direction, pointing from the hand into what
//! it grasps; tool +x is the wrap axis (the axis of an enveloped cylinder); the origin is the grasp
//! point (see `expand::grasp_frame`).
//!
//! The plan fixes each grasp up to its roll about the approach line: `grasps` lists, per grasp,
//! the rolls about tool +z a robot may use (the target's symmetries first).
//! into the one a robot executes with one of them per grasp; retargeting chooses (see
//! `pipeline::lower`), and the hand plan printed by `--emit hand-plan` is the unrolled one.

mod adjust;
mod joint;
mod text;

pub use adjust::{END_STEP, START_STEP};
pub use joint::{
    GuardedJoints, JointPath, JointPoint, JointSegment, LabanAgreement, TransitKind, TransitPath,
};
pub use text::{num, pose_text};

use lfoc_check::checked::{Grasped, Laban, Laterality, TaskOrigin};
use lfoc_core::geometry::{Pose, Quat, Translation3, Unit, Vec3};

/// The hand's plan for one program.
///
/// Invariants (established by `expand::expand`, relied on by retargeting and timing):
/// - **Continuity.** Each segment starts exactly (bit for bit) at the pose where the previous one
///   ended; the first segment starts at `initial_pose`; the hand starts in `initial_posture`
///   and each posture segment's `from` is the posture the previous posture segment went `to`.
/// - **Traceability.** Every segment names the task it lowers (`origin`), in program order:
///   origins never go backwards.
/// - **Rest.** `rest_at_start`/`rest_at_end` mark where the hand must be at rest: the start and
///   end of the plan, both ends of a posture change and of a guarded segment (so also the end of
///   the motion before it and the start of the motion after it). Everywhere else the hand moves
///   through the junction with continuous velocity.
/// - **Held objects.** While a segment carries `holding`, the held object's pose at every instant
///   is `world_from_tool · tool_from_object`; at every task boundary it equals the checker's
///   `Task::before`/`Task::after` pose (checked by expansion).
/// - All numbers are finite, SI (m, rad); all directions are unit vectors in the world frame.
#[derive(Clone, Debug, PartialEq)]
pub struct HandPlan {
    /// Hand model name, as in `stdlib/hands/<model>.toml`.
    pub hand_model: String,
    pub laterality: Laterality,
    /// Posture the hand is in before the first segment (the hand's open posture).
    pub initial_posture: String,
    /// The tool pose at which the plan starts.
    pub initial_pose: Pose,
    /// Demonstrated arm pose of the first task, for the first IK solve.
    pub initial_hint: InitialHint,
    /// Every task's demonstrated Labanotation, in program order: the arm posture retargeting
    /// steers toward and measures (`retarget`, `JointPath::laban`).
    pub demonstrated: Vec<TaskLaban>,
    pub segments: Vec<Segment>,
    /// The grasps in program order, each with the rolls a robot may use.
    pub grasps: Vec<GraspRolls>,
    /// The roll (rad) applied to each grasp by [`HandPlan::rolled`]; empty in the hand plan
    /// itself (all 0).
    pub applied_rolls: Vec<f64>,
    /// The raise (m) applied to each grasp (`HandPlan::adjusted`); empty for the plan as expanded.
    pub applied_lifts: Vec<f64>,
    /// The tilt (rad) applied to each grasp (`HandPlan::adjusted`); empty for the plan as expanded.
    pub applied_tilts: Vec<f64>,
    /// The standoff (m) applied to each grasp along its approach (`HandPlan::adjusted_standing_off`,
    /// the open hand on the surface of what it grasps); empty for the plan as expanded.
    pub applied_standoffs: Vec<f64>,
}

/// One grasp's freedom about its approach axis.
///
/// A roll `θ` of grasp `g` turns every tool pose from segment `first` (the approach) up to the
/// next grasp's transit or approach by `Rz(θ)` about tool +z: `world_from_tool · Rz(θ)`. Positions
/// do not change, the held object's `tool_from_object` becomes `Rz(−θ) · tool_from_object`, so
/// the object moves exactly as before. A transit into the next grasp turns from this grasp's roll
/// to the next one's.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspRolls {
    /// The task of the grasp.
    pub origin: TaskOrigin,
    /// The approach segment.
    pub first: usize,
    /// The transit segment that brings the hand to this grasp's pre-pose, if there is one.
    pub transit: Option<usize>,
    /// Rolls (rad) in the order to try them; `angles[0] == 0.0` unless that roll cannot clear
    /// the support (`expand::grasp_frame::clearance_lift`).
    pub angles: Vec<f64>,
    /// Per entry of `angles`: how far (m, world +z at the grasp) the grasp is raised on the
    /// object so that the hand clears the object's support (0 when it already does).
    pub lifts: Vec<f64>,
    /// Per entry of `angles`: the tilt (rad) of the hand about the grasp point toward coming from
    /// above (`expand::grasp_frame::tilt`); the untilted entries come first.
    pub tilts: Vec<f64>,
    /// How many of `angles`, from the first, give the very same grasp (the target's
    /// symmetries); the rest turn the hand to another grasp of the same approach and type.
    pub equivalent: usize,
}

/// What the demonstration says about the arm at the start (lfo_theory.md §3): used to pick the
/// first IK solution among the redundant ones; later solves seed from the previous one.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct InitialHint {
    pub laban: Option<Laban>,
    /// Demonstrated hand position at the start of the first task (world, m).
    pub start: Option<Vec3>,
}

/// The Labanotation a task carries: the demonstrator's arm at the end of the task (as
/// observation writes it, lfo_theory.md §2.3 `end_laban`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskLaban {
    pub origin: TaskOrigin,
    pub laban: Laban,
}

impl HandPlan {
    /// The demonstrated posture segment `i` steers toward: that of the latest task up to and
    /// including the segment's own that carries a Labanotation (so the posture of a grasp holds
    /// until the release, unless a later task demonstrates another), or, before the first such
    /// task, the first one's.
    pub fn posture_of_segment(&self, i: usize) -> Option<&TaskLaban> {
        let task = self.segments.get(i)?.origin.index;
        self.demonstrated
            .iter()
            .rev()
            .find(|d| d.origin.index <= task)
            .or(self.demonstrated.first())
    }

    /// The last segment of task `index` (where its demonstrated Labanotation is measured).
    pub fn last_segment_of_task(&self, index: usize) -> Option<usize> {
        self.segments.iter().rposition(|s| s.origin.index == index)
    }
}

/// One piece of the plan: a motion of the tool frame, a change of finger posture, or a guarded
/// descent.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// The task this segment lowers.
    pub origin: TaskOrigin,
    /// The task kind (`ptg12`) and the skill step that made the segment (`approach`,
    /// `pre-grasp`, `transit`, …), for people reading the plan.
    pub task_kind: String,
    pub step: String,
    pub motion: Motion,
    pub rest_at_start: bool,
    pub rest_at_end: bool,
    /// What the hand carries during the segment (collision checking attaches it to the hand).
    pub holding: Option<Holding>,
    /// What the hand is meant to touch during the segment without holding it (the final part
    /// of an approach, closing, opening): collision checking allows this contact.
    pub touching: Option<Grasped>,
}

/// A held object or handle and where it sits in the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Holding {
    pub what: Grasped,
    /// The held body's frame in the tool frame (for a handle: the articulated body's frame).
    pub tool_from_object: Pose,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Motion {
    Cartesian(CartesianMotion),
    Posture(PostureChange),
    Guarded(GuardedMotion),
}

/// The tool frame moves from `start` to `end` along `path`, turning as `orientation` says.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianMotion {
    pub start: Pose,
    pub end: Pose,
    pub path: Path,
    pub orientation: OrientationRule,
}

/// The curve the tool origin follows.
#[derive(Clone, Debug, PartialEq)]
pub enum Path {
    /// The straight segment from start to end.
    Line,
    /// Straight pieces through these tool-origin positions (world, m), start and end excluded.
    Polyline { via: Vec<Vec3> },
    /// The rigid rotation of the start pose about `axis` (unit, world) through `centre` (world,
    /// m) by `angle` (rad, right-handed); the end pose is that rotation applied to the start.
    Arc {
        axis: Unit<Vec3>,
        centre: Vec3,
        angle: f64,
    },
}

/// How the tool orientation evolves along the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrientationRule {
    /// Constant: `start.rotation == end.rotation` (ptg11, carrying upright, departing).
    Keep,
    /// Spherical interpolation from start to end, by the fraction of path length travelled.
    Slerp,
    /// The orientation turns with the arc (`Path::Arc` only).
    Rigid,
}

/// The fingers move from one named posture of the hand model to another; the tool frame stays at
/// `world_from_tool`.
#[derive(Clone, Debug, PartialEq)]
pub struct PostureChange {
    pub from: String,
    pub to: String,
    pub world_from_tool: Pose,
}

/// A descent that a controller executes step by step and stops at contact (lfo_theory.md §9):
/// absolute goals `start + k·step·direction` for k = 1, 2, …; `steps` holds the goals precomputed
/// up to the nominal landing (the last may be shorter than `step`, so that it lands exactly);
/// without contact the controller may continue the same progression up to `max_steps` goals in
/// all (`max_travel = max_steps · step`).
#[derive(Clone, Debug, PartialEq)]
pub struct GuardedMotion {
    pub start: Pose,
    pub direction: Unit<Vec3>,
    /// Step length (m).
    pub step: f64,
    /// Precomputed goals, the last one the nominal landing; orientation is that of `start`.
    pub steps: Vec<Pose>,
    pub max_steps: u32,
    /// Longest descent the controller may make before it gives up (m).
    pub max_travel: f64,
    pub stop: StopCondition,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopCondition {
    /// Stop when a contact-sensing finger joint's effort changes (the hand's manifest says which
    /// joints sense contact).
    Contact,
}

impl StopCondition {
    pub fn as_str(self) -> &'static str {
        match self {
            StopCondition::Contact => "contact",
        }
    }
}

impl Motion {
    /// Tool pose at the start of the segment.
    pub fn start(&self) -> Pose {
        match self {
            Motion::Cartesian(m) => m.start,
            Motion::Posture(p) => p.world_from_tool,
            Motion::Guarded(g) => g.start,
        }
    }

    /// Tool pose at the end of the segment (for a guarded segment: the nominal landing).
    pub fn end(&self) -> Pose {
        match self {
            Motion::Cartesian(m) => m.end,
            Motion::Posture(p) => p.world_from_tool,
            Motion::Guarded(g) => g.steps.last().copied().unwrap_or(g.start),
        }
    }
}

impl CartesianMotion {
    /// The tool-origin positions the path passes through, start and end included.
    pub fn corners(&self) -> Vec<Vec3> {
        let mut corners = vec![self.start.translation.vector];
        if let Path::Polyline { via } = &self.path {
            corners.extend(via.iter().copied());
        }
        corners.push(self.end.translation.vector);
        corners
    }

    /// Length of the tool origin's path (m).
    pub fn length(&self) -> f64 {
        match &self.path {
            Path::Arc {
                axis,
                centre,
                angle,
            } => {
                let lever = self.start.translation.vector - centre;
                let radial = lever - axis.into_inner() * axis.dot(&lever);
                radial.norm() * angle.abs()
            }
            _ => self
                .corners()
                .windows(2)
                .map(|w| (w[1] - w[0]).norm())
                .sum(),
        }
    }

    /// The tool pose after the fraction `s ∈ [0, 1]` of the path (by length for lines and
    /// polylines, by angle for arcs). Retargeting samples the path with this.
    pub fn pose_at(&self, s: f64) -> Pose {
        let s = s.clamp(0.0, 1.0);
        if let Path::Arc {
            axis,
            centre,
            angle,
        } = &self.path
        {
            return rotation_about(axis, centre, angle * s) * self.start;
        }
        let corners = self.corners();
        let total = self.length();
        let position = if total <= 0.0 {
            corners[0]
        } else {
            point_along(&corners, s * total)
        };
        let rotation = match self.orientation {
            OrientationRule::Keep => self.start.rotation,
            OrientationRule::Slerp | OrientationRule::Rigid => {
                self.start.rotation.slerp(&self.end.rotation, s)
            }
        };
        Pose::from_parts(Translation3::from(position), rotation)
    }
}

/// The point at arc length `distance` along the polyline through `corners`.
fn point_along(corners: &[Vec3], distance: f64) -> Vec3 {
    let mut left = distance;
    for w in corners.windows(2) {
        let piece = (w[1] - w[0]).norm();
        if left <= piece && piece > 0.0 {
            return w[0] + (w[1] - w[0]) * (left / piece);
        }
        left -= piece;
    }
    corners[corners.len() - 1]
}

/// The rigid motion that rotates by `angle` (rad) about `axis` through `centre` (world).
pub fn rotation_about(axis: &Unit<Vec3>, centre: &Vec3, angle: f64) -> Pose {
    let rotation = Quat::from_axis_angle(axis, angle);
    let translation = centre - rotation * centre;
    Pose::from_parts(Translation3::from(translation), rotation)
}
