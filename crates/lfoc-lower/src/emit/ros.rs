//! ROS 2 `trajectory_msgs/JointTrajectory`: the mirror types and their construction.

use serde::Serialize;

use super::model::r9s;
use super::{pick, Lowered};
use crate::trajectory::Knot;

#[derive(Serialize)]
pub struct RosTrajectory {
    pub header: RosHeader,
    pub joint_names: Vec<String>,
    pub points: Vec<RosPoint>,
}

#[derive(Serialize)]
pub struct RosHeader {
    pub stamp: RosTime,
    pub frame_id: String,
}

/// `builtin_interfaces/Time` and `Duration` share this shape.
#[derive(Serialize, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
pub struct RosTime {
    pub sec: i32,
    pub nanosec: u32,
}

#[derive(Serialize)]
pub struct RosPoint {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub accelerations: Vec<f64>,
    pub effort: Vec<f64>,
    pub time_from_start: RosTime,
}

/// Seconds as `{sec, nanosec}`, rounded to the nanosecond.
pub fn ros_time(t: f64) -> RosTime {
    let ns = (t * 1e9).round().max(0.0) as u64;
    RosTime {
        sec: (ns / 1_000_000_000).min(i32::MAX as u64) as i32,
        nanosec: (ns % 1_000_000_000) as u32,
    }
}

pub fn ros(lowered: &Lowered, knots: &[Knot], columns: &[usize]) -> RosTrajectory {
    let names = columns
        .iter()
        .map(|&c| lowered.path.joint_names[c].clone())
        .collect();
    let last = knots.len().saturating_sub(1);
    let points = knots
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let mut velocities = r9s(&pick(&k.velocities, columns));
            if i == last {
                // The trajectory ends at rest exactly; say so in the message.
                velocities.iter_mut().for_each(|v| *v = 0.0);
            }
            RosPoint {
                positions: r9s(&pick(&k.positions, columns)),
                velocities,
                accelerations: r9s(&pick(&k.accelerations, columns)),
                effort: Vec::new(),
                time_from_start: ros_time(k.time),
            }
        })
        .collect();
    RosTrajectory {
        header: RosHeader {
            stamp: RosTime { sec: 0, nanosec: 0 },
            frame_id: lowered.base_frame.to_string(),
        },
        joint_names: names,
        points,
    }
}
