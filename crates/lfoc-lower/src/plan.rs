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

use std::fmt::Write as _;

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

impl HandPlan {
    /// The plan with grasp `g` turned by `rolls[g]` (rad) about its approach axis, as
    /// [`GraspRolls`] says; missing entries count as 0. `rolled(&[])` is the plan itself.
    pub fn rolled(&self, rolls: &[f64]) -> HandPlan {
        self.adjusted(rolls, &[], &[])
    }

    /// The plan with grasp `g` raised by `lifts[g]` (m, world +z at the grasp, along the object),
    /// tilted by `tilts[g]` (rad, `expand::grasp_frame::tilt`) and turned by `rolls[g]` (rad)
    /// about its approach axis; missing entries count as 0. The hand's poses from the grasp's
    /// pre-pose to the next grasp move with it (the via points of a polyline within the grasp
    /// too), and the held object's motion is unchanged (`tool_from_object` takes the inverse).
    pub fn adjusted(&self, rolls: &[f64], lifts: &[f64], tilts: &[f64]) -> HandPlan {
        let mut plan = self.clone();
        if rolls.iter().chain(lifts).chain(tilts).all(|r| *r == 0.0) {
            return plan;
        }
        plan.applied_tilts = (0..self.grasps.len())
            .map(|g| tilts.get(g).copied().unwrap_or(0.0))
            .collect();
        plan.applied_rolls = (0..self.grasps.len())
            .map(|g| rolls.get(g).copied().unwrap_or(0.0))
            .collect();
        plan.applied_lifts = (0..self.grasps.len())
            .map(|g| lifts.get(g).copied().unwrap_or(0.0))
            .collect();
        // Per grasp, the tool-frame motion `G = T(o) · Rz(roll)` every pose of the grasp takes:
        // `o` is the raise along world +z in the tool frame of the grasp pose (the end of its
        // approach), so it is the same point of the object for every pose that holds it.
        let adjust: Vec<Pose> = self
            .grasps
            .iter()
            .enumerate()
            .map(|(g, grasp)| {
                let lift = lifts.get(g).copied().unwrap_or(0.0);
                let roll = rolls.get(g).copied().unwrap_or(0.0);
                let tilt = tilts.get(g).copied().unwrap_or(0.0);
                let at = self.segments[grasp.first].motion.end();
                let offset = at.rotation.inverse() * Vec3::new(0.0, 0.0, lift);
                Pose::from_parts(
                    Translation3::from(offset),
                    crate::expand::grasp_frame::tilt(&at, tilt)
                        * Quat::from_axis_angle(&Vec3::z_axis(), roll),
                )
            })
            .collect();
        let roll_of = |g: usize| g;
        // The grasp whose adjustment each segment's start and end take (`None`: before the first).
        let n = plan.segments.len();
        let mut at: Vec<(Option<usize>, Option<usize>)> = vec![(None, None); n];
        for (g, grasp) in self.grasps.iter().enumerate() {
            let end = self
                .grasps
                .get(g + 1)
                .map_or(n, |next| next.transit.unwrap_or(next.first));
            for slot in at.iter_mut().take(end).skip(grasp.first) {
                *slot = (Some(roll_of(g)), Some(roll_of(g)));
            }
            if let Some(t) = grasp.transit {
                let before = g.checked_sub(1);
                at[t] = (before, Some(roll_of(g)));
            }
        }
        let turn = |pose: &Pose, g: Option<usize>| match g {
            Some(g) if adjust[g] != Pose::identity() => pose * adjust[g],
            _ => *pose,
        };
        for (seg, &(g0, g1)) in plan.segments.iter_mut().zip(&at) {
            match &mut seg.motion {
                Motion::Cartesian(m) => {
                    // A polyline's via points are tool origins on the way: within one grasp they
                    // move as the poses there do (a wipe's path, raised with its grasp).
                    if let (Path::Polyline { via }, Some(g), true) = (&m.path, g0, g0 == g1) {
                        let corners = m.corners();
                        let total = m.length();
                        let mut along = 0.0;
                        let moved: Vec<Vec3> = corners
                            .windows(2)
                            .take(via.len())
                            .map(|w| {
                                along += (w[1] - w[0]).norm();
                                let s = if total > 0.0 { along / total } else { 0.0 };
                                turn(&m.pose_at(s), Some(g)).translation.vector
                            })
                            .collect();
                        m.path = Path::Polyline { via: moved };
                    }
                    m.start = turn(&m.start, g0);
                    m.end = turn(&m.end, g1);
                    let rotation =
                        |g: Option<usize>| g.map_or(Quat::identity(), |g| adjust[g].rotation);
                    if m.orientation == OrientationRule::Keep && rotation(g0) != rotation(g1) {
                        m.orientation = OrientationRule::Slerp;
                    }
                }
                Motion::Posture(p) => p.world_from_tool = turn(&p.world_from_tool, g0),
                Motion::Guarded(g) => {
                    g.start = turn(&g.start, g0);
                    for step in &mut g.steps {
                        *step = turn(step, g0);
                    }
                }
            }
            if let Some(h) = &mut seg.holding {
                if let Some(g) = g0 {
                    h.tool_from_object = adjust[g].inverse() * h.tool_from_object;
                }
            }
        }
        if let Some(first) = plan.segments.first() {
            plan.initial_pose = first.motion.start();
        }
        plan
    }
}

