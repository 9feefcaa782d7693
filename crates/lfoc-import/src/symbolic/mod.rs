//! `import::symbolic`: the checks a plan allows without geometry (docs/import.md, "Without a
//! scene").
//!
//! A plan that carries an environment but no `--scene` still says a great deal: which names
//! are fixed assets and which are objects a hand may take, what rests on what, which handles
//! are closed. [`SymbolicScene::of`] builds that scene (names, kinds, supports, open/closed;
//! every size and position is a hole, left to `--scene`), and [`check`] walks the plan over it
//! with what each hand holds and whether the held object is lifted, placed or resting:
//!
//! | rule | code |
//! |---|---|
//! | a grasp while the hand already holds something | [`HAND_FULL`] |
//! | a grasp of what the other hand holds | [`HELD_ELSEWHERE`] |
//! | a grasp of an object inside a closed asset | [`CONTAINER_CLOSED`] |
//! | any other task with the hand empty (release, detach, move, attach, slide, wipe) | [`HAND_EMPTY`] |
//! | a move or an attach of an object still resting on its support (never detached) | [`NOT_DETACHED`] |
//! | a detach of an object that is already in the air | [`NOT_RESTING`] |
//! | a release of a lifted object that was never attached | [`NOT_PLACED`] |
//! | a wipe with the object in the air | [`NOT_PLACED`] |
//! | opening what is open, closing what is closed | [`ALREADY_THERE`] |
//! | a slide or a turn of an object that rests on a support (not a handle) | [`NOT_ARTICULATED`] |
//!
//! A release in the air is a drop, not an error, when the plan's final state puts the object
//! `inside_something(<x>)` (the spam thrown into the trash bin): a warning says so. Moving a
//! held handle through free space is a warning: a handle moves only with its door or drawer.
//! After an error the walk assumes the repaired state (the object detached, the hand emptied),
//! so each broken step is reported once and the steps after it are judged on their own.
//!
//! Each problem is tied to its task by index; `import::check` puts it on the task in the
//! program and notes the plan step.

use super::plan::{Plan, PlanTask, State};
use lfoc_core::diag::Diagnostic;
use lfoc_syntax::ast::Laterality;

pub const HAND_FULL: &str = "lfoc::import::hand-full";
pub const HELD_ELSEWHERE: &str = "lfoc::import::held-elsewhere";
pub const CONTAINER_CLOSED: &str = "lfoc::import::container-closed";
pub const HAND_EMPTY: &str = "lfoc::import::hand-empty";
pub const NOT_DETACHED: &str = "lfoc::import::not-detached";
pub const NOT_RESTING: &str = "lfoc::import::not-resting";
pub const NOT_PLACED: &str = "lfoc::import::not-placed";
pub const ALREADY_THERE: &str = "lfoc::import::already-there";
pub const NOT_ARTICULATED: &str = "lfoc::import::not-articulated";
pub const DROPPED: &str = "lfoc::import::dropped";
pub const MOVES_HANDLE: &str = "lfoc::import::moves-handle";

/// What a name of the plan is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SymKind {
    /// Listed under `assets`, or only named as a support: fixed in the world.
    Asset,
    /// Listed under `objects`: a hand may take it.
    Object,
    /// A handle (a name ending in `_handle`, or one with an `open()` / `closed()` state): it
    /// opens or closes its asset.
    Handle,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SymItem {
    pub name: String,
    pub kind: SymKind,
    /// What it rests on or is inside, as the plan's initial state says.
    pub support: Option<String>,
    /// Whether it (a handle, or an asset with a state) is open.
    pub open: Option<bool>,
}

/// The scene a plan's environment describes, without geometry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SymbolicScene {
    pub items: Vec<SymItem>,
}

impl SymbolicScene {
    pub fn of(plan: &Plan) -> SymbolicScene {
        let mut scene = SymbolicScene::default();
        for a in &plan.assets {
            scene.add(a, SymKind::Asset);
        }
        for o in &plan.objects {
            scene.add(o, SymKind::Object);
        }
        for (name, state, _) in &plan.before {
            scene.add(name, SymKind::Object);
            if let Some(s) = state.support() {
                scene.add(s, SymKind::Asset);
            }
            let item = scene.get_mut(name).expect("just added");
            match state {
                State::On(s) | State::Inside(s) => item.support = Some(s.clone()),
                State::Open | State::Closed => {
                    item.open = Some(*state == State::Open);
                    if item.kind == SymKind::Object {
                        item.kind = SymKind::Handle;
                    }
                }
                State::InHand => {}
            }
        }
        for item in &mut scene.items {
            if item.name.ends_with("_handle") && item.kind == SymKind::Object {
                item.kind = SymKind::Handle;
            }
        }
        scene
    }

    fn add(&mut self, name: &str, kind: SymKind) {
        if name.is_empty() || self.get(name).is_some() {
            return;
        }
        self.items.push(SymItem {
            name: name.to_owned(),
            kind,
            support: None,
            open: None,
        });
    }

    pub fn get(&self, name: &str) -> Option<&SymItem> {
        self.items.iter().find(|i| i.name == name)
    }

