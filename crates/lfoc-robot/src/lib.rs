//! Robot targets: kinematic chains, forward and inverse kinematics, URDF loading, manifests,
//! hands, Labanotation ranges and body roles. No code here names a particular robot: a target is
//! a URDF plus a manifest (`robots/<name>/`), a hand is a data file (`stdlib/hands/`).
//!
//! - [`urdf`] reads any user's URDF into our own types (the only module naming `urdf_rs`) and
//!   extracts a [`chain::Chain`] between two links.
//! - [`manifest`] and [`hand`] read the TOML data files; [`target`] assembles a [`target::Target`]
//!   (chain + limits + placement + hand + mount + roles + Labanotation rule), the API the
//!   lowering stage uses.
//! - [`laban`] derives, from the chain, joint ranges that guarantee a demonstrated arm direction
//!   (the 26 symbols and their classification are `crate::laban`).

pub mod chain;
pub mod fit;
pub mod hand;
pub mod ik;
pub mod laban;
pub mod manifest;
pub mod mesh;
pub mod meshes;
pub mod package;
pub mod target;
pub mod urdf;

use lfoc_core::geometry::Pose;

/// A primitive collision shape in its own frame, centred at the origin. Lengths in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Full side lengths along x, y, z.
    Box {
        size: [f64; 3],
    },
    /// Axis along z, `length` the full height.
    Cylinder {
        radius: f64,
        length: f64,
    },
    /// Axis along z: the segment from `-length/2` to `+length/2`, swept by a sphere of `radius`.
    Capsule {
        radius: f64,
        length: f64,
    },
    Sphere {
        radius: f64,
    },
    /// The convex hull of `points` (m, in the shape's frame): one piece of a collision mesh,
    /// as [`meshes`] approximates it when the target loads.
    Convex {
        points: Vec<[f64; 3]>,
    },
    /// A mesh file as the URDF names it; `path` is where its `package://` or relative
    /// filename resolved, `None` when no search-path entry held the package. Loading a target
    /// replaces it by [`Shape::Convex`] pieces.
    Mesh {
        uri: String,
        path: Option<std::path::PathBuf>,
        scale: [f64; 3],
    },
}

/// One collision element of a rigid body: a shape placed in the body's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    pub body_from_shape: Pose,
    pub shape: Shape,
}
