//! Articulated fixtures as contact sets that make their joint: a drawer in its rails
//! (prismatic), a door on its hinge (revolute), a peg in its hole (cylindrical). World frame,
//! metres. Each fixture's contacts come in exactly opposed pairs where the joint is blocked, so
//! the implicit-equality test finds them without a solve.

use super::{finite, length, BoxShape, SUPPORT_GAP_WARNING_M, SUPPORT_SET_TOL_M};
use crate::contact::semantic::perpendicular_pair;
use crate::contact::{Contact, ContactError};
use lfoc_core::geometry::{is_finite3, Unit, Vec3};

/// A drawer: its `body` where it is when shut, opening along the body's local +x by `opening`
/// (m) out of `travel` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drawer {
    pub body: BoxShape,
    pub travel: f64,
    pub opening: f64,
}

/// The drawer body in its rails at its current opening: bottom face on the lower rails (+z),
/// top face under the upper guides (−z), side faces against the side walls (±local y), all at
/// the face corners; plus the end stop on the back face when shut (+local x) or fully out
/// (−local x).
pub fn drawer_in_rails(drawer: &Drawer) -> Result<Vec<Contact>, ContactError> {
    drawer.body.validate()?;
    let travel = length("drawer travel", drawer.travel)?;
    let opening = drawer.opening;
    if !opening.is_finite() || opening < -SUPPORT_SET_TOL_M || opening > travel + SUPPORT_SET_TOL_M
    {
        return Err(ContactError::BeyondRange {
            position: opening,
            range: travel,
        });
    }
    let (ex, ey) = drawer.body.axes();
    let body = BoxShape {
        centre: drawer.body.centre + ex * opening,
        ..drawer.body
    };
    let h = body.size / 2.0;
    let face = |normal: Vec3, corners: [(f64, f64, f64); 4]| {
        corners.map(|(u, v, w)| Contact::new(body.at(u, v, w), normal))
    };
    let (x, y, z) = (h.x, h.y, h.z);
    let mut contacts = Vec::with_capacity(20);
    contacts.extend(face(
        Vec3::z(),
        [(-x, -y, -z), (x, -y, -z), (x, y, -z), (-x, y, -z)],
    ));
    contacts.extend(face(
        -Vec3::z(),
        [(-x, -y, z), (x, -y, z), (x, y, z), (-x, y, z)],
    ));
    contacts.extend(face(
        ey,
        [(-x, -y, -z), (x, -y, -z), (x, -y, z), (-x, -y, z)],
    ));
    contacts.extend(face(-ey, [(-x, y, -z), (x, y, -z), (x, y, z), (-x, y, z)]));
    let back = [(-x, -y, -z), (-x, y, -z), (-x, y, z), (-x, -y, z)];
    if opening <= SUPPORT_SET_TOL_M {
        contacts.extend(face(ex, back));
    } else if opening >= travel - SUPPORT_SET_TOL_M {
        contacts.extend(face(-ex, back));
    }
    Ok(contacts)
}

/// A door's hinge pin: from `origin` along `axis` for `pin_length`, of `pin_radius` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinge {
    pub origin: Vec3,
    pub axis: Unit<Vec3>,
    pub pin_radius: f64,
    pub pin_length: f64,
}

/// Four radial contacts (normals towards the axis) at the rim of the circle centred at `centre`.
fn radial_ring(centre: Vec3, axis: &Vec3, radius: f64) -> [Contact; 4] {
    let (e1, e2) = perpendicular_pair(axis);
    [e1, e2, -e1, -e2].map(|u| Contact::new(centre + u * radius, -u))
}

fn unit_axis(what: &'static str, axis: &Unit<Vec3>) -> Result<Vec3, ContactError> {
    let a = axis.into_inner();
    if !is_finite3(&a) || a.norm() <= 1e-9 {
        return Err(ContactError::NonFiniteShape {
            what,
            value: [a.x, a.y, a.z],
        });
    }
    Ok(a.normalize())
}

/// The contacts of a door on its hinge: the pin held radially at both knuckles and axially by
/// the two thrust faces (on the axis, one at each end).
pub fn door_on_hinge(hinge: &Hinge) -> Result<Vec<Contact>, ContactError> {
    finite("hinge origin", &hinge.origin)?;
    let axis = unit_axis("hinge axis (finite, non-zero)", &hinge.axis)?;
    let radius = length("hinge pin radius", hinge.pin_radius)?;
    let top = hinge.origin + axis * length("hinge pin length", hinge.pin_length)?;
    let mut contacts = Vec::with_capacity(10);
    contacts.extend(radial_ring(hinge.origin, &axis, radius));
    contacts.extend(radial_ring(top, &axis, radius));
    contacts.push(Contact::new(hinge.origin, axis));
    contacts.push(Contact::new(top, -axis));
    Ok(contacts)
}

/// A peg of `radius` in a hole of `hole_radius` whose mouth is centred at `mouth`, inserted
/// `depth` (m) along `axis` (pointing into the hole); `bottomed` when it rests on the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peg {
    pub mouth: Vec3,
    pub axis: Unit<Vec3>,
    pub radius: f64,
    pub hole_radius: f64,
    pub depth: f64,
    pub bottomed: bool,
}

/// The contacts of a peg in its hole: radial rings at the mouth and at the peg's tip (when the
/// fit is within 1 mm), and the hole floor on the tip's rim (normal −axis) when bottomed.
pub fn peg_in_hole(peg: &Peg) -> Result<Vec<Contact>, ContactError> {
    finite("hole mouth", &peg.mouth)?;
    let axis = unit_axis("hole axis (finite, non-zero)", &peg.axis)?;
    let radius = length("peg radius", peg.radius)?;
    let hole = length("hole radius", peg.hole_radius)?;
    let tip = peg.mouth + axis * length("peg insertion depth", peg.depth)?;
    if radius - hole > SUPPORT_GAP_WARNING_M {
        return Err(ContactError::Interference {
            what: "peg in hole",
            into: "the hole's wall",
            depth_m: radius - hole,
        });
    }
    let mut contacts = Vec::with_capacity(12);
    if hole - radius <= SUPPORT_GAP_WARNING_M {
        contacts.extend(radial_ring(peg.mouth, &axis, radius));
        contacts.extend(radial_ring(tip, &axis, radius));
    }
    if peg.bottomed {
        let (e1, e2) = perpendicular_pair(&axis);
        contacts.extend([e1, e2, -e1, -e2].map(|u| Contact::new(tip + u * radius, -axis)));
    }
    Ok(contacts)
}
