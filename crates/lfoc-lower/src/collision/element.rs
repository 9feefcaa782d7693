//! Collision elements: one convex primitive (or a half-space) placed in the frame of the body it
//! belongs to, with the radius of a sphere about its origin that contains it. The radius gives the
//! cheap distance lower bound `|c_a − c_b| − r_a − r_b` that the check uses for pairs far apart.

use lfoc_check::checked;
use lfoc_core::geometry::{is_finite3, Matrix3, Pose, Quat, Vec3};
use lfoc_robot as robot;
use nalgebra::Rotation3;

use super::parry::Geometry;

/// Who a collision element belongs to. Robot bodies are links by URDF name, or `"hand"`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Body {
    Link(String),
    Surface(checked::SurfaceId),
    Object(checked::ObjectId),
    Fixture(checked::FixtureId),
    Articulated(checked::ArticulatedId),
}

impl Body {
    /// The robot's hand, which the target places on the tip as one body.
    pub fn hand() -> Body {
        Body::Link("hand".to_string())
    }

    pub fn is_robot(&self) -> bool {
        matches!(self, Body::Link(_))
    }

    /// The scene body a grasped thing is.
    pub fn of_grasped(g: checked::Grasped) -> Body {
        match g {
            checked::Grasped::Object(id) => Body::Object(id),
            checked::Grasped::Handle(id) => Body::Articulated(id),
        }
    }
}

/// A body with the name people know it by, for reports: `link "wrist_flex_link"`,
/// `fixture "upper_board"`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Named {
    pub body: Body,
    pub name: String,
}

impl Named {
    pub fn kind(&self) -> &'static str {
        match &self.body {
            Body::Link(l) if l == "hand" => "hand",
            Body::Link(_) => "link",
            Body::Surface(_) => "surface",
            Body::Object(_) => "object",
            Body::Fixture(_) => "fixture",
            Body::Articulated(_) => "articulated fixture",
        }
    }
}

impl std::fmt::Display for Named {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.kind() == "hand" {
            write!(f, "the hand")
        } else {
            write!(f, "{} \"{}\"", self.kind(), self.name)
        }
    }
}

/// One primitive placed in its body's frame.
#[derive(Clone, Debug)]
pub struct Element {
    pub body_from_shape: Pose,
    pub geometry: Geometry,
    /// Radius (m) of a sphere about the shape's origin containing it; infinite for a surface.
    pub radius: f64,
    /// For a surface (unbounded, or very large): planes `(n, o)` in the shape frame whose
    /// half-spaces `{p : n · p ≤ o}` contain it, for the distance bound; empty otherwise.
    pub planes: Vec<(Vec3, f64)>,
    /// The primitive's dimensions, for its extent along a direction.
    pub extent: Extent,
}

/// Half-dimensions (m) of a primitive in its own frame (axes along z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Extent {
    Box(Vec3),
    /// Radius and half-length of a cylinder or of a capsule's segment.
    Cylinder(f64, f64),
    Capsule(f64, f64),
    Ball(f64),
    Unbounded,
}

/// Why a shape cannot become a collision element. The caller names the element it came from.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShapeProblem {
    #[error("{what} is {value}, not a finite number")]
    NonFinite { what: &'static str, value: f64 },
    #[error("{what} is {value} m; it must be positive")]
    Degenerate { what: &'static str, value: f64 },
    #[error("its mesh \"{uri}\" did not resolve to a file on the search path")]
    MissingMesh { uri: String },
    #[error(
        "its mesh \"{uri}\" is not read: lfoc checks collisions with primitive shapes only \
         (box, cylinder, capsule, sphere)"
    )]
    MeshUnsupported { uri: String },
}

fn positive(what: &'static str, value: f64) -> Result<f64, ShapeProblem> {
    if !value.is_finite() {
        Err(ShapeProblem::NonFinite { what, value })
    } else if value <= 0.0 {
        Err(ShapeProblem::Degenerate { what, value })
    } else {
        Ok(value)
    }
}

fn finite_pose(pose: &Pose) -> Result<(), ShapeProblem> {
    let t = pose.translation.vector;
    if let Some(&value) = t.iter().find(|c| !c.is_finite()) {
        return Err(ShapeProblem::NonFinite {
            what: "the origin",
            value,
        });
    }
    if let Some(&value) = pose.rotation.coords.iter().find(|c| !c.is_finite()) {
        return Err(ShapeProblem::NonFinite {
            what: "the orientation",
            value,
        });
    }
    Ok(())
}

