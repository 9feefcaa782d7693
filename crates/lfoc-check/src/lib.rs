//! Type checking is a pure function `(&ast::Program, &Library) -> Checked`: it never fails; it
//! returns every problem it found and, when there was no error, the `checked::Program`.
//!
//! **The algorithm.** The scene becomes an abstract state ([`scene`], [`state`]): for every
//! object its contacts with the environment (point + outward normal), for every articulated
//! fixture its joint state, and what the hand holds. The checker then walks the tasks in order.
//! For each task it resolves the parameters (names to scene ids, quantities to SI units,
//! directions to unit vectors), then interprets the task's *typing*, which is data in the task
//! signature (`stdlib/tasks.toml`, `library/typing.rs`): what the hand must hold, a list of
//! requirements over the contact state (`N d ≥ 0` for a pick-up direction, "the object is
//! free", "+z is in the cone of the contact normals" for a release, …) and a list of effects
//! (detach, carry, land, slide, turn). The math of contact states is `contact/`; the rules are
//! [`rules`]. A broken rule is a diagnostic on the offending parameter and the walk goes on
//! with the effect applied as written, so one run reports every problem (STYLE.md 8).
//!
//! Accepted: the box rests on the table (3d-a); `ptg11 up` is feasible and detaches it (3d-s);
//! `ptg13 onto plate` lands it from above (3d-a); `release` is supported.
//!
//! ```text
//! grasp box passive approach -z; ptg11 up 10 cm; stg12 via [(0.05, 0.1, 0.15)];
//! ptg13 onto plate; release;
//! ```
//!
//! Rejected: `ptg11 down` pushes into the table (`n · d = −1 < 0`), and the `stg12` after a
//! failed pick-up is still accepted because the effect was applied; the `release` after
//! `stg12` would let the box fall (3d-s, no normal to hold it up).
//!
//! ```text
//! grasp box passive approach -z; ptg11 down 10 cm; stg12 via [(0, 0, 0.2)]; release;
//! ```
pub mod checked;
pub mod contact;

pub mod explain;
pub mod problem;
mod rules;
pub mod scene;
mod state;

use std::collections::BTreeMap;

use crate::checked::{GraspType, Grasped, TaskOrigin, Value};
use explain::Trace;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;
use lfoc_core::span::Span;
use lfoc_syntax::ast;
use lfoc_syntax::library::{Holds, Library, Requirement, SlotKind, TaskSignature};
use problem::Problem;
use scene::{Entity, Resolved};
use state::State;

/// What the checker found.
pub struct Checked {
    /// The checked program, when no diagnostic is an error and [`Options::diagnostics_only`]
    /// is off.
    pub program: Option<checked::Program>,
    /// Every problem, in source order.
    pub diagnostics: Vec<Diagnostic>,
    /// The state after the scene and after each task, when asked for.
    pub trace: Option<Trace>,
}

/// Options of one check.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options {
    /// Record the state trace for `--explain`.
    pub trace: bool,
    /// Keep only the diagnostics: no checked program is built, so memory does not grow with
    /// each task's parameters and world states (`lfoc check` of a long program).
    pub diagnostics_only: bool,
}

