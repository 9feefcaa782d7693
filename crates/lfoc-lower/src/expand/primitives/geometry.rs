//! The geometry the primitives share: straight motions, offsets, and where a held object or an
//! articulated fixture's handle is in a world state.

use crate::plan::{rotation_about, CartesianMotion, Motion, OrientationRule, Path};
use lfoc_check::checked::{Articulated, FixtureJoint, Grasped, Program, WorldState};
use lfoc_core::geometry::{Pose, Translation3, Vec3};

use super::SAME;

/// A straight motion; the orientation is kept when the ends agree, otherwise interpolated.
pub(super) fn line(start: Pose, end: Pose) -> Motion {
    let orientation = if start.rotation.angle_to(&end.rotation) <= SAME {
        OrientationRule::Keep
    } else {
        OrientationRule::Slerp
    };
    Motion::Cartesian(CartesianMotion {
        start,
        end,
        path: Path::Line,
        orientation,
    })
}

pub(super) fn translated(pose: &Pose, offset: &Vec3) -> Pose {
    Pose::from_parts(
        Translation3::from(pose.translation.vector + offset),
        pose.rotation,
    )
}

pub(super) fn same_pose(a: &Pose, b: &Pose) -> bool {
    (a.translation.vector - b.translation.vector).norm() <= SAME
        && a.rotation.angle_to(&b.rotation) <= SAME
}

/// The pose of a held object, or of an articulated fixture's body, in a world state.
pub(crate) fn world_from_held(program: &Program, what: Grasped, state: &WorldState) -> Pose {
    match what {
        Grasped::Object(id) => state.objects[id.0],
        Grasped::Handle(id) => {
            let fixture = &program.scene.articulated[id.0];
            joint_motion(fixture, state.articulated[id.0]) * fixture.world_from_body
        }
    }
}

/// The handle point of an articulated fixture at a joint state (world, m).
pub(super) fn handle_point(fixture: &Articulated, joint_state: f64) -> Vec3 {
    joint_motion(fixture, joint_state)
        .transform_point(&fixture.handle.into())
        .coords
}

/// The rigid motion of the fixture's body from joint state 0 to `joint_state`.
pub(super) fn joint_motion(fixture: &Articulated, joint_state: f64) -> Pose {
    match fixture.joint {
        FixtureJoint::Prismatic { axis, .. } => Pose::from_parts(
            Translation3::from(axis.into_inner() * joint_state),
            Default::default(),
        ),
        FixtureJoint::Revolute { axis, origin, .. } => rotation_about(&axis, &origin, joint_state),
    }
}
