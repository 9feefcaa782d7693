//! The words of every problem: `Problem::to_diagnostic`, the one place the checker's message
//! text lives (STYLE.md 7).

use super::{direction, line, vec3, Problem};
use lfoc_core::diag::Diagnostic;
use lfoc_core::span::Span;

impl Problem {
    /// The source position the problem is about (its primary label).
    pub fn span(&self) -> Span {
        self.to_diagnostic().primary_span().unwrap_or_default()
    }

    pub fn to_diagnostic(&self) -> Diagnostic {
        use Problem::*;
        let err = |code: &'static str, msg: String| Diagnostic::error(code, msg);
        let warn = |code: &'static str, msg: String| Diagnostic::warning(code, msg);
        match self {
            DuplicateName { name, first, second } => err("lfoc::check::duplicate-name", format!("`{name}` is declared twice"))
                .with_label(*second, "declared again here")
                .with_label(*first, "first declared here")
                .with_help(format!("rename one of the two `{name}`s; every scene name must be unique")),
            UnknownName { name, span, expected, suggestion } => {
                let d = err("lfoc::check::unknown-name", format!("no {expected} named `{name}` in the scene"))
                    .with_label(*span, "not declared in the scene");
                match suggestion {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None => d.with_help(format!("declare `{name}` in the `scene {{ ... }}` block")),
                }
            }
            WrongKind { name, span, expected, found } => err("lfoc::check::wrong-kind", format!("`{name}` is {found}, but {expected} is expected here"))
                .with_label(*span, found.to_string())
                .with_help(format!("name {expected} here")),
            NoScene { span } => err("lfoc::check::no-scene", "the program has tasks but no scene".into())
                .with_label(*span, "this task acts on a scene that is not declared")
                .with_help("declare the objects and surfaces first: `scene { table = surface plane +z 0 m; ... }`"),
            NoHand { assumed } => warn("lfoc::check::no-hand", format!("no hand declaration; checking as `hand {assumed};`"))
                .with_help(format!("add `hand {assumed};` after the scene")),
            NotPositive { what, value, unit, span } => err("lfoc::check::not-positive", format!("{what} must be greater than zero, got {value:.4} {unit}"))
                .with_label(*span, format!("{value:.4} {unit}"))
                .with_help("give a positive size"),
            Hole { name, slot, span } => err("lfoc::check::hole", format!("`{slot}` is missing: the plan left the hole `{name}`"))
                .with_label(*span, "no value yet")
                .with_note("importers leave `hole(NAME)` where the plan they read had no geometry and the scene gave none")
                .with_help(format!("replace `hole({name})` with a value for `{slot}`, or import again with a `--scene` that provides it")),
            ZeroDirection { what, span } => err("lfoc::check::zero-direction", format!("{what} is a zero-length vector, which has no direction"))
                .with_label(*span, "length 0")
                .with_help("give a non-zero vector such as `(0, 0, 1)` or an axis such as `+z`"),
            RangeOrder { lower, upper, span } => err("lfoc::check::range-order", format!("the range runs from {:.1} deg down to {:.1} deg", lower.to_degrees(), upper.to_degrees()))
                .with_label(*span, "lower bound above the upper bound")
                .with_help("write the smaller angle first: `range A to B` with A < B"),
            StateOutOfRange { what, value, lower, upper, unit, span } => err("lfoc::check::state-out-of-range", format!("{what} is {value:.4} {unit}, outside its range [{lower:.4}, {upper:.4}] {unit}"))
                .with_label(*span, format!("{value:.4} {unit}"))
                .with_help(format!("give a value between {lower:.4} and {upper:.4} {unit}")),
            ShapeNotBox { what, span } => err("lfoc::check::shape-not-box", format!("{what} must be a box"))
                .with_label(*span, "not a box")
                .with_help("articulated fixtures and obstacles are boxes: `box(X, Y, Z)`"),
            Gap { object, support, gap, span } => {
                let (what, fix) = if *gap > 0.0 { ("floats", "lower") } else { ("sinks", "raise") };
                warn("lfoc::check::support-gap", format!("`{object}` {what} {:.1} mm {} `{support}`", gap.abs() * 1000.0, if *gap > 0.0 { "above" } else { "into" }))
                    .with_label(*span, format!("bottom {:+.1} mm from the top of `{support}`", gap * 1000.0))
                    .with_note("contacts are taken from `on`, and a gap of more than 1 mm means the scene disagrees with itself")
                    .with_help(format!("{fix} `{object}` by {:.1} mm so it rests on `{support}`", gap.abs() * 1000.0))
            }
            Unsupported { object, span } => warn("lfoc::check::unsupported", format!("`{object}` rests on nothing: it is free (3d-s) and would fall"))
                .with_label(*span, "no `on` clause and no contact with a fixture")
                .with_help("say what it stands on, e.g. `on table`"),
            Interference { object, with, depth, when, span } => err("lfoc::check::interference", format!("`{object}` {when} {:.1} mm inside `{with}`", depth * 1000.0))
                .with_label(*span, format!("`{object}` and `{with}` overlap by {:.1} mm", depth * 1000.0))
                .with_note("solids cannot interpenetrate: the depth is the least translation that separates them")
                .with_help(match *when {
                    "is" => format!("move `{object}` {:.1} mm out of `{with}`, so that the two touch at most", depth * 1000.0),
                    _ => format!("move `{object}` where it fits: here it overlaps `{with}` by {:.1} mm", depth * 1000.0),
                }),
            PassesThrough { task, object, with, depth, at, lowering, span } => err("lfoc::check::interference", format!("`{task}` {} `{object}` through `{with}`: with its centre at {} it is {:.1} mm inside it", if *lowering { "lowers" } else { "takes" }, vec3(at), depth * 1000.0))
                .with_label(*span, format!("the straight path crosses `{with}`"))
                .with_note("solids cannot interpenetrate: the depth is the least translation that separates them; the path between the points of a task is a straight line")
                .with_help(if *lowering {
                    format!("bring `{object}` over a spot with nothing between it and where it lands, then place it")
                } else {
                    format!("add a via point that takes `{object}` around `{with}` (over, under or beside it)")
                }),
            SupportRemoved { object, support, span } => err("lfoc::check::support-removed", format!("this moves `{support}` from under `{object}`, which cannot follow it and would fall"))
                .with_label(*span, format!("`{object}` rests on `{support}`, and its other contacts stop it moving along"))
                .with_help(format!("take `{object}` off `{support}` first, or move `{support}` so that `{object}` can ride along")),
            OutOfScale { value, span } => err("lfoc::check::out-of-scale", format!("{value:e} is not a size any task can have (at most {:.0} m or rad)", crate::MAX_MAGNITUDE))
                .with_label(*span, "out of scale")
                .with_help("check the number and its unit (`10 cm`, not `10 m`)"),
            Geometry { object, error, span } => err("lfoc::check::degenerate-contacts", format!("the contacts of `{object}` cannot be analysed: {error}"))
                .with_label(*span, "degenerate geometry")
                .with_help("check the object's size, position and support for zero or non-finite numbers"),
            Untyped { task, span } => warn("lfoc::check::untyped-task", format!("task `{task}` has no typing rules; it is not checked"))
                .with_label(*span, "no `[task.NAME.typing]` in the library")
                .with_help("add a `typing` table to its signature (see stdlib/tasks.toml)"),
            HandNotEmpty { task, holding, span } => err("lfoc::check::hand-not-empty", format!("`{task}` needs an empty hand, but the hand still holds `{holding}`"))
                .with_label(*span, format!("the hand holds `{holding}` here"))
                .with_help(format!("`release` `{holding}` first")),
            HandEmpty { task, needs, span } => err("lfoc::check::hand-empty", format!("`{task}` needs the hand to hold {needs}, but the hand is empty"))
                .with_label(*span, "nothing is held here")
                .with_help(format!("`grasp` {needs} before `{task}`")),
            HoldsWrongKind { task, needs, holding, found, span } => err("lfoc::check::holds-wrong-kind", format!("`{task}` needs the hand to hold {needs}, but it holds `{holding}`, {found}"))
                .with_label(*span, format!("the hand holds `{holding}`"))
                .with_help(format!("release `{holding}` and grasp {needs}")),
            NotGraspable { name, found, span } => err("lfoc::check::not-graspable", format!("`{name}` is {found}; only objects and drawer or door handles can be grasped"))
                .with_label(*span, found.to_string())
                .with_help("grasp an object of the scene"),
            ApproachThroughSupport { object, approach, support, normal, span } => err("lfoc::check::approach-through-support", format!("approaching `{object}` along {} comes through `{support}`", direction(approach)))
                .with_label(*span, format!("the pre-grasp point would be inside `{support}`"))
                .with_note(format!("the contact with `{support}` has normal {}; the hand must come from the side the normal points to (approach · n ≤ 0), here approach · n = {:.3}", direction(normal), approach.dot(normal)))
                .with_help(format!("approach along {} (from the free side)", direction(&-normal))),
            Infeasible { task, object, class, displacement, support, normal, suggestion, span } => err("lfoc::check::infeasible-displacement", format!("`{task}` moves `{object}` along {}, into `{support}`", direction(displacement)))
                .with_label(*span, format!("n · d = {:.3} < 0 for the contact with `{support}`", normal.dot(displacement)))
                .with_note(format!("`{object}` is in {class}: a displacement d is feasible only when N d ≥ 0; the contact with `{support}` has normal {}", direction(normal)))
                .with_help(format!("move along {} (away from `{support}`)", direction(suggestion))),
            DoesNotDetach { task, object, class, displacement, normals, span } => err("lfoc::check::does-not-detach", format!("`{task}` along {} does not detach `{object}` from anything", direction(displacement)))
                .with_label(*span, "N d = 0: the object slides along its contacts")
                .with_note(if normals.is_empty() {
                    format!("`{object}` is in {class}: it touches nothing, so there is no contact to break; a pick-up must break at least one (N d ≠ 0)")
                } else {
                    format!("`{object}` is in {class} with contact normals {}; a pick-up must break at least one contact (N d ≠ 0)", normals.iter().map(direction).collect::<Vec<_>>().join(", "))
                })
                .with_help(match normals.first() { Some(n) => format!("pick up along {}", direction(n)), None => "pick up along a contact normal".into() }),
            NotFree { task, object, class, contacts, span } => err("lfoc::check::not-free", format!("`{task}` needs `{object}` free (3d-s), but it is still in {class}"))
                .with_label(*span, format!("`{object}` still touches {}", contacts.join(", ")))
                .with_help("pick it up first with `ptg11 up DIST;`"),
            WouldFall { object, class, contacts, span } => err("lfoc::check::would-fall", format!("releasing `{object}` here lets it fall: it is in {class} and nothing holds it up"))
                .with_label(*span, if contacts.is_empty() { "no contact under it".to_string() } else { format!("its contacts ({}) cannot resist gravity", contacts.join(", ")) })
                .with_note("release needs +z in the cone of the contact normals, so contact forces can balance the weight")
                .with_help("place it first with `ptg13 onto SURFACE;`"),
            LandsFromBelow { object, surface, height, top, normal, span } => err("lfoc::check::lands-from-below", format!("`{object}` would land on `{surface}` from its far side"))
                .with_label(*span, format!("`{object}` is at {height:.3} m along {}, the top of `{surface}` is at {top:.3} m", direction(normal)))
                .with_help(format!("bring `{object}` above `{surface}` first (more than {top:.3} m along {})", direction(normal))),
            LandsOutside { object, surface, point, distance, span } => err("lfoc::check::lands-outside", format!("`{object}` is not over `{surface}`: it would land beside it"))
                .with_label(*span, format!("centre {} is {:.1} mm outside the top of `{surface}`", vec3(point), distance * 1000.0))
                .with_help(format!("bring `{object}` over `{surface}` first with `stg12 via [...]`")),
            LandingAxis { surface, given, normal, span } => err("lfoc::check::landing-axis", format!("`{surface}`'s face normal is {}, not {}", direction(normal), direction(given)))
                .with_label(*span, format!("angle {:.1} deg from the surface normal", given.angle(normal).to_degrees()))
                .with_help(format!("write `surface {}` or leave the clause out", direction(normal))),
            NotTouching { object, surface, class, span } => err("lfoc::check::not-touching", format!("`{object}` does not touch `{surface}` (it is in {class})"))
                .with_label(*span, format!("no contact with `{surface}`"))
                .with_help(format!("place `{object}` onto `{surface}` first with `ptg13 onto {surface};`")),
            LeavesSurface { object, surface, point, off, index, span } => err("lfoc::check::leaves-surface", format!("the wipe path leaves `{surface}`: point {} is {:.1} mm off its plane", index + 1, off * 1000.0))
                .with_label(*span, format!("{} is not on `{surface}`", vec3(point)))
                .with_note(format!("a wipe keeps `{object}` in contact: every leg must lie in the maintaining subspace (N d = 0)"))
                .with_help(format!("give points at `{object}`'s current height above `{surface}`")),
            NotAlongRail { fixture, given, axis, span } => err("lfoc::check::not-along-rail", format!("`{fixture}` slides along {}, not along {}", line(axis), direction(given)))
                .with_label(*span, format!("{:.1} deg off the rails", given.angle(axis).min(given.angle(&-axis)).to_degrees()))
                .with_help(format!("slide along {} to open or {} to close", direction(axis), direction(&-axis))),
            BeyondTravel { fixture, from, to, travel, span } => err("lfoc::check::beyond-travel", format!("`{fixture}` would move from {:.1} cm to {:.1} cm, beyond its travel 0 to {:.1} cm", from * 100.0, to * 100.0, travel * 100.0))
                .with_label(*span, format!("{:.1} cm past the end", if *to > *travel { (to - travel) * 100.0 } else { -to * 100.0 }))
                .with_help(match if *to > *travel { travel - from } else { *from } {
                    room if room <= 1e-9 => format!("`{fixture}` is already {} here: it can only slide the other way, so flip the direction's sign", if *to > *travel { "fully open" } else { "shut" }),
                    room => format!("slide at most {:.1} cm this way", room * 100.0),
                }),
            WrongHinge { fixture, axis, hinge, span } => err("lfoc::check::wrong-hinge", format!("`{fixture}` turns about {}, not about {}", line(hinge), direction(axis)))
                .with_label(*span, format!("{:.1} deg off the hinge axis", axis.angle(hinge).min(axis.angle(&-hinge)).to_degrees()))
                .with_help(format!("rotate `about {}`", direction(hinge))),
            OffHinge { fixture, center, distance, span } => err("lfoc::check::off-hinge", format!("the rotation centre {} is {:.1} mm from `{fixture}`'s hinge line", vec3(center), distance * 1000.0))
                .with_label(*span, "not on the hinge")
                .with_help("give a point on the hinge line, e.g. the hinge point of the scene"),
            BeyondRange { fixture, from, to, lower, upper, span } => err("lfoc::check::beyond-range", format!("`{fixture}` would turn from {:.1} deg to {:.1} deg, outside its range {:.1} to {:.1} deg", from.to_degrees(), to.to_degrees(), lower.to_degrees(), upper.to_degrees()))
                .with_label(*span, format!("{:.1} deg past the stop", if *to > *upper { (to - upper).to_degrees() } else { (lower - to).to_degrees() }))
                .with_help(match if *to > *upper { upper - from } else { from - lower } {
                    room if room <= 1e-9 => format!("`{fixture}` is already at its {} stop: it can only turn the other way, so flip the sign of the axis", if *to > *upper { "upper" } else { "lower" }),
                    room => format!("turn by at most {:.1} deg this way", room.to_degrees()),
                }),
            NotUpright { object, upright, tilt, span } => err("lfoc::check::not-upright", format!("`{object}` must be kept upright here, but its upright axis points along {}", direction(upright)))
                .with_label(*span, format!("tilted {:.1} deg from vertical", tilt.to_degrees()))
                .with_note("keep-upright is a semantic constraint: an imaginary contact that forbids turning about horizontal axes")
                .with_help(format!("declare `{object}` standing on its upright axis (`upright +z`)")),
            HeldAtEnd { holding, span } => warn("lfoc::check::held-at-end", format!("the program ends with the hand still holding `{holding}`"))
                .with_label(*span, format!("`{holding}` grasped here and never released"))
                .with_help("end with `release;`"),
        }
    }
}
