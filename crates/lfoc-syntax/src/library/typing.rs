//! Task typing as data: what a task kind requires of the abstract state and what it does to
//! it, read from the `[task.NAME.typing]` table of a task signature. The checker (`check/`)
//! interprets these words; a new task kind combines them in a data file and needs no compiler
//! change. Each rule names the signature slots it reads (`param = "direction"`).
//!
//! ```toml
//! [task.ptg11.typing]
//! holds = "object"
//! requires = [{ rule = "feasible", param = "direction" }, { rule = "detaches", param = "direction" }]
//! effects = [{ effect = "translate", direction = "direction", distance = "distance" }]
//! ```

use serde::Deserialize;

/// What the hand must hold when the task starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Holds {
    /// The hand must be empty (a grasp).
    Nothing,
    /// A graspable object.
    Object,
    /// The handle of a prismatic fixture (a drawer).
    Prismatic,
    /// The handle of a revolute fixture (a door).
    Revolute,
    /// Anything: an object or a handle.
    Any,
}

/// A precondition. Slot names refer to the task's own signature.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "rule", rename_all = "snake_case", deny_unknown_fields)]
pub enum Requirement {
    /// The slot names something the hand can grasp: an object or an articulated fixture.
    Graspable { param: String },
    /// The approach direction comes from the free side of the target: `−approach` is a feasible
    /// displacement of the target in its contact state (the pre-grasp point is not inside the
    /// support).
    FreeSide { param: String, target: String },
    /// A length slot is strictly positive.
    Positive { param: String },
    /// The direction slot is a feasible displacement of the held object: `N d ≥ 0`.
    Feasible { param: String },
    /// The direction slot detaches at least one contact: `N d ≠ 0`.
    Detaches { param: String },
    /// The held object has no physical contact: class 3d-s.
    Free,
    /// The held object's contacts resist gravity: `+z` is in the cone of their normals.
    Supported,
    /// The held object lands on the surface slot from its outer side (`axis`, when given, is
    /// the surface's normal) and over its extent.
    Lands {
        surface: String,
        #[serde(default)]
        axis: Option<String>,
    },
    /// The held object touches the surface slot.
    Touches { surface: String },
    /// Every leg of the points slot stays in the maintaining subspace of the contact with the
    /// surface slot (on its plane).
    StaysOn { surface: String, points: String },
    /// The direction slot is along the held drawer's rails and the move stays within travel.
    AlongRail { direction: String, distance: String },
    /// The rotation (axis, centre, angle slots) is about the held door's hinge and within range.
    AboutHinge {
        axis: String,
        center: String,
        angle: String,
    },
    /// The held object's upright axis points up (a semantic constraint).
    Upright,
}

/// A change to the abstract state.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "effect", rename_all = "snake_case", deny_unknown_fields)]
pub enum Effect {
    /// The hand holds the object slot's object or handle, with the grasp type slot.
    Grasp { object: String, grasp_type: String },
    /// The hand lets go.
    Release,
    /// The held object moves by `distance · direction`; contacts the motion detaches are gone.
    Translate { direction: String, distance: String },
    /// The held object moves to the last point of the slot.
    Carry { points: String },
    /// The held object comes to rest on the surface slot: new contacts with it.
    Land { surface: String },
    /// The held drawer moves by `distance` along `direction`.
    Slide { direction: String, distance: String },
    /// The held door turns by `angle` about `axis`.
    Turn { axis: String, angle: String },
    /// While the task runs the held object keeps its upright axis up: the semantic constraint
    /// becomes imaginary contacts of its state (lfo_theory.md §1.5).
    KeepUpright,
}

/// The typing of one task kind. Invariant (checked on load): every slot a rule names exists in
/// the task's syntax.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskTyping {
    pub holds: Holds,
    #[serde(default)]
    pub requires: Vec<Requirement>,
    #[serde(default)]
    pub effects: Vec<Effect>,
}

impl TaskTyping {
    /// Every slot name the rules and effects read.
    pub fn slot_names(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for r in &self.requires {
            match r {
                Requirement::Graspable { param }
                | Requirement::Positive { param }
                | Requirement::Feasible { param }
                | Requirement::Detaches { param } => out.push(param),
                Requirement::FreeSide { param, target } => out.extend([param.as_str(), target]),
                Requirement::Lands { surface, axis } => {
                    out.push(surface);
                    out.extend(axis.as_deref());
                }
                Requirement::Touches { surface } => out.push(surface),
                Requirement::StaysOn { surface, points } => out.extend([surface.as_str(), points]),
                Requirement::AlongRail {
                    direction,
                    distance,
                } => out.extend([direction.as_str(), distance]),
                Requirement::AboutHinge {
                    axis,
                    center,
                    angle,
                } => out.extend([axis.as_str(), center, angle]),
                Requirement::Free | Requirement::Supported | Requirement::Upright => {}
            }
        }
        for e in &self.effects {
            match e {
                Effect::Grasp { object, grasp_type } => out.extend([object.as_str(), grasp_type]),
                Effect::Translate {
                    direction,
                    distance,
                }
                | Effect::Slide {
                    direction,
                    distance,
                } => out.extend([direction.as_str(), distance]),
                Effect::Carry { points } => out.push(points),
                Effect::Land { surface } => out.push(surface),
                Effect::Turn { axis, angle } => out.extend([axis.as_str(), angle]),
                Effect::Release | Effect::KeepUpright => {}
            }
        }
        out
    }
}
