//! The typing rules: each [`Requirement`] of a task's typing checked against the abstract
//! state, and each [`Effect`] applied to it. A broken rule is a [`Problem`] on the span of the
//! parameter it is about; the effect is applied anyway (with the numbers as written), so the
//! rest of the program is checked against the state the author meant.

use super::problem::Problem;
use super::scene::{extent, top_of_body, Resolved, Top, Toucher, GAP_TOLERANCE};
use super::state::State;
use super::TaskCx;
use crate::checked::{FixtureJoint, Grasped, ObjectId, Value};
use crate::contact::{ContactSet, ContactState};
use lfoc_core::geometry::Vec3;
use lfoc_syntax::library::Requirement;

mod effects;
mod motion;
pub use effects::apply;

/// Directions within this angle (rad) are the same axis: 1°.
const AXIS_TOLERANCE: f64 = 0.017_453_292_519_943_295;
/// A rotation centre within this distance (m) of the hinge line is on it.
const HINGE_TOLERANCE: f64 = 1e-3;
/// Joint states within this of a limit are at it.
const LIMIT_TOLERANCE: f64 = 1e-9;

impl TaskCx<'_> {
    fn direction(&self, slot: &str) -> Option<Vec3> {
        match self.value(slot) {
            Some(Value::Direction(d)) => Some(d.into_inner()),
            _ => None,
        }
    }

    fn length(&self, slot: &str) -> Option<f64> {
        match self.value(slot) {
            Some(Value::Length(x)) | Some(Value::Angle(x)) | Some(Value::Scalar(x)) => Some(*x),
            _ => None,
        }
    }

    fn toucher(&self, slot: &str) -> Option<Toucher> {
        match self.value(slot) {
            Some(Value::Surface(id)) => Some(Toucher::Surface(*id)),
            Some(Value::Fixture(id)) => Some(Toucher::Fixture(*id)),
            Some(Value::Object(Grasped::Object(id))) => Some(Toucher::Object(*id)),
            _ => None,
        }
    }
}

/// The object `held` (if any) with its contact analysis, when the analysis succeeds: the
/// prelude of every rule about the held object's contacts. A failed analysis is not judged by
/// these rules.
fn analysed<'s>(
    s: &'s mut State,
    r: &Resolved,
    held: Option<ObjectId>,
) -> Option<(ObjectId, &'s ContactSet, &'s ContactState)> {
    let id = held?;
    let (c, a) = s.analysis(r, id).ok()?;
    Some((id, c, a))
}

/// The top of a toucher with the objects where they are now.
fn top_now(r: &Resolved, s: &State, t: Toucher) -> Top {
    match t {
        Toucher::Object(id) => top_of_body(&r.scene.objects[id.0].shape, &s.poses[id.0]),
        other => super::scene::top_of(&r.scene, other),
    }
}

