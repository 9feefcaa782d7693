//! The abstract state the checker walks with: what the hand holds, where every object is and
//! what it touches, the joint state of every articulated fixture. Each object's contact
//! analysis (class, rotation index) is cached and recomputed only when its contacts change, so
//! checking is linear in the number of tasks.

use super::scene::{Resolved, Touch, Toucher};
use crate::checked::{FixtureJoint, GraspType, Grasped, ObjectId, WorldState};
use crate::contact::{
    contact_state, Contact, ContactError, ContactSet, ContactState, SemanticConstraint,
};
use lfoc_core::geometry::{Pose, Vec3};
use lfoc_core::span::Span;

#[derive(Clone, Debug)]
pub struct State {
    pub held: Option<(Grasped, GraspType)>,
    /// The keyword span of the grasp that took what is held.
    pub grasp_span: Option<Span>,
    pub poses: Vec<Pose>,
    pub touches: Vec<Vec<Touch>>,
    /// Objects under the keep-upright semantic constraint during the current task.
    pub upright: Vec<bool>,
    pub articulated: Vec<f64>,
    /// A task since the grasp was rejected: the release is not judged again.
    pub doubtful: bool,
    cache: Vec<Option<Result<(ContactSet, ContactState), ContactError>>>,
}

impl State {
    pub fn initial(r: &Resolved) -> State {
        let n = r.scene.objects.len();
        State {
            held: None,
            grasp_span: None,
            poses: r
                .scene
                .objects
                .iter()
                .map(|o| o.world_from_object)
                .collect(),
            touches: r.contacts.clone(),
            upright: vec![false; n],
            articulated: r.scene.articulated.iter().map(|a| a.state).collect(),
            doubtful: false,
            cache: vec![None; n],
        }
    }

    pub fn world(&self) -> WorldState {
        WorldState {
            objects: self.poses.clone(),
            articulated: self.articulated.clone(),
            held: self.held,
        }
    }

    pub fn held_object(&self) -> Option<ObjectId> {
        match self.held {
            Some((Grasped::Object(id), _)) => Some(id),
            _ => None,
        }
    }

    /// Mark an object's contacts (or semantic constraints) as changed.
    pub fn touched(&mut self, id: ObjectId) {
        self.cache[id.0] = None;
    }

    pub fn set_upright(&mut self, id: ObjectId, on: bool) {
        if self.upright[id.0] != on {
            self.upright[id.0] = on;
            self.touched(id);
        }
    }

    /// The constraints and analysis of an object in this state (physical contacts plus the
    /// semantic ones in force).
    pub fn analysis(
        &mut self,
        r: &Resolved,
        id: ObjectId,
    ) -> Result<&(ContactSet, ContactState), ContactError> {
        if self.cache[id.0].is_none() {
            let contacts: Vec<Contact> = self.touches[id.0].iter().map(|t| t.contact).collect();
            let semantic = if self.upright[id.0] {
                let up = self.poses[id.0].rotation * r.scene.objects[id.0].upright;
                vec![SemanticConstraint::KeepUpright { up }]
            } else {
                Vec::new()
            };
            let result = ContactSet::with_semantic(&contacts, &semantic)
                .and_then(|set| contact_state(&set).map(|state| (set, state)));
            self.cache[id.0] = Some(result);
        }
        match self.cache[id.0].as_ref().expect("filled above") {
            Ok(pair) => Ok(pair),
            Err(e) => Err(e.clone()),
        }
    }

    /// The names of what an object touches, sorted and without repeats.
    pub fn touching(&self, r: &Resolved, id: ObjectId) -> Vec<String> {
        let mut with: Vec<Toucher> = self.touches[id.0].iter().map(|t| t.with).collect();
        with.sort();
        with.dedup();
        with.into_iter()
            .map(|t| format!("`{}`", r.toucher_name(t)))
            .collect()
    }

    /// What the contact with normal `n` (unit) touches, for messages.
    pub fn toucher_of_normal(&self, r: &Resolved, id: ObjectId, n: &Vec3) -> String {
        self.touches[id.0]
            .iter()
            .find(|t| t.contact.normal.normalize().dot(n) > 1.0 - 1e-6)
            .map_or_else(
                || "its support".to_owned(),
                |t| r.toucher_name(t.with).to_owned(),
            )
    }
}

/// The contact state of an articulated fixture's moving body at a joint state: its joint as
/// a semantic constraint (the checker knows the joint, not the rails or the pin).
pub fn joint_state(joint: &FixtureJoint, state: f64) -> Result<ContactState, ContactError> {
    let constraint = match *joint {
        FixtureJoint::Prismatic { axis, travel } => SemanticConstraint::Prismatic {
            axis,
            position: state,
            travel,
        },
        FixtureJoint::Revolute {
            axis,
            origin,
            lower,
            upper,
        } => SemanticConstraint::Revolute {
            axis,
            origin,
            angle: state,
            lower,
            upper,
        },
    };
    contact_state(&ContactSet::with_semantic(&[], &[constraint])?)
}
