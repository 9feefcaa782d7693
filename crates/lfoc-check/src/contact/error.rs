//! What can go wrong in the contact math, as data with the numbers that explain it (STYLE.md
//! 6–7). There are no spans here: the checker, which owns the source, attaches the span of the
//! scene entry or task that produced the contacts. The `#[error]` texts are the only message
//! text of this stage.

/// A 3-vector as it appears in a message: fixed precision so output is deterministic.
fn v3(v: &[f64; 3]) -> String {
    format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2])
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContactError {
    #[error("contact {contact}: its point {} m is not finite", v3(point))]
    NonFinitePoint { contact: usize, point: [f64; 3] },

    #[error("contact {contact}: its normal {} is not finite", v3(normal))]
    NonFiniteNormal { contact: usize, normal: [f64; 3] },

    #[error(
        "contact {contact}: its normal {} has length {length:.3e}; a contact needs the \
         environment's outward surface normal, a non-zero vector",
        v3(normal)
    )]
    ZeroNormal {
        contact: usize,
        normal: [f64; 3],
        length: f64,
    },

    /// Solids that the stated contacts would make interpenetrate: an object wider than the gap
    /// between its guides, a peg thicker than its hole. (Points and normals alone cannot show
    /// this: a ring on a peg and a plate with two flipped normals have the same rows, so only
    /// the shapes module, which knows the solids, reports it.)
    #[error(
        "{what}: the object would have to sink {depth_m:.6} m into {into}; the contacts \
         over-constrain it (it does not fit)"
    )]
    Interference {
        what: &'static str,
        into: &'static str,
        depth_m: f64,
    },

    #[error(
        "semantic constraint {index}: its {what} {} is not a finite non-zero vector",
        v3(value)
    )]
    BadSemantic {
        index: usize,
        what: &'static str,
        value: [f64; 3],
    },

    #[error(
        "the displacement (ω {}, v {}) is not finite",
        v3(&[value[0], value[1], value[2]]),
        v3(&[value[3], value[4], value[5]])
    )]
    NonFiniteDisplacement { value: [f64; 6] },

    /// The LP fallback of the implicit-equality test did not reach a solution.
    #[error("the implicit-equality LP for row {row} of {rows} ({dimension}-D) stopped with status {status}")]
    Solver {
        row: usize,
        rows: usize,
        dimension: usize,
        status: String,
    },

    #[error("{what} must be a positive finite length, got {value} m")]
    BadLength { what: &'static str, value: f64 },

    #[error("{what} must be finite, got {}", v3(value))]
    NonFiniteShape { what: &'static str, value: [f64; 3] },

    /// The object's footprint and its support's top face do not overlap in plan view.
    #[error(
        "the object's footprint (centre ({:.4}, {:.4}) m) does not overlap its support's top \
         face (centre ({:.4}, {:.4}) m); the overlap area is {overlap_m2:.6} m²",
        object_xy[0],
        object_xy[1],
        support_xy[0],
        support_xy[1]
    )]
    NoOverlap {
        object_xy: [f64; 2],
        support_xy: [f64; 2],
        overlap_m2: f64,
    },

    /// A prismatic or revolute fixture asked to be outside its range.
    #[error("the joint position {position:.4} is outside its range [0, {range:.4}]")]
    BeyondRange { position: f64, range: f64 },

    /// A joint constraint whose position is not within its range (or whose range is empty).
    #[error(
        "semantic constraint {index}: the joint position {position:.4} is outside its range \
         [{lower:.4}, {upper:.4}]"
    )]
    JointOutOfRange {
        index: usize,
        position: f64,
        lower: f64,
        upper: f64,
    },
}
