//! What a motion of the held object does to the contact state: its contacts are recomputed from
//! the geometry at its new pose (a contact the motion was parallel to ends where the object
//! passes the end of the face), what rests on it rides along or is left behind, and the objects
//! it leaves or reaches lose or gain their contact with it.

use crate::checked::ObjectId;
use crate::contact::FEASIBILITY_TOL;
use crate::problem::Problem;
use crate::scene::{extent, resting_contacts, touching, Resolved, Toucher};
use crate::state::State;
use crate::TaskCx;
use lfoc_core::geometry::Vec3;
use lfoc_core::span::Span;

/// A rest contact's normal has at least this upward component: 60° from vertical.
const RESTING_NORMAL_Z: f64 = 0.5;

/// The objects resting on `id` (a contact with it whose normal holds them up), not held.
pub fn riders(r: &Resolved, s: &State, id: ObjectId) -> Vec<ObjectId> {
    (0..r.scene.objects.len())
        .map(ObjectId)
        .filter(|&k| k != id && s.held_object() != Some(k))
        .filter(|&k| {
            s.touches[k.0]
                .iter()
                .any(|t| t.with == Toucher::Object(id) && t.contact.normal.z >= RESTING_NORMAL_Z)
        })
        .collect()
}

/// Can `k` follow a translation `delta` with its contacts other than those with `carrier`?
pub fn can_ride(s: &State, k: ObjectId, carrier: ObjectId, delta: &Vec3) -> bool {
    let tol = FEASIBILITY_TOL * delta.norm();
    s.touches[k.0]
        .iter()
        .filter(|t| t.with != Toucher::Object(carrier))
        .all(|t| t.contact.normal.dot(delta) >= -tol)
}

/// Does a contact other than one with a rider that can follow `d` stop the object `id`?
pub fn blocking(r: &Resolved, s: &State, id: ObjectId, d: &Vec3) -> bool {
    let riders: Vec<ObjectId> = riders(r, s, id)
        .into_iter()
        .filter(|&k| can_ride(s, k, id, d))
        .collect();
    let tol = FEASIBILITY_TOL * d.norm();
    s.touches[id.0].iter().any(|t| {
        t.contact.normal.dot(d) < -tol
            && !matches!(t.with, Toucher::Object(k) if riders.contains(&k))
    })
}

/// Does moving `id` by `delta` leave a body it touches now (the end of a face passed)?
pub fn ends_a_contact(r: &Resolved, s: &State, id: ObjectId, delta: Vec3) -> bool {
    let mut poses = s.poses.clone();
    poses[id.0].translation.vector += delta;
    let after = touching::all(&r.scene, &poses, id);
    s.touches[id.0]
        .iter()
        .any(|t| !after.iter().any(|a| a.with == t.with))
}

/// Does `id` touch nothing but what rests on it?
pub fn free_but_for_riders(r: &Resolved, s: &State, id: ObjectId) -> bool {
    let riders = riders(r, s, id);
    s.touches[id.0]
        .iter()
        .all(|t| matches!(t.with, Toucher::Object(k) if riders.contains(&k)))
}

/// The most placements a path is tested at: a motion longer than this many half object
/// lengths is tested more sparsely.
const MAX_SAMPLES: usize = 512;

