//! The state trace behind `lfoc check --explain`: after the scene and after each task, what the
//! hand holds and, for every object and articulated fixture, its translation class, rotation
//! index and contacts. Data here; the text table is [`Trace::to_text`], the JSON mirror is the
//! CLI's.

use super::scene::Resolved;
use super::state::{joint_state, State};
use crate::checked::{FixtureJoint, GraspType, Grasped, ObjectId};
use crate::contact::{ContactError, ContactState};
use lfoc_core::geometry::Pose;

#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    pub steps: Vec<Step>,
}

/// The state after one task (`task` is `None` for the initial scene).
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// 0-based index, 1-based line and keyword of the task.
    pub task: Option<(usize, usize, String)>,
    pub hand: String,
    pub bodies: Vec<Body>,
    /// The pose of every object (world), by object id.
    pub poses: Vec<Pose>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    /// `3d-a`, or `degenerate` when the contacts could not be analysed.
    pub class: String,
    /// `(m, d, c)` of the translations.
    pub translation: (usize, usize, usize),
    pub rotation: (usize, usize, usize),
    /// What it touches (`table`), semantic constraints (`upright (semantic)`), or the joint
    /// state of a fixture (`open 0.100 m`).
    pub contacts: Vec<String>,
}

impl Body {
    fn of(name: String, state: Result<ContactState, ContactError>, contacts: Vec<String>) -> Body {
        match state {
            Ok(a) => {
                let (t, rot) = (a.translation, a.rotation);
                Body {
                    name,
                    class: a.class().name().to_owned(),
                    translation: (t.m.into(), t.d.into(), t.c.into()),
                    rotation: (rot.r_m.into(), rot.r_d.into(), rot.r_c.into()),
                    contacts,
                }
            }
            Err(_) => Body {
                name,
                class: "degenerate".to_owned(),
                translation: (0, 0, 0),
                rotation: (0, 0, 0),
                contacts,
            },
        }
    }
}

impl Trace {
    pub(super) fn new(_: &Resolved) -> Trace {
        Trace { steps: Vec::new() }
    }

    pub(super) fn record(
        &mut self,
        task: Option<(usize, usize, String)>,
        r: &Resolved,
        s: &mut State,
    ) {
        let hand = match s.held {
            None => "empty".to_owned(),
            Some((g, t)) => {
                let name = match g {
                    Grasped::Object(id) => &r.scene.objects[id.0].name,
                    Grasped::Handle(id) => &r.scene.articulated[id.0].name,
                };
                let kind = match t {
                    GraspType::Passive => "passive",
                    GraspType::Active => "active",
                    GraspType::Lazy => "lazy",
                };
                format!("{name} ({kind})")
            }
        };
        let mut bodies = Vec::new();
        for k in 0..r.scene.objects.len() {
            let id = ObjectId(k);
            let mut contacts: Vec<String> = s
                .touching(r, id)
                .iter()
                .map(|n| n.trim_matches('`').to_owned())
                .collect();
            if s.upright[k] {
                contacts.push("upright (semantic)".to_owned());
            }
            if s.held_object() == Some(id) {
                contacts.insert(0, "hand".to_owned());
            }
            let name = r.scene.objects[k].name.clone();
            let body = Body::of(name, s.analysis(r, id).map(|(_, a)| *a), contacts);
            bodies.push(body);
        }
        for (k, a) in r.scene.articulated.iter().enumerate() {
            let state = s.articulated[k];
            let joint = match a.joint {
                FixtureJoint::Prismatic { .. } => format!("open {state:.3} m"),
                FixtureJoint::Revolute { .. } => format!("open {:.1} deg", state.to_degrees()),
            };
            let analysis = joint_state(&a.joint, state);
            bodies.push(Body::of(a.name.clone(), analysis, vec![joint]));
        }
        self.steps.push(Step {
            task,
            hand,
            bodies,
            poses: s.poses.clone(),
        });
    }

    /// A fixed-width table: one block per step, one row per body.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        out.push_str(&format!(
            "{:<5} {:<5} {:<8} {:<22} {:<12} {:<6} {:<10} {:<10} {}\n",
            "task", "line", "keyword", "hand", "body", "class", "trans mdc", "rot mdc", "contacts"
        ));
        for step in &self.steps {
            let (index, line, keyword) = match &step.task {
                Some((i, l, k)) => ((i + 1).to_string(), l.to_string(), k.clone()),
                None => ("-".into(), "-".into(), "scene".into()),
            };
            for (row, b) in step.bodies.iter().enumerate() {
                let (i, l, k, h) = if row == 0 {
                    (
                        index.as_str(),
                        line.as_str(),
                        keyword.as_str(),
                        step.hand.as_str(),
                    )
                } else {
                    ("", "", "", "")
                };
                let t = format!(
                    "({},{},{})",
                    b.translation.0, b.translation.1, b.translation.2
                );
                let rr = format!("({},{},{})", b.rotation.0, b.rotation.1, b.rotation.2);
                let row = format!(
                    "{:<5} {:<5} {:<8} {:<22} {:<12} {:<6} {:<10} {:<10} {}",
                    i,
                    l,
                    k,
                    h,
                    b.name,
                    b.class,
                    t,
                    rr,
                    b.contacts.join(", ")
                );
                out.push_str(row.trim_end());
                out.push('\n');
            }
            if step.bodies.is_empty() {
                out.push_str(&format!(
                    "{index:<5} {line:<5} {keyword:<8} {}\n",
                    step.hand
                ));
            }
        }
        out
    }
}
