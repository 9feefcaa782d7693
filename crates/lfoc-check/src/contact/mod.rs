//! Contact states are a pure function `&ContactSet -> ContactState`: from the contacts of one
//! object with its environment (and any semantic constraints), the translation split
//! (m, d, c) with its class name, the rotation index (r_m, r_d, r_c), and the feasibility of a
//! given displacement. No spans and no AST: the checker calls this and attaches the spans.
//!
//! # Convention
//!
//! A [`Contact`] is a point `p` (world frame, m) and the unit outward normal `n` *of the
//! environment* there, pointing into the object: a cup on a table has `n = +z`. A small rigid
//! displacement is a twist `s = [ω; v]` (rad, m; `v` moves the body point at the world origin,
//! as in `geometry`). The contact point then moves by `v + ω × p`, and the contact holds or
//! separates iff `n · (v + ω × p) ≥ 0`, i.e. iff the contact's **row** `[p × n ; n]` has
//! `row · s ≥ 0` (lfo_theory.md §1.1). For a pure translation `d` the rows reduce to the normals:
//! the feasible translations are the cone `F = {d : N d ≥ 0}`.
//!
//! # Algorithm (lfo_theory.md §1.2–1.3)
//!
//! 1. **Validate and condition** (`ContactSet::new`). Non-finite points or normals and zero
//!    normals are errors carrying the numbers. Normals are normalised; normals within the APO
//!    duplicate angle (cosine > 1 − 1e-6, ≈ 1.4 mrad) of one another become one row, and rows
//!    within that angle of opposite are snapped to exactly opposite, so sensor noise neither
//!    makes a table a wedge nor two parallel guides a sliver. The 6-D rows are rewritten about
//!    the centroid `o` of the contact points with the moment part divided by their RMS spread
//!    `L` — `[(p − o) × n / L ; n]`, a change of twist coordinates that leaves ranks and cones
//!    unchanged but keeps the numbers O(1) wherever the scene is — then normalised and deduped
//!    the same way.
//! 2. **Rank** `r = rank N` by SVD (Givens-folded to 3×3, one-sided Jacobi); a singular value
//!    below 1e-6 · σ_max counts as zero. `m = 3 − r`.
//! 3. **Implicit equalities**: the rows with `nᵢ · d = 0` for every `d ∈ F`. Row `i` is one iff
//!    `−nᵢ` lies in the cone of the other rows (Farkas). Decided exactly, cheapest first:
//!    a row with an exact opposite (after snapping) is implicit; if the sum of the rows is a
//!    feasible direction, every row it lifts is not; each remaining row gets a Lawson–Hanson
//!    NNLS solve `min ‖Σ λⱼ nⱼ + nᵢ‖, λ ≥ 0`: a residual ≤ 1e-6 means implicit, and then every
//!    row with `λⱼ > 0` is implicit too; otherwise the negated residual is a feasible `d` with
//!    `nᵢ · d > 0` (KKT), which also proves every other row it lifts non-implicit. So a set
//!    needs few solves, not one per row. If NNLS gives up (dependent columns, iteration cap)
//!    the row falls back to the LP of `lp.rs` (`max nᵢ · d  s.t.  N d ≥ 0, ‖d‖∞ ≤ 1`; implicit
//!    iff the optimum ≤ 1e-6). The tests check both methods agree on every test set.
//! 4. `c = rank N_eq` (same absolute singular-value threshold as step 2, so `c ≤ r`),
//!    `d = r − c`; the class is named `(3−c)d-{s,a,b,c}[d]` ([`TranslationClass`]).
//! 5. **Rotation**: the same split of the k×6 rows gives `M6` (null space), `D6` (pointed part)
//!    and `C6 = rank A_eq`; then `r_m = M6 − m`, `r_c = C6 − c`, `r_d = 3 − r_m − r_c` (APO). When
//!    a coupled rotation escapes a pure-translation constraint (two single-point guides at
//!    offset positions) APO's `r_c` goes negative; we clamp it to 0 and the escaped direction
//!    counts as rotational detaching.
//!
//! Semantic constraints ([`SemanticConstraint`]) are extra rows with the same math. Whether a
//! set *over-constrains* its object (solids interpenetrate) cannot be read from points and
//! normals — a ring on a peg and two flipped guide normals give the same rows — so `shapes`,
//! which knows the solids, reports interference with the depth.
//!
//! # Example
//!
//! A box resting on a table (four corners, `n = +z`) is 3d-a with rotation (1, 2, 0): it may
//! slide in x and y and turn about z, lift or tilt off, and `d = −z` violates all four
//! contacts by `|d|`. In a room corner (floor and two walls) it is 3d-c, rotation (0, 3, 0).

