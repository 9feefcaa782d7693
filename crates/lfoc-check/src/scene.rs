//! The scene: names resolved, quantities in SI units, and the initial contacts of every object.
//!
//! Contacts come from two places. An `on S` clause puts the object's bottom (the face of its
//! shape most opposed to S's outward normal) on S: the corners of a box face, eight points of
//! a cylinder's disc, two points of a cylinder lying on its side. Fixtures are found by
//! geometry: a face of a fixture box within 1 mm of the object's extent, with overlapping
//! extents across it, touches the object at the corners of the overlap. An object whose bottom
//! is more than [`GAP_TOLERANCE`] from its support is a warning with the gap.

use std::collections::BTreeMap;

use super::problem::Problem;
use crate::checked::{
    Articulated, ArticulatedId, Fixture, FixtureId, FixtureJoint, Hand, Laterality, Object,
    ObjectId, Scene, Shape, Support, Surface, SurfaceId,
};
use crate::contact::shapes::{self, BoxShape, CylinderShape, Plane, Solid};
use crate::contact::Contact;
use lfoc_core::geometry::{pose, Pose, Quat, Unit, Vec3};
use lfoc_core::span::Span;
use lfoc_syntax::ast;

/// Gaps and penetrations up to this (m) are contact.
pub const GAP_TOLERANCE: f64 = 1e-3;

/// What a scene name denotes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entity {
    Surface(SurfaceId),
    Object(ObjectId),
    Fixture(FixtureId),
    Articulated(ArticulatedId),
}

impl Entity {
    pub fn describe(self) -> &'static str {
        match self {
            Entity::Surface(_) => "a surface",
            Entity::Object(_) => "an object",
            Entity::Fixture(_) => "a fixture",
            Entity::Articulated(_) => "an articulated fixture",
        }
    }
}

/// Something an object touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Toucher {
    Surface(SurfaceId),
    Object(ObjectId),
    Fixture(FixtureId),
}

/// One contact of an object with part of the environment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Touch {
    pub with: Toucher,
    pub contact: Contact,
}

/// The resolved scene with its name table and the initial contacts (one list per object).
pub struct Resolved {
    pub scene: Scene,
    pub names: BTreeMap<String, Entity>,
    /// The span of each object's declaration, by object id, for warnings.
    pub object_spans: Vec<Span>,
    pub contacts: Vec<Vec<Touch>>,
}

impl Resolved {
    pub fn toucher_name(&self, t: Toucher) -> &str {
        match t {
            Toucher::Surface(id) => &self.scene.surfaces[id.0].name,
            Toucher::Object(id) => &self.scene.objects[id.0].name,
            Toucher::Fixture(id) => &self.scene.fixtures[id.0].name,
        }
    }
}

