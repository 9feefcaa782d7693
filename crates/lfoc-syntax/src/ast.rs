//! The abstract syntax tree: what the program says, as written, with a byte span on every node.
//!
//! `ast::Program` is the output of `syntax::parse` and the input of the checker and of
//! `syntax::format`. It keeps what the user wrote (units as written, the keyword spelling
//! `stg12` or `ptg12`, comments) so the checker can report wrong units at their place and `fmt`
//! can reproduce the text. Names are not resolved here: `on table` is an [`Ident`], and whether
//! a `table` exists is the checker's question. The AST deliberately does not derive
//! `Serialize` (STYLE.md 5).
//!
//! Frame and units: every position is in the world frame (the demonstration's marker frame,
//! table top at z = 0, z up, the robot on the -x side facing +x); [`Quantity::si`] and
//! [`Vector::si`] give metres and radians.

use lfoc_core::geometry::Vec3;
use lfoc_core::laban;
use lfoc_core::span::Span;

/// A parsed program. Invariant: `tasks` are in source order; the spans of the scene, the hand
/// declaration and the tasks do not overlap; `comments` are in source order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Program {
    pub scene: Option<Scene>,
    pub hand: Option<HandDecl>,
    pub tasks: Vec<Task>,
    pub comments: Vec<Comment>,
    /// Byte offsets of the blank lines between statements (layout only, for `fmt`).
    pub blank_lines: Vec<usize>,
}

/// A `// ...` comment. `text` is everything after `//` up to the end of the line.
#[derive(Clone, Debug, PartialEq)]
pub struct Comment {
    pub text: String,
    pub span: Span,
    /// True when nothing but whitespace precedes the comment on its line.
    pub own_line: bool,
}

/// An identifier as written (a name, a keyword, a word).
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Literals

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    M,
    Cm,
    Mm,
    Deg,
    Rad,
}

impl Unit {
    pub const ALL: [Unit; 5] = [Unit::M, Unit::Cm, Unit::Mm, Unit::Deg, Unit::Rad];

    pub fn as_str(self) -> &'static str {
        match self {
            Unit::M => "m",
            Unit::Cm => "cm",
            Unit::Mm => "mm",
            Unit::Deg => "deg",
            Unit::Rad => "rad",
        }
    }

    pub fn parse(text: &str) -> Option<Unit> {
        Unit::ALL.into_iter().find(|u| u.as_str() == text)
    }

    pub fn is_length(self) -> bool {
        matches!(self, Unit::M | Unit::Cm | Unit::Mm)
    }

    pub fn is_angle(self) -> bool {
        matches!(self, Unit::Deg | Unit::Rad)
    }

    /// The factor to metres or radians.
    pub fn to_si(self) -> f64 {
        match self {
            Unit::M | Unit::Rad => 1.0,
            Unit::Cm => 0.01,
            Unit::Mm => 0.001,
            Unit::Deg => std::f64::consts::PI / 180.0,
        }
    }
}

/// A number with the unit as written. Invariant: `value` is finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    pub value: f64,
    pub unit: Option<Unit>,
    pub span: Span,
}

impl Quantity {
    /// Metres for a length, radians for an angle, the bare value when there is no unit.
    pub fn si(&self) -> f64 {
        self.value * self.unit.map_or(1.0, Unit::to_si)
    }
}

/// A plain number (a vector component). Invariant: `value` is finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Number {
    pub value: f64,
    pub span: Span,
}

/// A vector `(x, y, z)` with an optional unit after the closing parenthesis. Invariant: exactly
/// three finite components; `unit` is a length unit or absent (then metres for positions, and
/// unitless for directions).
#[derive(Clone, Debug, PartialEq)]
pub struct Vector {
    pub components: [Number; 3],
    pub unit: Option<Unit>,
    pub span: Span,
}

impl Vector {
    /// The components in metres (or as written, for a unitless direction).
    pub fn si(&self) -> Vec3 {
        let k = self.unit.map_or(1.0, Unit::to_si);
        Vec3::new(
            self.components[0].value * k,
            self.components[1].value * k,
            self.components[2].value * k,
        )
    }
}

/// A list of points `[(..), (..)]`. Invariant: at least one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointList {
    pub points: Vec<Vector>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

