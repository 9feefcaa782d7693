//! Feasible-displacement math: a set of contacts becomes the (maintaining, detaching,
//! constraining) split of the translations, one of the 10 translation classes, and the rotation
//! index. Pure math: no spans, no names; errors carry numbers (STYLE.md 6).
//!
//! **The model** (lfo_theory.md §1). A contact is a point `p` on the object and the outward
//! normal `n` of the environment there, both in the world frame (m). A small twist `s = [ω; v]`
//! of the object (rotation first, then the velocity of the point at the world origin) keeps or
//! breaks the contact when the row `a = [p × n; n]` gives `a · s ≥ 0`, and penetrates when
//! `a · s < 0`. Joints and semantic constraints (keep upright) are rows of the same kind
//! ([`Row`]), so one analysis serves physical and virtual constraints.
//!
//! **Translations.** Stack the translation parts `n` of the rows as `N` (k × 3). The feasible
//! translations are the cone `F = {v : N v ≥ 0}`. With `r = rank N`:
//! 1. `m = 3 − r` maintaining directions (both `±v` keep every contact);
//! 2. the implicit equalities `N_eq` are the rows with `n_i · v = 0` on all of `F`; by Farkas'
//!    lemma row `i` is one exactly when `−n_i` is a non-negative combination of the other rows,
//!    which [`cone::in_cone`] decides exactly (non-negative least squares);
//! 3. `c = rank N_eq` constraining directions, `d = r − c` detaching ones;
//! 4. the class is named `(3 − c)d-<s|a|b|c>` by `d = 0, 1, 2, 3`, and `0d` when `c = 3`.
//!
//! **Rotations.** The same procedure on the full 6-D rows gives `(M6, D6, C6)`; the rotation
//! index is `r_m = M6 − t_m`, `r_c = C6 − t_c`, `r_d = 3 − r_m − r_c` (APO `DisplacementIndex`).
//!
//! **Tolerances.** Ranks: a singular value below `1e-6 σ_max` is zero (APO). Cone membership:
//! residual below [`cone::CONE_TOLERANCE`] on unit rows. Feasibility of a unit displacement:
//! `n · d ≥ −`[`FEASIBILITY_TOLERANCE`]; it detaches a contact when `n · d >` the same tolerance.
//! Rows closer than `1 − 1e-6` in cosine are one row (APO's duplicate rule).

pub mod cone;

use crate::geometry::Vec3;

/// `n · d` within this of zero counts as zero for unit `n` and unit `d` (about 0.06°).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-6;

/// A point contact in the world frame: `point` on the object (m) and the outward `normal` of
/// the environment there (pointing into the object; need not be unit, must not be zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    pub point: Vec3,
    pub normal: Vec3,
}

/// One constraint row `[ω-part; v-part]` on twists: `row · s ≥ 0` is allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub rotation: Vec3,
    pub translation: Vec3,
}

impl Row {
    /// The row of a contact: `[p × n; n]`, with `n` normalised.
    pub fn of_contact(c: &Contact) -> Row {
        let n = c.normal.normalize();
        Row {
            rotation: c.point.cross(&n),
            translation: n,
        }
    }

    fn as_vec6(&self) -> Vec<f64> {
        vec![
            self.rotation.x,
            self.rotation.y,
            self.rotation.z,
            self.translation.x,
            self.translation.y,
            self.translation.z,
        ]
    }
}

/// Why a set of contacts cannot be analysed. Data only; the checker words it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContactError {
    #[error("contact {index}: a coordinate is not finite (point {point:?}, normal {normal:?})")]
    NotFinite {
        index: usize,
        point: [f64; 3],
        normal: [f64; 3],
    },
    #[error("contact {index}: the normal has length {length:e}, too short to have a direction")]
    ZeroNormal { index: usize, length: f64 },
}

/// A validated set of constraint rows. Invariant: every row is finite, and every translation
/// part that is not zero has unit length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Constraints {
    rows: Vec<Row>,
}

/// The shortest normal accepted, in the units of the normal (unit normals are expected).
const MIN_NORMAL: f64 = 1e-9;

impl Constraints {
    /// No constraint: an object held in free space.
    pub fn free() -> Constraints {
        Constraints::default()
    }

