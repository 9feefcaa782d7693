//! The timed joint trajectory: the IR between time parameterisation (`timing/`) and the
//! emitter (`emit/`). It is a piecewise polynomial in time, one polynomial per joint per piece,
//! so that sampling at any instant is exact and cheap and the emitter can choose its own density.

/// Highest polynomial degree a piece may carry. Time parameterisation composes a cubic path
/// `q(s)` with a quadratic time law `s(t)`, which gives degree 6, and then averages the motion
/// over a moving window (`timing/smooth.rs`), which integrates it once: degree 7.
pub const MAX_DEGREE: usize = 7;

/// Coefficients of one joint's polynomial on one piece in the power basis of local time
/// `τ = t - piece.start`: `q(τ) = c[0] + c[1] τ + … + c[7] τ⁷` (rad or m).
pub type Poly = [f64; MAX_DEGREE + 1];

/// One time interval `[start, start + duration]` of the trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Start time (s from the trajectory start).
    pub start: f64,
    /// Length of the interval (s), strictly positive.
    pub duration: f64,
    /// One polynomial per joint, in the order of `Trajectory::joint_names`.
    pub joints: Vec<Poly>,
}

/// Position, velocity and acceleration of every joint at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Knot {
    /// Time (s from the trajectory start).
    pub time: f64,
    /// rad or m per joint.
    pub positions: Vec<f64>,
    /// rad/s or m/s per joint.
    pub velocities: Vec<f64>,
    /// rad/s² or m/s² per joint.
    pub accelerations: Vec<f64>,
}

/// A timed trajectory for a set of joints.
///
/// Invariants (established by `timing::parameterise`, relied on by the emitter):
/// - pieces are contiguous and ordered: the first starts at 0, each starts where the previous
///   ends, and every duration is strictly positive, so piece times are strictly increasing;
/// - the trajectory starts and ends at rest (zero velocity for every joint);
/// - it is C²: positions, velocities and accelerations are continuous across pieces (a
///   controller's quintic through sampled points can follow it without overshooting a limit),
///   and at rest with zero acceleration at every stop;
/// - every joint's velocity and acceleration limits hold everywhere, not only at piece ends;
/// - `waypoint_times[k]` is the instant the trajectory passes through input waypoint `k`:
///   exactly at a stop (and the ends), within `a w² / 24` per joint between stops (the moving
///   average of `timing/smooth.rs`, window `w`, acceleration limit `a`); these times are
///   non-decreasing (repeated identical waypoints share one instant), the first is 0 and the
///   last is `duration()`.
///
/// A trajectory with no pieces is a single configuration held for zero time.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    joint_names: Vec<String>,
    waypoint_times: Vec<f64>,
    pieces: Vec<Piece>,
    /// The final configuration (the last waypoint), where the trajectory comes to rest.
    rest: Vec<f64>,
}

