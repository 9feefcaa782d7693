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

    /// The index of the piece containing `t`, or `None` for a trajectory without pieces.
    fn piece_at(&self, t: f64) -> Option<usize> {
        if self.pieces.is_empty() {
            return None;
        }
        let after = self.pieces.partition_point(|p| p.start <= t);
        Some(after.saturating_sub(1))
    }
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
