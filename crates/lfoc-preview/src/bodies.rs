//! The drawable bodies and where they are at every trajectory point, computed with the collision
//! model the check uses: the robot's links and hand are the `RobotModel`'s elements on its chain
//! frames (`RobotModel::frames`, the chain's own forward kinematics), the scene's bodies are the
//! `CollisionWorld`'s, placed at the state of the interval the point belongs to
//! (`Timeline::interval_at`), and a held body rides on the hand as the check attaches it
//! (`world_from_base · frame_dof · last_from_tool · tool_from_object`).
//!
//! Bodies that move together share one *track* (one pose per point): every link on a chain
//! frame rides that frame's track, so a frame's poses are stored once however many links it
//! carries. A track that never moves stores one pose.

use lfoc_check::checked::{ArticulatedId, ObjectId, Shape as ObjectShape};
use lfoc_core::geometry::{Matrix3, Pose, Quat, Vec3};
use lfoc_lower::collision::{Body, CollisionWorld, Extent, Named, RobotModel, Timeline};
use lfoc_lower::trajectory::Knot;
use nalgebra::Rotation3;

/// A primitive of a drawable body, in its track's frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full side lengths (m).
    Box {
        size: Vec3,
    },
    /// Axis along z; full length (m).
    Cylinder {
        radius: f64,
        length: f64,
    },
    /// The segment `z ∈ [-length/2, length/2]` swept by a sphere of `radius` (m).
    Capsule {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    /// Semi-axes (m) and exponents, as the scene gives them.
    Superquadric {
        semi_axes: Vec3,
        e1: f64,
        e2: f64,
    },
}

/// One shape placed in its body's track frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Placed {
    pub track_from_shape: Pose,
    pub shape: Shape,
}

/// Something the page draws: a link, the hand, or a scene body.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawable {
    pub named: Named,
    /// Index into the tracks.
    pub track: usize,
    pub shapes: Vec<Placed>,
}

/// The world pose of a frame at every point.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub name: String,
    pub poses: Vec<Pose>,
}

/// Every drawable body and every track, and the tool frame's track.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawing {
    pub bodies: Vec<Drawable>,
    pub tracks: Vec<Track>,
    /// Index of the tool frame's track (it carries no body; the page draws its path).
    pub tool: usize,
}

/// Thickness (m) of the slab that stands for a support surface below its plane.
pub const SURFACE_THICKNESS: f64 = 0.02;
/// How far (m) a drawn surface reaches beyond everything that happens on it.
pub const SURFACE_MARGIN: f64 = 0.15;

/// The bodies of `robot` and `world` and their poses at every knot (arm positions first in each
/// knot, as the trajectory gives them).
pub fn drawing(
    robot: &RobotModel,
    world: &CollisionWorld,
    timeline: &Timeline,
    knots: &[Knot],
) -> Drawing {
    let dof = robot.dof();
    let frames: Vec<Vec<Pose>> = knots
        .iter()
        .map(|k| {
            robot
                .frames(&k.positions[..dof])
                .into_iter()
                .map(|f| robot.world_from_base * f)
                .collect()
        })
        .collect();
    let mut tracks: Vec<Track> = Vec::new();
    let mut bodies = Vec::new();
    // The robot: one track per chain frame that carries an element.
    let mut frame_track: Vec<Option<usize>> = vec![None; dof + 1];
    for (b, name) in robot.bodies.iter().enumerate() {
        let elements: Vec<_> = robot.elements.iter().filter(|e| e.body == b).collect();
        let Some(frame) = elements.first().map(|e| e.frame) else {
            continue; // a link without collision geometry draws nothing
        };
        let track = *frame_track[frame].get_or_insert_with(|| {
            tracks.push(Track {
                name: format!("chain frame {frame} ({name})"),
                poses: frames.iter().map(|f| f[frame]).collect(),
            });
            tracks.len() - 1
        });
        let shapes = elements
            .iter()
            .filter_map(|e| {
                robot_shape(&e.element.extent).map(|shape| Placed {
                    track_from_shape: e.frame_from_shape,
                    shape,
                })
            })
            .collect();
        let named = Named {
            body: Body::Link(name.clone()),
            name: name.clone(),
        };
        bodies.push(Drawable {
            named,
            track,
            shapes,
        });
    }
    let tool_poses: Vec<Pose> = frames
        .iter()
        .map(|f| f[dof] * robot.last_from_tool)
        .collect();
    // The scene: one track per body, where the interval's state or the hand puts it.
    let scene = world.scene();
    for body in world.bodies() {
        let poses: Vec<Pose> = knots
            .iter()
            .zip(&tool_poses)
            .map(|(k, world_from_tool)| {
                let Some(iv) = timeline.interval_at(k.time) else {
                    return world.place(&body.named.body, &world.initial_state());
                };
                match &iv.held {
                    Some(h) if Body::of_grasped(h.what) == body.named.body => {
                        world_from_tool * h.tool_from_object
                    }
                    _ => world.place(&body.named.body, &iv.state),
                }
            })
            .collect();
        let shapes = match &body.named.body {
            Body::Object(ObjectId(i)) => vec![Placed {
                track_from_shape: Pose::identity(),
                shape: object_shape(&scene.objects[*i].shape),
            }],
            Body::Fixture(_) | Body::Articulated(ArticulatedId(_)) => body
                .elements
                .iter()
                .filter_map(|e| {
                    robot_shape(&e.extent).map(|shape| Placed {
                        track_from_shape: e.body_from_shape,
                        shape,
                    })
                })
                .collect(),
            Body::Surface(id) => {
                if body.elements.is_empty() {
                    continue; // a fixture's top face: the fixture draws it
                }
                let surface = &scene.surfaces[id.0];
                vec![surface_slab(
                    surface.normal.into_inner(),
                    surface.offset,
                    &activity(&tool_poses, scene),
                )]
            }
            Body::Link(_) => continue,
        };
        tracks.push(Track {
            name: body.named.to_string(),
            poses,
        });
        bodies.push(Drawable {
            named: body.named.clone(),
            track: tracks.len() - 1,
            shapes,
        });
    }
    tracks.push(Track {
        name: "tool".to_string(),
        poses: tool_poses,
    });
    let tool = tracks.len() - 1;
    Drawing {
        bodies,
        tracks,
        tool,
    }
}

