//! lfoc compiles robot-agnostic Learning-from-Observation task programs into timed joint
//! trajectories. This crate is the command line (`cli`) and, for tests, benchmarks and other
//! front ends, one place that names every layer's crate under the module names of the
//! pipeline (ARCHITECTURE.md has the crate graph).

pub use lfoc_check as check;
pub use lfoc_check::{checked, contact};
pub use lfoc_core::{diag, geometry, laban, rng, span, world};
pub use lfoc_import as import;
pub use lfoc_lower as lower;
pub use lfoc_lower::{collision, emit, expand, plan, retarget, timing, trajectory};
pub use lfoc_observe as observe;
pub use lfoc_preview as preview;
pub use lfoc_robot as robot;
pub use lfoc_syntax as syntax;
pub use lfoc_syntax::library;
pub use lfoc_verify as verify;

pub mod cli;
