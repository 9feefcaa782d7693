//! Time-optimal path parameterisation by reachability analysis on a grid (TOPP-RA, Pham & Pham
//! 2018), with constraints that hold between gridpoints, and a final exact safety pass.
//!
//! State `x = ṡ²` at gridpoints, control `u = s̈` constant on each grid interval, so on interval
//! `i` of length `Δ` in `s`, `x(s) = x_i + 2u (s - s_i)` and `s(t)` is quadratic in time. Joint
//! velocity is `q'(s) ṡ` and joint acceleration `q'(s) u + q''(s) x(s)`, linear in `(u, x_i)`
//! for any fixed `s`. Per interval, the constraints are:
//! - acceleration at both ends of the interval, `|q'(s_i) u + q''(s_i) x_i| ≤ a` and
//!   `|(q'(s_{i+1}) + 2Δ q''(s_{i+1})) u + q''(s_{i+1}) x_i| ≤ a` (TOPP-RA proper only checks
//!   the start, which is why its trajectories overshoot between gridpoints);
//! - velocity everywhere on the interval: `x ≤ (v / max|q'|)²` at both gridpoints, with the
//!   exact maximum of the quadratic `|q'|` over the interval, so it holds for all `s` since `x`
//!   is linear there;
//! - rest (`x = 0`) at the ends and at required stops.
//!
//! The backward pass computes each gridpoint's controllable set `[0, β_i]`: the largest `x_i`
//! from which some admissible `u` lands in `[0, β_{i+1}]`. It is a two-variable LP; since the
//! bounds on `u` are linear in `x`, the gap `min upper(x) - max lower(x)` is concave, and a
//! Newton iteration from the right on its active pieces finds the largest feasible `x` in a few
//! steps. The forward pass is greedy: the largest admissible `u` that stays controllable, which
//! is time-optimal for the discretised problem. The safety pass then finds the exact largest
//! acceleration inside every interval (a quadratic in `s`) and, if any limit is exceeded by
//! rounding or curvature between the ends, slows the whole trajectory uniformly: scaling time by
//! `k` divides accelerations by `k²` along the same path, so the result is limit-safe exactly.

use super::path::{Path, Segment};
use super::{JointLimits, TimingError};

/// Limits are applied shrunk by this relative margin so that rounding in the final polynomials
/// cannot push a sample over a limit.
const MARGIN: f64 = 1e-7;
const NEWTON_STEPS: usize = 64;

/// The solved time law on the grid.
pub(crate) struct Profile {
    /// Grid intervals per path segment.
    pub per_segment: usize,
    /// `ṡ²` at every gridpoint.
    pub x: Vec<f64>,
    /// `s̈` on every interval.
    pub u: Vec<f64>,
}

/// A bound `u <= p + r x` (upper) or `u >= p + r x` (lower) on one interval, from a linear
/// constraint `alpha u + beta x <= c` with `alpha != 0`.
#[derive(Clone, Copy)]
struct Bound {
    p: f64,
    r: f64,
    upper: bool,
}

/// One grid interval: where it lies on the path, its bounds on `u` (a range of
/// `Intervals::bounds`) and the cap on `x` from constraints that do not involve `u`.
struct Interval<'a> {
    segment: &'a Segment,
    sigma: f64,
    delta: f64,
    bounds: std::ops::Range<usize>,
    x_cap: f64,
}

pub(crate) fn solve(
    path: &Path,
    stops: &[bool],
    limits: &[JointLimits],
    per_segment: usize,
) -> Result<Profile, TimingError> {
    let (intervals, bounds) = intervals(path, limits, per_segment);
    let x_max = velocity_bounds(&intervals, stops, limits, per_segment);
    let beta = backward(&intervals, &bounds, &x_max);
    let (mut x, mut u) = forward(&intervals, &bounds, &beta);
    let k2 = safety_scale(&intervals, &x, &u, limits);
    if k2 > 1.0 {
        x.iter_mut().for_each(|x| *x /= k2);
        u.iter_mut().for_each(|u| *u /= k2);
    }
    if let Some(i) = (0..u.len()).find(|&i| x[i] <= 0.0 && x[i + 1] <= 0.0) {
        return Err(TimingError::Stalled {
            segment: i / per_segment,
        });
    }
    Ok(Profile { per_segment, x, u })
}

