//! The slot rules: each task's given values checked, the rest derived from the walk's state.

use super::*;

impl<'a> Walk<'a> {
    pub(super) fn task(
        &mut self,
        t: &PlanTask,
        rest: &[PlanTask],
    ) -> Result<FilledTask, ImportError> {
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

    pub(super) fn given<'f>(filled: &'f FilledTask, slot: &str) -> Option<&'f Given> {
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

    pub(super) fn plan_intent(t: &FilledTask) -> Option<Intent> {
        // The intent is not a slot; a closing motion is recognisable by its action name.
        if t.step.action.starts_with("close") {
            Some(Intent::Close)
        } else {
            None
        }
    }
}
