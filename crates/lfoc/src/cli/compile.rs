//! `lfoc compile --target NAME FILE`: the whole pipeline, parse → check → expand → retarget →
//! time → collision check → emit, and the library functions behind it.
//!
//! The pure part is [`lower`] (from a `checked::Program` to the output text, through the named
//! stage functions [`expand_stage`], [`retarget_stage`], [`time_stage`], [`interval_deviations`],
//! [`collision_stage`] and [`emit_stage`], which the benchmark times one by one) and [`compile`] (from source
//! text). The command itself reads the files, writes `-o` atomically (a temporary file in the
//! same directory, renamed over the target only when everything succeeded) and renders
//! diagnostics.
//!
//! `--scene FILE` replaces object poses with execution-time estimates (docs/output.md, "Scene
//! estimates"): `{"format": "lfoc.scene/1", "objects": {"box": {"position": [x, y, z],
//! "orientation": [x, y, z, w]}}}`, applied to the parsed program before checking, so the
//! checker and every later stage see the estimated scene.

use std::path::{Path, PathBuf};

use super::{render, Format as DiagFormat, FormatArg, Outcome};
use crate::check;
use crate::checked;
use crate::collision::{
    self, segment_end_times, ClearanceReport, CollisionError, CollisionWorld, Timeline,
};
use crate::diag::Diagnostic;
use crate::emit::{self, Format, Joints, Lowered};
use crate::expand::{self, HandSpec, SkillLibrary};
use crate::geometry::{pose, Pose, Quat, Vec3};
use crate::library::Library;
use crate::plan::{HandPlan, JointPath};
use crate::retarget::{
    path_pose, RetargetError, RetargetErrorKind, Retargeter, MAX_DEVIATION_ORIENTATION,
    MAX_DEVIATION_POSITION,
};
use crate::robot;
use crate::robot::target::Target;
use crate::syntax::{self, ast};
use crate::timing::{self, JointLimits, Waypoint};
use crate::trajectory::Trajectory;
use crate::world::{DiskWorld, World};

/// Finger joints have no acceleration limit in the hand files: they may reach full speed in
/// 1/5 s (acceleration = 5 s⁻¹ × velocity limit).
pub const FINGER_ACCELERATION_PER_VELOCITY: f64 = 5.0;
/// Quaternions in a scene file must have a norm within this of 1.
const UNIT_TOLERANCE: f64 = 1e-6;
/// Tilt (rad) of an estimated object orientation from a pure yaw that a scene file may carry:
/// the language places objects by position and yaw, so a tilted estimate cannot be represented.
const MAX_TILT: f64 = 0.017_453_292_519_943_295;

#[derive(clap::Args, Clone, Debug)]
pub struct Args {
    /// Target robot: a bundled name (`lfoc targets`) or a directory with manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Task program.
    pub file: PathBuf,
    /// Execution-time object pose estimates (JSON, docs/output.md).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Robot base placement in the world, replacing the manifest's: x,y,z (m), yaw (rad).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,yaw")]
    pub base: Option<String>,
    /// Output form, the same as `--format json|ros|ros-yaml|csv` (default json).
    #[arg(long, value_enum)]
    pub to: Option<OutputFormat>,
    /// How to print diagnostics (the `--format human|json` of the other commands).
    #[arg(long, value_enum, default_value_t = DiagFormat::Human)]
    pub message_format: DiagFormat,
    /// What to print: the timed trajectory, or the robot-agnostic hand plan.
    #[arg(long, value_enum, default_value_t = EmitKind::Trajectory)]
    pub emit: EmitKind,
    /// Joints of the ROS and CSV forms (a ROS controller drives one group).
    #[arg(long, value_enum, default_value_t = JointGroup::All)]
    pub joints: JointGroup,
    /// Write the output here (atomically) instead of stdout.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutputFormat {
    /// lfoc.trajectory/1 (docs/output.md).
    Json,
    /// ROS 2 trajectory_msgs/JointTrajectory as JSON.
    Ros,
    /// ROS 2 trajectory_msgs/JointTrajectory as YAML.
    RosYaml,
    /// time,<joint>…,<joint>.vel…,<joint>.acc…,segment
    Csv,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EmitKind {
    HandPlan,
    Trajectory,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum JointGroup {
    All,
    Arm,
    Hand,
}

/// What `compile` and `lower` need besides the program.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub format: Format,
    pub emit: EmitKind,
    pub joints: Joints,
    /// Execution-time object poses (already parsed).
    pub scene: Option<SceneEstimates>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            format: Format::Json,
            emit: EmitKind::Trajectory,
            joints: Joints::All,
            scene: None,
        }
    }
}

