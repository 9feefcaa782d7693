//! The skill library as data: `stdlib/skills.toml` (embedded with `include_str!`) maps each task
//! kind to a sequence of primitives from the fixed vocabulary below. Loading is a pure function
//! `&str -> Result<SkillLibrary, SkillError>`; it checks the file's shape and its constants, not
//! the parameters a skill names (those are checked against each task during expansion, where the
//! task's span is known).
//!
//! This module is the boundary of `toml` and `serde` for skills (STYLE.md 13): the rest of
//! `expand/` sees only the typed `Skill` and `Primitive` values.
//!
//! An argument is either a constant in SI units (m, rad; a direction as `[x, y, z]`, normalised
//! on use) or a reference `{ param = "<slot>", default = … }` to the task's parameter of that
//! signature slot name; without `default`, a task that lacks the parameter is an error.

use std::collections::BTreeMap;

use serde::Deserialize;

/// The standard library's skills, compiled into the binary.
pub const STANDARD_SKILLS: &str = include_str!("../../../../stdlib/skills.toml");

/// Task kind → skill.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SkillLibrary {
    skills: BTreeMap<String, Skill>,
}

/// How one task kind moves the hand.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Skill {
    /// One sentence for people; not used by the compiler.
    #[serde(default)]
    pub doc: String,
    pub steps: Vec<Primitive>,
}

/// The fixed vocabulary of motion primitives, implemented in `expand/primitives.rs`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "primitive", rename_all = "snake_case", deny_unknown_fields)]
pub enum Primitive {
    /// Grasp the task's target: transit to the pre-pose `back` metres back along `direction`
    /// (from the hand into the target) from the grasp pose, then straight in.
    Approach {
        direction: Arg<[f64; 3]>,
        back: Arg<f64>,
        grasp_type: Arg<GraspTypeName>,
    },
    /// Straight by `direction · distance`, orientation kept.
    Translate {
        direction: Arg<[f64; 3]>,
        distance: Arg<f64>,
    },
    /// Straight by `distance` along the unit `direction`, orientation kept: the retreat after a
    /// release.
    Depart {
        direction: Arg<[f64; 3]>,
        distance: Arg<f64>,
    },
    /// Carry the held object's frame origin through `via` (world, m), its orientation (hence its
    /// upright axis) kept.
    Through { via: Arg<Vec<[f64; 3]>> },
    /// Bring the held object to its landing pose (`Task::after`): straight to `short` before it,
    /// then a guarded descent in `step` increments against `face` (the outward normal of the
    /// landing face), at most `max_steps` steps, stopping on `stop`.
    GuardedPlace {
        face: Arg<[f64; 3]>,
        short: Arg<f64>,
        step: Arg<f64>,
        max_steps: u32,
        stop: StopName,
    },
    /// Change finger posture: `open`, or `grasp` (the posture of the grasp type held after the
    /// task). Closing on `grasp` starts holding the target; opening ends holding.
    Posture { to: PostureName },
    /// Move a held drawer handle along its rail from the fixture state before the task to the
    /// state after it.
    Slide {},
    /// Rotate the hand (and what it holds) about `axis` through `centre` by `angle`.
    Rotate {
        axis: Arg<[f64; 3]>,
        centre: Arg<[f64; 3]>,
        angle: Arg<f64>,
    },
    /// Move the held object through `via`, projected onto the plane parallel to the surface
    /// `on` through the object's current centre, so that it keeps its contact.
    Wipe {
        on: ParamRef<()>,
        via: Arg<Vec<[f64; 3]>>,
    },
}

impl Primitive {
    /// The primitive's name as written in the TOML.
    pub fn name(&self) -> &'static str {
        match self {
            Primitive::Approach { .. } => "approach",
            Primitive::Translate { .. } => "translate",
            Primitive::Depart { .. } => "depart",
            Primitive::Through { .. } => "through",
            Primitive::GuardedPlace { .. } => "guarded_place",
            Primitive::Posture { .. } => "posture",
            Primitive::Slide {} => "slide",
            Primitive::Rotate { .. } => "rotate",
            Primitive::Wipe { .. } => "wipe",
        }
    }

    /// The task parameters (signature slot names) this step reads, in field order: what must
    /// agree with the task signatures of `stdlib/tasks.toml`.
    pub fn params(&self) -> Vec<&str> {
        fn of<T>(arg: &Arg<T>) -> Option<&str> {
            match arg {
                Arg::Param(r) => Some(r.param.as_str()),
                Arg::Const(_) => None,
            }
        }
        let refs = match self {
            Primitive::Approach {
                direction,
                back,
                grasp_type,
            } => vec![of(direction), of(back), of(grasp_type)],
            Primitive::Translate {
                direction,
                distance,
            }
            | Primitive::Depart {
                direction,
                distance,
            } => vec![of(direction), of(distance)],
            Primitive::Through { via } => vec![of(via)],
            Primitive::GuardedPlace {
                face, short, step, ..
            } => vec![of(face), of(short), of(step)],
            Primitive::Posture { .. } | Primitive::Slide {} => Vec::new(),
            Primitive::Rotate {
                axis,
                centre,
                angle,
            } => vec![of(axis), of(centre), of(angle)],
            Primitive::Wipe { on, via } => vec![Some(on.param.as_str()), of(via)],
        };
        refs.into_iter().flatten().collect()
    }
}

