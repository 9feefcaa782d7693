//! Writing an [`Observation`] as a task program in the lfoc language (docs/language.md): the
//! scene block verbatim, the hand line, then one task per segment, each preceded by a comment
//! with its segment's time range and utterance. Numbers are rounded to a fixed precision
//! (positions in metres to the millimetre, distances in centimetres to a tenth, angles in
//! degrees to a tenth) before the canonical formatter prints them, so the same observation
//! always gives the same text.
//!
//! A task made by the other hand than the program's (a demonstration that uses both hands in
//! turn) carries `hand left|right`.
//!
//! A direction within [`AXIS_SNAP_DEG`] of a world axis is written as that axis (`+z`): a
//! demonstrated "straight up" is never exactly vertical, and the axis is what was meant; any
//! other direction is written as its unit vector.

use lfoc_check::checked::{GraspType, Laban, Laterality};
use lfoc_core::diag::{has_errors, Diagnostic};
use lfoc_core::geometry::{Unit, Vec3};
use lfoc_syntax as syntax;
use lfoc_syntax::library::Library;

use super::{Observation, ObservedTask, TaskKind};

pub const AXIS_SNAP_DEG: f64 = 3.0;

/// The program as the canonical formatter prints it: the text below is parsed into an
/// `ast::Program` (with the standard task library) and formatted, so what observation writes is
/// exactly what `lfoc fmt` would print and is known to parse. A parse error here is a bug in
/// this writer; it is returned, never written.
pub fn program_text(observation: &Observation) -> Result<String, Vec<Diagnostic>> {
    let raw = raw_program_text(observation);
    let library = Library::standard();
    let (program, diagnostics) = syntax::parse(&raw, &library);
    if has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    Ok(syntax::format(&program, &library))
}

/// The program text before canonical formatting.
pub fn raw_program_text(observation: &Observation) -> String {
    let mut out = String::new();
    out.push_str(observation.scene_text.trim_end());
    out.push_str("\n\n");
    let side = match observation.laterality {
        Laterality::Left => "left",
        Laterality::Right => "right",
    };
    out.push_str(&format!("hand {side} {};\n", observation.hand_model));
    for (i, task) in observation.tasks.iter().enumerate() {
        out.push('\n');
        out.push_str(&comment(task, i == 0));
        out.push_str(&task_text(task));
        if task.hand != observation.laterality {
            out.push_str(&format!(" hand {}", super::hands::side_name(task.hand)));
        }
        out.push_str(";\n");
    }
    out
}

fn comment(task: &ObservedTask, first: bool) -> String {
    let mut c = format!(
        "// t = {:.2}–{:.2} s: \"{}\"",
        task.time.start,
        task.time.end,
        task.utterance.replace('\n', " ")
    );
    if first {
        c.push_str(&format!("; arm at the start: {}", laban(&task.start_laban)));
    }
    c.push('\n');
    c
}

/// One task statement, without its `;`.
pub fn task_text(task: &ObservedTask) -> String {
    let object = task.object.as_deref().unwrap_or("");
    let mut s = String::from(task.kind.keyword());
    match task.kind {
        TaskKind::Grasp => {
            let grasp = match task.grasp_type.unwrap_or(GraspType::Passive) {
                GraspType::Passive => "passive",
                GraspType::Active => "active",
                GraspType::Lazy => "lazy",
            };
            s.push_str(&format!(
                " {object} {grasp} approach {}",
                direction(task.direction)
            ));
        }
        TaskKind::PickUp | TaskKind::Slide => {
            s.push_str(&format!(
                " {} {}",
                direction(task.direction),
                centimetres(task.distance)
            ));
        }
        TaskKind::Bring => {
            // Via points are the held object's centre: the hand path plus the offset fixed at
            // the grasp.
            let offset = task.held_offset.unwrap_or_else(Vec3::zeros);
            let points: Vec<String> = task.via.iter().map(|p| position(*p + offset)).collect();
            s.push_str(&format!(" via [{}]", points.join(", ")));
        }
        TaskKind::Place => {
            s.push_str(&format!(" onto {}", task.surface.as_deref().unwrap_or("")));
        }
        TaskKind::Release => {
            s.push_str(&format!(" depart {}", direction(task.direction)));
        }
        TaskKind::Rotate => {
            if let Some(r) = &task.rotation {
                s.push_str(&format!(
                    " about {} at {} by {:.1} deg",
                    direction(r.axis),
                    position(r.center),
                    r.angle.to_degrees()
                ));
            }
        }
    }
    s.push_str(&format!(
        " start {} end {} {}",
        position(task.start),
        position(task.end),
        laban(&task.end_laban)
    ));
    s
}

pub fn laban(l: &Laban) -> String {
    format!(
        "laban(upper: {}, fore: {})",
        l.upper_arm.text(),
        l.forearm.text()
    )
}

/// `(x, y, z)` in metres to the millimetre (never `-0.000`).
pub fn position(p: Vec3) -> String {
    format!("({}, {}, {})", fixed(p.x, 3), fixed(p.y, 3), fixed(p.z, 3))
}

fn centimetres(metres: f64) -> String {
    format!("{} cm", fixed(metres * 100.0, 1))
}

pub fn direction(d: Unit<Vec3>) -> String {
    const AXES: [(&str, [f64; 3]); 6] = [
        ("+x", [1.0, 0.0, 0.0]),
        ("-x", [-1.0, 0.0, 0.0]),
        ("+y", [0.0, 1.0, 0.0]),
        ("-y", [0.0, -1.0, 0.0]),
        ("+z", [0.0, 0.0, 1.0]),
        ("-z", [0.0, 0.0, -1.0]),
    ];
    let cos_snap = AXIS_SNAP_DEG.to_radians().cos();
    for (name, [x, y, z]) in AXES {
        if d.dot(&Vec3::new(x, y, z)) >= cos_snap {
            return name.to_owned();
        }
    }
    format!("({}, {}, {})", fixed(d.x, 3), fixed(d.y, 3), fixed(d.z, 3))
}

fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_fixed_precision() {
        assert_eq!(
            position(Vec3::new(-0.0001, 0.1234, 1.0)),
            "(0.000, 0.123, 1.000)"
        );
        assert_eq!(
            direction(Unit::new_normalize(Vec3::new(0.01, 0.0, 1.0))),
            "+z"
        );
        assert_eq!(
            direction(Unit::new_normalize(Vec3::new(1.0, 0.0, 1.0))),
            "(0.707, 0.000, 0.707)"
        );
        assert_eq!(centimetres(0.1), "10.0 cm");
    }
}
