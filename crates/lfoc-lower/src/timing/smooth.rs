//! Continuous accelerations: the time-optimal law switches its acceleration from one limit to
//! the other at gridpoints (TOPP-RA is bang-bang), and a controller interpolates the emitted
//! points with quintics, which are C²: through a switch from `+a` to `-a` at a point the quintic
//! overshoots to `1.75 a` (73 % over the limit on Nextage's RARM_JOINT4 in place_on_plate), and
//! even centred between two points by 16 %. So the timed motion is made C² before anyone
//! samples it: every stop-to-stop section `q(t)`, held at its end configurations outside, is
//! replaced by its moving average over a window of `w`,
//!
//! `q̄(t) = (1/w) ∫ q(τ) dτ over [t - w/2, t + w/2]`,
//!
//! so `q̄' (t) = (q(t + w/2) - q(t - w/2)) / w` and `q̄''(t) = (q'(t + w/2) - q'(t - w/2)) / w`:
//! velocity and acceleration are means of the original's, so **every limit the original holds,
//! the average holds exactly** (and positions stay within any range the original stays in), the
//! acceleration is continuous (the original is C¹), and the jerk is at most `2a / w`. A section
//! lasts `w` longer and starts and ends at rest with zero acceleration, exactly at its end
//! configurations. Between stops the average leaves the path by at most `a w² / 24` per joint
//! (the window is symmetric, so the original's velocity averages out and only its acceleration
//! is left): 0.1 mrad for 1.5 rad/s² and `w` = 40 ms; the pipeline measures the tool's
//! deviation on the smoothed motion, and the collision check sees it too.
//!
//! On each interval between the shifted breakpoints `b ± w/2` both window edges stay within one
//! original piece (or the held ends), so the average is `(F(t + w/2) - F(t - w/2)) / w` with `F`
//! the antiderivative there: a polynomial of degree 7 in local time.

use crate::trajectory::{Piece, Poly, Trajectory};

/// Breakpoints closer than this (s) are one.
const MERGE: f64 = 1e-9;

/// The moving average over `w` (s) of every section of `raw` between consecutive stops.
/// `stops[k]` says whether distinct configuration `k` (`points[k]`) is a stop (the first and the
/// last are), which starts grid interval `k * per_segment`; `index_of_input[i]` is the distinct
/// configuration input waypoint `i` became.
pub(crate) fn trajectory(
    raw: &Trajectory,
    points: &[Vec<f64>],
    stops: &[bool],
    index_of_input: &[usize],
    per_segment: usize,
    w: f64,
) -> Trajectory {
    let old = raw.pieces();
    let dof = raw.dof();
    let rest = points[points.len() - 1].clone();
    if old.is_empty() || w <= 0.0 {
        return raw.clone();
    }
    let boundary = |k: usize| old.get(k * per_segment).map_or(raw.duration(), |p| p.start);
    let stop_indices: Vec<usize> = (0..stops.len()).filter(|&k| stops[k]).collect();
    let mut pieces = Vec::with_capacity(2 * old.len() + 2 * stop_indices.len());
    // New time of every distinct configuration.
    let mut when = vec![0.0; points.len()];
    let mut start = 0.0;
    for pair in stop_indices.windows(2) {
        let (ka, kb) = (pair[0], pair[1]);
        let section = Section {
            pieces: &old[ka * per_segment..kb * per_segment],
            first: &points[ka],
            last: &points[kb],
            w,
        };
        let (ta, tb) = (boundary(ka), boundary(kb));
        for (k, t) in when.iter_mut().enumerate().take(kb + 1).skip(ka) {
            *t = start + (boundary(k) - ta) + w / 2.0;
        }
        when[ka] = start;
        when[kb] = start + (tb - ta) + w;
        section.average(start - (ta - w / 2.0), dof, &mut pieces);
        start += (tb - ta) + w;
    }
    let times = index_of_input.iter().map(|&k| when[k]).collect();
    Trajectory::new(raw.joint_names().to_vec(), times, pieces, rest)
}

/// One stop-to-stop section of the original: its pieces (original time) and the configurations
/// it is held at before and after.
struct Section<'a> {
    pieces: &'a [Piece],
    first: &'a [f64],
    last: &'a [f64],
    w: f64,
}

/// Where a window edge is: before the section, in piece `k`, after it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Region {
    Before,
    In(usize),
    After,
}

