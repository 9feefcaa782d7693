//! The only module that names `parry3d_f64` (STYLE.md 13). It turns our primitive shapes into
//! parry shapes and answers one question: the signed distance between two placed shapes.
//!
//! Why `parry3d-f64` rather than `parry3d`: every pose in lfoc is `f64` (IK converges to 1e-9 m,
//! trajectories are `f64` polynomials), and the f32 variant would round world coordinates of a
//! metre to about 0.1 µm per operation and force a conversion of every pose at this boundary;
//! distances of a few hundred shapes per check are cheap enough in f64.
//!
//! parry 0.25 is built on nalgebra 0.34 while lfoc uses nalgebra 0.33, so the two `Isometry3`
//! types are different types: poses cross this boundary as plain arrays. parry's cylinder axis
//! is its y axis; ours (URDF's and the scene's) is z, so a cylinder carries a fixed rotation.

use parry3d_f64::na;
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use lfoc_core::geometry::{Pose, Quat, Translation3, Unit, Vec3};

/// A convex primitive, a half-space or a quarter-space, in its own frame (our axis
/// conventions).
#[derive(Clone)]
pub struct Geometry {
    shape: SharedShape,
    /// The parry shape's frame in ours (identity except for cylinders).
    ours_from_parry: Option<Pose>,
    /// The shape is the quarter-space `{p : p.x ≥ 0, p.z ≤ 0}` (`shape` unused): a support
    /// surface cut by a plane across it. It is measured as the part of it near the other shape
    /// ([`quarter_near`]), since GJK against a box far larger than the other shape (the earlier
    /// stand-in of 100 m) loses its precision and returned metres for millimetres.
    quarter: bool,
}

impl std::fmt::Debug for Geometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Geometry({:?})", self.shape.shape_type())
    }
}

impl Geometry {
    /// A box of full side lengths `size` (m), centred.
    pub fn cuboid(size: Vec3) -> Geometry {
        Geometry::plain(SharedShape::cuboid(
            size.x / 2.0,
            size.y / 2.0,
            size.z / 2.0,
        ))
    }

    /// A cylinder about z, full `height` (m), centred.
    pub fn cylinder(radius: f64, height: f64) -> Geometry {
        // Rx(+π/2) maps parry's y axis onto our z axis.
        let turn = Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::FRAC_PI_2);
        Geometry {
            shape: SharedShape::cylinder(height / 2.0, radius),
            ours_from_parry: Some(Pose::from_parts(Translation3::identity(), turn)),
            quarter: false,
        }
    }

    /// The segment `z ∈ [-length/2, length/2]` swept by a sphere of `radius` (m).
    pub fn capsule(radius: f64, length: f64) -> Geometry {
        Geometry::plain(SharedShape::capsule_z(length / 2.0, radius))
    }

    /// The convex hull of `points` (m, in the shape's frame), or `None` when they span no
    /// volume.
    pub fn convex(points: &[Vec3]) -> Option<Geometry> {
        let points: Vec<na::Point3<f64>> = points
            .iter()
            .map(|p| na::Point3::new(p.x, p.y, p.z))
            .collect();
        SharedShape::convex_hull(&points).map(Geometry::plain)
    }

    pub fn ball(radius: f64) -> Geometry {
        Geometry::plain(SharedShape::ball(radius))
    }

    /// The half-space `{p : normal · p ≤ 0}`: material below a plane through the origin.
    pub fn half_space(normal: Unit<Vec3>) -> Geometry {
        let n = na::Unit::new_normalize(na::Vector3::new(normal.x, normal.y, normal.z));
        Geometry::plain(SharedShape::halfspace(n))
    }

    /// The quarter-space `{p : p.x ≥ 0, p.z ≤ 0}`: the material below the plane `z = 0` in
    /// front of the plane `x = 0`.
    pub fn quarter_space() -> Geometry {
        Geometry {
            quarter: true,
            ..Geometry::plain(SharedShape::ball(0.0))
        }
    }

    fn is_half_space(&self) -> bool {
        self.shape.as_halfspace().is_some()
    }

    fn plain(shape: SharedShape) -> Geometry {
        Geometry {
            shape,
            ours_from_parry: None,
            quarter: false,
        }
    }

    fn placed(&self, world_from_shape: &Pose) -> na::Isometry3<f64> {
        let pose = match &self.ours_from_parry {
            Some(local) => world_from_shape * local,
            None => *world_from_shape,
        };
        let t = pose.translation.vector;
        let q = pose.rotation.coords; // [x, y, z, w]
        na::Isometry3::from_parts(
            na::Translation3::new(t.x, t.y, t.z),
            na::UnitQuaternion::new_unchecked(na::Quaternion::new(q.w, q.x, q.y, q.z)),
        )
    }
}