/// Check a parsed program against the library's task typing.
pub fn check(source: &str, program: &ast::Program, library: &Library, options: Options) -> Checked {
    let mut problems = Vec::new();
    let (resolved, hand) =
        scene::resolve(program.scene.as_ref(), program.hand.as_ref(), &mut problems);
    if program.scene.is_none() {
        if let Some(first) = program.tasks.first() {
            problems.push(Problem::NoScene {
                span: first.keyword.span,
            });
        }
    }
    let mut state = State::initial(&resolved);
    let mut trace = options.trace.then(|| Trace::new(&resolved));
    if let Some(t) = trace.as_mut() {
        t.record(None, &resolved, &mut state);
    }
    // Line numbers by binary search over the line starts: `span::line_col` scans from the
    // start of the text, which would make checking quadratic in the program length.
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(source.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let line_of = |offset: usize| line_starts.partition_point(|&s| s <= offset);
    let mut tasks = Vec::with_capacity(if options.diagnostics_only {
        0
    } else {
        program.tasks.len()
    });
    for (index, task) in program.tasks.iter().enumerate() {
        let Some(signature) = library.task(&task.keyword.name) else {
            continue; // the parser reported the unknown keyword
        };
        let before = (!options.diagnostics_only).then(|| state.world());
        let reported = problems.len();
        let cx = resolve_task(task, signature, &resolved, &mut problems);
        for id in 0..state.upright.len() {
            state.set_upright(checked::ObjectId(id), false);
        }
        match &signature.typing {
            None => problems.push(Problem::Untyped {
                task: signature.name.clone(),
                span: task.keyword.span,
            }),
            Some(typing) => {
                let held_ok = check_holds(typing.holds, &cx, &resolved, &state, &mut problems);
                if held_ok {
                    for req in &typing.requires {
                        rules::require(req, &cx, &resolved, &mut state, &mut problems);
                    }
                }
                // A task rejected by its requirements still moves what it holds, as the author
                // meant; where it ends up is not judged again.
                if problems.len() > reported && state.held.is_some() {
                    state.doubtful = true;
                }
                for effect in &typing.effects {
                    rules::apply(effect, &cx, &resolved, &mut state, &mut problems);
                }
            }
        }
        // After a rejected task the held object's state is the author's intent, not physics: a
        // release that then finds it unsupported would only repeat that error.
        if problems.len() > reported && state.held.is_some() {
            state.doubtful = true;
        }
        let line = line_of(task.keyword.span.start);
        if let Some(t) = trace.as_mut() {
            t.record(
                Some((index, line, task.keyword.name.clone())),
                &resolved,
                &mut state,
            );
        }
        let Some(before) = before else {
            continue;
        };
        tasks.push(checked::Task {
            kind: signature.name.clone(),
            spelling: task.keyword.name.clone(),
            target: before.held.map(|(g, _)| g).or(state.held.map(|(g, _)| g)),
            params: cx.params.into_iter().map(|(k, (v, _))| (k, v)).collect(),
            laban: cx.laban,
            start: cx.start,
            end: cx.end,
            before,
            after: state.world(),
            origin: TaskOrigin {
                index,
                span: task.span,
                line,
            },
        });
    }
    if let (Some((g, _)), Some(span)) = (state.held, state.grasp_span) {
        problems.push(Problem::HeldAtEnd {
            holding: grasped_name(&resolved, g),
            span,
        });
    }
    let mut diagnostics: Vec<Diagnostic> = problems.iter().map(Problem::to_diagnostic).collect();
    diagnostics.sort_by_key(|d| d.primary_span().map(|s| (s.start, s.end)));
    let keep = !options.diagnostics_only && !lfoc_core::diag::has_errors(&diagnostics);
    let program = keep.then(|| checked::Program {
        scene: resolved.scene.clone(),
        hand,
        tasks,
    });
    Checked {
        program,
        diagnostics,
        trace,
    }
}

/// One task's resolved parameters, for the rules.
pub(crate) struct TaskCx<'a> {
    pub name: &'a str,
    pub keyword: Span,
    pub params: BTreeMap<String, (Value, Span)>,
    pub laban: Option<checked::Laban>,
    pub start: Option<Vec3>,
    pub end: Option<Vec3>,
}

impl TaskCx<'_> {
    pub fn value(&self, slot: &str) -> Option<&Value> {
        self.params.get(slot).map(|(v, _)| v)
    }

    /// The span of a parameter, or of the keyword when the parameter is absent.
    pub fn span(&self, slot: &str) -> Span {
        self.params.get(slot).map_or(self.keyword, |(_, s)| *s)
    }
}

fn grasped_name(r: &Resolved, g: Grasped) -> String {
    match g {
        Grasped::Object(id) => r.scene.objects[id.0].name.clone(),
        Grasped::Handle(id) => r.scene.articulated[id.0].name.clone(),
    }
}

fn check_holds(
    holds: Holds,
    cx: &TaskCx<'_>,
    r: &Resolved,
    s: &State,
    out: &mut Vec<Problem>,
) -> bool {
    let task = cx.name.to_owned();
    let span = cx.keyword;
    let needs = match holds {
        Holds::Nothing => {
            if let Some((g, _)) = s.held {
                out.push(Problem::HandNotEmpty {
                    task,
                    holding: grasped_name(r, g),
                    span,
                });
            }
            return true;
        }
        Holds::Object => "an object",
        Holds::Prismatic => "a drawer handle",
        Holds::Revolute => "a door handle",
        Holds::Any => "something",
    };
    let Some((g, _)) = s.held else {
        out.push(Problem::HandEmpty { task, needs, span });
        return false;
    };
    let (fits, found) = match g {
        Grasped::Object(_) => (matches!(holds, Holds::Object | Holds::Any), "an object"),
        Grasped::Handle(id) => match r.scene.articulated[id.0].joint {
            checked::FixtureJoint::Prismatic { .. } => (
                matches!(holds, Holds::Prismatic | Holds::Any),
                "a drawer handle",
            ),
            checked::FixtureJoint::Revolute { .. } => (
                matches!(holds, Holds::Revolute | Holds::Any),
                "a door handle",
            ),
        },
    };
    if !fits {
        out.push(Problem::HoldsWrongKind {
            task,
            needs,
            holding: grasped_name(r, g),
            found,
            span,
        });
    }
    fits
}