/// A named world direction. The robot stands on the -x side facing +x, so `forward` is +x
/// (away from the robot) and `left` is +y.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NamedDirection {
    Up,
    Down,
    Forward,
    Backward,
    Left,
    Right,
}

impl NamedDirection {
    pub const ALL: [NamedDirection; 6] = [
        NamedDirection::Up,
        NamedDirection::Down,
        NamedDirection::Forward,
        NamedDirection::Backward,
        NamedDirection::Left,
        NamedDirection::Right,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            NamedDirection::Up => "up",
            NamedDirection::Down => "down",
            NamedDirection::Forward => "forward",
            NamedDirection::Backward => "backward",
            NamedDirection::Left => "left",
            NamedDirection::Right => "right",
        }
    }

    /// The unit vector in the world frame.
    pub fn world(self) -> Vec3 {
        match self {
            NamedDirection::Up => Vec3::z(),
            NamedDirection::Down => -Vec3::z(),
            NamedDirection::Forward => Vec3::x(),
            NamedDirection::Backward => -Vec3::x(),
            NamedDirection::Left => Vec3::y(),
            NamedDirection::Right => -Vec3::y(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum DirectionKind {
    /// `+x`, `-z`, or `z` (which means `+z`).
    Axis {
        axis: Axis,
        negative: bool,
    },
    Named(NamedDirection),
    /// A unitless vector; it need not be normalised, and a zero vector is the checker's error.
    Vector(Box<Vector>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Direction {
    pub kind: DirectionKind,
    pub span: Span,
}

impl Direction {
    /// The direction in the world frame, normalised when it is not zero.
    pub fn world(&self) -> Vec3 {
        match &self.kind {
            DirectionKind::Axis { axis, negative } => {
                let v = match axis {
                    Axis::X => Vec3::x(),
                    Axis::Y => Vec3::y(),
                    Axis::Z => Vec3::z(),
                };
                if *negative {
                    -v
                } else {
                    v
                }
            }
            DirectionKind::Named(n) => n.world(),
            DirectionKind::Vector(v) => {
                let raw = v.si();
                let n = raw.norm();
                if n > 0.0 {
                    raw / n
                } else {
                    raw
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Labanotation

/// A Labanotation direction as written: one of the 26 symbols (`crate::laban`) and where.
#[derive(Clone, Debug, PartialEq)]
pub struct LabanDirection {
    pub symbol: laban::LabanDirection,
    pub span: Span,
}

/// `laban(upper: DIR, fore: DIR)`: the demonstrated directions of the upper arm
/// (shoulder → elbow) and the forearm (elbow → wrist).
#[derive(Clone, Debug, PartialEq)]
pub struct Laban {
    pub upper: LabanDirection,
    pub fore: LabanDirection,
    pub span: Span,
}

// ---------------------------------------------------------------------------------------------
// Tasks

/// One task statement, `KEYWORD clause* ;`. Invariant: `keyword.name` is a spelling the
/// library knows (an unknown keyword is a diagnostic, not a task); `params` are in the order
/// of the signature (its own slots, then the common clauses), each slot at most once. A
/// required slot may be missing only when a diagnostic said so.
#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub keyword: Ident,
    pub params: Vec<Param>,
    /// From the keyword to the end of the last clause (without the `;`).
    pub span: Span,
}

impl Task {
    /// The parameter bound to a slot name, if present.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }
}

/// One bound slot of a task's signature.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The slot name in the signature (`approach`, `distance`, `laban`).
    pub name: String,
    /// The span of the keyword that introduced it (`approach` in `approach -z`), if any.
    pub keyword_span: Option<Span>,
    pub value: Value,
    /// From the keyword (or the value) to the end of the value.
    pub span: Span,
}

/// The value of a slot; which variant a slot gets follows its kind in the signature.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// An object or surface name (kinds `object`, `surface`).
    Name(Ident),
    /// One word of an `enum(...)` kind.
    Word(Ident),
    Direction(Direction),
    /// Kinds `length`, `angle`, `number`: the unit is as written.
    Quantity(Quantity),
    Position(Box<Vector>),
    Points(PointList),
    Laban(Box<Laban>),
    Shape(Box<Shape>),
    /// `hole(NAME)`: a value the program's author (or an importer) has not supplied yet. It
    /// binds in any slot; the checker reports each hole by name, so a program with holes
    /// parses and formats but does not check.
    Hole(Ident),
}

impl Value {
    pub fn span(&self) -> Span {
        match self {
            Value::Name(i) | Value::Word(i) | Value::Hole(i) => i.span,
            Value::Direction(d) => d.span,
            Value::Quantity(q) => q.span,
            Value::Position(v) => v.span,
            Value::Points(p) => p.span,
            Value::Laban(l) => l.span,
            Value::Shape(s) => s.span,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Scene and hand

/// `scene { item; ... }`. Invariant: items are in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub items: Vec<SceneItem>,
    /// From `scene` to the closing `}` (or to the end of the last item when it is missing).
    pub span: Span,
}

/// `NAME = KIND ...;`
#[derive(Clone, Debug, PartialEq)]
pub struct SceneItem {
    pub name: Ident,
    pub kind: SceneItemKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SceneItemKind {
    Surface(Surface),
    Object(Object),
    Fixture(Fixture),
    Drawer(Drawer),
    Door(Door),
}

/// `surface plane NORMAL OFFSET`: the support plane `{p : normal · p = offset}`, whose outward
/// normal (the side objects rest on) is `normal`.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub normal: Direction,
    pub offset: Quantity,
}

/// `object SHAPE at POS [on NAME] [yaw ANGLE] [upright DIR]`: a graspable object. `at` is the
/// centre of the shape; `yaw` turns it about the world z axis; `upright` is the object axis
/// (in the object frame) that must stay up while it is carried.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub shape: Shape,
    pub at: Vector,
    pub on: Option<Ident>,
    pub yaw: Option<Quantity>,
    pub upright: Option<Direction>,
}

/// `fixture SHAPE at POS [on NAME] [yaw ANGLE]`: an obstacle fixed to the world.
#[derive(Clone, Debug, PartialEq)]
pub struct Fixture {
    pub shape: Shape,
    pub at: Vector,
    pub on: Option<Ident>,
    pub yaw: Option<Quantity>,
}

/// `drawer SHAPE at POS rails DIR travel LEN [open LEN] handle POS`: a prismatic fixture. The
/// body slides along `rails` from closed (0) up to `travel`; `open` is its current opening;
/// `handle` is the grasp point when closed.
#[derive(Clone, Debug, PartialEq)]
pub struct Drawer {
    pub shape: Shape,
    pub at: Vector,
    pub rails: Direction,
    pub travel: Quantity,
    pub open: Option<Quantity>,
    pub handle: Vector,
}

/// `door SHAPE at POS hinge DIR at POS range A to B [open A] handle POS`: a revolute fixture
/// turning about the hinge axis through the hinge point, within `[range_min, range_max]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Door {
    pub shape: Shape,
    pub at: Vector,
    pub hinge_axis: Direction,
    pub hinge_at: Vector,
    pub range_min: Quantity,
    pub range_max: Quantity,
    pub open: Option<Quantity>,
    pub handle: Vector,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    pub kind: ShapeKind,
    pub span: Span,
}

/// Shapes in their own frame, centred at the origin, z up.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// `box(X, Y, Z)`: full extents along x, y, z.
    Box { size: [Quantity; 3] },
    /// `cylinder(r R, h H)`: radius and full height, axis z.
    Cylinder { radius: Quantity, height: Quantity },
    /// `superquadric(a A, b B, c C, e1 E1, e2 E2)`: semi-axes and the two shape exponents.
    Superquadric {
        semi_axes: [Quantity; 3],
        e1: Quantity,
        e2: Quantity,
    },
}

impl ShapeKind {
    /// Half the extent along z, in metres: the centre height of a shape resting on z = 0.
    pub fn half_height(&self) -> f64 {
        match self {
            ShapeKind::Box { size } => size[2].si() / 2.0,
            ShapeKind::Cylinder { height, .. } => height.si() / 2.0,
            ShapeKind::Superquadric { semi_axes, .. } => semi_axes[2].si(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Laterality {
    Left,
    Right,
}

impl Laterality {
    pub fn as_str(self) -> &'static str {
        match self {
            Laterality::Left => "left",
            Laterality::Right => "right",
        }
    }
}

/// `hand right shadow_lite;`: which hand performs the program and which hand model it is.
#[derive(Clone, Debug, PartialEq)]
pub struct HandDecl {
    pub laterality: Laterality,
    pub laterality_span: Span,
    pub model: Ident,
    pub span: Span,
}
