//! Motion planning is a pure function `(space, start, goal, options) -> Result<Path, PlanError>`:
//! a joint-space path from `start` to `goal` whose every point is valid in `space`, or a typed
//! error with the numbers that say why there is none.
//!
//! # Algorithm
//!
//! 1. **Ends.** Both ends must have the space's dimension, lie within its bounds and be valid;
//!    otherwise [`PlanError::StartInvalid`] / [`PlanError::GoalInvalid`] name the joint and its
//!    limits, or the two bodies that overlap and by how much ([`Conflict`]).
//! 2. **Straight line.** If the segment from start to goal is valid it is the path: the cheapest
//!    answer, and the one the pipeline had before planning.
//! 3. **Joint by joint** (`smooth::sequenced`): paths with one or two intermediate
//!    configurations, each made of the start's and the goal's coordinates (the first k joints
//!    moved, the last k, one joint alone, all but one; then the same from each first
//!    intermediate), the first whose straight pieces are valid. A robot that starts folded
//!    (Fetch's tucked arm) leaves its pocket this way, one joint group at a time, where uniform
//!    samples mostly pull the arm into its own body; it costs at most a few hundred motion
//!    checks, no samples.
//! 4. **RRT-Connect** (J. Kuffner and S. LaValle, "RRT-Connect: An Efficient Approach to
//!    Single-Query Path Planning", ICRA 2000; `rrt.rs`). Two trees grow from the ends, each
//!    starting with the joint-by-joint intermediates its end reaches as first branches; each
//!    iteration draws one uniform sample within the bounds, extends one tree by at most
//!    `Options::step` toward it, then greedily connects the other tree to the new node; the
//!    trees swap roles every iteration. Nearest neighbours are found by a linear scan (ties go to
//!    the older node), so the trees depend only on the sample sequence.
//! 5. **Shortcutting** (`smooth.rs`): `Options::shortcuts` times, two random points on the path
//!    (on different edges) are joined directly when that segment is valid; then greedily, from
//!    each kept waypoint the furthest later one it reaches in a straight valid piece.
//! 6. **Smoothing** (`smooth.rs`): `Options::smoothing` rounds of corner cutting (Chaikin): each
//!    interior corner is replaced by the points a quarter of the way along its two edges when the
//!    new segment between them is valid. The two cut-off pieces lie on the old edges, so the path
//!    stays valid everywhere, not only at its waypoints.
//!
//! # Why nothing is missed between waypoints
//!
//! Every edge the planner keeps, in the trees, in a shortcut or a corner cut, is accepted only by
//! [`ConfigSpace::motion_valid`], which must be *conservative*: true only when every point of the
//! segment is valid. Spaces with a clearance give it by conservative advancement:
//! [`motion_valid_by_clearance`] for one clearance `d(q)` and a bound `L` on how fast it can
//! change per unit joint motion (a step of `(d + tolerance) / L` cannot reach an overlap deeper
//! than the tolerance), `collision::ConfigurationSpace` per pair of collision elements with the
//! lever arms of the collision check. No fixed sampling resolution is involved.
//!
//! # Determinism and bounds
//!
//! All randomness comes from one `lfoc_core::rng::SplitMix64` seeded with `Options::seed`, drawn
//! in a fixed order, so the same inputs give the same path bit for bit. Work is bounded by
//! iteration counts (`Options::samples`, `shortcuts`, `smoothing`), never by the clock.
//!
//! Accepted: in the unit square with a wall `x ∈ [0.45, 0.55], y ≤ 0.8`, from (0.2, 0.2) to
//! (0.8, 0.2): the straight line crosses the wall, RRT-Connect goes over its top
//! (tests/planner.rs). Rejected: a start inside the wall gives `PlanError::StartInvalid`.

mod rrt;
mod smooth;

use lfoc_core::rng::SplitMix64;

