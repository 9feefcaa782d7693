//! Contacts from simple geometry, in the terms the checker has once it has resolved a scene:
//! solids (a yawed box, an upright cylinder), planes, and the articulated fixtures (a drawer in
//! its rails, a door on its hinge, a peg in its hole). All coordinates are world frame, metres;
//! yaw is radians about +z.
//!
//! - **Resting on a plane**: the object's support set is its vertices lowest along the plane
//!   normal (within 1 µm): four corners for a face, two for an edge, one for a vertex; a
//!   cylinder's base rim, side line or single rim point. Each becomes a contact with the plane's
//!   normal, projected onto the plane: the `on` relation states the contact; how far the object
//!   actually is from the plane is [`support_gap`], a warning beyond 1 mm.
//! - **Resting on a box or cylinder top**: the support polygon is the overlap, in plan view, of
//!   the object's footprint and the support's top face; its corners are the contacts, normal
//!   `+z`, at the top face's height. Round faces are their inscribed 12-gon (the support
//!   polygon then loses at most 3.4 % of the radius at the rim).
//! - **Fixtures** are contact sets that make their joint: rails give a drawer two opposed pairs
//!   (1d-s) and the end stop adds 1d-a when shut or fully out; a hinge pin held in its knuckles
//!   by two rings of radial contacts and two thrust faces leaves only the rotation about its axis
//!   (0d, rotation (1, 0, 2)); a peg in a hole is two radial rings (1d-s, rotation (1, 0, 2)).
//! - **Over-constraint** (solids that would interpenetrate: an object wider than the gap between
//!   its guides, a peg thicker than its hole) by more than 1 mm is `ContactError::Interference`.

use super::polygon::{self, Xy};
use super::{Contact, ContactError};
use lfoc_core::geometry::{is_finite3, Unit, Vec3};

mod fixtures;
pub use fixtures::{door_on_hinge, drawer_in_rails, peg_in_hole, Drawer, Hinge, Peg};

/// Round faces are polygons with this many corners.
pub const RIM_POINTS: usize = 12;
/// An object further than this from its support floats or sinks: a warning (and, for guides
/// and holes, interference beyond it is an error).
pub const SUPPORT_GAP_WARNING_M: f64 = 1e-3;
/// Vertices within this of the lowest one along the normal touch the plane together.
const SUPPORT_SET_TOL_M: f64 = 1e-6;

/// A box of full extents `size` (local x, y, z; m) centred at `centre`, turned by `yaw` about +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxShape {
    pub size: Vec3,
    pub centre: Vec3,
    pub yaw: f64,
}

/// An upright cylinder (axis +z) of `radius` and `height` centred at `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderShape {
    pub radius: f64,
    pub height: f64,
    pub centre: Vec3,
}

/// A plane through `point` whose outward normal `normal` points to the side the object is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub point: Vec3,
    pub normal: Unit<Vec3>,
}

impl Plane {
    /// The horizontal surface `z = height`, facing up.
    pub fn horizontal(height: f64) -> Plane {
        Plane {
            point: Vec3::new(0.0, 0.0, height),
            normal: Vec3::z_axis(),
        }
    }

    fn signed_distance(&self, x: &Vec3) -> f64 {
        self.normal.dot(&(x - self.point))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solid {
    Box(BoxShape),
    Cylinder(CylinderShape),
}

/// What an object rests on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Support {
    Plane(Plane),
    BoxTop(BoxShape),
    CylinderTop(CylinderShape),
}

fn length(what: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ContactError::BadLength { what, value })
    }
}

fn finite(what: &'static str, v: &Vec3) -> Result<(), ContactError> {
    if is_finite3(v) {
        Ok(())
    } else {
        Err(ContactError::NonFiniteShape {
            what,
            value: [v.x, v.y, v.z],
        })
    }
}

impl BoxShape {
    fn validate(&self) -> Result<(), ContactError> {
        finite("box centre", &self.centre)?;
        length("box size x", self.size.x)?;
        length("box size y", self.size.y)?;
        length("box size z", self.size.z)?;
        if !self.yaw.is_finite() {
            return Err(ContactError::NonFiniteShape {
                what: "box yaw",
                value: [self.yaw, 0.0, 0.0],
            });
        }
        Ok(())
    }