/// The result of lowering one program.
#[derive(Clone, Debug)]
pub struct Output {
    pub text: String,
    pub plan: HandPlan,
    /// `None` with `--emit hand-plan`.
    pub path: Option<JointPath>,
    pub trajectory: Option<Trajectory>,
    /// Largest deviation (m, rad) of the timed tool motion from the Cartesian path.
    pub deviation: (f64, f64),
    /// The smallest clearance per segment; `None` with `--emit hand-plan`.
    pub clearance: Option<ClearanceReport>,
    /// The grasp rolls and first configuration the target was lowered with (`Choice::default()`
    /// with `--emit hand-plan`).
    pub choice: Choice,
}

// ---------------------------------------------------------------------------------------------
// The pipeline.

/// Source text to output: parse, apply scene estimates, check, then [`lower`].
pub fn compile(
    source: &str,
    retargeter: &mut Retargeter,
    options: &Options,
) -> Result<Output, Vec<Diagnostic>> {
    let library = Library::standard();
    let (mut program, diagnostics) = syntax::parse(source, &library);
    if crate::diag::has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    if let Some(scene) = &options.scene {
        scene.apply(&mut program).map_err(|d| vec![d])?;
    }
    let checked = check::check(source, &program, &library, check::Options::default());
    match checked.program {
        Some(p) if !crate::diag::has_errors(&checked.diagnostics) => lower(&p, retargeter, options),
        _ => Err(checked.diagnostics),
    }
}

/// A checked program to the output text: expand → choose (retarget → time → collision check,
/// per candidate) → emit.
pub fn lower(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    options: &Options,
) -> Result<Output, Vec<Diagnostic>> {
    let plan = expand_stage(program, retargeter.target())?;
    if options.emit == EmitKind::HandPlan {
        return Ok(Output {
            text: plan.to_text(),
            plan,
            path: None,
            trajectory: None,
            deviation: (0.0, 0.0),
            clearance: None,
            choice: Choice::default(),
        });
    }
    let lowered = choose(program, retargeter, &plan)?;
    let text = emit_stage(
        retargeter.target(),
        &lowered.plan,
        &lowered.path,
        &lowered.trajectory,
        lowered.deviation,
        &lowered.clearance,
        options,
    );
    Ok(Output {
        text,
        plan: lowered.plan,
        path: Some(lowered.path),
        trajectory: Some(lowered.trajectory),
        deviation: lowered.deviation,
        clearance: Some(lowered.clearance),
        choice: lowered.choice,
    })
}

/// What the hand plan leaves to each robot: the roll of every grasp among its equivalent ones
/// (`plan::GraspRolls`, by index) and the first configuration (`Retargeter::retarget_from`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Choice {
    /// Index into `plan.grasps[g].angles` per grasp.
    pub rolls: Vec<usize>,
    pub start: usize,
}

impl Choice {
    /// `start 0, rolls [45°, 0°]`: the choice in words, for diagnostics.
    pub fn describe(&self, plan: &HandPlan) -> String {
        let rolls: Vec<String> = self
            .angles(plan)
            .iter()
            .map(|a| format!("{:.0}°", a.to_degrees()))
            .collect();
        format!("start {}, rolls [{}]", self.start, rolls.join(", "))
    }

    /// The roll angles (rad) this choice gives the grasps of `plan`.
    pub fn angles(&self, plan: &HandPlan) -> Vec<f64> {
        plan.grasps
            .iter()
            .zip(&self.rolls)
            .map(|(g, &k)| g.angles[k])
            .collect()
    }
}

/// Other first configurations tried after the rule's own (`Retargeter::retarget_from`).
pub const START_VARIANTS: usize = 2;
/// Most candidates `choose` lowers before it gives up.
pub const MAX_ATTEMPTS: usize = 48;

/// One plan lowered onto one robot.
pub struct Chosen {
    /// The plan the robot executes: the hand plan with the chosen grasp rolls.
    pub plan: HandPlan,
    pub choice: Choice,
    pub path: JointPath,
    pub trajectory: Trajectory,
    pub deviation: (f64, f64),
    pub clearance: ClearanceReport,
}

/// Why one candidate failed: its diagnostics, the first plan segment at fault, and whether the
/// motion was found and timed (the failure is a collision).
struct Failure {
    diagnostics: Vec<Diagnostic>,
    segment: usize,
    timed: bool,
}

impl Failure {
    /// How far the candidate got: a collision is further than any retargeting or timing
    /// failure (the robot can make that motion), then by segment.
    fn progress(&self) -> (bool, usize) {
        (self.timed, self.segment)
    }
}

