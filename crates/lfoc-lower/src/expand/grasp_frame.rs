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
//! - **x** (the rotation about `a`): tool +x is the wrap axis, the axis of a held cylinder in
//!   the hand convention of `stdlib/hands/` (+z out of the palm, +x along the knuckle row, +y =
//!   z × x toward the fingertips). The rule is the one a person uses: the held object's longest
//!   extent across the approach lies along the palm, and the fingers close across the narrowest.
//!   Candidates are the object's x, y, z axes, each projected onto the plane normal to `a`
//!   (projections shorter than 1e-6 are dropped; at most one of three orthogonal axes vanishes,
//!   so there is always a candidate and the frame is never undefined). The object's width along
//!   a candidate is its chord through the centre. (World axes are no candidates for an object:
//!   the chord of a yawed box along a world axis is longer than its sides, and would win.) The widest candidate wins; within 1e-6 m
//!   of the widest, the one most aligned with world z wins, then the one most aligned with world
//!   y (so a cylinder seen from above, whose x and y axes tie, wraps along the one nearer world
//!   y).
//! - **sign of x** (which way the forearm comes from): the forearm lies behind the palm (tool −z)
//!   and below the fingers' base (tool −y). The sign makes the fingertips y = z × x point down
//!   (y · world z < 0), so the forearm comes from above, never from below. When y is horizontal
//!   (a side grasp on an upright object, or any grasp from straight above) the fingertips point
//!   toward world +y, so the forearm of the right hand comes from the workspace's right (world
//!   −y, the side of a right arm facing +x); when y ⊥ world y as well, toward world +x (the
//!   forearm from world −x). Components within 1e-9 of zero count as zero.
//! - **a handle** has no shape: the candidates are world x and y (projected as above; they cannot
//!   both vanish), all of width 0, so the tie rules choose.
//! - **y** = z × x completes the right-handed frame.
//! - **rolls** ([`grasp_rolls`]): the rule above fixes the rotation of the hand about the
//!   approach line, but a task program does not (its grasp says approach and grasp type only), so
//!   the hand plan lists the rolls a robot may use instead, in the order to try them. First the
//!   *equivalent* ones, which map the target onto itself and so give the very same grasp: 0
//!   always; π when the approach runs along a symmetry axis of the shape (a box or superquadric
//!   face normal, a cylinder's axis or any direction across it); ±π/2 as well when the two
//!   extents across the approach are equal (a cylinder from its end, a square face); a handle
//!   point is taken as a round bar, so all four. Then the other multiples of π/4 by size (π/4,
//!   −π/4, π/2, …): the same approach and grasp type with the hand turned, as a person tilts the
//!   hand to take a cup low on a table. Retargeting takes the first that the robot reaches
//!   without collision, and says which.
//!
//! Example: a 6 × 4 × 10 cm box standing upright, approached from above (`a = −z`): the widths
//! across are 6 cm (object x), 4 cm (object y); x = ± the object's x axis (the wrap axis along
//! the 6 cm side, the fingers close across the 4 cm), signed so that y points toward world +y.
//! The cup of `examples/shelf.lfo` (r 3.5 cm, h 12 cm, upright) approached along +x: the 12 cm
//! height is widest, so x = world −z and y = world +y: a side grasp, the forearm from the right.

use super::hand::Points;
use lfoc_check::checked::{GraspType, Shape};
use lfoc_core::geometry::{Matrix3, Pose, Quat, Translation3, Unit, Vec3};
use nalgebra::Rotation3;

/// Below this, a projected candidate axis is degenerate.
const DEGENERATE: f64 = 1e-6;
/// Widths within this (m) of the widest tie.
const WIDTH_TIE: f64 = 1e-6;
/// Alignments and sign components within this of each other (or of zero) tie.
const ALIGN_TIE: f64 = 1e-9;
/// How close (cosine) an approach must be to a shape's axis, or to across it, to count as along it.
const SYMMETRY_TIE: f64 = 1e-9;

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
        GraspTarget::Handle { point } => (point, wrap_axis(&a, &[], |_| 0.0)),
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
            (centre - a * depth_from_centre, wrap_axis(&a, &axes, width))
        }
    };
    let y = a.cross(&x);
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, a]));
    Pose::from_parts(
        Translation3::from(origin),
        Quat::from_rotation_matrix(&rotation),
    )
}