pub fn require(
    req: &Requirement,
    cx: &TaskCx<'_>,
    r: &Resolved,
    s: &mut State,
    out: &mut Vec<Problem>,
) {
    let held = s.held_object();
    match req {
        // Checked while resolving the parameter, where the entity is known.
        Requirement::Graspable { .. } => {}
        Requirement::FreeSide { param, target } => {
            let (Some(a), Some(Value::Object(Grasped::Object(id)))) =
                (cx.direction(param), cx.value(target))
            else {
                return;
            };
            let id = *id;
            let Ok((c, _)) = s.analysis(r, id) else {
                return;
            };
            if let Some(n) = c.violated_by(&-a).first().copied() {
                out.push(Problem::ApproachThroughSupport {
                    object: r.scene.objects[id.0].name.clone(),
                    approach: a,
                    support: s.toucher_of_normal(r, id, &n),
                    normal: n,
                    span: cx.span(param),
                });
            }
        }
        Requirement::Positive { param } => {
            if let Some(x) = cx.length(param) {
                if x <= 0.0 {
                    out.push(Problem::NotPositive {
                        what: "the distance",
                        value: x,
                        unit: "m",
                        span: cx.span(param),
                    });
                }
            }
        }
        Requirement::Feasible { param } => {
            let Some(d) = cx.direction(param) else { return };
            let Some((id, c, a)) = analysed(s, r, held) else {
                return;
            };
            let (violated, class) = (c.violated_by(&d), a.class().name());
            // What rests on the held object rides along; its contacts do not block the motion.
            let blocked = !violated.is_empty() && motion::blocking(r, s, id, &d);
            if let Some(n) = violated.first().copied().filter(|_| blocked) {
                out.push(Problem::Infeasible {
                    task: cx.name.to_owned(),
                    object: r.scene.objects[id.0].name.clone(),
                    class: class.to_owned(),
                    displacement: d,
                    support: s.toucher_of_normal(r, id, &n),
                    normal: n,
                    suggestion: n,
                    span: cx.span(param),
                });
            }
        }
        Requirement::Detaches { param } => {
            let Some(d) = cx.direction(param) else { return };
            let Some((id, c, a)) = analysed(s, r, held) else {
                return;
            };
            let keeps_all = c.is_feasible(&d) && !c.detaches(&d);
            let (class, normals) = (a.class().name().to_owned(), c.distinct_normals());
            // A motion along every contact still detaches when it passes the end of a face.
            let dist = cx.length("distance").unwrap_or(0.0);
            if keeps_all && !motion::ends_a_contact(r, s, id, d * dist) {
                out.push(Problem::DoesNotDetach {
                    task: cx.name.to_owned(),
                    object: r.scene.objects[id.0].name.clone(),
                    class,
                    displacement: d,
                    normals,
                    span: cx.span(param),
                });
            }
        }
        Requirement::Free => {
            let Some(id) = held else { return };
            if motion::free_but_for_riders(r, s, id) {
                return;
            }
            let Ok((_, a)) = s.analysis(r, id) else {
                return;
            };
            let class = a.class().name().to_owned();
            out.push(Problem::NotFree {
                task: cx.name.to_owned(),
                object: r.scene.objects[id.0].name.clone(),
                class,
                contacts: s.touching(r, id),
                span: cx.keyword,
            });
        }
        Requirement::Supported => {
            if s.doubtful {
                return;
            }
            let Some((id, c, a)) = analysed(s, r, held) else {
                return;
            };
            // An LP failure (never seen on scene contacts) is not judged here; the analysis is.
            if matches!(c.gravity_resisted(), Ok(false)) {
                let class = a.class().name().to_owned();
                out.push(Problem::WouldFall {
                    object: r.scene.objects[id.0].name.clone(),
                    class,
                    contacts: s.touching(r, id),
                    span: cx.keyword,
                });
            }
        }
        Requirement::Lands { surface, axis } => lands(cx, r, s, surface, axis.as_deref(), out),
        Requirement::Touches { surface } => {
            let (Some(id), Some(t)) = (held, cx.toucher(surface)) else {
                return;
            };
            if !s.touches[id.0].iter().any(|x| x.with == t) {
                let class = s
                    .analysis(r, id)
                    .map_or("?".to_owned(), |(_, a)| a.class().name().to_owned());
                out.push(Problem::NotTouching {
                    object: r.scene.objects[id.0].name.clone(),
                    surface: r.toucher_name(t).to_owned(),
                    class,
                    span: cx.span(surface),
                });
            }
        }
        Requirement::StaysOn { surface, points } => {
            let (Some(id), Some(t), Some(Value::Points(ps))) =
                (held, cx.toucher(surface), cx.value(points))
            else {
                return;
            };
            if !s.touches[id.0].iter().any(|x| x.with == t) {
                return; // `touches` reports it
            }
            let top = top_now(r, s, t);
            let o = &r.scene.objects[id.0];
            let rest = extent(&o.shape, &s.poses[id.0], &top.normal);
            for (index, p) in ps.iter().enumerate() {
                let off = top.normal.dot(p) - rest - top.offset;
                if off.abs() > GAP_TOLERANCE {
                    out.push(Problem::LeavesSurface {
                        object: o.name.clone(),
                        surface: r.toucher_name(t).to_owned(),
                        point: *p,
                        off,
                        index,
                        span: cx.span(points),
                    });
                    break;
                }
            }
        }
        Requirement::AlongRail {
            direction,
            distance,
        } => {
            let (Some((Grasped::Handle(id), _)), Some(d), Some(dist)) =
                (s.held, cx.direction(direction), cx.length(distance))
            else {
                return;
            };
            let fixture = &r.scene.articulated[id.0];
            let FixtureJoint::Prismatic { axis, travel } = fixture.joint else {
                return;
            };
            let along = d.dot(&axis);
            if along.abs() < AXIS_TOLERANCE.cos() {
                out.push(Problem::NotAlongRail {
                    fixture: fixture.name.clone(),
                    given: d,
                    axis: axis.into_inner(),
                    span: cx.span(direction),
                });
                return;
            }
            let from = s.articulated[id.0];
            let to = from + along.signum() * dist;
            if to < -LIMIT_TOLERANCE || to > travel + LIMIT_TOLERANCE {
                out.push(Problem::BeyondTravel {
                    fixture: fixture.name.clone(),
                    from,
                    to,
                    travel,
                    span: cx.span(distance),
                });
            }
        }
        Requirement::AboutHinge {
            axis,
            center,
            angle,
        } => {
            let (Some((Grasped::Handle(id), _)), Some(g), Some(by)) =
                (s.held, cx.direction(axis), cx.length(angle))
            else {
                return;
            };
            let fixture = &r.scene.articulated[id.0];
            let FixtureJoint::Revolute {
                axis: hinge,
                origin,
                lower,
                upper,
            } = fixture.joint
            else {
                return;
            };
            let along = g.dot(&hinge);
            if along.abs() < AXIS_TOLERANCE.cos() {
                out.push(Problem::WrongHinge {
                    fixture: fixture.name.clone(),
                    axis: g,
                    hinge: hinge.into_inner(),
                    span: cx.span(axis),
                });
                return;
            }
            if let Some(Value::Position(c)) = cx.value(center) {
                let rel = c - origin;
                let off = (rel - hinge.into_inner() * rel.dot(&hinge)).norm();
                if off > HINGE_TOLERANCE {
                    out.push(Problem::OffHinge {
                        fixture: fixture.name.clone(),
                        center: *c,
                        distance: off,
                        span: cx.span(center),
                    });
                }
            }
            let from = s.articulated[id.0];
            let to = from + along.signum() * by;
            if to < lower - LIMIT_TOLERANCE || to > upper + LIMIT_TOLERANCE {
                out.push(Problem::BeyondRange {
                    fixture: fixture.name.clone(),
                    from,
                    to,
                    lower,
                    upper,
                    span: cx.span(angle),
                });
            }
        }
        Requirement::Upright => {
            let Some(id) = held else { return };
            let up = s.poses[id.0].rotation * r.scene.objects[id.0].upright.into_inner();
            let tilt = up.angle(&Vec3::z());
            if tilt > AXIS_TOLERANCE {
                out.push(Problem::NotUpright {
                    object: r.scene.objects[id.0].name.clone(),
                    upright: up,
                    tilt,
                    span: cx.keyword,
                });
            }
        }
    }
}