impl Trajectory {
    /// Assemble a trajectory; `rest` is the final configuration (the last waypoint). The caller
    /// (time parameterisation) guarantees the invariants documented on the type; this
    /// constructor only checks the shapes in debug builds.
    pub fn new(
        joint_names: Vec<String>,
        waypoint_times: Vec<f64>,
        pieces: Vec<Piece>,
        rest: Vec<f64>,
    ) -> Self {
        debug_assert!(pieces.iter().all(|p| p.joints.len() == joint_names.len()));
        debug_assert!(pieces.iter().all(|p| p.duration > 0.0));
        debug_assert_eq!(rest.len(), joint_names.len());
        Trajectory {
            joint_names,
            waypoint_times,
            pieces,
            rest,
        }
    }

    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// The instant (s) the trajectory passes through each input waypoint.
    pub fn waypoint_times(&self) -> &[f64] {
        &self.waypoint_times
    }

    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.start + p.duration)
    }

    /// Positions, velocities and accelerations at time `t` (s), clamped to `[0, duration()]`.
    /// At a boundary between two pieces the later piece is used. At and after the end the
    /// positions are exactly the final waypoint and the velocities exactly zero (what a
    /// controller checks); the acceleration is the last piece's, braking to rest.
    pub fn sample(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let zeros = vec![0.0; self.dof()];
        let Some(index) = self.piece_at(t) else {
            return (self.rest.clone(), zeros.clone(), zeros);
        };
        if t >= self.duration() {
            let piece = &self.pieces[index];
            let qdd = piece
                .joints
                .iter()
                .map(|p| eval(p, piece.duration).2)
                .collect();
            return (self.rest.clone(), zeros, qdd);
        }
        let piece = &self.pieces[index];
        let tau = (t - piece.start).clamp(0.0, piece.duration);
        let mut q = Vec::with_capacity(self.dof());
        let mut qd = Vec::with_capacity(self.dof());
        let mut qdd = Vec::with_capacity(self.dof());
        for poly in &piece.joints {
            let (p, v, a) = eval(poly, tau);
            q.push(p);
            qd.push(v);
            qdd.push(a);
        }
        (q, qd, qdd)
    }

    /// Knots for emitting: [`Trajectory::knot`] at every instant of
    /// [`Trajectory::knot_times`].
    pub fn knots(&self, dt: f64) -> Vec<Knot> {
        self.knot_times(dt)
            .into_iter()
            .map(|t| self.knot(t))
            .collect()
    }

    /// The instants of the emitted knots: every multiple of `dt` (s) in `[0, duration()]`,
    /// every waypoint time and the final instant, merged into one strictly increasing list
    /// (times closer than 1 µs to an already chosen one are dropped, keeping waypoints and the
    /// end). `dt` must be positive; a non-positive or non-finite `dt` gives only the waypoints.
    /// The emitter samples each knot from these as it writes it, so the output's points are
    /// never all in memory together (8 bytes a point here, against about 500 in the text).
    pub fn knot_times(&self, dt: f64) -> Vec<f64> {
        const MERGE: f64 = 1e-6;
        let end = self.duration();
        let mut times: Vec<(f64, bool)> = self.waypoint_times.iter().map(|&t| (t, true)).collect();
        times.push((end, true));
        if dt > 0.0 && dt.is_finite() {
            let count = (end / dt).floor() as usize;
            times.extend((0..=count).map(|k| (k as f64 * dt, false)));
        }
        // Required instants sort before grid instants at equal times, so they survive merging.
        times.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let mut chosen: Vec<(f64, bool)> = Vec::with_capacity(times.len());
        for (t, required) in times {
            match chosen.last_mut() {
                Some(last) if t - last.0 < MERGE => {
                    if required && !last.1 {
                        *last = (t, true);
                    }
                }
                _ => chosen.push((t, required)),
            }
        }
        chosen.into_iter().map(|(t, _)| t).collect()
    }

    /// Position, velocity and acceleration of every joint at `time` ([`Trajectory::sample`]).
    pub fn knot(&self, time: f64) -> Knot {
        let (positions, velocities, accelerations) = self.sample(time);
        Knot {
            time,
            positions,
            velocities,
            accelerations,
        }
    }

    /// Per joint, upper bounds on `|q̇|` and `|q̈|` over the time span `[start, end]` (s), from
    /// the convex-hull property of each overlapping piece's polynomial in Bernstein form: a
    /// joint that does not move there has bounds 0. Sound (never below the true maximum) up to
    /// a relative margin far above the rounding of the conversion.
    pub fn motion_bounds(&self, start: f64, end: f64) -> (Vec<f64>, Vec<f64>) {
        let mut velocity = vec![0.0; self.dof()];
        let mut acceleration = vec![0.0; self.dof()];
        let first = self.piece_at(start).unwrap_or(0);
        for piece in self.pieces.iter().skip(first) {
            if piece.start > end {
                break;
            }
            let from = (start - piece.start).clamp(0.0, piece.duration);
            let to = (end - piece.start).clamp(0.0, piece.duration);
            if to < from {
                continue;
            }
            for (j, poly) in piece.joints.iter().enumerate() {
                let mut v = [0.0; MAX_DEGREE];
                for (k, c) in v.iter_mut().enumerate() {
                    *c = (k + 1) as f64 * poly[k + 1];
                }
                let mut a = [0.0; MAX_DEGREE - 1];
                for (k, c) in a.iter_mut().enumerate() {
                    *c = (k + 1) as f64 * v[k + 1];
                }
                velocity[j] = f64::max(velocity[j], range_bound(&v, from, to));
                acceleration[j] = f64::max(acceleration[j], range_bound(&a, from, to));
            }
        }
        (velocity, acceleration)
    }

    /// The index of the piece containing `t`, or `None` for a trajectory without pieces.
    fn piece_at(&self, t: f64) -> Option<usize> {
        if self.pieces.is_empty() {
            return None;
        }
        let after = self.pieces.partition_point(|p| p.start <= t);
        Some(after.saturating_sub(1))
    }
}