    /// Unit local x and y axes in the world.
    fn axes(&self) -> (Vec3, Vec3) {
        let (s, c) = self.yaw.sin_cos();
        (Vec3::new(c, s, 0.0), Vec3::new(-s, c, 0.0))
    }

    /// The world point at local offset `(u, v, w)` from the centre.
    fn at(&self, u: f64, v: f64, w: f64) -> Vec3 {
        let (ex, ey) = self.axes();
        self.centre + ex * u + ey * v + Vec3::z() * w
    }

    /// The eight corners, in a fixed order.
    fn vertices(&self) -> Vec<Vec3> {
        let h = self.size / 2.0;
        let mut out = Vec::with_capacity(8);
        for w in [-h.z, h.z] {
            for (u, v) in [(-h.x, -h.y), (h.x, -h.y), (h.x, h.y), (-h.x, h.y)] {
                out.push(self.at(u, v, w));
            }
        }
        out
    }

    fn footprint(&self) -> Vec<Xy> {
        let c = Xy::new(self.centre.x, self.centre.y);
        polygon::rectangle(c, self.size.x / 2.0, self.size.y / 2.0, self.yaw)
    }
}

impl CylinderShape {
    fn validate(&self) -> Result<(), ContactError> {
        finite("cylinder centre", &self.centre)?;
        length("cylinder radius", self.radius)?;
        length("cylinder height", self.height)?;
        Ok(())
    }

    fn footprint(&self) -> Vec<Xy> {
        polygon::disc(
            Xy::new(self.centre.x, self.centre.y),
            self.radius,
            RIM_POINTS,
        )
    }

    /// The points of the cylinder lowest along `n` (unit): a rim, a side line or a rim point.
    fn lowest_along(&self, n: &Vec3) -> Vec<Vec3> {
        let horizontal = Vec3::new(n.x, n.y, 0.0);
        let half = Vec3::z() * (self.height / 2.0 * n.z.signum());
        if horizontal.norm() <= 1e-9 {
            let base = self.centre - half;
            return polygon::disc(Xy::new(base.x, base.y), self.radius, RIM_POINTS)
                .into_iter()
                .map(|p| Vec3::new(p.x, p.y, base.z))
                .collect();
        }
        let side = self.centre - horizontal.normalize() * self.radius;
        if n.z.abs() <= 1e-9 {
            let h = Vec3::z() * (self.height / 2.0);
            vec![side - h, side + h]
        } else {
            vec![side - half]
        }
    }
}

impl Solid {
    fn validate(&self) -> Result<(), ContactError> {
        match self {
            Solid::Box(b) => b.validate(),
            Solid::Cylinder(c) => c.validate(),
        }
    }

    /// The candidate support points of the solid against a plane with normal `n`.
    fn lowest_along(&self, n: &Vec3) -> Vec<Vec3> {
        match self {
            Solid::Box(b) => b.vertices(),
            Solid::Cylinder(c) => c.lowest_along(n),
        }
    }

    fn bottom(&self) -> f64 {
        match self {
            Solid::Box(b) => b.centre.z - b.size.z / 2.0,
            Solid::Cylinder(c) => c.centre.z - c.height / 2.0,
        }
    }

    fn footprint(&self) -> Vec<Xy> {
        match self {
            Solid::Box(b) => b.footprint(),
            Solid::Cylinder(c) => c.footprint(),
        }
    }

    fn centre(&self) -> Vec3 {
        match self {
            Solid::Box(b) => b.centre,
            Solid::Cylinder(c) => c.centre,
        }
    }
}

fn validate_plane(plane: &Plane) -> Result<Plane, ContactError> {
    finite("plane point", &plane.point)?;
    let n = plane.normal.into_inner();
    if !is_finite3(&n) || n.norm() <= 1e-9 {
        return Err(ContactError::NonFiniteShape {
            what: "plane normal (finite, non-zero)",
            value: [n.x, n.y, n.z],
        });
    }
    Ok(Plane {
        point: plane.point,
        normal: Unit::new_normalize(n),
    })
}

