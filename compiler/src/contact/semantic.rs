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

use super::error::ContactError;
use crate::geometry::{is_finite3, Unit, Vec3};

#[derive(Clone, Debug, PartialEq)]
pub enum SemanticConstraint {
    /// Keep the object's `up` axis (world frame) where it is.
    KeepUpright { up: Unit<Vec3> },
    /// Stay on the surface through `point` (world, m) with outward normal `normal`.
    StayOnSurface { point: Vec3, normal: Unit<Vec3> },
    /// One row `[moment; force]`: allowed twists `s = [ω; v]` satisfy `moment·ω + force·v ≥ 0`.
    Virtual { moment: Vec3, force: Vec3 },
}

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
        }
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
