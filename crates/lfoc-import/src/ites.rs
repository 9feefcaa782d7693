//! ITES task models (lfo_theory.md §2.2): a filled sequence `{"version", "rawdata_path",
//! "task_models": [{"_task": "GRASP", <parameter>: {"value", "default", "coordinate_system",
//! "inheritable_entry", ...}, ...}, ..., {"_task": "END"}]}`, or one single-task template
//! (`{"_task": "PTG12", ...}`).
//!
//! Each parameter is resolved in this order: its `value`; else, when `inheritable_entry`
//! names a field, the previous task model's resolved value of that field (a start position
//! inherited from the previous end position); else its `default`. Defaults that say nothing
//! (`"UNKNOWN"`, `"NONE"`, `""`, the origin `[0,0,0]` as a position) leave the parameter
//! absent, so the scene or a hole supplies it. A value in the `camera` frame cannot be placed
//! in the world and becomes a hole.

use std::collections::BTreeMap;

use super::error::{line_col, locate, occurrences, ImportError};
use super::json::Json;
use super::plan::{Given, Kind, Plan, PlanTask, Step};
use lfoc_core::geometry::Vec3;
use lfoc_core::laban::{Azimuth, LabanDirection, Level};
use lfoc_syntax::ast::Laterality;

pub const TASKS: &[&str] = &[
    "GRASP", "PTG11", "PTG12", "STG12", "PTG13", "PTG3", "PTG5", "RELEASE", "END",
];

pub fn read(text: &str, root: &Json) -> Result<Plan, ImportError> {
    let not_format = |path: &str, key: &str, expected: &str, found: &str| {
        let offset = if key.is_empty() {
            0
        } else {
            locate(text, key, 0)
        };
        let (line, column) = line_col(text, offset);
        ImportError::NotFormat {
            format: "ites",
            offset,
            line,
            column,
            path: path.to_owned(),
            expected: expected.to_owned(),
            found: found.to_owned(),
        }
    };
    let models: Vec<(String, &Json)> = match (root.get("task_models"), root.get("_task")) {
        (Some(list), _) => match list.as_array() {
            Some(items) => items
                .iter()
                .enumerate()
                .map(|(i, m)| (format!("task_models[{i}]"), m))
                .collect(),
            None => {
                return Err(not_format(
                    "task_models",
                    "task_models",
                    "an array of task models",
                    list.kind(),
                ))
            }
        },
        (None, Some(_)) => vec![("(root)".to_owned(), root)],
        (None, None) => {
            return Err(not_format(
                "task_models",
                "",
                "an array of task models (or a single model with `_task`)",
                match root {
                    Json::Object(_) => "neither `task_models` nor `_task`",
                    other => other.kind(),
                },
            ))
        }
    };
    let mut plan = Plan::default();
    let mut previous: BTreeMap<String, Json> = BTreeMap::new();
    let mut nth: BTreeMap<String, (usize, Vec<usize>)> = BTreeMap::new();
    for (index, (path, model)) in models.into_iter().enumerate() {
        let Some(name) = model.get("_task").and_then(Json::as_str) else {
            return Err(not_format(
                &format!("{path}._task"),
                "_task",
                "a task name string",
                model.get("_task").map_or("no such key", Json::kind),
            ));
        };
        let (n, offsets) = nth
            .entry(name.to_owned())
            .or_insert_with(|| (0, occurrences(text, name)));
        let offset = offsets.get(*n).or(offsets.first()).copied().unwrap_or(0);
        *n += 1;
        let step = Step {
            index,
            path: path.clone(),
            action: name.to_owned(),
            instruction: None,
        };
        if name == "END" {
            break;
        }
        let params = Params::resolve(model, &previous);
        let task = match name {
            "GRASP" => grasp(step, &params),
            "PTG11" => lift(step, &params),
            "PTG12" | "STG12" => bring(step, &params),
            "PTG13" => place(step, &params),
            "RELEASE" => release(step, &params),
            "PTG3" => slide(step, &params),
            "PTG5" => rotate(step, &params),
            _ => {
                return Err(ImportError::UnknownAction {
                    format: "ites",
                    offset,
                    step: Box::new(step),
                    known: TASKS,
                })
            }
        };
        let mut task = task;
        task.hand = params.hand;
        if plan.hand.is_none() {
            plan.hand = params.hand;
        }
        previous = params.resolved;
        plan.tasks.push(task);
    }
    Ok(plan)
}

/// The resolved parameters of one task model.
struct Params {
    /// Field → resolved JSON value (after value / inheritance / default).
    resolved: BTreeMap<String, Json>,
    /// Fields whose resolved value is only the template's default.
    defaulted: Vec<String>,
    /// Fields in the camera frame.
    camera: Vec<String>,
    hand: Option<Laterality>,
}

