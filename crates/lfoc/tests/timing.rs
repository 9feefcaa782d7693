//! Time parameterisation, checked from the outside: an independent checker samples every
//! trajectory every millisecond through `Trajectory::sample` only, and cross-checks the sampled
//! derivatives against finite differences of the sampled positions. It shares no code with the
//! parameteriser.

// The benchmark path lives outside the crate; tests read it directly, as the CLI would.
#![allow(clippy::disallowed_methods)]
// The checker compares several per-joint arrays at joint index `j`; an index reads clearest.
#![allow(clippy::needless_range_loop)]

use lfoc::timing::{parameterise, JointLimits, TimingError, Waypoint, HEADROOM, SMOOTHING};
use lfoc::trajectory::Trajectory;

const SHARED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared");
/// Sampling period of the checker (s).
const H: f64 = 1e-3;
/// Relative tolerance on limits: rounding only.
const TOL: f64 = 1e-6;

// ---------------------------------------------------------------------------------------------
// The checker

fn check(traj: &Trajectory, path: &[Waypoint], limits: &[JointLimits]) {
    let dof = limits.len();
    let duration = traj.duration();
    let times = traj.waypoint_times();
    assert_eq!(times.len(), path.len(), "one time per input waypoint");
    assert_eq!(times[0], 0.0, "the first waypoint is at t = 0");
    assert!(
        (times[times.len() - 1] - duration).abs() < 1e-9,
        "the last waypoint ends it"
    );
    assert!(
        times.windows(2).all(|w| w[1] >= w[0]),
        "waypoint times are monotone: {times:?}"
    );
    check_pieces(traj);
    // joint_trajectory_controller rejects a non-zero final velocity (formats.md §3.4).
    let (_, final_velocity, _) = traj.sample(duration);
    assert!(
        final_velocity.iter().all(|&v| v == 0.0),
        "final velocity {final_velocity:?}"
    );

    // Passes exactly through every stop (and the ends), at rest; through every other waypoint
    // within the moving average's bound `a w² / 24`, moving.
    for (k, (wp, &t)) in path.iter().zip(times).enumerate() {
        let (q, qd, _) = traj.sample(t);
        let repeated =
            (k > 0 && path[k - 1].q == wp.q) || (k + 1 < path.len() && path[k + 1].q == wp.q);
        let must_stop =
            k == 0 || k + 1 == path.len() || wp.stop || repeated && stop_in_run(path, k);
        for j in 0..dof {
            let bound = if must_stop {
                1e-9
            } else {
                limits[j].acceleration * SMOOTHING * SMOOTHING / 24.0 + 1e-9
            };
            assert!(
                (q[j] - wp.q[j]).abs() < bound,
                "waypoint {k} joint {j}: {} vs {} (bound {bound})",
                q[j],
                wp.q[j]
            );
        }
        let speed = qd.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if must_stop {
            assert!(
                speed < 1e-9,
                "waypoint {k} should be at rest, speed {speed}"
            );
        } else if !repeated && moves_through(path, k) {
            // A joint reversing at a waypoint may pass it at zero velocity, but one moving
            // monotonically through it only halts if the whole robot stops there.
            assert!(
                speed > 1e-6,
                "waypoint {k} is not a stop but the robot halts there"
            );
        }
    }

    // Every limit everywhere, sampled every millisecond, plus finite differences of positions.
    let steps = (duration / H).floor() as usize;
    let mut samples: Vec<f64> = (0..=steps).map(|k| k as f64 * H).collect();
    if duration - samples[samples.len() - 1] > 1e-12 {
        samples.push(duration);
    }
    let states: Vec<_> = samples.iter().map(|&t| traj.sample(t)).collect();
    for (s, (t, (_, qd, qdd))) in samples.iter().zip(&states).enumerate() {
        for j in 0..dof {
            let (v, a) = (limits[j].velocity, limits[j].acceleration);
            assert!(
                qd[j].abs() <= v * (1.0 + TOL),
                "t={t} joint {j}: |v| {} > {v}",
                qd[j]
            );
            assert!(
                qdd[j].abs() <= a * (1.0 + TOL),
                "t={t} joint {j}: |a| {} > {a}",
                qdd[j]
            );
            if s + 1 < samples.len() && s > 0 && samples[s + 1] - samples[s] == H {
                let (prev, next) = (&states[s - 1].0, &states[s + 1].0);
                let here = &states[s].0;
                // A first difference is the mean velocity over the step and a second difference
                // a weighted mean of the acceleration, so both obey the limits exactly.
                let fd_v = (next[j] - here[j]) / H;
                let fd_a = (next[j] - 2.0 * here[j] + prev[j]) / (H * H);
                assert!(
                    fd_v.abs() <= v * (1.0 + TOL) + 1e-9,
                    "t={t} joint {j}: FD |v| {fd_v}"
                );
                assert!(
                    fd_a.abs() <= a * (1.0 + TOL) + 1e-6,
                    "t={t} joint {j}: FD |a| {fd_a}"
                );
                // The sampled velocity is the derivative of the sampled positions.
                let central = (next[j] - prev[j]) / (2.0 * H);
                assert!(
                    (central - qd[j]).abs() <= a * H + 1e-9,
                    "t={t} joint {j}: qd {} vs FD {central}",
                    qd[j]
                );
            }
        }
    }
}

