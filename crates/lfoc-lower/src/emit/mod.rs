//! Emitting is the only stage that knows output formats: it turns the lowered program (hand
//! plan, joint path, timed trajectory) into text, through its own serialisable mirror types
//! (`model.rs`, `document.rs`, `ros.rs`; the internal IRs do not derive `Serialize`).
//!
//! Formats (the schemas are in docs/output.md):
//! - `Json`: `lfoc.trajectory/1`, the full record: joints, densely sampled points, segments
//!   mapping back to the tasks and their source spans, hand posture events, guarded segments
//!   with their precomputed goals and stop condition, the collision check's clearance per
//!   segment, and a summary.
//! - `Ros` / `RosYaml`: a ROS 2 `trajectory_msgs/JointTrajectory` as JSON or YAML, within what
//!   `joint_trajectory_controller` accepts: strictly increasing `time_from_start` {sec,
//!   nanosec}, final velocities zero, positions/velocities/accelerations for every point, no
//!   effort.
//!   With [`Joints::Groups`] they carry one message per controller group (`arm`, `hand`),
//!   keyed by group, because no single controller accepts the arm's and the fingers' joints.
//! - `Csv`: `time,<j>…,<j>.vel…,<j>.acc…,segment`, one row per point.
//!
//! **Sampling.** Points are the trajectory's knots every `SAMPLE_DT` (20 ms) plus every joint
//! path waypoint and the end (`Trajectory::knots`). The trajectory is C² with degree-7 pieces
//! and keeps 3 % of every limit in reserve (`timing::HEADROOM`, `timing::SMOOTHING`): a
//! controller's quintic through position, velocity and acceleration at this spacing follows it
//! within that reserve, so its interpolated motion stays within the limits (`lfoc verify`
//! checks exactly that).
//!
//! **Layout.** The JSON forms are compact (one line and a final newline): a trajectory has
//! thousands of numbers, and pretty-printing one per line made the output three times larger
//! and its printing the slowest stage. `jq .` shows it indented.
//!
//! **Determinism.** Numbers are rounded to a fixed resolution (`1e-9` for times, positions and
//! their derivatives; `1e-6` for Cartesian summaries), negative zero is printed as zero, keys
//! come in the declaration order of the mirror types, and nothing depends on the clock or on
//! hash order: the same input gives byte-identical output.

mod document;
mod model;
mod ros;
mod text;

use std::io::{self, Write as _};

use crate::collision::ClearanceReport;
use crate::plan::{HandPlan, JointPath, Motion};
use crate::trajectory::Trajectory;

pub use model::{round, FORMAT};

/// Spacing of the emitted points (s); waypoints and the end are added.
pub const SAMPLE_DT: f64 = 0.02;

/// Everything the emitter prints from.
#[derive(Clone, Copy, Debug)]
pub struct Lowered<'a> {
    pub plan: &'a HandPlan,
    pub path: &'a JointPath,
    pub trajectory: &'a Trajectory,
    /// Largest deviation (m, rad) of the timed trajectory's tool pose from the Cartesian path.
    pub deviation: (f64, f64),
    /// The collision check's smallest clearance per segment (JSON form only).
    pub clearance: &'a ClearanceReport,
    /// Contact-sensing finger joints of the hand (for the guarded stop condition).
    pub contact_joints: &'a [String],
    /// The robot's base frame name (ROS `header.frame_id`).
    pub base_frame: &'a str,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Json,
    Ros,
    RosYaml,
    Csv,
}

/// Which joints the ROS and CSV forms carry (the JSON form always has all).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Joints {
    /// Every joint in one message or table.
    All,
    /// The arm chain's joints only (the `arm` controller group).
    Arm,
    /// The hand's joints only (the `hand` controller group).
    Hand,
    /// One message per controller group, on one time base: the ROS forms become an object
    /// keyed by group, `{"arm": JointTrajectory, "hand": JointTrajectory}` (in YAML, the same
    /// two keys each holding its message); CSV, a table for no controller, has every joint.
    Groups,
}

/// The controller groups of [`Joints::Groups`], in output order.
pub const GROUPS: [(&str, Joints); 2] = [("arm", Joints::Arm), ("hand", Joints::Hand)];

