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

    fn task(&mut self, t: &PlanTask, rest: &[PlanTask]) -> Result<FilledTask, ImportError> {
        let mut filled = FilledTask {
            kind: t.kind,
            step: t.step.clone(),
            folded: t.folded.clone(),
            hand: t.hand,
            slots: Vec::new(),
        };
        // Names first: an absent one is an error, not a hole.
        for (slot, g) in &t.given {
            let g = match g {
                Given::Name(n) if slot == "object" || slot == "surface" => {
                    Given::Name(self.require(n, &t.step)?.unwrap_or_default())
                }
                Given::Unusable(reason) => {
                    filled
                        .slots
                        .push((slot.clone(), hole(slot, &t.step, reason.clone())));
                    continue;
                }
                other => other.clone(),
            };
            filled.slots.push((slot.clone(), Filled::Given(g)));
        }
        for slot in slots(t.kind) {
            if filled.slots.iter().any(|(s, _)| s == slot) {
                continue;
            }
            let value = self.derive(t, slot, rest, &filled)?;
            filled.slots.push(((*slot).to_owned(), value));
        }
        self.advance(&filled);
        Ok(filled)
    }

    fn given<'f>(filled: &'f FilledTask, slot: &str) -> Option<&'f Given> {
        filled.slots.iter().find_map(|(s, f)| match f {
            Filled::Given(g) if s == slot => Some(g),
            _ => None,
        })
    }

    fn derive(
        &self,
        t: &PlanTask,
        slot: &str,
        rest: &[PlanTask],
        so_far: &FilledTask,
    ) -> Result<Filled, ImportError> {
        let step = &t.step;
        let (held, approach) = self.held(t.hand);
        let held_item = held.as_deref().and_then(|h| self.item(h));
        let support = held.as_ref().and_then(|h| {
            self.objects
                .get(h)
                .and_then(|(_, s)| s.clone())
                .or_else(|| self.last_support.get(h).cloned())
        });
        Ok(match (t.kind, slot) {
            (Kind::Grasp, "object") => {
                hole(slot, step, "the plan does not name the grasped object")
            }
            (Kind::Grasp, "grasp_type") => {
                let object = Self::given(so_far, "object");
                let kind = match object {
                    Some(Given::Name(n)) => self.item(n).map(|i| &i.kind),
                    _ => None,
                };
                // Without a scene, what the plan does next with the grasp tells the kind.
                let next = rest
                    .iter()
                    .find(|n| n.hand == t.hand && n.kind != Kind::Bring)
                    .map(|n| n.kind);
                Filled::Given(Given::Word(
                    match (kind, next) {
                        (Some(ItemKind::Drawer { .. }), _) | (None, Some(Kind::Slide)) => "lazy",
                        (Some(ItemKind::Door { .. }), _) | (None, Some(Kind::Rotate)) => "active",
                        _ => "passive",
                    }
                    .to_owned(),
                ))
            }
            (Kind::Grasp, "approach") => Filled::Given(Given::Direction(Vec3::x())),
            (Kind::Lift, "direction") => match (self.items, support.as_deref()) {
                (None, _) => hole(slot, step, NO_SCENE),
                (Some(_), Some(s)) => match self.item(s) {
                    Some(it) => Filled::Given(Given::Direction(it.support_normal())),
                    None => hole(slot, step, format!("the support `{s}` is not in the scene")),
                },
                (Some(_), None) => hole(
                    slot,
                    step,
                    "the scene does not say what the held object rests on (`on NAME`)",
                ),
            },
            (Kind::Lift, "distance") => Filled::Given(Given::Length(LIFT)),
            (Kind::Place, "surface") => match self
                .landing(
                    t.hand,
                    &self.plan.tasks[self.plan.tasks.len() - rest.len() - 1..],
                )
                .or_else(|| self.support_below(t.hand))
            {
                Some(s) => Filled::Given(Given::Name(self.require(&s, step)?.unwrap_or_default())),
                None => hole(
                    slot,
                    step,
                    "the plan does not say where the object is placed",
                ),
            },
            (Kind::Release, "depart") => Filled::Given(Given::Direction(-approach.normalize())),
            (Kind::Slide, _) | (Kind::Rotate, _) => self.articulated(t, slot, held_item),
            (Kind::Wipe, "surface") => match (self.items, support) {
                (Some(_), Some(s)) => Filled::Given(Given::Name(s)),
                (None, _) => hole(slot, step, NO_SCENE),
                (Some(_), None) => hole(slot, step, "the held object rests on nothing to wipe"),
            },
            (Kind::Wipe, "points") => hole(slot, step, "a wipe plan carries no path"),
            (Kind::Bring, "points") => hole(slot, step, "no path could be derived"),
            _ => hole(slot, step, "not derivable"),
        })
    }

    fn articulated(&self, t: &PlanTask, slot: &str, held: Option<&Item>) -> Filled {
        let step = &t.step;
        let Some(item) = held else {
            return hole(
                slot,
                step,
                if self.items.is_none() {
                    NO_SCENE
                } else {
                    "the held item is not a drawer or a door of the scene"
                },
            );
        };
        let now = self.opening.get(&item.name).copied().unwrap_or(0.0);
        let intent = t.intent.unwrap_or(Intent::Open);
        let adjust = || hole(slot, step, "an adjustment does not say how far");
        match (&item.kind, slot) {
            (ItemKind::Drawer { rails, .. }, "direction") => match intent {
                Intent::Open => Filled::Given(Given::Direction(*rails)),
                Intent::Close => Filled::Given(Given::Direction(-rails)),
                Intent::Adjust => adjust(),
            },
            (ItemKind::Drawer { travel, .. }, "distance") => {
                let d = match intent {
                    Intent::Open => travel - now,
                    Intent::Close => now,
                    Intent::Adjust => return adjust(),
                };
                if d > 1e-9 {
                    Filled::Given(Given::Length(d))
                } else {
                    hole(
                        slot,
                        step,
                        format!("the drawer `{}` is already there", item.name),
                    )
                }
            }
            (ItemKind::Door { hinge_axis, .. }, "axis") => match intent {
                Intent::Open => Filled::Given(Given::Direction(*hinge_axis)),
                Intent::Close => Filled::Given(Given::Direction(-hinge_axis)),
                Intent::Adjust => adjust(),
            },
            (ItemKind::Door { hinge_at, .. }, "center") => {
                Filled::Given(Given::Position(*hinge_at))
            }
            (ItemKind::Door { range, .. }, "angle") => {
                let a = match intent {
                    Intent::Open => range.1 - now,
                    Intent::Close => now - range.0,
                    Intent::Adjust => return adjust(),
                };
                if a > 1e-9 {
                    Filled::Given(Given::Angle(a))
                } else {
                    hole(
                        slot,
                        step,
                        format!("the door `{}` is already there", item.name),
                    )
                }
            }
            _ => hole(
                slot,
                step,
                format!(
                    "`{}` is not a {}",
                    item.name,
                    if t.kind == Kind::Slide {
                        "drawer"
                    } else {
                        "door"
                    }
                ),
            ),
        }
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

    fn plan_intent(t: &FilledTask) -> Option<Intent> {
        // The intent is not a slot; a closing motion is recognisable by its action name.
        if t.step.action.starts_with("close") {
            Some(Intent::Close)
        } else {
            None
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

    /// Fill a run of bring tasks with one derived path (module doc).
    fn bring_run(&mut self, run: &[PlanTask], rest: &[PlanTask]) -> Vec<FilledTask> {
        let hand = run[0].hand;
        let path = self.bring_path(hand, rest);
        let make = |t: &PlanTask, value: Filled| FilledTask {
            kind: t.kind,
            step: t.step.clone(),
            folded: t.folded.clone(),
            hand: t.hand,
            slots: {
                let mut s: Vec<(String, Filled)> = t
                    .given
                    .iter()
                    .map(|(k, g)| (k.clone(), Filled::Given(g.clone())))
                    .collect();
                s.push(("points".to_owned(), value));
                s
            },
        };
        let out: Vec<FilledTask> = match path {
            Ok(points) => share(&points, run.len())
                .into_iter()
                .zip(run)
                .map(|(ps, t)| make(t, Filled::Given(Given::Points(ps))))
                .collect(),
            Err(reason) => run
                .iter()
                .map(|t| make(t, hole("points", &t.step, reason.clone())))
                .collect(),
        };
        for t in &out {
            self.advance(t);
        }
        out
    }

    fn bring_path(&self, hand: Option<Laterality>, rest: &[PlanTask]) -> Result<Vec<Vec3>, String> {
        let items = self.items.ok_or(NO_SCENE)?;
        let (object, _) = self.held(hand);
        let object = object.ok_or("nothing is held")?;
        let obj = resolve(items, &object).ok_or(format!("`{object}` is not in the scene"))?;
        let (p0, support) = self
            .objects
            .get(&object)
            .cloned()
            .ok_or(format!("`{object}` has no position"))?;
        let target = self
            .landing(hand, rest)
            .ok_or("the plan does not say where the object goes")?;
        let landing = self.landing_pose(hand, &target).ok_or(format!(
            "`{target}` has no top face with a centre to land on (a plane has no centre)"
        ))?;
        let goal = landing + Vec3::z() * CLEARANCE;
        let mut here = obj.clone();
        here.center = p0;
        // Back out toward the robot (-x) from under anything the object would hit going
        // straight up: every item over its footprint whose underside is above the object's
        // bottom (the object may already reach past an upper board's underside once lifted).
        let overhang: Vec<&Item> = items
            .iter()
            .filter(|i| i.is_solid() && i.name != object && Some(&i.name) != support.as_ref())
            .filter(|i| i.bottom() > p0.z - obj.half.z + 1e-9 && i.overlaps_xy(&here))
            .collect();
        let mut points = Vec::new();
        let mut x = p0.x;
        if let Some(min_x) = overhang
            .iter()
            .map(|i| i.center.x - i.half.x)
            .min_by(f64::total_cmp)
        {
            x = min_x - obj.half.x - MARGIN;
            points.push(Vec3::new(x, p0.y, p0.z));
        }
        let z = p0.z.max(goal.z);
        points.push(Vec3::new(x, p0.y, z));
        points.push(Vec3::new(goal.x, goal.y, z));
        points.push(goal);
        let mut deduped: Vec<Vec3> = Vec::new();
        let mut prev = p0;
        for p in points {
            if (p - prev).norm() > 1e-9 {
                deduped.push(p);
                prev = p;
            }
        }
        if deduped.is_empty() {
            deduped.push(goal);
        }
        Ok(deduped)
    }
}

/// Share the corners of a path out over `n` tasks in order, each getting at least one point:
/// with too few corners, the longest leg is split at its midpoint until there are `n`.
fn share(points: &[Vec3], n: usize) -> Vec<Vec<Vec3>> {
    let mut pts = points.to_vec();
    while pts.len() < n {
        let (i, _) = pts
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i, (w[1] - w[0]).norm()))
            .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best });
        if pts.len() < 2 {
            pts.insert(0, pts[0]);
            continue;
        }
        let mid = (pts[i] + pts[i + 1]) / 2.0;
        pts.insert(i + 1, mid);
    }
    let m = pts.len();
    (0..n)
        .map(|k| pts[k * m / n..(k + 1) * m / n].to_vec())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_are_shared_in_order_and_short_paths_split() {
        let p = [Vec3::x(), Vec3::y(), Vec3::z()];
        assert_eq!(share(&p, 3), vec![vec![p[0]], vec![p[1]], vec![p[2]]]);
        assert_eq!(share(&p, 2), vec![vec![p[0]], vec![p[1], p[2]]]);
        let split = share(&[Vec3::zeros(), Vec3::x() * 2.0], 3);
        assert_eq!(
            split,
            vec![vec![Vec3::zeros()], vec![Vec3::x()], vec![Vec3::x() * 2.0]]
        );
    }
}
