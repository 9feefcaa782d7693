//! Feasibility queries on a contact set: what a given displacement does to each contact, the
//! maintaining subspace, whether the contacts can carry the object's weight, and the nearest
//! allowed detaching direction for a help line.
//!
//! A row's **rate** for a twist `s` is `row · s`; for a pure translation `d` of a contact it is
//! `n · d`, the distance (m) the contact point moves out of the surface (negative: into it). A
//! row is *violated* when its rate is below `−ε`, *kept* when `|rate| ≤ ε`, *broken* (the
//! contact detaches) when above `ε`, with `ε = 1e-6 · (|moment|·|ω| + |force|·|v|)`: APO's 1e-6
//! made relative to the size of the displacement, so a 1 mm and a 1 m push are judged alike.
//!
//! **Support** is judged friction-free, because the scene carries no friction coefficients:
//! the weight can be carried iff some non-negative contact forces along the normals balance it.
//! `gravity_resisted` asks this of the forces only (`+z ∈ cone{nᵢ}`, DESIGN.md §4); a box on a
//! 10° ramp is therefore unsupported (it would slide). `gravity_resisted_at` also balances the
//! moment about the centre of mass (the wrench `[c × z; z]` in the cone of the rows), so it
//! additionally rejects an object that would tip off an edge. Semantic rows never carry weight.

use super::cone::{self, CONE_TOL, V};
use super::index::{self, ConeMethod};
use super::{ContactError, ContactSet, RowSource};
use lfoc_core::geometry::{is_finite3, Unit, Vec3};

/// A row rate within `FEASIBILITY_TOL ·` the size of the displacement of zero counts as zero
/// (APO's 1e-6, relative; about 0.06° for unit vectors).
pub const FEASIBILITY_TOL: f64 = 1e-6;

/// A small rigid displacement `[ω; v]`: rotation vector (rad) and the displacement (m) of the
/// body point at the world origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Twist {
    pub angular: Vec3,
    pub linear: Vec3,
}

impl Twist {
    pub fn translation(d: Vec3) -> Twist {
        Twist {
            angular: Vec3::zeros(),
            linear: d,
        }
    }

    /// A rotation by `angle` (rad) about the line through `point` (world, m) along `axis`.
    pub fn rotation_about(axis: &Unit<Vec3>, point: &Vec3, angle: f64) -> Twist {
        let angular = axis.into_inner() * angle;
        Twist {
            angular,
            linear: -angular.cross(point),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Effect {
    /// The displacement pushes into this contact (or breaks this semantic rule).
    Violates,
    /// The contact is kept: it neither separates nor penetrates.
    Keeps,
    /// The contact separates: the displacement detaches it.
    Breaks,
}

/// What a displacement does to one row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RowEffect {
    pub source: RowSource,
    /// `row · s`: for a translation of a contact, metres out of (+) or into (−) the surface.
    pub rate: f64,
    pub effect: Effect,
}

/// The effect of one displacement on every row that can constrain it, in row order.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplacementReport {
    pub rows: Vec<RowEffect>,
}

impl DisplacementReport {
    pub fn is_feasible(&self) -> bool {
        self.rows.iter().all(|r| r.effect != Effect::Violates)
    }

    pub fn keeps(&self) -> bool {
        self.rows.iter().all(|r| r.effect == Effect::Keeps)
    }

    pub fn detaches(&self) -> bool {
        self.is_feasible() && self.rows.iter().any(|r| r.effect == Effect::Breaks)
    }

    pub fn with_effect(&self, effect: Effect) -> impl Iterator<Item = &RowEffect> {
        self.rows.iter().filter(move |r| r.effect == effect)
    }