/// The rolls about the approach (rad, in the order retargeting tries them) and how many of them,
/// from the first, are equivalent (the same grasp), by the rule in the module docs; the first is
/// always 0.
pub fn grasp_rolls(approach: &Unit<Vec3>, target: GraspTarget<'_>) -> (Vec<f64>, usize) {
    use std::f64::consts::FRAC_PI_4;
    let mut rolls = symmetry_rolls(approach, target);
    let equivalent = rolls.len();
    for k in [1, -1, 2, -2, 3, -3, 4] {
        let roll = f64::from(k) * FRAC_PI_4;
        let known = rolls
            .iter()
            .any(|r| lfoc_robot::ik::wrap_angle(r - roll).abs() < 1e-9);
        if !known {
            rolls.push(roll);
        }
    }
    (rolls, equivalent)
}

/// The rolls that map the grasp onto an equivalent one (rule in the module docs).
fn symmetry_rolls(approach: &Unit<Vec3>, target: GraspTarget<'_>) -> Vec<f64> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let a = approach.into_inner();
    let (half_turn, quarter_turn) = match target {
        GraspTarget::Handle { .. } => (true, true),
        GraspTarget::Object {
            shape,
            world_from_object,
        } => {
            let local = world_from_object.rotation.inverse() * a;
            let along = |i: usize| local[i].abs() > 1.0 - SYMMETRY_TIE;
            let equal = |u: f64, v: f64| (u - v).abs() <= WIDTH_TIE;
            match *shape {
                Shape::Box { size } => symmetric_about_axis(&along, &equal, size),
                Shape::Superquadric { semi_axes, .. } => {
                    symmetric_about_axis(&along, &equal, semi_axes)
                }
                Shape::Cylinder { radius, height } => {
                    if along(2) {
                        (true, true)
                    } else if local.z.abs() < SYMMETRY_TIE {
                        (true, equal(2.0 * radius, height))
                    } else {
                        (false, false)
                    }
                }
            }
        }
    };
    let mut rolls = vec![0.0];
    if quarter_turn {
        rolls.extend([FRAC_PI_2, -FRAC_PI_2]);
    }
    if half_turn {
        rolls.push(PI);
    }
    rolls
}

/// Half- and quarter-turn symmetry of a centred box-like shape with extents `size` (object
/// frame) about the object axis the approach runs `along`, if any.
fn symmetric_about_axis(
    along: &dyn Fn(usize) -> bool,
    equal: &dyn Fn(f64, f64) -> bool,
    size: Vec3,
) -> (bool, bool) {
    match (0..3).find(|&i| along(i)) {
        Some(i) => {
            let (u, v) = ((i + 1) % 3, (i + 2) % 3);
            (true, equal(size[u], size[v]))
        }
        None => (false, false),
    }
}

