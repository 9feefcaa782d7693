//! The geometric path `q(s)` that time parameterisation moves along: natural cubic splines
//! through the (de-duplicated) waypoints, one spline per stretch between required stops, joined
//! end to end in the path parameter `s`.
//!
//! Breaking the spline at a stop lets the path turn a corner there (the robot is at rest, so
//! the path need not be smooth) and keeps one stretch's shape from disturbing the next. Inside a
//! stretch the path is C² in `s`, which makes the trajectory C¹ in time whatever the time law.
//!
//! The spacing of the spline knots in `s` is *time-like*: the length of segment `k` is the
//! shortest time any joint needs to cover its displacement from rest to rest under its own
//! velocity and acceleration limits, `max_j max(|Δq_j| / v_j, 2 √(|Δq_j| / a_j))`. A spline
//! parameterised this way bends where the robot will be slow and stays straight where it will
//! be fast, which is close to the shape a time-optimal trajectory through the waypoints has. On
//! the benchmark path (steps of even size) it times within 0.1% of uniform spacing; on paths
//! with uneven steps (a 0.4 rad step, then three 1 cm steps, repeated) the trajectories came
//! out 29% shorter than with uniform spacing, because a uniformly spaced spline swings wide
//! through the short steps.

use super::JointLimits;

/// One cubic segment of the path between two consecutive distinct waypoints; segments follow
/// one another in `s`, each with its own local parameter.
#[derive(Clone, Debug)]
pub(crate) struct Segment {
    /// Length of the segment in `s` (positive).
    pub h: f64,
    /// Per joint, `q(σ) = c[0] + c[1] σ + c[2] σ² + c[3] σ³` with the local parameter `σ ∈ [0, h]`.
    pub joints: Vec<[f64; 4]>,
}

impl Segment {
    /// `(dq/ds, d²q/ds²)` of joint `j` at local parameter `sigma`.
    pub fn derivatives(&self, j: usize, sigma: f64) -> (f64, f64) {
        let c = &self.joints[j];
        (
            c[1] + sigma * (2.0 * c[2] + 3.0 * c[3] * sigma),
            2.0 * c[2] + 6.0 * c[3] * sigma,
        )
    }

    /// The largest `|dq/ds|` of joint `j` over `σ ∈ [a, b]` (a quadratic: ends and vertex).
    pub fn max_abs_slope(&self, j: usize, a: f64, b: f64) -> f64 {
        let c = &self.joints[j];
        let mut best = self
            .derivatives(j, a)
            .0
            .abs()
            .max(self.derivatives(j, b).0.abs());
        if c[3] != 0.0 {
            let vertex = -c[2] / (3.0 * c[3]);
            if vertex > a && vertex < b {
                best = best.max(self.derivatives(j, vertex).0.abs());
            }
        }
        best
    }
}

/// The whole path: segments in order; segment `k` runs from distinct waypoint `k` to `k + 1`.
#[derive(Clone, Debug)]
pub(crate) struct Path {
    pub segments: Vec<Segment>,
}

/// Build the path through `points` (distinct consecutive configurations); `stops[k]` marks a
/// required stop at point `k` (the ends are always stops).
pub(crate) fn build(points: &[Vec<f64>], stops: &[bool], limits: &[JointLimits]) -> Path {
    let spacing: Vec<f64> = points
        .windows(2)
        .map(|w| segment_length(&w[0], &w[1], limits))
        .collect();
    let mut segments = Vec::with_capacity(spacing.len());
    let mut start = 0;
    while start + 1 < points.len() {
        let mut end = start + 1;
        while end + 1 < points.len() && !stops[end] {
            end += 1;
        }
        segments.extend(natural_spline(&points[start..=end], &spacing[start..end]));
        start = end;
    }
    Path { segments }
}