/// The signed distances of the solid's support candidates to `plane` (validated).
fn distances(object: &Solid, plane: &Plane) -> Vec<(Vec3, f64)> {
    object
        .lowest_along(&plane.normal)
        .into_iter()
        .map(|p| (p, plane.signed_distance(&p)))
        .collect()
}

/// The contacts of `object` touching `plane` (see the module doc).
pub fn against_plane(object: &Solid, plane: &Plane) -> Result<Vec<Contact>, ContactError> {
    object.validate()?;
    let plane = validate_plane(plane)?;
    let points = distances(object, &plane);
    let lowest = points.iter().fold(f64::INFINITY, |m, (_, s)| m.min(*s));
    Ok(points
        .into_iter()
        .filter(|(_, s)| *s <= lowest + SUPPORT_SET_TOL_M)
        .map(|(p, s)| Contact {
            point: p - plane.normal.into_inner() * s,
            normal: plane.normal,
        })
        .collect())
}

/// The footprint overlap of `object` on a top face, or `NoOverlap` with the numbers.
fn overlap(object: &Solid, top: &[Xy], support_centre: &Vec3) -> Result<Vec<Xy>, ContactError> {
    let overlap = polygon::clip(&object.footprint(), top);
    let area = if overlap.len() >= 3 {
        polygon::area(&overlap)
    } else {
        0.0
    };
    if area <= 1e-9 {
        let c = object.centre();
        return Err(ContactError::NoOverlap {
            object_xy: [c.x, c.y],
            support_xy: [support_centre.x, support_centre.y],
            overlap_m2: area.max(0.0),
        });
    }
    Ok(overlap)
}

/// The contacts of `object` resting on `support` (see the module doc).
pub fn resting_contacts(object: &Solid, support: &Support) -> Result<Vec<Contact>, ContactError> {
    object.validate()?;
    let (top, centre, height) = match support {
        Support::Plane(plane) => return against_plane(object, plane),
        Support::BoxTop(b) => {
            b.validate()?;
            (b.footprint(), b.centre, b.centre.z + b.size.z / 2.0)
        }
        Support::CylinderTop(c) => {
            c.validate()?;
            (c.footprint(), c.centre, c.centre.z + c.height / 2.0)
        }
    };
    Ok(overlap(object, &top, &centre)?
        .into_iter()
        .map(|p| Contact {
            point: Vec3::new(p.x, p.y, height),
            normal: Vec3::z_axis(),
        })
        .collect())
}

/// How far `object` is from `support` (m): positive when it floats above, negative when it
/// sinks in. The checker warns when `|gap| > SUPPORT_GAP_WARNING_M`.
pub fn support_gap(object: &Solid, support: &Support) -> Result<f64, ContactError> {
    object.validate()?;
    match support {
        Support::Plane(plane) => {
            let plane = validate_plane(plane)?;
            Ok(distances(object, &plane)
                .into_iter()
                .fold(f64::INFINITY, |m, (_, s)| m.min(s)))
        }
        Support::BoxTop(b) => {
            b.validate()?;
            overlap(object, &b.footprint(), &b.centre)?;
            Ok(object.bottom() - (b.centre.z + b.size.z / 2.0))
        }
        Support::CylinderTop(c) => {
            c.validate()?;
            overlap(object, &c.footprint(), &c.centre)?;
            Ok(object.bottom() - (c.centre.z + c.height / 2.0))
        }
    }
}

/// The contacts of `object` held between two guide planes (each facing the object). A guide
/// that would cut more than 1 mm into the object is interference.
pub fn between_guides(
    object: &Solid,
    first: &Plane,
    second: &Plane,
) -> Result<Vec<Contact>, ContactError> {
    let mut contacts = Vec::new();
    for guide in [first, second] {
        let gap = support_gap(object, &Support::Plane(*guide))?;
        if gap < -SUPPORT_GAP_WARNING_M {
            return Err(ContactError::Interference {
                what: "object between guides",
                into: "a guide",
                depth_m: -gap,
            });
        }
        contacts.extend(against_plane(object, guide)?);
    }
    Ok(contacts)
}