/// Lower `plan` with the first choice that is reachable, within the deviation bounds and
/// collision-free.
///
/// The hand plan fixes every grasp up to its target's symmetry about the approach line and
/// leaves the arm's first configuration to the robot. The search walks those choices like an
/// odometer, most significant digit first: the start variant, then grasp 0's roll, grasp 1's, …
/// A candidate that fails at segment `f` blames the grasp whose segments hold `f` (a transit
/// belongs to the grasp it leads to) and advances that grasp's roll, resetting the later ones;
/// a grasp out of rolls carries into the one before it, and grasp 0 into the start variant.
/// The first candidate is the plan's own rule with start 0, so a program that lowers as written
/// lowers exactly as before. When all candidates fail (or `MAX_ATTEMPTS` are spent), the error
/// is that of the candidate that got furthest (`Failure::progress`; the first of those on a tie),
/// with a note of how many candidates were tried: an error in the grasp that no roll repairs is
/// reported on the grasp, and a joint limit three tasks later is not hidden behind it.
pub fn choose(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
) -> Result<Chosen, Vec<Diagnostic>> {
    let counts: Vec<usize> = plan.grasps.iter().map(|g| g.angles.len().max(1)).collect();
    let mut choice = Choice {
        rolls: vec![0; counts.len()],
        start: 0,
    };
    let mut furthest: Option<Failure> = None;
    let mut attempts = 0;
    // One line per failed candidate, for the note of the final error.
    let mut tried: Vec<String> = Vec::new();
    loop {
        attempts += 1;
        let rolled = plan.rolled(&choice.angles(plan));
        match attempt(program, retargeter, &rolled, choice.start) {
            Ok((path, trajectory, deviation, clearance)) => {
                return Ok(Chosen {
                    plan: rolled,
                    choice,
                    path,
                    trajectory,
                    deviation,
                    clearance,
                })
            }
            Err(failure) => {
                let blamed = blamed_grasp(plan, failure.segment);
                tried.push(format!(
                    "{}: {}",
                    choice.describe(plan),
                    failure
                        .diagnostics
                        .first()
                        .map_or("failed", |d| d.message.as_str())
                ));
                if furthest
                    .as_ref()
                    .map_or(true, |f| failure.progress() > f.progress())
                {
                    furthest = Some(failure);
                }
                if attempts >= MAX_ATTEMPTS || !advance(&mut choice, &counts, blamed) {
                    break;
                }
            }
        }
    }
    let mut diagnostics = furthest.map_or_else(Vec::new, |f| f.diagnostics);
    if attempts > 1 {
        if let Some(d) = diagnostics.first_mut() {
            d.notes.push(format!(
                "lfoc tried {attempts} choices of grasp roll about the approach axis and of the \
                 arm's first configuration on {}; none was reachable and collision-free, and \
                 this is the one that got furthest",
                retargeter.target().name
            ));
            let shown = tried.len().min(TRIED_SHOWN);
            let mut list = String::from("candidates tried:");
            for line in &tried[..shown] {
                list.push_str("\n  ");
                list.push_str(line);
            }
            if tried.len() > shown {
                list.push_str(&format!("\n  … and {} more", tried.len() - shown));
            }
            d.notes.push(list);
        }
    }
    Err(diagnostics)
}

/// How many failed candidates the final error lists.
pub const TRIED_SHOWN: usize = 12;

/// The grasp whose segments hold segment `f` (a transit counts for the grasp it leads to), or
/// `None` before the first grasp.
fn blamed_grasp(plan: &HandPlan, f: usize) -> Option<usize> {
    plan.grasps
        .iter()
        .rposition(|g| g.transit.unwrap_or(g.first) <= f)
}

/// Advance the odometer at digit `blamed` (see [`choose`]); false when every choice is spent.
fn advance(choice: &mut Choice, counts: &[usize], blamed: Option<usize>) -> bool {
    let mut digit = blamed;
    while let Some(g) = digit {
        for later in &mut choice.rolls[g + 1..] {
            *later = 0;
        }
        if choice.rolls[g] + 1 < counts[g] {
            choice.rolls[g] += 1;
            return true;
        }
        choice.rolls[g] = 0;
        digit = g.checked_sub(1);
    }
    for roll in &mut choice.rolls {
        *roll = 0;
    }
    if choice.start < START_VARIANTS {
        choice.start += 1;
        return true;
    }
    false
}

/// Lower one candidate: retarget from start variant `start`, time, refine, check collisions.
fn attempt(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
) -> Result<(JointPath, Trajectory, (f64, f64), ClearanceReport), Failure> {
    let (path, trajectory, deviation) = refine_and_time(program, retargeter, plan, start)?;
    let clearance = collision_stage(program, retargeter.target(), plan, &path, &trajectory)
        .map_err(|(diagnostics, segment)| Failure {
            diagnostics,
            segment,
            timed: true,
        })?;
    Ok((path, trajectory, deviation, clearance))
}

/// The hand's posture names as expansion needs them, from the target's hand file.
pub fn hand_spec(target: &Target) -> HandSpec {
    let mut spec = HandSpec::with_standard_names(target.hand.name.clone());
    let name = |g: robot::hand::GraspType, fallback: &str| {
        target
            .hand
            .grasps
            .get(&g)
            .cloned()
            .unwrap_or_else(|| fallback.to_string())
    };
    spec.power = name(robot::hand::GraspType::Passive, &spec.power);
    spec.precision = name(robot::hand::GraspType::Active, &spec.precision);
    spec.hook = name(robot::hand::GraspType::Lazy, &spec.hook);
    spec
}

