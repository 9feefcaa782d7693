//! Robot targets: kinematic chains, forward and inverse kinematics, URDF loading and manifests.
//! No code here names a particular robot: a target is a URDF plus a manifest.

pub mod chain;
pub mod ik;
