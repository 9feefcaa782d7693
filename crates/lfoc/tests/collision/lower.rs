//! A small stand-in for retargeting, enough to give the collision tests real joint trajectories:
//! tool poses solved by `robot::ik`, each seeded from the previous solution, and the joint path
//! timed by `timing::parameterise`.

use lfoc::geometry::Pose;
use lfoc::robot::ik::{IkRequest, IkSolver};
use lfoc::robot::target::Target;
use lfoc::timing::{parameterise, JointLimits, Waypoint};
use lfoc::trajectory::Trajectory;

pub struct Lowered {
    pub trajectory: Trajectory,
}

/// Solve a tool pose in the world, seeded from `seed`.
pub fn solve(
    solver: &mut IkSolver,
    target: &Target,
    world_from_tool: &Pose,
    seed: &[f64],
) -> Vec<f64> {
    let base_from_tip =
        target.world_from_base().inverse() * world_from_tool * target.tip_from_tool().inverse();
    solver
        .solve(&IkRequest::new(base_from_tip, seed))
        .unwrap_or_else(|e| panic!("IK of {world_from_tool:?} on {}: {e}", target.name))
        .q
}

/// The arm's limits as `lfoc compile` times with them (its first joints; the fingers follow).
pub fn limits(target: &Target) -> Vec<JointLimits> {
    let mut limits = lfoc::lower::pipeline::joint_limits(target);
    limits.truncate(target.joint_names().len());
    limits
}

/// Time a joint path; its last waypoint is a stop.
pub fn lower_waypoints(mut waypoints: Vec<Waypoint>, target: &Target) -> Lowered {
    waypoints.last_mut().expect("a waypoint").stop = true;
    let trajectory = parameterise(&waypoints, &limits(target)).expect("times");
    Lowered { trajectory }
}
