//! The physical range of lengths (issue 15): lfoc plans table-top manipulation, so a size or a
//! distance is at least [`MIN_LENGTH`] (1 µm) and at most [`MAX_LENGTH`] (100 m), and a
//! coordinate lies within [`MAX_LENGTH`] of the origin. A number outside is an error at the
//! number, before it can reach the geometry as a degenerate shape or an IK target of `1e308`.
//! Zero is left to the checker, which says why a zero distance or size means nothing.

use super::super::ast::{Quantity, Unit, Vector};
use super::super::error::SyntaxError;

/// The smallest non-zero size or distance (m).
pub const MIN_LENGTH: f64 = 1e-6;
/// The largest size or distance, and the largest coordinate magnitude (m).
pub const MAX_LENGTH: f64 = 100.0;

/// A size or distance `q` (with a length unit): zero, or a magnitude within the range.
pub(in crate::bind) fn length(q: &Quantity, what: &'static str) -> Result<(), SyntaxError> {
    let metres = q.si();
    if metres == 0.0 || (MIN_LENGTH..=MAX_LENGTH).contains(&metres.abs()) {
        return Ok(());
    }
    Err(SyntaxError::OutOfRange {
        span: q.span,
        what,
        metres,
        coordinate: false,
    })
}

/// Every component of a position `v` within [`MAX_LENGTH`] of the origin.
pub(in crate::bind) fn position(v: &Vector) -> Result<(), SyntaxError> {
    let scale = v.unit.map_or(1.0, Unit::to_si);
    match v
        .components
        .iter()
        .find(|c| (c.value * scale).abs() > MAX_LENGTH)
    {
        None => Ok(()),
        Some(c) => Err(SyntaxError::OutOfRange {
            span: c.span,
            what: "a coordinate",
            metres: c.value * scale,
            coordinate: true,
        }),
    }
}
