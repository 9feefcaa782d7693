//! `import::fill`: give every required parameter of every plan task a value, from the plan
//! itself, from the scene, or as a named hole.
//!
//! The filler walks the plan with a small state: what each hand holds and with which
//! approach, where each object's centre is and what it rests on, how far each drawer or door
//! is open. Rules (docs/import.md lists them with their constants):
//! - grasp: type by what is grasped (object → passive, drawer → lazy, door → active; without
//!   a scene, by what the hand does next: a slide → lazy, a turn → active);
//!   approach +x (from the robot, which stands on the -x side).
//! - ptg11: along the normal of the object's support, [`LIFT`] far.
//! - a run of bring tasks: one path from the lifted object to [`CLEARANCE`] above its landing
//!   spot (the centre of the next place's surface, or of the support the plan's
//!   `environment_after` names): first out toward the robot from under anything that
//!   overhangs the object, then up to the landing height, then across. The path's corners are
//!   shared out over the run in order; a longer run splits the longest legs.
//! - ptg13: onto the next support the plan names; release: depart against the approach.
//! - ptg3 / ptg5: along the drawer's rails or about the door's hinge, by what remains to
//!   its open or closed end.
//!
//! Whatever this cannot decide is a hole named `<slot>_step<index>`, with the reason.

mod bring;
mod derive;

use std::collections::BTreeMap;

use super::error::{ImportError, HOLE};
use super::plan::{Given, Intent, Kind, Plan, PlanTask, State, Step};
use super::scene::{resolve, Item, ItemKind};
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;
use lfoc_syntax::ast::Laterality;

/// How far `ptg11` lifts when the plan does not say (m).
pub const LIFT: f64 = 0.05;
/// Height of the last bring point above the landing pose of the object's centre (m).
pub const CLEARANCE: f64 = 0.03;
/// Margin kept from an overhanging item when backing out from under it (m).
pub const MARGIN: f64 = 0.02;

/// A parameter after filling.
#[derive(Clone, Debug, PartialEq)]
pub enum Filled {
    Given(Given),
    Hole { name: String, reason: String },
}

#[derive(Clone, Debug, PartialEq)]
pub struct FilledTask {
    pub kind: Kind,
    pub step: Step,
    pub folded: Vec<Step>,
    pub hand: Option<Laterality>,
    pub slots: Vec<(String, Filled)>,
}

impl FilledTask {
    pub fn holes(&self) -> impl Iterator<Item = (&str, &str)> {
        self.slots.iter().filter_map(|(_, f)| match f {
            Filled::Hole { name, reason } => Some((name.as_str(), reason.as_str())),
            Filled::Given(_) => None,
        })
    }
}

/// The required slots of each kind, and the optional ones the filler supplies.
fn slots(kind: Kind) -> &'static [&'static str] {
    match kind {
        Kind::Grasp => &["object", "grasp_type", "approach"],
        Kind::Lift => &["direction", "distance"],
        Kind::Bring => &["points"],
        Kind::Place => &["surface"],
        Kind::Release => &["depart"],
        Kind::Slide => &["direction", "distance"],
        Kind::Rotate => &["axis", "center", "angle"],
        Kind::Wipe => &["surface", "points"],
    }
}

/// What the filler knows while it walks the plan.
struct Walk<'a> {
    items: Option<&'a [Item]>,
    plan: &'a Plan,
    /// Object → (centre, support).
    objects: BTreeMap<String, (Vec3, Option<String>)>,
    /// Hand → the index of its last place task in the plan.
    last_place: BTreeMap<u8, usize>,
    /// Object → the last support it rested on (a pick-up after a carry that the checker
    /// will reject still lifts away from it).
    last_support: BTreeMap<String, String>,
    /// Articulated item → how far open (m or rad).
    opening: BTreeMap<String, f64>,
    /// Hand → (held scene name, approach).
    held: BTreeMap<u8, (Option<String>, Vec3)>,
}

