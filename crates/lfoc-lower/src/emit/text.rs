//! The hand-written text forms: ROS YAML (no YAML crate: the message shape is fixed) and CSV.

use std::fmt::Write as _;

use super::model::round;
use super::ros::{RosTime, RosTrajectory};
use super::{pick, segment_at, segment_label, Lowered};
use crate::trajectory::Knot;

/// Decimal places of every CSV number (ns for time).
const CSV_DIGITS: usize = 9;

fn fixed(x: f64) -> String {
    format!("{:.*}", CSV_DIGITS, round(x, CSV_DIGITS as i32))
}

/// A YAML/JSON number: the shortest form of the rounded value (`0.0` for zero).
fn number(x: f64) -> String {
    let r = round(x, 9);
    let text = format!("{r:?}");
    text
}

fn list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| number(v)).collect();
    format!("[{}]", items.join(", "))
}

fn time(t: &RosTime) -> String {
    format!("{{sec: {}, nanosec: {}}}", t.sec, t.nanosec)
}

fn quoted(s: &str) -> String {
    // Joint and frame names are URDF names; quote them so YAML never reinterprets one.
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// `trajectory_msgs/JointTrajectory` in the YAML that `ros2 topic pub` and launch files read.
pub fn ros_yaml(msg: &RosTrajectory) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "header:");
    let _ = writeln!(out, "  stamp: {}", time(&msg.header.stamp));
    let _ = writeln!(out, "  frame_id: {}", quoted(&msg.header.frame_id));
    let names: Vec<String> = msg.joint_names.iter().map(|n| quoted(n)).collect();
    let _ = writeln!(out, "joint_names: [{}]", names.join(", "));
    let _ = writeln!(out, "points:");
    for p in &msg.points {
        let _ = writeln!(out, "  - positions: {}", list(&p.positions));
        let _ = writeln!(out, "    velocities: {}", list(&p.velocities));
        let _ = writeln!(out, "    accelerations: {}", list(&p.accelerations));
        let _ = writeln!(out, "    effort: []");
        let _ = writeln!(out, "    time_from_start: {}", time(&p.time_from_start));
    }
    out
}

/// `time,<j>…,<j>.vel…,<j>.acc…,segment`, fixed 9 decimals, `\n` line ends.
pub fn csv(lowered: &Lowered, knots: &[Knot], columns: &[usize]) -> String {
    let names: Vec<&str> = columns
        .iter()
        .map(|&c| lowered.path.joint_names[c].as_str())
        .collect();
    let mut out = String::with_capacity(knots.len() * columns.len() * 36);
    out.push_str("time");
    for suffix in ["", ".vel", ".acc"] {
        for n in &names {
            let _ = write!(out, ",{n}{suffix}");
        }
    }
    out.push_str(",segment\n");
    let last = knots.len().saturating_sub(1);
    for (i, k) in knots.iter().enumerate() {
        out.push_str(&fixed(k.time));
        let mut velocities = pick(&k.velocities, columns);
        if i == last {
            velocities.iter_mut().for_each(|v| *v = 0.0);
        }
        for values in [
            pick(&k.positions, columns),
            velocities,
            pick(&k.accelerations, columns),
        ] {
            for v in values {
                out.push(',');
                out.push_str(&fixed(v));
            }
        }
        out.push(',');
        out.push_str(&segment_label(lowered.plan, segment_at(lowered, k.time)));
        out.push('\n');
    }
    out
}
