//! The pipeline as one library call: source text and a target to the output text, through
//! parse → check → expand → choose (retarget → time → collision check, per candidate) → emit.
//!
//! [`compile`] is the entry point for any front end (the command line, a preview, a batch
//! runner): it reads the target through a [`World`] and returns the output or the
//! diagnostics, and never touches the terminal or the file system itself. [`compile_with`]
//! takes a target already loaded (a benchmark or a batch compiles many programs on one
//! target), and [`lower`] starts from a checked program. The stages are in `stages`, the search
//! over grasp rolls and first configurations in `choose`, scene estimates in `estimates`.

mod approaches;
mod choose;
mod closing;
mod estimates;
mod posture_rank;
mod stages;
mod start;
mod transits;
mod tried;

pub use choose::{
    choose, choose_with, choose_within, search, Choice, Chosen, MAX_ATTEMPTS, START_VARIANTS,
};
pub use estimates::SceneEstimates;
pub use posture_rank::{rank_grasps, GraspRank};
pub use stages::{
    allowed_contacts_text, arm_stage, arm_trajectory, collision_stage, emit_stage, expand_stage,
    hand_spec, interval_deviations, joint_limits, retarget_stage, time_stage,
    FINGER_ACCELERATION_PER_VELOCITY, MAX_REFINEMENTS,
};
pub use start::{start_configuration, EndState, Ends, StartState};

use lfoc_check as check;
use lfoc_check::checked;
use lfoc_core::diag::{self, Diagnostic};
use lfoc_core::geometry::Pose;
use lfoc_core::world::World;
use lfoc_robot::meshes::LoadOptions;
use lfoc_robot::target::Target;
use lfoc_syntax::library::Library;

use crate::collision::ClearanceReport;
use crate::emit::{Format, Joints};
use crate::plan::{HandPlan, JointPath};
use crate::retarget::Retargeter;
use crate::trajectory::Trajectory;

/// What to print: the timed trajectory, or the robot-agnostic hand plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EmitKind {
    HandPlan,
    Trajectory,
}

/// What `compile` and `lower` need besides the program.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub format: Format,
    pub emit: EmitKind,
    pub joints: Joints,
    /// Execution-time object poses (already parsed).
    pub scene: Option<SceneEstimates>,
    /// The robot's start configuration (`--start`, `--start-from`); `None`: the target's
    /// `[home]`.
    pub start: Option<StartState>,
    /// Where the trajectory ends (`--end`).
    pub end: EndState,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            format: Format::Json,
            emit: EmitKind::Trajectory,
            joints: Joints::All,
            scene: None,
            start: None,
            end: EndState::Home,
        }
    }
}

/// One compile, as data: what `lfoc compile` is asked.
#[derive(Clone, Debug)]
pub struct Request<'a> {
    /// The program's source text.
    pub source: &'a str,
    /// A bundled robot's name or a directory with a `manifest.toml`, read through the world.
    pub target: &'a str,
    /// Where the robot base stands in the world, replacing the manifest's placement.
    pub base: Option<Pose>,
    pub options: Options,
    /// Package paths and the mesh cache for a user's target.
    pub load: &'a LoadOptions<'a>,
}

/// The result of lowering one program.
#[derive(Clone, Debug)]
pub struct Output {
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
    /// Warnings of a successful lowering (the target carries another hand than the program
    /// names).
    pub notes: Vec<Diagnostic>,
    /// What [`Output::write_to`] prints.
    render: Render,
}

/// How an [`Output`] is printed: the hand plan's text is made whole (it is small); the
/// trajectory forms are written from the lowered IRs as they are made (`emit::write`).
#[derive(Clone, Debug)]
enum Render {
    HandPlan(String),
    Trajectory {
        format: Format,
        joints: Joints,
        contact_joints: Vec<String>,
        base_frame: String,
    },
}