impl Section<'_> {
    fn start(&self) -> f64 {
        self.pieces[0].start
    }

    fn end(&self) -> f64 {
        let p = &self.pieces[self.pieces.len() - 1];
        p.start + p.duration
    }

    fn region(&self, t: f64) -> Region {
        if t < self.start() {
            Region::Before
        } else if t >= self.end() {
            Region::After
        } else {
            let after = self.pieces.partition_point(|p| p.start <= t);
            Region::In(after.saturating_sub(1))
        }
    }

    /// The averaged section's pieces, appended to `out`, with `offset` added to their times.
    fn average(&self, offset: f64, dof: usize, out: &mut Vec<Piece>) {
        let half = self.w / 2.0;
        // The antiderivative of each joint on each piece (zero at the piece start), and its
        // value accumulated from the section start to each piece start.
        let integrals: Vec<Vec<Poly>> = self
            .pieces
            .iter()
            .map(|p| p.joints.iter().map(antiderivative).collect())
            .collect();
        let mut before = vec![vec![0.0; dof]; self.pieces.len() + 1];
        for (k, p) in self.pieces.iter().enumerate() {
            for j in 0..dof {
                before[k + 1][j] = before[k][j] + eval(&integrals[k][j], p.duration);
            }
        }
        let mut breaks: Vec<f64> = self
            .pieces
            .iter()
            .map(|p| p.start)
            .chain([self.end()])
            .flat_map(|b| [b - half, b + half])
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|b, a| *b - *a < MERGE);
        // The antiderivative `F` over `region`, as a polynomial in `σ` with `t = origin + σ`.
        let f = |region: Region, origin: f64, j: usize| -> Poly {
            let mut c = [0.0; 8];
            match region {
                Region::Before => {
                    c[0] = self.first[j] * (origin - self.start());
                    c[1] = self.first[j];
                }
                Region::After => {
                    let n = self.pieces.len();
                    c[0] = before[n][j] + self.last[j] * (origin - self.end());
                    c[1] = self.last[j];
                }
                Region::In(k) => {
                    c = shift(&integrals[k][j], origin - self.pieces[k].start);
                    c[0] += before[k][j];
                }
            }
            c
        };
        for pair in breaks.windows(2) {
            let (c0, c1) = (pair[0], pair[1]);
            let mid = (c0 + c1) / 2.0;
            let (left, right) = (self.region(mid - half), self.region(mid + half));
            let joints = (0..dof)
                .map(|j| {
                    let (r, l) = (f(right, c0 + half, j), f(left, c0 - half, j));
                    let mut c = [0.0; 8];
                    for n in 0..8 {
                        c[n] = (r[n] - l[n]) / self.w;
                    }
                    c
                })
                .collect();
            out.push(Piece {
                start: c0 + offset,
                duration: c1 - c0,
                joints,
            });
        }
    }
}

/// `∫₀^τ p`, one degree higher (the piece polynomials have degree at most 6).
fn antiderivative(p: &Poly) -> Poly {
    let mut c = [0.0; 8];
    for n in 0..7 {
        c[n + 1] = p[n] / (n + 1) as f64;
    }
    c
}

fn eval(p: &Poly, tau: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * tau + c)
}

/// The coefficients of `p(σ + δ)` in `σ` (repeated synthetic division).
fn shift(p: &Poly, delta: f64) -> Poly {
    let mut c = *p;
    let n = c.len();
    for i in 0..n {
        for k in (i..n - 1).rev() {
            c[k] += delta * c[k + 1];
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_re_expands_a_polynomial() {
        let p = [1.0, -2.0, 0.5, 3.0, 0.0, 0.0, 0.0, 0.25];
        let s = shift(&p, 0.7);
        for x in [-1.0, 0.0, 0.3, 2.0] {
            assert!((eval(&s, x) - eval(&p, x + 0.7)).abs() < 1e-9);
        }
    }

    /// A rest-to-rest move with an acceleration switch from `+1` to `-1`: the average has its
    /// acceleration continuous, within the limit, and ends exactly where the move ends, at rest.
    #[test]
    fn the_average_of_a_bang_bang_move_is_c2_and_within_its_limits() {
        let piece = |start: f64, q0: f64, v0: f64, a: f64| Piece {
            start,
            duration: 1.0,
            joints: vec![[q0, v0, a / 2.0, 0.0, 0.0, 0.0, 0.0, 0.0]],
        };
        let raw = Trajectory::new(
            vec!["j".into()],
            vec![0.0, 1.0, 2.0],
            vec![piece(0.0, 0.0, 0.0, 1.0), piece(1.0, 0.5, 1.0, -1.0)],
            vec![1.0],
        );
        let points = vec![vec![0.0], vec![0.5], vec![1.0]];
        let smooth = trajectory(&raw, &points, &[true, false, true], &[0, 1, 2], 1, 0.2);
        assert!((smooth.duration() - 2.2).abs() < 1e-12);
        assert_eq!(smooth.waypoint_times(), &[0.0, 1.1, 2.2]);
        let (q, v, _) = smooth.sample(2.2 - 1e-12);
        assert!((q[0] - 1.0).abs() < 1e-9 && v[0].abs() < 1e-9);
        let mut last = smooth.sample(0.0).2[0];
        for k in 1..=2200 {
            let (_, v, a) = smooth.sample(k as f64 * 1e-3);
            assert!(v[0].abs() <= 1.0 + 1e-12 && a[0].abs() <= 1.0 + 1e-12);
            // Jerk at most 2a/w = 10 per s: the acceleration moves by at most 0.01 per ms.
            assert!((a[0] - last).abs() <= 0.01 + 1e-9, "{k}: {last} → {}", a[0]);
            last = a[0];
        }
        // The midpoint passes within a w²/24 = 1.7 mm of the original's.
        let (q, _, _) = smooth.sample(1.1);
        assert!((q[0] - 0.5).abs() <= 0.2 * 0.2 / 24.0 + 1e-12, "{}", q[0]);
    }
}
