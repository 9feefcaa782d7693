//! ChatGPT task decompositions (lfo_theory.md §7): `task_cohesion.task_sequence` of actions
//! such as `move_hand()`, `grasp_object()`, `detach_from_plane()`, with `environment_before`
//! and `environment_after` object states. The dual-arm form names the hand in the call
//! (`grasp_object(left)`) and lists `object_names`.
//!
//! Mapping (docs/import.md has the full table): `grasp_object` → grasp,
//! `detach_from_plane` → ptg11, `move_object` → stg12, `attach_to_plane` → ptg13,
//! `release_object` → release, `*_by_slide` → ptg3, `*_by_rotate` → ptg5, `wipe_on_plane` →
//! wipe. `move_hand` with an empty hand is the approach of the next grasp (folded into it);
//! with a held object it carries it (stg12).

use super::cohesion::{self, Call};
use super::error::ImportError;
use super::json::Json;
use super::plan::{bare_name, Given, Intent, Kind, Plan, PlanTask, Step};
use lfoc_syntax::ast::Laterality;

pub const ACTIONS: &[&str] = &[
    "move_hand",
    "grasp_object",
    "release_object",
    "move_object",
    "detach_from_plane",
    "attach_to_plane",
    "open_by_rotate",
    "adjust_by_rotate",
    "close_by_rotate",
    "open_by_slide",
    "adjust_by_slide",
    "close_by_slide",
    "wipe_on_plane",
];

pub fn read(text: &str, root: &Json) -> Result<Plan, ImportError> {
    let calls = cohesion::calls(text, root, "chatgpt")?;
    let cohesion = root.get("task_cohesion").expect("calls checked it");
    let objects: Vec<String> = match (
        cohesion.get("object_names").and_then(Json::as_array),
        cohesion.get("object_name").and_then(Json::as_str),
    ) {
        (Some(list), _) => list
            .iter()
            .filter_map(Json::as_str)
            .map(bare_name)
            .collect(),
        (None, Some(one)) => vec![bare_name(one)],
        (None, None) => Vec::new(),
    };
    let mut plan = Plan {
        before: cohesion::states(root.get("environment_before")),
        assets: cohesion::names(root.get("environment_before"), "assets"),
        objects: cohesion::names(root.get("environment_before"), "objects"),
        after: cohesion::states(root.get("environment_after"))
            .into_iter()
            .map(|(o, s, _)| (o, s))
            .collect(),
        summary: root
            .get("instruction_summary")
            .and_then(Json::as_str)
            .map(str::to_owned),
        ..Plan::default()
    };
    let mut hands = Hands::default();
    let mut pending: Vec<(Option<Laterality>, Step)> = Vec::new();
    for call in calls {
        let hand = hand_of(&call)?;
        let hand = match said_hand(&call, hand, &hands) {
            Some((used, warning)) => {
                plan.warnings.push(warning);
                used
            }
            None => hand,
        };
        let held = hands.held(hand).clone();
        let task = match call.name.as_str() {
            "move_hand" if held.is_none() => {
                pending.push((hand, call.step));
                continue;
            }
            "move_hand" | "move_object" => PlanTask::new(Kind::Bring, call.step),
            "grasp_object" => {
                let object = objects
                    .get(hands.grasps.min(objects.len().saturating_sub(1)))
                    .cloned();
                hands.grasps += 1;
                *hands.held_mut(hand) = object.clone().or(Some(String::new()));
                let mut t = PlanTask::new(Kind::Grasp, call.step);
                if let Some(o) = object {
                    t.set("object", Given::Name(o));
                }
                // The empty-hand moves of this hand just before are this grasp's approach.
                let (mine, others): (Vec<_>, Vec<_>) =
                    pending.drain(..).partition(|(h, _)| *h == hand);
                pending = others;
                t.folded = mine.into_iter().map(|(_, s)| s).collect();
                t
            }
            "release_object" => {
                *hands.held_mut(hand) = None;
                PlanTask::new(Kind::Release, call.step)
            }
            "detach_from_plane" => PlanTask::new(Kind::Lift, call.step),
            "attach_to_plane" => PlanTask::new(Kind::Place, call.step),
            "wipe_on_plane" => PlanTask::new(Kind::Wipe, call.step),
            name if name.ends_with("_by_slide") || name.ends_with("_by_rotate") => {
                let kind = if name.ends_with("_by_slide") {
                    Kind::Slide
                } else {
                    Kind::Rotate
                };
                let mut t = PlanTask::new(kind, call.step);
                t.intent = Some(match name.split('_').next() {
                    Some("open") => Intent::Open,
                    Some("close") => Intent::Close,
                    _ => Intent::Adjust,
                });
                t
            }
            _ => {
                return Err(ImportError::UnknownAction {
                    format: "chatgpt",
                    offset: call.offset,
                    step: Box::new(call.step),
                    known: ACTIONS,
                })
            }
        };
        let mut task = task;
        task.hand = hand;
        plan.tasks.push(task);
    }
    plan.trailing = pending.into_iter().map(|(_, s)| s).collect();
    Ok(plan)
}

