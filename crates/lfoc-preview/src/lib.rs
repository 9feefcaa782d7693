//! Previewing is a pure function from a lowered program to one self-contained HTML page
//! (`page`), through one JSON document (`document`, `lfoc.preview/1`, docs/preview.md): the
//! robot and the scene drawn from the collision model at every trajectory point, the task list,
//! the joint plots against their limits, the clearance over time, and the compile's choices.
//!
//! # How the data is made
//!
//! Nothing here has geometry or kinematics of its own. The robot is the collision check's
//! `RobotModel` (its elements on chain frames, placed by the chain's forward kinematics), the
//! scene its `CollisionWorld`, and where everything is at an instant comes from the same
//! `Timeline` the check walks (`bodies.rs`). The clearance at every point is the check's own
//! measurement (`collision::clearance_at`): the pairs it looks at, the contacts it allows.
//! The trajectory is embedded as `lfoc.trajectory/1`, exactly as `lfoc compile` emits it.
//!
//! # The page
//!
//! `html.rs` puts the document, the page's script and style, and the vendored three.js and
//! uPlot (`vendor/`, with their licences) into one file. It loads nothing: no network, no other
//! file. The same lowering gives the same bytes.

mod bodies;
mod html;
mod model;

use lfoc_check::checked;
use lfoc_core::diag::{self, Diagnostic};
use lfoc_lower::collision::{
    self, segment_end_times, Body, CollisionError, CollisionWorld, RobotModel, Timeline,
    EXACT_RANGE,
};
use lfoc_lower::emit::{Format, SAMPLE_DT};
use lfoc_lower::pipeline::{emit_stage, Options, Output};
use lfoc_lower::plan::{HandPlan, JointPath};
use lfoc_lower::trajectory::Trajectory;
use lfoc_robot::target::Target;
use lfoc_syntax::ast;
use lfoc_syntax::library::Library;

pub use model::FORMAT;

/// What the preview is made from: the program as written and checked, and its lowering on one
/// target, as `lfoc compile` produced it.
#[derive(Clone, Copy, Debug)]
pub struct Lowered<'a> {
    /// The file name to show.
    pub file: &'a str,
    pub source: &'a str,
    /// The parsed program (for its comments).
    pub ast: &'a ast::Program,
    pub program: &'a checked::Program,
    pub target: &'a Target,
    /// The plan the robot executes (the chosen grasp rolls applied).
    pub plan: &'a HandPlan,
    pub path: &'a JointPath,
    /// The timed trajectory of every joint (arm, then fingers).
    pub trajectory: &'a Trajectory,
    /// The `lfoc.trajectory/1` document of the same lowering.
    pub trajectory_json: &'a str,
}

/// The `lfoc.preview/1` document (compact JSON, no final newline).
pub fn document(lowered: &Lowered) -> Result<String, Vec<Diagnostic>> {
    let collision_error = |e: CollisionError| e.to_diagnostics();
    let robot = RobotModel::new(lowered.target).map_err(|e| collision_error(e.into()))?;
    let world = CollisionWorld::new(&lowered.program.scene)
        .map_err(|e| collision_error(CollisionError::Scene(e)))?;
    let waypoint_segments: Vec<usize> = lowered.path.points.iter().map(|p| p.segment).collect();
    let ends = segment_end_times(
        lowered.plan.segments.len(),
        &waypoint_segments,
        lowered.trajectory.waypoint_times(),
    );
    let timeline = Timeline::from_plan(lowered.program, lowered.plan, &ends, &world)
        .map_err(|e| vec![Diagnostic::error("lfoc::preview::timeline", e.to_string())])?;
    let knots = lowered.trajectory.knots(SAMPLE_DT);
    let drawing = bodies::drawing(&robot, &world, &timeline, &knots);
    let times: Vec<f64> = knots.iter().map(|k| k.time).collect();
    // The whole trajectory, as the check measures it: the fingers' shapes follow the hand joints.
    let samples = collision::clearance_at(&world, &robot, lowered.trajectory, &timeline, &times)
        .map_err(collision_error)?;
    let (tracks, bodies) = model::drawing_out(&drawing);
    let target = lowered.target;
    let parts = model::Parts {
        file: lowered.file.to_string(),
        target: target.name.clone(),
        tasks: tasks(lowered),
        joints: target
            .chain
            .joints
            .iter()
            .zip(
                target
                    .velocity_limits()
                    .iter()
                    .zip(target.acceleration_limits()),
            )
            .map(|(j, (&v, &a))| model::JointOut::new(j, v, a))
            .collect(),
        tracks,
        bodies,
        clearance: model::clearance_out(&samples, EXACT_RANGE),
        held: timeline
            .intervals
            .iter()
            .map(|iv| {
                let held = iv.held.as_ref()?;
                let body = world.body(&Body::of_grasped(held.what))?;
                Some(body.named.to_string())
            })
            .collect(),
    };
    Ok(model::document(&parts, lowered.trajectory_json))
}

