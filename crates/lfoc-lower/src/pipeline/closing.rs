//! The grasp postures of a joint path closed on what they grasp (`collision::RobotModel::close_on`):
//! at every posture change to a grasp posture whose segment touches or holds an object, the
//! fingers stop where each first touches it, and every later point that carried the preshape
//! carries the closed posture instead, until the next posture change. A handle is a point on its
//! articulated fixture, with no shape of its own: the fingers close on the fixture's body.

use crate::collision::{Body, CollisionWorld, RobotModel, Timeline};
use crate::plan::{HandPlan, JointPath, Motion};
use lfoc_check::checked;
use lfoc_robot::target::Target;

/// Close the grasp postures of `path` (a retargeted `plan` of `program` on `target`) on the
/// objects they grasp. A scene or robot model that cannot be built leaves the path as it is (the
/// collision stage reports it).
pub(super) fn close_grasps(
    program: &checked::Program,
    target: &Target,
    plan: &HandPlan,
    path: &mut JointPath,
) {
    let (Ok(world), Ok(model)) = (CollisionWorld::new(&program.scene), RobotModel::new(target))
    else {
        return;
    };
    // The states per segment do not depend on time: any non-decreasing ends will do.
    let ends = vec![0.0; plan.segments.len()];
    let Ok(timeline) = Timeline::from_plan(program, plan, &ends, &world) else {
        return;
    };
    let hand = &target.hand;
    let dof = path.arm_dof;
    if path.points.is_empty() || path.points[0].q.len() != dof + hand.joints.len() {
        return;
    }
    // The preshape the points carry now, and what replaces it.
    let mut carried: Vec<f64> = path.points[0].q[dof..].to_vec();
    let mut closed = carried.clone();
    for k in 0..path.points.len() {
        let segment = path.points[k].segment;
        let Some(seg) = plan.segments.get(segment) else {
            continue;
        };
        if let Motion::Posture(change) = &seg.motion {
            let Some(to) = hand.posture(&change.to) else {
                continue;
            };
            let grasped = seg.touching.or(seg.holding.as_ref().map(|h| h.what));
            let is_grasp = hand.grasps.values().any(|g| *g == change.to);
            let body = match grasped {
                Some(g) if is_grasp => Some(Body::of_grasped(g)),
                _ => None,
            };
            let from = if k > 0 {
                path.points[k - 1].q[dof..].to_vec()
            } else {
                closed.clone()
            };
            carried = to.to_vec();
            closed = match (
                body.as_ref().and_then(|b| world.body(b)),
                timeline.intervals.get(segment),
            ) {
                (Some(scene_body), Some(iv)) => {
                    let world_from_body = world.place(&scene_body.named.body, &iv.state);
                    let object: Vec<_> = scene_body
                        .elements
                        .iter()
                        .map(|e| (world_from_body * e.body_from_shape, e))
                        .collect();
                    let q = &path.points[k].q[..dof];
                    let world_from_last = model.world_from_base * model.frames(q)[dof];
                    model.close_on(&world_from_last, &from, to, &object)
                }
                _ => to.to_vec(),
            };
            path.points[k].q[dof..].copy_from_slice(&closed);
        } else if path.points[k].q[dof..] == carried[..] {
            path.points[k].q[dof..].copy_from_slice(&closed);
        }
    }
}

/// Per grasp of `plan` (rolled, raised and tilted as it will be lowered), how far (m) to back it
/// off along its approach so that the open hand stays on the surface of the object it grasps
/// (`RobotModel::standoff`): a power grasp puts the tool at the object's centre, and the palm of
/// a hand whose grasp centre is nearer the palm than the object's half-width would sink in.
/// A handle's is the fixture's body; a scene that cannot be built gives 0.
pub(super) fn standoffs(program: &checked::Program, target: &Target, plan: &HandPlan) -> Vec<f64> {
    let zero = vec![0.0; plan.grasps.len()];
    let (Ok(world), Ok(model)) = (CollisionWorld::new(&program.scene), RobotModel::new(target))
    else {
        return zero;
    };
    let ends = vec![0.0; plan.segments.len()];
    let Ok(timeline) = Timeline::from_plan(program, plan, &ends, &world) else {
        return zero;
    };
    plan.grasps
        .iter()
        .map(|grasp| {
            let grasped = plan.segments[grasp.first..]
                .iter()
                .find_map(|s| s.touching.or(s.holding.as_ref().map(|h| h.what)));
            let Some(g) = grasped else {
                return 0.0;
            };
            let (Some(body), Some(iv)) = (
                world.body(&Body::of_grasped(g)),
                timeline.intervals.get(grasp.first),
            ) else {
                return 0.0;
            };
            let world_from_body = world.place(&body.named.body, &iv.state);
            let object: Vec<_> = body
                .elements
                .iter()
                .map(|e| (world_from_body * e.body_from_shape, e))
                .collect();
            model.standoff(&plan.segments[grasp.first].motion.end(), &object)
        })
        .collect()
}