fn resolve_task<'a>(
    task: &'a ast::Task,
    sig: &'a TaskSignature,
    r: &Resolved,
    out: &mut Vec<Problem>,
) -> TaskCx<'a> {
    let mut cx = TaskCx {
        // Messages name the task as the user wrote it (`stg12`, not its canonical `ptg12`).
        name: &task.keyword.name,
        keyword: task.keyword.span,
        params: BTreeMap::new(),
        laban: None,
        start: None,
        end: None,
    };
    let graspable = |slot: &str| {
        sig.typing.as_ref().is_some_and(|t| {
            t.requires
                .iter()
                .any(|q| matches!(q, Requirement::Graspable { param } if param == slot))
        })
    };
    for p in &task.params {
        let kind = sig
            .syntax
            .slots()
            .find(|s| s.name == p.name)
            .map(|s| &s.kind);
        let span = p.value.span();
        let value = match &p.value {
            ast::Value::Name(id) => resolve_name(id, kind, graspable(&p.name), r, out),
            ast::Value::Word(w) => Some(match w.name.as_str() {
                "passive" => Value::GraspType(GraspType::Passive),
                "active" => Value::GraspType(GraspType::Active),
                "lazy" => Value::GraspType(GraspType::Lazy),
                other => Value::Word(other.to_owned()),
            }),
            ast::Value::Direction(d) => scene::unit(d, "the direction", &mut Vec::new())
                .map(Value::Direction)
                .or_else(|| {
                    out.push(Problem::ZeroDirection {
                        what: "this direction",
                        span,
                    });
                    None
                }),
            ast::Value::Quantity(q) if out_of_scale(q.si()) => {
                out.push(Problem::OutOfScale {
                    value: q.si(),
                    span,
                });
                None
            }
            ast::Value::Position(v) if out_of_scale(v.si().amax()) => {
                out.push(Problem::OutOfScale {
                    value: v.si().amax(),
                    span,
                });
                None
            }
            ast::Value::Points(ps) if ps.points.iter().any(|v| out_of_scale(v.si().amax())) => {
                let worst = ps.points.iter().map(|v| v.si().amax()).fold(0.0, f64::max);
                out.push(Problem::OutOfScale { value: worst, span });
                None
            }
            ast::Value::Quantity(q) => Some(match q.unit {
                Some(u) if u.is_angle() => Value::Angle(q.si()),
                Some(_) => Value::Length(q.si()),
                None if matches!(kind, Some(SlotKind::Angle)) => Value::Angle(q.si()),
                None => Value::Scalar(q.si()),
            }),
            ast::Value::Position(v) => {
                match p.name.as_str() {
                    "start" => cx.start = Some(v.si()),
                    "end" => cx.end = Some(v.si()),
                    _ => {}
                }
                Some(Value::Position(v.si()))
            }
            ast::Value::Points(ps) => Some(Value::Points(
                ps.points.iter().map(ast::Vector::si).collect(),
            )),
            ast::Value::Laban(l) => {
                cx.laban = Some(checked::Laban {
                    upper_arm: l.upper.symbol,
                    forearm: l.fore.symbol,
                });
                None
            }
            ast::Value::Shape(_) => None,
            ast::Value::Hole(name) => {
                out.push(Problem::Hole {
                    name: name.name.clone(),
                    slot: p.name.clone(),
                    span,
                });
                None
            }
        };
        if let Some(v) = value {
            cx.params.insert(p.name.clone(), (v, span));
        }
    }
    cx
}

/// A task parameter beyond [`MAX_MAGNITUDE`] (m or rad) is a mistake, not a motion: no table,
/// room or joint holds it, and the numbers after it would be noise.
fn out_of_scale(v: f64) -> bool {
    !v.is_finite() || v.abs() > MAX_MAGNITUDE
}

/// The largest length (m) or angle (rad) a task parameter may have.
pub const MAX_MAGNITUDE: f64 = 1000.0;

fn resolve_name(
    id: &ast::Ident,
    kind: Option<&SlotKind>,
    graspable: bool,
    r: &Resolved,
    out: &mut Vec<Problem>,
) -> Option<Value> {
    let surface_slot = matches!(kind, Some(SlotKind::Surface));
    let expected = if surface_slot { "surface" } else { "object" };
    let Some(entity) = r.names.get(&id.name).copied() else {
        out.push(scene::unknown(&r.names, id, expected));
        return None;
    };
    let value = match (surface_slot, entity) {
        (true, Entity::Surface(s)) => Value::Surface(s),
        (true, Entity::Fixture(f)) => Value::Fixture(f),
        (_, Entity::Object(o)) => Value::Object(Grasped::Object(o)),
        (false, Entity::Articulated(a)) => Value::Object(Grasped::Handle(a)),
        (_, e) => {
            out.push(if graspable {
                Problem::NotGraspable {
                    name: id.name.clone(),
                    found: e.describe(),
                    span: id.span,
                }
            } else {
                Problem::WrongKind {
                    name: id.name.clone(),
                    span: id.span,
                    expected: if surface_slot {
                        "a surface, an object or a fixture"
                    } else {
                        "an object"
                    },
                    found: e.describe(),
                }
            });
            return None;
        }
    };
    Some(value)
}
