//! Geometry of shapes against the scene: how far a shape reaches along a direction, the top
//! face of a support, footprints, and the contacts of an object with its support and with the
//! faces of fixture boxes.

use super::{touching, Resolved, Touch, Toucher, GAP_TOLERANCE};
use crate::checked::{ObjectId, Scene, Shape, Support};
use crate::contact::shapes::{self, BoxShape, CylinderShape, Plane, Solid};
use crate::contact::Contact;
use crate::problem::Problem;
use lfoc_core::geometry::{Pose, Vec3};

/// `max_{x ∈ shape} u · (x − centre)` for a world direction `u`: how far the shape reaches
/// along `u`. Exact for every shape (a superquadric's from its surface, [`superquadric_support`]).
pub fn extent(shape: &Shape, world_from_object: &Pose, u: &Vec3) -> f64 {
    let l = world_from_object.rotation.inverse() * u;
    match *shape {
        Shape::Box { size } => (l.x.abs() * size.x + l.y.abs() * size.y + l.z.abs() * size.z) / 2.0,
        Shape::Cylinder { radius, height } => radius * l.x.hypot(l.y) + height / 2.0 * l.z.abs(),
        Shape::Superquadric { semi_axes, e1, e2 } => {
            l.dot(&superquadric_support(&semi_axes, e1, e2, &l))
        }
    }
}

/// The point of a superquadric (object frame, m) farthest along `l` (object frame).
///
/// With `p = |cos η|^e1`, `q = |sin η|^e1` (and the same for ω with `e2`) the surface is
/// `p^(2/e) + q^(2/e) = 1`, and `max A p + B q` on it is Hölder's: `‖(A, B)‖_r` with
/// `r = 2 / (2 − e)`, reached at `p ∝ A^(r−1)`, `q ∝ B^(r−1)`. Applied to ω (the x–y pair) and
/// then to η (that pair against z), this is exact, closed form, for `e < 2`; for `e ≥ 2` the
/// shape's extreme points are its vertices (`max(A, B)`).
pub fn superquadric_support(semi: &Vec3, e1: f64, e2: f64, l: &Vec3) -> Vec3 {
    fn pair(a: f64, b: f64, e: f64) -> (f64, f64, f64) {
        if a <= 0.0 && b <= 0.0 {
            return (1.0, 0.0, 0.0);
        }
        if e >= 2.0 - 1e-9 {
            return if a >= b { (1.0, 0.0, a) } else { (0.0, 1.0, b) };
        }
        let r = 2.0 / (2.0 - e);
        let norm = (a.powf(r) + b.powf(r)).powf(1.0 / r);
        let (p, q) = ((a / norm).powf(r - 1.0), (b / norm).powf(r - 1.0));
        (p, q, norm)
    }
    let (ax, by, cz) = (l.x.abs() * semi.x, l.y.abs() * semi.y, l.z.abs() * semi.z);
    let (pw, qw, k) = pair(ax, by, e2);
    let (pe, qe, _) = pair(k, cz, e1);
    Vec3::new(
        semi.x * pe * pw * l.x.signum(),
        semi.y * pe * qw * l.y.signum(),
        semi.z * qe * l.z.signum(),
    )
}

/// The top plane of what an object rests on: `(outward normal, offset)` with the plane
/// `{p : n · p = offset}`, and, for a bounded top, its centre and half extents across (m).
pub struct Top {
    pub normal: Vec3,
    pub offset: f64,
    pub bounds: Option<(Pose, Vec3)>,
}

pub fn top_of(scene: &Scene, t: Toucher) -> Top {
    match t {
        Toucher::Surface(id) => {
            let s = &scene.surfaces[id.0];
            Top {
                normal: s.normal.into_inner(),
                offset: s.offset,
                bounds: None,
            }
        }
        Toucher::Object(id) => {
            let o = &scene.objects[id.0];
            top_of_body(&o.shape, &o.world_from_object)
        }
        Toucher::Fixture(id) => {
            let f = &scene.fixtures[id.0];
            top_of_body(&Shape::Box { size: f.size }, &f.world_from_fixture)
        }
    }
}

