//! The effects of a task on the abstract state: what the hand holds, where the held object
//! is and what it touches, the joint state of a held fixture.

use super::motion;
use super::top_now;
use crate::checked::{FixtureJoint, GraspType, Grasped, Value};
use crate::problem::Problem;
use crate::scene::{extent, Resolved, Toucher};
use crate::state::State;
use crate::TaskCx;
use lfoc_syntax::library::Effect;

pub fn apply(
    effect: &Effect,
    cx: &TaskCx<'_>,
    r: &Resolved,
    s: &mut State,
    out: &mut Vec<Problem>,
) {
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
            s.doubtful = false;
        }
        Effect::Release => {
            s.held = None;
            s.grasp_span = None;
            s.doubtful = false;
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
            let to = s.poses[id.0].translation.vector + d * dist;
            motion::move_held(r, s, id, &[to], cx, out);
        }
        Effect::Carry { points } => {
            let (Some(id), Some(Value::Points(ps))) = (s.held_object(), cx.value(points)) else {
                return;
            };
            motion::move_held(r, s, id, ps, cx, out);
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
            let to = c - top.normal * gap;
            let skip = motion::not_judged(r, s, id);
            let passing = if s.doubtful {
                None
            } else {
                motion::passes_through(r, s, id, &[to], &skip)
            };
            s.poses[id.0].translation.vector = to;
            let reported = out.len();
            motion::landed(r, s, id, t, &skip, cx.span(surface), out);
            if let Some((depth, with, at)) = passing.filter(|_| out.len() == reported) {
                out.push(Problem::PassesThrough {
                    task: cx.name.to_owned(),
                    object: o.name.clone(),
                    with: r.toucher_name(with).to_owned(),
                    depth,
                    at,
                    lowering: true,
                    span: cx.span(surface),
                });
            }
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