    /// The rows of contacts, after checking that every number is finite and every normal has
    /// a direction.
    pub fn from_contacts(contacts: &[Contact]) -> Result<Constraints, ContactError> {
        let mut out = Constraints::free();
        for (index, c) in contacts.iter().enumerate() {
            let finite = c.point.iter().chain(c.normal.iter()).all(|x| x.is_finite());
            if !finite {
                return Err(ContactError::NotFinite {
                    index,
                    point: [c.point.x, c.point.y, c.point.z],
                    normal: [c.normal.x, c.normal.y, c.normal.z],
                });
            }
            let length = c.normal.norm();
            if length < MIN_NORMAL {
                return Err(ContactError::ZeroNormal { index, length });
            }
            out.rows.push(Row::of_contact(c));
        }
        Ok(out)
    }

    /// Add general rows (joints, semantic constraints). Rows with non-finite entries are
    /// rejected; a translation part is normalised when it is not zero.
    pub fn with_rows(mut self, rows: &[Row]) -> Result<Constraints, ContactError> {
        let base = self.rows.len();
        for (i, r) in rows.iter().enumerate() {
            let finite = r
                .rotation
                .iter()
                .chain(r.translation.iter())
                .all(|x| x.is_finite());
            if !finite {
                return Err(ContactError::NotFinite {
                    index: base + i,
                    point: [r.rotation.x, r.rotation.y, r.rotation.z],
                    normal: [r.translation.x, r.translation.y, r.translation.z],
                });
            }
            let length = r.translation.norm().max(r.rotation.norm());
            if length < MIN_NORMAL {
                return Err(ContactError::ZeroNormal {
                    index: base + i,
                    length,
                });
            }
            let mut row = *r;
            let t = row.translation.norm();
            if t >= MIN_NORMAL {
                row.translation /= t;
            } else {
                row.translation = Vec3::zeros();
            }
            self.rows.push(row);
        }
        Ok(self)
    }

    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The distinct unit translation normals (rows without a translation part drop out).
    pub fn normals(&self) -> Vec<Vec3> {
        let mut out: Vec<Vec3> = Vec::new();
        for r in &self.rows {
            if r.translation.norm() < MIN_NORMAL {
                continue;
            }
            if !out.iter().any(|n| n.dot(&r.translation) > 1.0 - 1e-6) {
                out.push(r.translation);
            }
        }
        out
    }

    /// The complete analysis: translation split and class, rotation index.
    pub fn analyse(&self) -> Analysis {
        let normals: Vec<Vec<f64>> = self.normals().iter().map(|n| vec![n.x, n.y, n.z]).collect();
        let translation = split(&normals, 3);
        let rows6 = distinct_unit_rows(&self.rows);
        let six = split(&rows6, 6);
        // M6 ≥ t_m and C6 ≥ t_c hold in exact arithmetic (a maintaining translation is a
        // maintaining twist); saturate so rounding can never make an index negative.
        let r_m = six
            .maintaining
            .saturating_sub(translation.maintaining)
            .min(3);
        let r_c = six
            .constraining
            .saturating_sub(translation.constraining)
            .min(3 - r_m);
        Analysis {
            translation,
            class: TranslationClass::of(translation),
            rotation: RotationIndex {
                maintaining: r_m,
                detaching: 3 - r_m - r_c,
                constraining: r_c,
            },
        }
    }

    /// The translation normals `n` with `n · d < −tol`: the contacts a displacement `d` would
    /// push into. Empty means `d` is feasible (`N d ≥ 0`).
    pub fn violated_by(&self, d: &Vec3) -> Vec<Vec3> {
        let d = unit_or_zero(d);
        self.normals()
            .into_iter()
            .filter(|n| n.dot(&d) < -FEASIBILITY_TOLERANCE)
            .collect()
    }

    /// True when `N d ≥ 0`.
    pub fn is_feasible(&self, d: &Vec3) -> bool {
        self.violated_by(d).is_empty()
    }

    /// True when `d` is feasible and leaves at least one contact (`N d ≥ 0`, `N d ≠ 0`).
    pub fn detaches(&self, d: &Vec3) -> bool {
        let d = unit_or_zero(d);
        self.is_feasible(&d)
            && self
                .normals()
                .iter()
                .any(|n| n.dot(&d) > FEASIBILITY_TOLERANCE)
    }

    /// True when `d` keeps every contact (`N d = 0`): it lies in the maintaining subspace.
    pub fn keeps(&self, d: &Vec3) -> bool {
        let d = unit_or_zero(d);
        self.normals()
            .iter()
            .all(|n| n.dot(&d).abs() <= FEASIBILITY_TOLERANCE)
    }

