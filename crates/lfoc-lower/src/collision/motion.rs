//! Motion bounds of robot elements: per-joint levers summed against the joint limits, and the
//! longest step over which a pair cannot close a gap (the argument is in `check.rs`).

use super::robot::RobotModel;

/// Motion bounds of one moving element, or of one element relative to another: levers and their
/// sums against the limits.
#[derive(Clone)]
pub(super) struct Mover {
    pub(super) levers: Vec<f64>,
    /// Σ L_j a_j and Σ L_j v_j.
    pub(super) accel: f64,
    pub(super) top: f64,
}

impl Mover {
    pub(super) fn new(levers: Vec<f64>, robot: &RobotModel) -> Mover {
        let accel = levers
            .iter()
            .zip(robot.acceleration.iter().chain(&robot.finger_acceleration))
            .map(|(l, a)| l * a)
            .sum();
        let top = levers
            .iter()
            .zip(robot.velocity.iter().chain(&robot.finger_velocity))
            .map(|(l, v)| l * v)
            .sum();
        Mover { levers, accel, top }
    }

    pub(super) fn speed(&self, qd: &[f64]) -> f64 {
        self.levers.iter().zip(qd).map(|(l, v)| l * v.abs()).sum()
    }

    /// The motion of an element relative to chain frame `frame`: only the joints after that
    /// frame move it there, and distances do not change under the motion both share.
    pub(super) fn relative_to(levers: &[f64], frame: usize, robot: &RobotModel) -> Mover {
        let levers = levers
            .iter()
            .enumerate()
            .map(|(j, &l)| if j < frame { 0.0 } else { l })
            .collect();
        Mover::new(levers, robot)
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