/// Resolve the scene and the hand. Every problem goes to `problems`; what cannot be resolved
/// is left out (an object with a bad size is kept with its size as written, so later tasks
/// can still be checked).
pub fn resolve(
    scene: Option<&ast::Scene>,
    hand: Option<&ast::HandDecl>,
    problems: &mut Vec<Problem>,
) -> (Resolved, Hand) {
    let mut r = Resolved {
        scene: Scene::default(),
        names: BTreeMap::new(),
        object_spans: Vec::new(),
        contacts: Vec::new(),
    };
    let items: &[ast::SceneItem] = scene.map_or(&[], |s| &s.items);
    let mut first_span: BTreeMap<String, Span> = BTreeMap::new();
    // Declare every name first, so `on` may refer to an item declared later.
    for item in items {
        let name = &item.name.name;
        if let Some(first) = first_span.get(name) {
            problems.push(Problem::DuplicateName {
                name: name.clone(),
                first: *first,
                second: item.name.span,
            });
            continue;
        }
        first_span.insert(name.clone(), item.name.span);
        let entity = match &item.kind {
            ast::SceneItemKind::Surface(s) => {
                r.scene.surfaces.push(surface(name, s, problems));
                Entity::Surface(SurfaceId(r.scene.surfaces.len() - 1))
            }
            ast::SceneItemKind::Object(o) => {
                r.scene.objects.push(object(name, o, problems));
                r.object_spans.push(item.span);
                Entity::Object(ObjectId(r.scene.objects.len() - 1))
            }
            ast::SceneItemKind::Fixture(f) => {
                r.scene.fixtures.push(fixture(name, f, problems));
                Entity::Fixture(FixtureId(r.scene.fixtures.len() - 1))
            }
            ast::SceneItemKind::Drawer(d) => {
                r.scene.articulated.push(drawer(name, d, problems));
                Entity::Articulated(ArticulatedId(r.scene.articulated.len() - 1))
            }
            ast::SceneItemKind::Door(d) => {
                r.scene.articulated.push(door(name, d, problems));
                Entity::Articulated(ArticulatedId(r.scene.articulated.len() - 1))
            }
        };
        r.names.insert(name.clone(), entity);
    }
    // Resolve `on` clauses (objects and fixtures) now that every name is known.
    let mut object_index = 0;
    for item in items {
        let (on, is_object) = match &item.kind {
            ast::SceneItemKind::Object(o) => (o.on.as_ref(), true),
            ast::SceneItemKind::Fixture(f) => (f.on.as_ref(), false),
            _ => (None, false),
        };
        if is_object && first_span.get(&item.name.name) != Some(&item.name.span) {
            continue; // a duplicate, not in the scene
        }
        if let Some(on) = on {
            let support = resolve_support(&r.names, on, problems);
            if is_object {
                r.scene.objects[object_index].support = support;
            }
        }
        if is_object {
            object_index += 1;
        }
    }
    r.contacts = (0..r.scene.objects.len())
        .map(|i| initial_contacts(&r, ObjectId(i), problems))
        .collect();
    let hand = match hand {
        Some(h) => Hand {
            laterality: match h.laterality {
                ast::Laterality::Left => Laterality::Left,
                ast::Laterality::Right => Laterality::Right,
            },
            model: h.model.name.clone(),
        },
        None => {
            let assumed = Hand {
                laterality: Laterality::Right,
                model: DEFAULT_HAND.to_owned(),
            };
            problems.push(Problem::NoHand {
                assumed: format!("right {DEFAULT_HAND}"),
            });
            assumed
        }
    };
    (r, hand)
}

/// The hand assumed when a program declares none: the first hand of `stdlib/hands/`.
pub const DEFAULT_HAND: &str = "shadow_lite";

fn resolve_support(
    names: &BTreeMap<String, Entity>,
    on: &ast::Ident,
    problems: &mut Vec<Problem>,
) -> Option<Support> {
    match names.get(&on.name) {
        Some(Entity::Surface(id)) => Some(Support::Surface(*id)),
        Some(Entity::Object(id)) => Some(Support::Object(*id)),
        Some(Entity::Fixture(id)) => Some(Support::Fixture(*id)),
        Some(e) => {
            problems.push(Problem::WrongKind {
                name: on.name.clone(),
                span: on.span,
                expected: "a surface, an object or a fixture to stand on",
                found: e.describe(),
            });
            None
        }
        None => {
            problems.push(unknown(names, on, "surface"));
            None
        }
    }
}

/// An unknown-name problem with the closest declared name as a suggestion.
pub fn unknown(
    names: &BTreeMap<String, Entity>,
    id: &ast::Ident,
    expected: &'static str,
) -> Problem {
    let candidates: Vec<&str> = names.keys().map(String::as_str).collect();
    Problem::UnknownName {
        name: id.name.clone(),
        span: id.span,
        expected,
        suggestion: lfoc_syntax::suggest(&id.name, candidates.iter().copied()).map(str::to_owned),
    }
}

/// A unit direction, or a problem when it is the zero vector.
pub fn unit(
    d: &ast::Direction,
    what: &'static str,
    problems: &mut Vec<Problem>,
) -> Option<Unit<Vec3>> {
    let v = d.world();
    if v.norm() < 1e-12 {
        problems.push(Problem::ZeroDirection { what, span: d.span });
        None
    } else {
        Some(Unit::new_normalize(v))
    }
}

fn positive(q: &ast::Quantity, what: &'static str, problems: &mut Vec<Problem>) -> f64 {
    let v = q.si();
    if v <= 0.0 {
        problems.push(Problem::NotPositive {
            what,
            value: v,
            unit: if q.unit.is_some_and(ast::Unit::is_angle) {
                "rad"
            } else {
                "m"
            },
            span: q.span,
        });
    }
    v
}