/// The preview page of a compile's `output` of `source` (read from `file`) on `target`, as
/// `lfoc_lower::compile` returned it with `options`: the program is parsed and checked again
/// (pure and cheap) for its scene, states and comments, with the same scene estimates, and the
/// trajectory is emitted again as `lfoc.trajectory/1` whatever form the compile printed.
pub fn page_of(
    file: &str,
    source: &str,
    target: &Target,
    output: &Output,
    options: &Options,
) -> Result<String, Vec<Diagnostic>> {
    let (Some(path), Some(trajectory), Some(clearance)) =
        (&output.path, &output.trajectory, &output.clearance)
    else {
        return Err(vec![Diagnostic::error(
            "lfoc::preview::no-trajectory",
            "a preview shows a trajectory: it cannot be made with --emit hand-plan",
        )]);
    };
    let library = Library::standard();
    let (mut ast, diagnostics) = lfoc_syntax::parse(source, &library);
    if diag::has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    if let Some(scene) = &options.scene {
        scene.apply(&mut ast).map_err(|d| vec![d])?;
    }
    let checked = lfoc_check::check(source, &ast, &library, lfoc_check::Options::default());
    let Some(program) = checked.program else {
        return Err(checked.diagnostics);
    };
    let json = Options {
        format: Format::Json,
        ..Options::default()
    };
    let trajectory_json = emit_stage(
        target,
        &output.plan,
        path,
        trajectory,
        output.deviation,
        clearance,
        &json,
    );
    page(&Lowered {
        file,
        source,
        ast: &ast,
        program: &program,
        target,
        plan: &output.plan,
        path,
        trajectory,
        trajectory_json: &trajectory_json,
    })
}

/// The preview page: one HTML file that needs nothing else.
pub fn page(lowered: &Lowered) -> Result<String, Vec<Diagnostic>> {
    let doc = document(lowered)?;
    let title = format!("{} on {} — lfoc preview", lowered.file, lowered.target.name);
    Ok(html::page(&title, &doc))
}

/// The program's tasks with their text, comments and time on the trajectory.
fn tasks(lowered: &Lowered) -> Vec<model::TaskOut> {
    let times = lowered.trajectory.waypoint_times();
    let source = lowered.source;
    lowered
        .program
        .tasks
        .iter()
        .map(|task| {
            let span = task.origin.span;
            let (mut start, mut end) = (f64::INFINITY, f64::NEG_INFINITY);
            for (seg, js) in lowered.plan.segments.iter().zip(&lowered.path.segments) {
                if seg.origin.index == task.origin.index {
                    start = start.min(times[js.first]);
                    end = end.max(times[js.last]);
                }
            }
            let text = source
                .get(span.start..span.end)
                .unwrap_or("")
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ");
            model::TaskOut {
                index: task.origin.index,
                keyword: task.spelling.clone(),
                kind: task.kind.clone(),
                line: task.origin.line,
                text,
                comment: comment_of(lowered, span),
                start_time: lfoc_lower::emit::round(if start.is_finite() { start } else { 0.0 }, 9),
                end_time: lfoc_lower::emit::round(if end.is_finite() { end } else { 0.0 }, 9),
            }
        })
        .collect()
}

/// The comments of a task: the unbroken run of own-line comments on the lines right above its
/// first line, then a comment at the end of its last line.
fn comment_of(lowered: &Lowered, span: lfoc_core::span::Span) -> String {
    let line = |offset: usize| lfoc_core::span::line_col(lowered.source, offset).0;
    let (first, last) = (line(span.start), line(span.end));
    let comments = &lowered.ast.comments;
    let mut above: Vec<&str> = Vec::new();
    let mut want = first;
    for c in comments.iter().rev().filter(|c| c.own_line) {
        let at = line(c.span.start);
        if at >= first {
            continue;
        }
        if at + 1 != want {
            break;
        }
        above.push(c.text.trim());
        want = at;
    }
    above.reverse();
    let trailing = comments
        .iter()
        .find(|c| !c.own_line && line(c.span.start) == last && c.span.start >= span.end);
    above.extend(trailing.map(|c| c.text.trim()));
    above.join(" ")
}