mod class;
mod cone;
mod error;
mod index;
mod lp;
pub(crate) mod polygon;
mod query;
mod semantic;
pub mod shapes;

pub use class::{ContactState, RotationIndex, TranslationClass, TranslationIndex, UnknownClass};
pub use error::ContactError;
pub use index::{contact_state, contact_state_with, rotation_index, translation_index, ConeMethod};
pub use query::{DisplacementReport, Effect, RowEffect, Twist, FEASIBILITY_TOL};
pub use semantic::{SemanticConstraint, JOINT_STOP_TOL};

use cone::V;
use lfoc_core::geometry::{is_finite3, Unit, Vec3, Vector6};

/// One point contact of the object with its environment (see the module doc for the sign).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point, world frame, metres.
    pub point: Vec3,
    /// Outward unit normal of the environment surface, pointing into the object.
    pub normal: Unit<Vec3>,
}

impl Contact {
    /// A contact from any normal vector: normalised when it is finite and non-zero, otherwise
    /// kept as given so that `ContactSet::new` can report it with its numbers.
    pub fn new(point: Vec3, normal: Vec3) -> Contact {
        let length = normal.norm();
        let normal = if length.is_finite() && length > 0.0 {
            Unit::new_unchecked(normal / length)
        } else {
            Unit::new_unchecked(normal)
        };
        Contact { point, normal }
    }

    /// This contact's row `[p × n ; n]`.
    pub fn row(&self) -> Vector6<f64> {
        let (m, n) = (self.point.cross(&self.normal), self.normal.into_inner());
        Vector6::new(m.x, m.y, m.z, n.x, n.y, n.z)
    }
}

/// Where a row of the inequality system came from: `Contact(i)` is the i-th contact given to
/// `ContactSet::new`, `Semantic(j)` the j-th semantic constraint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RowSource {
    Contact(usize),
    Semantic(usize),
}

/// One inequality `moment · ω + force · v ≥ 0` in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub source: RowSource,
    pub moment: Vec3,
    pub force: Vec3,
}

/// A validated set of contacts and semantic constraints of one object, with the conditioned
/// rows the indices are computed from. Invariants: every contact is finite with a unit normal;
/// `normals` and `twists` are unit, pairwise distinct, opposites exact.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactSet {
    contacts: Vec<Contact>,
    semantic: Vec<SemanticConstraint>,
    rows: Vec<Row>,
    /// Distinct translation rows (unit force parts of all rows that have one).
    pub(crate) normals: Vec<V<3>>,
    /// Distinct normals of the physical contacts only (what can carry weight).
    pub(crate) physical_normals: Vec<V<3>>,
    /// Distinct conditioned 6-D rows, and those of the physical contacts only.
    pub(crate) twists: Vec<V<6>>,
    pub(crate) physical_twists: Vec<V<6>>,
    /// The conditioning `[(p − o) × n / L ; n]`: origin `o` (world, m) and scale `L` (m).
    pub(crate) origin: Vec3,
    pub(crate) scale: f64,
    merged: usize,
}

impl ContactSet {
    /// A set of physical contacts only.
    pub fn new(contacts: &[Contact]) -> Result<ContactSet, ContactError> {
        ContactSet::with_semantic(contacts, &[])
    }