fn hand_of(call: &Call) -> Result<Option<Laterality>, ImportError> {
    if !ACTIONS.contains(&call.name.as_str()) {
        return Ok(None);
    }
    match call.args.as_slice() {
        [] => Ok(None),
        [h] if h == "left" => Ok(Some(Laterality::Left)),
        [h] if h == "right" => Ok(Some(Laterality::Right)),
        _ => Err(ImportError::BadArguments {
            offset: call.offset,
            step: Box::new(call.step.clone()),
            expected: "no argument, or the hand (`left` or `right`) in a dual-arm plan",
        }),
    }
}

/// The hand a step's instruction names ("… with the left hand", "move the right hand …").
fn instruction_hand(step: &Step) -> Option<Laterality> {
    let text = step.instruction.as_deref()?.to_lowercase();
    let says = |side: &str| {
        ["hand", "arm"]
            .iter()
            .any(|h| text.contains(&format!("{side} {h}")))
    };
    match (says("left"), says("right")) {
        (true, false) => Some(Laterality::Left),
        (false, true) => Some(Laterality::Right),
        _ => None,
    }
}

/// A dual-arm step whose call and instruction name different hands: which one is used, and
/// the warning that says so. The instruction's hand is used when the action acts on a held
/// object (everything but `move_hand` and `grasp_object`) and that hand holds one while the
/// call's hand holds something else or nothing; otherwise the call's hand.
fn said_hand(
    call: &Call,
    hand: Option<Laterality>,
    hands: &Hands,
) -> Option<(Option<Laterality>, lfoc_core::diag::Diagnostic)> {
    let called = hand?;
    let said = instruction_hand(&call.step)?;
    if said == called {
        return None;
    }
    let needs_held = !matches!(call.name.as_str(), "move_hand" | "grasp_object");
    let said_holds = hands.held(Some(said)).clone().filter(|o| !o.is_empty());
    let called_holds = hands.held(Some(called)).clone().filter(|o| !o.is_empty());
    let used = if needs_held && said_holds.is_some() {
        said
    } else {
        called
    };
    let holding = |h: &Option<String>| match h {
        Some(o) => format!("holds `{o}`"),
        None => "holds nothing".to_owned(),
    };
    let warning = lfoc_core::diag::Diagnostic::warning(
        super::error::HAND_MISMATCH,
        format!(
            "step {} `{}` names the {} hand but its instruction the {} hand; the {} hand is used",
            call.step.index,
            call.step.action,
            called.as_str(),
            said.as_str(),
            used.as_str()
        ),
    )
    .with_note(call.step.describe())
    .with_note(format!(
        "here the {} hand {} and the {} hand {}",
        called.as_str(),
        holding(&called_holds),
        said.as_str(),
        holding(&said_holds)
    ))
    .with_help("correct the step's hand argument or its instruction in the plan");
    Some((Some(used), warning))
}

/// What each hand holds while reading (only to tell an approach from a carry).
#[derive(Default)]
struct Hands {
    unnamed: Option<String>,
    left: Option<String>,
    right: Option<String>,
    grasps: usize,
}

impl Hands {
    fn held(&self, hand: Option<Laterality>) -> &Option<String> {
        match hand {
            None => &self.unnamed,
            Some(Laterality::Left) => &self.left,
            Some(Laterality::Right) => &self.right,
        }
    }
    fn held_mut(&mut self, hand: Option<Laterality>) -> &mut Option<String> {
        match hand {
            None => &mut self.unnamed,
            Some(Laterality::Left) => &mut self.left,
            Some(Laterality::Right) => &mut self.right,
        }
    }
}
