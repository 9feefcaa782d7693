//! Contacts from the geometry of the scene as it is now: what an object at its current pose
//! touches among every surface, fixture and other object, and how deep it is inside one.
//!
//! **Two bodies.** Both are convex. For each candidate separating direction `m` (pointing from
//! the other body to the object: the face normals of either box, a cylinder's caps, the
//! direction between centres or to the nearest point of a box, a surface's normal) the
//! separation is `(m · c − h(−m)) − (m · c' + h'(m))` with `h` the exact reach of each shape
//! ([`extent`]). The largest separation decides: above [`GAP_TOLERANCE`] the two are apart,
//! within it they touch along that `m`, below it they interpenetrate by that depth. For boxes
//! turned about z and upright cylinders these directions are a complete separating-axis set,
//! so the depth is exact; for superquadrics it is a lower bound.
//!
//! **Contact points.** Where they touch along `m`, each body's extreme set along the plane
//! (a face polygon, a cylinder's side line or cap, a superquadric's single point) is
//! [`footprint`]; the contact points are the intersection of the two in that plane, each with
//! normal `m`. A cylinder's side against a wall is therefore a line contact, and a ball on a
//! table one point.

use super::geometry::{extent, footprint};
use super::{Touch, Toucher, GAP_TOLERANCE};
use crate::checked::{ObjectId, Scene, Shape};
use crate::contact::polygon::{self, Xy};
use crate::contact::Contact;
use lfoc_core::geometry::{Pose, Vec3};

/// An environment body as it is now.
#[derive(Clone, Copy)]
enum Body {
    /// `{p : n · p ≤ offset}` is material.
    HalfSpace {
        n: Vec3,
        offset: f64,
    },
    Solid {
        shape: Shape,
        pose: Pose,
    },
}

fn body(scene: &Scene, poses: &[Pose], t: Toucher) -> Body {
    match t {
        Toucher::Surface(id) => {
            let s = &scene.surfaces[id.0];
            Body::HalfSpace {
                n: s.normal.into_inner(),
                offset: s.offset,
            }
        }
        Toucher::Fixture(id) => {
            let f = &scene.fixtures[id.0];
            Body::Solid {
                shape: Shape::Box { size: f.size },
                pose: f.world_from_fixture,
            }
        }
        Toucher::Object(id) => Body::Solid {
            shape: scene.objects[id.0].shape,
            pose: poses[id.0],
        },
    }
}

/// Every body an object can touch, in a fixed order: surfaces, fixtures, other objects.
pub fn bodies(scene: &Scene, object: ObjectId) -> impl Iterator<Item = Toucher> + '_ {
    let surfaces =
        (0..scene.surfaces.len()).map(|i| Toucher::Surface(crate::checked::SurfaceId(i)));
    let fixtures =
        (0..scene.fixtures.len()).map(|i| Toucher::Fixture(crate::checked::FixtureId(i)));
    let objects = (0..scene.objects.len())
        .filter(move |&i| i != object.0)
        .map(|i| Toucher::Object(ObjectId(i)));
    surfaces.chain(fixtures).chain(objects)
}

/// How two bodies meet: apart, touching along a normal (pointing into the object), or
/// interpenetrating by a depth (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Meeting {
    Apart,
    Touch(Vec3),
    Inside(f64),
}

fn local_axes(pose: &Pose) -> [Vec3; 3] {
    let r = pose.rotation;
    [r * Vec3::x(), r * Vec3::y(), r * Vec3::z()]
}

/// Candidate separating directions for a solid `(shape, pose)` against the object, both ways.
fn faces(shape: &Shape, pose: &Pose, out: &mut Vec<Vec3>) {
    let axes = local_axes(pose);
    match shape {
        Shape::Box { .. } => {
            for a in axes {
                out.push(a);
                out.push(-a);
            }
        }
        Shape::Cylinder { .. } => {
            out.push(axes[2]);
            out.push(-axes[2]);
        }
        Shape::Superquadric { .. } => {}
    }
}

fn is_round(shape: &Shape) -> bool {
    !matches!(shape, Shape::Box { .. })
}

/// The separation (m) of the object `(shape, pose)` from `other` along `m` (unit, from the
/// other body to the object): negative when they overlap along it.
fn separation(shape: &Shape, pose: &Pose, other: &Body, m: &Vec3) -> f64 {
    let low = m.dot(&pose.translation.vector) - extent(shape, pose, &-m);
    match other {
        Body::HalfSpace { offset, .. } => low - offset,
        Body::Solid {
            shape: other_shape,
            pose: other_pose,
        } => low - (m.dot(&other_pose.translation.vector) + extent(other_shape, other_pose, m)),
    }
}

