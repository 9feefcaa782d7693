//! Inverse kinematics: round trips FK → IK on the stand-in Fetch and Nextage chains, the
//! failure modes (unreachable, non-finite input, empty ranges), limits, continuous joints,
//! ranges, determinism, and a slice of the shared benchmark sets when `../shared` is present.

use std::path::PathBuf;

use lfoc::geometry::{pose, rpy, Pose, Vec3};
use lfoc::robot::chain::Chain;
use lfoc::robot::ik::{self, poses_csv, IkError, IkRequest, IkSolver};
use lfoc::world::{DiskWorld, World};

#[path = "common/ik_chains.rs"]
mod ik_chains;

/// The benchmark's success criterion, checked with the chain's own FK.
const POSITION_TOLERANCE: f64 = 1e-5;
const ORIENTATION_TOLERANCE: f64 = 1e-4;

/// A tiny deterministic generator for test configurations (not the solver's).
struct Lcg(u64);

impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_configuration(chain: &Chain, rng: &mut Lcg) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    chain
        .joints
        .iter()
        .map(|j| {
            let (lo, hi) = if j.is_limited() {
                (j.lower, j.upper)
            } else {
                (-pi, pi)
            };
            lo + (hi - lo) * rng.unit()
        })
        .collect()
}

/// Pose error of `q` against `target` by the chain's FK: (m, rad).
fn pose_error(chain: &Chain, q: &[f64], target: &Pose) -> (f64, f64) {
    let reached = chain.base_from_tip(q);
    (
        (reached.translation.vector - target.translation.vector).norm(),
        reached.rotation.angle_to(&target.rotation),
    )
}

fn assert_reaches(chain: &Chain, q: &[f64], target: &Pose) {
    assert!(chain.within_limits(q, 0.0), "outside the limits: {q:?}");
    let (dp, dr) = pose_error(chain, q, target);
    assert!(
        dp <= POSITION_TOLERANCE && dr <= ORIENTATION_TOLERANCE,
        "{dp:e} m, {dr:e} rad"
    );
}

fn round_trips(chain: &Chain, count: usize, seed: u64) {
    let mut rng = Lcg(seed);
    let mut solver = IkSolver::new(chain).unwrap();
    let cold = chain.mid_range();
    for _ in 0..count {
        let q_true = random_configuration(chain, &mut rng);
        let target = chain.base_from_tip(&q_true);
        let solution = solver
            .solve(&IkRequest::new(target, &cold))
            .unwrap_or_else(|e| panic!("{}: {e} for q = {q_true:?}", chain.tip_link));
        assert_reaches(chain, &solution.q, &target);
        assert!(solution.position_error <= 1e-6 && solution.orientation_error <= 1e-5);
    }
}

#[test]
fn round_trip_fetch8() {
    round_trips(&ik_chains::fetch8(), 300, 1);
}

#[test]
fn round_trip_fetch7() {
    round_trips(&ik_chains::fetch7(), 300, 2);
}

#[test]
fn round_trip_nextage6() {
    round_trips(&ik_chains::nextage6(), 300, 3);
}

#[test]
fn unreachable_pose_is_an_error_with_the_residual() {
    let chain = ik_chains::nextage6();
    let seed = chain.mid_range();
    // Two metres in front of the chest: the arm is about 0.7 m long.
    let target = pose(Vec3::new(2.0, -0.2, 0.3), rpy(0.0, 0.0, 0.0));
    let request = IkRequest::new(target, &seed);
    match ik::solve(&chain, &request) {
        Err(IkError::NotReached {
            position_error,
            iterations,
            restarts,
            best,
            ..
        }) => {
            assert!(
                position_error > 1.0 && position_error < 2.0,
                "{position_error}"
            );
            assert!(iterations <= request.budget.max_iterations);
            assert!(restarts <= request.budget.max_restarts);
            assert!(chain.within_limits(&best, 0.0));
            // The best configuration is as far as reported.
            let (dp, _) = pose_error(&chain, &best, &target);
            assert!((dp - position_error).abs() < 1e-9);
        }
        other => panic!("expected NotReached, got {other:?}"),
    }
}

