//! `checked::Program`: a task program that has passed the type checker. This is the promise the
//! checker makes to every later stage (expand, retarget, import round trips):
//!
//! - every name is resolved to an index into the scene (`ObjectId`, `SurfaceId`, …);
//! - every quantity is in SI units (metres, radians) and finite; every direction is a unit vector
//!   in the world frame (the demonstration's marker frame, z up);
//! - every task's preconditions held in the abstract contact state, so the motion it asks for is
//!   feasible: expansion never needs to re-check contacts;
//! - the pose of every object and the state of every articulated fixture are known before and after
//!   every task (`Task::before`, `Task::after`), so skills can place the hand without geometry of
//!   their own.
//!
//! Spans survive only as `Task::origin`, so that later stages can map output back to the source.

use std::collections::BTreeMap;

use lfoc_core::geometry::{Pose, Unit, Vec3};
use lfoc_core::laban::LabanDirection;
use lfoc_core::span::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(pub usize);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SurfaceId(pub usize);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FixtureId(pub usize);
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ArticulatedId(pub usize);

#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    pub scene: Scene,
    pub hand: Hand,
    pub tasks: Vec<Task>,
}

/// The environment, in the world frame. Indices are the ids above.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    pub surfaces: Vec<Surface>,
    pub objects: Vec<Object>,
    pub fixtures: Vec<Fixture>,
    pub articulated: Vec<Articulated>,
}

/// An infinite support plane `{p : normal · p = offset}`; `normal` points out of the material.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub name: String,
    pub normal: Unit<Vec3>,
    pub offset: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// Full edge lengths along the object's x, y, z axes (m), centred on the object frame.
    Box { size: Vec3 },
    /// Axis along the object's z, centred on the object frame (m).
    Cylinder { radius: f64, height: f64 },
    /// Semi-axes (m) and the two shape exponents, centred on the object frame.
    Superquadric { semi_axes: Vec3, e1: f64, e2: f64 },
}

impl Shape {
    /// Half the extent along the object's z axis: the height of the centre above a support.
    pub fn half_height(&self) -> f64 {
        match *self {
            Shape::Box { size } => size.z / 2.0,
            Shape::Cylinder { height, .. } => height / 2.0,
            Shape::Superquadric { semi_axes, .. } => semi_axes.z,
        }
    }
}

/// What an object rests on in the initial scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    Surface(SurfaceId),
    /// The top face of another object (a box on a plate).
    Object(ObjectId),
    /// The top face of a fixture (a cup on a shelf board).
    Fixture(FixtureId),
}

/// A graspable object.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub name: String,
    pub shape: Shape,
    /// Initial pose of the object frame (its centre) in the world.
    pub world_from_object: Pose,
    pub support: Option<Support>,
    /// The direction that must stay up while the object is carried (semantic constraint).
    pub upright: Unit<Vec3>,
}

/// A static obstacle: a box, axis-aligned in its own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Fixture {
    pub name: String,
    pub size: Vec3,
    pub world_from_fixture: Pose,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FixtureJoint {
    /// A drawer on rails: the body moves by `state · axis`, `state ∈ [0, travel]`.
    Prismatic { axis: Unit<Vec3>, travel: f64 },
    /// A door on a hinge through `origin` (world) about `axis`, `state ∈ [lower, upper]` (rad).
    Revolute {
        axis: Unit<Vec3>,
        origin: Vec3,
        lower: f64,
        upper: f64,
    },
}

/// An articulated fixture (drawer, door) with a handle the hand grasps.
#[derive(Clone, Debug, PartialEq)]
pub struct Articulated {
    pub name: String,
    pub size: Vec3,
    /// Pose of the body at joint state 0.
    pub world_from_body: Pose,
    pub joint: FixtureJoint,
    /// Initial joint state (m or rad).
    pub state: f64,
    /// Handle position at joint state 0 (world).
    pub handle: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Laterality {
    Left,
    Right,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Hand {
    pub laterality: Laterality,
    /// Hand model name, as in `stdlib/hands/<model>.toml`.
    pub model: String,
}

/// The grasp types of the LfO grasp taxonomy (lfo_theory.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum GraspType {
    /// Enveloping power grasp.
    Passive,
    /// Fingertip precision grasp.
    Active,
    /// Hook / platform grasp.
    Lazy,
}

/// The demonstrated Labanotation of one arm: a direction symbol (`crate::laban`, one of 26 cells,
/// lfo_theory.md §3.2) per limb.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Laban {
    pub upper_arm: LabanDirection,
    pub forearm: LabanDirection,
}

/// Something the hand holds or acts on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Grasped {
    Object(ObjectId),
    /// The handle of an articulated fixture.
    Handle(ArticulatedId),
}

/// A parameter value, resolved and in SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Object(Grasped),
    Surface(SurfaceId),
    /// A static fixture used as a surface (its top face), as in `ptg13 onto shelf`.
    Fixture(FixtureId),
    /// A unit vector in the world frame.
    Direction(Unit<Vec3>),
    /// Metres.
    Length(f64),
    /// Radians.
    Angle(f64),
    Scalar(f64),
    /// A point in the world frame (m).
    Position(Vec3),
    Points(Vec<Vec3>),
    GraspType(GraspType),
    Word(String),
}

/// Where a task came from, for diagnostics of later stages and for output segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TaskOrigin {
    /// 0-based index in the program.
    pub index: usize,
    pub span: Span,
    /// 1-based line of the task keyword.
    pub line: usize,
}

/// The pose of everything that can move, at one instant of the task sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldState {
    /// One pose per scene object, indexed by `ObjectId`.
    pub objects: Vec<Pose>,
    /// One joint state per articulated fixture, indexed by `ArticulatedId`.
    pub articulated: Vec<f64>,
    /// What the hand holds, and how.
    pub held: Option<(Grasped, GraspType)>,
}

/// One task that type-checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    /// The canonical task name from the library (`ptg12` for both `ptg12` and `stg12`).
    pub kind: String,
    /// The spelling used in the source (`stg12`), kept for output and round trips.
    pub spelling: String,
    /// Parameters by signature slot name, in SI units.
    pub params: BTreeMap<String, Value>,
    /// What the task acts on: the object or handle the hand holds during it (or grasps).
    pub target: Option<Grasped>,
    /// Optional demonstrated skill parameters.
    pub laban: Option<Laban>,
    pub start: Option<Vec3>,
    pub end: Option<Vec3>,
    pub before: WorldState,
    pub after: WorldState,
    pub origin: TaskOrigin,
}