/// The top face of a body at the given pose (its object-frame +z face).
pub fn top_of_body(shape: &Shape, world_from_body: &Pose) -> Top {
    let n = world_from_body.rotation * Vec3::z();
    let c = world_from_body.translation.vector;
    let half = match *shape {
        Shape::Box { size } => Vec3::new(size.x / 2.0, size.y / 2.0, 0.0),
        Shape::Cylinder { radius, .. } => Vec3::new(radius, radius, 0.0),
        Shape::Superquadric { semi_axes, .. } => Vec3::new(semi_axes.x, semi_axes.y, 0.0),
    };
    Top {
        normal: n,
        offset: n.dot(&c) + extent(shape, world_from_body, &n),
        bounds: Some((*world_from_body, half)),
    }
}

/// Contact points of `shape` at `pose` resting on a plane with outward normal `n`: the shape's
/// bottom as seen along `−n`.
pub fn footprint(shape: &Shape, world_from_object: &Pose, n: &Vec3) -> Vec<Vec3> {
    let c = world_from_object.translation.vector;
    let r = world_from_object.rotation;
    let axes = [r * Vec3::x(), r * Vec3::y(), r * Vec3::z()];
    match *shape {
        Shape::Box { size } => {
            let half = size / 2.0;
            let i = (0..3)
                .max_by(|&a, &b| axes[a].dot(n).abs().total_cmp(&axes[b].dot(n).abs()))
                .unwrap_or(2);
            let down = if axes[i].dot(n) > 0.0 {
                -axes[i]
            } else {
                axes[i]
            };
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let centre = c + down * half[i];
            [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)]
                .iter()
                .map(|(a, b)| centre + axes[j] * (a * half[j]) + axes[k] * (b * half[k]))
                .collect()
        }
        Shape::Cylinder { radius, height } => {
            let axis = axes[2];
            if axis.dot(n).abs() > 0.9 {
                let down = if axis.dot(n) > 0.0 { -axis } else { axis };
                ring(c + down * (height / 2.0), axes[0], axes[1], radius, radius)
            } else {
                // Lying on its side: a line contact along the axis.
                let foot = c - n * radius;
                vec![foot + axis * (height / 2.0), foot - axis * (height / 2.0)]
            }
        }
        // A superquadric is strictly convex: it touches a plane at one point.
        Shape::Superquadric { semi_axes, e1, e2 } => {
            let l = r.inverse() * (-n);
            vec![c + r * superquadric_support(&semi_axes, e1, e2, &l)]
        }
    }
}

fn ring(centre: Vec3, u: Vec3, w: Vec3, a: f64, b: f64) -> Vec<Vec3> {
    (0..8)
        .map(|k| {
            let t = k as f64 * std::f64::consts::FRAC_PI_4;
            centre + u * (a * t.cos()) + w * (b * t.sin())
        })
        .collect()
}

/// The contacts of an object resting on `support` at `pose`, and the signed gap (m) between
/// its bottom and the support's top.
pub fn resting_contacts(
    scene: &Scene,
    shape: &Shape,
    world_from_object: &Pose,
    support: Toucher,
) -> (Vec<Touch>, f64) {
    let top = top_of(scene, support);
    let c = world_from_object.translation.vector;
    let gap = top.normal.dot(&c) - extent(shape, world_from_object, &top.normal) - top.offset;
    let touch = |contact| Touch {
        with: support,
        contact,
    };
    // Where `contact::shapes` models both solids (a yawed box or an upright cylinder on a plane
    // or on the top of one), its contacts are used: the overlap of footprint and top. It judges
    // neither poses it does not model nor an object off its support's top (`NoOverlap`); there,
    // and for superquadrics, the footprint below is the contact set and the rules report the
    // misplacement with their own numbers.
    let modelled = solid_of(shape, world_from_object)
        .zip(support_of(scene, support))
        .and_then(|(solid, support)| shapes::resting_contacts(&solid, &support).ok())
        .filter(|contacts| !contacts.is_empty());
    let touches = match modelled {
        Some(contacts) => contacts.into_iter().map(touch).collect(),
        None => footprint(shape, world_from_object, &top.normal)
            .into_iter()
            .map(|p| touch(Contact::new(p, top.normal)))
            .collect(),
    };
    (touches, gap)
}