    /// The deepest violation (the first of equals), for the primary message of a diagnostic.
    pub fn worst_violation(&self) -> Option<&RowEffect> {
        self.with_effect(Effect::Violates)
            .fold(None, |worst: Option<&RowEffect>, r| match worst {
                Some(w) if w.rate <= r.rate => Some(w),
                _ => Some(r),
            })
    }
}

const AXES: [Vec3; 6] = [
    Vec3::new(1.0, 0.0, 0.0),
    Vec3::new(-1.0, 0.0, 0.0),
    Vec3::new(0.0, 1.0, 0.0),
    Vec3::new(0.0, -1.0, 0.0),
    Vec3::new(0.0, 0.0, 1.0),
    Vec3::new(0.0, 0.0, -1.0),
];

impl ContactSet {
    /// What the twist `s` does to every row. Rows that cannot constrain it (a pure-rotation
    /// semantic row under a translation) are left out.
    pub fn report(&self, s: &Twist) -> Result<DisplacementReport, ContactError> {
        if !is_finite3(&s.angular) || !is_finite3(&s.linear) {
            let (w, v) = (s.angular, s.linear);
            return Err(ContactError::NonFiniteDisplacement {
                value: [w.x, w.y, w.z, v.x, v.y, v.z],
            });
        }
        let (w, v) = (s.angular.norm(), s.linear.norm());
        let rows = self
            .rows()
            .iter()
            .filter(|row| {
                row.moment.norm() * w + row.force.norm() * v > 0.0 || (w == 0.0 && v == 0.0)
            })
            .map(|row| {
                let rate = row.moment.dot(&s.angular) + row.force.dot(&s.linear);
                let tol = FEASIBILITY_TOL * (row.moment.norm() * w + row.force.norm() * v);
                let effect = if rate < -tol {
                    Effect::Violates
                } else if rate > tol {
                    Effect::Breaks
                } else {
                    Effect::Keeps
                };
                RowEffect {
                    source: row.source,
                    rate,
                    effect,
                }
            })
            .collect();
        Ok(DisplacementReport { rows })
    }

    /// What the translation `d` (world, m) does to every contact.
    pub fn translation_report(&self, d: &Vec3) -> Result<DisplacementReport, ContactError> {
        self.report(&Twist::translation(*d))
    }

    /// `N d ≥ 0` within tolerance. A non-finite `d` is not feasible.
    pub fn is_feasible(&self, d: &Vec3) -> bool {
        self.translation_report(d).is_ok_and(|r| r.is_feasible())
    }

    /// Feasible and breaks at least one contact (`N d ≥ 0`, `N d ≠ 0`).
    pub fn detaches(&self, d: &Vec3) -> bool {
        self.translation_report(d).is_ok_and(|r| r.detaches())
    }

    /// Keeps every contact (`N d = 0`): `d` lies in the maintaining subspace.
    pub fn keeps(&self, d: &Vec3) -> bool {
        self.translation_report(d).is_ok_and(|r| r.keeps())
    }

    /// The distinct unit normals (translation rows, semantic ones included) that the
    /// translation `d` pushes into, in row order: empty iff `d` is feasible. For a message
    /// such as "n · d < 0 for the contact with the table". A non-finite `d` violates nothing
    /// (ask [`ContactSet::translation_report`] for the error).
    pub fn violated_by(&self, d: &Vec3) -> Vec<Vec3> {
        if !is_finite3(d) {
            return Vec::new();
        }
        let tol = FEASIBILITY_TOL * d.norm();
        self.normals
            .iter()
            .filter(|n| n.dot(d) < -tol)
            .copied()
            .collect()
    }

    /// The distinct unit normals of every row with a translation part (contacts first, then
    /// semantic rows), merged by the duplicate rule of the module doc.
    pub fn distinct_normals(&self) -> Vec<Vec3> {
        self.normals.clone()
    }

    pub fn is_feasible_twist(&self, s: &Twist) -> bool {
        self.report(s).is_ok_and(|r| r.is_feasible())
    }

    /// Can the physical contacts carry the weight, friction-free, forces only (`+z ∈ cone`)?
    pub fn gravity_resisted(&self) -> Result<bool, ContactError> {
        self.supports_along(&Vec3::z_axis())
    }

    /// Can the physical contacts push along `up` (forces only)?
    pub fn supports_along(&self, up: &Unit<Vec3>) -> Result<bool, ContactError> {
        if self.physical_normals.is_empty() {
            return Ok(false);
        }
        index::in_cone(&self.physical_normals, &up.into_inner())
    }

