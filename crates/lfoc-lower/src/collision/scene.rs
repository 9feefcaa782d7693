//! The static side of the collision world, built once from `checked::Scene`: every surface,
//! object, fixture and articulated fixture as collision elements in its own body frame. Where a
//! body is at a given moment comes from the task's world state (`place`), so objects that were
//! moved by earlier tasks and drawers that were opened are where the checker says they are.
//!
//! A surface is the half-space below its plane (a table top) unless its plane is the top face of
//! a fixture (a shelf board that the program names as a surface): then the fixture is its
//! material and the surface adds no geometry of its own, which keeps one board from filling all
//! the space below it.

use crate::plan::rotation_about;
use lfoc_check::checked::{
    ArticulatedId, FixtureId, FixtureJoint, ObjectId, Scene, SurfaceId, WorldState,
};
use lfoc_core::geometry::{Pose, Translation3, Vec3};

use super::element::{Body, Element, Named, ShapeProblem};
use super::parry::signed_distance;
use super::CONTACT_TOLERANCE;

/// One scene body and its elements in its own frame.
#[derive(Clone, Debug)]
pub struct SceneBody {
    pub named: Named,
    pub elements: Vec<Element>,
}

/// The scene as collision geometry. Bodies are ordered surfaces, objects, fixtures, articulated.
#[derive(Clone, Debug)]
pub struct CollisionWorld {
    pub(crate) bodies: Vec<SceneBody>,
    scene: Scene,
}

/// Why the scene cannot be checked, found before any motion is looked at.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    #[error("scene {element}: {problem}")]
    Shape {
        element: String,
        problem: ShapeProblem,
    },
    #[error("scene {element}: its pose is not finite")]
    NonFinitePose { element: String },
    #[error(
        "in the initial scene, {a} already intersects {b} (penetration {depth:.4} m, more than \
         the {tolerance} m contact tolerance)"
    )]
    Intersecting {
        a: String,
        b: String,
        depth: f64,
        tolerance: f64,
    },
}

impl CollisionWorld {
    /// Build the collision world and check the initial scene: every shape must be buildable,
    /// and no object may start inside a fixture, an articulated fixture, another object or a
    /// surface. All problems are returned, not only the first.
    pub fn new(scene: &Scene) -> Result<CollisionWorld, Vec<SceneError>> {
        let mut errors = Vec::new();
        let mut bodies = Vec::new();
        let mut add = |named: Named, elements: Result<Vec<Element>, ShapeProblem>| match elements {
            Ok(elements) => bodies.push(SceneBody { named, elements }),
            Err(problem) => errors.push(SceneError::Shape {
                element: named.to_string(),
                problem,
            }),
        };
        for (i, s) in scene.surfaces.iter().enumerate() {
            let named = Named {
                body: Body::Surface(SurfaceId(i)),
                name: s.name.clone(),
            };
            let carried = scene.fixtures.iter().any(|f| top_face_on(f, s));
            add(
                named,
                if carried {
                    Ok(Vec::new())
                } else {
                    Element::from_surface(s).map(|e| vec![e])
                },
            );
        }
        for (i, o) in scene.objects.iter().enumerate() {
            let named = Named {
                body: Body::Object(ObjectId(i)),
                name: o.name.clone(),
            };
            add(named, Element::from_object(&o.shape).map(|e| vec![e]));
        }
        for (i, f) in scene.fixtures.iter().enumerate() {
            let named = Named {
                body: Body::Fixture(FixtureId(i)),
                name: f.name.clone(),
            };
            add(named, Element::from_box(f.size).map(|e| vec![e]));
        }
        for (i, a) in scene.articulated.iter().enumerate() {
            let named = Named {
                body: Body::Articulated(ArticulatedId(i)),
                name: a.name.clone(),
            };
            add(named, Element::from_box(a.size).map(|e| vec![e]));
        }
        let world = CollisionWorld {
            bodies,
            scene: scene.clone(),
        };
        let initial = world.initial_state();
        for b in &world.bodies {
            if !is_finite_pose(&world.place(&b.named.body, &initial)) {
                errors.push(SceneError::NonFinitePose {
                    element: b.named.to_string(),
                });
            }
        }
        if errors.is_empty() {
            errors.extend(world.initial_intersections(&initial));
        }
        if errors.is_empty() {
            Ok(world)
        } else {
            Err(errors)
        }
    }