/// The yaw (rad) of a pose whose z axis is world +z, or `None` for a tilted one.
fn yaw_of(world_from_body: &Pose) -> Option<f64> {
    let r = world_from_body.rotation;
    ((r * Vec3::z()).z > 1.0 - 1e-9).then(|| {
        let x = r * Vec3::x();
        x.y.atan2(x.x)
    })
}

/// The body as a `contact::shapes` solid, when that module models it.
fn solid_of(shape: &Shape, world_from_body: &Pose) -> Option<Solid> {
    let yaw = yaw_of(world_from_body)?;
    let centre = world_from_body.translation.vector;
    match *shape {
        Shape::Box { size } => Some(Solid::Box(BoxShape { size, centre, yaw })),
        Shape::Cylinder { radius, height } => Some(Solid::Cylinder(CylinderShape {
            radius,
            height,
            centre,
        })),
        Shape::Superquadric { .. } => None,
    }
}

/// What an object rests on as a `contact::shapes` support, when that module models it.
fn support_of(scene: &Scene, t: Toucher) -> Option<shapes::Support> {
    let top = |solid| match solid {
        Solid::Box(b) => shapes::Support::BoxTop(b),
        Solid::Cylinder(c) => shapes::Support::CylinderTop(c),
    };
    match t {
        Toucher::Surface(id) => {
            let s = &scene.surfaces[id.0];
            Some(shapes::Support::Plane(Plane {
                point: s.normal.into_inner() * s.offset,
                normal: s.normal,
            }))
        }
        Toucher::Object(id) => {
            let o = &scene.objects[id.0];
            solid_of(&o.shape, &o.world_from_object).map(top)
        }
        Toucher::Fixture(id) => {
            let f = &scene.fixtures[id.0];
            solid_of(&Shape::Box { size: f.size }, &f.world_from_fixture).map(top)
        }
    }
}

pub(super) fn initial_contacts(
    r: &Resolved,
    id: ObjectId,
    problems: &mut Vec<Problem>,
) -> Vec<Touch> {
    let o = &r.scene.objects[id.0];
    let span = r.object_spans[id.0];
    let mut out = Vec::new();
    let support = o.support.map(|s| match s {
        Support::Surface(s) => Toucher::Surface(s),
        Support::Object(s) => Toucher::Object(s),
        Support::Fixture(s) => Toucher::Fixture(s),
    });
    if let Some(t) = support {
        let (touches, gap) = resting_contacts(&r.scene, &o.shape, &o.world_from_object, t);
        if gap.abs() > GAP_TOLERANCE {
            problems.push(Problem::Gap {
                object: o.name.clone(),
                support: r.toucher_name(t).to_owned(),
                gap,
                span,
            });
        }
        out.extend(touches);
    }
    // Every other body it touches, by geometry: walls given as fixtures or surfaces, the sides
    // of a hole, neighbouring objects. Interpenetration with anything but the `on` support (whose
    // gap is the warning above) is an error; a pair of objects is reported once.
    let poses: Vec<Pose> = r
        .scene
        .objects
        .iter()
        .map(|o| o.world_from_object)
        .collect();
    for t in touching::bodies(&r.scene, id) {
        if Some(t) == support {
            continue;
        }
        match touching::between(&r.scene, &poses, id, t) {
            Ok(found) => out.extend(found),
            Err(depth) => {
                let reported_by_other = matches!(t, Toucher::Object(k) if k.0 < id.0
                    || r.scene.objects[k.0].support == Some(Support::Object(id)));
                if !reported_by_other && touching::straddles(&r.scene, &poses, id, t, depth) {
                    problems.push(Problem::Interference {
                        object: o.name.clone(),
                        with: r.toucher_name(t).to_owned(),
                        depth,
                        when: "is",
                        span,
                    });
                }
            }
        }
    }
    if out.is_empty() {
        problems.push(Problem::Unsupported {
            object: o.name.clone(),
            span,
        });
    }
    out
}