/// Skill expansion with the standard skills and the target's hand.
pub fn expand_stage(
    program: &checked::Program,
    target: &Target,
) -> Result<HandPlan, Vec<Diagnostic>> {
    let skills = SkillLibrary::standard()
        .map_err(|e| vec![Diagnostic::error("lfoc::stdlib::skills", e.to_string())])?;
    expand::expand(program, &skills, &hand_spec(target)).map_err(|e| vec![e.to_diagnostic()])
}

pub fn retarget_stage(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
) -> Result<JointPath, Vec<Diagnostic>> {
    retargeter
        .retarget_from(plan, start)
        .map_err(|e| vec![retarget_diagnostic(program, &e, retargeter.target())])
}

/// A retargeting error as a diagnostic, with the help naming the task parameter to change.
fn retarget_diagnostic(
    program: &checked::Program,
    e: &RetargetError,
    target: &Target,
) -> Diagnostic {
    e.to_diagnostic(parameter_help(program, e, &target.name))
}

/// Which task parameter to change, for a retargeting error.
fn parameter_help(program: &checked::Program, e: &RetargetError, target: &str) -> Option<String> {
    let task = program.tasks.get(e.task?.index)?;
    let params: Vec<String> = task
        .params
        .keys()
        .filter(|k| !matches!(k.as_str(), "laban" | "start" | "end" | "hand"))
        .map(|k| format!("`{k}`"))
        .collect();
    let what = if params.is_empty() {
        "the poses of the objects it acts on".to_string()
    } else {
        format!("its {}", params.join(", "))
    };
    Some(match &*e.kind {
        RetargetErrorKind::Unreachable { at_limit: Some((joint, ..)), .. } => format!(
            "this {} asks for more travel of `{joint}` than {target} has: change {what} so the motion needs less (or split it into shorter tasks)",
            task.spelling
        ),
        RetargetErrorKind::Unreachable { .. } => format!(
            "move this {} within {target}'s reach: change {what}, or place the robot with --base",
            task.spelling
        ),
        RetargetErrorKind::JointFlip { .. } | RetargetErrorKind::Deviation { .. } => format!(
            "the path of this {} passes a singularity of {target}: change {what} so it passes further from it",
            task.spelling
        ),
        RetargetErrorKind::HandMismatch { .. } | RetargetErrorKind::UnknownPosture { .. } => {
            "declare the hand the target carries (`lfoc targets` lists them)".to_string()
        }
        RetargetErrorKind::Ik(_) => return None,
    })
}

/// The joint limits of the timed path: the arm's from the manifest, the fingers' from the
/// hand file (acceleration `FINGER_ACCELERATION_PER_VELOCITY` × velocity).
pub fn joint_limits(target: &Target) -> Vec<JointLimits> {
    let mut limits: Vec<JointLimits> = target
        .joint_names()
        .iter()
        .zip(
            target
                .velocity_limits()
                .iter()
                .zip(target.acceleration_limits()),
        )
        .map(|(name, (&v, &a))| JointLimits {
            name: name.to_string(),
            velocity: v,
            acceleration: a,
        })
        .collect();
    limits.extend(target.hand.joints.iter().map(|j| JointLimits {
        name: j.name.clone(),
        velocity: j.velocity,
        acceleration: FINGER_ACCELERATION_PER_VELOCITY * j.velocity,
    }));
    limits
}

pub fn time_stage(
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
) -> Result<Trajectory, Vec<Diagnostic>> {
    let waypoints: Vec<Waypoint> = path
        .points
        .iter()
        .map(|p| Waypoint {
            q: p.q.clone(),
            stop: p.stop,
        })
        .collect();
    timing::parameterise(&waypoints, &joint_limits(target)).map_err(|e| {
        let waypoint = match &e {
            timing::TimingError::LengthMismatch { waypoint, .. }
            | timing::TimingError::NonFinite { waypoint, .. } => Some(*waypoint),
            _ => None,
        };
        let segment = waypoint.and_then(|w| path.points.get(w)).map(|p| p.segment);
        let mut d = Diagnostic::error(
            "lfoc::timing",
            format!("time parameterisation on {} failed: {e}", target.name),
        );
        if let Some(seg) = segment.and_then(|s| plan.segments.get(s)) {
            d = d.with_label(
                seg.origin.span,
                format!("while timing this {}", seg.task_kind),
            );
        }
        vec![d]
    })
}

/// How often the pipeline refines the joint path where the timed motion leaves the Cartesian
/// path by more than the bounds, before it reports the deviation as an error.
pub const MAX_REFINEMENTS: usize = 4;