fn intervals<'a>(
    path: &'a Path,
    limits: &[JointLimits],
    m: usize,
) -> (Vec<Interval<'a>>, Vec<Bound>) {
    let mut out = Vec::with_capacity(path.segments.len() * m);
    let mut bounds = Vec::with_capacity(path.segments.len() * m * 4 * limits.len());
    for segment in &path.segments {
        let delta = segment.h / m as f64;
        for step in 0..m {
            let sigma = step as f64 * delta;
            let first = bounds.len();
            let mut x_cap = f64::INFINITY;
            for (j, lim) in limits.iter().enumerate() {
                let a = lim.acceleration * (1.0 - MARGIN);
                let (d1a, d2a) = segment.derivatives(j, sigma);
                let (d1b, d2b) = segment.derivatives(j, sigma + delta);
                // |alpha u + beta x| <= a at the interval's start and at its end.
                for (alpha, beta) in [(d1a, d2a), (d1b + 2.0 * delta * d2b, d2b)] {
                    if alpha.abs() <= 1e-12 {
                        if beta != 0.0 {
                            x_cap = x_cap.min(a / beta.abs());
                        }
                        continue;
                    }
                    let (p, r) = (a / alpha.abs(), -beta / alpha);
                    bounds.push(Bound { p, r, upper: true });
                    bounds.push(Bound {
                        p: -p,
                        r,
                        upper: false,
                    });
                }
            }
            out.push(Interval {
                segment,
                sigma,
                delta,
                bounds: first..bounds.len(),
                x_cap,
            });
        }
    }
    (out, bounds)
}

/// The largest `x` at every gridpoint allowed by the velocity limits on both adjacent intervals,
/// and zero at the ends and at stops.
fn velocity_bounds(
    intervals: &[Interval],
    stops: &[bool],
    limits: &[JointLimits],
    m: usize,
) -> Vec<f64> {
    let mut x_max = vec![f64::INFINITY; intervals.len() + 1];
    for (i, iv) in intervals.iter().enumerate() {
        for (j, lim) in limits.iter().enumerate() {
            let slope = iv.segment.max_abs_slope(j, iv.sigma, iv.sigma + iv.delta);
            if slope > 0.0 {
                let bound = (lim.velocity * (1.0 - MARGIN) / slope).powi(2);
                x_max[i] = x_max[i].min(bound);
                x_max[i + 1] = x_max[i + 1].min(bound);
            }
        }
    }
    for (k, &stop) in stops.iter().enumerate() {
        if stop {
            x_max[k * m] = 0.0;
        }
    }
    x_max
}

/// The tightest lower and upper bound on `u` at `x`, each as `(value, p, r)`, including the
/// landing condition `0 <= x + 2Δu <= beta_next`.
fn u_range(bounds: &[Bound], delta: f64, beta_next: f64, x: f64) -> ([f64; 3], [f64; 3]) {
    let inv = 1.0 / (2.0 * delta);
    let mut lower = [-x * inv, 0.0, -inv];
    let mut upper = [(beta_next - x) * inv, beta_next * inv, -inv];
    for b in bounds {
        let value = b.p + b.r * x;
        if b.upper {
            if value < upper[0] {
                upper = [value, b.p, b.r];
            }
        } else if value > lower[0] {
            lower = [value, b.p, b.r];
        }
    }
    (lower, upper)
}

