//! Time parameterisation is a pure function `(&[Waypoint], &[JointLimits]) -> Trajectory`: it
//! times a joint path under each joint's velocity and acceleration limits, or says with numbers
//! which waypoint or joint makes that impossible.
//!
//! # Algorithm
//!
//! 1. **Validate and de-duplicate.** Non-finite positions, mismatched lengths and non-positive
//!    limits are errors. Consecutive identical waypoints are merged (a stop on either is a stop
//!    on the merged one); they share one instant in the output.
//! 2. **Path** (`path.rs`). Natural cubic splines through the waypoints in a time-like path
//!    parameter `s`, broken at every required stop. The path passes exactly through every
//!    waypoint and is C² between stops.
//! 3. **Time law** (`topp.rs`). Time-optimal path parameterisation by reachability analysis
//!    (TOPP-RA: H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path Parameterization
//!    Based on Reachability Analysis", IEEE T-RO 34(3), 2018) on a grid of `GRID_PER_SEGMENT`
//!    intervals per waypoint segment, with `ṡ` forced to zero at the ends and at stops. Unlike
//!    TOPP-RA proper, each interval's acceleration is constrained at both of its ends and the
//!    velocity over its whole length. The exact maximum inside every interval (joint
//!    acceleration is a quadratic in `s` there) then tightens the intervals that exceed a limit
//!    by more than 5% for one re-solve, and a final pass rescales time uniformly by whatever
//!    excess remains, so the limits hold everywhere, not only at gridpoints.
//!    The law is solved for [`HEADROOM`] (97 %) of every limit.
//! 4. **Trajectory** (`compose.rs`). On each grid interval `s(t)` is quadratic, so `q(s(t))` is
//!    a degree-6 polynomial in time.
//! 5. **Continuous acceleration** (`smooth.rs`). The time-optimal law is bang-bang: its
//!    acceleration jumps from one limit to the other, which a controller's quintic through the
//!    emitted points cannot follow without overshooting the limit (by up to 75 %). Each
//!    stop-to-stop section is replaced by its moving average over [`SMOOTHING`] (40 ms): its
//!    velocities and accelerations are means of the original's, so the limits still hold
//!    exactly, the acceleration is continuous, and the pieces have degree 7. Stops are reached
//!    exactly, at rest with zero acceleration; between them the motion leaves the joint path by
//!    at most `a w² / 24` (0.1 mrad). Each section lasts 40 ms longer.
//!
//! The result is time-optimal for the chosen path and 97 % of the limits up to the grid
//! resolution and the 40 ms per section; other paths through the same waypoints could be
//! faster, but the spline's time-like spacing keeps this one close to the shape a time-optimal
//! trajectory has. Velocity and acceleration are continuous everywhere (the trajectory is C²),
//! velocity zero only at the ends and at stops.
//!
//! Accepted: two waypoints `[0]`, `[1]` with limits `v = 1, a = 2` give the trapezoidal
//! rest-to-rest motion at 97 % of them (0.5 s accelerating, 0.531 s cruising, 0.5 s braking),
//! averaged over 40 ms: 1.571 s.
//! Rejected: a waypoint `[NaN]` gives `TimingError::NonFinite { waypoint: 0, joint: 0, .. }`.

mod compose;
mod path;
mod smooth;
mod topp;

use crate::trajectory::Trajectory;

/// Width (s) of the moving average that makes the time-optimal motion C² (`smooth.rs`): twice the
/// emitter's 20 ms point spacing, so that a controller's quintic through the points stays within
/// [`HEADROOM`] of the motion (its overshoot is about `0.42 × spacing / width` of a full
/// acceleration reversal: 2 %). Every stop-to-stop section lasts this much longer.
pub const SMOOTHING: f64 = 0.04;

/// The time law uses this fraction of every velocity and acceleration limit, leaving the rest
/// for the controller's interpolation between the emitted points (see [`SMOOTHING`]).
pub const HEADROOM: f64 = 0.97;

/// Grid intervals per segment between two distinct waypoints. More is closer to time-optimal
/// and slower to compute; see BENCHMARKS.md "Time parameterisation".
pub const GRID_PER_SEGMENT: usize = 12;

/// One configuration the trajectory must pass through.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// Joint positions (rad or m), in the order of the limits.
    pub q: Vec<f64>,
    /// The robot must be at rest here (grasp, release, before a guarded segment).
    pub stop: bool,
}

/// One joint's name and limits.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimits {
    /// Joint name, carried into the trajectory.
    pub name: String,
    /// Largest |velocity| (rad/s or m/s), positive.
    pub velocity: f64,
    /// Largest |acceleration| (rad/s² or m/s²), positive.
    pub acceleration: f64,
}

