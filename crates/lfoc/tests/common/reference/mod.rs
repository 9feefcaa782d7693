//! An INDEPENDENT contact classifier, the yardstick the checker is measured against in
//! `tests/agreement.rs`. It shares no code with `lfoc::contact` or the checker's contact
//! geometry: contacts come from sampling the object's surface ([`geometry`]) and the classes
//! from linear programs over the contact cone, solved with clarabel here ([`lp`]).
//!
//! The decision procedure is lfo_theory.md §1.2–1.3 written out again from the theory:
//! `m = 3 − rank N`; the implicit equalities `N_eq` (rows that no feasible direction lifts) by a
//! sequence of LPs; `c = rank N_eq`, `d = 3 − m − c`. The rotation index from the 6-D rows
//! `[p × n; n]` the same way: `M6 = 6 − rank A`, `C6 = rank A_eq`, `r_m = M6 − t_m`,
//! `r_c = C6 − t_c`, `r_d = 3 − r_m − r_c`.

#![allow(dead_code)]

pub mod geometry;
mod lp;

use nalgebra::DMatrix;

pub use lfoc::geometry::Vec3;

/// One contact: a point on the object (world, m) and the environment's outward normal there.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub point: Vec3,
    pub normal: Vec3,
}

/// The classes of one contact set.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Classes {
    pub class: String,
    pub translation: (usize, usize, usize),
    pub rotation: (usize, usize, usize),
}

/// Singular values below this fraction of the largest are zero.
const RANK_TOL: f64 = 1e-6;

fn rank(rows: &[Vec<f64>], dim: usize) -> usize {
    if rows.is_empty() {
        return 0;
    }
    let m = DMatrix::from_fn(rows.len(), dim, |i, j| rows[i][j]);
    let sv = m.singular_values();
    let max = sv.iter().fold(0.0_f64, |a, &b| a.max(b));
    if max <= 1e-12 {
        return 0;
    }
    sv.iter().filter(|&&s| s > RANK_TOL * max).count()
}

/// Unit rows, near-duplicates merged (cosine above 1 − 1e-9).
fn distinct(rows: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for r in rows {
        let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm <= 1e-12 {
            continue;
        }
        let u: Vec<f64> = r.iter().map(|x| x / norm).collect();
        let dup = out
            .iter()
            .any(|o| o.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>() > 1.0 - 1e-9);
        if !dup {
            out.push(u);
        }
    }
    out
}

/// `(dimension of the null space, rank of the implicit equalities)` of `{x : A x ≥ 0}`.
fn cone_dims(rows: &[Vec<f64>], dim: usize) -> (usize, usize) {
    let rows = distinct(rows.to_vec());
    let nullity = dim - rank(&rows, dim);
    let implicit = lp::implicit_rows(&rows, dim);
    let eq: Vec<Vec<f64>> = rows
        .iter()
        .zip(&implicit)
        .filter(|(_, &e)| e)
        .map(|(r, _)| r.clone())
        .collect();
    (nullity, rank(&eq, dim))
}

fn name(m: usize, d: usize, c: usize) -> String {
    let _ = m;
    let suffix = ["s", "a", "b", "c"][d];
    format!("{}d-{suffix}", 3 - c)
}

/// The classes of an object with these contacts; `upright` adds the keep-upright semantic
/// constraint (no rotation about any axis across `upright`). `centre` and `size` (m) set the
/// moment origin and scale, so that the 6-D rows are well conditioned.
pub fn classify(rows: &[Row], upright: Option<Vec3>, centre: Vec3, size: f64) -> Classes {
    let normals: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| vec![r.normal.x, r.normal.y, r.normal.z])
        .collect();
    let (t_null, t_eq) = cone_dims(&normals, 3);
    let (t_m, t_c) = (t_null, t_eq);
    let t_d = 3 - t_m - t_c;
    let mut six: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            let m = (r.point - centre).cross(&r.normal) / size;
            vec![m.x, m.y, m.z, r.normal.x, r.normal.y, r.normal.z]
        })
        .collect();
    if let Some(up) = upright {
        let up = up.normalize();
        let a = if up.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        let e1 = up.cross(&a).normalize();
        let e2 = up.cross(&e1);
        for e in [e1, -e1, e2, -e2] {
            six.push(vec![e.x, e.y, e.z, 0.0, 0.0, 0.0]);
        }
    }
    let (m6, c6) = cone_dims(&six, 6);
    let r_m = m6 - t_m;
    let r_c = c6 - t_c;
    let r_d = 3 - r_m - r_c;
    Classes {
        class: name(t_m, t_d, t_c),
        translation: (t_m, t_d, t_c),
        rotation: (r_m, r_d, r_c),
    }
}