/// Candidate separating directions, each pointing from the other body to the object.
fn candidates(shape: &Shape, pose: &Pose, other: &Body) -> Vec<Vec3> {
    let (other_shape, other_pose) = match other {
        Body::HalfSpace { n, .. } => return vec![*n],
        Body::Solid { shape, pose } => (*shape, *pose),
    };
    let (c, c2) = (pose.translation.vector, other_pose.translation.vector);
    let mut m = Vec::with_capacity(16);
    faces(&other_shape, &other_pose, &mut m);
    faces(shape, pose, &mut m);
    if is_round(shape) || is_round(&other_shape) {
        let between = c - c2;
        m.push(between);
        m.push(Vec3::new(between.x, between.y, 0.0));
        // From the nearest point of a box to a round body's centre (both 3-D and across z).
        for (round_centre, box_shape, box_pose, sign) in
            [(c, other_shape, other_pose, 1.0), (c2, *shape, *pose, -1.0)]
        {
            if let Shape::Box { size } = box_shape {
                let local = box_pose
                    .inverse_transform_vector(&(round_centre - box_pose.translation.vector));
                let h = size / 2.0;
                let clamped = Vec3::new(
                    local.x.clamp(-h.x, h.x),
                    local.y.clamp(-h.y, h.y),
                    local.z.clamp(-h.z, h.z),
                );
                let d = box_pose.rotation * (local - clamped) * sign;
                m.push(d);
                m.push(Vec3::new(d.x, d.y, 0.0));
            }
        }
    }
    m.into_iter()
        .filter(|v| v.norm() > 1e-12)
        .map(|v| v.normalize())
        .collect()
}

/// The radius of a sphere about the shape's centre that holds it (m): a superquadric lies in
/// the box of its semi-axes for every exponent.
fn radius(shape: &Shape) -> f64 {
    match *shape {
        Shape::Box { size } => size.norm() / 2.0,
        Shape::Cylinder { radius, height } => radius.hypot(height / 2.0),
        Shape::Superquadric { semi_axes, .. } => semi_axes.norm(),
    }
}

/// How the object `(shape, pose)` meets `other`: the candidate direction of largest
/// separation decides.
fn meet(shape: &Shape, pose: &Pose, other: &Body) -> Meeting {
    // Broad phase: bodies whose bounding spheres (a half-space: its plane) are more than the
    // tolerance apart cannot touch, and most pairs of a scene are such.
    let c = pose.translation.vector;
    let apart = match other {
        Body::HalfSpace { n, offset } => n.dot(&c) - offset - radius(shape),
        Body::Solid {
            shape: other_shape,
            pose: other_pose,
        } => (c - other_pose.translation.vector).norm() - radius(shape) - radius(other_shape),
    };
    if apart > GAP_TOLERANCE {
        return Meeting::Apart;
    }
    let mut best: Option<(f64, Vec3)> = None;
    for m in candidates(shape, pose, other) {
        let s = separation(shape, pose, other, &m);
        match best {
            Some((b, _)) if s <= b + 1e-12 => {}
            _ => best = Some((s, m)),
        }
    }
    match best {
        None => Meeting::Apart,
        Some((s, _)) if s > GAP_TOLERANCE => Meeting::Apart,
        Some((s, m)) if s >= -GAP_TOLERANCE => Meeting::Touch(m),
        Some((s, _)) => Meeting::Inside(-s),
    }
}

/// The points of a shape lowest along `m` (m unit, world): a box's face, edge or vertex, a
/// cylinder's cap or side line, a superquadric's single point.
fn lowest(shape: &Shape, pose: &Pose, m: &Vec3) -> Vec<Vec3> {
    match *shape {
        Shape::Box { size } => {
            let h = size / 2.0;
            let mut corners = Vec::with_capacity(8);
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        corners.push(
                            pose * lfoc_core::geometry::Point3::new(sx * h.x, sy * h.y, sz * h.z),
                        );
                    }
                }
            }
            let low = corners
                .iter()
                .map(|p| m.dot(&p.coords))
                .fold(f64::INFINITY, f64::min);
            corners
                .into_iter()
                .map(|p| p.coords)
                .filter(|p| m.dot(p) <= low + 1e-7)
                .collect()
        }
        _ => footprint(shape, pose, m),
    }
}

