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
use crate::contact::Contact;
use lfoc_core::geometry::{pose, Pose, Quat, Unit, Vec3};

mod geometry;
pub mod touching;
use geometry::initial_contacts;
pub use geometry::{extent, footprint, resting_contacts, top_of, top_of_body, Top};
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
