//! The vocabulary every stage shares and nothing else: source spans, diagnostics as data, the
//! geometry and unit conventions, the `World` through which the core reads files, the one
//! pseudo-random generator and the Labanotation symbols. It depends on no other lfoc crate.

pub mod diag;
pub mod geometry;
pub mod laban;
pub mod rng;
pub mod span;
pub mod world;