fn lands(
    cx: &TaskCx<'_>,
    r: &Resolved,
    s: &mut State,
    surface: &str,
    axis: Option<&str>,
    out: &mut Vec<Problem>,
) {
    let (Some(id), Some(t)) = (s.held_object(), cx.toucher(surface)) else {
        return;
    };
    let o = &r.scene.objects[id.0];
    if t == Toucher::Object(id) {
        out.push(Problem::WrongKind {
            name: o.name.clone(),
            span: cx.span(surface),
            expected: "a surface other than the held object",
            found: "the object being placed",
        });
        return;
    }
    let top = top_now(r, s, t);
    let name = r.toucher_name(t).to_owned();
    if let Some(g) = axis.and_then(|a| cx.direction(a)) {
        if g.angle(&top.normal) > AXIS_TOLERANCE {
            out.push(Problem::LandingAxis {
                surface: name.clone(),
                given: g,
                normal: top.normal,
                span: cx.span(axis.unwrap_or(surface)),
            });
        }
    }
    let c = s.poses[id.0].translation.vector;
    let height = top.normal.dot(&c) - extent(&o.shape, &s.poses[id.0], &top.normal);
    if height < top.offset - GAP_TOLERANCE {
        out.push(Problem::LandsFromBelow {
            object: o.name.clone(),
            surface: name,
            height,
            top: top.offset,
            normal: top.normal,
            span: cx.span(surface),
        });
        return;
    }
    if let Some((world_from_top, half)) = top.bounds {
        let local = world_from_top.rotation.inverse() * (c - world_from_top.translation.vector);
        let round = matches!(t, Toucher::Object(k) if matches!(r.scene.objects[k.0].shape, crate::checked::Shape::Cylinder { .. }));
        let outside = if round {
            local.x.hypot(local.y) - half.x
        } else {
            (local.x.abs() - half.x).max(local.y.abs() - half.y)
        };
        if outside > 0.0 {
            out.push(Problem::LandsOutside {
                object: o.name.clone(),
                surface: name,
                point: c,
                distance: outside,
                span: cx.span(surface),
            });
        }
    }
}