    /// True when gravity can be resisted: `+z` is in the cone of the translation normals, so
    /// contact forces (which push along the normals) can balance the weight.
    pub fn resists_gravity(&self) -> bool {
        let normals: Vec<Vec<f64>> = self.normals().iter().map(|n| vec![n.x, n.y, n.z]).collect();
        cone::in_cone(&normals, &[0.0, 0.0, 1.0])
    }
}

fn unit_or_zero(d: &Vec3) -> Vec3 {
    let n = d.norm();
    if n > 0.0 && n.is_finite() {
        d / n
    } else {
        Vec3::zeros()
    }
}

/// The 6-D rows scaled to unit length, duplicates removed (scaling a row by a positive factor
/// does not change the cone it defines).
fn distinct_unit_rows(rows: &[Row]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for r in rows {
        let v = r.as_vec6();
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm < MIN_NORMAL {
            continue;
        }
        let u: Vec<f64> = v.iter().map(|x| x / norm).collect();
        let duplicate = out
            .iter()
            .any(|w| w.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>() > 1.0 - 1e-6);
        if !duplicate {
            out.push(u);
        }
    }
    out
}

/// The (maintaining, detaching, constraining) split of the cone `{x : A x ≥ 0}` in `dim`
/// dimensions, for unit rows `A`.
fn split(rows: &[Vec<f64>], dim: usize) -> Split {
    let r = cone::rank(rows, dim);
    let implicit: Vec<Vec<f64>> = (0..rows.len())
        .filter(|&i| {
            let others: Vec<Vec<f64>> = rows
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, row)| row.clone())
                .collect();
            let minus: Vec<f64> = rows[i].iter().map(|x| -x).collect();
            cone::in_cone(&others, &minus)
        })
        .map(|i| rows[i].clone())
        .collect();
    let c = cone::rank(&implicit, dim).min(r);
    Split {
        maintaining: dim - r,
        detaching: r - c,
        constraining: c,
    }
}

/// How many directions of a space are maintaining (free both ways), detaching (free one way)
/// and constraining (blocked both ways). For translations they sum to 3; for the 6-D twists
/// of [`split`] to 6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Split {
    pub maintaining: usize,
    pub detaching: usize,
    pub constraining: usize,
}

/// The rotation index `(r_m, r_d, r_c)`; the three sum to 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct RotationIndex {
    pub maintaining: usize,
    pub detaching: usize,
    pub constraining: usize,
}

/// Everything [`Constraints::analyse`] finds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Analysis {
    pub translation: Split,
    pub class: TranslationClass,
    pub rotation: RotationIndex,
}

/// The 10 translation classes of Ikeuchi & Suehiro (lfo_theory.md §1.3), named
/// `(3 − c)d-<s|a|b|c>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TranslationClass {
    /// Free: (3, 0, 0).
    D3s,
    /// One plane: (2, 1, 0).
    D3a,
    /// Two planes in a wedge: (1, 2, 0).
    D3b,
    /// A corner: (0, 3, 0).
    D3c,
    /// Between two parallel planes: (2, 0, 1).
    D2s,
    /// A slot floor: (1, 1, 1).
    D2a,
    /// A slot corner: (0, 2, 1).
    D2b,
    /// A prismatic guide: (1, 0, 2).
    D1s,
    /// A guide with an end stop: (0, 1, 2).
    D1a,
    /// Fully constrained: (0, 0, 3).
    D0,
}

impl TranslationClass {
    pub const ALL: [TranslationClass; 10] = [
        TranslationClass::D3s,
        TranslationClass::D3a,
        TranslationClass::D3b,
        TranslationClass::D3c,
        TranslationClass::D2s,
        TranslationClass::D2a,
        TranslationClass::D2b,
        TranslationClass::D1s,
        TranslationClass::D1a,
        TranslationClass::D0,
    ];

    /// The class of a translation split. Every split with `m + d + c = 3` names one class.
    pub fn of(split: Split) -> TranslationClass {
        use TranslationClass::*;
        match (split.maintaining, split.detaching, split.constraining) {
            (3, 0, 0) => D3s,
            (2, 1, 0) => D3a,
            (1, 2, 0) => D3b,
            (0, 3, 0) => D3c,
            (2, 0, 1) => D2s,
            (1, 1, 1) => D2a,
            (0, 2, 1) => D2b,
            (1, 0, 2) => D1s,
            (0, 1, 2) => D1a,
            _ => D0,
        }
    }