/// Time-like knot spacing (see the module prose).
fn segment_length(a: &[f64], b: &[f64], limits: &[JointLimits]) -> f64 {
    let length = a
        .iter()
        .zip(b)
        .zip(limits)
        .map(|((qa, qb), lim)| {
            let d = (qb - qa).abs();
            (d / lim.velocity).max(2.0 * (d / lim.acceleration).sqrt())
        })
        .fold(0.0, f64::max);
    // Distinct waypoints always differ somewhere, but keep the spline solvable regardless.
    length.max(1e-12)
}

/// Natural cubic spline (zero second derivative at both ends) through `points` with knot
/// spacing `h`, one tridiagonal solve per joint (Thomas algorithm).
fn natural_spline(points: &[Vec<f64>], h: &[f64]) -> Vec<Segment> {
    let n = points.len() - 1;
    let dof = points[0].len();
    let mut segments: Vec<Segment> = h
        .iter()
        .map(|&h| Segment {
            h,
            joints: vec![[0.0; 4]; dof],
        })
        .collect();
    let mut m = vec![0.0; n + 1];
    let mut diag = vec![0.0; n + 1];
    let mut rhs = vec![0.0; n + 1];
    // `j` indexes the inner (joint) dimension of `points[i][j]`, which no iterator expresses.
    #[allow(clippy::needless_range_loop)]
    for j in 0..dof {
        // Second derivatives m[1..n-1]; m[0] = m[n] = 0.
        m.iter_mut().for_each(|x| *x = 0.0);
        for i in 1..n {
            let slope_after = (points[i + 1][j] - points[i][j]) / h[i];
            let slope_before = (points[i][j] - points[i - 1][j]) / h[i - 1];
            diag[i] = 2.0 * (h[i - 1] + h[i]);
            rhs[i] = 6.0 * (slope_after - slope_before);
        }
        for i in 2..n {
            let w = h[i - 1] / diag[i - 1];
            diag[i] -= w * h[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        for i in (1..n).rev() {
            let upper = if i + 1 < n { h[i] * m[i + 1] } else { 0.0 };
            m[i] = (rhs[i] - upper) / diag[i];
        }
        for (i, segment) in segments.iter_mut().enumerate() {
            let hi = h[i];
            let (qa, qb) = (points[i][j], points[i + 1][j]);
            segment.joints[j] = [
                qa,
                (qb - qa) / hi - hi * (2.0 * m[i] + m[i + 1]) / 6.0,
                m[i] / 2.0,
                (m[i + 1] - m[i]) / (6.0 * hi),
            ];
        }
    }
    segments
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(n: usize) -> Vec<JointLimits> {
        (0..n)
            .map(|j| JointLimits {
                name: format!("j{j}"),
                velocity: 1.0,
                acceleration: 2.0,
            })
            .collect()
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn spline_interpolates_and_is_c2_inside_a_stretch() {
        let points = vec![
            vec![0.0, 1.0],
            vec![0.5, 0.2],
            vec![0.1, 0.4],
            vec![0.9, -0.3],
        ];
        let path = build(&points, &[true, false, false, true], &limits(2));
        assert_eq!(path.segments.len(), 3);
        for (k, seg) in path.segments.iter().enumerate() {
            for j in 0..2 {
                let c = seg.joints[j];
                let end = c[0] + seg.h * (c[1] + seg.h * (c[2] + seg.h * c[3]));
                assert!((c[0] - points[k][j]).abs() < 1e-12);
                assert!((end - points[k + 1][j]).abs() < 1e-12);
            }
        }
        for w in path.segments.windows(2) {
            for j in 0..2 {
                let (d1a, d2a) = w[0].derivatives(j, w[0].h);
                let (d1b, d2b) = w[1].derivatives(j, 0.0);
                assert!((d1a - d1b).abs() < 1e-9 && (d2a - d2b).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_stop_splits_the_spline_into_straight_stretches() {
        let points = vec![vec![0.0], vec![1.0], vec![0.0]];
        let path = build(&points, &[true, true, true], &limits(1));
        for seg in &path.segments {
            assert_eq!(seg.joints[0][2], 0.0);
            assert_eq!(seg.joints[0][3], 0.0);
        }
    }
}