    /// Every scene body: surfaces, objects, fixtures, articulated fixtures, in that order.
    pub fn bodies(&self) -> &[SceneBody] {
        &self.bodies
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene's own initial state: objects where the scene puts them, fixtures at their
    /// initial joint states, nothing held.
    pub fn initial_state(&self) -> WorldState {
        WorldState {
            objects: self
                .scene
                .objects
                .iter()
                .map(|o| o.world_from_object)
                .collect(),
            articulated: self.scene.articulated.iter().map(|a| a.state).collect(),
            held: None,
        }
    }

    pub fn body(&self, body: &Body) -> Option<&SceneBody> {
        self.bodies.iter().find(|b| &b.named.body == body)
    }

    /// `world_from_body` of a scene body in `state` (identity for surfaces, whose elements are
    /// placed in the world already).
    pub fn place(&self, body: &Body, state: &WorldState) -> Pose {
        match *body {
            Body::Object(ObjectId(i)) => state.objects[i],
            Body::Fixture(FixtureId(i)) => self.scene.fixtures[i].world_from_fixture,
            Body::Articulated(ArticulatedId(i)) => {
                let a = &self.scene.articulated[i];
                articulated_pose(&a.world_from_body, &a.joint, state.articulated[i])
            }
            Body::Surface(_) | Body::Link(_) => Pose::identity(),
        }
    }

    /// Signed distance (m) between two scene bodies in `state`; `+∞` when either has no
    /// geometry.
    pub fn distance(&self, a: &Body, b: &Body, state: &WorldState) -> f64 {
        let (Some(ba), Some(bb)) = (self.body(a), self.body(b)) else {
            return f64::INFINITY;
        };
        let (pa, pb) = (self.place(a, state), self.place(b, state));
        let mut best = f64::INFINITY;
        for ea in &ba.elements {
            for eb in &bb.elements {
                let (wa, wb) = (pa * ea.body_from_shape, pb * eb.body_from_shape);
                if ea.is_surface() && eb.is_surface() {
                    continue;
                }
                if let Ok(d) = signed_distance(&wa, &ea.geometry, &wb, &eb.geometry) {
                    best = best.min(d);
                }
            }
        }
        best
    }

    /// The scene bodies `body` rests on or touches in `state` (within the contact tolerance):
    /// its supports.
    pub fn touching(&self, body: &Body, state: &WorldState) -> Vec<Body> {
        self.bodies
            .iter()
            .map(|b| &b.named.body)
            .filter(|other| *other != body)
            .filter(|other| self.distance(body, other, state) <= CONTACT_TOLERANCE)
            .cloned()
            .collect()
    }

    fn initial_intersections(&self, state: &WorldState) -> Vec<SceneError> {
        let mut errors = Vec::new();
        for (i, a) in self.bodies.iter().enumerate() {
            if !matches!(a.named.body, Body::Object(_)) {
                continue;
            }
            for (j, b) in self.bodies.iter().enumerate() {
                // Object pairs once; every object against every non-object.
                if matches!(b.named.body, Body::Object(_)) && j <= i {
                    continue;
                }
                let d = self.distance(&a.named.body, &b.named.body, state);
                if d < -CONTACT_TOLERANCE {
                    errors.push(SceneError::Intersecting {
                        a: a.named.to_string(),
                        b: b.named.to_string(),
                        depth: -d,
                        tolerance: CONTACT_TOLERANCE,
                    });
                }
            }
        }
        errors
    }
}

/// True when the surface's plane is (within the contact tolerance) the outward face of the
/// fixture whose normal is the surface normal.
fn top_face_on(f: &lfoc_check::checked::Fixture, s: &lfoc_check::checked::Surface) -> bool {
    let n = s.normal.into_inner();
    let r = f.world_from_fixture.rotation;
    let c = f.world_from_fixture.translation.vector;
    (0..3).any(|k| {
        let axis = r * Vec3::ith(k, 1.0);
        [1.0, -1.0].iter().any(|sign| {
            let face = axis * *sign;
            face.dot(&n) > 1.0 - 1e-9
                && (n.dot(&c) + f.size[k] / 2.0 - s.offset).abs() <= CONTACT_TOLERANCE
        })
    })
}

/// The body pose of an articulated fixture at joint state `state`.
pub fn articulated_pose(world_from_body: &Pose, joint: &FixtureJoint, state: f64) -> Pose {
    match joint {
        FixtureJoint::Prismatic { axis, .. } => {
            Translation3::from(axis.into_inner() * state) * world_from_body
        }
        FixtureJoint::Revolute { axis, origin, .. } => {
            rotation_about(axis, origin, state) * world_from_body
        }
    }
}

fn is_finite_pose(p: &Pose) -> bool {
    p.translation.vector.iter().all(|c| c.is_finite())
        && p.rotation.coords.iter().all(|c| c.is_finite())
}