// ---------------------------------------------------------------------------------------------
// Text form: `lfoc compile --emit hand-plan` and the insta snapshots.

/// Decimal places of lengths (0.1 mm) and of quaternion components and angles in the text form.
const DIGITS: usize = 4;

impl HandPlan {
    /// The deterministic text form: a header, then per segment one line describing it and one
    /// line per pose it names. Fixed precision, negative zero printed as zero, quaternions as
    /// `(x, y, z, w)` with `w ≥ 0`.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let side = match self.laterality {
            Laterality::Left => "left",
            Laterality::Right => "right",
        };
        let _ = writeln!(
            out,
            "hand-plan hand={} side={side} units=m,rad quaternion=xyzw",
            self.hand_model
        );
        let _ = writeln!(
            out,
            "initial posture={} laban={} start={}",
            self.initial_posture,
            self.initial_hint.laban.map_or("-".to_string(), |l| format!(
                "{}/{}",
                l.upper_arm.ites_label(),
                l.forearm.ites_label()
            )),
            self.initial_hint
                .start
                .map_or("-".to_string(), |p| vec_text(&p)),
        );
        let _ = writeln!(out, "  pose {}", pose_text(&self.initial_pose));
        for grasp in &self.grasps {
            let angles: Vec<String> = grasp.angles.iter().map(|a| num(*a)).collect();
            let _ = writeln!(
                out,
                "grasp task {} line {} approach=seg {} transit={} rolls=[{}] equivalent={}",
                grasp.origin.index,
                grasp.origin.line,
                grasp.first,
                grasp
                    .transit
                    .map_or("-".to_string(), |t| format!("seg {t}")),
                angles.join(", "),
                grasp.equivalent
            );
            // The raise per roll, only where a roll needs one (the plan's own point clears).
            if grasp.lifts.iter().any(|l| *l != 0.0) {
                let lifts: Vec<String> = grasp.lifts.iter().map(|l| num(*l)).collect();
                let _ = writeln!(out, "  lifts=[{}]", lifts.join(", "));
            }
            if grasp.tilts.iter().any(|l| *l != 0.0) {
                let tilts: Vec<String> = grasp.tilts.iter().map(|l| num(*l)).collect();
                let _ = writeln!(out, "  tilts=[{}]", tilts.join(", "));
            }
        }
        for (i, seg) in self.segments.iter().enumerate() {
            segment_text(&mut out, i, seg);
        }
        out
    }
}

