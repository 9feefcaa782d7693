//! Motion bounds of robot elements: per-joint levers summed against the joint limits, and the
//! longest step over which a pair cannot close a gap (the argument is in `check.rs`).

use super::robot::RobotModel;
use crate::trajectory::Trajectory;

/// Motion bounds of one moving element, or of one element relative to another: levers and their
/// sums against the limits.
#[derive(Clone)]
pub(super) struct Mover {
    pub(super) levers: Vec<f64>,
    /// Σ L_j a_j and Σ L_j v_j.
    pub(super) accel: f64,
    pub(super) top: f64,
}

/// The joints' speed and acceleration bounds (chain joints, then the finger joints the
/// trajectory gives) that hold over one interval of the check: the smaller of each joint's
/// limit and what the trajectory does there (`Trajectory::motion_bounds`), so that a joint
/// which does not move in the interval (the fingers outside a grasp's closing or a release's
/// opening) adds nothing to any bound. A trajectory without finger joints keeps the fingers at
/// the open posture: they never move.
#[derive(Clone, Debug)]
pub(super) struct Limits {
    pub(super) velocity: Vec<f64>,
    pub(super) acceleration: Vec<f64>,
}

impl Limits {
    /// The robot's own limits, chain and finger joints, whatever the trajectory does: the
    /// exhaustive reference check's bound.
    pub(super) fn whole(robot: &RobotModel) -> Limits {
        Limits {
            velocity: robot
                .velocity
                .iter()
                .chain(&robot.finger_velocity)
                .copied()
                .collect(),
            acceleration: robot
                .acceleration
                .iter()
                .chain(&robot.finger_acceleration)
                .copied()
                .collect(),
        }
    }

    pub(super) fn over(
        robot: &RobotModel,
        trajectory: &Trajectory,
        start: f64,
        end: f64,
    ) -> Limits {
        let (v, a) = trajectory.motion_bounds(start, end);
        let velocity = v
            .iter()
            .zip(robot.velocity.iter().chain(&robot.finger_velocity))
            .map(|(v, limit)| v.min(*limit))
            .collect();
        let acceleration = a
            .iter()
            .zip(robot.acceleration.iter().chain(&robot.finger_acceleration))
            .map(|(a, limit)| a.min(*limit))
            .collect();
        Limits {
            velocity,
            acceleration,
        }
    }
}

impl Mover {
    pub(super) fn new(levers: Vec<f64>, limits: &Limits) -> Mover {
        let accel = levers
            .iter()
            .zip(&limits.acceleration)
            .map(|(l, a)| l * a)
            .sum();
        let top = levers
            .iter()
            .zip(&limits.velocity)
            .map(|(l, v)| l * v)
            .sum();
        Mover { levers, accel, top }
    }

    pub(super) fn speed(&self, qd: &[f64]) -> f64 {
        self.levers.iter().zip(qd).map(|(l, v)| l * v.abs()).sum()
    }

    /// The motion of an element relative to chain frame `frame`: only the joints after that
    /// frame move it there, and distances do not change under the motion both share.
    pub(super) fn relative_to(levers: &[f64], frame: usize, limits: &Limits) -> Mover {
        let levers = levers
            .iter()
            .enumerate()
            .map(|(j, &l)| if j < frame { 0.0 } else { l })
            .collect();
        Mover::new(levers, limits)
    }
}

/// The longest `Δ` over which two elements with combined current speed bound `b`, acceleration
/// bound `a` and top speed `v` cannot close a gap of `s`.
pub(super) fn safe_step(s: f64, b: f64, a: f64, v: f64) -> f64 {
    let by_limit = if v > 0.0 { s / v } else { f64::INFINITY };
    let by_accel = if a > 0.0 {
        2.0 * s / (b + (b * b + 2.0 * a * s).sqrt())
    } else if b > 0.0 {
        s / b
    } else {
        f64::INFINITY
    };
    by_limit.max(by_accel)
}