/// Fill the plan. Errors: a name the plan uses that the scene lacks.
pub fn fill(
    plan: &Plan,
    items: Option<&[Item]>,
) -> Result<(Vec<FilledTask>, Vec<Diagnostic>), ImportError> {
    let mut w = Walk {
        items,
        plan,
        objects: BTreeMap::new(),
        last_support: BTreeMap::new(),
        last_place: plan
            .tasks
            .iter()
            .enumerate()
            .filter(|(_, t)| t.kind == Kind::Place)
            .map(|(i, t)| (hand_key(t.hand), i))
            .collect(),
        opening: BTreeMap::new(),
        held: BTreeMap::new(),
    };
    if let Some(items) = items {
        for it in items {
            w.objects
                .insert(it.name.clone(), (it.center, it.on.clone()));
            match it.kind {
                ItemKind::Drawer { open, .. } | ItemKind::Door { open, .. } => {
                    w.opening.insert(it.name.clone(), open);
                }
                _ => {}
            }
        }
        for (object, state, _) in &plan.before {
            w.apply_state(object, state);
        }
    }
    let mut out: Vec<FilledTask> = Vec::new();
    let mut i = 0;
    while i < plan.tasks.len() {
        let t = &plan.tasks[i];
        if t.kind == Kind::Bring && t.get("points").is_none() {
            let run = plan.tasks[i..]
                .iter()
                .take_while(|b| {
                    b.kind == Kind::Bring && b.get("points").is_none() && b.hand == t.hand
                })
                .count();
            out.extend(w.bring_run(&plan.tasks[i..i + run], &plan.tasks[i + run..]));
            i += run;
        } else {
            out.push(w.task(t, &plan.tasks[i + 1..])?);
            i += 1;
        }
    }
    let warnings = out
        .iter()
        .flat_map(|t| {
            t.holes().map(|(name, reason)| {
                Diagnostic::warning(HOLE, format!("hole `{name}` left in the program: {reason}"))
                    .with_note(t.step.describe())
                    .with_help(format!(
                        "replace `hole({name})` in the program, or pass `--scene` with the \
                         geometry it needs"
                    ))
            })
        })
        .collect();
    Ok((out, warnings))
}

/// An ordered key for a hand (`Laterality` is not `Ord`): unnamed, left, right.
fn hand_key(hand: Option<Laterality>) -> u8 {
    match hand {
        None => 0,
        Some(Laterality::Left) => 1,
        Some(Laterality::Right) => 2,
    }
}

fn hole(slot: &str, step: &Step, reason: impl Into<String>) -> Filled {
    let label = match slot {
        "points" => "via",
        s => s,
    };
    Filled::Hole {
        name: format!("{label}_step{}", step.index),
        reason: reason.into(),
    }
}

const NO_SCENE: &str = "the plan has no geometry and no `--scene` was given";