/// Pieces tile `[0, duration]` and velocity and acceleration are continuous across every
/// boundary (C²).
fn check_pieces(traj: &Trajectory) {
    let pieces = traj.pieces();
    let mut end = 0.0;
    for (k, piece) in pieces.iter().enumerate() {
        assert!(
            piece.duration > 0.0,
            "piece {k} has duration {}",
            piece.duration
        );
        assert!(
            (piece.start - end).abs() < 1e-9,
            "piece {k} starts at {} not {end}",
            piece.start
        );
        end = piece.start + piece.duration;
    }
    for piece in pieces.iter().skip(1) {
        let (q0, v0, a0) = traj.sample(piece.start - 1e-9);
        let (q1, v1, a1) = traj.sample(piece.start);
        for j in 0..traj.dof() {
            assert!(
                (q0[j] - q1[j]).abs() < 1e-7,
                "position jump at t={}",
                piece.start
            );
            assert!(
                (v0[j] - v1[j]).abs() < 1e-5,
                "velocity jump at t={}",
                piece.start
            );
            assert!(
                (a0[j] - a1[j]).abs() < 1e-4,
                "acceleration jump at t={}: {} to {}",
                piece.start,
                a0[j],
                a1[j]
            );
        }
    }
}

/// Whether some joint moves strictly monotonically through waypoint `k`.
fn moves_through(path: &[Waypoint], k: usize) -> bool {
    (0..path[k].q.len()).any(|j| {
        let before = path[k].q[j] - path[k - 1].q[j];
        let after = path[k + 1].q[j] - path[k].q[j];
        before * after > 0.0
    })
}

/// Whether some waypoint in the run of identical configurations around `k` is a stop.
fn stop_in_run(path: &[Waypoint], k: usize) -> bool {
    let mut lo = k;
    while lo > 0 && path[lo - 1].q == path[k].q {
        lo -= 1;
    }
    let mut hi = k;
    while hi + 1 < path.len() && path[hi + 1].q == path[k].q {
        hi += 1;
    }
    lo == 0 || hi + 1 == path.len() || path[lo..=hi].iter().any(|w| w.stop)
}

// ---------------------------------------------------------------------------------------------
// Inputs

fn limits(v: &[f64], a: &[f64]) -> Vec<JointLimits> {
    v.iter()
        .zip(a)
        .enumerate()
        .map(|(j, (&velocity, &acceleration))| JointLimits {
            name: format!("joint{j}"),
            velocity,
            acceleration,
        })
        .collect()
}

fn via(q: &[f64]) -> Waypoint {
    Waypoint {
        q: q.to_vec(),
        stop: false,
    }
}

/// A small deterministic generator (xorshift64*), so random paths are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn bench_input() -> Option<(Vec<Waypoint>, Vec<JointLimits>)> {
    let dir = format!("{SHARED}/bench/timing");
    let (Ok(csv), Ok(json)) = (
        std::fs::read_to_string(format!("{dir}/timing_path_fetch8.csv")),
        std::fs::read_to_string(format!("{dir}/timing_path_fetch8.json")),
    ) else {
        println!("skipped: the benchmark path {dir} is absent");
        return None;
    };
    let meta: serde_json::Value = serde_json::from_str(&json).unwrap();
    let numbers = |key: &str| -> Vec<f64> {
        meta[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let path = csv
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            via(&l
                .split(',')
                .map(|v| v.trim().parse().unwrap())
                .collect::<Vec<f64>>())
        })
        .collect();
    let mut limits = limits(&numbers("vmax"), &numbers("amax"));
    for (lim, name) in limits.iter_mut().zip(meta["names"].as_array().unwrap()) {
        lim.name = name.as_str().unwrap().to_string();
    }
    Some((path, limits))
}

