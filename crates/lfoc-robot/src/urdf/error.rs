//! Why a URDF could not be read or a chain not built.

use std::path::PathBuf;

use lfoc_core::world::FileError;

/// Why a URDF could not be read or a chain not built. Every variant names the file and the
/// element; the text says how to fix it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UrdfError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{file}: not a valid URDF: {reason}")]
    Malformed { file: PathBuf, reason: String },
    #[error("{file}: {element}: {what} is {value}, not a finite number")]
    NonFinite {
        file: PathBuf,
        element: String,
        what: String,
        value: f64,
    },
    #[error("{file}: {element}: {what} is {value}; it must be positive")]
    NonPositive {
        file: PathBuf,
        element: String,
        what: String,
        value: f64,
    },
    #[error("{file}: two {kind} elements are named \"{name}\"; names must be unique")]
    Duplicate {
        file: PathBuf,
        kind: &'static str,
        name: String,
    },
    #[error("{file}: link \"{link}\" is not defined (links in the file: {known})")]
    MissingLink {
        file: PathBuf,
        link: String,
        known: String,
    },
    #[error("{file}: joint \"{joint}\": its {role} link \"{link}\" is not defined")]
    DanglingJoint {
        file: PathBuf,
        joint: String,
        role: &'static str,
        link: String,
    },
    #[error(
        "{file}: link \"{link}\" is the child of two joints, \"{first}\" and \"{second}\": the \
         path to it branches, so the links do not form a tree; remove one of the joints"
    )]
    Branching {
        file: PathBuf,
        link: String,
        first: String,
        second: String,
    },
    #[error("{file}: the joints form a cycle through link \"{link}\"; a URDF must be a tree")]
    Cycle { file: PathBuf, link: String },
    #[error(
        "{file}: no chain from \"{base}\" to \"{tip}\": walking up from \"{tip}\" reaches the root \
         \"{root}\" without passing \"{base}\"; choose a base that is an ancestor of the tip"
    )]
    NotConnected {
        file: PathBuf,
        base: String,
        tip: String,
        root: String,
    },
    #[error(
        "{file}: joint \"{joint}\" ({kind}) is in the chain but {why}; add \
         <limit lower=\"…\" upper=\"…\" effort=\"…\" velocity=\"…\"/>"
    )]
    MissingLimit {
        file: PathBuf,
        joint: String,
        kind: &'static str,
        why: String,
    },
    #[error("{file}: joint \"{joint}\" is {kind}; a serial chain supports revolute, continuous, prismatic and fixed joints")]
    Unsupported {
        file: PathBuf,
        joint: String,
        kind: &'static str,
    },
    #[error("{file}: joint \"{joint}\" mimics \"{mimicked}\"; a mimic joint cannot be part of the planned chain")]
    MimicInChain {
        file: PathBuf,
        joint: String,
        mimicked: String,
    },
    #[error("{file}: joint \"{joint}\": <axis> is the zero vector")]
    ZeroAxis { file: PathBuf, joint: String },
    #[error(
        "{file}: joint \"{joint}\" lies between the chain and link \"{link}\" and is movable; \
         give its value in the manifest's [held] table"
    )]
    NotHeld {
        file: PathBuf,
        joint: String,
        link: String,
    },
}

impl UrdfError {
    /// A stable short name of the error kind, for tests and JSON output.
    pub fn code(&self) -> &'static str {
        match self {
            UrdfError::File(_) => "file",
            UrdfError::Malformed { .. } => "malformed",
            UrdfError::NonFinite { .. } => "non-finite",
            UrdfError::NonPositive { .. } => "non-positive",
            UrdfError::Duplicate { .. } => "duplicate",
            UrdfError::MissingLink { .. } => "missing-link",
            UrdfError::DanglingJoint { .. } => "dangling-joint",
            UrdfError::Branching { .. } => "branching",
            UrdfError::Cycle { .. } => "cycle",
            UrdfError::NotConnected { .. } => "not-connected",
            UrdfError::MissingLimit { .. } => "missing-limit",
            UrdfError::Unsupported { .. } => "unsupported-joint",
            UrdfError::MimicInChain { .. } => "mimic-in-chain",
            UrdfError::ZeroAxis { .. } => "zero-axis",
            UrdfError::NotHeld { .. } => "not-held",
        }
    }
}
