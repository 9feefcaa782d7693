//! The cheap part of the placement search: the program's key poses, whether a base placement
//! reaches them (inverse kinematics, no timing, no collisions), and how much further they could
//! be (the reach margin).

use lfoc_core::geometry::{Pose, Vec3};
use lfoc_robot::chain::Chain;
use lfoc_robot::ik::{reach_bound, IkBudget, IkRequest, IkSolver, IkTolerance};

use crate::plan::HandPlan;

/// The IK budget of one reach test: a pose the arm reaches converges in a few dozen iterations
/// from a neighbour's solution; one it does not reach should not cost the full default budget.
const BUDGET: IkBudget = IkBudget {
    max_iterations: 400,
    max_restarts: 8,
    max_attempt_iterations: 60,
    time: None,
    random_seed: 0x51ac_e5ee_d000_0001,
};

/// Tolerance of a reach test: the retargeting's accuracy is far finer, but a pose reached to
/// 0.1 mm and 1 mrad is reached.
const TOLERANCE: IkTolerance = IkTolerance {
    position: 1e-4,
    orientation: 1e-3,
};

/// Largest reach margin measured (m): beyond it more margin changes no ranking.
pub const MARGIN_CAP: f64 = 0.20;
/// Bisection steps of the margin (resolution `MARGIN_CAP / 2⁶` ≈ 3 mm).
const MARGIN_STEPS: usize = 6;

/// The tool poses (world frame) a placement must reach, per grasp and per choice of that grasp
/// (`GraspRolls`: roll, raise, tilt), plus the poses no grasp owns (before the first grasp, or a
/// program without grasps) as one group with one choice.
#[derive(Clone, Debug)]
pub struct KeyPoses {
    /// `groups[g][k]`: the poses of group `g` under its choice `k`.
    pub groups: Vec<Vec<Vec<Pose>>>,
}

impl KeyPoses {
    /// The start of the plan and the end of every segment (the grasp and release poses, the
    /// lift, every via point, the landing), grouped by the grasp whose choice moves them.
    pub fn of(plan: &HandPlan) -> KeyPoses {
        let n = plan.segments.len();
        // Segment range owned by each grasp: from its transit (or approach) to the next one's.
        let starts: Vec<usize> = plan
            .grasps
            .iter()
            .map(|g| g.transit.unwrap_or(g.first))
            .collect();
        let mut groups = Vec::new();
        let first_owned = starts.first().copied().unwrap_or(n);
        if first_owned > 0 {
            let mut poses = vec![plan.initial_pose];
            poses.extend(plan.segments[..first_owned].iter().map(|s| s.motion.end()));
            groups.push(vec![poses]);
        }
        for (g, grasp) in plan.grasps.iter().enumerate() {
            let end = starts.get(g + 1).copied().unwrap_or(n);
            let begin = starts[g];
            let choices = grasp.angles.len().max(1);
            let mut options = Vec::with_capacity(choices);
            for k in 0..choices {
                let one = |values: &[f64]| -> Vec<f64> {
                    (0..plan.grasps.len())
                        .map(|h| {
                            if h == g {
                                values.get(k).copied().unwrap_or(0.0)
                            } else {
                                0.0
                            }
                        })
                        .collect()
                };
                let adjusted =
                    plan.adjusted(&one(&grasp.angles), &one(&grasp.lifts), &one(&grasp.tilts));
                let mut poses = vec![adjusted.segments[begin].motion.start()];
                poses.extend(adjusted.segments[begin..end].iter().map(|s| s.motion.end()));
                options.push(poses);
            }
            groups.push(options);
        }
        KeyPoses { groups }
    }

    /// How many poses one choice per group asks for.
    pub fn count(&self) -> usize {
        self.groups
            .iter()
            .map(|g| g.first().map_or(0, Vec::len))
            .sum()
    }
}

/// Inverse kinematics on the chain to the tool frame, from one base placement at a time.
pub struct Reach {
    chain: Chain,
    solver: IkSolver,
    /// The reach sphere of the chain (base frame): no pose outside it is tried.
    center: Vec3,
    radius: f64,
    seed: Vec<f64>,
    /// The joint limits shrunk by 1 mrad, as retargeting keeps them.
    ranges: Vec<(f64, f64)>,
    /// IK solves run (for the benchmark).
    pub solves: usize,
}