fn sized(size: Vec3, what: [&'static str; 3]) -> Result<Vec3, ShapeProblem> {
    Ok(Vec3::new(
        positive(what[0], size.x)?,
        positive(what[1], size.y)?,
        positive(what[2], size.z)?,
    ))
}

impl Element {
    /// A robot collision shape (URDF `<collision>` or a hand primitive).
    pub fn from_robot(c: &robot::Collision) -> Result<Element, ShapeProblem> {
        finite_pose(&c.body_from_shape)?;
        let (geometry, radius, extent) = match &c.shape {
            robot::Shape::Box { size } => {
                let s = sized(
                    Vec3::from(*size),
                    ["box size x", "box size y", "box size z"],
                )?;
                (Geometry::cuboid(s), s.norm() / 2.0, Extent::Box(s / 2.0))
            }
            robot::Shape::Cylinder { radius, length } => {
                let r = positive("cylinder radius", *radius)?;
                let l = positive("cylinder length", *length)?;
                (
                    Geometry::cylinder(r, l),
                    r.hypot(l / 2.0),
                    Extent::Cylinder(r, l / 2.0),
                )
            }
            robot::Shape::Capsule { radius, length } => {
                let r = positive("capsule radius", *radius)?;
                // A zero-length capsule is a sphere; only a negative one is wrong.
                let l = if *length == 0.0 {
                    0.0
                } else {
                    positive("capsule length", *length)?
                };
                (
                    Geometry::capsule(r, l),
                    r + l / 2.0,
                    Extent::Capsule(r, l / 2.0),
                )
            }
            robot::Shape::Sphere { radius } => {
                let r = positive("sphere radius", *radius)?;
                (Geometry::ball(r), r, Extent::Ball(r))
            }
            robot::Shape::Convex { points } => {
                let points: Vec<Vec3> = points.iter().map(|p| Vec3::from(*p)).collect();
                if let Some(&p) = points.iter().find(|p| !is_finite3(p)) {
                    return Err(ShapeProblem::NonFinite {
                        what: "a convex piece's vertex",
                        value: p.iter().copied().find(|c| !c.is_finite()).unwrap_or(p.x),
                    });
                }
                let geometry = Geometry::convex(&points).ok_or(ShapeProblem::Degenerate {
                    what: "the thickness of a convex piece",
                    value: 0.0,
                })?;
                // The bounding box about the origin: conservative for the extent.
                let half = points
                    .iter()
                    .fold(Vec3::zeros(), |h, p| h.zip_map(&p.abs(), f64::max));
                let radius = points.iter().map(|p| p.norm()).fold(0.0, f64::max);
                (geometry, radius, Extent::Box(half))
            }
            robot::Shape::Mesh { uri, path, .. } => {
                return Err(match path {
                    None => ShapeProblem::MissingMesh { uri: uri.clone() },
                    Some(_) => ShapeProblem::MeshUnsupported { uri: uri.clone() },
                })
            }
        };
        Ok(Element {
            body_from_shape: c.body_from_shape,
            geometry,
            radius,
            planes: Vec::new(),
            extent,
        })
    }

    /// A scene object's shape, centred on the object frame. A superquadric is checked as its
    /// bounding box (the box of its semi-axes contains it for every exponent), which is
    /// conservative: it can report a contact the true shape would not make, never miss one.
    pub fn from_object(shape: &checked::Shape) -> Result<Element, ShapeProblem> {
        let (geometry, radius, extent) = match *shape {
            checked::Shape::Box { size } => {
                let s = sized(size, ["box size x", "box size y", "box size z"])?;
                (Geometry::cuboid(s), s.norm() / 2.0, Extent::Box(s / 2.0))
            }
            checked::Shape::Cylinder { radius, height } => {
                let r = positive("cylinder radius", radius)?;
                let h = positive("cylinder height", height)?;
                (
                    Geometry::cylinder(r, h),
                    r.hypot(h / 2.0),
                    Extent::Cylinder(r, h / 2.0),
                )
            }
            checked::Shape::Superquadric { semi_axes, e1, e2 } => {
                positive("superquadric exponent e1", e1)?;
                positive("superquadric exponent e2", e2)?;
                let s = sized(
                    semi_axes,
                    [
                        "superquadric semi-axis x",
                        "superquadric semi-axis y",
                        "superquadric semi-axis z",
                    ],
                )?;
                (Geometry::cuboid(2.0 * s), s.norm(), Extent::Box(s))
            }
        };
        Ok(Element {
            body_from_shape: Pose::identity(),
            geometry,
            radius,
            planes: Vec::new(),
            extent,
        })
    }

    /// A box (fixture, articulated body) of full side lengths `size`, centred.
    pub fn from_box(size: Vec3) -> Result<Element, ShapeProblem> {
        let s = sized(size, ["size x", "size y", "size z"])?;
        Ok(Element {
            body_from_shape: Pose::identity(),
            geometry: Geometry::cuboid(s),
            radius: s.norm() / 2.0,
            planes: Vec::new(),
            extent: Extent::Box(s / 2.0),
        })
    }

    /// The material below a support plane `{p : normal · p = offset}` (world frame).
    pub fn from_surface(s: &checked::Surface) -> Result<Element, ShapeProblem> {
        let n = s.normal.into_inner();
        if !is_finite3(&n) {
            return Err(ShapeProblem::NonFinite {
                what: "the normal",
                value: n
                    .iter()
                    .copied()
                    .find(|c| !c.is_finite())
                    .unwrap_or(f64::NAN),
            });
        }
        if !s.offset.is_finite() {
            return Err(ShapeProblem::NonFinite {
                what: "the offset",
                value: s.offset,
            });
        }
        Ok(Element {
            body_from_shape: lfoc_core::geometry::pose(n * s.offset, Quat::identity()),
            geometry: Geometry::half_space(s.normal),
            radius: f64::INFINITY,
            planes: vec![(n, 0.0)],
            extent: Extent::Unbounded,
        })
    }

    /// The material of surface `s` without the part behind `front`: the region below the plane
    /// and `toward · p ≥ front` (`toward` a unit vector in the plane, world frame), a
    /// quarter-space whose frame has x along `toward` and z along the normal, its origin on the
    /// edge. This is how a support surface, which the scene gives without edges, is kept out of
    /// the space where the robot itself stands.
    pub fn cut_surface(s: &checked::Surface, toward: Vec3, front: f64) -> Element {
        let n = s.normal.into_inner();
        let side = n.cross(&toward);
        let rotation = Quat::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[toward, side, n]),
        ));
        let edge = n * s.offset + toward * front;
        Element {
            body_from_shape: lfoc_core::geometry::pose(edge, rotation),
            geometry: Geometry::quarter_space(),
            radius: f64::INFINITY,
            planes: vec![(Vec3::z(), 0.0), (-Vec3::x(), 0.0)],
            extent: Extent::Unbounded,
        }
    }

    /// The largest `direction · p` (m) over the points `p` of the element placed at
    /// `world_from_shape`; `direction` is a unit vector.
    pub fn extent_along(&self, world_from_shape: &Pose, direction: &Vec3) -> f64 {
        let c = world_from_shape.translation.vector.dot(direction);
        let local = world_from_shape.rotation.inverse() * direction;
        let axial = local.z.abs();
        let radial = (1.0 - axial * axial).max(0.0).sqrt();
        c + match self.extent {
            Extent::Box(h) => h.x * local.x.abs() + h.y * local.y.abs() + h.z * axial,
            Extent::Cylinder(r, h) => h * axial + r * radial,
            Extent::Capsule(r, h) => h * axial + r,
            Extent::Ball(r) => r,
            Extent::Unbounded => f64::INFINITY,
        }
    }

    pub fn is_surface(&self) -> bool {
        !self.planes.is_empty()
    }

    /// A lower bound (m) on the distance between this element at `world_from_a` and `other` at
    /// `world_from_b` (either placed as `world_from_body · body_from_shape` by the caller).
    pub fn distance_bound(&self, world_from_a: &Pose, other: &Element, world_from_b: &Pose) -> f64 {
        let ca = world_from_a.translation.vector;
        let cb = world_from_b.translation.vector;
        match (self.is_surface(), other.is_surface()) {
            (true, false) => plane_bound(&self.planes, world_from_a, &cb) - other.radius,
            (false, true) => plane_bound(&other.planes, world_from_b, &ca) - self.radius,
            (true, true) => f64::NEG_INFINITY,
            (false, false) => (ca - cb).norm() - self.radius - other.radius,
        }
    }
}

/// The largest signed distance of `point` (world) from the planes (in the frame `world_from_shape`):
/// a lower bound on its distance from their intersection.
fn plane_bound(planes: &[(Vec3, f64)], world_from_shape: &Pose, point: &Vec3) -> f64 {
    let local =
        world_from_shape.inverse_transform_vector(&(point - world_from_shape.translation.vector));
    planes
        .iter()
        .map(|(n, o)| n.dot(&local) - o)
        .fold(f64::NEG_INFINITY, f64::max)
}
