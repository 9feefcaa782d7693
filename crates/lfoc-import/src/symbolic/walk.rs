//! The walk of a plan over its symbolic scene (the rules of the module doc of `symbolic`).

use std::collections::BTreeMap;

use super::{
    hand_key, hand_name, object_of, Finding, SymKind, SymbolicScene, ALREADY_THERE,
    CONTAINER_CLOSED, DROPPED, HAND_EMPTY, HAND_FULL, HELD_ELSEWHERE, MOVES_HANDLE,
    NOT_ARTICULATED, NOT_DETACHED, NOT_PLACED, NOT_RESTING,
};
use crate::plan::{Intent, Kind, Plan, State};
use lfoc_core::diag::Diagnostic;

/// Where a held object is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pose {
    /// On its support (as the scene has it, or placed by an attach).
    Resting,
    /// Lifted off its support.
    Lifted,
}

struct Held {
    name: String,
    pose: Pose,
}

/// Walk the plan over its symbolic scene (module doc).
pub fn check(plan: &Plan, scene: &SymbolicScene) -> Vec<Finding> {
    let mut scene = scene.clone();
    let mut held: BTreeMap<u8, Held> = BTreeMap::new();
    let mut out = Vec::new();
    for (index, t) in plan.tasks.iter().enumerate() {
        let step = &t.step;
        let who = hand_name(t.hand);
        let key = hand_key(t.hand);
        let error = |code: &'static str, message: String, help: &str| Finding {
            task: index,
            diagnostic: Diagnostic::error(code, message).with_help(help.to_owned()),
        };
        let warning = |code: &'static str, message: String| Finding {
            task: index,
            diagnostic: Diagnostic::warning(code, message).with_note(step.describe()),
        };
        if t.kind == Kind::Grasp {
            let object = object_of(t).unwrap_or_default();
            if let Some(h) = held.get(&key) {
                out.push(error(
                    HAND_FULL,
                    format!(
                        "step {} grasps `{object}` but {who} still holds `{}`",
                        step.index, h.name
                    ),
                    "release the held object first (`release_object()`), or grasp with the \
                     other hand",
                ));
            }
            if held
                .iter()
                .any(|(k, h)| *k != key && !object.is_empty() && h.name == object)
            {
                out.push(error(
                    HELD_ELSEWHERE,
                    format!(
                        "step {} grasps `{object}`, which the other hand holds",
                        step.index
                    ),
                    "release it from the other hand first",
                ));
            }
            if let Some(container) = scene.get(&object).and_then(|i| i.support.clone()) {
                if let Some(handle) = scene
                    .handle_of(&container)
                    .filter(|h| h.open == Some(false))
                {
                    out.push(error(
                        CONTAINER_CLOSED,
                        format!(
                            "step {} grasps `{object}` inside `{container}`, but `{container}` \
                             is closed (`{}` is closed)",
                            step.index, handle.name
                        ),
                        "open it first (`open_by_rotate()` or `open_by_slide()` on its handle)",
                    ));
                }
            }
            held.insert(
                key,
                Held {
                    name: object,
                    pose: Pose::Resting,
                },
            );
            continue;
        }
        let Some(h) = held.get_mut(&key) else {
            out.push(error(
                HAND_EMPTY,
                format!(
                    "step {} `{}` needs {who} to hold something, but it is empty",
                    step.index, step.action
                ),
                "grasp the object first (`grasp_object()`)",
            ));
            continue;
        };
        let item = scene.get(&h.name).cloned();
        let is_handle = item.as_ref().is_some_and(|i| i.kind == SymKind::Handle);
        let on = || {
            item.as_ref()
                .and_then(|i| i.support.clone())
                .map_or(String::new(), |s| format!(" on `{s}`"))
        };
        match t.kind {
            Kind::Lift => {
                if h.pose == Pose::Lifted {
                    out.push(error(
                        NOT_RESTING,
                        format!(
                            "step {} detaches `{}` from its support, but it is already lifted",
                            step.index, h.name
                        ),
                        "drop the second `detach_from_plane()`, or attach the object before \
                         detaching it again",
                    ));
                }
                h.pose = Pose::Lifted;
            }
            Kind::Bring if is_handle => out.push(warning(
                MOVES_HANDLE,
                format!(
                    "step {} moves {who} through free space while it holds the handle `{}`: \
                     a handle moves only with its door or drawer",
                    step.index, h.name
                ),
            )),
            Kind::Bring | Kind::Place if h.pose == Pose::Resting && !is_handle => {
                let what = if t.kind == Kind::Bring {
                    "moves"
                } else {
                    "attaches"
                };
                let name = h.name.clone();
                h.pose = if t.kind == Kind::Place {
                    Pose::Resting
                } else {
                    Pose::Lifted
                };
                out.push(error(
                    NOT_DETACHED,
                    format!(
                        "step {} {what} `{name}`, which still rests{}: the plan never detaches it",
                        step.index,
                        on()
                    ),
                    "detach it first (`detach_from_plane()` after the grasp)",
                ));
            }
            Kind::Place => {
                h.pose = Pose::Resting;
                if let (Some(crate::plan::Given::Name(s)), Some(i)) =
                    (t.get("surface"), scene.get_mut(&h.name))
                {
                    i.support = Some(s.clone());
                }
            }
            Kind::Bring => {}
            Kind::Release => {
                let name = h.name.clone();
                let lifted = h.pose == Pose::Lifted;
                held.remove(&key);
                if lifted {
                    let drop = plan.after.iter().find_map(|(o, s)| match s {
                        State::Inside(c) if *o == name => Some(c.clone()),
                        _ => None,
                    });
                    match drop {
                        Some(container) => out.push(warning(
                            DROPPED,
                            format!(
                                "step {} lets go of `{name}` in the air: it is dropped into \
                                 `{container}`, as the plan's final state says",
                                step.index
                            ),
                        )),
                        None => out.push(error(
                            NOT_PLACED,
                            format!(
                                "step {} releases `{name}` in the air: it was lifted and \
                                 never attached, so it would fall",
                                step.index
                            ),
                            "attach it to its support first (`attach_to_plane()`)",
                        )),
                    }
                }
            }
            Kind::Wipe => {
                if h.pose == Pose::Lifted {
                    out.push(error(
                        NOT_PLACED,
                        format!(
                            "step {} wipes with `{}` in the air: a wipe keeps it on a surface",
                            step.index, h.name
                        ),
                        "attach it to the surface first (`attach_to_plane()`)",
                    ));
                    h.pose = Pose::Resting;
                }
            }
            Kind::Slide | Kind::Rotate => {
                let name = h.name.clone();
                if item.as_ref().is_some_and(|i| i.kind == SymKind::Object) && !is_handle {
                    out.push(error(
                        NOT_ARTICULATED,
                        format!(
                            "step {} `{}` opens or closes `{name}`, an object{}, not a handle",
                            step.index,
                            step.action,
                            on()
                        ),
                        "grasp the handle of the drawer or door first",
                    ));
                    continue;
                }
                let Some(i) = scene.get_mut(&name) else {
                    continue;
                };
                let target = match t.intent {
                    Some(Intent::Open) => Some(true),
                    Some(Intent::Close) => Some(false),
                    _ => None,
                };
                if let (Some(want), Some(now)) = (target, i.open) {
                    if want == now {
                        let state = if now { "open" } else { "closed" };
                        out.push(error(
                            ALREADY_THERE,
                            format!(
                                "step {} `{}` but `{name}` is already {state}",
                                step.index, step.action
                            ),
                            "drop the step, or use `adjust_by_slide()` / `adjust_by_rotate()` \
                             for a partial motion",
                        ));
                    }
                }
                if let Some(want) = target {
                    i.open = Some(want);
                }
            }
            Kind::Grasp => unreachable!("handled above"),
        }
    }
    out
}