impl Params {
    fn resolve(model: &Json, previous: &BTreeMap<String, Json>) -> Params {
        let mut p = Params {
            resolved: BTreeMap::new(),
            defaulted: Vec::new(),
            camera: Vec::new(),
            hand: None,
        };
        let Json::Object(map) = model else { return p };
        for (field, entry) in map {
            if field == "_task" {
                continue;
            }
            let value = entry.get("value").filter(|v| !v.is_null());
            let inherited = entry
                .get("inheritable_entry")
                .and_then(Json::as_str)
                .filter(|s| !s.is_empty())
                .and_then(|from| previous.get(from));
            let resolved = match (value, inherited, entry.get("default")) {
                (Some(v), _, _) => v.clone(),
                (None, Some(v), _) => v.clone(),
                (None, None, Some(d)) => {
                    p.defaulted.push(field.clone());
                    d.clone()
                }
                (None, None, None) => continue,
            };
            if value.is_some()
                && entry.get("coordinate_system").and_then(Json::as_str) == Some("camera")
            {
                p.camera.push(field.clone());
            }
            p.resolved.insert(field.clone(), resolved);
        }
        p.hand = match p
            .string("hand_laterality")
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("left") => Some(Laterality::Left),
            Some("right") => Some(Laterality::Right),
            _ => None,
        };
        p
    }

    /// A string that says something (not `UNKNOWN`, `NONE`, `unknown` or empty).
    fn string(&self, field: &str) -> Option<&str> {
        self.resolved
            .get(field)
            .and_then(Json::as_str)
            .filter(|s| !matches!(s.trim(), "" | "UNKNOWN" | "NONE" | "unknown"))
    }

    fn vector(&self, field: &str) -> Option<Vec3> {
        let v = self.resolved.get(field)?.as_vec3()?;
        Some(Vec3::new(v[0], v[1], v[2]))
    }

    fn is_default(&self, field: &str) -> bool {
        self.defaulted.iter().any(|f| f == field)
    }

    fn in_camera_frame(&self, field: &str) -> bool {
        self.camera.iter().any(|f| f == field)
    }

    /// A position: absent when it is only the origin default, a hole when in the camera frame.
    fn position(&self, field: &str) -> Option<Given> {
        if self.in_camera_frame(field) {
            return Some(Given::Unusable(format!(
                "`{field}` is in the camera frame (no AR marker was found)"
            )));
        }
        if self.is_default(field) {
            return None;
        }
        self.vector(field).map(Given::Position)
    }

    /// A direction: the value, or the template's default direction; a zero vector is absent.
    fn direction(&self, field: &str) -> Option<Given> {
        if self.in_camera_frame(field) {
            return Some(Given::Unusable(format!(
                "`{field}` is in the camera frame (no AR marker was found)"
            )));
        }
        self.vector(field)
            .filter(|v| v.norm() > 1e-9)
            .map(Given::Direction)
    }

    /// The length of a measured direction (ITES does not normalise `hand_last − hand_first`);
    /// a default direction says nothing about distance.
    fn measured_length(&self, field: &str) -> Option<Given> {
        if self.is_default(field) || self.in_camera_frame(field) {
            return None;
        }
        self.vector(field)
            .map(|v| v.norm())
            .filter(|d| *d > 1e-9)
            .map(Given::Length)
    }

    fn laban(&self, field: &str) -> Option<Given> {
        let Json::Object(map) = self.resolved.get(field)? else {
            return None;
        };
        let side = match self.hand {
            Some(Laterality::Left) => "left",
            _ => "right",
        };
        let upper = map.get(&format!("{side}_upper_arm"))?.as_str()?;
        let fore = map.get(&format!("{side}_forearm"))?.as_str()?;
        Some(Given::Laban {
            upper: laban_symbol(upper)?,
            fore: laban_symbol(fore)?,
        })
    }

    /// `start_position`, `end_position` and `end_laban`, which every task may carry.
    fn common(&self, mut task: PlanTask) -> PlanTask {
        if let Some(g) = self.position("start_position") {
            task.set("start", g);
        }
        if let Some(g) = self.position("end_position") {
            task.set("end", g);
        }
        if let Some(g) = self.laban("end_laban") {
            task.set("laban", g);
        }
        task
    }
}

/// `rightforward_high` → right forward high; `place_low` → place low.
pub fn laban_symbol(label: &str) -> Option<LabanDirection> {
    let (dir, level) = label.trim().rsplit_once('_')?;
    let level = match level {
        "high" => Level::High,
        "middle" | "normal" => Level::Normal,
        "low" => Level::Low,
        _ => return None,
    };
    if dir == "place" {
        return match level {
            Level::High => Some(LabanDirection::PlaceHigh),
            Level::Low => Some(LabanDirection::PlaceLow),
            Level::Normal => None,
        };
    }
    let azimuth = match dir {
        "forward" => Azimuth::Forward,
        "backward" => Azimuth::Backward,
        "left" => Azimuth::Left,
        "right" => Azimuth::Right,
        "leftforward" => Azimuth::LeftForward,
        "leftbackward" => Azimuth::LeftBackward,
        "rightforward" => Azimuth::RightForward,
        "rightbackward" => Azimuth::RightBackward,
        _ => return None,
    };
    Some(LabanDirection::Cell(azimuth, level))
}