#[test]
fn small_budget_bounds_the_work() {
    // Within reach, but not with the elbow confined to [-2, -1.5]: only the budget stops it.
    let chain = ik_chains::fetch8();
    let q_true = [0.2, 0.5, -0.4, 0.3, 1.2, -0.6, 0.9, 0.25];
    let target = chain.base_from_tip(&q_true);
    let seed = chain.mid_range();
    let mut ranges = vec![(f64::NEG_INFINITY, f64::INFINITY); 8];
    ranges[4] = (-2.0, -1.5);
    let mut request = IkRequest::new(target, &seed);
    request.ranges = Some(&ranges);
    request.budget.max_iterations = 100;
    let Err(IkError::NotReached {
        iterations,
        restarts,
        ..
    }) = ik::solve(&chain, &request)
    else {
        panic!("expected NotReached");
    };
    assert!(iterations <= 100, "{iterations}");
    assert!(restarts > 0);
}

#[test]
fn an_exhausted_time_budget_stops_after_the_first_attempt() {
    let chain = ik_chains::fetch8();
    let seed = chain.mid_range();
    let target = pose(Vec3::new(0.0, 0.0, 5.0), rpy(0.0, 0.0, 0.0));
    let mut request = IkRequest::new(target, &seed);
    request.budget.time = Some(std::time::Duration::ZERO);
    let Err(IkError::NotReached { restarts, .. }) = ik::solve(&chain, &request) else {
        panic!("expected NotReached");
    };
    assert_eq!(restarts, 0);
}

#[test]
fn non_finite_input_is_rejected_up_front() {
    let chain = ik_chains::fetch7();
    let seed = chain.mid_range();
    let good = chain.base_from_tip(&seed);

    let mut nan_target = good;
    nan_target.translation.vector.y = f64::NAN;
    let err = ik::solve(&chain, &IkRequest::new(nan_target, &seed)).unwrap_err();
    assert!(
        matches!(
            err,
            IkError::NotFinite {
                what: "target pose",
                index: 1,
                ..
            }
        ),
        "{err:?}"
    );

    let mut nan_seed = seed.clone();
    nan_seed[4] = f64::NAN;
    let err = ik::solve(&chain, &IkRequest::new(good, &nan_seed)).unwrap_err();
    assert!(
        matches!(
            err,
            IkError::NotFinite {
                what: "seed",
                index: 4,
                ..
            }
        ),
        "{err:?}"
    );

    let mut ranges = vec![(-1.0, 1.0); 7];
    ranges[2].1 = f64::NAN;
    let mut request = IkRequest::new(good, &seed);
    request.ranges = Some(&ranges);
    let err = ik::solve(&chain, &request).unwrap_err();
    assert!(
        matches!(err, IkError::NotFinite { index: 2, .. }),
        "{err:?}"
    );

    let mut scaled = good;
    scaled.rotation = lfoc::geometry::Quat::new_unchecked(good.rotation.into_inner() * 2.0);
    let err = ik::solve(&chain, &IkRequest::new(scaled, &seed)).unwrap_err();
    assert!(
        matches!(err, IkError::NotUnitQuaternion { norm } if (norm - 2.0).abs() < 1e-12),
        "{err:?}"
    );

    let err = ik::solve(&chain, &IkRequest::new(good, &seed[..3])).unwrap_err();
    assert_eq!(
        err,
        IkError::WrongLength {
            what: "seed",
            expected: 7,
            found: 3
        }
    );
}

#[test]
fn a_seed_outside_the_limits_still_gives_a_solution_inside() {
    let chain = ik_chains::nextage6();
    let q_true = [0.3, -0.5, -1.2, 0.4, -0.6, 0.8];
    let target = chain.base_from_tip(&q_true);
    let seed = [9.0, -9.0, 9.0, -9.0, 9.0, -9.0];
    let solution = ik::solve(&chain, &IkRequest::new(target, &seed)).unwrap();
    assert_reaches(&chain, &solution.q, &target);
}

