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

/// A convex primitive or a half-space, in its own frame (our axis conventions).
#[derive(Clone)]
pub struct Geometry {
    shape: SharedShape,
    /// The parry shape's frame in ours (identity except for cylinders).
    ours_from_parry: Option<Pose>,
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

    fn is_half_space(&self) -> bool {
        self.shape.as_halfspace().is_some()
    }

    fn plain(shape: SharedShape) -> Geometry {
        Geometry {
            shape,
            ours_from_parry: None,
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

    #[test]
    fn cylinder_axis_is_z() {
        let c = Geometry::cylinder(0.05, 0.4);
        let floor = Geometry::half_space(Vec3::z_axis());
        let d = signed_distance(&at(0.0, 0.0, 0.3), &c, &at(0.0, 0.0, 0.0), &floor).unwrap();
        assert!((d - 0.1).abs() < 1e-9, "{d}");
    }
}