    /// Can the physical contacts hold the object still under gravity, forces and moments, with
    /// its centre of mass at `centre_of_mass` (world, m)? Friction-free.
    pub fn gravity_resisted_at(&self, centre_of_mass: &Vec3) -> Result<bool, ContactError> {
        if !is_finite3(centre_of_mass) {
            let c = centre_of_mass;
            return Err(ContactError::NonFiniteShape {
                what: "centre of mass",
                value: [c.x, c.y, c.z],
            });
        }
        if self.physical_twists.is_empty() {
            return Ok(false);
        }
        let z = Vec3::z();
        let m = (centre_of_mass - self.origin).cross(&z) / self.scale;
        let wrench = V::<6>::new(m.x, m.y, m.z, z.x, z.y, z.z).normalize();
        index::in_cone(&self.physical_twists, &wrench)
    }

    /// An orthonormal basis of the maintaining translations (`N d = 0`), world frame.
    pub fn maintaining_translations(&self) -> Vec<Unit<Vec3>> {
        cone::svd_of_rows(&self.normals)
            .null_space()
            .into_iter()
            .map(Unit::new_normalize)
            .collect()
    }

    /// A basis of the maintaining twists (every row kept), converted back to world twists:
    /// for a door on its hinge, the rotation about the hinge line.
    pub fn maintaining_twists(&self) -> Vec<Twist> {
        cone::svd_of_rows(&self.twists)
            .null_space()
            .into_iter()
            .map(|s| {
                let angular = Vec3::new(s[0], s[1], s[2]) / self.scale;
                let shifted = Vec3::new(s[3], s[4], s[5]);
                Twist {
                    angular,
                    linear: shifted - angular.cross(&self.origin),
                }
            })
            .collect()
    }

    /// The feasible translation nearest to `d` (its projection onto `{N d ≥ 0}`), or `None`
    /// when `d` is not finite or the projection did not converge.
    pub fn nearest_feasible(&self, d: &Vec3) -> Option<Vec3> {
        if !is_finite3(d) {
            return None;
        }
        let polar: Vec<V<3>> = self.normals.iter().map(|n| -n).collect();
        let fit = cone::nnls(&polar, None, d);
        fit.converged.then_some(fit.residual)
    }

    /// The feasible detaching direction nearest to `d`: the projection of `d` when it detaches,
    /// otherwise the direction that lifts every contact that can be lifted (e.g. `+z` for a box
    /// on a table and `d = −z`). `None` when no translation detaches (d = 0 classes).
    pub fn nearest_detaching(&self, d: &Vec3) -> Option<Unit<Vec3>> {
        let projected = self.nearest_feasible(d)?;
        if projected.norm() > CONE_TOL * d.norm() && self.detaches(&projected) {
            return Some(Unit::new_normalize(projected));
        }
        let implicit = index::implicit_rows(&self.normals, ConeMethod::ActiveSet).ok()?;
        let lift: Vec3 = self
            .normals
            .iter()
            .zip(&implicit)
            .filter(|(_, &e)| !e)
            .map(|(n, _)| *n)
            .sum();
        let direction = self.nearest_feasible(&lift)?;
        (direction.norm() > CONE_TOL && self.detaches(&direction))
            .then(|| Unit::new_normalize(direction))
    }

    /// Of the six world axis directions, the feasible detaching one closest in angle to `d`
    /// (ties: the first of +x, −x, +y, −y, +z, −z), for a help line such as "try `up`".
    pub fn nearest_detaching_axis(&self, d: &Vec3) -> Option<Unit<Vec3>> {
        let mut best: Option<(f64, Vec3)> = None;
        for axis in AXES {
            if !self.detaches(&axis) {
                continue;
            }
            let score = axis.dot(d);
            match best {
                Some((b, _)) if score <= b + 1e-12 => {}
                _ => best = Some((score, axis)),
            }
        }
        best.map(|(_, axis)| Unit::new_unchecked(axis))
    }
}