impl Output {
    /// Write the output (the `--emit` form in the `--format`) to `out`, streaming: a
    /// trajectory's points are sampled while they are written, never all in memory.
    pub fn write_to(&self, out: &mut dyn std::io::Write) -> std::io::Result<()> {
        match &self.render {
            Render::HandPlan(text) => out.write_all(text.as_bytes()),
            Render::Trajectory {
                format,
                joints,
                contact_joints,
                base_frame,
            } => {
                let (Some(path), Some(trajectory), Some(clearance)) =
                    (&self.path, &self.trajectory, &self.clearance)
                else {
                    return Ok(()); // not made: a trajectory output always carries all three
                };
                let lowered = crate::emit::Lowered {
                    plan: &self.plan,
                    path,
                    trajectory,
                    deviation: self.deviation,
                    clearance,
                    contact_joints,
                    base_frame,
                };
                crate::emit::write(&lowered, *format, *joints, out)
            }
        }
    }

    /// The output's whole text, in memory ([`Output::write_to`] into a buffer).
    pub fn text(&self) -> String {
        let mut buffer = Vec::new();
        // Writing to memory cannot fail, and every form is UTF-8.
        let _ = self.write_to(&mut buffer);
        String::from_utf8(buffer).unwrap_or_default()
    }
}

/// Load the request's target through `world`, then [`compile_with`].
pub fn compile(world: &dyn World, request: &Request) -> Result<Output, Vec<Diagnostic>> {
    let mut target = Target::load_with(world, request.target, request.load)
        .map_err(|e| vec![e.to_diagnostic()])?;
    if let Some(base) = request.base {
        target.world_from_base = base;
    }
    let mut retargeter = Retargeter::new(target).map_err(|e| vec![e.to_diagnostic(None)])?;
    compile_with(request.source, &mut retargeter, &request.options)
}

/// Source text to output on a loaded target: parse, apply scene estimates, check, then
/// [`lower`].
///
/// When the program does not lower, the error says whether another approach of the grasp at
/// fault would (`approaches`): each is compiled as an edit of `source`.
pub fn compile_with(
    source: &str,
    retargeter: &mut Retargeter,
    options: &Options,
) -> Result<Output, Vec<Diagnostic>> {
    compile_within(source, retargeter, options, Some(MAX_ATTEMPTS))
}

/// [`compile_with`] with at most `attempts` candidates per search; `None` is a smaller budget
/// and no search for other approaches (the compile of one such alternative).
fn compile_within(
    source: &str,
    retargeter: &mut Retargeter,
    options: &Options,
    attempts: Option<usize>,
) -> Result<Output, Vec<Diagnostic>> {
    let library = Library::standard();
    let (mut program, diagnostics) = lfoc_syntax::parse(source, &library);
    if diag::has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    if let Some(scene) = &options.scene {
        scene.apply(&mut program).map_err(|d| vec![d])?;
    }
    let checked = check::check(source, &program, &library, check::Options::default());
    match checked.program {
        Some(p) if !diag::has_errors(&checked.diagnostics) => {
            arm_stage(retargeter.target(), &named_hands(&program))?;
            let budget = attempts.unwrap_or(approaches::ALTERNATIVE_ATTEMPTS);
            let mut diagnostics = match lower_within(&p, retargeter, options, budget) {
                Err(d) if attempts.is_some() => d,
                result => return result,
            };
            let target = retargeter.target().name.clone();
            let note = approaches::note(source, &program, &p, &diagnostics, &target, |edited| {
                compile_within(edited, retargeter, options, None).is_ok()
            });
            if let (Some(note), Some(first)) = (note, diagnostics.first_mut()) {
                first.notes.push(note);
            }
            Err(diagnostics)
        }
        _ => Err(checked.diagnostics),
    }
}

/// Every hand the program names, `true` for left, with the span of its word: the `hand`
/// declaration and each task's `hand` clause.
pub(crate) fn named_hands(
    program: &lfoc_syntax::ast::Program,
) -> Vec<(bool, Option<lfoc_core::span::Span>)> {
    use lfoc_syntax::ast::{Laterality, Value};
    let declared = program
        .hand
        .iter()
        .map(|h| (h.laterality == Laterality::Left, Some(h.laterality_span)));
    let clauses = program
        .tasks
        .iter()
        .filter_map(|t| match &t.param("hand")?.value {
            Value::Word(word) => Some((word.name == "left", Some(word.span))),
            _ => None,
        });
    declared.chain(clauses).collect()
}

/// A checked program to the output text: expand → choose (retarget → time → collision check,
/// per candidate) → emit.
pub fn lower(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    options: &Options,
) -> Result<Output, Vec<Diagnostic>> {
    lower_within(program, retargeter, options, MAX_ATTEMPTS)
}

