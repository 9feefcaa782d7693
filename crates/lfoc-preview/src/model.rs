//! The serialisable mirror types of `lfoc.preview/1` (docs/preview.md) and their construction.
//! This is the only preview module that names `serde`. Numbers are rounded here, once:
//! `POSE_DIGITS` decimals for poses and shape sizes, `CLEARANCE_DIGITS` for distances, and the
//! embedded trajectory document keeps its own resolution.

use serde::Serialize;

use super::bodies::{Drawing, Placed, Shape};
use lfoc_core::geometry::Pose;
use lfoc_lower::collision::ClearanceAt;
use lfoc_lower::emit::round;
use lfoc_robot::chain::{ChainJoint, JointKind};

/// The format tag of the preview document.
pub const FORMAT: &str = "lfoc.preview/1";
/// Decimals of positions (m) and quaternion components in poses, and of shape sizes: 10 µm,
/// far below what a screen shows and a tenth of the check's contact tolerance.
pub const POSE_DIGITS: i32 = 5;
/// Decimals of clearance distances (m).
pub const CLEARANCE_DIGITS: i32 = 6;

fn rp(x: f64) -> f64 {
    round(x, POSE_DIGITS)
}

/// A pose as `[x, y, z, qx, qy, qz, qw]` with `qw ≥ 0`.
fn pose7(p: &Pose) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.coords;
    let q = if q.w < 0.0 { -q } else { q };
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(rp)
}

/// One task of the program, as the page lists it.
#[derive(Serialize)]
pub struct TaskOut {
    pub index: usize,
    /// The keyword as written (`stg12`); `kind` is the canonical task (`ptg12`).
    pub keyword: String,
    pub kind: String,
    pub line: usize,
    /// The task's source text, whitespace runs folded to one space.
    pub text: String,
    /// The comments on the lines just above the task and at the end of its last line.
    pub comment: String,
    /// When its first segment starts and its last ends on the trajectory (s).
    pub start_time: f64,
    pub end_time: f64,
}

/// One arm joint and its limits.
#[derive(Serialize)]
pub struct JointOut {
    pub name: String,
    /// `revolute`, `continuous` or `prismatic`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Position limits (rad or m); `null` for a continuous joint.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    /// The planner's velocity and acceleration limits (per s, per s²).
    pub velocity: f64,
    pub acceleration: f64,
}

impl JointOut {
    pub fn new(joint: &ChainJoint, velocity: f64, acceleration: f64) -> JointOut {
        let limited = joint.is_limited();
        JointOut {
            name: joint.name.clone(),
            kind: match joint.kind {
                JointKind::Revolute => "revolute",
                JointKind::Continuous => "continuous",
                JointKind::Prismatic => "prismatic",
            },
            lower: limited.then(|| round(joint.lower, 9)),
            upper: limited.then(|| round(joint.upper, 9)),
            velocity: round(velocity, 9),
            acceleration: round(acceleration, 9),
        }
    }
}

#[derive(Serialize)]
pub struct TrackOut {
    pub name: String,
    /// The one pose of a track that never moves …
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose: Option<[f64; 7]>,
    /// … or one pose per trajectory point, flattened: 7 numbers per point.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub poses: Option<Vec<f64>>,
}

#[derive(Serialize)]
pub struct BodyOut {
    /// The body's name (a link, `hand`, a scene name).
    pub name: String,
    /// `link`, `hand`, `surface`, `object`, `fixture` or `articulated fixture`.
    pub kind: &'static str,
    /// As the clearance report names it: `link "wrist_flex_link"`, `the hand`, `object "box"`.
    pub label: String,
    pub track: usize,
    pub shapes: Vec<ShapeOut>,
}

#[derive(Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ShapeOut {
    Box {
        size: [f64; 3],
        pose: [f64; 7],
    },
    Cylinder {
        radius: f64,
        length: f64,
        pose: [f64; 7],
    },
    Capsule {
        radius: f64,
        length: f64,
        pose: [f64; 7],
    },
    Sphere {
        radius: f64,
        pose: [f64; 7],
    },
    Superquadric {
        semi_axes: [f64; 3],
        e1: f64,
        e2: f64,
        pose: [f64; 7],
    },
}

fn shape_out(p: &Placed) -> ShapeOut {
    let pose = pose7(&p.track_from_shape);
    match p.shape {
        Shape::Box { size } => ShapeOut::Box {
            size: [size.x, size.y, size.z].map(rp),
            pose,
        },
        Shape::Cylinder { radius, length } => ShapeOut::Cylinder {
            radius: rp(radius),
            length: rp(length),
            pose,
        },
        Shape::Capsule { radius, length } => ShapeOut::Capsule {
            radius: rp(radius),
            length: rp(length),
            pose,
        },
        Shape::Sphere { radius } => ShapeOut::Sphere {
            radius: rp(radius),
            pose,
        },
        Shape::Superquadric { semi_axes, e1, e2 } => ShapeOut::Superquadric {
            semi_axes: [semi_axes.x, semi_axes.y, semi_axes.z].map(rp),
            e1: rp(e1),
            e2: rp(e2),
            pose,
        },
    }
}