/// Where a straight-line motion of `id` from its pose through the centre positions `points`
/// (m) passes through a solid (a fixture or an object) not in `skip`: `(depth m, body, centre
/// there)` at the deepest placement strictly between the start and the last point (those two
/// are the state before and after, judged on their own). Placements are half the object's
/// length along each leg apart, so consecutive ones overlap and a solid across the path cannot
/// lie between two of them. Surfaces are not tested on the way ([`touching::deepest`]).
pub fn passes_through(
    r: &Resolved,
    s: &State,
    id: ObjectId,
    points: &[Vec3],
    skip: &[Toucher],
) -> Option<(f64, Toucher, Vec3)> {
    let shape = r.scene.objects[id.0].shape;
    let mut poses = s.poses.clone();
    let mut from = poses[id.0].translation.vector;
    let mut deepest: Option<(f64, Toucher, Vec3)> = None;
    for (leg, &to) in points.iter().enumerate() {
        let d = to - from;
        let length = d.norm();
        if length > 1e-9 {
            let u = d / length;
            let reach = extent(&shape, &poses[id.0], &u) + extent(&shape, &poses[id.0], &-u);
            let step = (reach / 2.0).max(1e-3);
            let n = ((length / step).ceil() as usize).clamp(1, MAX_SAMPLES);
            let last_leg = leg + 1 == points.len();
            for k in 1..=n {
                if last_leg && k == n {
                    break;
                }
                let at = from + d * (k as f64 / n as f64);
                poses[id.0].translation.vector = at;
                if let Some((depth, t)) = touching::deepest(&r.scene, &poses, id, skip, false) {
                    if deepest.map_or(true, |(b, _, _)| depth > b) {
                        deepest = Some((depth, t, at));
                    }
                }
            }
        }
        from = to;
    }
    deepest
}

/// Move the held object along the straight legs through the centre positions `path` (m), with
/// what rides on it. Where it ends inside a body, or passes through a solid on the way, is
/// interference, unless the task was already rejected (then the motion is the author's intent,
/// and a second error would only repeat the first).
pub fn move_held(
    r: &Resolved,
    s: &mut State,
    id: ObjectId,
    path: &[Vec3],
    cx: &TaskCx<'_>,
    out: &mut Vec<Problem>,
) {
    let Some(&last) = path.last() else { return };
    let span = cx.keyword;
    let delta = last - s.poses[id.0].translation.vector;
    let skip = not_judged(r, s, id);
    let passing = if s.doubtful {
        None
    } else {
        passes_through(r, s, id, path, &skip)
    };
    let mut moved = vec![false; r.scene.objects.len()];
    translate(r, s, id, delta, &mut moved);
    if !s.doubtful {
        if let Some((depth, t)) = touching::deepest(&r.scene, &s.poses, id, &skip, true) {
            out.push(Problem::Interference {
                object: r.scene.objects[id.0].name.clone(),
                with: r.toucher_name(t).to_owned(),
                depth,
                when: "would end",
                span,
            });
        } else if let Some((depth, t, at)) = passing {
            out.push(Problem::PassesThrough {
                task: cx.name.to_owned(),
                object: r.scene.objects[id.0].name.clone(),
                with: r.toucher_name(t).to_owned(),
                depth,
                at,
                lowering: false,
                span,
            });
        }
    }
    // What rested on a moved object and could not follow it.
    for k in (0..moved.len()).map(ObjectId) {
        if moved[k.0] || s.held_object() == Some(k) {
            continue;
        }
        let lost: Vec<ObjectId> = (0..moved.len())
            .map(ObjectId)
            .filter(|&c| moved[c.0] && rested_on(s, k, c))
            .collect();
        refresh_with(r, s, k, &moved);
        if let Some(&carrier) = lost.first() {
            let falls = matches!(
                s.analysis(r, k).map(|(c, _)| c.gravity_resisted()),
                Ok(Ok(false))
            );
            if falls {
                out.push(Problem::SupportRemoved {
                    object: r.scene.objects[k.0].name.clone(),
                    support: r.scene.objects[carrier.0].name.clone(),
                    span,
                });
            }
        }
    }
}

/// The bodies a motion of `id` is not judged against: what rides on it, and what it is already
/// inside (reported where that began: the scene, or the task that put it there).
pub fn not_judged(r: &Resolved, s: &State, id: ObjectId) -> Vec<Toucher> {
    let mut skip: Vec<Toucher> = riders(r, s, id).into_iter().map(Toucher::Object).collect();
    skip.extend(
        touching::inside(&r.scene, &s.poses, id)
            .into_iter()
            .map(|(_, t)| t),
    );
    skip
}

