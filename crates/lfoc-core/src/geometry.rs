//! Geometric types and the frame convention, stated once (STYLE.md 12).
//!
//! All lengths are metres, all angles radians, all frames right-handed. A transform is named
//! for the frames it relates: `world_from_base` maps coordinates expressed in the robot's base
//! frame into the world frame (`p_world = world_from_base * p_base`). The world frame is the
//! demonstration's AR-marker frame with z up. Twists are `[ω; v]`: rotation first, then the
//! translation of the point at the origin (lfo_theory.md §1.1).

pub use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
/// Fixed-size vectors and matrices for the small dense algebra of the contact cones.
pub use nalgebra::{SMatrix, SVector, Vector6};

/// A rigid transform between two frames; name variables `<to>_from_<from>`.
pub type Pose = Isometry3<f64>;
pub type Vec3 = Vector3<f64>;
pub type Quat = UnitQuaternion<f64>;

/// Build a pose from a translation (m) and a rotation.
pub fn pose(translation: Vec3, rotation: Quat) -> Pose {
    Isometry3::from_parts(Translation3::from(translation), rotation)
}

/// The URDF fixed-axis roll-pitch-yaw rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`.
pub fn rpy(roll: f64, pitch: f64, yaw: f64) -> Quat {
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// True when every component is finite (neither NaN nor infinite).
pub fn is_finite3(v: &Vec3) -> bool {
    v.iter().all(|c| c.is_finite())
}