/// The space a planner searches: a box of configurations, which of them are valid, and a
/// conservative check of the straight motion between two of them.
pub trait ConfigSpace {
    /// `(lower, upper)` per coordinate; samples are drawn uniformly inside.
    fn bounds(&self) -> &[(f64, f64)];
    /// True when configuration `q` (inside the bounds) is valid.
    fn valid(&self, q: &[f64]) -> bool;
    /// True only when every configuration of the segment `a → b` is valid (`a` and `b`
    /// included). May be false for a valid segment it cannot prove (conservative), never true
    /// for an invalid one.
    fn motion_valid(&self, a: &[f64], b: &[f64]) -> bool;
    /// Why `q` is not valid (two things overlap), for the error; `None` when it is valid or the
    /// space cannot say.
    fn conflict(&self, _q: &[f64]) -> Option<Conflict> {
        None
    }
}

/// Two things that overlap at a configuration, and by how much.
#[derive(Clone, Debug, PartialEq)]
pub struct Conflict {
    pub a: String,
    pub b: String,
    /// Penetration depth (m, or the space's unit).
    pub depth: f64,
}

impl std::fmt::Display for Conflict {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} overlaps {} by {:.4} m", self.a, self.b, self.depth)
    }
}

/// Why one end of a motion cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Invalid {
    #[error("it has {found} coordinates, the space {expected}")]
    Dimension { expected: usize, found: usize },
    #[error("coordinate {joint} is {value}, outside [{lower}, {upper}]")]
    OutOfBounds {
        joint: usize,
        value: f64,
        lower: f64,
        upper: f64,
    },
    #[error("{0}")]
    Collides(Conflict),
    #[error("the space rejects it")]
    Rejected,
}

/// Why no path was planned.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("the start configuration is invalid: {0}")]
    StartInvalid(Invalid),
    #[error("the goal configuration is invalid: {0}")]
    GoalInvalid(Invalid),
    #[error(
        "no collision-free path within {samples} samples: the trees grew to {start_nodes} and \
         {goal_nodes} configurations and came no closer than {gap:.4} to each other"
    )]
    NoPath {
        samples: usize,
        start_nodes: usize,
        goal_nodes: usize,
        /// Smallest distance (joint-space norm) between a node of one tree and one of the other.
        gap: f64,
    },
}

/// Budgets and the seed. Every bound is an iteration count.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub seed: u64,
    /// RRT-Connect iterations (one sample each) before `PlanError::NoPath`.
    pub samples: usize,
    /// Longest extension toward a sample (joint-space Euclidean norm, rad or m).
    pub step: f64,
    /// Shortcut attempts after a path is found.
    pub shortcuts: usize,
    /// Rounds of corner cutting after shortcutting.
    pub smoothing: usize,
    /// Further searches when the first finds no path, tried in order: each grows fresh trees
    /// from the same ends and joint-by-joint branches with its own step and budget, on the
    /// sample sequence of `seed` from its start (so a search's path does not depend on the
    /// budgets before it). Empty by default.
    pub then: Vec<Search>,
}

/// One more RRT-Connect search (`Options::then`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    /// Longest extension toward a sample.
    pub step: f64,
    /// Iterations before this search gives up.
    pub samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 0x6c66_6f63_5f72_7274, // "lfoc_rrt"
            samples: 2000,
            step: 0.6,
            shortcuts: 60,
            smoothing: 2,
            then: Vec::new(),
        }
    }
}

/// A planned path and how it was found.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// From the start to the goal, both included; every segment between neighbours is valid.
    pub waypoints: Vec<Vec<f64>>,
    /// True when the straight line was valid and no search ran.
    pub straight: bool,
    /// RRT-Connect iterations used (0 for a straight path).
    pub samples: usize,
    /// Configurations in both trees when they met (0 for a straight path).
    pub nodes: usize,
}

impl Path {
    /// Joint-space length (Euclidean norm summed over the segments).
    pub fn length(&self) -> f64 {
        self.waypoints
            .windows(2)
            .map(|w| distance(&w[0], &w[1]))
            .sum()
    }
}