/// An orthonormal pair across `m`.
fn across(m: &Vec3) -> (Vec3, Vec3) {
    let a = if m.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = m.cross(&a).normalize();
    (u, m.cross(&u))
}

/// A convex point set in plane coordinates, counter-clockwise when it is a polygon.
fn planar(points: &[Vec3], u: &Vec3, w: &Vec3) -> Vec<Xy> {
    let mut xy: Vec<Xy> = points.iter().map(|p| Xy::new(p.dot(u), p.dot(w))).collect();
    if xy.len() >= 3 {
        let (cx, cy) = (
            xy.iter().map(|p| p.x).sum::<f64>() / xy.len() as f64,
            xy.iter().map(|p| p.y).sum::<f64>() / xy.len() as f64,
        );
        xy.sort_by(|a, b| {
            (a.y - cy)
                .atan2(a.x - cx)
                .total_cmp(&(b.y - cy).atan2(b.x - cx))
        });
    }
    xy
}

/// The intersection of two convex planar sets (points, segments, polygons).
fn intersect(a: Vec<Xy>, b: Vec<Xy>) -> Vec<Xy> {
    let (a, b) = if a.len() >= b.len() { (b, a) } else { (a, b) };
    if b.len() >= 3 {
        return polygon::clip(&a, &b);
    }
    // Both at most segments: a point on the other, or the overlap of two collinear segments.
    let on_segment = |p: &Xy, s: &[Xy]| -> bool {
        match s {
            [q] => (p.x - q.x).hypot(p.y - q.y) <= GAP_TOLERANCE,
            [q, r] => {
                let (dx, dy) = (r.x - q.x, r.y - q.y);
                let len2 = dx * dx + dy * dy;
                let t = ((p.x - q.x) * dx + (p.y - q.y) * dy) / len2.max(1e-18);
                let (nx, ny) = (q.x + t * dx, q.y + t * dy);
                (-1e-9..=1.0 + 1e-9).contains(&t) && (p.x - nx).hypot(p.y - ny) <= GAP_TOLERANCE
            }
            _ => false,
        }
    };
    let mut out: Vec<Xy> = a.iter().filter(|p| on_segment(p, &b)).copied().collect();
    out.extend(b.iter().filter(|p| on_segment(p, &a)).copied());
    if out.is_empty() && a.len() == 2 && b.len() == 2 {
        // Crossing segments: their intersection point.
        let (p, r) = (a[0], Xy::new(a[1].x - a[0].x, a[1].y - a[0].y));
        let (q, s) = (b[0], Xy::new(b[1].x - b[0].x, b[1].y - b[0].y));
        let den = r.x * s.y - r.y * s.x;
        if den.abs() > 1e-18 {
            let t = ((q.x - p.x) * s.y - (q.y - p.y) * s.x) / den;
            let v = ((q.x - p.x) * r.y - (q.y - p.y) * r.x) / den;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&v) {
                out.push(Xy::new(p.x + t * r.x, p.y + t * r.y));
            }
        }
    }
    out
}

/// The contacts of the object `id` at `poses[id]` with the body `t`, or the depth of
/// interpenetration.
pub fn between(scene: &Scene, poses: &[Pose], id: ObjectId, t: Toucher) -> Result<Vec<Touch>, f64> {
    let shape = scene.objects[id.0].shape;
    let pose = poses[id.0];
    let other = body(scene, poses, t);
    let m = match meet(&shape, &pose, &other) {
        Meeting::Apart => return Ok(Vec::new()),
        Meeting::Inside(depth) => return Err(depth),
        Meeting::Touch(m) => m,
    };
    let mine = lowest(&shape, &pose, &m);
    let level = mine.first().map_or(0.0, |p| p.dot(&m));
    let (u, w) = across(&m);
    let points = match other {
        Body::HalfSpace { .. } => planar(&mine, &u, &w),
        Body::Solid { shape, pose } => {
            let theirs = lowest(&shape, &pose, &-m);
            intersect(planar(&mine, &u, &w), planar(&theirs, &u, &w))
        }
    };
    Ok(points
        .into_iter()
        .map(|p| Touch {
            with: t,
            contact: Contact::new(m * level + u * p.x + w * p.y, m),
        })
        .collect())
}