/// The wrap axis: among `object_axes` (world x, y when there are none) projected onto the
/// plane normal to `a`, the widest by `width`, ties to the most world-z-aligned, then the most world-y-aligned;
/// signed so that y = a × x points down, else toward world +y, else toward world +x.
fn wrap_axis(a: &Vec3, object_axes: &[Vec3], width: impl Fn(&Vec3) -> f64) -> Vec3 {
    let world = [Vec3::x(), Vec3::y()];
    let axes = if object_axes.is_empty() {
        &world[..]
    } else {
        object_axes
    };
    let candidates: Vec<(Vec3, f64)> = axes
        .iter()
        .filter_map(|v| project(v, a))
        .map(|d| (d, width(&d)))
        .collect();
    let widest = candidates
        .iter()
        .map(|(_, w)| *w)
        .fold(f64::NEG_INFINITY, f64::max);
    let mut best: Option<Vec3> = None;
    for (d, w) in &candidates {
        if *w < widest - WIDTH_TIE {
            continue;
        }
        // Strictly better alignment (world z, then world y) replaces; ties keep the earlier.
        let better = match best {
            None => true,
            Some(b) => {
                let (dz, bz) = (d.z.abs(), b.z.abs());
                dz > bz + ALIGN_TIE || (dz >= bz - ALIGN_TIE && d.y.abs() > b.y.abs() + ALIGN_TIE)
            }
        };
        if better {
            best = Some(*d);
        }
    }
    // World x and y cannot both be parallel to `a`, so `candidates` is never empty.
    let d = best.unwrap_or_else(Vec3::x);
    let fingertips = a.cross(&d);
    let sign = [-fingertips.z, fingertips.y, fingertips.x]
        .into_iter()
        .find(|c| c.abs() > ALIGN_TIE)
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

/// How far (m) above the support of a side-grasped object the hand's lowest point stays
/// ([`clearance_lift`]).
pub const SUPPORT_CLEARANCE: f64 = 0.01;
/// How far (m) below an object's top the tool origin of a side grasp stays, so that the fingers
/// still close on the object ([`clearance_lift`]).
pub const GRIP_MARGIN: f64 = 0.02;
/// An approach counts as from the side when it is within 60° of horizontal.
const SIDE: f64 = 0.5;

/// How much higher (m) than the lowest clear hold the highest allowed one must be for expansion
/// to offer it as a further variant of a roll (after every lowest hold).
pub const HIGHER_HOLD: f64 = 0.003;

/// How far (m) the fingers closing in a grasp from above stay above the support of what they
/// grasp ([`clearance_lift`]): the arm is still while they close, so less than the hand's
/// [`SUPPORT_CLEARANCE`] during arm motions.
pub const SWEEP_CLEARANCE: f64 = 0.005;
/// How far (m) below the top of an object grasped from above the closed fingers still reach,
/// at the least, so that they close on it ([`clearance_lift`]).
pub const TOP_GRIP: f64 = 0.005;

/// How far (m) to raise a grasp of an object along world +z, per roll, so that the hand stays
/// clear of the support under the object. `open` is the open hand (points and radii in the tool
/// frame), `sweep` the same over its closing from the open posture to the grasp's, `closed` at
/// the grasp posture (all three the open hand's envelope, for a hand without finger kinematics).
///
/// - **From the side** (within 60° of horizontal): the open hand's lowest point (`open`, moving
///   with the arm) stays [`SUPPORT_CLEARANCE`] above the object's lowest point, the closing
///   fingers' [`SWEEP_CLEARANCE`] (where the support it stands on
///   is at the grasp and the one it lands on at a place); a hold at most [`GRIP_MARGIN`] below
///   the object's top. Where along its height a side grasp holds is left free by the program,
///   and this is the lowest hold that clears.
/// - **From above**: the grasp type fixes the depth, but fingers that close past the tool
///   origin (a power grasp's sweep reaches 36 mm beyond it) would sweep into the support of a
///   flat object: the grasp is raised so that the closing fingers stay [`SWEEP_CLEARANCE`]
///   above the object's lowest point, as long as the closed fingers still reach [`TOP_GRIP`]
///   below its top.
/// - **From below**: as the rule places it.
///
/// `Some(0.0)` when the grasp as the rule places it already clears, `Some(h)` the smallest raise
/// that does, `None` when no allowed raise does.
pub fn clearance_lift(
    grasp: &Pose,
    rolls: &[f64],
    hand: (&Points, &Points, &Points),
    shape: &Shape,
    world_from_object: &Pose,
) -> Vec<Option<f64>> {
    lift_range(grasp, rolls, hand, shape, world_from_object)
        .into_iter()
        .map(|r| r.map(|(lowest, _)| lowest))
        .collect()
}

/// As [`clearance_lift`], with the highest allowed raise as well: `Some((lowest, highest))`.
/// `highest` is the raise at which the hold reaches its limit ([`GRIP_MARGIN`] below the top
/// from the side, the closed fingers [`TOP_GRIP`] into the object from above), never below
/// `lowest`; from below both are 0. The hand's envelope does not see the arm: a wrist lower
/// than the hand may need a higher hold than the lowest one that clears the hand, which
/// expansion offers as a later variant ([`HIGHER_HOLD`]).
pub fn lift_range(
    grasp: &Pose,
    rolls: &[f64],
    (open, sweep, closed): (&Points, &Points, &Points),
    shape: &Shape,
    world_from_object: &Pose,
) -> Vec<Option<(f64, f64)>> {
    let up = Vec3::z();
    let approach = grasp.rotation * Vec3::z();
    let side = approach.dot(&up).abs() <= SIDE;
    let from_above = approach.dot(&up) < -SIDE;
    if sweep.is_empty() || !(side || from_above) {
        return vec![Some((0.0, 0.0)); rolls.len()];
    }
    let in_object = |v: Vec3| world_from_object.rotation.inverse() * v;
    let centre = world_from_object.translation.vector.z;
    let bottom = centre - ray_extent(shape, &in_object(-up));
    let top = centre + ray_extent(shape, &in_object(up));
    let tool_z = grasp.translation.vector.z;
    let reach = |points: &Points, down: &Vec3| {
        points
            .iter()
            .map(|(p, r)| p.dot(down) + r)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    rolls
        .iter()
        .map(|&roll| {
            let rotation = grasp.rotation * Quat::from_axis_angle(&Vec3::z_axis(), roll);
            let down = rotation.inverse() * -up;
            // The open hand moves with the arm (SUPPORT_CLEARANCE); the closing fingers move
            // with the arm still (SWEEP_CLEARANCE).
            let lift = (bottom + SUPPORT_CLEARANCE - (tool_z - reach(open, &down)))
                .max(bottom + SWEEP_CLEARANCE - (tool_z - reach(sweep, &down)))
                .max(0.0);
            let highest = if side {
                top - GRIP_MARGIN - tool_z
            } else {
                top - TOP_GRIP + reach(closed, &down) - tool_z
            };
            (lift == 0.0 || lift <= highest).then_some((lift, highest.max(lift)))
        })
        .collect()
}

/// The tilts (rad) a side grasp may take when the program's approach is blocked for a hand and
/// robot, in the order tried: the hand turned about the grasp point so that it comes from
/// above, by at most 20°, the approach path keeping its direction (issue 13's "small cone").
pub const TILTS: [f64; 3] = [0.0, 0.174_532_925_199_432_95, 0.349_065_850_398_865_9];

/// The tool-frame rotation that tilts the grasp pose `grasp` by `angle` (rad) about the
/// horizontal axis across its approach, so that the tool's +z points further down: identity for
/// `angle == 0` and for an approach within 60° of vertical (a grasp from above has no side to
/// tilt toward).
pub fn tilt(grasp: &Pose, angle: f64) -> Quat {
    let up = Vec3::z();
    let approach = grasp.rotation * Vec3::z();
    let across = up.cross(&approach);
    if angle == 0.0 || approach.dot(&up).abs() > SIDE || across.norm() < 1e-9 {
        return Quat::identity();
    }
    let axis = Unit::new_normalize(grasp.rotation.inverse() * across);
    Quat::from_axis_angle(&axis, angle)
}

#[cfg(test)]
mod lift_tests {
    use super::*;
    use lfoc_core::geometry::Translation3;

    /// A flat box on a table at z = 0, grasped from above at its centre (z = 0.015).
    fn from_above() -> (Pose, Shape, Pose) {
        let at = Pose::from_parts(
            Translation3::new(0.0, 0.0, 0.015),
            Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI),
        );
        let object = Pose::from_parts(Translation3::new(0.0, 0.0, 0.015), Quat::identity());
        let shape = Shape::Box {
            size: Vec3::new(0.08, 0.05, 0.03),
        };
        (at, shape, object)
    }

    /// The open hand, behind the tool origin (its palm 3 cm above it).
    fn behind_open() -> [(Vec3, f64); 1] {
        [(Vec3::new(0.0, 0.0, -0.03), 0.0)]
    }

    /// Fingers that sweep 36 mm past the tool origin (along its +z, down here) raise a grasp
    /// from above until they stay `SWEEP_CLEARANCE` above the support; closed fingers that then
    /// no longer reach `TOP_GRIP` into the object give no grasp.
    #[test]
    fn a_grasp_from_above_keeps_the_closing_fingers_above_the_support() {
        let (grasp, shape, object) = from_above();
        let sweep = [
            (Vec3::new(0.0, 0.0, 0.036), 0.0),
            (Vec3::new(0.0, 0.0, -0.1), 0.0),
        ];
        let closed = [(Vec3::new(0.0, 0.0, 0.019), 0.0)];
        let lift = clearance_lift(
            &grasp,
            &[0.0],
            (&behind_open(), &sweep, &closed),
            &shape,
            &object,
        );
        let expected = 0.036 - 0.015 + SWEEP_CLEARANCE;
        assert!((lift[0].unwrap() - expected).abs() < 1e-12, "{lift:?}");
        // Closed fingers ending 5 mm past the tool: raised 2.6 cm they are 6 mm above the top.
        let short = [(Vec3::new(0.0, 0.0, 0.005), 0.0)];
        let lift = clearance_lift(
            &grasp,
            &[0.0],
            (&behind_open(), &sweep, &short),
            &shape,
            &object,
        );
        assert_eq!(lift, vec![None]);
        // Fingers that stay behind the tool origin need no raise.
        let behind = [(Vec3::new(0.0, 0.0, -0.01), 0.0)];
        let lift = clearance_lift(&grasp, &[0.0], (&behind, &behind, &behind), &shape, &object);
        assert_eq!(lift, vec![Some(0.0)]);
    }
}
