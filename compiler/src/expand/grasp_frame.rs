//! The grasp pose rule: where the tool frame sits on what it grasps. Robot-agnostic and
//! deterministic: it depends only on the approach direction, the target's shape and pose, the
//! grasp type and one hand number (`precision_depth`).
//!
//! - **z**: the tool +z axis is the approach direction `a` (unit, world), pointing from the hand
//!   into the target.
//! - **origin**: on the approach line through the target's centre. Power (passive) grasp: the
//!   centre, so that the hand envelops the object. Precision (active) grasp: `precision_depth`
//!   past the face the hand meets, clamped to the centre, where the fingertips pinch. Hook/platform
//!   (lazy) grasp: on the face the hand meets (depth 0), where the hook or palm bears. A handle is a
//!   point: the origin is the handle point for every grasp type.
//! - **x** (the rotation about `a`): tool +x is the direction across which the fingers close.
//!   Candidates are the object's x, y, z axes and the world x, y axes, each projected onto the
//!   plane normal to `a` (projections shorter than 1e-6 are dropped; world x and y cannot both
//!   vanish, so there is always a candidate and the frame is never undefined). The object's width
//!   along a candidate is its chord through the centre. The narrowest candidate wins, so the
//!   fingers close across the object's thinnest side; within 1e-6 m of the narrowest, the one most
//!   aligned with world x wins (so a cylinder seen from above closes along world x whatever its
//!   yaw). The sign makes x point toward world +x, or +y when x ⊥ world x, or +z after that.
//!   A handle has no shape: only the world candidates count.
//! - **y** = z × x completes the right-handed frame.
//!
//! Example: a 6 × 4 × 10 cm box standing upright, approached from above (`a = −z`): the widths
//! across are 6 cm (object x), 4 cm (object y); x = the object's y axis, pointed toward world +y.

use crate::checked::{GraspType, Shape};
use crate::geometry::{Matrix3, Pose, Quat, Translation3, Unit, Vec3};
use nalgebra::Rotation3;

/// Below this, a projected candidate axis is degenerate.
const DEGENERATE: f64 = 1e-6;
/// Widths within this (m) of the narrowest tie.
const WIDTH_TIE: f64 = 1e-6;

/// What a grasp closes on.
#[derive(Clone, Copy, Debug)]
pub enum GraspTarget<'a> {
    Object {
        shape: &'a Shape,
        world_from_object: &'a Pose,
    },
    /// A handle point (world, m).
    Handle { point: Vec3 },
}

/// The tool pose of a grasp (`world_from_tool`), by the rule in the module docs.
/// `approach` is a unit vector in the world frame; `precision_depth` is in metres.
pub fn grasp_pose(
    approach: &Unit<Vec3>,
    target: GraspTarget<'_>,
    grasp_type: GraspType,
    precision_depth: f64,
) -> Pose {
    let a = approach.into_inner();
    let (origin, x) = match target {
        GraspTarget::Handle { point } => (point, closing_axis(&a, &[], |_| 0.0)),
        GraspTarget::Object {
            shape,
            world_from_object,
        } => {
            let object_from_world = world_from_object.rotation.inverse();
            let width = |d: &Vec3| 2.0 * ray_extent(shape, &(object_from_world * d));
            let centre = world_from_object.translation.vector;
            // The face the hand meets is where the ray from the centre back toward the hand exits.
            let to_face = ray_extent(shape, &(object_from_world * (-a)));
            let depth_from_centre = match grasp_type {
                GraspType::Passive => 0.0,
                GraspType::Active => (to_face - precision_depth).max(0.0),
                GraspType::Lazy => to_face,
            };
            let axes: Vec<Vec3> = (0..3)
                .map(|i| world_from_object.rotation * Vec3::ith(i, 1.0))
                .collect();
            (
                centre - a * depth_from_centre,
                closing_axis(&a, &axes, width),
            )
        }
    };
    let y = a.cross(&x);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, a]));
    Pose::from_parts(
        Translation3::from(origin),
        Quat::from_rotation_matrix(&rotation),
    )
}

/// The closing axis: among `object_axes` and world x, y projected onto the plane normal to `a`,
/// the narrowest by `width`, ties to the most world-x-aligned, signed toward world +x/+y/+z.
fn closing_axis(a: &Vec3, object_axes: &[Vec3], width: impl Fn(&Vec3) -> f64) -> Vec3 {
    let candidates: Vec<(Vec3, f64)> = object_axes
        .iter()
        .chain([Vec3::x(), Vec3::y()].iter())
        .filter_map(|v| project(v, a))
        .map(|d| (d, width(&d)))
        .collect();
    let narrowest = candidates
        .iter()
        .map(|(_, w)| *w)
        .fold(f64::INFINITY, f64::min);
    let mut best: Option<Vec3> = None;
    for (d, w) in &candidates {
        if *w > narrowest + WIDTH_TIE {
            continue;
        }
        // Strictly better alignment with world x replaces; ties keep the earlier candidate.
        let better = match best {
            None => true,
            Some(b) => d.x.abs() > b.x.abs() + 1e-12,
        };
        if better {
            best = Some(*d);
        }
    }
    // World x and y cannot both be parallel to `a`, so `candidates` is never empty.
    let d = best.unwrap_or_else(Vec3::x);
    let sign = [d.x, d.y, d.z]
        .into_iter()
        .find(|c| c.abs() > 1e-9)
        .map_or(1.0, f64::signum);
    d * sign
}

/// The unit projection of `v` onto the plane normal to the unit `a`, if it is not degenerate.
fn project(v: &Vec3, a: &Vec3) -> Option<Vec3> {
    let p = v - a * a.dot(v);
    let n = p.norm();
    (n > DEGENERATE).then(|| p / n)
}

/// Distance (m) from the shape's centre to its boundary along the unit direction `u` (object
/// frame): the ray–surface intersection, exact for all three shapes. For a superquadric the
/// inside-outside function `F` is homogeneous, `F(t·u) = t^(2/e1) F(u)`, so `t = F(u)^(−e1/2)`.
pub fn ray_extent(shape: &Shape, u: &Vec3) -> f64 {
    let limit = |half: f64, c: f64| {
        if c.abs() > 1e-12 {
            half / c.abs()
        } else {
            f64::INFINITY
        }
    };
    match *shape {
        Shape::Box { size } => (0..3)
            .map(|i| limit(size[i] / 2.0, u[i]))
            .fold(f64::INFINITY, f64::min),
        Shape::Cylinder { radius, height } => {
            let radial = (u.x * u.x + u.y * u.y).sqrt();
            limit(radius, radial).min(limit(height / 2.0, u.z))
        }
        Shape::Superquadric { semi_axes, e1, e2 } => {
            let term = |i: usize, e: f64| (u[i] / semi_axes[i]).abs().powf(2.0 / e);
            let f = (term(0, e2) + term(1, e2)).powf(e2 / e1) + term(2, e1);
            f.powf(-e1 / 2.0)
        }
    }
}
