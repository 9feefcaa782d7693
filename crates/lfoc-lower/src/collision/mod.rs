//! Collision checking is a pure function `(world, target, trajectory, timeline) ->
//! Result<ClearanceReport, CollisionError>`: it proves that a timed joint trajectory keeps the
//! robot, its hand and what the hand holds out of the scene and out of itself, except where the
//! task means them to touch, or lists every collision with its time, bodies and depth.
//!
//! # The pieces
//!
//! - `scene.rs` — [`CollisionWorld`] from `checked::Scene`: surfaces (the material below the
//!   plane, unless a fixture's top face carries them; the check cuts them at the front of the
//!   robot's stationary body), objects (box, cylinder, superquadric as its bounding box),
//!   fixtures and articulated fixtures (boxes, at the state of each task). Building it checks the
//!   initial scene: a shape that cannot be built or an object already inside another body is a
//!   [`SceneError`] before any motion is looked at.
//! - `robot.rs` — [`RobotModel`] from a `Target`: the collision elements of every link and of the
//!   hand on their chain frames, lever arms for the speed bound, and the self-collision pairs not
//!   checked (adjacent links, the manifest's disabled pairs). A mesh, a degenerate or non-finite
//!   shape is a [`RobotShapeError`] naming the link and element.
//! - `timeline.rs` — [`Timeline`]: per hand-plan segment, the time interval, where the scene is,
//!   what the hand holds (`tool_from_object`) and which contacts the task allows, derived from the
//!   plan (held, touched) and the checker's states (supports).
//! - `check.rs` — conservative advancement per pair of elements; the module doc there gives the
//!   argument that no overlap deeper than [`CONTACT_TOLERANCE`] is missed between checks.
//!   `motion.rs` holds its motion bounds (levers against the joint limits, the safe step),
//!   `stand.rs` the surfaces cut at the robot's stand (its one exemption), `clearance.rs` the
//!   same measurement at given instants ([`clearance_at`], for plots).
//! - `closing.rs` — [`RobotModel::close_on`]: where the fingers closing on what they grasp
//!   first touch it, the posture a grasp closes to (`pipeline` puts it in the joint path).
//! - `report.rs` — [`Collision`], [`ClearanceReport`] and their diagnostics.
//! - `probe.rs` — [`Probe`]: every checked pair's distance at one configuration, for a check
//!   on its own schedule (`lfoc verify`).
//! - `parry.rs` — the one module naming `parry3d_f64`.
//!
//! # How lowering calls it
//!
//! ```text
//! let world = CollisionWorld::new(&program.scene)?;                  // once per program
//! let ends = segment_end_times(plan.segments.len(), &waypoint_segments, traj.waypoint_times());
//! let timeline = Timeline::from_plan(&program, &plan, &ends, &world)?;
//! let report = collision::check(&world, &target, &traj, &timeline)?;  // ClearanceReport
//! ```
//!
//! Accepted: a hand path over a shelf board, reported with its smallest clearance per segment.
//! Rejected: the same path straight through the board gives a `Collision` whose `b` is
//! `fixture "shelf_board"`, with the instant and the penetration depth (tests/collision.rs).

mod causes;
mod check;
mod clearance;
mod closing;
mod configuration;
mod element;
mod motion;
mod parry;
mod probe;
mod report;
mod robot;
mod scene;
mod stand;
mod timeline;

pub use causes::{causes, Cause};
pub use check::{check_exhaustive, check_model, check_model_until, Until};
pub use clearance::{clearance_at, ClearanceAt, ClearanceSample};
pub use closing::CLOSING_DEPTH;
pub use configuration::{
    joint_bounds, segment_interval, ConfigurationSpace, SpaceError, CONTINUOUS_RANGE,
};
pub use element::{Body, Element, Extent, Named, ShapeProblem};
pub use probe::{PairDistance, Probe};
pub use report::{
    scene_diagnostic, AllowedContact, Clearance, ClearanceReport, Collision, CollisionError,
};
pub use robot::{RobotModel, RobotShapeError};
pub use scene::{articulated_pose, CollisionWorld, SceneBody, SceneError};
pub use timeline::{
    segment_end_times, Allowance, Held, Interval, Timeline, TimelineError, REST_ALLOWANCE,
};

use crate::trajectory::Trajectory;
use lfoc_robot::target::Target;

/// Overlap (m) up to which two bodies count as touching, not colliding; also the depth below
/// which the check may miss an overlap between its samples, and the gap within which a held
/// object counts as resting on a support.
pub const CONTACT_TOLERANCE: f64 = 1e-3;

/// How far (m) above the true minimum of a segment its reported clearance may lie (and how far
/// below the deepest overlap of an allowed contact its reported depth may lie).
pub const REPORT_TOLERANCE: f64 = 1e-3;

/// Inside a collision a pair is next checked after this fraction of its depth in motion (at
/// least [`CONTACT_TOLERANCE`]), so that a collision's reported depth is its deepest within 5%
/// (or half the tolerance): a collision only has its depth left to find (`check.rs`,
/// "Collisions").
pub const DEPTH_STEP: f64 = 0.1;

/// Pairs whose bounding spheres are farther apart than this (m) are advanced on the sphere
/// bound alone; closer pairs get the exact distance.
pub const EXACT_RANGE: f64 = 0.10;

/// Check `trajectory` of `target` in `world` over `timeline`: the clearance summary per segment,
/// or every collision.
pub fn check(
    world: &CollisionWorld,
    target: &Target,
    trajectory: &Trajectory,
    timeline: &Timeline,
) -> Result<ClearanceReport, CollisionError> {
    check_until(world, target, trajectory, timeline, Until::End)
}

/// [`check`] as far as `until` says ([`check_model_until`]).
pub fn check_until(
    world: &CollisionWorld,
    target: &Target,
    trajectory: &Trajectory,
    timeline: &Timeline,
    until: Until,
) -> Result<ClearanceReport, CollisionError> {
    let robot = RobotModel::new(target)?;
    check_model_until(world, &robot, trajectory, timeline, until)
}
