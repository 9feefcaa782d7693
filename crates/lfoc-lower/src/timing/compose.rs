//! Building the `trajectory::Trajectory` from the path and its time law: on grid interval `i`,
//! `s(t) = s_i + √x_i τ + u_i τ²/2` is quadratic in local time `τ`, and the cubic path segment
//! composed with it is a degree-6 polynomial per joint, expanded around the interval start so
//! that a piece starting at a waypoint begins exactly at the waypoint's position.

use super::path::Path;
use super::topp::Profile;
use crate::trajectory::{Piece, Poly, Trajectory};

/// The trajectory for `names`; `index_of_input[k]` is the distinct waypoint that input waypoint
/// `k` became, whose instant is the start of its first grid interval.
pub(crate) fn trajectory(
    names: Vec<String>,
    path: &Path,
    profile: &Profile,
    index_of_input: &[usize],
    rest: Vec<f64>,
) -> Trajectory {
    let dof = names.len();
    let mut pieces = Vec::with_capacity(profile.u.len());
    let mut start = 0.0;
    for i in 0..profile.u.len() {
        let duration = interval_duration(path, profile, i);
        pieces.push(Piece {
            start,
            duration,
            joints: interval_polys(path, profile, i, dof),
        });
        start += duration;
    }
    let end = start;
    let waypoint_times = index_of_input
        .iter()
        .map(|&k| {
            pieces
                .get(k * profile.per_segment)
                .map_or(end, |piece| piece.start)
        })
        .collect();
    Trajectory::new(names, waypoint_times, pieces, rest)
}

/// Local time polynomial of joint position on interval `i` of the solved profile:
/// `q(σ_i + P(τ))` with `P(τ) = √x_i τ + u τ²/2`, expanded around the interval start.
fn interval_polys(path: &Path, profile: &Profile, i: usize, dof: usize) -> Vec<Poly> {
    let m = profile.per_segment;
    let segment = &path.segments[i / m];
    let sigma = (i % m) as f64 * segment.h / m as f64;
    let p1 = profile.x[i].sqrt();
    let p2 = profile.u[i] / 2.0;
    (0..dof)
        .map(|j| {
            let c = &segment.joints[j];
            let qa = if i % m == 0 {
                c[0]
            } else {
                c[0] + sigma * (c[1] + sigma * (c[2] + sigma * c[3]))
            };
            let (e1, d2) = segment.derivatives(j, sigma);
            let (e2, e3) = (d2 / 2.0, c[3]);
            [
                qa,
                e1 * p1,
                e1 * p2 + e2 * p1 * p1,
                2.0 * e2 * p1 * p2 + e3 * p1 * p1 * p1,
                e2 * p2 * p2 + 3.0 * e3 * p1 * p1 * p2,
                3.0 * e3 * p1 * p2 * p2,
                e3 * p2 * p2 * p2,
                0.0,
            ]
        })
        .collect()
}

/// Duration of grid interval `i` (s): `Δ / mean(ṡ)` with `ṡ` linear in time.
fn interval_duration(path: &Path, profile: &Profile, i: usize) -> f64 {
    let m = profile.per_segment;
    let delta = path.segments[i / m].h / m as f64;
    2.0 * delta / (profile.x[i].sqrt() + profile.x[i + 1].sqrt())
}
