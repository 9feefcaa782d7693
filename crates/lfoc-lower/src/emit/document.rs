//! The `lfoc.trajectory/1` document built from the IRs.

use super::model::*;
use super::{motion_kind, segment_times, Lowered};
use crate::collision::Clearance;
use crate::plan::Motion;
use lfoc_core::geometry::Pose;

fn limb_out(r: &lfoc_robot::laban::LimbReading) -> LimbOut {
    LimbOut {
        demonstrated: r.demonstrated.name(),
        achieved: r.achieved.map(|a| a.name()),
        angle: round(r.angle.to_degrees(), 3),
        in_cell: r.in_cell(),
    }
}

/// `the forearm is 41.2° from forward_normal; the nearest symbol lfoc reached is forward_low`.
fn laban_note(a: &crate::plan::LabanAgreement) -> Option<String> {
    let parts: Vec<String> = [("upper arm", &a.upper_arm), ("forearm", &a.forearm)]
        .into_iter()
        .filter(|(_, r)| !r.in_cell())
        .map(|(limb, r)| {
            format!(
                "the {limb} is {:.1}° from {}; the nearest symbol reached is {}",
                r.angle.to_degrees(),
                r.demonstrated.name(),
                r.achieved.map_or("none".to_string(), |d| d.name())
            )
        })
        .collect();
    (!parts.is_empty()).then(|| parts.join("; "))
}

fn segment_clearance(c: &Clearance) -> SegmentClearance {
    SegmentClearance {
        segment: c.segment,
        task: c.origin.index,
        distance: c.distance.map(r6),
        exact: c.exact,
        between: c.pair.as_ref().map(|(a, b)| [a.to_string(), b.to_string()]),
        time: r9(c.time),
    }
}

fn pose_out(p: &Pose) -> PoseOut {
    let q = p.rotation.coords;
    let q = if q.w < 0.0 { -q } else { q };
    let t = p.translation.vector;
    PoseOut {
        position: [r6(t.x), r6(t.y), r6(t.z)],
        orientation: [r6(q.x), r6(q.y), r6(q.z), r6(q.w)],
    }
}