/// Retarget from start variant `start`, time, and refine until the timed tool motion stays
/// within the deviation bounds: the joint path, its trajectory and the largest deviation (m, rad)
/// measured on it.
fn refine_and_time(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
) -> Result<(JointPath, Trajectory, (f64, f64)), Failure> {
    let retarget_failure = |e: RetargetError, retargeter: &Retargeter| Failure {
        segment: e.segment,
        timed: false,
        diagnostics: vec![retarget_diagnostic(program, &e, retargeter.target())],
    };
    let mut path = retargeter
        .retarget_from(plan, start)
        .map_err(|e| retarget_failure(e, retargeter))?;
    let mut round = 0;
    loop {
        let trajectory =
            time_stage(retargeter.target(), plan, &path).map_err(|diagnostics| Failure {
                diagnostics,
                segment: 0,
                timed: false,
            })?;
        let deviations = interval_deviations(retargeter, plan, &path, &trajectory);
        let worst = deviations
            .iter()
            .fold((0.0_f64, 0.0_f64), |w, d| (w.0.max(d.1), w.1.max(d.2)));
        let over: Vec<usize> = deviations
            .iter()
            .filter(|d| d.1 > MAX_DEVIATION_POSITION || d.2 > MAX_DEVIATION_ORIENTATION || d.3)
            .map(|d| d.0)
            .collect();
        if over.is_empty() {
            return Ok((path, trajectory, worst));
        }
        if round == MAX_REFINEMENTS {
            let k = over[0];
            let segment = path.points[k + 1].segment;
            let seg = &plan.segments[segment];
            let d = deviations.iter().find(|d| d.0 == k).copied();
            let (position, orientation, beyond) = d.map_or((0.0, 0.0, false), |d| (d.1, d.2, d.3));
            let within =
                position <= MAX_DEVIATION_POSITION && orientation <= MAX_DEVIATION_ORIENTATION;
            let message = if beyond && within {
                format!(
                    "{} ({} step): between two path points the timed motion takes an arm joint past its position limit, still after {MAX_REFINEMENTS} refinements",
                    seg.task_kind, seg.step
                )
            } else {
                format!(
                    "{} ({} step): the timed motion leaves the Cartesian path by {:.4} m and {:.2}° (bounds {} m, {:.1}°) after {MAX_REFINEMENTS} refinements",
                    seg.task_kind, seg.step, position, orientation.to_degrees(), MAX_DEVIATION_POSITION, MAX_DEVIATION_ORIENTATION.to_degrees()
                )
            };
            return Err(Failure {
                segment,
                timed: false,
                diagnostics: vec![Diagnostic::error("lfoc::retarget::deviation", message)
                    .with_label(seg.origin.span, "in this task")
                    .with_help(
                        "the path passes close to a joint limit or a singularity here; move the task's positions or change its direction",
                    )],
            });
        }
        path = retargeter
            .refine(plan, &path, &over)
            .map_err(|e| retarget_failure(e, retargeter))?;
        round += 1;
    }
}

/// Deviation (m, rad) of the timed tool motion from the Cartesian path per interval
/// `k → k + 1` of neighbouring path points in a Cartesian or guarded segment: the tool pose at
/// a quarter, half and three quarters of the time between them against the nearest of nine
/// samples of the path between their parameters; and whether an arm joint left its position
/// limits at one of those instants (the splines through points near a limit can overshoot it).
pub fn interval_deviations(
    retargeter: &Retargeter,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
) -> Vec<(usize, f64, f64, bool)> {
    let chain = retargeter.tool_chain();
    let times = trajectory.waypoint_times();
    let dof = path.arm_dof;
    let mut out = Vec::new();
    for k in 0..path.points.len().saturating_sub(1) {
        let next = &path.points[k + 1];
        let motion = &plan.segments[next.segment].motion;
        if path_pose(motion, 0.0).is_none() {
            continue;
        }
        let sa = if path.points[k].segment == next.segment {
            path.points[k].s
        } else {
            0.0
        };
        let samples: Vec<Pose> = (0..=8)
            .filter_map(|j| path_pose(motion, sa + (next.s - sa) * j as f64 / 8.0))
            .collect();
        let (ta, tb) = (times[k], times[k + 1]);
        let mut worst = (0.0_f64, 0.0_f64);
        let mut beyond = false;
        for f in [0.25, 0.5, 0.75] {
            let (q, _, _) = trajectory.sample(ta + f * (tb - ta));
            beyond |= !chain.within_limits(&q[..dof], 0.0);
            let got = retargeter.world_from_tool(&q[..dof]);
            let nearest = samples
                .iter()
                .map(|p| ((p.translation.vector - got.translation.vector).norm(), p))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            if let Some((d, p)) = nearest {
                worst.0 = worst.0.max(d);
                worst.1 = worst.1.max(p.rotation.angle_to(&got.rotation));
            }
        }
        out.push((k, worst.0, worst.1, beyond));
    }
    out
}