/// The output text in `format`, in memory ([`write`] into a buffer): for tests, the preview
/// page and `--verify`; a compile's output goes through [`write`].
pub fn emit(lowered: &Lowered, format: Format, joints: Joints) -> String {
    let mut buffer = Vec::new();
    // Writing to memory cannot fail, and every form is UTF-8.
    let _ = write(lowered, format, joints, &mut buffer);
    String::from_utf8(buffer).unwrap_or_default()
}

/// Write the output in `format` to `out` as it is made: the points are sampled from the
/// trajectory one at a time while they are written, so the output text is never whole in
/// memory (docs/output.md, "Streaming"). Buffered here; an error of `out` ends the write.
pub fn write(
    lowered: &Lowered,
    format: Format,
    joints: Joints,
    out: &mut dyn io::Write,
) -> io::Result<()> {
    let times = lowered.trajectory.knot_times(SAMPLE_DT);
    let columns = columns_of(lowered.path, joints);
    let mut out = io::BufWriter::with_capacity(1 << 16, out);
    match format {
        Format::Json => {
            let doc = document::document(lowered, &times);
            serde_json::to_writer(&mut out, &doc)?;
            writeln!(out)?;
        }
        Format::Ros if joints == Joints::Groups => {
            // `{"arm": JointTrajectory, "hand": JointTrajectory}`, keys in GROUPS order.
            for (i, &(name, group)) in GROUPS.iter().enumerate() {
                let msg = ros::ros(lowered, &times, &columns_of(lowered.path, group));
                write!(out, "{}", if i == 0 { '{' } else { ',' })?;
                serde_json::to_writer(&mut out, name)?;
                write!(out, ":")?;
                serde_json::to_writer(&mut out, &msg)?;
            }
            writeln!(out, "}}")?;
        }
        Format::RosYaml if joints == Joints::Groups => {
            for &(name, group) in &GROUPS {
                let msg = ros::ros(lowered, &times, &columns_of(lowered.path, group));
                writeln!(out, "{name}:")?;
                text::ros_yaml(&msg, "  ", &mut out)?;
            }
        }
        Format::Ros => {
            serde_json::to_writer(&mut out, &ros::ros(lowered, &times, &columns))?;
            writeln!(out)?;
        }
        Format::RosYaml => text::ros_yaml(&ros::ros(lowered, &times, &columns), "", &mut out)?,
        Format::Csv => text::csv(lowered, &times, &columns, &mut out)?,
    }
    out.flush()
}

/// Indices into the joint vector of the selected joints.
fn columns_of(path: &JointPath, joints: Joints) -> Vec<usize> {
    let n = path.joint_names.len();
    match joints {
        Joints::All | Joints::Groups => (0..n).collect(),
        Joints::Arm => (0..path.arm_dof).collect(),
        Joints::Hand => (path.arm_dof..n).collect(),
    }
}

/// Start and end time of plan segment `i`.
fn segment_times(lowered: &Lowered, i: usize) -> (f64, f64) {
    let times = lowered.trajectory.waypoint_times();
    let seg = lowered.path.segments[i];
    (times[seg.first], times[seg.last])
}

/// The plan segment a knot at time `t` belongs to: the last whose start is at or before `t`
/// (and that has non-zero duration, unless it is the only choice).
fn segment_at(lowered: &Lowered, t: f64) -> usize {
    let n = lowered.path.segments.len();
    let mut found = 0;
    for i in 0..n {
        let (start, end) = segment_times(lowered, i);
        if start <= t && (end > start || i == 0) {
            found = i;
        }
    }
    found
}

/// `<index>:<task kind>/<step>`, the CSV segment label.
fn segment_label(plan: &HandPlan, i: usize) -> String {
    plan.segments
        .get(i)
        .map_or(String::new(), |s| format!("{i}:{}/{}", s.task_kind, s.step))
}

fn motion_kind(m: &Motion) -> &'static str {
    match m {
        Motion::Cartesian(_) => "cartesian",
        Motion::Posture(_) => "posture",
        Motion::Guarded(_) => "guarded",
    }
}

/// A knot's values restricted to `columns`.
fn pick(values: &[f64], columns: &[usize]) -> Vec<f64> {
    columns.iter().map(|&c| values[c]).collect()
}
