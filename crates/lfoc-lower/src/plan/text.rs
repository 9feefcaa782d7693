//! Text form: `lfoc compile --emit hand-plan` and the insta snapshots.

use std::fmt::Write as _;

use lfoc_check::checked::{Grasped, Laterality};
use lfoc_core::geometry::{Pose, Vec3};

use super::{HandPlan, Motion, OrientationRule, Path, Segment};

/// Decimal places of lengths (0.1 mm) and of quaternion components and angles in the text form.
const DIGITS: usize = 4;

impl HandPlan {
    /// The deterministic text form: a header, then per segment one line describing it and one
    /// line per pose it names. Fixed precision, negative zero printed as zero, quaternions as
    /// `(x, y, z, w)` with `w ≥ 0`.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let side = match self.laterality {
            Laterality::Left => "left",
            Laterality::Right => "right",
        };
        let _ = writeln!(
            out,
            "hand-plan hand={} side={side} units=m,rad quaternion=xyzw",
            self.hand_model
        );
        let _ = writeln!(
            out,
            "initial posture={} laban={} start={}",
            self.initial_posture,
            self.initial_hint.laban.map_or("-".to_string(), |l| format!(
                "{}/{}",
                l.upper_arm.ites_label(),
                l.forearm.ites_label()
            )),
            self.initial_hint
                .start
                .map_or("-".to_string(), |p| vec_text(&p)),
        );
        let _ = writeln!(out, "  pose {}", pose_text(&self.initial_pose));
        for grasp in &self.grasps {
            let angles: Vec<String> = grasp.angles.iter().map(|a| num(*a)).collect();
            let _ = writeln!(
                out,
                "grasp task {} line {} approach=seg {} transit={} rolls=[{}] equivalent={}",
                grasp.origin.index,
                grasp.origin.line,
                grasp.first,
                grasp
                    .transit
                    .map_or("-".to_string(), |t| format!("seg {t}")),
                angles.join(", "),
                grasp.equivalent
            );
            // The raise per roll, only where a roll needs one (the plan's own point clears).
            if grasp.lifts.iter().any(|l| *l != 0.0) {
                let lifts: Vec<String> = grasp.lifts.iter().map(|l| num(*l)).collect();
                let _ = writeln!(out, "  lifts=[{}]", lifts.join(", "));
            }
            if grasp.tilts.iter().any(|l| *l != 0.0) {
                let tilts: Vec<String> = grasp.tilts.iter().map(|l| num(*l)).collect();
                let _ = writeln!(out, "  tilts=[{}]", tilts.join(", "));
            }
        }
        for (i, seg) in self.segments.iter().enumerate() {
            segment_text(&mut out, i, seg);
        }
        out
    }
}

fn segment_text(out: &mut String, i: usize, seg: &Segment) {
    let rest = match (seg.rest_at_start, seg.rest_at_end) {
        (true, true) => "both",
        (true, false) => "start",
        (false, true) => "end",
        (false, false) => "none",
    };
    let holding = seg
        .holding
        .map_or("-".to_string(), |h| grasped_text(h.what));
    let touching = seg.touching.map_or("-".to_string(), grasped_text);
    let head = format!(
        "seg {i} task {}:{} line {} step {} rest={rest} holding={holding} touching={touching}",
        seg.origin.index, seg.task_kind, seg.origin.line, seg.step
    );
    match &seg.motion {
        Motion::Cartesian(m) => {
            let (path, orient) = match &m.path {
                Path::Line => ("line".to_string(), orientation_text(m.orientation)),
                Path::Polyline { via } => (
                    format!("polyline via={}", via.len()),
                    orientation_text(m.orientation),
                ),
                Path::Arc {
                    axis,
                    centre,
                    angle,
                } => (
                    format!(
                        "arc axis={} centre={} angle={}",
                        vec_text(&axis.into_inner()),
                        vec_text(centre),
                        num(*angle)
                    ),
                    orientation_text(m.orientation),
                ),
            };
            let _ = writeln!(
                out,
                "{head} cartesian {path} orientation={orient} length={}",
                num(m.length())
            );
            let _ = writeln!(out, "  from {}", pose_text(&m.start));
            if let Path::Polyline { via } = &m.path {
                for p in via {
                    let _ = writeln!(out, "  via  p={}", vec_text(p));
                }
            }
            let _ = writeln!(out, "  to   {}", pose_text(&m.end));
        }
        Motion::Posture(p) => {
            let _ = writeln!(out, "{head} posture {} -> {}", p.from, p.to);
            let _ = writeln!(out, "  at   {}", pose_text(&p.world_from_tool));
        }
        Motion::Guarded(g) => {
            let _ = writeln!(
                out,
                "{head} guarded direction={} step={} steps={} max_steps={} max_travel={} stop={}",
                vec_text(&g.direction.into_inner()),
                num(g.step),
                g.steps.len(),
                g.max_steps,
                num(g.max_travel),
                g.stop.as_str()
            );
            let _ = writeln!(out, "  from {}", pose_text(&g.start));
            for (k, step) in g.steps.iter().enumerate() {
                let _ = writeln!(
                    out,
                    "  step {} p={}",
                    k + 1,
                    vec_text(&step.translation.vector)
                );
            }
        }
    }
    if let Some(h) = &seg.holding {
        let _ = writeln!(out, "  tool_from_object {}", pose_text(&h.tool_from_object));
    }
}

fn orientation_text(rule: OrientationRule) -> &'static str {
    match rule {
        OrientationRule::Keep => "keep",
        OrientationRule::Slerp => "slerp",
        OrientationRule::Rigid => "rigid",
    }
}

fn grasped_text(g: Grasped) -> String {
    match g {
        Grasped::Object(id) => format!("object#{}", id.0),
        Grasped::Handle(id) => format!("handle#{}", id.0),
    }
}

/// A number at fixed precision, with negative zero (and anything that rounds to it) as zero.
pub fn num(x: f64) -> String {
    let text = format!("{x:.DIGITS$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

fn vec_text(v: &Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// `p=(x, y, z) q=(x, y, z, w)`, the quaternion sign chosen so that `w ≥ 0` (and the first
/// non-zero of x, y, z positive when `w` is zero) so that equal rotations print equally.
pub fn pose_text(pose: &Pose) -> String {
    let q = pose.rotation.coords; // [x, y, z, w]
    let flip = if q.w.abs() > 1e-12 {
        q.w < 0.0
    } else {
        q.iter()
            .take(3)
            .find(|c| c.abs() > 1e-12)
            .is_some_and(|c| *c < 0.0)
    };
    let q = if flip { -q } else { q };
    format!(
        "p={} q=({}, {}, {}, {})",
        vec_text(&pose.translation.vector),
        num(q.x),
        num(q.y),
        num(q.z),
        num(q.w)
    )
}
