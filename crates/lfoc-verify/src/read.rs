//! The trajectory file as data: `lfoc.trajectory/1` (docs/output.md) or the ROS 2
//! `JointTrajectory` as JSON (`lfoc compile --format ros`). The only module naming serde_json.
//! Read from the text alone: no compiler IR is involved.

use lfoc_core::geometry::{pose, Pose, Quat, Vec3};
use serde_json::Value;

/// The points of a trajectory file.
#[derive(Clone, Debug, PartialEq)]
pub struct Points {
    pub names: Vec<String>,
    pub times: Vec<f64>,
    /// Per point, per joint (in `names` order).
    pub positions: Vec<Vec<f64>>,
    pub velocities: Vec<Vec<f64>>,
    /// Empty rows where the file gives no accelerations (the interpolation is then cubic).
    pub accelerations: Vec<Vec<f64>>,
}

/// One segment the file records (`lfoc.trajectory/1` only).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    pub index: usize,
    pub task: usize,
    pub label: String,
    pub start_time: f64,
    pub end_time: f64,
}

/// One guarded descent: a straight tool line from `start` along `direction`, orientation kept,
/// and its precomputed goals (tool pose and every joint's position).
#[derive(Clone, Debug, PartialEq)]
pub struct Guarded {
    pub segment: usize,
    pub start_time: f64,
    pub end_time: f64,
    pub start: Pose,
    pub direction: Vec3,
    pub steps: Vec<(Pose, Vec<f64>)>,
}

/// What the file says: the points, and for `lfoc.trajectory/1` the Cartesian record.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    pub format: &'static str,
    pub points: Points,
    pub segments: Vec<Segment>,
    pub guarded: Vec<Guarded>,
}

/// Read `text`; `Err` says why it is not a trajectory file of a known form.
pub fn read(text: &str) -> Result<File, String> {
    let doc: Value = serde_json::from_str(text).map_err(|e| {
        format!(
            "not JSON ({e}); verify reads lfoc.trajectory/1 and the ROS JSON form (--format ros)"
        )
    })?;
    if doc.get("format").and_then(Value::as_str) == Some("lfoc.trajectory/1") {
        lfoc(&doc)
    } else if doc.get("header").is_some() && doc.get("points").is_some() {
        ros(&doc)
    } else {
        Err(
            "neither lfoc.trajectory/1 (no \"format\") nor a ROS JointTrajectory (no \"header\")"
                .to_string(),
        )
    }
}

fn names(doc: &Value) -> Result<Vec<String>, String> {
    doc.get("joint_names")
        .and_then(Value::as_array)
        .ok_or("no \"joint_names\" array")?
        .iter()
        .map(|v| {
            v.as_str()
                .map(str::to_string)
                .ok_or("a joint name is not a string".to_string())
        })
        .collect()
}

fn numbers(v: Option<&Value>, what: &str, at: usize) -> Result<Vec<f64>, String> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    v.as_array()
        .ok_or(format!("point {at}: \"{what}\" is not an array"))?
        .iter()
        .map(|x| {
            x.as_f64()
                .ok_or(format!("point {at}: \"{what}\" has a non-number"))
        })
        .collect()
}

fn points(
    doc: &Value,
    time: impl Fn(&Value, usize) -> Result<f64, String>,
) -> Result<Points, String> {
    let names = names(doc)?;
    let list = doc
        .get("points")
        .and_then(Value::as_array)
        .ok_or("no \"points\" array")?;
    let mut p = Points {
        names,
        times: Vec::new(),
        positions: Vec::new(),
        velocities: Vec::new(),
        accelerations: Vec::new(),
    };
    for (i, point) in list.iter().enumerate() {
        p.times.push(time(point, i)?);
        p.positions
            .push(numbers(point.get("positions"), "positions", i)?);
        p.velocities
            .push(numbers(point.get("velocities"), "velocities", i)?);
        p.accelerations
            .push(numbers(point.get("accelerations"), "accelerations", i)?);
    }
    Ok(p)
}

fn lfoc(doc: &Value) -> Result<File, String> {
    let points = points(doc, |p, i| {
        p.get("time")
            .and_then(Value::as_f64)
            .ok_or(format!("point {i}: no \"time\""))
    })?;
    let num = |v: &Value, key: &str| v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN);
    let int = |v: &Value, key: &str| v.get(key).and_then(Value::as_u64).unwrap_or(0) as usize;
    let segments = doc
        .get("segments")
        .and_then(Value::as_array)
        .map_or(&[][..], |v| v.as_slice())
        .iter()
        .map(|s| Segment {
            index: int(s, "index"),
            task: int(s, "task"),
            label: format!(
                "{}:{}",
                s.get("task_kind").and_then(Value::as_str).unwrap_or("?"),
                s.get("step").and_then(Value::as_str).unwrap_or("?")
            ),
            start_time: num(s, "start_time"),
            end_time: num(s, "end_time"),
        })
        .collect();
    let pose_of = |v: Option<&Value>| -> Result<Pose, String> {
        let v = v.ok_or("a guarded pose is missing")?;
        let p = numbers(v.get("position"), "position", 0)?;
        let o = numbers(v.get("orientation"), "orientation", 0)?;
        if p.len() != 3 || o.len() != 4 {
            return Err("a guarded pose is not [x, y, z] and [x, y, z, w]".to_string());
        }
        let q = Quat::from_quaternion(nalgebra::Quaternion::new(o[3], o[0], o[1], o[2]));
        Ok(pose(Vec3::new(p[0], p[1], p[2]), q))
    };
    let mut guarded = Vec::new();
    for g in doc
        .get("guarded")
        .and_then(Value::as_array)
        .map_or(&[][..], |v| v.as_slice())
    {
        let d = numbers(g.get("direction"), "direction", 0)?;
        if d.len() != 3 {
            return Err("a guarded direction is not [x, y, z]".to_string());
        }
        let mut steps = Vec::new();
        for s in g
            .get("steps")
            .and_then(Value::as_array)
            .map_or(&[][..], |v| v.as_slice())
        {
            steps.push((
                pose_of(s.get("pose"))?,
                numbers(s.get("positions"), "positions", 0)?,
            ));
        }
        guarded.push(Guarded {
            segment: int(g, "segment"),
            start_time: num(g, "start_time"),
            end_time: num(g, "end_time"),
            start: pose_of(g.get("start"))?,
            direction: Vec3::new(d[0], d[1], d[2]),
            steps,
        });
    }
    Ok(File {
        format: "lfoc.trajectory/1",
        points,
        segments,
        guarded,
    })
}

fn ros(doc: &Value) -> Result<File, String> {
    let points = points(doc, |p, i| {
        let t = p
            .get("time_from_start")
            .ok_or(format!("point {i}: no \"time_from_start\""))?;
        let sec = t.get("sec").and_then(Value::as_i64);
        let nanosec = t.get("nanosec").and_then(Value::as_u64);
        match (sec, nanosec) {
            (Some(s), Some(n)) if n < 1_000_000_000 => Ok(s as f64 + n as f64 * 1e-9),
            _ => Err(format!(
                "point {i}: time_from_start is not {{sec, nanosec}} with nanosec < 10^9"
            )),
        }
    })?;
    Ok(File {
        format: "ROS JointTrajectory",
        points,
        segments: Vec::new(),
        guarded: Vec::new(),
    })
}