impl<'a> Walk<'a> {
    fn item(&self, name: &str) -> Option<&'a Item> {
        resolve(self.items?, name)
    }

    fn apply_state(&mut self, object: &str, state: &State) {
        let Some(item) = self.item(object) else {
            return;
        };
        let name = item.name.clone();
        match (state, &item.kind) {
            (State::Closed, ItemKind::Drawer { .. }) => {
                self.opening.insert(name, 0.0);
            }
            (State::Open, ItemKind::Drawer { travel, .. }) => {
                self.opening.insert(name, *travel);
            }
            (State::Closed, ItemKind::Door { range, .. }) => {
                self.opening.insert(name, range.0);
            }
            (State::Open, ItemKind::Door { range, .. }) => {
                self.opening.insert(name, range.1);
            }
            (State::On(s) | State::Inside(s), ItemKind::Object) => {
                if let Some(support) = self.item(s) {
                    let support = support.name.clone();
                    if let Some(entry) = self.objects.get_mut(&name) {
                        entry.1 = Some(support);
                    }
                }
            }
            _ => {}
        }
    }

    /// The scene name for a plan name, or the error that it is absent.
    fn require(&self, name: &str, step: &Step) -> Result<Option<String>, ImportError> {
        let Some(items) = self.items else {
            return Ok(Some(name.to_owned()));
        };
        match resolve(items, name) {
            Some(it) => Ok(Some(it.name.clone())),
            None => Err(ImportError::AbsentFromScene {
                name: name.to_owned(),
                step: Box::new(step.clone()),
                scene_names: items.iter().map(|i| i.name.clone()).collect(),
            }),
        }
    }

    fn held(&self, hand: Option<Laterality>) -> (Option<String>, Vec3) {
        self.held
            .get(&hand_key(hand))
            .cloned()
            .unwrap_or((None, Vec3::x()))
    }

    /// The support the held object should land on next: the surface of the next place task
    /// (`upcoming` starts at or before it), or, when that place is the object's last one in
    /// the plan, the support the plan's final state names.
    fn landing(&self, hand: Option<Laterality>, upcoming: &[PlanTask]) -> Option<String> {
        let next = upcoming
            .iter()
            .take_while(|t| t.kind != Kind::Release && t.kind != Kind::Grasp)
            .position(|t| t.kind == Kind::Place && t.hand == hand);
        if let Some(Given::Name(s)) = next.and_then(|i| upcoming[i].get("surface")) {
            return Some(s.clone());
        }
        // `upcoming` is a tail of the plan's tasks: its first index tells where it starts.
        let start = self.plan.tasks.len() - upcoming.len();
        let after_next = start + next.map_or(0, |i| i + 1);
        let later_place = self
            .last_place
            .get(&hand_key(hand))
            .is_some_and(|&last| last >= after_next);
        if later_place {
            return None;
        }
        let (object, _) = self.held(hand);
        let object = object?;
        self.plan
            .after
            .iter()
            .rev()
            .find(|(o, _)| *o == object || self.item(o).is_some_and(|i| i.name == object))
            .and_then(|(_, s)| s.support())
            .map(str::to_owned)
    }

    /// Update the walk's state after a task.
    fn advance(&mut self, t: &FilledTask) {
        let given = |slot: &str| Self::given(t, slot).cloned();
        match t.kind {
            Kind::Grasp => {
                let object = match given("object") {
                    Some(Given::Name(n)) => Some(n),
                    _ => None,
                };
                let approach = match given("approach") {
                    Some(Given::Direction(d)) if d.norm() > 1e-9 => d.normalize(),
                    _ => Vec3::x(),
                };
                self.held.insert(hand_key(t.hand), (object, approach));
            }
            Kind::Release => {
                self.held.remove(&hand_key(t.hand));
            }
            Kind::Lift => {
                if let (Some(Given::Direction(d)), Some(Given::Length(l))) =
                    (given("direction"), given("distance"))
                {
                    self.move_held(t.hand, |p| p + d.normalize() * l, None);
                }
            }
            Kind::Place => {
                if let Some(Given::Name(s)) = given("surface") {
                    let landing = self.landing_pose(t.hand, &s);
                    self.move_held(t.hand, |p| landing.unwrap_or(p), Some(Some(s)));
                }
            }
            Kind::Slide | Kind::Rotate => {
                let (held, _) = self.held(t.hand);
                let delta = match (t.kind, given("distance"), given("angle")) {
                    (Kind::Slide, Some(Given::Length(d)), _) => Some(d),
                    (Kind::Rotate, _, Some(Given::Angle(a))) => Some(a),
                    _ => None,
                };
                if let (Some(h), Some(d)) = (held, delta) {
                    let sign = match Self::plan_intent(t) {
                        Some(Intent::Close) => -1.0,
                        _ => 1.0,
                    };
                    *self.opening.entry(h).or_insert(0.0) += sign * d;
                }
            }
            Kind::Bring | Kind::Wipe => {
                if let Some(Given::Points(ps)) = given("points") {
                    if let Some(last) = ps.last().copied() {
                        self.move_held(t.hand, |_| last, None);
                    }
                }
            }
        }
    }

    fn move_held(
        &mut self,
        hand: Option<Laterality>,
        f: impl Fn(Vec3) -> Vec3,
        support: Option<Option<String>>,
    ) {
        let (Some(object), _) = self.held(hand) else {
            return;
        };
        if let Some(entry) = self.objects.get_mut(&object) {
            if let Some(s) = &entry.1 {
                self.last_support.insert(object.clone(), s.clone());
            }
            entry.0 = f(entry.0);
            // A place sets the new support; any other motion leaves the object free.
            entry.1 = support.unwrap_or_default();
        }
    }

    /// The highest scene top under the held object (an item whose footprint holds the
    /// object's centre, or a horizontal plane), for a place that names no surface (ITES).
    fn support_below(&self, hand: Option<Laterality>) -> Option<String> {
        let (object, _) = self.held(hand);
        let object = object?;
        let (p, _) = self.objects.get(&object)?;
        let obj = self.item(&object)?;
        let bottom = p.z - obj.half.z;
        self.items?
            .iter()
            .filter(|i| i.name != object)
            .filter(|i| {
                !i.is_solid()
                    || ((p.x - i.center.x).abs() <= i.half.x
                        && (p.y - i.center.y).abs() <= i.half.y)
            })
            .filter_map(|i| {
                i.top()
                    .filter(|top| *top <= bottom + 1e-6)
                    .map(|top| (top, i))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i)| i.name.clone())
    }

    /// Where the held object's centre ends when it rests on the centre of `support`'s top.
    fn landing_pose(&self, hand: Option<Laterality>, support: &str) -> Option<Vec3> {
        let (object, _) = self.held(hand);
        let object = self.item(object.as_deref()?)?;
        let s = self.item(support)?;
        let top = s.top()?;
        s.is_solid()
            .then(|| Vec3::new(s.center.x, s.center.y, top + object.half.z))
    }
}