/// An upper bound on `|p(τ)|` over `τ ∈ [from, to]` for the power-basis polynomial `c`: the
/// largest Bernstein coefficient of `p(from + (to − from) u)` on `u ∈ [0, 1]` in magnitude
/// (the polynomial lies in their convex hull), with a margin for rounding.
#[allow(clippy::needless_range_loop)] // the triangle is indexed by degree on both sides
fn range_bound(c: &[f64], from: f64, to: f64) -> f64 {
    // Pascal's triangle up to the highest degree a piece carries.
    const N: usize = MAX_DEGREE + 1;
    const BINOMIAL: [[f64; N]; N] = {
        let mut t = [[0.0; N]; N];
        let mut n = 0;
        while n < N {
            t[n][0] = 1.0;
            let mut k = 1;
            while k <= n {
                t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0.0 };
                k += 1;
            }
            n += 1;
        }
        t
    };
    let n = c.len().min(N);
    if n == 0 {
        return 0.0;
    }
    if c[1..n].iter().all(|&x| x == 0.0) {
        return c[0].abs();
    }
    let h = to - from;
    // d_k = h^k Σ_{i ≥ k} c_i C(i, k) from^(i−k): the coefficients in u.
    let mut d = [0.0; N];
    let mut scale = 0.0_f64;
    let mut hk = 1.0;
    for k in 0..n {
        let mut sum = 0.0;
        let mut power = 1.0;
        for i in k..n {
            let term = c[i] * BINOMIAL[i][k] * power;
            sum += term;
            scale += (term * hk).abs();
            power *= from;
        }
        d[k] = sum * hk;
        hk *= h;
    }
    let m = n - 1;
    let mut bound = 0.0_f64;
    for j in 0..=m {
        let mut b = 0.0;
        for k in 0..=j {
            b += BINOMIAL[j][k] / BINOMIAL[m][k] * d[k];
        }
        bound = bound.max(b.abs());
    }
    bound + 1e-12 * scale
}

/// Value, first and second derivative of a polynomial at `tau` (Horner).
fn eval(poly: &Poly, tau: f64) -> (f64, f64, f64) {
    let mut p = 0.0;
    let mut v = 0.0;
    let mut a = 0.0;
    for &c in poly.iter().rev() {
        a = a * tau + 2.0 * v;
        v = v * tau + p;
        p = p * tau + c;
    }
    (p, v, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horner_derivatives_match_the_closed_form() {
        // q = 1 + 2τ + 3τ² + 4τ³
        let poly = [1.0, 2.0, 3.0, 4.0, 0.0, 0.0, 0.0, 0.0];
        let (p, v, a) = eval(&poly, 0.5);
        assert!((p - (1.0 + 1.0 + 0.75 + 0.5)).abs() < 1e-12);
        assert!((v - (2.0 + 3.0 + 3.0)).abs() < 1e-12);
        assert!((a - (6.0 + 12.0)).abs() < 1e-12);
    }

    /// The Bernstein bound is never below the sampled maximum and is exact where the extreme
    /// is at an end; a joint held still has bounds 0.
    #[test]
    fn motion_bounds_cover_the_sampled_motion() {
        let mut rng = lfoc_core::rng::SplitMix64::new(7);
        for _ in 0..200 {
            let mut poly = [0.0; MAX_DEGREE + 1];
            for c in poly.iter_mut() {
                *c = rng.uniform(-2.0, 2.0);
            }
            let traj = Trajectory::new(
                vec!["j".into(), "still".into()],
                vec![0.0, 1.5],
                vec![Piece {
                    start: 0.0,
                    duration: 1.5,
                    joints: vec![poly, [0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]],
                }],
                vec![0.0, 0.3],
            );
            let (start, end) = (rng.uniform(0.2, 0.7), rng.uniform(0.8, 1.5));
            let (v, a) = traj.motion_bounds(start, end);
            assert_eq!((v[1], a[1]), (0.0, 0.0));
            for k in 0..=400 {
                let t = start + (end - start) * k as f64 / 400.0;
                let (_, qd, qdd) = traj.sample(t);
                assert!(qd[0].abs() <= v[0], "|q̇| {} > bound {}", qd[0].abs(), v[0]);
                assert!(
                    qdd[0].abs() <= a[0],
                    "|q̈| {} > bound {}",
                    qdd[0].abs(),
                    a[0]
                );
            }
        }
    }

    #[test]
    fn knots_are_strictly_increasing_and_keep_waypoints() {
        let piece = |start: f64| Piece {
            start,
            duration: 1.0,
            joints: vec![[start, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]],
        };
        let traj = Trajectory::new(
            vec!["j".into()],
            vec![0.0, 1.0, 1.0, 2.0],
            vec![piece(0.0), piece(1.0)],
            vec![0.0],
        );
        let knots = traj.knots(0.3);
        let times: Vec<f64> = knots.iter().map(|k| k.time).collect();
        assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
        assert_eq!(times.first(), Some(&0.0));
        assert_eq!(times.last(), Some(&2.0));
        assert!(times.contains(&1.0));
        assert_eq!(
            knots[times.iter().position(|&t| t == 1.0).unwrap()].positions,
            vec![1.0]
        );
    }
}
