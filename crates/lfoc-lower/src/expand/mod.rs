//! Skill expansion is a pure function `checked::Program -> plan::HandPlan`: it replaces each task
//! by the hand motions of its skill, robot-agnostic, and fails only with an `ExpandError` that
//! carries numbers and the task it happened in.
//!
//! # Algorithm
//!
//! Expansion walks the tasks in order with a small hand state: the tool pose (unknown until the
//! first primitive places the hand), the finger posture (the hand's open posture at first), and
//! what the hand holds with its `tool_from_object` transform. For each task:
//!
//! 1. It looks up the skill of the task's canonical kind in the `SkillLibrary` (data from
//!    `stdlib/skills.toml`) and checks that the hand state agrees with the checker's state before
//!    the task: the held object's pose `world_from_tool · tool_from_object` must equal
//!    `Task::before` (within 1 µm and 1 µrad).
//! 2. It runs the skill's primitives in order (`primitives.rs`). Each reads its arguments (a
//!    constant from the skill, or the task parameter of the named signature slot, or that
//!    reference's default), appends segments and moves the hand state to the segment's end, so
//!    continuity holds by construction: the next segment starts from the pose the previous one
//!    ended at. The grasp pose is the rule of `grasp_frame.rs`; the pre-grasp is the grasp pose
//!    moved back along the approach; when the hand is elsewhere (after an earlier release) a
//!    straight `transit` segment brings it there. While the hand holds an object, poses come
//!    from the object poses of `Task::before`/`Task::after` through `tool_from_object`, fixed at
//!    the grasp.
//! 3. It checks the result against the checker's state after the task: the same thing is held,
//!    and its pose equals `Task::after`. A disagreement means the skill and the task signature
//!    describe different effects, which is reported, not papered over.
//!
//! Finally a pass marks where the hand must be at rest: the plan's two ends, both ends of every
//! posture change and of every guarded segment (hence the end of the motion before it and the
//! start of the one after it). Everything else flows through with continuous velocity.
//!
//! Example: `grasp box passive approach -z; ptg11 up 10 cm; stg12 via [..]; ptg13 onto plate;
//! release depart +z` expands to approach (from 0.15 m above the grasp pose), posture open →
//! power, a 0.10 m straight lift, a polyline through the via points, a straight move to 2 cm above
//! the landing, a guarded descent of four 5 mm steps, posture power → open and a 0.15 m departure.
//! The same program with `ptg13` starting 1 cm above the landing fails with
//! `GuardedTooShort { descent: 0.01, short: 0.02 }`.

mod error;
pub mod grasp_frame;
mod hand;
mod primitives;
pub mod skills;

pub use error::{ExpandError, ExpandErrorKind};
pub use hand::{HandSpec, Sweep};
pub use skills::{SkillError, SkillLibrary};

use crate::plan::{HandPlan, InitialHint, Motion, Segment, TaskLaban};
use lfoc_check::checked::{Grasped, Program, WorldState};
use lfoc_core::geometry::Pose;

use primitives::{world_from_held, HandState, Step};

/// How far (m, rad) the hand-derived pose of a held object may be from the checker's.
const STATE_TOLERANCE: f64 = 1e-6;

/// Expand a checked program into the hand plan, with the skills of `skills` and the posture names
/// of `hand` (which must be the program's hand model).
pub fn expand(
    program: &Program,
    skills: &SkillLibrary,
    hand: &HandSpec,
) -> Result<HandPlan, ExpandError> {
    let mut state = HandState {
        pose: None,
        posture: hand.open.clone(),
        holding: None,
        released: None,
        grasps: Vec::new(),
    };
    let mut segments: Vec<Segment> = Vec::new();
    for task in &program.tasks {
        let fail = |kind| ExpandError {
            task: task.origin,
            task_kind: task.kind.clone(),
            kind: Box::new(kind),
        };
        if program.hand.model != hand.model {
            return Err(fail(ExpandErrorKind::HandMismatch {
                program: program.hand.model.clone(),
                spec: hand.model.clone(),
            }));
        }
        let skill = skills.get(&task.kind).ok_or_else(|| {
            fail(ExpandErrorKind::NoSkill {
                kind: task.kind.clone(),
            })
        })?;
        check_state(program, &state, &task.before, "before").map_err(fail)?;
        for primitive in &skill.steps {
            let step = Step {
                program,
                task,
                hand,
                primitive,
            };
            step.run(&mut state, &mut segments).map_err(fail)?;
        }
        check_state(program, &state, &task.after, "after").map_err(fail)?;
    }
    mark_rests(&mut segments);
    let initial_pose = segments
        .first()
        .map_or(Pose::identity(), |s| s.motion.start());
    let first = program.tasks.first();
    Ok(HandPlan {
        hand_model: program.hand.model.clone(),
        laterality: program.hand.laterality,
        initial_posture: hand.open.clone(),
        initial_pose,
        initial_hint: InitialHint {
            laban: first.and_then(|t| t.laban),
            start: first.and_then(|t| t.start),
        },
        demonstrated: program
            .tasks
            .iter()
            .filter_map(|t| {
                t.laban.map(|laban| TaskLaban {
                    origin: t.origin,
                    laban,
                })
            })
            .collect(),
        segments,
        grasps: state.grasps,
        applied_rolls: Vec::new(),
        applied_lifts: Vec::new(),
        applied_tilts: Vec::new(),
        applied_standoffs: Vec::new(),
    })
}

/// The hand state must agree with a checked world state: same thing held, at the same pose.
fn check_state(
    program: &Program,
    state: &HandState,
    world: &WorldState,
    moment: &'static str,
) -> Result<(), ExpandErrorKind> {
    let held = state.holding.map(|h| h.what);
    let expected = world.held.map(|(what, _)| what);
    if held != expected {
        return Err(ExpandErrorKind::HeldMismatch {
            expected: held_text(program, expected),
            found: held_text(program, held),
        });
    }
    let (Some(holding), Some(pose)) = (state.holding, state.pose) else {
        return Ok(());
    };
    let derived = pose * holding.tool_from_object;
    let checked = world_from_held(program, holding.what, world);
    let position_error = (derived.translation.vector - checked.translation.vector).norm();
    let angle_error = derived.rotation.angle_to(&checked.rotation);
    if position_error > STATE_TOLERANCE || angle_error > STATE_TOLERANCE {
        return Err(ExpandErrorKind::StateMismatch {
            what: held_text(program, Some(holding.what)),
            moment,
            position_error,
            angle_error,
        });
    }
    Ok(())
}

fn held_text(program: &Program, what: Option<Grasped>) -> String {
    match what {
        None => "nothing".to_string(),
        Some(Grasped::Object(id)) => format!("object `{}`", program.scene.objects[id.0].name),
        Some(Grasped::Handle(id)) => {
            format!("the handle of `{}`", program.scene.articulated[id.0].name)
        }
    }
}

/// Rest where a task needs a stop: the plan's ends, around posture changes and guarded segments.
fn mark_rests(segments: &mut [Segment]) {
    let stops: Vec<bool> = segments
        .iter()
        .map(|s| matches!(s.motion, Motion::Posture(_) | Motion::Guarded(_)))
        .collect();
    let n = segments.len();
    for (i, segment) in segments.iter_mut().enumerate() {
        segment.rest_at_start = i == 0 || stops[i] || stops[i - 1];
        segment.rest_at_end = i + 1 == n || stops[i] || stops[i + 1];
    }
}
