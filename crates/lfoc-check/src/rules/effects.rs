//! The effects of a task on the abstract state: what the hand holds, where the held object
//! is and what it touches, the joint state of a held fixture.

use super::top_now;
use crate::checked::{FixtureJoint, GraspType, Grasped, ObjectId, Value};
use crate::contact::FEASIBILITY_TOL;
use crate::scene::{extent, resting_contacts, Resolved, Toucher};
use crate::state::State;
use crate::TaskCx;
use lfoc_core::geometry::Vec3;
use lfoc_syntax::library::Effect;

pub fn apply(effect: &Effect, cx: &TaskCx<'_>, r: &Resolved, s: &mut State) {
    match effect {
        Effect::Grasp { object, grasp_type } => {
            let Some(Value::Object(g)) = cx.value(object) else {
                return;
            };
            let kind = match cx.value(grasp_type) {
                Some(Value::GraspType(k)) => *k,
                _ => GraspType::Passive,
            };
            s.held = Some((*g, kind));
            s.grasp_span = Some(cx.keyword);
        }
        Effect::Release => {
            s.held = None;
            s.grasp_span = None;
        }
        Effect::Translate {
            direction,
            distance,
        } => {
            let (Some(id), Some(d), Some(dist)) = (
                s.held_object(),
                cx.direction(direction),
                cx.length(distance),
            ) else {
                return;
            };
            move_held(s, id, d * dist);
        }
        Effect::Carry { points } => {
            let (Some(id), Some(Value::Points(ps))) = (s.held_object(), cx.value(points)) else {
                return;
            };
            if let Some(last) = ps.last() {
                let delta = last - s.poses[id.0].translation.vector;
                move_held(s, id, delta);
            }
        }
        Effect::Land { surface } => {
            let (Some(id), Some(t)) = (s.held_object(), cx.toucher(surface)) else {
                return;
            };
            if t == Toucher::Object(id) {
                return;
            }
            let top = top_now(r, s, t);
            let o = &r.scene.objects[id.0];
            let c = s.poses[id.0].translation.vector;
            let gap =
                top.normal.dot(&c) - extent(&o.shape, &s.poses[id.0], &top.normal) - top.offset;
            s.poses[id.0].translation.vector = c - top.normal * gap;
            // Resting contacts against the support as it is now.
            let mut scene = r.scene.clone();
            for (k, p) in s.poses.iter().enumerate() {
                scene.objects[k].world_from_object = *p;
            }
            let (touches, _) = resting_contacts(&scene, &o.shape, &s.poses[id.0], t);
            s.touches[id.0].extend(touches);
            s.touched(id);
        }
        Effect::Slide {
            direction,
            distance,
        } => {
            let (Some((Grasped::Handle(id), _)), Some(d), Some(dist)) =
                (s.held, cx.direction(direction), cx.length(distance))
            else {
                return;
            };
            if let FixtureJoint::Prismatic { axis, travel } = r.scene.articulated[id.0].joint {
                let to = s.articulated[id.0] + d.dot(&axis).signum() * dist;
                s.articulated[id.0] = to.clamp(0.0, travel);
            }
        }
        Effect::Turn { axis, angle } => {
            let (Some((Grasped::Handle(id), _)), Some(g), Some(by)) =
                (s.held, cx.direction(axis), cx.length(angle))
            else {
                return;
            };
            if let FixtureJoint::Revolute {
                axis: hinge,
                lower,
                upper,
                ..
            } = r.scene.articulated[id.0].joint
            {
                let to = s.articulated[id.0] + g.dot(&hinge).signum() * by;
                s.articulated[id.0] = to.clamp(lower, upper.max(lower));
            }
        }
        Effect::KeepUpright => {
            if let Some(id) = s.held_object() {
                s.set_upright(id, true);
            }
        }
    }
}

/// Move the held object by `delta` (m): contacts it slides along move with it, the others are
/// gone.
fn move_held(s: &mut State, id: ObjectId, delta: Vec3) {
    s.poses[id.0].translation.vector += delta;
    let length = delta.norm();
    if length > 0.0 {
        let d = delta / length;
        // Contacts the motion leaves are gone; so are those it would push into (an
        // infeasible motion has been reported, and the rest of the program is checked as if
        // the object had been freed from them as the author meant).
        s.touches[id.0].retain(|t| t.contact.normal.normalize().dot(&d).abs() <= FEASIBILITY_TOL);
        for t in &mut s.touches[id.0] {
            t.contact.point += delta;
        }
    }
    s.touched(id);
}