fn shape(s: &ast::Shape, problems: &mut Vec<Problem>) -> Shape {
    match &s.kind {
        ast::ShapeKind::Box { size } => Shape::Box {
            size: Vec3::new(
                positive(&size[0], "a box size", problems),
                positive(&size[1], "a box size", problems),
                positive(&size[2], "a box size", problems),
            ),
        },
        ast::ShapeKind::Cylinder { radius, height } => Shape::Cylinder {
            radius: positive(radius, "a cylinder radius", problems),
            height: positive(height, "a cylinder height", problems),
        },
        ast::ShapeKind::Superquadric { semi_axes, e1, e2 } => Shape::Superquadric {
            semi_axes: Vec3::new(
                positive(&semi_axes[0], "a semi-axis", problems),
                positive(&semi_axes[1], "a semi-axis", problems),
                positive(&semi_axes[2], "a semi-axis", problems),
            ),
            e1: positive(e1, "a shape exponent", problems),
            e2: positive(e2, "a shape exponent", problems),
        },
    }
}

fn box_size(s: &ast::Shape, what: &'static str, problems: &mut Vec<Problem>) -> Vec3 {
    match shape(s, problems) {
        Shape::Box { size } => size,
        _ => {
            problems.push(Problem::ShapeNotBox { what, span: s.span });
            Vec3::new(0.01, 0.01, 0.01)
        }
    }
}

fn yawed(at: &ast::Vector, yaw: Option<&ast::Quantity>) -> Pose {
    let yaw = yaw.map_or(0.0, ast::Quantity::si);
    pose(at.si(), Quat::from_euler_angles(0.0, 0.0, yaw))
}

fn surface(name: &str, s: &ast::Surface, problems: &mut Vec<Problem>) -> Surface {
    Surface {
        name: name.to_owned(),
        normal: unit(&s.normal, "the surface normal", problems).unwrap_or(Vec3::z_axis()),
        offset: s.offset.si(),
    }
}

fn object(name: &str, o: &ast::Object, problems: &mut Vec<Problem>) -> Object {
    let upright = match &o.upright {
        Some(d) => unit(d, "the upright axis", problems).unwrap_or(Vec3::z_axis()),
        None => Vec3::z_axis(),
    };
    Object {
        name: name.to_owned(),
        shape: shape(&o.shape, problems),
        world_from_object: yawed(&o.at, o.yaw.as_ref()),
        support: None,
        upright,
    }
}

fn fixture(name: &str, f: &ast::Fixture, problems: &mut Vec<Problem>) -> Fixture {
    Fixture {
        name: name.to_owned(),
        size: box_size(&f.shape, "a fixture", problems),
        world_from_fixture: yawed(&f.at, f.yaw.as_ref()),
    }
}

fn drawer(name: &str, d: &ast::Drawer, problems: &mut Vec<Problem>) -> Articulated {
    let travel = positive(&d.travel, "the drawer's travel", problems);
    let state = d.open.as_ref().map_or(0.0, ast::Quantity::si);
    if let Some(open) = &d.open {
        if state < 0.0 || state > travel.max(0.0) {
            problems.push(Problem::StateOutOfRange {
                what: format!("the opening of `{name}`"),
                value: state,
                lower: 0.0,
                upper: travel,
                unit: "m",
                span: open.span,
            });
        }
    }
    Articulated {
        name: name.to_owned(),
        size: box_size(&d.shape, "a drawer", problems),
        world_from_body: yawed(&d.at, None),
        joint: FixtureJoint::Prismatic {
            axis: unit(&d.rails, "the drawer's rails", problems).unwrap_or(Vec3::x_axis()),
            travel,
        },
        state: state.clamp(0.0, travel.max(0.0)),
        handle: d.handle.si(),
    }
}

