//! Semantic constraints as virtual contacts (lfo_theory.md §1.5): common-sense rules such as
//! "keep the cup upright" are rows `[moment; force]` of the same inequality system as the
//! physical contacts, so the same indices and feasibility queries apply to them.
//!
//! - `KeepUpright { up }` forbids rotation about the two axes perpendicular to `up`: four
//!   pure-rotation rows `[±e₁; 0]`, `[±e₂; 0]`. A free object that must stay upright is
//!   3d-s with rotation index (1, 0, 2): it may turn only about `up`.
//! - `StayOnSurface { point, normal }` keeps the object on a surface (wiping): the contact row
//!   and its opposite, so the object may slide along the surface but neither lift off nor
//!   press in. Together with the object's real contact on that surface it makes 2d-s.
//! - `Virtual { moment, force }` is any one row, for task signatures written as data.
//! - `Prismatic { axis, position, travel }` and `Revolute { axis, origin, angle, lower, upper }`
//!   are a joint as virtual rows, for an articulated fixture whose solids the checker does not
//!   model (it knows the joint, not the rails or the pin; `shapes::drawer_in_rails` and
//!   `shapes::door_on_hinge` give the same classes from the solids). Every twist but the joint's
//!   own is blocked by an opposed pair of rows; at a stop one more row lets the joint move only
//!   away from it. A prismatic joint blocks the three rotations (`[±eᵢ; 0]`) and the two
//!   translations across `axis` (`[0; ±u]`, `[0; ±w]`): 1d-s between its stops, 1d-a at one,
//!   rotation (0, 0, 3). A revolute joint blocks the translations of its pin point `o`
//!   (the contact-style rows `[o × f; f]`, `f ∈ {±a, ±u, ±w}`) and the rotations across the axis
//!   (`[±u; 0]`, `[±w; 0]`), which leaves exactly the hinge twist `h = [a; o × a]`; the stops are
//!   `±h`: 0d with rotation (1, 0, 2) between them, (0, 1, 2) at one.

use super::error::ContactError;
use lfoc_core::geometry::{is_finite3, Unit, Vec3};

#[derive(Clone, Debug, PartialEq)]
pub enum SemanticConstraint {
    /// Keep the object's `up` axis (world frame) where it is.
    KeepUpright { up: Unit<Vec3> },
    /// Stay on the surface through `point` (world, m) with outward normal `normal`.
    StayOnSurface { point: Vec3, normal: Unit<Vec3> },
    /// One row `[moment; force]`: allowed twists `s = [ω; v]` satisfy `moment·ω + force·v ≥ 0`.
    Virtual { moment: Vec3, force: Vec3 },
    /// A prismatic joint along `axis` (world) at `position ∈ [0, travel]` (m).
    Prismatic {
        axis: Unit<Vec3>,
        position: f64,
        travel: f64,
    },
    /// A revolute joint about `axis` through `origin` (world, m) at `angle ∈ [lower, upper]`
    /// (rad).
    Revolute {
        axis: Unit<Vec3>,
        origin: Vec3,
        angle: f64,
        lower: f64,
        upper: f64,
    },
}

/// A joint position within this (m or rad) of a stop is at the stop.
pub const JOINT_STOP_TOL: f64 = 1e-9;

impl SemanticConstraint {
    /// The rows `(moment, force)` this constraint adds, in world coordinates, after checking
    /// its vectors. `index` is its position in the constraint list, for the error.
    pub(crate) fn rows(&self, index: usize) -> Result<Vec<(Vec3, Vec3)>, ContactError> {
        let check = |what: &'static str, v: &Vec3, may_be_zero: bool| {
            if is_finite3(v) && (may_be_zero || v.norm() > 1e-9) {
                Ok(())
            } else {
                Err(ContactError::BadSemantic {
                    index,
                    what,
                    value: [v.x, v.y, v.z],
                })
            }
        };
        match self {
            SemanticConstraint::KeepUpright { up } => {
                check("up axis", up, false)?;
                let up = up.into_inner().normalize();
                let (e1, e2) = perpendicular_pair(&up);
                let zero = Vec3::zeros();
                Ok(vec![(e1, zero), (-e1, zero), (e2, zero), (-e2, zero)])
            }
            SemanticConstraint::StayOnSurface { point, normal } => {
                check("point", point, true)?;
                check("normal", normal, false)?;
                let n = normal.into_inner().normalize();
                Ok(vec![(point.cross(&n), n), (point.cross(&-n), -n)])
            }
            SemanticConstraint::Virtual { moment, force } => {
                check("moment", moment, true)?;
                check("force", force, true)?;
                if moment.norm() + force.norm() <= 1e-9 {
                    return Err(ContactError::BadSemantic {
                        index,
                        what: "row",
                        value: [0.0, 0.0, 0.0],
                    });
                }
                Ok(vec![(*moment, *force)])
            }
            SemanticConstraint::Prismatic {
                axis,
                position,
                travel,
            } => {
                check("axis", axis, false)?;
                joint_range(index, *position, 0.0, *travel)?;
                let a = axis.into_inner().normalize();
                let (u, w) = perpendicular_pair(&a);
                let zero = Vec3::zeros();
                let mut rows = Vec::with_capacity(12);
                for f in [u, -u, w, -w] {
                    rows.push((zero, f));
                }
                for e in [Vec3::x(), Vec3::y(), Vec3::z()] {
                    rows.extend([(e, zero), (-e, zero)]);
                }
                if *position <= JOINT_STOP_TOL {
                    rows.push((zero, a));
                }
                if *position >= travel - JOINT_STOP_TOL {
                    rows.push((zero, -a));
                }
                Ok(rows)
            }
            SemanticConstraint::Revolute {
                axis,
                origin,
                angle,
                lower,
                upper,
            } => {
                check("axis", axis, false)?;
                check("origin", origin, true)?;
                joint_range(index, *angle, *lower, *upper)?;
                let a = axis.into_inner().normalize();
                let (u, w) = perpendicular_pair(&a);
                let zero = Vec3::zeros();
                let mut rows = Vec::with_capacity(12);
                for f in [a, -a, u, -u, w, -w] {
                    rows.push((origin.cross(&f), f));
                }
                for e in [u, -u, w, -w] {
                    rows.push((e, zero));
                }
                let hinge = (a, origin.cross(&a));
                if *angle <= lower + JOINT_STOP_TOL {
                    rows.push(hinge);
                }
                if *angle >= upper - JOINT_STOP_TOL {
                    rows.push((-hinge.0, -hinge.1));
                }
                Ok(rows)
            }
        }
    }
}

/// A joint's position must be finite and within its (finite, ordered) range, to the stop
/// tolerance.
fn joint_range(index: usize, position: f64, lower: f64, upper: f64) -> Result<(), ContactError> {
    let ordered = lower.is_finite() && upper.is_finite() && lower <= upper;
    let inside = position >= lower - JOINT_STOP_TOL && position <= upper + JOINT_STOP_TOL;
    if ordered && position.is_finite() && inside {
        Ok(())
    } else {
        Err(ContactError::JointOutOfRange {
            index,
            position,
            lower,
            upper,
        })
    }
}

/// Two unit vectors completing `n` (unit) to a right-handed orthonormal frame, chosen
/// deterministically from the world axis least aligned with `n`.
pub(crate) fn perpendicular_pair(n: &Vec3) -> (Vec3, Vec3) {
    let helper = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vec3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vec3::y()
    } else {
        Vec3::z()
    };
    let e1 = helper.cross(n).normalize();
    let e2 = n.cross(&e1);
    (e1, e2)
}
