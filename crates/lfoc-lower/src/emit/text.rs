//! The hand-written text forms: ROS YAML (no YAML crate: the message shape is fixed) and CSV.

use std::io::{self, Write};

use super::model::round;
use super::ros::{RosTime, RosTrajectory};
use super::{pick, segment_at, segment_label, Lowered};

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

/// `trajectory_msgs/JointTrajectory` in the YAML that `ros2 topic pub` and launch files read,
/// every line after `indent` (the groups form nests each message under its group's key).
pub fn ros_yaml(msg: &RosTrajectory, indent: &str, out: &mut dyn Write) -> io::Result<()> {
    writeln!(out, "{indent}header:")?;
    writeln!(out, "{indent}  stamp: {}", time(&msg.header.stamp))?;
    writeln!(out, "{indent}  frame_id: {}", quoted(&msg.header.frame_id))?;
    let names: Vec<String> = msg.joint_names.iter().map(|n| quoted(n)).collect();
    writeln!(out, "{indent}joint_names: [{}]", names.join(", "))?;
    writeln!(out, "{indent}points:")?;
    for p in msg.points.iter() {
        writeln!(out, "{indent}  - positions: {}", list(&p.positions))?;
        writeln!(out, "{indent}    velocities: {}", list(&p.velocities))?;
        writeln!(out, "{indent}    accelerations: {}", list(&p.accelerations))?;
        writeln!(out, "{indent}    effort: []")?;
        writeln!(
            out,
            "{indent}    time_from_start: {}",
            time(&p.time_from_start)
        )?;
    }
    Ok(())
}

/// `time,<j>…,<j>.vel…,<j>.acc…,segment`, fixed 9 decimals, `\n` line ends; a row per
/// instant of `times`, each sampled as it is written.
pub fn csv(
    lowered: &Lowered,
    times: &[f64],
    columns: &[usize],
    out: &mut dyn Write,
) -> io::Result<()> {
    let names: Vec<&str> = columns
        .iter()
        .map(|&c| lowered.path.joint_names[c].as_str())
        .collect();
    write!(out, "time")?;
    for suffix in ["", ".vel", ".acc"] {
        for n in &names {
            write!(out, ",{n}{suffix}")?;
        }
    }
    writeln!(out, ",segment")?;
    let last = times.len().saturating_sub(1);
    for (i, &t) in times.iter().enumerate() {
        let k = lowered.trajectory.knot(t);
        write!(out, "{}", fixed(k.time))?;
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
                write!(out, ",{}", fixed(v))?;
            }
        }
        writeln!(
            out,
            ",{}",
            segment_label(lowered.plan, segment_at(lowered, k.time))
        )?;
    }
    Ok(())
}
