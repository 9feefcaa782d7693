//! Lowering: a checked program and a robot target to a timed, collision-checked joint
//! trajectory. Expansion through the skill library (which knows the hand only through
//! `HandSpec`), the hand plan, retargeting, timing, collision checking over time and emission, and
//! [`pipeline`], the search that ties them together behind one library call, [`compile`].

pub mod collision;
pub mod emit;
pub mod expand;
pub mod pipeline;
pub mod placement;
pub mod plan;
pub mod planner;
pub mod retarget;
pub mod timing;
pub mod trajectory;

pub use pipeline::{compile, compile_with, lower, Options, Output, Request};