/// Why parry could not answer (a pair of shape kinds it does not support).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the geometry library cannot measure the distance between these two shape kinds")]
pub struct Unsupported;

/// Signed distance (m) between two placed shapes: the gap when apart, minus the penetration
/// depth when they overlap, 0 when they touch.
pub fn signed_distance(
    world_from_a: &Pose,
    a: &Geometry,
    world_from_b: &Pose,
    b: &Geometry,
) -> Result<f64, Unsupported> {
    if b.quarter && !a.quarter {
        return signed_distance(world_from_b, b, world_from_a, a);
    }
    if a.quarter {
        if b.quarter || b.is_half_space() {
            return Err(Unsupported);
        }
        let (box_pose, near) = quarter_near(world_from_a, b, world_from_b);
        return signed_distance(&box_pose, &near, world_from_b, b);
    }
    if b.is_half_space() && !a.is_half_space() {
        // parry 0.25.3's `contact_support_map_halfspace` passes the (shape, half-space) pose
        // unchanged to the (half-space, shape) routine, which gives a wrong depth; asking in the
        // half-space-first order avoids it. The distance is symmetric.
        return signed_distance(world_from_b, b, world_from_a, a);
    }
    let (pa, pb) = (a.placed(world_from_a), b.placed(world_from_b));
    let gap =
        query::distance(&pa, a.shape.as_ref(), &pb, b.shape.as_ref()).map_err(|_| Unsupported)?;
    if gap > 0.0 {
        return Ok(gap);
    }
    let contact = query::contact(&pa, a.shape.as_ref(), &pb, b.shape.as_ref(), 0.0)
        .map_err(|_| Unsupported)?;
    Ok(contact.map_or(0.0, |c| c.dist.min(0.0)))
}