/// Every contact of object `id` at its pose in `poses` (bodies in [`bodies`] order); a body it
/// is inside gives none (interference is judged by [`inside`] and [`deepest`]).
pub fn all(scene: &Scene, poses: &[Pose], id: ObjectId) -> Vec<Touch> {
    bodies(scene, id)
        .filter_map(|t| between(scene, poses, id, t).ok())
        .flatten()
        .collect()
}

/// The bodies object `id` at `poses[id]` interpenetrates (a surface only when it crosses it,
/// [`straddles`]), each with the depth (m), in [`bodies`] order.
pub fn inside(scene: &Scene, poses: &[Pose], id: ObjectId) -> Vec<(f64, Toucher)> {
    let shape = scene.objects[id.0].shape;
    let pose = poses[id.0];
    bodies(scene, id)
        .filter_map(|t| match meet(&shape, &pose, &body(scene, poses, t)) {
            Meeting::Inside(depth) if straddles(scene, poses, id, t, depth) => Some((depth, t)),
            _ => None,
        })
        .collect()
}

/// The deepest interpenetration `(depth m, body)` of object `id` at `poses[id]` with a body not
/// in `skip`; with `surfaces` false only solids (fixtures, objects) count. The test along a
/// path leaves surfaces out: a surface is an infinite plane standing in for a bounded top (a
/// table, a shelf), so crossing it on the way is no evidence of passing through material,
/// while a solid is exact.
pub fn deepest(
    scene: &Scene,
    poses: &[Pose],
    id: ObjectId,
    skip: &[Toucher],
    surfaces: bool,
) -> Option<(f64, Toucher)> {
    let shape = scene.objects[id.0].shape;
    let pose = poses[id.0];
    let mut deepest: Option<(f64, Toucher)> = None;
    for t in bodies(scene, id) {
        if skip.contains(&t) || (!surfaces && matches!(t, Toucher::Surface(_))) {
            continue;
        }
        if let Meeting::Inside(depth) = meet(&shape, &pose, &body(scene, poses, t)) {
            if deepest.map_or(true, |(d, _)| depth > d) && straddles(scene, poses, id, t, depth) {
                deepest = Some((depth, t));
            }
        }
    }
    deepest
}

/// An object wholly on the material side of a surface (a shelf-top plane above a cup on the
/// table) is elsewhere, not inside it: a surface is an infinite plane, and only an object that
/// crosses it interferes with it.
pub fn straddles(scene: &Scene, poses: &[Pose], id: ObjectId, t: Toucher, depth: f64) -> bool {
    match t {
        Toucher::Surface(s) => {
            let n = scene.surfaces[s.0].normal.into_inner();
            let shape = &scene.objects[id.0].shape;
            depth < extent(shape, &poses[id.0], &n) + extent(shape, &poses[id.0], &-n)
        }
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::super::geometry::superquadric_support;
    use super::*;
    use lfoc_core::geometry::{pose, Quat};

    #[test]
    fn a_sphere_reaches_its_radius_along_a_diagonal() {
        let semi = Vec3::new(0.03, 0.03, 0.03);
        let d = Vec3::new(1.0, 1.0, 0.0).normalize();
        let p = superquadric_support(&semi, 1.0, 1.0, &d);
        assert!((p.dot(&d) - 0.03).abs() < 1e-12, "{p}");
        // A rounded block (exponents 0.5) reaches its semi-axis along its own axes.
        let q = superquadric_support(&Vec3::new(0.05, 0.04, 0.02), 0.5, 0.5, &-Vec3::z());
        assert!((q - Vec3::new(0.0, 0.0, -0.02)).norm() < 1e-12, "{q}");
    }

    #[test]
    fn a_can_touches_a_wall_on_a_line_and_a_box_inside_it_interferes() {
        let can = Shape::Cylinder {
            radius: 0.03,
            height: 0.1,
        };
        let wall = Body::Solid {
            shape: Shape::Box {
                size: Vec3::new(0.02, 0.6, 0.3),
            },
            pose: pose(Vec3::new(0.04, 0.0, 0.15), Quat::identity()),
        };
        let at = pose(Vec3::new(0.0, 0.0, 0.05), Quat::identity());
        assert_eq!(meet(&can, &at, &wall), Meeting::Touch(-Vec3::x()));
        let inside = pose(Vec3::new(0.015, 0.0, 0.05), Quat::identity());
        match meet(&can, &inside, &wall) {
            Meeting::Inside(depth) => assert!((depth - 0.015).abs() < 1e-12),
            other => panic!("{other:?}"),
        }
    }
}