/// Plan a path from `start` to `goal` in `space`.
pub fn plan<S: ConfigSpace + ?Sized>(
    space: &S,
    start: &[f64],
    goal: &[f64],
    options: &Options,
) -> Result<Path, PlanError> {
    check_end(space, start).map_err(PlanError::StartInvalid)?;
    check_end(space, goal).map_err(PlanError::GoalInvalid)?;
    if space.motion_valid(start, goal) {
        return Ok(Path {
            waypoints: vec![start.to_vec(), goal.to_vec()],
            straight: true,
            samples: 0,
            nodes: 0,
        });
    }
    let from_start = smooth::legs(space, start, goal);
    let from_goal = smooth::legs(space, goal, start);
    if let Some(waypoints) = smooth::sequenced(space, (start, goal), &from_start, &from_goal) {
        return Ok(Path {
            waypoints,
            straight: false,
            samples: 0,
            nodes: 0,
        });
    }
    let first = Search {
        step: options.step,
        samples: options.samples,
    };
    let branches = || [from_start.clone(), from_goal.clone()];
    let mut rng = SplitMix64::new(options.seed);
    let mut result = rrt::connect(space, (start, goal), branches(), &first, &mut rng);
    for search in &options.then {
        let Err(PlanError::NoPath { samples: spent, .. }) = result else {
            break;
        };
        rng = SplitMix64::new(options.seed);
        result = match rrt::connect(space, (start, goal), branches(), search, &mut rng) {
            Ok(found) => Ok(rrt::Found {
                samples: spent + found.samples,
                ..found
            }),
            Err(PlanError::NoPath {
                samples,
                start_nodes,
                goal_nodes,
                gap,
            }) => Err(PlanError::NoPath {
                samples: spent + samples,
                start_nodes,
                goal_nodes,
                gap,
            }),
            Err(other) => Err(other),
        };
    }
    let found = result?;
    let waypoints = smooth::shortcut(space, found.waypoints, options.shortcuts, &mut rng);
    let mut waypoints = smooth::greedy(space, &waypoints);
    for _ in 0..options.smoothing {
        waypoints = smooth::cut_corners(space, &waypoints);
    }
    Ok(Path {
        waypoints,
        straight: false,
        samples: found.samples,
        nodes: found.nodes,
    })
}

fn check_end<S: ConfigSpace + ?Sized>(space: &S, q: &[f64]) -> Result<(), Invalid> {
    let bounds = space.bounds();
    if q.len() != bounds.len() {
        return Err(Invalid::Dimension {
            expected: bounds.len(),
            found: q.len(),
        });
    }
    for (joint, (&value, &(lower, upper))) in q.iter().zip(bounds).enumerate() {
        if !(value >= lower && value <= upper) {
            return Err(Invalid::OutOfBounds {
                joint,
                value,
                lower,
                upper,
            });
        }
    }
    if space.valid(q) {
        Ok(())
    } else {
        Err(space
            .conflict(q)
            .map_or(Invalid::Rejected, Invalid::Collides))
    }
}

/// Conservative advancement along `a → b` for a space with one clearance: `clearance(q)` is a
/// lower bound on how far `q` is from an overlap deeper than `tolerance` (negative when it
/// overlaps, in the space's unit), and `lipschitz` bounds how fast the clearance changes per unit
/// of joint-space Euclidean motion. From a point with clearance `d`, no point within
/// `(d + tolerance) / lipschitz` can overlap by more than `tolerance`, so the walk steps that far
/// and checks again. A step shorter than `1e-9` of the segment is not trusted: the segment is
/// rejected (conservative).
pub fn motion_valid_by_clearance(
    a: &[f64],
    b: &[f64],
    tolerance: f64,
    lipschitz: f64,
    clearance: impl Fn(&[f64]) -> f64,
) -> bool {
    let length = distance(a, b);
    let mut s = 0.0;
    let mut q = a.to_vec();
    loop {
        lerp_into(a, b, s, &mut q);
        let d = clearance(&q);
        if d < -tolerance {
            return false;
        }
        if length == 0.0 {
            return true;
        }
        let step = (d + tolerance) / (lipschitz * length);
        if step < 1e-9 {
            return false;
        }
        if s >= 1.0 {
            return true;
        }
        s = (s + step).min(1.0);
    }
}

/// Euclidean distance in joint space.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// `a + s (b − a)`.
pub fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

fn lerp_into(a: &[f64], b: &[f64], s: f64, out: &mut [f64]) {
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = x + s * (y - x);
    }
}