fn segment_text(out: &mut String, i: usize, seg: &Segment) {
    let rest = match (seg.rest_at_start, seg.rest_at_end) {
        (true, true) => "both",
        (true, false) => "start",
        (false, true) => "end",
        (false, false) => "none",
    };
    let holding = seg
        .holding
        .map_or("-".to_string(), |h| grasped_text(h.what));
    let touching = seg.touching.map_or("-".to_string(), grasped_text);
    let head = format!(
        "seg {i} task {}:{} line {} step {} rest={rest} holding={holding} touching={touching}",
        seg.origin.index, seg.task_kind, seg.origin.line, seg.step
    );
    match &seg.motion {
        Motion::Cartesian(m) => {
            let (path, orient) = match &m.path {
                Path::Line => ("line".to_string(), orientation_text(m.orientation)),
                Path::Polyline { via } => (
                    format!("polyline via={}", via.len()),
                    orientation_text(m.orientation),
                ),
                Path::Arc {
                    axis,
                    centre,
                    angle,
                } => (
                    format!(
                        "arc axis={} centre={} angle={}",
                        vec_text(&axis.into_inner()),
                        vec_text(centre),
                        num(*angle)
                    ),
                    orientation_text(m.orientation),
                ),
            };
            let _ = writeln!(
                out,
                "{head} cartesian {path} orientation={orient} length={}",
                num(m.length())
            );
            let _ = writeln!(out, "  from {}", pose_text(&m.start));
            if let Path::Polyline { via } = &m.path {
                for p in via {
                    let _ = writeln!(out, "  via  p={}", vec_text(p));
                }
            }
            let _ = writeln!(out, "  to   {}", pose_text(&m.end));
        }
        Motion::Posture(p) => {
            let _ = writeln!(out, "{head} posture {} -> {}", p.from, p.to);
            let _ = writeln!(out, "  at   {}", pose_text(&p.world_from_tool));
        }
        Motion::Guarded(g) => {
            let _ = writeln!(
                out,
                "{head} guarded direction={} step={} steps={} max_steps={} max_travel={} stop={}",
                vec_text(&g.direction.into_inner()),
                num(g.step),
                g.steps.len(),
                g.max_steps,
                num(g.max_travel),
                g.stop.as_str()
            );
            let _ = writeln!(out, "  from {}", pose_text(&g.start));
            for (k, step) in g.steps.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "  step {} p={}",
                    k + 1,
                    vec_text(&step.translation.vector)
                );
            }
        }
    }
    if let Some(h) = &seg.holding {
        let _ = writeln!(out, "  tool_from_object {}", pose_text(&h.tool_from_object));
    }
}

fn orientation_text(rule: OrientationRule) -> &'static str {
    match rule {
        OrientationRule::Keep => "keep",
        OrientationRule::Slerp => "slerp",
        OrientationRule::Rigid => "rigid",
    }
}

fn grasped_text(g: Grasped) -> String {
    match g {
        Grasped::Object(id) => format!("object#{}", id.0),
        Grasped::Handle(id) => format!("handle#{}", id.0),
    }
}

/// A number at fixed precision, with negative zero (and anything that rounds to it) as zero.
pub fn num(x: f64) -> String {
    let text = format!("{x:.DIGITS$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

fn vec_text(v: &Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// `p=(x, y, z) q=(x, y, z, w)`, the quaternion sign chosen so that `w ≥ 0` (and the first
/// non-zero of x, y, z positive when `w` is zero) so that equal rotations print equally.
pub fn pose_text(pose: &Pose) -> String {
    let q = pose.rotation.coords; // [x, y, z, w]
    let flip = if q.w.abs() > 1e-12 {
        q.w < 0.0
    } else {
        q.iter()
            .take(3)
            .find(|c| c.abs() > 1e-12)
            .is_some_and(|c| *c < 0.0)
    };
    let q = if flip { -q } else { q };
    format!(
        "p={} q=({}, {}, {}, {})",
        vec_text(&pose.translation.vector),
        num(q.x),
        num(q.y),
        num(q.z),
        num(q.w)
    )
}

// ---------------------------------------------------------------------------------------------
// The joint path: the hand plan retargeted onto one robot (`retarget::retarget`), before timing.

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
///   `retarget` (checked at quarter points); `max_deviation` is the largest found.
/// - **No flips.** Neighbouring points differ by at most `retarget::MAX_JOINT_STEP` per joint;
///   continuous joints are unwrapped (no jump of 2π between neighbours).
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