/// A constant or a reference to a task parameter.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Arg<T> {
    Const(T),
    Param(ParamRef<T>),
}

/// `{ param = "<slot>", default = … }`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamRef<T> {
    pub param: String,
    #[serde(default = "none")]
    pub default: Option<T>,
}

fn none<T>() -> Option<T> {
    None
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PostureName {
    Open,
    Grasp,
}

/// A grasp type written as a constant in a skill.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspTypeName {
    Passive,
    Active,
    Lazy,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopName {
    Contact,
}

/// A skill file that does not load: which file, and why (the `toml` message carries the line).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{source_name}: {message}")]
pub struct SkillError {
    pub source_name: String,
    pub message: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SkillFile {
    #[serde(default)]
    skills: BTreeMap<String, Skill>,
}

impl SkillLibrary {
    /// The embedded `stdlib/skills.toml`.
    pub fn standard() -> Result<SkillLibrary, SkillError> {
        SkillLibrary::from_toml("stdlib/skills.toml", STANDARD_SKILLS)
    }

    /// Load a skill file; `source_name` names it in errors.
    pub fn from_toml(source_name: &str, text: &str) -> Result<SkillLibrary, SkillError> {
        let mut library = SkillLibrary::default();
        library.extend_from_toml(source_name, text)?;
        Ok(library)
    }

    /// Add (or replace) the skills of another file: a new task kind needs only data.
    pub fn extend_from_toml(&mut self, source_name: &str, text: &str) -> Result<(), SkillError> {
        let error = |message: String| SkillError {
            source_name: source_name.to_string(),
            message,
        };
        let file: SkillFile = toml::from_str(text).map_err(|e| error(e.to_string()))?;
        for (kind, skill) in &file.skills {
            validate(kind, skill).map_err(error)?;
        }
        self.skills.extend(file.skills);
        Ok(())
    }

    /// The skill for a task kind (canonical name, e.g. `ptg12`).
    pub fn get(&self, kind: &str) -> Option<&Skill> {
        self.skills.get(kind)
    }

    /// The task kinds that have skills, in order.
    pub fn kinds(&self) -> impl Iterator<Item = &str> {
        self.skills.keys().map(String::as_str)
    }
}

/// Constants must be finite, lengths and step counts positive, directions non-zero: these are
/// properties of the file alone, so they are reported at load time.
fn validate(kind: &str, skill: &Skill) -> Result<(), String> {
    if skill.steps.is_empty() {
        return Err(format!("skill `{kind}` has no steps"));
    }
    for (i, step) in skill.steps.iter().enumerate() {
        let at = |what: &str, why: &str| {
            format!(
                "skill `{kind}`, step {} ({}): `{what}` {why}",
                i + 1,
                step.name()
            )
        };
        let positive = |what: &str, arg: &Arg<f64>| match constant(arg) {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(at(
                what,
                &format!("must be a positive length in m, not {x}"),
            )),
            _ => Ok(()),
        };
        let direction = |what: &str, arg: &Arg<[f64; 3]>| match constant(arg) {
            Some(v) if !(v.iter().all(|c| c.is_finite()) && norm(v) > 1e-9) => Err(at(
                what,
                &format!("must be a non-zero finite vector, not {v:?}"),
            )),
            _ => Ok(()),
        };
        match step {
            Primitive::Approach {
                direction: d, back, ..
            } => {
                direction("direction", d)?;
                positive("back", back)?;
            }
            Primitive::Translate { direction: d, .. } => direction("direction", d)?,
            Primitive::Depart {
                direction: d,
                distance,
            } => {
                direction("direction", d)?;
                positive("distance", distance)?;
            }
            Primitive::GuardedPlace {
                face,
                short,
                step,
                max_steps,
                ..
            } => {
                direction("face", face)?;
                positive("short", short)?;
                positive("step", step)?;
                if *max_steps == 0 {
                    return Err(at("max_steps", "must be at least 1"));
                }
            }
            Primitive::Rotate { axis, .. } => direction("axis", axis)?,
            Primitive::Through { .. }
            | Primitive::Posture { .. }
            | Primitive::Slide {}
            | Primitive::Wipe { .. } => {}
        }
    }
    Ok(())
}

/// The value an argument has without looking at a task: its constant or its default.
fn constant<T: Clone>(arg: &Arg<T>) -> Option<T> {
    match arg {
        Arg::Const(v) => Some(v.clone()),
        Arg::Param(p) => p.default.clone(),
    }
}

fn norm(v: [f64; 3]) -> f64 {
    v.iter().map(|c| c * c).sum::<f64>().sqrt()
}