// ---------------------------------------------------------------------------------------------
// Tests

#[test]
fn bench_path_is_limit_safe_and_near_time_optimal() {
    let Some((path, limits)) = bench_input() else {
        return;
    };
    let traj = parameterise(&path, &limits).unwrap();
    check(&traj, &path, &limits);
    // TOPP-RA's 30.66 s (which overshoots acceleration) and Ruckig's stop-and-go 45.93 s.
    assert!(
        traj.duration() < 30.66 * 1.05,
        "duration {} s",
        traj.duration()
    );
    assert_eq!(traj.joint_names()[0], "torso_lift_joint");
}

#[test]
fn bench_path_with_stops_rests_exactly_there() {
    let Some((mut path, limits)) = bench_input() else {
        return;
    };
    for k in [7, 20, 21, 33] {
        path[k].stop = true;
    }
    let traj = parameterise(&path, &limits).unwrap();
    check(&traj, &path, &limits);
}

#[test]
fn random_paths_hold_every_limit() {
    let mut rng = Rng(0x5eed_0005);
    for case in 0..200 {
        let dof = 1 + (rng.next() * 8.0) as usize;
        let v: Vec<f64> = (0..dof).map(|_| rng.range(0.1, 3.0)).collect();
        let a: Vec<f64> = (0..dof).map(|_| rng.range(0.3, 6.0)).collect();
        let scale = if case % 5 == 4 {
            1e-4
        } else {
            rng.range(0.05, 1.0)
        };
        let count = 2 + (rng.next() * 25.0) as usize;
        let mut q: Vec<f64> = (0..dof).map(|_| rng.range(-1.0, 1.0)).collect();
        let mut path = vec![via(&q)];
        for _ in 1..count {
            if rng.next() >= 0.1 {
                q.iter_mut().for_each(|x| *x += rng.range(-scale, scale));
            }
            path.push(Waypoint {
                q: q.clone(),
                stop: rng.next() < 0.15,
            });
        }
        let limits = limits(&v, &a);
        let traj = parameterise(&path, &limits).unwrap_or_else(|e| panic!("case {case}: {e}"));
        check(&traj, &path, &limits);
    }
}

#[test]
fn straight_rest_to_rest_motion_matches_the_trapezoidal_profile() {
    // d = 1 at 97 % of v = 1, a = 2: accelerate 0.5 s, cruise 0.531 s, decelerate 0.5 s, and
    // the moving average's 40 ms.
    let limits = limits(&[1.0], &[2.0]);
    let path = [via(&[0.0]), via(&[1.0])];
    let traj = parameterise(&path, &limits).unwrap();
    check(&traj, &path, &limits);
    let (v, a) = (HEADROOM, 2.0 * HEADROOM);
    let optimal = 2.0 * v / a + (1.0 - v * v / a) / v + SMOOTHING;
    assert!(
        traj.duration() >= optimal - 1e-9 && traj.duration() < optimal * 1.02,
        "{} against {optimal}",
        traj.duration()
    );
}

#[test]
fn repeated_waypoints_share_an_instant() {
    let limits = limits(&[1.0, 1.0], &[1.0, 1.0]);
    let path = [
        via(&[0.0, 0.0]),
        via(&[0.0, 0.0]),
        via(&[0.3, 0.1]),
        via(&[0.3, 0.1]),
        via(&[0.5, -0.2]),
    ];
    let traj = parameterise(&path, &limits).unwrap();
    check(&traj, &path, &limits);
    let t = traj.waypoint_times();
    assert_eq!(t[0], t[1]);
    assert_eq!(t[2], t[3]);
}

#[test]
fn a_single_configuration_is_a_zero_length_trajectory() {
    let limits = limits(&[1.0], &[1.0]);
    let path = [via(&[0.25]), via(&[0.25])];
    let traj = parameterise(&path, &limits).unwrap();
    assert_eq!(traj.duration(), 0.0);
    assert_eq!(traj.waypoint_times(), &[0.0, 0.0]);
    assert_eq!(traj.sample(0.0).0, vec![0.25]);
    assert_eq!(traj.knots(0.01).len(), 1);
}