/// Check the timed trajectory against the program's scene and the robot itself
/// (`collision::check`, over the timeline built from the plan and the instant each segment ends
/// on the trajectory): the clearance summary, or every collision as a diagnostic on its task.
pub fn collision_stage(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
) -> Result<ClearanceReport, (Vec<Diagnostic>, usize)> {
    let world = CollisionWorld::new(&program.scene)
        .map_err(|e| (CollisionError::Scene(e).to_diagnostics(), 0))?;
    let waypoint_segments: Vec<usize> = path.points.iter().map(|p| p.segment).collect();
    let ends = segment_end_times(
        plan.segments.len(),
        &waypoint_segments,
        trajectory.waypoint_times(),
    );
    let timeline = Timeline::from_plan(program, plan, &ends, &world).map_err(|e| {
        // The plan and the trajectory come from the same program: this is a compiler bug.
        let d = Diagnostic::error(
            "lfoc::collision::timeline",
            format!("cannot build the collision timeline: {e}"),
        );
        (vec![d], 0)
    })?;
    let arm = arm_trajectory(trajectory, path.arm_dof);
    collision::check(&world, target, &arm, &timeline).map_err(|e| {
        let segment = match &e {
            CollisionError::Collisions(list) => list.iter().map(|c| c.segment).min().unwrap_or(0),
            _ => 0,
        };
        (e.to_diagnostics(), segment)
    })
}

/// The trajectory of the first `dof` joints (the arm chain): the collision model places the
/// hand as one rigid body on the tip, so the finger joints do not move any collision element.
fn arm_trajectory(trajectory: &Trajectory, dof: usize) -> Trajectory {
    let pieces = trajectory
        .pieces()
        .iter()
        .map(|p| crate::trajectory::Piece {
            start: p.start,
            duration: p.duration,
            joints: p.joints[..dof].to_vec(),
        })
        .collect();
    let (rest, _, _) = trajectory.sample(trajectory.duration());
    Trajectory::new(
        trajectory.joint_names()[..dof].to_vec(),
        trajectory.waypoint_times().to_vec(),
        pieces,
        rest[..dof].to_vec(),
    )
}

#[allow(clippy::too_many_arguments)]
pub fn emit_stage(
    target: &Target,
    plan: &HandPlan,
    path: &JointPath,
    trajectory: &Trajectory,
    deviation: (f64, f64),
    clearance: &ClearanceReport,
    options: &Options,
) -> String {
    let contact: Vec<String> = target
        .hand
        .contact_joints()
        .iter()
        .map(|s| s.to_string())
        .collect();
    let lowered = Lowered {
        plan,
        path,
        trajectory,
        deviation,
        clearance,
        contact_joints: &contact,
        base_frame: &target.chain.base_link,
    };
    emit::emit(&lowered, options.format, options.joints)
}

// ---------------------------------------------------------------------------------------------
// Scene estimates.

/// Execution-time object poses by object name (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneEstimates {
    /// Name → (position, orientation if given), in name order.
    pub objects: std::collections::BTreeMap<String, (Vec3, Option<Quat>)>,
    /// File name, for messages.
    pub file: String,
}