    fn get_mut(&mut self, name: &str) -> Option<&mut SymItem> {
        self.items.iter_mut().find(|i| i.name == name)
    }

    /// The handle that opens `asset` (`fridge_handle` for `fridge`), if the plan names one.
    fn handle_of(&self, asset: &str) -> Option<&SymItem> {
        let name = format!("{asset}_handle");
        self.get(&name).filter(|i| i.kind == SymKind::Handle)
    }

    /// The scene as comment lines for the program's header: what the environment says, and
    /// that the geometry is left to `--scene`.
    pub fn describe(&self) -> Vec<String> {
        if self.items.is_empty() {
            return Vec::new();
        }
        let mut lines = vec![
            "Symbolic scene from the plan's environment (sizes and positions are holes, for \
             `--scene` to give):"
                .to_owned(),
        ];
        for i in &self.items {
            let kind = match i.kind {
                SymKind::Asset => "asset",
                SymKind::Object => "object",
                SymKind::Handle => "handle",
            };
            let mut line = format!("  {} = {kind}", i.name);
            if let Some(s) = &i.support {
                line.push_str(&format!(" on {s}"));
            }
            match i.open {
                Some(true) => line.push_str(", open"),
                Some(false) => line.push_str(", closed"),
                None => {}
            }
            lines.push(line);
        }
        lines
    }
}

/// One finding of the walk: the task (by index into the plan's tasks) and the diagnostic.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    pub task: usize,
    pub diagnostic: Diagnostic,
}

mod second_arm;
mod walk;

pub use second_arm::second_arm;
pub use walk::check;

fn hand_key(hand: Option<Laterality>) -> u8 {
    match hand {
        None => 0,
        Some(Laterality::Left) => 1,
        Some(Laterality::Right) => 2,
    }
}

fn hand_name(hand: Option<Laterality>) -> String {
    match hand {
        None => "the hand".to_owned(),
        Some(h) => format!("the {} hand", h.as_str()),
    }
}

/// The grasped object a task names, if the importer knew it.
fn object_of(t: &PlanTask) -> Option<String> {
    match t.get("object") {
        Some(crate::plan::Given::Name(n)) if !n.is_empty() => Some(n.clone()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Given, Kind, Step};

    fn step(index: usize, action: &str) -> Step {
        Step {
            index,
            path: format!("task_cohesion.task_sequence[{index}]"),
            action: action.into(),
            instruction: None,
        }
    }

    fn plan(kinds: &[Kind]) -> Plan {
        Plan {
            tasks: kinds
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let t = PlanTask::new(*k, step(i, k.keyword()));
                    if *k == Kind::Grasp {
                        t.with("object", Given::Name("juice".into()))
                    } else {
                        t
                    }
                })
                .collect(),
            objects: vec!["juice".into()],
            before: vec![(
                "juice".into(),
                State::On("shelf".into()),
                "on_something(<shelf>)".into(),
            )],
            ..Plan::default()
        }
    }

    fn codes(kinds: &[Kind]) -> Vec<(usize, &'static str)> {
        let p = plan(kinds);
        check(&p, &SymbolicScene::of(&p))
            .into_iter()
            .map(|f| (f.task, f.diagnostic.code))
            .collect()
    }

    #[test]
    fn a_sound_pick_and_place_passes() {
        use Kind::*;
        assert!(codes(&[Grasp, Lift, Bring, Place, Release]).is_empty());
    }

    #[test]
    fn each_broken_order_is_reported_at_its_step_once() {
        use Kind::*;
        assert_eq!(
            codes(&[Grasp, Grasp, Lift, Bring, Place, Release]),
            [(1, HAND_FULL)]
        );
        assert_eq!(
            codes(&[Grasp, Bring, Lift, Place, Release]),
            [(1, NOT_DETACHED), (2, NOT_RESTING)]
        );
        assert_eq!(codes(&[Grasp, Lift, Bring, Release]), [(3, NOT_PLACED)]);
        assert_eq!(codes(&[Lift, Release]), [(0, HAND_EMPTY), (1, HAND_EMPTY)]);
        assert_eq!(codes(&[Grasp, Slide, Release]), [(1, NOT_ARTICULATED)]);
    }

    #[test]
    fn the_scene_knows_kinds_supports_and_states() {
        let p = Plan {
            assets: vec!["fridge".into(), "floor".into()],
            objects: vec!["fridge_handle".into(), "juice".into()],
            before: vec![
                ("fridge_handle".into(), State::Closed, "closed()".into()),
                (
                    "juice".into(),
                    State::Inside("fridge".into()),
                    "inside_something(<fridge>)".into(),
                ),
            ],
            ..Plan::default()
        };
        let s = SymbolicScene::of(&p);
        assert_eq!(s.get("fridge").unwrap().kind, SymKind::Asset);
        assert_eq!(s.get("fridge_handle").unwrap().kind, SymKind::Handle);
        assert_eq!(s.get("fridge_handle").unwrap().open, Some(false));
        assert_eq!(s.get("juice").unwrap().support.as_deref(), Some("fridge"));
        assert_eq!(s.handle_of("fridge").unwrap().name, "fridge_handle");
    }
}
