//! When a program does not lower, whether another approach of the grasp at fault would (issue
//! 13, item 3): "when nothing in the cone works but another approach would, the error says
//! which".
//!
//! The program fixes each grasp's approach; the search varies only the roll, raise and tilt
//! around it. When the candidate reported fails in a grasp task (its pre-grasp, approach or
//! closing: the approach is blocked), the axis approaches the program did not state are tried
//! in turn for that grasp (from above first, then the four horizontal
//! ones), each as the program's own text with that one clause changed, through the whole
//! pipeline (parse, check, lower) with a smaller candidate budget. The first that compiles is
//! named in a note on the error; when none does, the note says so, so that the user need not
//! try them by hand. A suggestion is therefore never a guess: the edited program compiled.

use lfoc_check::checked;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;
use lfoc_syntax::ast;

/// The approaches tried, in order, with their spelling in the language: from above, then
/// toward the robot's front and to either side (never from below: a resting object's support
/// is there).
const APPROACHES: [(&str, [f64; 3]); 5] = [
    ("-z", [0.0, 0.0, -1.0]),
    ("+x", [1.0, 0.0, 0.0]),
    ("-x", [-1.0, 0.0, 0.0]),
    ("+y", [0.0, 1.0, 0.0]),
    ("-y", [0.0, -1.0, 0.0]),
];

/// Candidates each alternative's search may lower (the program's own search has
/// `choose::MAX_ATTEMPTS`).
pub(super) const ALTERNATIVE_ATTEMPTS: usize = 24;

/// Diagnostic codes of failures another approach may cure: the arm cannot reach or collides.
fn curable(d: &Diagnostic) -> bool {
    d.code.starts_with("lfoc::collision::") || d.code.starts_with("lfoc::retarget::")
}

/// The grasp task that holds the first diagnostic's place (its pre-grasp, approach or closing:
/// where the stated approach is blocked), as an index into the program's tasks (`checked` and
/// `ast` list them alike); `None` when the failure lies in another task (a carry that meets the
/// robot's own body is not the approach's doing, and trying five approaches of a long program
/// there only costs time).
fn grasp_at_fault(program: &checked::Program, d: &Diagnostic) -> Option<usize> {
    let at = d.primary_span()?.start;
    let task = program.tasks.iter().position(|t| {
        t.origin.span.start <= at && at < t.origin.span.end.max(t.origin.span.start + 1)
    })?;
    (program.tasks[task].kind == "grasp").then_some(task)
}

/// `source` with the approach of task `task` (the AST's) set to `spelling`: its value replaced,
/// or the clause added at the end of the task; `None` if a span does not fall on the text.
fn with_approach(source: &str, task: &ast::Task, spelling: &str) -> Option<String> {
    let (cut, rest, clause) = match task.param("approach") {
        Some(p) => (
            p.value.span().start,
            p.value.span().end,
            spelling.to_string(),
        ),
        None => (
            task.span.end,
            task.span.end,
            format!(" approach {spelling}"),
        ),
    };
    Some(format!(
        "{}{clause}{}",
        source.get(..cut)?,
        source.get(rest..)?
    ))
}

/// The note for the error of a program that did not lower: which other approach of the grasp
/// at fault compiles (`compiles` lowers an edited source), or that none does; `None` when the
/// failure is not one an approach could cure.
pub(super) fn note(
    source: &str,
    ast: &ast::Program,
    program: &checked::Program,
    diagnostics: &[Diagnostic],
    target: &str,
    mut compiles: impl FnMut(&str) -> bool,
) -> Option<String> {
    let first = diagnostics.first().filter(|d| curable(d))?;
    let g = grasp_at_fault(program, first)?;
    let task = &program.tasks[g];
    let written = ast.tasks.get(task.origin.index)?;
    let current = match task.params.get("approach") {
        Some(checked::Value::Direction(d)) => d.into_inner(),
        _ => -Vec3::z(),
    };
    let mut tried = Vec::new();
    for (spelling, v) in APPROACHES {
        if Vec3::from(v).dot(&current) > 1.0 - 1e-6 {
            continue;
        }
        tried.push(spelling);
        if with_approach(source, written, spelling).is_some_and(|edited| compiles(&edited)) {
            return Some(format!(
                "`approach {spelling}` compiles: with it the grasp at line {} lowers on {target}",
                task.origin.line
            ));
        }
    }
    Some(format!(
        "no other approach of the grasp at line {} lowers on {target} either (tried {})",
        task.origin.line,
        tried.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::with_approach;
    use lfoc_syntax::library::Library;

    const PROGRAM: &str = "scene {\n  table = surface plane +z 0 m;\n  box = object box(4 cm, \
                           4 cm, 4 cm) at (0.1, 0, 0.02) on table;\n}\nhand right shadow_lite;\n";

    fn edited(grasp: &str, spelling: &str) -> String {
        let source = format!("{PROGRAM}{grasp}\nrelease;\n");
        let (program, _) = lfoc_syntax::parse(&source, &Library::standard());
        with_approach(&source, &program.tasks[0], spelling).expect("spans on the text")
    }

    #[test]
    fn a_written_approach_is_replaced_and_a_missing_one_added() {
        assert!(edited("grasp box passive approach +x;", "-z")
            .ends_with("grasp box passive approach -z;\nrelease;\n"));
        assert!(edited("grasp box passive;", "+y")
            .ends_with("grasp box passive approach +y;\nrelease;\n"));
    }
}