fn grasp(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Grasp, step);
    if let Some(o) = p.string("target_object_name") {
        t.set("object", Given::Name(o.to_owned()));
    }
    let grasp_type = p.string("grasp_type").map(str::to_ascii_lowercase);
    let word = match grasp_type.as_deref() {
        Some("power") => Some("passive"),
        Some("precision") => Some("active"),
        Some("hook") => Some("lazy"),
        _ => None,
    };
    if let Some(w) = word {
        t.set("grasp_type", Given::Word(w.to_owned()));
    }
    if let Some(g) = p.direction("approach_direction") {
        t.set("approach", g);
    }
    p.common(t)
}

fn lift(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Lift, step);
    if let Some(g) = p.direction("detach_direction") {
        t.set("direction", g);
    }
    if let Some(g) = p.measured_length("detach_direction") {
        t.set("distance", g);
    }
    p.common(t)
}

fn bring(step: Step, p: &Params) -> PlanTask {
    let mut t = p.common(PlanTask::new(Kind::Bring, step));
    // The end of a bring is its via point; it is not repeated as `end`.
    match p.position("end_position") {
        Some(Given::Position(end)) => t.set("points", Given::Points(vec![end])),
        Some(other) => t.set("points", other),
        None => {}
    }
    t.given.retain(|(s, _)| s != "end");
    t
}

fn place(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Place, step);
    // The surface's normal points against the attach motion.
    if let Some(Given::Direction(d)) = p.direction("attach_direction") {
        t.set("axis", Given::Direction(-d));
    }
    p.common(t)
}

fn release(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Release, step);
    if let Some(g) = p.direction("depart_direction") {
        t.set("depart", g);
    }
    p.common(t)
}

fn slide(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Slide, step);
    if let Some(g) = p.direction("detach_direction") {
        t.set("direction", g);
    }
    let travelled = match (p.position("start_position"), p.position("end_position")) {
        (Some(Given::Position(a)), Some(Given::Position(b))) if (b - a).norm() > 1e-9 => {
            Some(Given::Length((b - a).norm()))
        }
        _ => p.measured_length("detach_direction"),
    };
    if let Some(g) = travelled {
        t.set("distance", g);
    }
    p.common(t)
}

fn rotate(step: Step, p: &Params) -> PlanTask {
    let mut t = PlanTask::new(Kind::Rotate, step);
    let axis = p.vector("rotation_axis").filter(|a| a.norm() > 1e-9);
    if let Some(a) = axis {
        t.set("axis", Given::Direction(a));
    }
    let center = p.position("rotation_center_position");
    if let Some(g) = center.clone() {
        t.set("center", g);
    }
    if let (Some(a), Some(Given::Position(c))) = (axis, center) {
        if let Some(angle) = swept_angle(p.resolved.get("hand_trajectory"), a, c) {
            t.set("angle", Given::Angle(angle));
        }
    }
    p.common(t)
}

/// The angle (radians, right-handed about `axis`) from the first to the last point of the
/// hand trajectory, seen from the rotation centre in the plane normal to the axis.
fn swept_angle(trajectory: Option<&Json>, axis: Vec3, center: Vec3) -> Option<f64> {
    let points: Vec<Vec3> = trajectory?
        .as_array()?
        .iter()
        .filter_map(Json::as_vec3)
        .map(|v| Vec3::new(v[0], v[1], v[2]))
        .collect();
    let (first, last) = (points.first()?, points.last()?);
    let k = axis.normalize();
    let flat = |p: &Vec3| {
        let r = p - center;
        r - k * k.dot(&r)
    };
    let (a, b) = (flat(first), flat(last));
    if a.norm() < 1e-9 || b.norm() < 1e-9 {
        return None;
    }
    let angle = k.dot(&a.cross(&b)).atan2(a.dot(&b));
    (angle.abs() > 1e-9).then_some(angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laban_labels_read() {
        assert_eq!(
            laban_symbol("rightforward_high"),
            Some(LabanDirection::Cell(Azimuth::RightForward, Level::High))
        );
        assert_eq!(laban_symbol("place_low"), Some(LabanDirection::PlaceLow));
        assert_eq!(laban_symbol("sideways_low"), None);
    }

    #[test]
    fn a_quarter_turn_about_z_is_ninety_degrees() {
        let traj = Json::Array(vec![
            Json::Array(vec![
                Json::Number(1.0),
                Json::Number(0.0),
                Json::Number(0.5),
            ]),
            Json::Array(vec![
                Json::Number(0.0),
                Json::Number(1.0),
                Json::Number(0.5),
            ]),
        ]);
        let a = swept_angle(Some(&traj), Vec3::z(), Vec3::zeros()).unwrap();
        assert!((a - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