/// The tracks and bodies of a drawing, a track that never moves (after rounding) as one pose.
pub fn drawing_out(d: &Drawing) -> (Vec<TrackOut>, Vec<BodyOut>) {
    let tracks = d
        .tracks
        .iter()
        .map(|t| {
            let poses: Vec<[f64; 7]> = t.poses.iter().map(pose7).collect();
            let still = poses.windows(2).all(|w| w[0] == w[1]);
            match poses.first() {
                Some(&first) if still => TrackOut {
                    name: t.name.clone(),
                    pose: Some(first),
                    poses: None,
                },
                _ => TrackOut {
                    name: t.name.clone(),
                    pose: None,
                    poses: Some(poses.concat()),
                },
            }
        })
        .collect();
    let bodies = d
        .bodies
        .iter()
        .map(|b| BodyOut {
            name: b.named.name.clone(),
            kind: b.named.kind(),
            label: b.named.to_string(),
            track: b.track,
            shapes: b.shapes.iter().map(shape_out).collect(),
        })
        .collect();
    (tracks, bodies)
}

/// The clearance at every point, against the scene and within the robot, with the pairs
/// named once.
#[derive(Serialize)]
pub struct ClearanceOut {
    /// Robot and held elements against the scene's bodies.
    pub scene: Series,
    /// Robot elements against each other, and the held body against the links.
    pub robot: Series,
    /// Every closest pair, in order of first appearance, as the clearance report names them.
    pub pairs: Vec<[String; 2]>,
    /// Distance (m) above which pairs are measured by the bound alone.
    pub exact_range: f64,
}

/// One kind of clearance, per point.
#[derive(Serialize, Default)]
pub struct Series {
    /// The smallest signed distance (m), `null` where no pair of the kind is checked.
    pub distance: Vec<Option<f64>>,
    /// False where `distance` is only the bounding-sphere lower bound.
    pub exact: Vec<bool>,
    /// The closest pair, an index into `pairs` (`null` with `distance`).
    pub pair: Vec<Option<usize>>,
}

pub fn clearance_out(samples: &[ClearanceAt], exact_range: f64) -> ClearanceOut {
    let mut pairs: Vec<[String; 2]> = Vec::new();
    let mut series = [Series::default(), Series::default()];
    for at in samples {
        for (out, sample) in series.iter_mut().zip([&at.scene, &at.robot]) {
            match sample {
                Some(s) => {
                    let names = [s.pair.0.to_string(), s.pair.1.to_string()];
                    let k = pairs.iter().position(|p| *p == names).unwrap_or_else(|| {
                        pairs.push(names);
                        pairs.len() - 1
                    });
                    out.distance.push(Some(round(s.distance, CLEARANCE_DIGITS)));
                    out.exact.push(s.exact);
                    out.pair.push(Some(k));
                }
                None => {
                    out.distance.push(None);
                    out.exact.push(false);
                    out.pair.push(None);
                }
            }
        }
    }
    let [scene, robot] = series;
    ClearanceOut {
        scene,
        robot,
        pairs,
        exact_range,
    }
}

/// Everything of the document besides the embedded trajectory.
pub struct Parts {
    pub file: String,
    pub target: String,
    pub tasks: Vec<TaskOut>,
    pub joints: Vec<JointOut>,
    pub tracks: Vec<TrackOut>,
    pub bodies: Vec<BodyOut>,
    pub clearance: ClearanceOut,
    /// Per plan segment: the label of the body the hand holds, or `None`.
    pub held: Vec<Option<String>>,
}

/// The `lfoc.preview/1` document: keys in the documented order, the `lfoc.trajectory/1`
/// document embedded as it was emitted (its own key order and rounding), compact, no newline.
pub fn document(parts: &Parts, trajectory_json: &str) -> String {
    fn json<T: Serialize>(value: &T) -> String {
        // Serialising plain structs of strings, numbers and vectors cannot fail.
        serde_json::to_string(value).unwrap_or_default()
    }
    let mut out = String::with_capacity(trajectory_json.len() * 2);
    out.push_str(&format!("{{\"format\":{}", json(&FORMAT)));
    out.push_str(&format!(",\"file\":{}", json(&parts.file)));
    out.push_str(&format!(",\"target\":{}", json(&parts.target)));
    out.push_str(",\"trajectory\":");
    out.push_str(trajectory_json.trim_end());
    out.push_str(&format!(",\"tasks\":{}", json(&parts.tasks)));
    out.push_str(&format!(",\"joints\":{}", json(&parts.joints)));
    out.push_str(&format!(",\"tracks\":{}", json(&parts.tracks)));
    out.push_str(&format!(",\"bodies\":{}", json(&parts.bodies)));
    out.push_str(&format!(",\"clearance\":{}", json(&parts.clearance)));
    out.push_str(&format!(",\"held\":{}", json(&parts.held)));
    out.push('}');
    out
}