/// The document of `lowered`, its points at `times` (sampled as they are serialised).
pub fn document<'a>(lowered: &Lowered<'a>, times: &'a [f64]) -> Document<'a> {
    let path = lowered.path;
    let plan = lowered.plan;
    let points = Points {
        trajectory: lowered.trajectory,
        times,
    };
    let mut segments = Vec::with_capacity(plan.segments.len());
    let mut hand_postures = Vec::new();
    for (i, seg) in plan.segments.iter().enumerate() {
        let (start, end) = segment_times(lowered, i);
        segments.push(SegmentOut {
            index: i,
            task: seg.origin.index,
            task_kind: seg.task_kind.clone(),
            step: seg.step.clone(),
            motion: if path.in_joint_space(i) {
                "joint"
            } else {
                motion_kind(&seg.motion)
            },
            span: [seg.origin.span.start, seg.origin.span.end],
            line: seg.origin.line,
            start_time: r9(start),
            end_time: r9(end),
            rest_at_start: seg.rest_at_start,
            rest_at_end: seg.rest_at_end,
        });
        if let Motion::Posture(p) = &seg.motion {
            hand_postures.push(PostureEvent {
                segment: i,
                task: seg.origin.index,
                from: p.from.clone(),
                to: p.to.clone(),
                start_time: r9(start),
                end_time: r9(end),
            });
        }
    }
    let guarded = path
        .guarded
        .iter()
        .filter_map(|gj| {
            let seg = plan.segments.get(gj.segment)?;
            let Motion::Guarded(g) = &seg.motion else {
                return None;
            };
            let (start, end) = segment_times(lowered, gj.segment);
            let d = g.direction.into_inner();
            Some(GuardedOut {
                segment: gj.segment,
                task: seg.origin.index,
                start_time: r9(start),
                end_time: r9(end),
                start: pose_out(&g.start),
                direction: [r6(d.x), r6(d.y), r6(d.z)],
                step: r6(g.step),
                max_steps: g.max_steps,
                max_travel: r6(g.max_travel),
                stop: StopOut {
                    condition: g.stop.as_str(),
                    joints: lowered.contact_joints.to_vec(),
                },
                steps: g
                    .steps
                    .iter()
                    .zip(&gj.steps)
                    .map(|(pose, q)| GuardedStep {
                        pose: pose_out(pose),
                        positions: r9s(q),
                    })
                    .collect(),
            })
        })
        .collect();
    Document {
        format: FORMAT,
        target: path.target.clone(),
        hand: plan.hand_model.clone(),
        units: Units {
            time: "s",
            position: "rad or m per joint; velocities per s, accelerations per s²",
            cartesian: "m, world frame",
            quaternion: "xyzw",
        },
        joint_names: path.joint_names.clone(),
        arm_joints: path.joint_names[..path.arm_dof].to_vec(),
        hand_joints: path.joint_names[path.arm_dof..].to_vec(),
        points,
        segments,
        hand_postures,
        guarded,
        clearance: ClearanceOut {
            tolerance: r6(lowered.clearance.tolerance),
            minimum: lowered.clearance.minimum().map(segment_clearance),
            segments: lowered
                .clearance
                .segments
                .iter()
                .map(segment_clearance)
                .collect(),
            allowed: lowered
                .clearance
                .allowed
                .iter()
                .map(|c| AllowedOut {
                    segment: c.segment,
                    task: c.origin.index,
                    between: [c.a.to_string(), c.b.to_string()],
                    why: c.why,
                    allowance: c.allowance.is_finite().then(|| r6(c.allowance)),
                    depth: r6(c.depth),
                    time: r9(c.time),
                })
                .collect(),
            exempt: lowered
                .clearance
                .exempt
                .iter()
                .map(|(a, b)| [a.to_string(), b.to_string()])
                .collect(),
        },
        choice: ChoiceOut {
            start: path.start,
            grasps: plan
                .grasps
                .iter()
                .enumerate()
                .map(|(g, grasp)| {
                    let roll = plan.applied_rolls.get(g).copied().unwrap_or(0.0);
                    let tilt = plan.applied_tilts.get(g).copied().unwrap_or(0.0);
                    let k = grasp
                        .angles
                        .iter()
                        .position(|a| (a - roll).abs() < 1e-12)
                        .unwrap_or(0);
                    GraspChoiceOut {
                        task: grasp.origin.index,
                        line: grasp.origin.line,
                        roll: r9(roll),
                        equivalent: tilt == 0.0 && k < grasp.equivalent,
                        lift: r6(plan.applied_lifts.get(g).copied().unwrap_or(0.0)),
                        tilt: r9(tilt),
                        standoff: r6(plan.applied_standoffs.get(g).copied().unwrap_or(0.0)),
                    }
                })
                .collect(),
            transits: path
                .transits
                .iter()
                .filter_map(|t| {
                    let seg = plan.segments.get(t.segment)?;
                    Some(TransitOut {
                        segment: t.segment,
                        task: seg.origin.index,
                        step: seg.step.clone(),
                        how: t.how.as_str(),
                        via: t.via,
                    })
                })
                .collect(),
        },
        laban: path
            .laban
            .iter()
            .map(|a| LabanOut {
                task: a.origin.index,
                line: a.origin.line,
                time: r9(lowered
                    .trajectory
                    .waypoint_times()
                    .get(a.point)
                    .copied()
                    .unwrap_or(0.0)),
                upper_arm: limb_out(&a.upper_arm),
                forearm: limb_out(&a.forearm),
                note: laban_note(a),
            })
            .collect(),
        summary: Summary {
            duration: r9(lowered.trajectory.duration()),
            points: times.len(),
            waypoints: path.points.len(),
            max_cartesian_deviation: Deviation {
                position: r6(lowered.deviation.0),
                orientation: r6(lowered.deviation.1),
            },
            laban_respected: path.laban_respected,
        },
    }
}