fn backward(intervals: &[Interval], bounds: &[Bound], x_max: &[f64]) -> Vec<f64> {
    let n = intervals.len();
    let mut beta = vec![0.0; n + 1];
    for i in (0..n).rev() {
        let iv = &intervals[i];
        let bounds = &bounds[iv.bounds.clone()];
        let mut x = x_max[i].min(iv.x_cap).min(1e12);
        for _ in 0..NEWTON_STEPS {
            let (lower, upper) = u_range(bounds, iv.delta, beta[i + 1], x);
            if lower[0] <= upper[0] + 1e-12 * (1.0 + upper[0].abs()) {
                break;
            }
            // The active lines cross where the gap closes; concavity puts that at or right of
            // the true boundary, so the iteration decreases monotonically towards it.
            let next = (upper[1] - lower[1]) / (lower[2] - upper[2]);
            x = if next.is_finite() && next < x {
                next.max(0.0)
            } else {
                0.0
            };
        }
        beta[i] = x;
    }
    beta
}

fn forward(intervals: &[Interval], bounds: &[Bound], beta: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = intervals.len();
    let mut x = vec![0.0; n + 1];
    let mut u = vec![0.0; n];
    for (i, iv) in intervals.iter().enumerate() {
        let (_, upper) = u_range(&bounds[iv.bounds.clone()], iv.delta, beta[i + 1], x[i]);
        let next = (x[i] + 2.0 * iv.delta * upper[0]).clamp(0.0, beta[i + 1]);
        x[i + 1] = next;
        u[i] = (next - x[i]) / (2.0 * iv.delta);
    }
    (x, u)
}

/// The square of the uniform time scale that brings every exact interval maximum within the
/// limits (1 when nothing is exceeded).
fn safety_scale(intervals: &[Interval], x: &[f64], u: &[f64], limits: &[JointLimits]) -> f64 {
    let mut k2: f64 = 1.0;
    for (i, iv) in intervals.iter().enumerate() {
        let x_high = x[i].max(x[i + 1]);
        for (j, lim) in limits.iter().enumerate() {
            let slope = iv.segment.max_abs_slope(j, iv.sigma, iv.sigma + iv.delta);
            k2 = k2.max(slope * slope * x_high / (lim.velocity * lim.velocity));
            let acc = max_abs_acceleration(iv, j, x[i], u[i]);
            k2 = k2.max(acc / (lim.acceleration * (1.0 - MARGIN)));
        }
    }
    k2
}

/// Exact `max |q'(s) u + q''(s) x(s)|` over one interval: a quadratic in the local parameter.
fn max_abs_acceleration(iv: &Interval, j: usize, x0: f64, u: f64) -> f64 {
    let (e1, d2) = iv.segment.derivatives(j, iv.sigma);
    let e2 = d2 / 2.0;
    let e3 = iv.segment.joints[j][3];
    let c0 = u * e1 + 2.0 * e2 * x0;
    let c1 = 6.0 * e2 * u + 6.0 * e3 * x0;
    let c2 = 15.0 * e3 * u;
    let at = |r: f64| c0 + r * (c1 + r * c2);
    let mut best = at(0.0).abs().max(at(iv.delta).abs());
    if c2 != 0.0 {
        let vertex = -c1 / (2.0 * c2);
        if vertex > 0.0 && vertex < iv.delta {
            best = best.max(at(vertex).abs());
        }
    }
    best
}

/// Local time polynomial of joint position on interval `i` of the solved profile:
/// `q(σ_i + P(τ))` with `P(τ) = √x_i τ + u τ²/2`, expanded around the interval start.
pub(crate) fn interval_polys(
    path: &Path,
    profile: &Profile,
    i: usize,
    dof: usize,
) -> Vec<[f64; 7]> {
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
            ]
        })
        .collect()
}

/// Duration of grid interval `i` (s): `Δ / mean(ṡ)` with `ṡ` linear in time.
pub(crate) fn interval_duration(path: &Path, profile: &Profile, i: usize) -> f64 {
    let m = profile.per_segment;
    let delta = path.segments[i / m].h / m as f64;
    2.0 * delta / (profile.x[i].sqrt() + profile.x[i + 1].sqrt())
}
