//! Shortening and smoothing a valid path without leaving the valid set: every new segment is
//! accepted by `ConfigSpace::motion_valid`, every kept piece lies on an edge that was.

use lfoc_core::rng::SplitMix64;

use super::{distance, lerp, ConfigSpace};

/// Waypoints closer than this (joint-space norm) to their neighbour are merged.
const SAME: f64 = 1e-9;

/// `attempts` random shortcuts. Each draws two edges `i < j` and a point on each (`pa` on edge
/// `i`, `pb` on edge `j`); when `pa → pb` is valid the path becomes
/// `… path[i], pa, pb, path[j + 1] …`. `path[i] → pa` and `pb → path[j + 1]` are parts of valid
/// edges, so the path stays valid; by the triangle inequality it never gets longer.
pub(super) fn shortcut<S: ConfigSpace + ?Sized>(
    space: &S,
    mut path: Vec<Vec<f64>>,
    attempts: usize,
    rng: &mut SplitMix64,
) -> Vec<Vec<f64>> {
    for _ in 0..attempts {
        let edges = path.len() - 1;
        if edges < 2 {
            break;
        }
        let i = rng.below(edges);
        let j = rng.below(edges);
        let (ta, tb) = (rng.unit(), rng.unit());
        let (i, j) = (i.min(j), i.max(j));
        if i == j {
            continue;
        }
        // Whole-waypoint shortcuts where the draw is near an end of an edge.
        let pa = if ta < 0.1 {
            path[i].clone()
        } else {
            lerp(&path[i], &path[i + 1], ta)
        };
        let pb = if tb > 0.9 {
            path[j + 1].clone()
        } else {
            lerp(&path[j], &path[j + 1], tb)
        };
        let old: f64 = std::iter::once(distance(&pa, &path[i + 1]))
            .chain((i + 1..j).map(|k| distance(&path[k], &path[k + 1])))
            .chain(std::iter::once(distance(&path[j], &pb)))
            .sum();
        if distance(&pa, &pb) >= old - SAME || !space.motion_valid(&pa, &pb) {
            continue;
        }
        let mut next = Vec::with_capacity(path.len());
        next.extend_from_slice(&path[..=i]);
        next.push(pa);
        next.push(pb);
        next.extend_from_slice(&path[j + 1..]);
        path = dedup(next);
    }
    path
}

/// From each kept waypoint, the furthest later waypoint of `path` that a valid straight piece
/// reaches (the next one always does: it is an edge of the valid path). The ends stay.
pub(super) fn greedy<S: ConfigSpace + ?Sized>(space: &S, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        while j > i + 1 && !space.motion_valid(&path[i], &path[j]) {
            j -= 1;
        }
        out.push(path[j].clone());
        i = j;
    }
    out
}

/// The intermediates of one joint-by-joint leg from `a` to `b`: configurations whose every
/// coordinate is `a`'s or `b`'s: the first k joints at `b` (k = 1 … n − 1), the last k, joint j
/// alone at `b`, every joint but j at `b`; in that order, the ones equal to an end left out.
fn intermediates(a: &[f64], b: &[f64]) -> Vec<Vec<f64>> {
    let n = a.len();
    let mixed = |at_b: &dyn Fn(usize) -> bool| -> Vec<f64> {
        (0..n).map(|j| if at_b(j) { b[j] } else { a[j] }).collect()
    };
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(4 * n);
    for k in 1..n {
        out.push(mixed(&|j| j < k));
    }
    for k in 1..n {
        out.push(mixed(&|j| j >= n - k));
    }
    for k in 0..n {
        out.push(mixed(&|j| j == k));
    }
    for k in 0..n {
        out.push(mixed(&|j| j != k));
    }
    out.retain(|q| distance(q, a) > SAME && distance(q, b) > SAME);
    let mut unique: Vec<Vec<f64>> = Vec::with_capacity(out.len());
    for q in out {
        if !unique.contains(&q) {
            unique.push(q);
        }
    }
    unique
}

/// The joint-by-joint intermediates between `a` and `b` (`intermediates`) that are valid and
/// reached from `a` by a valid straight piece: the first branches of `a`'s tree.
pub(super) fn legs<S: ConfigSpace + ?Sized>(space: &S, a: &[f64], b: &[f64]) -> Vec<Vec<f64>> {
    intermediates(a, b)
        .into_iter()
        .filter(|m| space.valid(m) && space.motion_valid(a, m))
        .collect()
}

/// A path `a → m → b` or `a → m1 → m2 → b` of straight valid pieces whose intermediates move
/// some joints first and the others after (`intermediates`; `m2` from `m1`'s), the first found
/// in that order; `None` when there is none. `from_a` and `from_b` are `legs(a, b)` and
/// `legs(b, a)` (the same configurations, each reached from its own end). Deterministic, no
/// samples.
pub(super) fn sequenced<S: ConfigSpace + ?Sized>(
    space: &S,
    (a, b): (&[f64], &[f64]),
    from_a: &[Vec<f64>],
    from_b: &[Vec<f64>],
) -> Option<Vec<Vec<f64>>> {
    if let Some(m) = from_a.iter().find(|m| from_b.contains(m)) {
        return Some(vec![a.to_vec(), m.clone(), b.to_vec()]);
    }
    for m1 in from_a {
        for m2 in intermediates(m1, b) {
            if space.valid(&m2) && space.motion_valid(m1, &m2) && space.motion_valid(&m2, b) {
                return Some(vec![a.to_vec(), m1.clone(), m2, b.to_vec()]);
            }
        }
    }
    None
}

/// One round of corner cutting (Chaikin): each interior waypoint `p` between `a` and `b` becomes
/// `p + (a − p)/4, p + (b − p)/4` when the segment between those two is valid; otherwise the
/// corner stays. The ends never move.
pub(super) fn cut_corners<S: ConfigSpace + ?Sized>(space: &S, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    if path.len() < 3 {
        return path.to_vec();
    }
    let mut out = vec![path[0].clone()];
    for k in 1..path.len() - 1 {
        let p = &path[k];
        // Cut from where the previous output ends: a corner already cut moved that point.
        let before = lerp(p, out.last().expect("the start"), 0.25);
        let after = lerp(p, &path[k + 1], 0.25);
        if space.motion_valid(&before, &after) {
            out.push(before);
            out.push(after);
        } else {
            out.push(p.clone());
        }
    }
    out.push(path[path.len() - 1].clone());
    dedup(out)
}

fn dedup(path: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let last = path.len() - 1;
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    for (k, q) in path.into_iter().enumerate() {
        match out.last_mut() {
            Some(prev) if distance(prev, &q) < SAME => {
                if k == last {
                    *prev = q; // keep the goal exactly
                }
            }
            _ => out.push(q),
        }
    }
    out
}
