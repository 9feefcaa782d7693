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
//! is time-optimal for the discretised problem.
//!
//! Between its ends an interval's joint acceleration is a quadratic in `s` whose vertex can
//! exceed the limit slightly. The exact maximum on every interval is computed after the solve.
//! Where it exceeds a limit by more than `REFINE_ABOVE`, that interval's acceleration bounds
//! shrink by the excess and the problem is solved again (`REFINE_ROUNDS` times; tightening only
//! shrinks controllable sets, so each backward pass starts from the previous one), so that one
//! sharp interval does not slow the whole trajectory. A final safety pass then slows the whole
//! trajectory uniformly by whatever excess remains: scaling time by `k` divides accelerations by
//! `k²` along the same path, so the result is limit-safe exactly, not only at gridpoints.

use super::path::{Path, Segment};
use super::{JointLimits, TimingError};

/// Limits are applied shrunk by this relative margin so that rounding in the final polynomials
/// cannot push a sample over a limit.
const MARGIN: f64 = 1e-7;
const NEWTON_STEPS: usize = 64;
/// Re-solves after tightening the intervals whose interior acceleration exceeds a limit by more
/// than `REFINE_ABOVE`; smaller excesses are left to the uniform safety scaling, which costs at
/// most `√REFINE_ABOVE - 1` (2.5%) of the duration and is cheaper than another solve.
const REFINE_ROUNDS: usize = 1;
const REFINE_ABOVE: f64 = 1.05;

/// The solved time law on the grid.
pub(crate) struct Profile {
    /// Grid intervals per path segment.
    pub per_segment: usize,
    /// `ṡ²` at every gridpoint.
    pub x: Vec<f64>,
    /// `s̈` on every interval.
    pub u: Vec<f64>,
}

/// The two bounds `-p + r x <= u <= p + r x` that one acceleration constraint
/// `|alpha u + beta x| <= a` puts on `u` (`p = a / |alpha|`, `r = -beta / alpha`).
#[derive(Clone, Copy)]
struct Band {
    p: f64,
    r: f64,
}

/// One grid interval: where it lies on the path, its bands (a range of `Grid::bands`) and the
/// cap on `x` from constraints that do not involve `u` (a joint with `q' = 0` there).
struct Interval<'a> {
    segment: &'a Segment,
    sigma: f64,
    delta: f64,
    bands: std::ops::Range<usize>,
    x_cap: f64,
}

struct Grid<'a> {
    intervals: Vec<Interval<'a>>,
    bands: Vec<Band>,
    /// `max |q'_j|` over interval `i`, at `i * dof + j`.
    slopes: Vec<f64>,
}

impl Grid<'_> {
    fn bands(&self, i: usize) -> &[Band] {
        &self.bands[self.intervals[i].bands.clone()]
    }
}

pub(crate) fn solve(
    path: &Path,
    stops: &[bool],
    limits: &[JointLimits],
    per_segment: usize,
) -> Result<Profile, TimingError> {
    let mut grid = grid(path, limits, per_segment);
    let x_max = velocity_bounds(&grid, stops, limits, per_segment);
    // Tightening only shrinks controllable sets, so each round's β is a valid start for the next.
    let mut beta = x_max;
    let mut round = 0;
    let (mut x, mut u, excess) = loop {
        beta = backward(&grid, &beta);
        let (x, u) = forward(&grid, &beta);
        let excess = acceleration_excess(&grid, &x, &u, limits);
        round += 1;
        if round > REFINE_ROUNDS || excess.iter().all(|&e| e <= REFINE_ABOVE) {
            break (x, u, excess);
        }
        tighten(&mut grid, &excess);
    };
    let k2 = excess
        .iter()
        .copied()
        .fold(velocity_excess(&grid, &x, limits), f64::max);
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

fn grid<'a>(path: &'a Path, limits: &[JointLimits], m: usize) -> Grid<'a> {
    let count = path.segments.len() * m;
    let mut intervals = Vec::with_capacity(count);
    let mut bands = Vec::with_capacity(count * 2 * limits.len());
    let mut slopes = Vec::with_capacity(count * limits.len());
    for segment in &path.segments {
        let delta = segment.h / m as f64;
        for step in 0..m {
            let sigma = step as f64 * delta;
            let first = bands.len();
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
                    } else {
                        bands.push(Band {
                            p: a / alpha.abs(),
                            r: -beta / alpha,
                        });
                    }
                }
                slopes.push(segment.max_abs_slope(j, sigma, sigma + delta));
            }
            intervals.push(Interval {
                segment,
                sigma,
                delta,
                bands: first..bands.len(),
                x_cap,
            });
        }
    }
    Grid {
        intervals,
        bands,
        slopes,
    }
}