    /// Physical contacts plus semantic constraints.
    pub fn with_semantic(
        contacts: &[Contact],
        semantic: &[SemanticConstraint],
    ) -> Result<ContactSet, ContactError> {
        let contacts = validate(contacts)?;
        let mut rows: Vec<Row> = contacts
            .iter()
            .enumerate()
            .map(|(i, c)| Row {
                source: RowSource::Contact(i),
                moment: c.point.cross(&c.normal),
                force: c.normal.into_inner(),
            })
            .collect();
        rows.reserve(4 * semantic.len());
        for (j, constraint) in semantic.iter().enumerate() {
            for (moment, force) in constraint.rows(j)? {
                let source = RowSource::Semantic(j);
                rows.push(Row {
                    source,
                    moment,
                    force,
                });
            }
        }
        let (origin, scale) = conditioning(&contacts);
        let is_physical = |row: &&Row| matches!(row.source, RowSource::Contact(_));
        let unit_force = |row: &Row| {
            let f = row.force;
            (f.norm() > 1e-12).then(|| f.normalize())
        };
        let condition = |row: &Row| {
            let m = (row.moment - origin.cross(&row.force)) / scale;
            let f = row.force;
            V::<6>::new(m.x, m.y, m.z, f.x, f.y, f.z).normalize()
        };
        let (normals, _) = cone::distinct(&rows.iter().filter_map(unit_force).collect::<Vec<_>>());
        let (twists, merged) = cone::distinct(&rows.iter().map(condition).collect::<Vec<_>>());
        let (physical_normals, physical_twists) = if semantic.is_empty() {
            (normals.clone(), twists.clone())
        } else {
            let forces: Vec<_> = rows
                .iter()
                .filter(is_physical)
                .filter_map(unit_force)
                .collect();
            let wrenches: Vec<_> = rows.iter().filter(is_physical).map(condition).collect();
            (cone::distinct(&forces).0, cone::distinct(&wrenches).0)
        };
        Ok(ContactSet {
            contacts,
            semantic: semantic.to_vec(),
            rows,
            normals,
            physical_normals,
            twists,
            physical_twists,
            origin,
            scale,
            merged,
        })
    }

    /// The contacts as given (normals normalised), indexed as in [`RowSource::Contact`].
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    pub fn semantic(&self) -> &[SemanticConstraint] {
        &self.semantic
    }

    /// Every row of the inequality system, in input order (contacts, then semantic rows).
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// How many rows repeated another one (the same contact given twice, to the cosine rule
    /// of the 6-D rows) and were merged; the checker may warn about them.
    pub fn merged_duplicates(&self) -> usize {
        self.merged
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

/// Check every contact and return them with exactly unit normals.
fn validate(contacts: &[Contact]) -> Result<Vec<Contact>, ContactError> {
    contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (p, n) = (c.point, c.normal.into_inner());
            if !is_finite3(&p) {
                return Err(ContactError::NonFinitePoint {
                    contact: i,
                    point: [p.x, p.y, p.z],
                });
            }
            if !is_finite3(&n) {
                return Err(ContactError::NonFiniteNormal {
                    contact: i,
                    normal: [n.x, n.y, n.z],
                });
            }
            let length = n.norm();
            if length <= 1e-9 {
                return Err(ContactError::ZeroNormal {
                    contact: i,
                    normal: [n.x, n.y, n.z],
                    length,
                });
            }
            Ok(Contact {
                point: p,
                normal: Unit::new_unchecked(n / length),
            })
        })
        .collect()
}

/// The centroid of the contact points and their RMS distance from it (1 m when there are no
/// contacts or they all coincide, where any scale will do).
fn conditioning(contacts: &[Contact]) -> (Vec3, f64) {
    if contacts.is_empty() {
        return (Vec3::zeros(), 1.0);
    }
    let k = contacts.len() as f64;
    let origin = contacts.iter().map(|c| c.point).sum::<Vec3>() / k;
    let spread = (contacts
        .iter()
        .map(|c| (c.point - origin).norm_squared())
        .sum::<f64>()
        / k)
        .sqrt();
    (origin, if spread > 1e-9 { spread } else { 1.0 })
}