impl SceneEstimates {
    /// Parse and validate a scene file's text (finite numbers, unit quaternions).
    pub fn parse(text: &str, file: &str) -> Result<SceneEstimates, Diagnostic> {
        let bad = |message: String| {
            Diagnostic::error("lfoc::scene::invalid", format!("{file}: {message}"))
                .with_help("docs/output.md, \"Scene estimates\", shows the format")
        };
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            bad(format!(
                "not valid JSON ({e}); JSON has no NaN or infinity, so every number must be finite"
            ))
        })?;
        match value.get("format").and_then(|f| f.as_str()) {
            Some("lfoc.scene/1") => {}
            Some(other) => {
                return Err(bad(format!(
                    "format is \"{other}\", expected \"lfoc.scene/1\""
                )))
            }
            None => return Err(bad("missing \"format\": \"lfoc.scene/1\"".to_string())),
        }
        let Some(objects) = value.get("objects").and_then(|o| o.as_object()) else {
            return Err(bad(
                "missing \"objects\": an object of name → pose".to_string()
            ));
        };
        let mut out = std::collections::BTreeMap::new();
        for (name, entry) in objects {
            let numbers = |key: &str, n: usize| -> Result<Option<Vec<f64>>, Diagnostic> {
                let Some(v) = entry.get(key) else {
                    return Ok(None);
                };
                let items = v.as_array().filter(|a| a.len() == n).ok_or_else(|| {
                    bad(format!(
                        "objects.{name}.{key} must be an array of {n} numbers"
                    ))
                })?;
                let mut values = Vec::with_capacity(n);
                for (i, item) in items.iter().enumerate() {
                    match item.as_f64() {
                        Some(x) if x.is_finite() => values.push(x),
                        _ => {
                            return Err(bad(format!(
                                "objects.{name}.{key}[{i}] is {item}, not a finite number"
                            )))
                        }
                    }
                }
                Ok(Some(values))
            };
            let position = numbers("position", 3)?
                .ok_or_else(|| bad(format!("objects.{name} has no \"position\": [x, y, z] (m)")))?;
            let orientation = match numbers("orientation", 4)? {
                None => None,
                Some(q) => {
                    let norm = q.iter().map(|c| c * c).sum::<f64>().sqrt();
                    if (norm - 1.0).abs() > UNIT_TOLERANCE {
                        return Err(bad(format!(
                            "objects.{name}.orientation [x, y, z, w] has norm {norm:.6}, not a unit quaternion (within {UNIT_TOLERANCE:e})"
                        )));
                    }
                    Some(Quat::from_quaternion(nalgebra::Quaternion::new(
                        q[3], q[0], q[1], q[2],
                    )))
                }
            };
            out.insert(
                name.clone(),
                (
                    Vec3::new(position[0], position[1], position[2]),
                    orientation,
                ),
            );
        }
        Ok(SceneEstimates {
            objects: out,
            file: file.to_string(),
        })
    }

    /// Replace the poses of the named objects in a parsed program. Every name must be an object
    /// of the program's scene, and an orientation must be a turn about the world z axis (the
    /// language places objects by position and yaw).
    pub fn apply(&self, program: &mut ast::Program) -> Result<(), Diagnostic> {
        let Some(scene) = program.scene.as_mut() else {
            return Err(Diagnostic::error(
                "lfoc::scene::unknown-object",
                format!("{}: the program has no scene block to estimate", self.file),
            ));
        };
        for (name, (position, orientation)) in &self.objects {
            let known: Vec<String> = scene_objects(&program_names(&scene.items));
            let item = scene.items.iter_mut().find(|i| i.name.name == *name);
            let Some(item) = item else {
                return Err(Diagnostic::error(
                    "lfoc::scene::unknown-object",
                    format!("{}: the scene has no object `{name}`", self.file),
                )
                .with_help(format!("objects of the program: {}", known.join(", "))));
            };
            let ast::SceneItemKind::Object(object) = &mut item.kind else {
                return Err(Diagnostic::error(
                    "lfoc::scene::unknown-object",
                    format!("{}: `{name}` is not an object (only objects move between demonstration and execution)", self.file),
                )
                .with_label(item.name.span, "declared here"));
            };
            for (c, v) in object.at.components.iter_mut().zip(position.iter()) {
                c.value = *v;
            }
            object.at.unit = None;
            if let Some(q) = orientation {
                let up = q * Vec3::z();
                let tilt = up.z.clamp(-1.0, 1.0).acos();
                if tilt > MAX_TILT {
                    return Err(Diagnostic::error(
                        "lfoc::scene::tilted",
                        format!(
                            "{}: the estimate of `{name}` tilts it by {:.2}° from upright; objects are placed by position and yaw only",
                            self.file,
                            tilt.to_degrees()
                        ),
                    )
                    .with_label(item.name.span, "declared here"));
                }
                let forward = q * Vec3::x();
                let yaw = forward.y.atan2(forward.x);
                object.yaw = Some(ast::Quantity {
                    value: yaw,
                    unit: Some(ast::Unit::Rad),
                    span: object.at.span,
                });
            }
        }
        Ok(())
    }
}

fn program_names(items: &[ast::SceneItem]) -> Vec<(&str, bool)> {
    items
        .iter()
        .map(|i| {
            (
                i.name.name.as_str(),
                matches!(i.kind, ast::SceneItemKind::Object(_)),
            )
        })
        .collect()
}

fn scene_objects(names: &[(&str, bool)]) -> Vec<String> {
    names
        .iter()
        .filter(|(_, o)| *o)
        .map(|(n, _)| format!("`{n}`"))
        .collect()
}