/// A collision element's primitive; `None` for a half-space (surfaces are drawn as slabs).
fn robot_shape(extent: &Extent) -> Option<Shape> {
    Some(match *extent {
        Extent::Box(h) => Shape::Box { size: 2.0 * h },
        Extent::Cylinder(r, h) => Shape::Cylinder {
            radius: r,
            length: 2.0 * h,
        },
        Extent::Capsule(r, h) => Shape::Capsule {
            radius: r,
            length: 2.0 * h,
        },
        Extent::Ball(r) => Shape::Sphere { radius: r },
        Extent::Unbounded => return None,
    })
}

/// An object as the program declares it (a superquadric as itself, not as the bounding box the
/// check uses).
fn object_shape(shape: &ObjectShape) -> Shape {
    match *shape {
        ObjectShape::Box { size } => Shape::Box { size },
        ObjectShape::Cylinder { radius, height } => Shape::Cylinder {
            radius,
            length: height,
        },
        ObjectShape::Superquadric { semi_axes, e1, e2 } => {
            Shape::Superquadric { semi_axes, e1, e2 }
        }
    }
}

/// The points where the task happens: the tool at every knot and the centre of every object,
/// fixture and articulated body.
fn activity(tool: &[Pose], scene: &lfoc_check::checked::Scene) -> Vec<Vec3> {
    let mut points: Vec<Vec3> = tool.iter().map(|p| p.translation.vector).collect();
    points.extend(
        scene
            .objects
            .iter()
            .map(|o| o.world_from_object.translation.vector),
    );
    points.extend(
        scene
            .fixtures
            .iter()
            .map(|f| f.world_from_fixture.translation.vector),
    );
    points.extend(
        scene
            .articulated
            .iter()
            .map(|a| a.world_from_body.translation.vector),
    );
    points
}

/// A support surface `{p : normal · p = offset}` drawn as a slab below its plane: the rectangle
/// (in the plane, sides along world x and y where the plane allows) that holds the projection of
/// every point of `activity` with `SURFACE_MARGIN` around it, `SURFACE_THICKNESS` deep. The
/// surface itself is unbounded; this is the part of it where the task takes place.
fn surface_slab(normal: Vec3, offset: f64, activity: &[Vec3]) -> Placed {
    let u = [Vec3::x(), Vec3::y(), Vec3::z()]
        .into_iter()
        .map(|a| a - normal * normal.dot(&a))
        .find(|a| a.norm() > 1e-6)
        .unwrap_or_else(Vec3::x)
        .normalize();
    let v = normal.cross(&u);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in activity {
        for (k, axis) in [u, v].iter().enumerate() {
            lo[k] = lo[k].min(axis.dot(p));
            hi[k] = hi[k].max(axis.dot(p));
        }
    }
    if lo[0] > hi[0] {
        (lo, hi) = ([-0.5; 2], [0.5; 2]);
    }
    let centre = [0, 1].map(|k| (lo[k] + hi[k]) / 2.0);
    let size = [0, 1].map(|k| hi[k] - lo[k] + 2.0 * SURFACE_MARGIN);
    let rotation =
        Quat::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            u, v, normal,
        ])));
    let middle = u * centre[0] + v * centre[1] + normal * (offset - SURFACE_THICKNESS / 2.0);
    Placed {
        track_from_shape: lfoc_core::geometry::pose(middle, rotation),
        shape: Shape::Box {
            size: Vec3::new(size[0], size[1], SURFACE_THICKNESS),
        },
    }
}