fn door(name: &str, d: &ast::Door, problems: &mut Vec<Problem>) -> Articulated {
    let (lower, upper) = (d.range_min.si(), d.range_max.si());
    if lower > upper {
        problems.push(Problem::RangeOrder {
            lower,
            upper,
            span: d.range_min.span.to(d.range_max.span),
        });
    }
    let state = d.open.as_ref().map_or(
        0.0_f64.clamp(lower.min(upper), upper.max(lower)),
        ast::Quantity::si,
    );
    if let Some(open) = &d.open {
        if state < lower || state > upper {
            problems.push(Problem::StateOutOfRange {
                what: format!("the opening of `{name}`"),
                value: state.to_degrees(),
                lower: lower.to_degrees(),
                upper: upper.to_degrees(),
                unit: "deg",
                span: open.span,
            });
        }
    }
    Articulated {
        name: name.to_owned(),
        size: box_size(&d.shape, "a door", problems),
        world_from_body: yawed(&d.at, None),
        joint: FixtureJoint::Revolute {
            axis: unit(&d.hinge_axis, "the hinge axis", problems).unwrap_or(Vec3::z_axis()),
            origin: d.hinge_at.si(),
            lower,
            upper,
        },
        state,
        handle: d.handle.si(),
    }
}

// ---------------------------------------------------------------------------------------------
// Geometry of shapes: extents along directions and contact points.

/// `max_{x ∈ shape} u · (x − centre)` for a world direction `u`: how far the shape reaches
/// along `u`. A superquadric is bounded by the box of its semi-axes (exact for `e ≤ 1`).
pub fn extent(shape: &Shape, world_from_object: &Pose, u: &Vec3) -> f64 {
    let l = world_from_object.rotation.inverse() * u;
    match *shape {
        Shape::Box { size } => (l.x.abs() * size.x + l.y.abs() * size.y + l.z.abs() * size.z) / 2.0,
        Shape::Cylinder { radius, height } => radius * l.x.hypot(l.y) + height / 2.0 * l.z.abs(),
        Shape::Superquadric { semi_axes, .. } => {
            l.x.abs() * semi_axes.x + l.y.abs() * semi_axes.y + l.z.abs() * semi_axes.z
        }
    }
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
        Shape::Superquadric { semi_axes, .. } => ring(
            c - n * extent(shape, world_from_object, n),
            axes[0],
            axes[1],
            semi_axes.x / 2.0,
            semi_axes.y / 2.0,
        ),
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

fn initial_contacts(r: &Resolved, id: ObjectId, problems: &mut Vec<Problem>) -> Vec<Touch> {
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
    for (k, f) in r.scene.fixtures.iter().enumerate() {
        if support == Some(Toucher::Fixture(FixtureId(k))) {
            continue;
        }
        out.extend(fixture_contacts(o, f, FixtureId(k)));
    }
    if out.is_empty() {
        problems.push(Problem::Unsupported {
            object: o.name.clone(),
            span,
        });
    }
    out
}

/// Contacts between an object and the faces of a fixture box that it touches (within
/// [`GAP_TOLERANCE`]), at the corners of the overlap of their extents across the face.
fn fixture_contacts(o: &Object, f: &Fixture, id: FixtureId) -> Vec<Touch> {
    let rf = f.world_from_fixture.rotation;
    let cf = f.world_from_fixture.translation.vector;
    let co = o.world_from_object.translation.vector;
    let axes = [rf * Vec3::x(), rf * Vec3::y(), rf * Vec3::z()];
    let mut out = Vec::new();
    for i in 0..3 {
        for sign in [1.0, -1.0] {
            let m = axes[i] * sign;
            let face = m.dot(&cf) + f.size[i] / 2.0;
            let bottom = m.dot(&co) - extent(&o.shape, &o.world_from_object, &m);
            if (bottom - face).abs() > GAP_TOLERANCE {
                continue;
            }
            let (t1, t2) = (axes[(i + 1) % 3], axes[(i + 2) % 3]);
            let interval = |t: &Vec3, k: usize| {
                let fo = (t.dot(&cf) - f.size[k] / 2.0, t.dot(&cf) + f.size[k] / 2.0);
                let e = extent(&o.shape, &o.world_from_object, t);
                let oo = (t.dot(&co) - e, t.dot(&co) + e);
                (fo.0.max(oo.0), fo.1.min(oo.1))
            };
            let a = interval(&t1, (i + 1) % 3);
            let b = interval(&t2, (i + 2) % 3);
            if a.1 - a.0 <= 1e-9 || b.1 - b.0 <= 1e-9 {
                continue;
            }
            for (u, w) in [(a.0, b.0), (a.0, b.1), (a.1, b.0), (a.1, b.1)] {
                out.push(Touch {
                    with: Toucher::Fixture(id),
                    contact: Contact::new(m * face + t1 * u + t2 * w, m),
                });
            }
        }
    }
    out
}