/// The part of the quarter-space at `world_from_q` near `other` (at `world_from_other`), as a
/// box and its pose: the quarter-space cut by a cube about the centre `c` of `other`'s bounding
/// sphere (radius `r`) of half-size `R = d(c, Q) + 2r + depth(c) + 5 cm`, `depth(c)` how far
/// `c` lies inside (the nearer of the two planes, 0 outside). The point of the
/// quarter-space nearest to `other` lies within `d(c, Q) + 2r` of `c`, so inside the cube, and
/// the box's own faces (those not on the quarter-space's planes) lie farther from `other` than
/// its way out through the quarter-space's faces: distance and penetration depth are the
/// quarter-space's.
fn quarter_near(
    world_from_q: &Pose,
    other: &Geometry,
    world_from_other: &Pose,
) -> (Pose, Geometry) {
    let sphere = other.shape.compute_local_bounding_sphere();
    let centre = sphere.center();
    let local_centre = Vec3::new(centre.x, centre.y, centre.z);
    let in_ours = match &other.ours_from_parry {
        Some(local) => local * lfoc_core::geometry::Point3::from(local_centre),
        None => lfoc_core::geometry::Point3::from(local_centre),
    };
    let c = world_from_q.inverse_transform_point(&(world_from_other * in_ours));
    let r = sphere.radius();
    let (behind, above) = ((-c.x).max(0.0), c.z.max(0.0));
    let depth = (-c.z).min(c.x).max(0.0);
    let half = (behind * behind + above * above).sqrt() + 2.0 * r + depth + 0.05;
    let (x0, x1) = (0.0, c.x.max(0.0) + half);
    let (z0, z1) = (c.z.min(0.0) - half, 0.0);
    let (y0, y1) = (c.y - half, c.y + half);
    let size = Vec3::new(x1 - x0, y1 - y0, z1 - z0);
    let middle = Vec3::new((x0 + x1) / 2.0, (y0 + y1) / 2.0, (z0 + z1) / 2.0);
    let pose = world_from_q * Pose::from_parts(Translation3::from(middle), Quat::identity());
    (pose, Geometry::cuboid(size))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lfoc_core::geometry::pose;

    fn at(x: f64, y: f64, z: f64) -> Pose {
        pose(Vec3::new(x, y, z), Quat::identity())
    }

    #[test]
    fn boxes_gap_and_overlap() {
        let b = Geometry::cuboid(Vec3::new(0.2, 0.2, 0.2));
        let d = signed_distance(&at(0.0, 0.0, 0.0), &b, &at(0.5, 0.0, 0.0), &b).unwrap();
        assert!((d - 0.3).abs() < 1e-9, "{d}");
        let d = signed_distance(&at(0.0, 0.0, 0.0), &b, &at(0.15, 0.0, 0.0), &b).unwrap();
        assert!((d + 0.05).abs() < 1e-9, "{d}");
    }

    #[test]
    fn half_space_is_the_material_below_the_plane() {
        let floor = Geometry::half_space(Vec3::z_axis());
        let b = Geometry::cuboid(Vec3::new(0.1, 0.1, 0.1));
        for (z, expected) in [(0.25, 0.2), (0.05, 0.0), (0.02, -0.03)] {
            let d1 = signed_distance(&at(0.0, 0.0, z), &b, &at(0.0, 0.0, 0.0), &floor).unwrap();
            let d2 = signed_distance(&at(0.0, 0.0, 0.0), &floor, &at(0.0, 0.0, z), &b).unwrap();
            assert!((d1 - expected).abs() < 1e-9, "box at {z}: {d1}");
            assert!((d2 - expected).abs() < 1e-9, "box at {z}: {d2}");
        }
    }

    /// The quarter-space against shapes near its edge, each compared with a 6 m box standing
    /// for it there (GJK is precise at that scale), and a capsule beside the edge a millimetre
    /// from it, as the arm folds beside a robot's base (the 100 m box gave 3.8 m there).
    #[test]
    fn quarter_space_is_the_material_below_and_in_front() {
        let q = Geometry::quarter_space();
        let stand_in = Geometry::cuboid(Vec3::new(6.0, 6.0, 6.0));
        let stand_in_at = at(3.0, 0.0, -3.0);
        let mut rng = lfoc_core::rng::SplitMix64::new(11);
        let shapes = [
            Geometry::capsule(0.06, 0.06),
            Geometry::cuboid(Vec3::new(0.1, 0.3, 0.05)),
            Geometry::cylinder(0.04, 0.2),
            Geometry::ball(0.05),
        ];
        for k in 0..400 {
            let shape = &shapes[k % shapes.len()];
            let turn = Quat::from_euler_angles(
                rng.uniform(-3.0, 3.0),
                rng.uniform(-3.0, 3.0),
                rng.uniform(-3.0, 3.0),
            );
            let place = pose(
                Vec3::new(
                    rng.uniform(-0.4, 0.6),
                    rng.uniform(-0.5, 0.5),
                    rng.uniform(-0.2, 0.4),
                ),
                turn,
            );
            let d = signed_distance(&at(0.0, 0.0, 0.0), &q, &place, shape).unwrap();
            let e = signed_distance(&stand_in_at, &stand_in, &place, shape).unwrap();
            assert!((d - e).abs() < 1e-6, "{k}: {d} against {e}");
            let swapped = signed_distance(&place, shape, &at(0.0, 0.0, 0.0), &q).unwrap();
            assert!((d - swapped).abs() < 1e-9);
        }
        // A capsule behind the edge and above the top plane: the distance is to the edge.
        let c = Geometry::capsule(0.06, 0.0);
        let d = signed_distance(&at(0.0, 0.0, 0.0), &q, &at(-0.065, 0.4, 0.1), &c).unwrap();
        let expected = (0.065f64.powi(2) + 0.1f64.powi(2)).sqrt() - 0.06;
        assert!((d - expected).abs() < 1e-6, "{d} against {expected}");
    }

    #[test]
    fn cylinder_axis_is_z() {
        let c = Geometry::cylinder(0.05, 0.4);
        let floor = Geometry::half_space(Vec3::z_axis());
        let d = signed_distance(&at(0.0, 0.0, 0.3), &c, &at(0.0, 0.0, 0.0), &floor).unwrap();
        assert!((d - 0.1).abs() < 1e-9, "{d}");
    }
}