    pub fn name(self) -> &'static str {
        use TranslationClass::*;
        match self {
            D3s => "3d-s",
            D3a => "3d-a",
            D3b => "3d-b",
            D3c => "3d-c",
            D2s => "2d-s",
            D2a => "2d-a",
            D2b => "2d-b",
            D1s => "1d-s",
            D1a => "1d-a",
            D0 => "0d",
        }
    }

    /// True for the classes whose feasible set is a linear subspace (no detaching direction).
    pub fn is_subspace(self) -> bool {
        use TranslationClass::*;
        matches!(self, D3s | D2s | D1s | D0)
    }
}

impl std::fmt::Display for TranslationClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::fmt::Display for RotationIndex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "({}, {}, {})",
            self.maintaining, self.detaching, self.constraining
        )
    }
}

/// The rows that keep an axis `up` pointing up: the object may not turn about any horizontal
/// axis `h ⊥ up` (rows `±[h; 0]`). This is the "keep upright" semantic constraint as an
/// imaginary contact (lfo_theory.md §1.5).
pub fn upright_rows(up: &Vec3) -> Vec<Row> {
    let (h1, h2) = orthonormal_pair(up);
    [h1, -h1, h2, -h2]
        .into_iter()
        .map(|h| Row {
            rotation: h,
            translation: Vec3::zeros(),
        })
        .collect()
}

/// The rows of a prismatic joint along `axis` with state `state ∈ [0, travel]` (m): every
/// rotation and the two translations across the rails are blocked; at a stop the body can
/// only move away from it.
pub fn prismatic_rows(axis: &Vec3, state: f64, travel: f64) -> Vec<Row> {
    let a = axis.normalize();
    let (u, w) = orthonormal_pair(&a);
    let mut rows = Vec::new();
    for t in [u, -u, w, -w] {
        rows.push(Row {
            rotation: Vec3::zeros(),
            translation: t,
        });
    }
    for e in [Vec3::x(), Vec3::y(), Vec3::z()] {
        for s in [e, -e] {
            rows.push(Row {
                rotation: s,
                translation: Vec3::zeros(),
            });
        }
    }
    let tol = 1e-9;
    if state <= tol {
        rows.push(Row {
            rotation: Vec3::zeros(),
            translation: a,
        });
    }
    if state >= travel - tol {
        rows.push(Row {
            rotation: Vec3::zeros(),
            translation: -a,
        });
    }
    rows
}

/// The rows of a revolute joint about `axis` through `origin` (world, m) at angle `state ∈
/// [lower, upper]` (rad): every twist other than the hinge twist `[a; origin × a]` is blocked,
/// and at a stop the hinge can only turn away from it.
pub fn revolute_rows(axis: &Vec3, origin: &Vec3, state: f64, lower: f64, upper: f64) -> Vec<Row> {
    let a = axis.normalize();
    let hinge = nalgebra::Vector6::new(a.x, a.y, a.z, 0.0, 0.0, 0.0) + {
        let v = origin.cross(&a);
        nalgebra::Vector6::new(0.0, 0.0, 0.0, v.x, v.y, v.z)
    };
    let hinge = hinge.normalize();
    // The orthogonal complement of the hinge twist: the right singular vectors of `hingeᵀ`
    // beyond the first. A full SVD of the 6×6 matrix with one non-zero row gives them.
    let mut m = nalgebra::Matrix6::zeros();
    m.set_row(0, &hinge.transpose());
    let svd = m.svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let sigma = svd.singular_values;
    let mut rows = Vec::new();
    let row_of = |v: nalgebra::Vector6<f64>| Row {
        rotation: Vec3::new(v[0], v[1], v[2]),
        translation: Vec3::new(v[3], v[4], v[5]),
    };
    for i in 0..6 {
        if sigma[i] > 0.5 {
            continue; // the hinge direction itself
        }
        let b: nalgebra::Vector6<f64> = v_t.row(i).transpose();
        rows.push(row_of(b));
        rows.push(row_of(-b));
    }
    let tol = 1e-9;
    if state <= lower + tol {
        rows.push(row_of(hinge));
    }
    if state >= upper - tol {
        rows.push(row_of(-hinge));
    }
    rows
}

/// Two unit vectors completing `n` to a right-handed orthonormal frame.
fn orthonormal_pair(n: &Vec3) -> (Vec3, Vec3) {
    let n = n.normalize();
    let seed = if n.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = n.cross(&seed).normalize();
    let w = n.cross(&u);
    (u, w)
}
