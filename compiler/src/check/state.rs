//! The abstract state the checker walks with: what the hand holds, where every object is and
//! what it touches, the joint state of every articulated fixture. Each object's contact
//! analysis (class, rotation index) is cached and recomputed only when its contacts change, so
//! checking is linear in the number of tasks.

use super::scene::{Resolved, Touch, Toucher};
use crate::checked::{FixtureJoint, GraspType, Grasped, ObjectId, WorldState};
use crate::contact::{
    prismatic_rows, revolute_rows, upright_rows, Analysis, Constraints, Contact, ContactError,
};
use crate::geometry::{Pose, Vec3};
use crate::span::Span;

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
    cache: Vec<Option<Result<(Constraints, Analysis), ContactError>>>,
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
    ) -> Result<&(Constraints, Analysis), ContactError> {
        if self.cache[id.0].is_none() {
            let contacts: Vec<Contact> = self.touches[id.0].iter().map(|t| t.contact).collect();
            let result = Constraints::from_contacts(&contacts).and_then(|c| {
                if self.upright[id.0] {
                    let up = self.poses[id.0].rotation * r.scene.objects[id.0].upright.into_inner();
                    c.with_rows(&upright_rows(&up))
                } else {
                    Ok(c)
                }
            });
            self.cache[id.0] = Some(result.map(|c| {
                let a = c.analyse();
                (c, a)
            }));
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

/// The constraint rows of an articulated fixture at a joint state, for its class.
pub fn joint_constraints(joint: &FixtureJoint, state: f64) -> Constraints {
    let rows = match *joint {
        FixtureJoint::Prismatic { axis, travel } => prismatic_rows(&axis, state, travel),
        FixtureJoint::Revolute {
            axis,
            origin,
            lower,
            upper,
        } => revolute_rows(&axis, &origin, state, lower, upper),
    };
    // The rows are built from unit vectors and validated numbers, so they are finite.
    Constraints::free().with_rows(&rows).unwrap_or_default()
}