/// Why a path cannot be timed. Indices are 0-based positions in the caller's slices.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TimingError {
    #[error("the path has no waypoints")]
    EmptyPath,
    #[error("no joint limits were given, so the path has no joints")]
    NoJoints,
    #[error("waypoint {waypoint} has {found} joint positions but there are {expected} joints")]
    LengthMismatch {
        waypoint: usize,
        expected: usize,
        found: usize,
    },
    #[error(
        "waypoint {waypoint}, joint {joint} ({name}): position {value} is not a finite number"
    )]
    NonFinite {
        waypoint: usize,
        joint: usize,
        name: String,
        value: f64,
    },
    #[error("joint {joint} ({name}): {quantity} limit {value} must be a positive finite number")]
    BadLimit {
        joint: usize,
        name: String,
        quantity: &'static str,
        value: f64,
    },
    #[error("time parameterisation stalled in segment {segment}: the path speed reached zero away from a stop")]
    Stalled { segment: usize },
}

/// Time `path` under `limits` (one per joint, in the waypoints' joint order). See the module
/// documentation for the algorithm and guarantees.
pub fn parameterise(path: &[Waypoint], limits: &[JointLimits]) -> Result<Trajectory, TimingError> {
    parameterise_on_grid(path, limits, GRID_PER_SEGMENT)
}

/// `parameterise` with `per_segment` grid intervals (at least 1) between consecutive distinct
/// waypoints instead of `GRID_PER_SEGMENT`: the knob that trades compute time for duration.
pub fn parameterise_on_grid(
    path: &[Waypoint],
    limits: &[JointLimits],
    per_segment: usize,
) -> Result<Trajectory, TimingError> {
    let per_segment = per_segment.max(1);
    validate(path, limits)?;
    let names: Vec<String> = limits.iter().map(|l| l.name.clone()).collect();
    let (points, stops, index_of_input) = deduplicate(path);
    if points.len() == 1 {
        let times = vec![0.0; path.len()];
        return Ok(Trajectory::new(names, times, Vec::new(), points[0].clone()));
    }
    let geometry = path::build(&points, &stops, limits);
    let within: Vec<JointLimits> = limits
        .iter()
        .map(|l| JointLimits {
            name: l.name.clone(),
            velocity: l.velocity * HEADROOM,
            acceleration: l.acceleration * HEADROOM,
        })
        .collect();
    let profile = topp::solve(&geometry, &stops, &within, per_segment)?;
    let rest = points[points.len() - 1].clone();
    let raw = compose::trajectory(names, &geometry, &profile, &index_of_input, rest);
    Ok(smooth::trajectory(
        &raw,
        &points,
        &stops,
        &index_of_input,
        per_segment,
        SMOOTHING,
    ))
}

fn validate(path: &[Waypoint], limits: &[JointLimits]) -> Result<(), TimingError> {
    if path.is_empty() {
        return Err(TimingError::EmptyPath);
    }
    if limits.is_empty() {
        return Err(TimingError::NoJoints);
    }
    for (joint, lim) in limits.iter().enumerate() {
        for (quantity, value) in [
            ("velocity", lim.velocity),
            ("acceleration", lim.acceleration),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TimingError::BadLimit {
                    joint,
                    name: lim.name.clone(),
                    quantity,
                    value,
                });
            }
        }
    }
    for (waypoint, wp) in path.iter().enumerate() {
        if wp.q.len() != limits.len() {
            return Err(TimingError::LengthMismatch {
                waypoint,
                expected: limits.len(),
                found: wp.q.len(),
            });
        }
        if let Some(joint) = wp.q.iter().position(|v| !v.is_finite()) {
            return Err(TimingError::NonFinite {
                waypoint,
                joint,
                name: limits[joint].name.clone(),
                value: wp.q[joint],
            });
        }
    }
    Ok(())
}

/// Distinct consecutive configurations, their stop flags (the ends are stops), and for every
/// input waypoint the index of the distinct configuration it became.
fn deduplicate(path: &[Waypoint]) -> (Vec<Vec<f64>>, Vec<bool>, Vec<usize>) {
    let mut points: Vec<Vec<f64>> = Vec::with_capacity(path.len());
    let mut stops: Vec<bool> = Vec::with_capacity(path.len());
    let mut index_of_input = Vec::with_capacity(path.len());
    for wp in path {
        let same = points.last().is_some_and(|last| last == &wp.q);
        if same {
            let last = stops.len() - 1;
            stops[last] |= wp.stop;
        } else {
            points.push(wp.q.clone());
            stops.push(wp.stop);
        }
        index_of_input.push(points.len() - 1);
    }
    stops[0] = true;
    let last = stops.len() - 1;
    stops[last] = true;
    (points, stops, index_of_input)
}