#[test]
fn same_input_gives_the_same_trajectory() {
    let limits = limits(&[1.0, 2.0], &[1.5, 1.5]);
    let path = [via(&[0.0, 0.0]), via(&[0.3, -0.2]), via(&[0.1, 0.4])];
    assert_eq!(parameterise(&path, &limits), parameterise(&path, &limits));
}

#[test]
fn knots_cover_the_trajectory_in_strictly_increasing_time() {
    let limits = limits(&[1.0, 2.0], &[1.5, 1.5]);
    let path = [via(&[0.0, 0.0]), via(&[0.3, -0.2]), via(&[0.1, 0.4])];
    let traj = parameterise(&path, &limits).unwrap();
    let knots = traj.knots(0.1);
    assert!(knots.windows(2).all(|w| w[1].time > w[0].time));
    assert_eq!(knots.last().unwrap().time, traj.duration());
    assert!(knots
        .last()
        .unwrap()
        .velocities
        .iter()
        .all(|v| v.abs() < 1e-9));
    for &t in traj.waypoint_times() {
        assert!(
            knots.iter().any(|k| k.time == t),
            "waypoint time {t} is a knot"
        );
    }
}

#[test]
fn bad_input_is_an_error_with_numbers() {
    let ok = limits(&[1.0, 1.0], &[1.0, 1.0]);
    let two = |a: &[f64], b: &[f64]| vec![via(a), via(b)];
    let cases: Vec<(Vec<Waypoint>, Vec<JointLimits>, TimingError)> = vec![
        (vec![], ok.clone(), TimingError::EmptyPath),
        (two(&[0.0], &[1.0]), vec![], TimingError::NoJoints),
        (
            two(&[0.0, 0.0], &[1.0]),
            ok.clone(),
            TimingError::LengthMismatch {
                waypoint: 1,
                expected: 2,
                found: 1,
            },
        ),
        (
            two(&[0.0, 0.0], &[1.0, f64::INFINITY]),
            ok.clone(),
            TimingError::NonFinite {
                waypoint: 1,
                joint: 1,
                name: "joint1".into(),
                value: f64::INFINITY,
            },
        ),
        (
            two(&[0.0, 0.0], &[1.0, 1.0]),
            limits(&[1.0, 1.0], &[1.0, 0.0]),
            TimingError::BadLimit {
                joint: 1,
                name: "joint1".into(),
                quantity: "acceleration",
                value: 0.0,
            },
        ),
        (
            two(&[0.0, 0.0], &[1.0, 1.0]),
            limits(&[-2.0, 1.0], &[1.0, 1.0]),
            TimingError::BadLimit {
                joint: 0,
                name: "joint0".into(),
                quantity: "velocity",
                value: -2.0,
            },
        ),
    ];
    for (path, limits, expected) in cases {
        assert_eq!(parameterise(&path, &limits), Err(expected));
    }
    // NaN is not equal to itself, so match on the numbers instead.
    let err = parameterise(&two(&[f64::NAN, 0.0], &[1.0, 1.0]), &ok).unwrap_err();
    assert!(
        matches!(err, TimingError::NonFinite { waypoint: 0, joint: 0, value, .. } if value.is_nan())
    );
    assert!(
        err.to_string().contains("waypoint 0, joint 0 (joint0)"),
        "{err}"
    );
}

#[test]
fn tiny_steps_and_extreme_limits_are_timed() {
    let cases: Vec<(Vec<Waypoint>, Vec<JointLimits>)> = vec![
        (
            vec![
                via(&[0.0, 0.0]),
                via(&[1e-10, 0.0]),
                via(&[1e-10, 2e-10]),
                via(&[0.5, 0.5]),
            ],
            limits(&[1.0, 1.0], &[1.0, 1.0]),
        ),
        (
            vec![via(&[0.0, 3.0]), via(&[0.2, 2.5]), via(&[-0.1, 2.9])],
            limits(&[1e-3, 1e3], &[1e3, 1e-3]),
        ),
        // A joint that never moves alongside one that does.
        (
            vec![
                via(&[0.7, 0.0]),
                via(&[0.7, 0.4]),
                via(&[0.7, -0.3]),
                via(&[0.7, 0.1]),
            ],
            limits(&[1.0, 1.0], &[1.0, 1.0]),
        ),
    ];
    for (path, limits) in cases {
        let traj = parameterise(&path, &limits).unwrap();
        check(&traj, &path, &limits);
    }
}
