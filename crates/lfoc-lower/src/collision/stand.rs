//! The scene's surfaces cut at the robot's stand: the one exemption of the check, by
//! construction (`check.rs`, "Exemptions").

use super::element::{Body, Element};
use super::robot::RobotModel;
use super::scene::CollisionWorld;

/// Per scene body, its collision elements, each unbounded surface cut at the robot's stand
/// ([`cut_at_stand`]): what the check and [`super::Probe`] measure the robot against.
pub(super) fn scene_elements(world: &CollisionWorld, robot: &RobotModel) -> Vec<Vec<Element>> {
    world
        .bodies
        .iter()
        .map(|b| match &b.named.body {
            Body::Surface(id) => b
                .elements
                .iter()
                .map(|e| cut_at_stand(&world.scene().surfaces[id.0], robot).unwrap_or(e.clone()))
                .collect(),
            _ => b.elements.clone(),
        })
        .collect()
}

/// A support surface of the scene has no edges, but the robot stands beside it, not in it: the
/// surface is cut by the plane (normal to it) through the front of the robot's stationary body
/// (the elements on the chain's base frame: Fetch's base and fixed torso, Nextage's stand), facing
/// from the robot's base toward the world origin, where the task takes place. `None` when that
/// direction is undefined (the base right below the world origin); the surface stays unbounded.
pub(super) fn cut_at_stand(
    surface: &lfoc_check::checked::Surface,
    robot: &RobotModel,
) -> Option<Element> {
    let n = surface.normal.into_inner();
    let base = robot.world_from_base.translation.vector;
    let flat = |v: lfoc_core::geometry::Vec3| v - n * n.dot(&v);
    let toward = [
        flat(-base),
        flat(robot.world_from_base.rotation * lfoc_core::geometry::Vec3::x()),
    ]
    .into_iter()
    .find(|v| v.norm() > 1e-6)?
    .normalize();
    let front = robot
        .elements
        .iter()
        .filter(|e| e.frame == 0)
        .map(|e| {
            let pose = robot.world_from_base * e.frame_from_shape;
            e.element.extent_along(&pose, &toward)
        })
        .fold(toward.dot(&base), f64::max);
    Some(Element::cut_surface(surface, toward, front))
}