#[test]
fn continuous_joints_wrap_and_need_no_limits() {
    let chain = ik_chains::fetch7();
    // Roll joints (indices 2, 4, 6) beyond ±π: the same pose as their wrapped values.
    let q_true = [0.4, 0.3, 4.0, 1.2, -5.0, 0.9, 7.0];
    let target = chain.base_from_tip(&q_true);
    // Seed the rolls just across the ±π seam from where they must end up.
    let seed = [0.4, 0.3, -2.9, 1.2, 1.9, 0.9, 0.5];
    let solution = ik::solve(&chain, &IkRequest::new(target, &seed)).unwrap();
    assert_reaches(&chain, &solution.q, &target);
    for i in [2, 4, 6] {
        let v = solution.q[i];
        assert!(
            v > -std::f64::consts::PI && v <= std::f64::consts::PI,
            "{v}"
        );
    }
    assert!((ik::wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    assert_eq!(ik::wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
}

#[test]
fn ranges_are_respected() {
    let chain = ik_chains::fetch8();
    let q_true = [0.2, 0.5, -0.4, 0.3, 1.2, -0.6, 0.9, 0.25];
    let target = chain.base_from_tip(&q_true);
    // A box around the source configuration, narrower than the limits for every joint
    // (continuous ones included), with the cold seed outside it.
    let ranges: Vec<(f64, f64)> = q_true.iter().map(|&q| (q - 0.3, q + 0.3)).collect();
    let seed = chain.mid_range();
    let mut request = IkRequest::new(target, &seed);
    request.ranges = Some(&ranges);
    let solution = ik::solve(&chain, &request).unwrap();
    assert_reaches(&chain, &solution.q, &target);
    for (v, (lo, hi)) in solution.q.iter().zip(&ranges) {
        assert!(lo <= v && v <= hi, "{v} outside [{lo}, {hi}]");
    }

    // A range that excludes every solution: the best attempt stays inside it.
    let mut tight = ranges.clone();
    tight[4] = (-2.0, -1.5);
    request.ranges = Some(&tight);
    request.budget.max_iterations = 2_000;
    let Err(IkError::NotReached { best, .. }) = ik::solve(&chain, &request) else {
        panic!("expected NotReached with elbow_flex in [-2, -1.5]");
    };
    for (v, (lo, hi)) in best.iter().zip(&tight) {
        assert!(lo <= v && v <= hi, "{v} outside [{lo}, {hi}]");
    }

    // A range that misses the joint's limits is an error naming the joint.
    let mut disjoint = ranges.clone();
    disjoint[0] = (0.5, 0.6);
    request.ranges = Some(&disjoint);
    let err = ik::solve(&chain, &request).unwrap_err();
    assert!(
        matches!(&err, IkError::EmptyRange { joint, .. } if joint == "torso_lift_joint"),
        "{err:?}"
    );
}

#[test]
fn the_same_request_gives_the_same_answer() {
    let chain = ik_chains::nextage6();
    let mut rng = Lcg(11);
    let seed = chain.mid_range();
    for _ in 0..20 {
        let target = chain.base_from_tip(&random_configuration(&chain, &mut rng));
        let a = ik::solve(&chain, &IkRequest::new(target, &seed)).unwrap();
        let b = ik::solve(&chain, &IkRequest::new(target, &seed)).unwrap();
        assert_eq!(a, b);
    }
}

fn shared_bench() -> Option<PathBuf> {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/bench/ik"
    ));
    if dir.is_dir() {
        Some(dir)
    } else {
        println!("skipped: {} is absent", dir.display());
        None
    }
}

/// The first rows of each shared set, cold and (fetch8) warm: the stand-in chain reproduces
/// the set's poses, and the solver reaches them.
#[test]
fn shared_bench_sets_subset() {
    let Some(dir) = shared_bench() else { return };
    for set in ["fetch8", "fetch7", "nextage6"] {
        let chain = ik_chains::by_set(set).unwrap();
        let names = chain.joint_names();
        let text = DiskWorld
            .read(&dir.join(format!("ik_targets_{set}.csv")))
            .unwrap();
        let rows = poses_csv::parse_poses(&text, &names).unwrap();
        assert_eq!(rows.len(), 2000);
        let warm = DiskWorld
            .read(&dir.join(format!("ik_seeds_warm_{set}.csv")))
            .ok()
            .map(|t| poses_csv::parse_configurations(&t, &names).unwrap());
        let cold = chain.mid_range();
        let mut solver = IkSolver::new(&chain).unwrap();
        for (k, row) in rows.iter().take(100).enumerate() {
            let (dp, dr) = pose_error(&chain, row.q.as_ref().unwrap(), &row.base_from_tip);
            assert!(
                dp < 1e-9 && dr < 1e-9,
                "{set} row {k}: chain FK off by {dp:e}, {dr:e}"
            );
            let solution = solver
                .solve(&IkRequest::new(row.base_from_tip, &cold))
                .unwrap_or_else(|e| panic!("{set} row {k} cold: {e}"));
            assert_reaches(&chain, &solution.q, &row.base_from_tip);
            if let Some(seeds) = &warm {
                let solution = solver
                    .solve(&IkRequest::new(row.base_from_tip, &seeds[k]))
                    .unwrap_or_else(|e| panic!("{set} row {k} warm: {e}"));
                assert_reaches(&chain, &solution.q, &row.base_from_tip);
            }
        }
    }
}

#[test]
fn the_cold_seed_is_the_readmes_mid_range() {
    let seed = ik_chains::nextage6().mid_range();
    let readme = [0.0, -0.69813, -1.37881, -0.523595, 0.0, 0.0];
    for (a, b) in seed.iter().zip(readme) {
        assert!((a - b).abs() < 1e-5, "{a} vs {b}");
    }
}

#[test]
fn pose_csv_round_trip_and_bad_rows() {
    let chain = ik_chains::nextage6();
    let names = chain.joint_names();
    let text = "x,y,z,qw,qx,qy,qz\n0.3,-0.2,0.1,1,0,0,0\n\n0.2,-0.3,0.0,0,1,0,0\n";
    let rows = poses_csv::parse_poses(text, &names).unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1].line, 4);
    assert!(rows[0].q.is_none());
    // Columns are found by name: the same poses written w last read the same.
    let w_last = "x,y,z,qx,qy,qz,qw\n0.3,-0.2,0.1,0,0,0,1\n\n0.2,-0.3,0.0,1,0,0,0\n";
    assert_eq!(poses_csv::parse_poses(w_last, &names).unwrap(), rows);

    let nan = "x,y,z,qw,qx,qy,qz\n0.3,NaN,0.1,1,0,0,0\n";
    let err = poses_csv::parse_poses(nan, &names).unwrap_err();
    assert_eq!(err.line, 2);
    assert!(err.message.contains("`y`"), "{}", err.message);

    let not_unit = "x,y,z,qw,qx,qy,qz\n0.3,0.2,0.1,2,0,0,0\n";
    assert!(poses_csv::parse_poses(not_unit, &names)
        .unwrap_err()
        .message
        .contains("norm 2.000000"));
    let missing = "x,y,qw,qx,qy,qz\n";
    assert!(poses_csv::parse_poses(missing, &names)
        .unwrap_err()
        .message
        .contains("`z`"));
    let short = "x,y,z,qw,qx,qy,qz\n1,2,3\n";
    assert!(poses_csv::parse_poses(short, &names)
        .unwrap_err()
        .message
        .contains("3 values"));

    let q = [0.3, -0.5, -1.2, 0.4, -0.6, 0.8];
    let solved = ik::solve(
        &chain,
        &IkRequest::new(chain.base_from_tip(&q), &chain.mid_range()),
    );
    let out = poses_csv::write_solutions(&names, &[solved]);
    let mut lines = out.lines();
    assert_eq!(
        lines.next().unwrap(),
        "RARM_JOINT0,RARM_JOINT1,RARM_JOINT2,RARM_JOINT3,RARM_JOINT4,RARM_JOINT5,status,position_error,orientation_error,iterations,restarts"
    );
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(row.len(), 11);
    assert_eq!(row[6], "ok");
    let back = poses_csv::parse_configurations(&out, &names).unwrap();
    assert_reaches(&chain, &back[0], &chain.base_from_tip(&q));
}