/// [`lower`] lowering at most `max_attempts` candidates.
fn lower_within(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    options: &Options,
    max_attempts: usize,
) -> Result<Output, Vec<Diagnostic>> {
    let left = program.hand.laterality == checked::Laterality::Left;
    arm_stage(retargeter.target(), &[(left, None)])?;
    let (substituted, notes) = with_target_hand(program, retargeter.target());
    let program = substituted.as_ref().unwrap_or(program);
    let plan = expand_stage(program, retargeter.target())?;
    if options.emit == EmitKind::HandPlan {
        let text = plan.to_text() + &allowed_contacts_text(program, &plan)?;
        return Ok(Output {
            render: Render::HandPlan(text),
            plan,
            path: None,
            trajectory: None,
            deviation: (0.0, 0.0),
            clearance: None,
            choice: Choice::default(),
            notes,
        });
    }
    let mut plan = plan;
    let mut notes = notes;
    if let Some(note) = laban_unread(&mut plan, retargeter.target()) {
        notes.push(note);
    }
    let ends = Ends::resolve(retargeter.target(), options.start.as_ref(), options.end)
        .map_err(|d| vec![d])?;
    transits::check_start(program, retargeter.target(), &plan, &ends)?;
    let lowered = choose_within(program, retargeter, &plan, &ends, max_attempts)?;
    let target = retargeter.target();
    let render = Render::Trajectory {
        format: options.format,
        joints: options.joints,
        contact_joints: stages::contact_joint_names(target),
        base_frame: target.chain.base_link.clone(),
    };
    Ok(Output {
        render,
        plan: lowered.plan,
        path: Some(lowered.path),
        trajectory: Some(lowered.trajectory),
        deviation: lowered.deviation,
        clearance: Some(lowered.clearance),
        choice: lowered.choice,
        notes,
    })
}

/// A target without a `[laban]` rule cannot read an arm as Labanotation: the plan's clauses
/// are dropped (not followed, not measured) with one warning for the whole program, naming
/// the lines; `None` when there is nothing to drop.
fn laban_unread(plan: &mut HandPlan, target: &Target) -> Option<Diagnostic> {
    if plan.demonstrated.is_empty() || target.arm.is_some() {
        return None;
    }
    let lines: Vec<String> = plan
        .demonstrated
        .iter()
        .map(|d| d.origin.line.to_string())
        .collect();
    let n = lines.len();
    plan.demonstrated.clear();
    Some(
        Diagnostic::warning(
            "lfoc::lower::laban-unread",
            format!(
                "target `{}` has no [laban] section in its manifest, so the Labanotation of {n} \
                 task{} (line{} {}) is neither followed nor measured: the arm takes the \
                 configurations it would take without it",
                target.name,
                if n == 1 { "" } else { "s" },
                if n == 1 { "" } else { "s" },
                lines.join(", ")
            ),
        )
        .with_help(
            "add a [laban] section to the target's manifest (body_link, upper_arm, forearm: \
             docs/targets.md) for lfoc to follow the demonstrated arm, or remove the laban(...) \
             clauses to silence this",
        ),
    )
}

/// The hand is the target's: a program's `hand right MODEL;` names the side and a preferred
/// model. When the target carries another hand, the program is lowered with the target's hand
/// (the skills name postures by role, not by hand) and a warning says so; `None` and no warning
/// when they agree.
pub fn with_target_hand(
    program: &checked::Program,
    target: &Target,
) -> (Option<checked::Program>, Vec<Diagnostic>) {
    let carried = &target.hand.name;
    if &program.hand.model == carried {
        return (None, Vec::new());
    }
    let note = Diagnostic::warning(
        "lfoc::lower::hand-substituted",
        format!(
            "the program names hand model `{}`, but target `{}` carries `{carried}`: the skills \
             lower with `{carried}`",
            program.hand.model, target.name
        ),
    )
    .with_help(format!(
        "nothing to do if `{carried}` is meant; write `hand {} {carried};` to silence this, or \
         change the target manifest's `hand` line for the other hand",
        match program.hand.laterality {
            checked::Laterality::Left => "left",
            checked::Laterality::Right => "right",
        }
    ));
    let mut p = program.clone();
    p.hand.model = carried.clone();
    (Some(p), vec![note])
}