/// `x,y,z,yaw` to `world_from_base`.
pub fn parse_base(text: &str) -> Result<Pose, String> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.len() == 4 && v.iter().all(|x| x.is_finite()) => Ok(pose(
            Vec3::new(v[0], v[1], v[2]),
            Quat::from_axis_angle(&Vec3::z_axis(), v[3]),
        )),
        _ => Err(format!(
            "--base {text}: expected four finite numbers x,y,z,yaw (m, m, m, rad)"
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// The command.

/// `lfoc compile` from the command line: the global `--format` is the output form here
/// (`--to` is its alias), `--message-format` the diagnostics' form.
pub fn run_with(args: &Args, format: Option<FormatArg>) -> Outcome {
    let from_format = match format {
        None => None,
        Some(FormatArg::Json) => Some(OutputFormat::Json),
        Some(FormatArg::Ros) => Some(OutputFormat::Ros),
        Some(FormatArg::RosYaml) => Some(OutputFormat::RosYaml),
        Some(FormatArg::Csv) => Some(OutputFormat::Csv),
        Some(FormatArg::Human) => return super::usage_error(
            "--format human: compile's --format is the output form (json, ros, ros-yaml, csv); \
                 use --message-format human|json for diagnostics",
        ),
    };
    let to = match (from_format, args.to) {
        (Some(a), Some(b)) if a != b => {
            let name = |f: OutputFormat| {
                clap::ValueEnum::to_possible_value(&f)
                    .map_or(String::new(), |v| v.get_name().to_string())
            };
            return super::usage_error(format!(
                "--format {} and --to {} disagree: give the output form once",
                name(a),
                name(b)
            ));
        }
        (a, b) => a.or(b).unwrap_or(OutputFormat::Json),
    };
    run(
        &Args {
            to: Some(to),
            ..args.clone()
        },
        args.message_format,
    )
}

pub fn run(args: &Args, format: DiagFormat) -> Outcome {
    let source = match DiskWorld.read(&args.file) {
        Ok(text) => text,
        Err(e) => return super::usage_error(e),
    };
    let report = |diagnostics: &[Diagnostic]| -> Outcome {
        match format {
            DiagFormat::Human => eprint!("{}", render::human(&args.file, &source, diagnostics)),
            DiagFormat::Json => {
                use std::io::Write as _;
                // A closed pipe (`| head`) is the reader's choice, not an error of ours.
                let text = render::json(&args.file, &source, diagnostics);
                let _ = writeln!(std::io::stdout().lock(), "{text}");
            }
        }
        Outcome::Diagnostics
    };
    let mut target = match Target::load(&DiskWorld, &args.target) {
        Ok(t) => t,
        Err(e) => return report(&[e.to_diagnostic()]),
    };
    if let Some(base) = &args.base {
        match parse_base(base) {
            Ok(p) => target.world_from_base = p,
            Err(m) => return super::usage_error(m),
        }
    }
    let scene = match &args.scene {
        None => None,
        Some(path) => {
            let text = match DiskWorld.read(path) {
                Ok(t) => t,
                Err(e) => return super::usage_error(e),
            };
            match SceneEstimates::parse(&text, &path.display().to_string()) {
                Ok(s) => Some(s),
                Err(d) => return report(&[d]),
            }
        }
    };
    let options = Options {
        format: match args.to.unwrap_or(OutputFormat::Json) {
            OutputFormat::Json => Format::Json,
            OutputFormat::Ros => Format::Ros,
            OutputFormat::RosYaml => Format::RosYaml,
            OutputFormat::Csv => Format::Csv,
        },
        emit: args.emit,
        joints: match args.joints {
            JointGroup::All => Joints::All,
            JointGroup::Arm => Joints::Arm,
            JointGroup::Hand => Joints::Hand,
        },
        scene,
    };
    let mut retargeter = match Retargeter::new(target) {
        Ok(r) => r,
        Err(e) => return report(&[e.to_diagnostic(None)]),
    };
    let output = match compile(&source, &mut retargeter, &options) {
        Ok(o) => o,
        Err(d) => return report(&d),
    };
    match &args.output {
        None => {
            use std::io::Write as _;
            // A closed pipe (`| head`) is the reader's choice, not an error of ours.
            let _ = std::io::stdout().lock().write_all(output.text.as_bytes());
            Outcome::Ok
        }
        Some(path) => match write_atomically(path, &output.text) {
            Ok(()) => Outcome::Ok,
            Err(message) => {
                eprintln!("error: {message}");
                Outcome::Diagnostics
            }
        },
    }
}

/// Write `text` to `path` through a temporary file in the same directory and a rename, so the
/// file is either the old one or the complete new one; the temporary is removed on failure.
#[allow(clippy::disallowed_methods)]
pub fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| format!("-o {}: not a file name", path.display()))?;
    let temp = dir.join(format!(
        ".{}.lfoc-{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = std::fs::write(&temp, text).and_then(|()| std::fs::rename(&temp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        format!("-o {}: cannot write: {e}", path.display())
    })
}

#[cfg(test)]
mod tests {
    use super::{advance, Choice, START_VARIANTS};

    fn choice(rolls: &[usize], start: usize) -> Choice {
        Choice {
            rolls: rolls.to_vec(),
            start,
        }
    }

    #[test]
    fn the_blamed_grasp_advances_and_later_ones_reset() {
        let counts = [2, 3, 2];
        let mut c = choice(&[0, 0, 1], 0);
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[0, 1, 0], 0));
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[0, 2, 0], 0));
        // Grasp 1 is out of rolls: it carries into grasp 0.
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[1, 0, 0], 0));
    }

    #[test]
    fn grasp_zero_out_of_rolls_carries_into_the_start_variant() {
        let counts = [2];
        let mut c = choice(&[1], 0);
        assert!(advance(&mut c, &counts, Some(0)));
        assert_eq!(c, choice(&[0], 1));
        // A failure before the first grasp blames no grasp: the next start variant.
        assert!(advance(&mut c, &counts, None));
        assert_eq!(c, choice(&[0], 2));
    }

    #[test]
    fn the_search_ends_when_every_choice_is_spent() {
        let counts = [2];
        let mut c = choice(&[1], START_VARIANTS);
        assert!(!advance(&mut c, &counts, Some(0)));
        let mut none = choice(&[], START_VARIANTS);
        assert!(!advance(&mut none, &[], None));
    }
}
