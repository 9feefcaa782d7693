//! ROS 2 `trajectory_msgs/JointTrajectory`: the mirror types and their construction.

use serde::{Serialize, Serializer};

use super::model::r9s;
use super::{pick, Lowered};
use crate::trajectory::Trajectory;

#[derive(Serialize)]
pub struct RosTrajectory<'a> {
    pub header: RosHeader,
    pub joint_names: Vec<String>,
    pub points: RosPoints<'a>,
}

/// The message's points, each sampled from the trajectory as it is written (the same lazy
/// sequence as the document's `points`).
pub struct RosPoints<'a> {
    trajectory: &'a Trajectory,
    times: &'a [f64],
    columns: Vec<usize>,
}

impl RosPoints<'_> {
    /// The points in order; the last one's velocities are exactly zero.
    pub fn iter(&self) -> impl Iterator<Item = RosPoint> + '_ {
        let last = self.times.len().saturating_sub(1);
        self.times.iter().enumerate().map(move |(i, &t)| {
            let k = self.trajectory.knot(t);
            let mut velocities = r9s(&pick(&k.velocities, &self.columns));
            if i == last {
                // The trajectory ends at rest exactly; say so in the message.
                velocities.iter_mut().for_each(|v| *v = 0.0);
            }
            RosPoint {
                positions: r9s(&pick(&k.positions, &self.columns)),
                velocities,
                accelerations: r9s(&pick(&k.accelerations, &self.columns)),
                effort: Vec::new(),
                time_from_start: ros_time(k.time),
            }
        })
    }
}

impl Serialize for RosPoints<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.iter())
    }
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

/// The message of `lowered` for the joints at `columns`, its points at `times`.
pub fn ros<'a>(lowered: &Lowered<'a>, times: &'a [f64], columns: &[usize]) -> RosTrajectory<'a> {
    let names = columns
        .iter()
        .map(|&c| lowered.path.joint_names[c].clone())
        .collect();
    RosTrajectory {
        header: RosHeader {
            stamp: RosTime { sec: 0, nanosec: 0 },
            frame_id: lowered.base_frame.to_string(),
        },
        joint_names: names,
        points: RosPoints {
            trajectory: lowered.trajectory,
            times,
            columns: columns.to_vec(),
        },
    }
}
