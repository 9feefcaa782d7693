//! GPT-4V plans (lfo_theory.md §8): `task_cohesion.task_sequence` of `Grab(<can>)`,
//! `MoveHand("near the can")`, `PickUp(<can>)`, `Put(<can>, <tray>)`, `Release(<can>)`,
//! `SlideOpen(<x>)`, `RotateOpen(<x>)`, and `environment_after.spatial_relations`.
//!
//! Mapping: Grab → grasp, PickUp → ptg11, Put(a, b) → ptg13 onto b, Release → release,
//! SlideOpen → ptg3 (open), RotateOpen → ptg5 (open). `MoveHand` with an empty hand is the
//! approach of the next grasp; with a held object it carries it (stg12). Its free-text
//! destination ("above the tray") is kept in the step comment, not interpreted.

use super::cohesion;
use super::error::ImportError;
use super::json::Json;
use super::plan::{bare_name, parse_state, Given, Intent, Kind, Plan, PlanTask};

pub const ACTIONS: &[&str] = &[
    "Grab",
    "MoveHand",
    "PickUp",
    "Put",
    "Release",
    "SlideOpen",
    "RotateOpen",
];

pub fn read(text: &str, root: &Json) -> Result<Plan, ImportError> {
    let calls = cohesion::calls(text, root, "gpt4v")?;
    let mut plan = Plan {
        after: relations(root.get("environment_after")),
        summary: root
            .get("instruction_summary")
            .and_then(Json::as_str)
            .map(str::to_owned),
        ..Plan::default()
    };
    let mut held = false;
    let mut pending = Vec::new();
    for call in calls {
        let one_object = |t: PlanTask, slot: &str| -> Result<PlanTask, ImportError> {
            match call.args.as_slice() {
                [o] => Ok(t.with(slot, Given::Name(o.clone()))),
                _ => Err(ImportError::BadArguments {
                    offset: call.offset,
                    step: Box::new(call.step.clone()),
                    expected: "one object, such as `Grab(<can>)`",
                }),
            }
        };
        let task = match call.name.as_str() {
            "MoveHand" if !held => {
                pending.push(call.step);
                continue;
            }
            "MoveHand" => PlanTask::new(Kind::Bring, call.step.clone()),
            "Grab" => {
                held = true;
                let mut t = one_object(PlanTask::new(Kind::Grasp, call.step.clone()), "object")?;
                t.folded = std::mem::take(&mut pending);
                t
            }
            // The object argument restates what the hand holds; lfoc's tasks act on it.
            "PickUp" => PlanTask::new(Kind::Lift, call.step.clone()),
            "Release" => {
                held = false;
                PlanTask::new(Kind::Release, call.step.clone())
            }
            "Put" => match call.args.as_slice() {
                [_, surface] => PlanTask::new(Kind::Place, call.step.clone())
                    .with("surface", Given::Name(surface.clone())),
                _ => {
                    return Err(ImportError::BadArguments {
                        offset: call.offset,
                        step: Box::new(call.step),
                        expected: "the object and where it goes, such as `Put(<can>, <tray>)`",
                    })
                }
            },
            "SlideOpen" | "RotateOpen" => {
                let kind = if call.name == "SlideOpen" {
                    Kind::Slide
                } else {
                    Kind::Rotate
                };
                let mut t = PlanTask::new(kind, call.step.clone());
                t.intent = Some(Intent::Open);
                t
            }
            _ => {
                return Err(ImportError::UnknownAction {
                    format: "gpt4v",
                    offset: call.offset,
                    step: Box::new(call.step),
                    known: ACTIONS,
                })
            }
        };
        plan.tasks.push(task);
    }
    plan.trailing = pending;
    Ok(plan)
}

/// `spatial_relations: {"<can>": ["on(<tray>)"]}` → (can, On(tray)).
fn relations(env: Option<&Json>) -> Vec<(String, super::plan::State)> {
    let mut out = Vec::new();
    if let Some(Json::Object(map)) = env.and_then(|e| e.get("spatial_relations")) {
        for (name, value) in map {
            for s in value
                .as_array()
                .unwrap_or(&[])
                .iter()
                .filter_map(Json::as_str)
            {
                if let Some(state) = parse_state(s) {
                    out.push((bare_name(name), state));
                }
            }
        }
    }
    out
}