impl Reach {
    /// `chain`: the robot base to the tool frame (`Retargeter::tool_chain`).
    pub fn new(chain: &Chain) -> Option<Reach> {
        let solver = IkSolver::new(chain).ok()?;
        let (center, radius) = reach_bound(chain);
        let ranges: Vec<(f64, f64)> = chain
            .joints
            .iter()
            .map(|j| {
                if j.is_limited() && j.upper - j.lower > 4e-3 {
                    (j.lower + 1e-3, j.upper - 1e-3)
                } else if j.is_limited() {
                    (j.lower, j.upper)
                } else {
                    (f64::NEG_INFINITY, f64::INFINITY)
                }
            })
            .collect();
        let seed = ranges
            .iter()
            .map(|&(lo, hi)| if lo.is_finite() { 0.5 * (lo + hi) } else { 0.0 })
            .collect();
        Some(Reach {
            chain: chain.clone(),
            solver,
            center,
            radius,
            seed,
            ranges,
            solves: 0,
        })
    }

    /// A configuration reaching `base_from_tool`, solved from `seed` (or mid-range).
    fn solve(&mut self, base_from_tool: &Pose, seed: Option<&[f64]>) -> Option<Vec<f64>> {
        if (base_from_tool.translation.vector - self.center).norm() > self.radius {
            return None;
        }
        self.solves += 1;
        let seed = seed.map_or_else(|| self.seed.clone(), <[f64]>::to_vec);
        let request = IkRequest {
            base_from_tip: *base_from_tool,
            seed: &seed,
            ranges: Some(&self.ranges),
            budget: BUDGET,
            tolerance: TOLERANCE,
        };
        self.solver.solve(&request).ok().map(|s| s.q)
    }

    /// Whether every pose of one choice per group is reached from `world_from_base`: for each
    /// group, the index of the first choice whose poses all are (each solved from the previous
    /// one's solution), or `None` at the first group none of whose choices is.
    pub fn reaches(&mut self, key: &KeyPoses, world_from_base: &Pose) -> Option<Vec<usize>> {
        let base_from_world = world_from_base.inverse();
        let mut chosen = Vec::with_capacity(key.groups.len());
        let mut seed: Option<Vec<f64>> = None;
        for group in &key.groups {
            let mut found = None;
            'choice: for (k, poses) in group.iter().enumerate() {
                let mut q = seed.clone();
                for pose in poses {
                    match self.solve(&(base_from_world * pose), q.as_deref()) {
                        Some(solution) => q = Some(solution),
                        None => continue 'choice,
                    }
                }
                found = Some((k, q));
                break;
            }
            let (k, q) = found?;
            chosen.push(k);
            seed = q;
        }
        Some(chosen)
    }

    /// The reach margin (m) of `poses` from `world_from_base`: the smallest, over the poses, of
    /// how far the pose could move horizontally away from the arm (from the centre of its reach
    /// sphere), orientation kept, and still be reached; at most [`MARGIN_CAP`], to about 3 mm.
    /// `seeds` are the configurations the lowering reached them with. 0 for a pose not reached
    /// at all.
    pub fn margin(&mut self, poses: &[(Pose, Vec<f64>)], world_from_base: &Pose) -> f64 {
        let base_from_world = world_from_base.inverse();
        let mut smallest = MARGIN_CAP;
        for (pose, q) in poses {
            let p = base_from_world * pose;
            let mut away = p.translation.vector - self.center;
            // Horizontal in the world: the base frame's z is the world's for a yawed base.
            let up = base_from_world.rotation * Vec3::z();
            away -= up * away.dot(&up);
            let away = if away.norm() < 1e-2 {
                Vec3::x()
            } else {
                away.normalize()
            };
            let moved = |d: f64| {
                let mut m = p;
                m.translation.vector += away * d;
                m
            };
            // Only what could lower the smallest margin so far is worth measuring.
            if self.solve(&moved(smallest), Some(q)).is_some() {
                continue;
            }
            let (mut lo, mut hi) = (0.0, smallest);
            for _ in 0..MARGIN_STEPS {
                let mid = 0.5 * (lo + hi);
                if self.solve(&moved(mid), Some(q)).is_some() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            smallest = lo;
        }
        smallest
    }

    pub fn chain(&self) -> &Chain {
        &self.chain
    }
}
