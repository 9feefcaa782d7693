//! lfoc compiles robot-agnostic Learning-from-Observation task programs into timed joint
//! trajectories. See ARCHITECTURE.md at the repository root for the tour: one module per
//! pipeline stage, each a function from one named IR to the next.

pub mod check;
pub mod checked;
pub mod cli;
pub mod collision;
pub mod contact;
pub mod diag;
pub mod emit;
pub mod expand;
pub mod geometry;
pub mod import;
pub mod laban;
pub mod library;
pub mod observe;
pub mod plan;
pub mod retarget;
pub mod rng;
pub mod robot;
pub mod span;
pub mod syntax;
pub mod timing;
pub mod trajectory;
pub mod world;
