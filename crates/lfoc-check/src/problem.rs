//! The checker's problems as data (what was found, with numbers and spans), and the one place
//! that puts them into words (STYLE.md 7). Every rule of `check/` reports through [`Problem`].

use crate::contact::ContactError;
use lfoc_core::geometry::Vec3;
use lfoc_core::span::Span;

/// `(0.000, 0.000, 1.000)`: vectors in messages, at fixed precision.
pub fn vec3(v: &Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}

/// A line through the origin in words: `the x axis` for ±x, else `±(0.600, 0.800, 0.000)`.
pub fn line(v: &Vec3) -> String {
    let d = direction(v);
    match d.strip_prefix(['+', '-']) {
        Some(axis) => format!("the {axis} axis"),
        None => format!("±{d}"),
    }
}

/// A direction in words when it is a world axis (`+z`), else its components.
pub fn direction(v: &Vec3) -> String {
    let axes = [
        (Vec3::x(), "+x"),
        (-Vec3::x(), "-x"),
        (Vec3::y(), "+y"),
        (-Vec3::y(), "-y"),
        (Vec3::z(), "+z"),
        (-Vec3::z(), "-z"),
    ];
    for (a, name) in axes {
        if a.dot(v) > 1.0 - 1e-9 {
            return name.to_owned();
        }
    }
    vec3(v)
}

#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    // Scene and names.
    DuplicateName {
        name: String,
        first: Span,
        second: Span,
    },
    UnknownName {
        name: String,
        span: Span,
        expected: &'static str,
        suggestion: Option<String>,
    },
    WrongKind {
        name: String,
        span: Span,
        expected: &'static str,
        found: &'static str,
    },
    NoScene {
        span: Span,
    },
    NoHand {
        assumed: String,
    },
    NotPositive {
        what: &'static str,
        value: f64,
        unit: &'static str,
        span: Span,
    },
    ZeroDirection {
        what: &'static str,
        span: Span,
    },
    /// A `hole(NAME)` an importer left where a plan lacked geometry.
    Hole {
        name: String,
        slot: String,
        span: Span,
    },
    RangeOrder {
        lower: f64,
        upper: f64,
        span: Span,
    },
    StateOutOfRange {
        what: String,
        value: f64,
        lower: f64,
        upper: f64,
        unit: &'static str,
        span: Span,
    },
    ShapeNotBox {
        what: &'static str,
        span: Span,
    },
    Gap {
        object: String,
        support: String,
        gap: f64,
        span: Span,
    },
    Unsupported {
        object: String,
        span: Span,
    },
    /// Two bodies interpenetrate, by `depth` (m): in the scene (`when` is `is`), where a
    /// place puts the held object (`would land`) or where a carry ends (`would end`).
    Interference {
        object: String,
        with: String,
        depth: f64,
        when: &'static str,
        span: Span,
    },
    /// The straight path of a bring, a pick-up or a place's descent (`lowering`) takes `object`
    /// through the solid `with`: `depth` (m) inside it with its centre `at` (world, m).
    PassesThrough {
        task: String,
        object: String,
        with: String,
        depth: f64,
        at: Vec3,
        lowering: bool,
        span: Span,
    },
    /// Moving `support` takes it from under `object`, which cannot follow it.
    SupportRemoved {
        object: String,
        support: String,
        span: Span,
    },
    /// A task parameter no scene could hold (m or rad).
    OutOfScale {
        value: f64,
        span: Span,
    },
    Geometry {
        object: String,
        error: ContactError,
        span: Span,
    },
    // Tasks.
    Untyped {
        task: String,
        span: Span,
    },
    HandNotEmpty {
        task: String,
        holding: String,
        span: Span,
    },
    HandEmpty {
        task: String,
        needs: &'static str,
        span: Span,
    },
    HoldsWrongKind {
        task: String,
        needs: &'static str,
        holding: String,
        found: &'static str,
        span: Span,
    },
    NotGraspable {
        name: String,
        found: &'static str,
        span: Span,
    },
    ApproachThroughSupport {
        object: String,
        approach: Vec3,
        support: String,
        normal: Vec3,
        span: Span,
    },
    Infeasible {
        task: String,
        object: String,
        class: String,
        displacement: Vec3,
        support: String,
        normal: Vec3,
        suggestion: Vec3,
        span: Span,
    },
    DoesNotDetach {
        task: String,
        object: String,
        class: String,
        displacement: Vec3,
        normals: Vec<Vec3>,
        span: Span,
    },
    NotFree {
        task: String,
        object: String,
        class: String,
        contacts: Vec<String>,
        span: Span,
    },
    WouldFall {
        object: String,
        class: String,
        contacts: Vec<String>,
        span: Span,
    },
    LandsFromBelow {
        object: String,
        surface: String,
        height: f64,
        top: f64,
        normal: Vec3,
        span: Span,
    },
    LandsOutside {
        object: String,
        surface: String,
        point: Vec3,
        distance: f64,
        span: Span,
    },
    LandingAxis {
        surface: String,
        given: Vec3,
        normal: Vec3,
        span: Span,
    },
    NotTouching {
        object: String,
        surface: String,
        class: String,
        span: Span,
    },
    LeavesSurface {
        object: String,
        surface: String,
        point: Vec3,
        off: f64,
        index: usize,
        span: Span,
    },
    NotAlongRail {
        fixture: String,
        given: Vec3,
        axis: Vec3,
        span: Span,
    },
    BeyondTravel {
        fixture: String,
        from: f64,
        to: f64,
        travel: f64,
        span: Span,
    },
    WrongHinge {
        fixture: String,
        axis: Vec3,
        hinge: Vec3,
        span: Span,
    },
    OffHinge {
        fixture: String,
        center: Vec3,
        distance: f64,
        span: Span,
    },
    BeyondRange {
        fixture: String,
        from: f64,
        to: f64,
        lower: f64,
        upper: f64,
        span: Span,
    },
    NotUpright {
        object: String,
        upright: Vec3,
        tilt: f64,
        span: Span,
    },
    HeldAtEnd {
        holding: String,
        span: Span,
    },
}

mod render;
