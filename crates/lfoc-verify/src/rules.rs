//! The controller's rules on the points (joint names, point shapes, times, rest at the ends)
//! and every joint's limits on the interpolation between them.

use std::collections::BTreeMap;

use lfoc_robot::target::Target;

use crate::{Motion, Points, Violation, LIMIT_SLACK, REST_SLACK, SAMPLE_DT};

/// Names against the target: the file's column of every arm joint, `None` when one is missing.
pub(crate) fn joints(p: &Points, target: &Target, out: &mut Vec<Violation>) -> Option<Vec<usize>> {
    let arm: Vec<&str> = target.chain.joint_names();
    let hand: Vec<&str> = target.hand.joint_names();
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, name) in p.names.iter().enumerate() {
        if let Some(first) = seen.insert(name, i) {
            out.push(Violation::new(
                "lfoc::verify::joint-duplicate",
                None,
                format!("joint \"{name}\" is named twice, in columns {first} and {i}"),
            ));
        }
        if !arm.contains(&name.as_str()) && !hand.contains(&name.as_str()) {
            out.push(Violation::new(
                "lfoc::verify::joint-unknown",
                None,
                format!(
                    "column {i}: joint \"{name}\" is not a joint of target {} (arm: {}; hand: {})",
                    target.name,
                    arm.join(", "),
                    hand.join(", ")
                ),
            ));
        }
    }
    let columns: Vec<Option<usize>> = arm
        .iter()
        .map(|j| p.names.iter().position(|n| n == j))
        .collect();
    for (j, c) in arm.iter().zip(&columns) {
        if c.is_none() {
            out.push(Violation::new(
                "lfoc::verify::joint-missing",
                None,
                format!(
                    "arm joint \"{j}\" of target {} is not in the file",
                    target.name
                ),
            ));
        }
    }
    columns.into_iter().collect()
}

/// Every point has one finite position and velocity per joint, and accelerations everywhere or
/// nowhere.
pub(crate) fn shape(p: &Points, out: &mut Vec<Violation>) {
    let n = p.names.len();
    let with_acc = p.accelerations.iter().any(|a| !a.is_empty());
    if p.times.len() < 2 {
        out.push(Violation::new(
            "lfoc::verify::point-shape",
            None,
            format!("{} points: a trajectory needs at least two", p.times.len()),
        ));
    }
    for i in 0..p.times.len() {
        if !p.times[i].is_finite() {
            out.push(Violation::new(
                "lfoc::verify::point-shape",
                None,
                format!("point {i}: its time is {}, not a finite number", p.times[i]),
            ));
        }
        let rows = [
            ("positions", &p.positions[i]),
            ("velocities", &p.velocities[i]),
            ("accelerations", &p.accelerations[i]),
        ];
        for (what, row) in rows {
            let want = if what == "accelerations" && !with_acc {
                0
            } else {
                n
            };
            if row.len() != want || row.iter().any(|x| !x.is_finite()) {
                out.push(Violation::new(
                    "lfoc::verify::point-shape",
                    Some(p.times[i]),
                    format!(
                        "point {i}: {} {what} for {n} joints, or a non-finite one",
                        row.len()
                    ),
                ));
            }
        }
    }
}

/// The controller's timing rules; true when the times do not increase (nothing further can be
/// sampled).
pub(crate) fn timing(p: &Points, out: &mut Vec<Violation>) -> bool {
    let mut broken = false;
    if p.times[0] < 0.0 {
        out.push(Violation::new(
            "lfoc::verify::time-order",
            Some(p.times[0]),
            "the first point is before 0 s".to_string(),
        ));
        broken = true;
    }
    for i in 1..p.times.len() {
        if p.times[i] <= p.times[i - 1] {
            out.push(Violation::new(
                "lfoc::verify::time-order",
                Some(p.times[i]),
                format!(
                    "point {i} at {} s does not come after point {} at {} s",
                    p.times[i],
                    i - 1,
                    p.times[i - 1]
                ),
            ));
            broken = true;
        }
    }
    for (which, i) in [("first", 0), ("last", p.times.len() - 1)] {
        for (j, v) in p.velocities[i].iter().enumerate() {
            if v.abs() > REST_SLACK {
                out.push(Violation::new(
                    "lfoc::verify::not-at-rest",
                    Some(p.times[i]),
                    format!(
                        "the {which} point moves joint \"{}\" at {v} per s; a trajectory starts and ends at rest",
                        p.names[j]
                    ),
                ));
            }
        }
    }
    broken
}

/// One column's limits: the position range when limited, the velocity limit, the acceleration
/// limit when the target gives one.
type JointLimit = (Option<(f64, f64)>, f64, Option<f64>);

/// Position, velocity and acceleration limits on the interpolation; the number of instants.
pub(crate) fn limits(
    p: &Points,
    motion: &Motion,
    target: &Target,
    out: &mut Vec<Violation>,
) -> usize {
    // Per column: (lower, upper) when limited, velocity, acceleration when known.
    let limits: Vec<JointLimit> = p
        .names
        .iter()
        .map(|name| {
            if let Some(j) = target.chain.joints.iter().position(|j| &j.name == name) {
                let joint = &target.chain.joints[j];
                (
                    joint.is_limited().then_some((joint.lower, joint.upper)),
                    target.velocity_limits()[j],
                    Some(target.acceleration_limits()[j]),
                )
            } else if let Some(f) = target.hand.joints.iter().find(|f| &f.name == name) {
                (Some((f.lower, f.upper)), f.velocity, None)
            } else {
                (None, f64::INFINITY, None)
            }
        })
        .collect();
    // Per (column, kind): the worst excess, its instant and value.
    let mut worst: BTreeMap<(usize, usize), (f64, f64, f64)> = BTreeMap::new();
    let instants = motion.instants(SAMPLE_DT);
    for &t in &instants {
        let (q, qd, qdd) = motion.sample(t);
        for (j, (range, v, a)) in limits.iter().enumerate() {
            let mut note = |kind: usize, excess: f64, value: f64| {
                if excess > LIMIT_SLACK {
                    let e = worst.entry((j, kind)).or_insert((excess, t, value));
                    if excess > e.0 {
                        *e = (excess, t, value);
                    }
                }
            };
            if let Some((lo, hi)) = range {
                note(0, (lo - q[j]).max(q[j] - hi), q[j]);
            }
            note(1, qd[j].abs() - v * (1.0 + LIMIT_SLACK), qd[j]);
            if let Some(a) = a {
                note(2, qdd[j].abs() - a * (1.0 + LIMIT_SLACK), qdd[j]);
            }
        }
    }
    for ((j, kind), (excess, t, value)) in worst {
        let name = &p.names[j];
        let (range, v, a) = limits[j];
        let (code, message) = match kind {
            0 => {
                let (lo, hi) = range.unwrap_or_default();
                (
                    "lfoc::verify::position-limit",
                    format!("joint \"{name}\" is at {value:.6}, {excess:.6} outside its range [{lo}, {hi}]"),
                )
            }
            1 => (
                "lfoc::verify::velocity-limit",
                format!("joint \"{name}\" moves at {value:.6} per s, {excess:.6} over its limit {v}"),
            ),
            _ => (
                "lfoc::verify::acceleration-limit",
                format!(
                    "joint \"{name}\" accelerates at {value:.4} per s², {excess:.4} over its limit {}",
                    a.unwrap_or_default()
                ),
            ),
        };
        out.push(Violation::new(code, Some(t), message));
    }
    instants.len()
}
