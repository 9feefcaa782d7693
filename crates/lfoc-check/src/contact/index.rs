//! The (maintaining, detaching, constraining) split of a cone `{x : A x ≥ 0}` and the two
//! indices built from it (steps 2–5 of the algorithm in the module doc).

use super::class::{ContactState, RotationIndex, TranslationIndex};
use super::cone::{self, CONE_TOL, RANK_TOL, V};
use super::{lp, ContactError, ContactSet};

/// How implicit equalities are decided. `ActiveSet` (the default) is the exact NNLS test with
/// the LP only as fallback; `Lp` runs clarabel for every row (for cross-checks and benchmarks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ConeMethod {
    #[default]
    ActiveSet,
    Lp,
}

/// The split of one row stack in `D` dimensions.
pub(crate) struct Split {
    /// `rank A`.
    pub rank: usize,
    /// `rank A_eq`, with the same absolute singular-value threshold as `rank`.
    pub implicit_rank: usize,
}

pub(crate) fn split<const D: usize>(
    rows: &[V<D>],
    method: ConeMethod,
) -> Result<Split, ContactError> {
    if rows.is_empty() {
        return Ok(Split {
            rank: 0,
            implicit_rank: 0,
        });
    }
    let full = cone::singular_values_of_rows(rows);
    // One absolute threshold for both ranks: the singular values of a subset of rows never
    // exceed those of the whole stack, so `implicit_rank ≤ rank` holds by construction.
    let threshold = RANK_TOL * full.max();
    let rank = full.rank_above(threshold);
    let implicit = implicit_rows(rows, method)?;
    let equalities: Vec<&V<D>> = rows
        .iter()
        .zip(&implicit)
        .filter(|(_, &e)| e)
        .map(|(r, _)| r)
        .collect();
    let implicit_rank = if equalities.is_empty() {
        0
    } else if equalities.len() == rows.len() {
        rank
    } else {
        cone::singular_values_of_rows(equalities).rank_above(threshold)
    };
    Ok(Split {
        rank,
        implicit_rank,
    })
}

/// Which rows are implicit equalities of `{x : A x ≥ 0}` (unit, distinct rows).
pub(crate) fn implicit_rows<const D: usize>(
    rows: &[V<D>],
    method: ConeMethod,
) -> Result<Vec<bool>, ContactError> {
    if method == ConeMethod::Lp {
        return (0..rows.len()).map(|i| lp::is_implicit(rows, i)).collect();
    }
    let mut status: Vec<Option<bool>> = vec![None; rows.len()];
    // Opposed pairs (exact after `cone::distinct`) are implicit without a solve: rails,
    // guides and hinges are mostly made of them.
    for i in 0..rows.len() {
        for j in i + 1..rows.len() {
            if rows[i].dot(&rows[j]) < -cone::DUPLICATE_COS {
                status[i] = Some(true);
                status[j] = Some(true);
            }
        }
    }
    // The sum of the rows is often itself a feasible direction (a corner, a table): when it
    // is, it proves every row it lifts non-implicit at the cost of k dot products.
    let sum: V<D> = rows.iter().sum();
    if rows.iter().all(|row| row.dot(&sum) >= -1e-12 * sum.norm()) {
        let floor = CONE_TOL * sum.norm();
        for (row, s) in rows.iter().zip(status.iter_mut()) {
            if s.is_none() && row.dot(&sum) > floor {
                *s = Some(false);
            }
        }
    }
    for i in 0..rows.len() {
        if status[i].is_some() {
            continue;
        }
        let fit = cone::nnls(rows, Some(i), &-rows[i]);
        if !fit.converged {
            status[i] = Some(lp::is_implicit(rows, i)?);
        } else if fit.residual.norm() <= CONE_TOL {
            // −aᵢ = Σ λⱼ aⱼ: every row in the combination is pinned to zero as well.
            status[i] = Some(true);
            for (j, &l) in fit.lambda.iter().enumerate() {
                if l > 1e-9 {
                    status[j] = Some(true);
                }
            }
        } else {
            // KKT: s = −residual has aⱼ·s ≥ 0 for j ≠ i and aᵢ·s = ‖residual‖² > 0, a feasible
            // witness; every row it strictly lifts is not an implicit equality either.
            let s = -fit.residual;
            let floor = CONE_TOL * s.norm();
            status[i] = Some(false);
            for (j, row) in rows.iter().enumerate() {
                if status[j].is_none() && row.dot(&s) > floor {
                    status[j] = Some(false);
                }
            }
        }
    }
    Ok(status.into_iter().map(|s| s.unwrap_or(false)).collect())
}

/// Is `b` in the cone spanned by `cols`? NNLS, with the LP as fallback.
pub(crate) fn in_cone<const D: usize>(cols: &[V<D>], b: &V<D>) -> Result<bool, ContactError> {
    let fit = cone::nnls(cols, None, b);
    if fit.converged {
        Ok(fit.residual.norm() <= CONE_TOL * b.norm())
    } else {
        lp::in_cone(cols, b)
    }
}

fn translation(split: &Split) -> TranslationIndex {
    let c = split.implicit_rank as u8;
    TranslationIndex {
        m: 3 - split.rank as u8,
        d: split.rank as u8 - c,
        c,
    }
}

/// The translation split (m, d, c) of a contact set; its class is `.class()`.
pub fn translation_index(set: &ContactSet) -> Result<TranslationIndex, ContactError> {
    Ok(translation(&split(&set.normals, ConeMethod::ActiveSet)?))
}

/// The rotation index (r_m, r_d, r_c) of a contact set.
pub fn rotation_index(set: &ContactSet) -> Result<RotationIndex, ContactError> {
    Ok(contact_state(set)?.rotation)
}

/// Both indices, computing the translation split once.
pub fn contact_state(set: &ContactSet) -> Result<ContactState, ContactError> {
    contact_state_with(set, ConeMethod::ActiveSet)
}

pub fn contact_state_with(
    set: &ContactSet,
    method: ConeMethod,
) -> Result<ContactState, ContactError> {
    let t = translation(&split(&set.normals, method)?);
    let six = split(&set.twists, method)?;
    let m6 = 6 - six.rank;
    // APO: r_m = M6 − t_m, r_c = C6 − t_c, r_d = 3 − r_m − r_c. Both are clamped into range:
    // r_m can only leave [0, 3] by rounding, r_c goes negative when a coupled rotation escapes
    // a translational constraint (see the module doc).
    let r_m = m6.saturating_sub(t.m as usize).min(3);
    let r_c = six.implicit_rank.saturating_sub(t.c as usize).min(3 - r_m);
    Ok(ContactState {
        translation: t,
        rotation: RotationIndex {
            r_m: r_m as u8,
            r_d: (3 - r_m - r_c) as u8,
            r_c: r_c as u8,
        },
    })
}