/// The largest `x` at every gridpoint allowed by the velocity limits on both adjacent intervals,
/// and zero at the ends and at stops.
fn velocity_bounds(grid: &Grid, stops: &[bool], limits: &[JointLimits], m: usize) -> Vec<f64> {
    let dof = limits.len();
    let mut x_max = vec![f64::INFINITY; grid.intervals.len() + 1];
    for i in 0..grid.intervals.len() {
        for (j, lim) in limits.iter().enumerate() {
            let slope = grid.slopes[i * dof + j];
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

/// The tightest lower and upper bound on `u` at `x`, each as `[value, p, r]` of its line
/// `u = p + r x`, including the landing condition `0 <= x + 2Δu <= beta_next`.
fn u_range(bands: &[Band], delta: f64, beta_next: f64, x: f64) -> ([f64; 3], [f64; 3]) {
    let inv = 1.0 / (2.0 * delta);
    let mut lower = [-x * inv, 0.0, -inv];
    let mut upper = [(beta_next - x) * inv, beta_next * inv, -inv];
    for b in bands {
        let rx = b.r * x;
        if b.p + rx < upper[0] {
            upper = [b.p + rx, b.p, b.r];
        }
        if rx - b.p > lower[0] {
            lower = [rx - b.p, -b.p, b.r];
        }
    }
    (lower, upper)
}

/// Controllable sets `[0, β_i]`, searching each `β_i` downwards from `start[i]`, which must be
/// at least the true value (the velocity bound, or the β of a looser solve).
fn backward(grid: &Grid, start: &[f64]) -> Vec<f64> {
    let n = grid.intervals.len();
    let mut beta = vec![0.0; n + 1];
    for i in (0..n).rev() {
        let iv = &grid.intervals[i];
        let bands = grid.bands(i);
        let mut x = start[i].min(iv.x_cap).min(1e12);
        for _ in 0..NEWTON_STEPS {
            let (lower, upper) = u_range(bands, iv.delta, beta[i + 1], x);
            if lower[0] <= upper[0] + 1e-12 * (1.0 + upper[0].abs()) {
                break;
            }
            // The active lines cross where the gap closes; concavity puts that at or right of
            // the true boundary, so the iteration decreases monotonically towards it. When the
            // gap is at rounding level the step makes no progress: keep `x` (the safety pass
            // absorbs the rounding). Parallel lines cannot occur while x = 0 is feasible, so if
            // they do, fall back to rest.
            let next = (upper[1] - lower[1]) / (lower[2] - upper[2]);
            if !next.is_finite() {
                x = 0.0;
                break;
            }
            if next >= x {
                break;
            }
            x = next.max(0.0);
        }
        beta[i] = x;
    }
    beta
}

/// The greedy forward pass with a one-step look-ahead. Greedy (largest `x_{i+1}`) is optimal
/// while the largest speed reachable from a gridpoint grows with the speed there. Near a joint's
/// turning point (`q'_j ≈ 0`, `q''_j ≠ 0`) it need not: arriving too fast forces the next
/// interval to brake hard, down to rest at worst. So when the next interval's reach decreases at
/// the greedy choice, arrive instead at the speed that maximises that reach.
fn forward(grid: &Grid, beta: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = grid.intervals.len();
    let mut x = vec![0.0; n + 1];
    let mut u = vec![0.0; n];
    for (i, iv) in grid.intervals.iter().enumerate() {
        let (lower, upper) = u_range(grid.bands(i), iv.delta, beta[i + 1], x[i]);
        let reach = |u: f64| (x[i] + 2.0 * iv.delta * u).clamp(0.0, beta[i + 1]);
        let (slowest, mut next) = (reach(lower[0]), reach(upper[0]));
        if let Some(ahead) = grid.intervals.get(i + 1) {
            next = best_arrival(grid.bands(i + 1), ahead.delta, beta[i + 2], slowest, next);
        }
        x[i + 1] = next;
        u[i] = (next - x[i]) / (2.0 * iv.delta);
    }
    (x, u)
}

/// The arrival `x ∈ [lo, hi]` that maximises the next interval's reach
/// `h(x) = x + 2Δ min(upper bounds on u at x)` (the landing bound included): `hi` when `h` is
/// still non-decreasing there, else the crossing of the active falling line with the lowest
/// rising one, found by walking left along the active lines of the concave `h`.
fn best_arrival(bands: &[Band], delta: f64, beta_next: f64, lo: f64, hi: f64) -> f64 {
    // Each upper bound `u <= p + r x` gives a reach line `h = 2Δp + (1 + 2Δr) x`; the landing
    // bound gives the constant `beta_next`. Returns the lowest falling and rising lines at `x`,
    // each as `[value, intercept, slope]`.
    let active = |x: f64| {
        let mut falling = [f64::INFINITY, 0.0, 0.0];
        let mut rising = [beta_next, beta_next, 0.0];
        for b in bands {
            let (c, m) = (2.0 * delta * b.p, 1.0 + 2.0 * delta * b.r);
            let h = c + m * x;
            let lowest = if m < 0.0 { &mut falling } else { &mut rising };
            if h < lowest[0] {
                *lowest = [h, c, m];
            }
        }
        (falling, rising)
    };
    let mut x = hi;
    for _ in 0..NEWTON_STEPS {
        let (falling, rising) = active(x);
        if falling[0] >= rising[0] {
            return x;
        }
        // Left of `x` the falling line rises and the rising one falls: they cross at `x' < x`.
        let cross = (rising[1] - falling[1]) / (falling[2] - rising[2]);
        if cross.is_nan() || cross >= x {
            return x;
        }
        if cross <= lo {
            return lo;
        }
        x = cross;
    }
    x
}

/// Per interval, the largest ratio of exact interior |acceleration| to its (margined) limit
/// over all joints (at least 1).
fn acceleration_excess(grid: &Grid, x: &[f64], u: &[f64], limits: &[JointLimits]) -> Vec<f64> {
    grid.intervals
        .iter()
        .enumerate()
        .map(|(i, iv)| {
            limits
                .iter()
                .enumerate()
                .map(|(j, lim)| {
                    let a = lim.acceleration * (1.0 - MARGIN);
                    max_abs_acceleration(iv, j, x[i], u[i]) / a
                })
                .fold(1.0, f64::max)
        })
        .collect()
}

/// The square of the largest ratio of |velocity| to its limit anywhere (at least 1): `x` is
/// linear on an interval, so its larger end with the exact largest `|q'|` bounds it.
fn velocity_excess(grid: &Grid, x: &[f64], limits: &[JointLimits]) -> f64 {
    let dof = limits.len();
    let mut k2: f64 = 1.0;
    for i in 0..grid.intervals.len() {
        let x_high = x[i].max(x[i + 1]);
        for (j, lim) in limits.iter().enumerate() {
            let slope = grid.slopes[i * dof + j];
            k2 = k2.max(slope * slope * x_high / (lim.velocity * lim.velocity));
        }
    }
    k2
}

/// Shrink the acceleration bands of every interval whose exact interior maximum exceeds a limit
/// by the excess, so that the next solve keeps it inside. `p` and the u-free cap are
/// proportional to the limit; the slopes `r` are not.
fn tighten(grid: &mut Grid, excess: &[f64]) {
    for (iv, &e) in grid.intervals.iter_mut().zip(excess) {
        if e > REFINE_ABOVE {
            grid.bands[iv.bands.clone()]
                .iter_mut()
                .for_each(|b| b.p /= e);
            iv.x_cap /= e;
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_arrival_stops_where_the_next_reach_peaks() {
        // 2Δ = 1. Reach lines: 1 - 2x (falling), 0.5 + x (rising), landing cap 10.
        let bands = [Band { p: 1.0, r: -3.0 }, Band { p: 0.5, r: 0.0 }];
        let peak = best_arrival(&bands, 0.5, 10.0, 0.0, 1.0);
        assert!((peak - 1.0 / 6.0).abs() < 1e-12, "{peak}");
        assert_eq!(best_arrival(&bands, 0.5, 10.0, 0.0, 0.1), 0.1);
        assert_eq!(best_arrival(&bands, 0.5, 10.0, 0.3, 1.0), 0.3);
    }

    #[test]
    fn backward_finds_the_edge_of_the_controllable_set() {
        // Landing at rest needs u = -x/(2Δ) = -x; the lower bound u >= -1 + x/2 allows it up to
        // x = 2/3.
        let segment = Segment {
            h: 1.0,
            joints: vec![[0.0, 1.0, 0.0, 0.0]],
        };
        let grid = Grid {
            intervals: vec![Interval {
                segment: &segment,
                sigma: 0.0,
                delta: 0.5,
                bands: 0..1,
                x_cap: f64::INFINITY,
            }],
            bands: vec![Band { p: 1.0, r: 0.5 }],
            slopes: vec![1.0],
        };
        let beta = backward(&grid, &[100.0, 0.0]);
        assert!((beta[0] - 2.0 / 3.0).abs() < 1e-12, "{beta:?}");
        let (x, u) = forward(&grid, &beta);
        assert_eq!(x[0], 0.0);
        assert!(x[1].abs() < 1e-15 && u[0].abs() < 1e-15, "{x:?} {u:?}");
    }
}