fn rested_on(s: &State, k: ObjectId, c: ObjectId) -> bool {
    s.touches[k.0]
        .iter()
        .any(|t| t.with == Toucher::Object(c) && t.contact.normal.z >= RESTING_NORMAL_Z)
}

/// Translate `id` and, recursively, what rides on it; recompute the moved objects' contacts.
fn translate(r: &Resolved, s: &mut State, id: ObjectId, delta: Vec3, moved: &mut [bool]) {
    let riders: Vec<ObjectId> = riders(r, s, id)
        .into_iter()
        .filter(|&k| !moved[k.0] && can_ride(s, k, id, &delta))
        .collect();
    moved[id.0] = true;
    s.poses[id.0].translation.vector += delta;
    for k in riders {
        translate(r, s, k, delta, moved);
    }
    let touches = touching::all(&r.scene, &s.poses, id);
    s.touches[id.0] = touches;
    s.touched(id);
}

/// Recompute the contacts of an unmoved object `k` with the objects that moved.
fn refresh_with(r: &Resolved, s: &mut State, k: ObjectId, moved: &[bool]) {
    let before = s.touches[k.0].len();
    let had = s.touches[k.0]
        .iter()
        .any(|t| matches!(t.with, Toucher::Object(c) if moved[c.0]));
    s.touches[k.0].retain(|t| !matches!(t.with, Toucher::Object(c) if moved[c.0]));
    let mut gained = false;
    for c in (0..moved.len()).filter(|&c| moved[c]).map(ObjectId) {
        if let Ok(found) = touching::between(&r.scene, &s.poses, k, Toucher::Object(c)) {
            gained |= !found.is_empty();
            s.touches[k.0].extend(found);
        }
    }
    if had || gained || before != s.touches[k.0].len() {
        s.touched(k);
    }
}

/// The held object has landed on `support`: its contacts are the resting ones on the support
/// and whatever else it touches there (the walls of a corner, the sides of a hole, a
/// neighbour); interpenetration with anything is an error at the surface named.
pub fn landed(
    r: &Resolved,
    s: &mut State,
    id: ObjectId,
    support: Toucher,
    skip: &[Toucher],
    span: Span,
    out: &mut Vec<Problem>,
) {
    let mut scene = r.scene.clone();
    for (k, p) in s.poses.iter().enumerate() {
        scene.objects[k].world_from_object = *p;
    }
    let shape = r.scene.objects[id.0].shape;
    let (mut touches, _) = resting_contacts(&scene, &shape, &s.poses[id.0], support);
    let mut deepest: Option<(f64, Toucher)> = None;
    for t in touching::bodies(&r.scene, id) {
        if t == support {
            continue;
        }
        match touching::between(&r.scene, &s.poses, id, t) {
            Ok(found) => touches.extend(found),
            Err(_) if skip.contains(&t) => {}
            Err(depth) => {
                let deeper = deepest.map_or(true, |(d, _)| depth > d);
                if deeper && touching::straddles(&r.scene, &s.poses, id, t, depth) {
                    deepest = Some((depth, t));
                }
            }
        }
    }
    // After a rejected motion the landing is where the author meant it, not where it is.
    if let Some((depth, t)) = deepest.filter(|_| !s.doubtful) {
        out.push(Problem::Interference {
            object: r.scene.objects[id.0].name.clone(),
            with: r.toucher_name(t).to_owned(),
            depth,
            when: "would land",
            span,
        });
    }
    s.touches[id.0] = touches;
    s.touched(id);
    let mut moved = vec![false; r.scene.objects.len()];
    moved[id.0] = true;
    for k in (0..moved.len()).map(ObjectId).filter(|&k| k != id) {
        refresh_with(r, s, k, &moved);
    }
}
