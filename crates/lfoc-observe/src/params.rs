//! Skill parameters per task (lfo_theory.md §2.3), from the track and the segment bounds.
//!
//! - **Positions.** The hand rests during a stop; its position there is the mean of the raw
//!   (unsmoothed) HAND joint over the stop's middle half, which averages the jitter away and
//!   keeps clear of the motions on either side. `start`/`end` are the positions at the stops
//!   that bound the segment.
//! - **Directions.** approach (grasp), detach (ptg11, ptg3), attach (ptg13) and depart (release)
//!   are `end − start`, normalised (ITES leaves them unnormalised; the language wants a
//!   direction and a separate distance).
//! - **Via points** (bring). The raw hand path of the motion is simplified with
//!   Ramer–Douglas–Peucker at [`VIA_TOLERANCE`] (1.5 cm: several times the jitter left after a
//!   light smoothing, well under a detour worth keeping, such as going up and around a shelf
//!   board). Each interior vertex RDP keeps is a sample near a corner; at 30 fps and a brisk
//!   0.4 m/s the samples are 1.3 cm apart, so the corners are then refined together by a
//!   least-squares polyline fit to every sample, with both ends held at the stop positions
//!   (`fit_polyline`). The via list is
//!   the refined corners followed by the end position.
//! - **Held object.** At a grasp the hand-to-object offset is fixed: the object's scene
//!   position (its centre) minus the hand position at the grasp's end. It is carried unchanged
//!   through every task until the release (the grasp is rigid), and the writer adds it to the
//!   via points, which the language reads as positions of the held object's centre.
//! - **Slide distance** (ptg3) is the chord, clamped to the drawer's `travel` when it overshoots
//!   by at most [`TRAVEL_TOLERANCE`] (`within_travel`).
//! - **Rotation** (ptg5). A circle is fitted (Kåsa's algebraic least squares) to the XY
//!   projection of the path; the axis is vertical through its centre at the path's median
//!   height, its sense the sense of the turn (right-hand rule), the angle the turn swept.
//! - **Labanotation** of upper arm and forearm at both stops, from the mean skeleton of each
//!   stop's middle half (`laban.rs`).
//! - **Laterality** is decided at the first grasp: the hand nearer to the grasped object's grasp
//!   point when the grasp ends (lfo_theory.md §2.3).

use lfoc_check::checked::Laterality;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Matrix3, Unit, Vec3};

use super::recognise::Recognised;
use super::recording::{joint, JOINT_COUNT};
use super::scene::{ItemKind, SceneIndex};
use super::segment::Stop;
use super::track::Track;
use super::{ObservedRotation, ObservedTask, TaskKind, TimeRange};

pub const VIA_TOLERANCE: f64 = 0.015;

/// What parameter extraction produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Extracted {
    pub tasks: Vec<ObservedTask>,
    pub warnings: Vec<Diagnostic>,
}

/// Mean of every joint over the middle half of a stop.
pub fn stop_skeleton(track: &Track, stop: Stop) -> [Vec3; JOINT_COUNT] {
    let (a, b) = stop.core();
    let mut sum = [Vec3::zeros(); JOINT_COUNT];
    for s in a..=b {
        for (acc, j) in sum.iter_mut().zip(track.world_joints[s].iter()) {
            *acc += j;
        }
    }
    let n = (b - a + 1) as f64;
    sum.map(|v| v / n)
}

pub fn hand_joint(side: Laterality) -> usize {
    match side {
        Laterality::Left => joint::HAND_LEFT,
        Laterality::Right => joint::HAND_RIGHT,
    }
}

/// The hand that moves more relative to the pelvis over the whole track.
pub fn most_active_hand(track: &Track) -> Laterality {
    let travel = |hand: usize| -> f64 {
        track
            .world_joints
            .windows(2)
            .map(|w| {
                ((w[1][hand] - w[1][joint::PELVIS]) - (w[0][hand] - w[0][joint::PELVIS])).norm()
            })
            .sum()
    };
    if travel(joint::HAND_LEFT) > travel(joint::HAND_RIGHT) {
        Laterality::Left
    } else {
        Laterality::Right
    }
}

/// The object a grasp acts on: the first graspable scene item its utterance names, else the
/// graspable item nearest to either hand at the end of the grasp (with a warning).
fn grasp_object(
    track: &Track,
    r: &Recognised,
    scene: &SceneIndex,
) -> Result<(String, Option<Diagnostic>), Diagnostic> {
    if let Some(name) = r
        .mentioned
        .iter()
        .find(|n| scene.item(n).is_some_and(|i| i.graspable()))
    {
        return Ok((name.clone(), None));
    }
    let skeleton = stop_skeleton(track, r.segment.to);
    let hands = [skeleton[joint::HAND_LEFT], skeleton[joint::HAND_RIGHT]];
    scene
        .items
        .iter()
        .filter(|i| i.graspable())
        .filter_map(|i| {
            let p = i.grasp_point()?;
            let d = hands
                .iter()
                .map(|h| (h - p).norm())
                .fold(f64::INFINITY, f64::min);
            Some((d, i.name.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .filter(|(d, _)| *d < 0.3)
        .map(|(d, name)| {
            let w = super::error::warning_nearest_object(&name, d, r.segment.motion);
            (name, Some(w))
        })
        .ok_or_else(|| super::error::no_object("grasp", &r.text, r.segment.motion, &scene.names()))
}

/// The laterality: the hand nearer to the first grasp's object at the end of that grasp.
/// `None` when there is no grasp (the caller keeps the most active hand).
pub fn laterality(
    track: &Track,
    recognised: &[Recognised],
    scene: &SceneIndex,
) -> Option<Laterality> {
    let first = recognised.iter().find(|r| r.kind == TaskKind::Grasp)?;
    let (name, _) = grasp_object(track, first, scene).ok()?;
    let target = scene.item(&name)?.grasp_point()?;
    let skeleton = stop_skeleton(track, first.segment.to);
    let left = (skeleton[joint::HAND_LEFT] - target).norm();
    let right = (skeleton[joint::HAND_RIGHT] - target).norm();
    Some(if left < right {
        Laterality::Left
    } else {
        Laterality::Right
    })
}

pub fn extract(
    track: &Track,
    recognised: &[Recognised],
    scene: &SceneIndex,
    side: Laterality,
) -> Result<Extracted, Vec<Diagnostic>> {
    let hand = hand_joint(side);
    let mut tasks = Vec::new();
    let mut warnings = Vec::new();
    let mut problems = Vec::new();
    let mut held: Option<String> = None;
    let mut held_offset: Option<Vec3> = None;
    for r in recognised {
        let time = r.segment.motion;
        let object = if r.kind == TaskKind::Grasp {
            match grasp_object(track, r, scene) {
                Ok((name, warning)) => {
                    warnings.extend(warning);
                    held = Some(name.clone());
                    Some(name)
                }
                Err(d) => {
                    problems.push(d);
                    continue;
                }
            }
        } else if held.is_none() {
            problems.push(super::error::nothing_held(r.kind.keyword(), &r.text, time));
            continue;
        } else {
            held.clone()
        };
        let from = stop_skeleton(track, r.segment.from);
        let to = stop_skeleton(track, r.segment.to);
        let (start, end) = (from[hand], to[hand]);
        if r.kind == TaskKind::Grasp {
            held_offset = object
                .as_deref()
                .and_then(|n| scene.item(n)?.position)
                .map(|p| p - end);
        }
        let chord = end - start;
        let mut distance = chord.norm();
        if r.kind == TaskKind::Slide {
            distance = within_travel(
                distance,
                object.as_deref().and_then(|n| scene.item(n)?.travel),
            );
        }
        let direction = Unit::try_new(chord, 1e-9).unwrap_or(Vec3::z_axis());
        let (Some(start_laban), Some(end_laban)) = (
            super::laban::of_arm(&from, side),
            super::laban::of_arm(&to, side),
        ) else {
            problems.push(degenerate_torso(time));
            continue;
        };
        let path: Vec<Vec3> = std::iter::once(start)
            .chain((r.segment.from.last..=r.segment.to.first).map(|s| track.joint(s, hand)))
            .chain(std::iter::once(end))
            .collect();
        let via = if r.kind == TaskKind::Bring {
            via_points(&path, VIA_TOLERANCE)
        } else {
            Vec::new()
        };
        let rotation = if r.kind == TaskKind::Rotate {
            match fit_rotation(&path) {
                Some(rot) => Some(rot),
                None => {
                    problems.push(straight_rotation(time));
                    continue;
                }
            }
        } else {
            None
        };
        let surface = if r.kind == TaskKind::Place {
            Some(landing(r, scene, object.as_deref(), end))
        } else {
            None
        };
        if r.kind == TaskKind::Grasp && r.grasp_type.is_none() {
            warnings.push(super::error::warning_defaulted_grasp(
                object.as_deref().unwrap_or("?"),
                time,
            ));
        }
        let offset = held_offset;
        if r.kind == TaskKind::Release {
            held = None;
            held_offset = None;
        }
        tasks.push(ObservedTask {
            kind: r.kind,
            time,
            utterance: r.text.clone(),
            verb: r.verb.clone(),
            object,
            start,
            end,
            direction,
            distance,
            via,
            held_offset: offset,
            grasp_type: r.grasp_type,
            surface,
            rotation,
            start_laban,
            end_laban,
        });
    }
    if problems.is_empty() {
        Ok(Extracted { tasks, warnings })
    } else {
        Err(problems)
    }
}

/// How far an observed slide may overshoot the drawer's travel and still be read as the full
/// travel (m): the stop positions are known to a few millimetres, and a demonstrator who pulls a
/// drawer open pulls it to its end stop.
pub const TRAVEL_TOLERANCE: f64 = 0.015;

/// A slide's distance, clamped to the fixture's `travel` when it overshoots by at most
/// [`TRAVEL_TOLERANCE`]. A larger overshoot is kept as observed, so the checker reports it
/// (`beyond-travel`): the recording and the scene disagree, and the user must decide which.
pub fn within_travel(distance: f64, travel: Option<f64>) -> f64 {
    match travel {
        Some(t) if distance > t && distance - t <= TRAVEL_TOLERANCE => t,
        _ => distance,
    }
}

fn degenerate_torso(time: TimeRange) -> Diagnostic {
    super::error::bad_value(
        "lfoc::observe::torso",
        format!(
            "the demonstrator's shoulders and spine are degenerate (coincident or in a line) at a \
             stop of the motion at t = {:.2}–{:.2} s, so the arm's Labanotation is undefined",
            time.start, time.end
        ),
        "check the recording: the body tracker lost the torso here".into(),
    )
}

fn straight_rotation(time: TimeRange) -> Diagnostic {
    super::error::bad_value(
        "lfoc::observe::rotation",
        format!(
            "the rotation at t = {:.2}–{:.2} s follows no circle: the hand path is straight",
            time.start, time.end
        ),
        "a rotate task turns the hand about a hinge; use `open` for a straight slide".into(),
    )
}

/// The landing place of a place task: the first mentioned scene name other than the held
/// object, else the object or fixture whose position is nearest below the hand horizontally,
/// else the first surface.
fn landing(r: &Recognised, scene: &SceneIndex, held: Option<&str>, end: Vec3) -> String {
    if let Some(name) = r.mentioned.iter().find(|n| Some(n.as_str()) != held) {
        return name.clone();
    }
    scene
        .items
        .iter()
        .filter(|i| Some(i.name.as_str()) != held)
        .filter(|i| matches!(i.kind, ItemKind::Object | ItemKind::Fixture))
        .filter_map(|i| {
            let p = i.position?;
            (p.z < end.z).then(|| ((p - end).xy().norm(), i.name.clone()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, n)| n)
        .or_else(|| {
            scene
                .items
                .iter()
                .find(|i| i.kind == ItemKind::Surface)
                .map(|i| i.name.clone())
        })
        .unwrap_or_default()
}

/// Indices of the points Ramer–Douglas–Peucker keeps at tolerance `epsilon` (m).
pub fn rdp(points: &[Vec3], epsilon: f64) -> Vec<usize> {
    if points.len() < 3 {
        return (0..points.len()).collect();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b]);
        let far = (a + 1..b)
            .map(|i| (i, distance_to_segment(points[i], pa, pb)))
            .fold((a, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        if far.1 > epsilon {
            keep[far.0] = true;
            stack.push((a, far.0));
            stack.push((far.0, b));
        }
    }
    (0..points.len()).filter(|&i| keep[i]).collect()
}

fn distance_to_segment(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 < 1e-18 {
        0.0
    } else {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    };
    (p - (a + ab * t)).norm()
}

/// Via points of a bring path: the corners RDP finds, refined by a polyline fit, then the
/// last point. RDP runs on the path lightly smoothed (σ = [`VIA_SMOOTHING`] samples), so single
/// jittery samples do not become corners.
pub fn via_points(path: &[Vec3], epsilon: f64) -> Vec<Vec3> {
    let smoothed = super::segment::smooth(path, VIA_SMOOTHING);
    let keep = rdp(&smoothed, epsilon);
    let last = path.len() - 1;
    let corners: Vec<Vec3> = keep[1..keep.len() - 1]
        .iter()
        .map(|&i| smoothed[i])
        .collect();
    let mut via = fit_polyline(path, path[0], corners, path[last]);
    via.push(path[last]);
    via
}

/// σ of the smoothing before RDP, in samples (0.05 s at 30 fps).
pub const VIA_SMOOTHING: f64 = 1.5;

/// Least-squares corners of a polyline from `start` through `corners` to `end` (both ends
/// fixed: they are stop positions, known far better than any moving sample). Alternates two
/// steps: project every sample onto its nearest piece, which gives it a fixed parameter `t`
/// between the piece's corners `a` and `b`; then choose all corners at once to minimise
/// `Σ |p − ((1 − t) a + t b)|²`, a linear least-squares problem (the same small matrix for the
/// x, y and z columns). Every sample contributes, so a corner is placed much better than by
/// its nearest sample, and a shallow corner much better than by intersecting two lines.
fn fit_polyline(path: &[Vec3], start: Vec3, mut corners: Vec<Vec3>, end: Vec3) -> Vec<Vec3> {
    let k = corners.len();
    if k == 0 {
        return corners;
    }
    for _ in 0..POLYLINE_ITERATIONS {
        let mut vertices = Vec::with_capacity(k + 2);
        vertices.push(start);
        vertices.extend(corners.iter().copied());
        vertices.push(end);
        let mut m = nalgebra::DMatrix::<f64>::zeros(k, k);
        let mut rhs = nalgebra::DMatrix::<f64>::zeros(k, 3);
        for p in path {
            let (piece, t) = nearest_piece(&vertices, *p);
            // Vertex indices piece and piece + 1; free corners are 1..=k (matrix index − 1).
            let coeffs = [(piece, 1.0 - t), (piece + 1, t)];
            let mut target = *p;
            for &(v, c) in &coeffs {
                if v == 0 || v == k + 1 {
                    target -= vertices[v] * c;
                }
            }
            for &(v, c) in &coeffs {
                if v == 0 || v == k + 1 {
                    continue;
                }
                for &(w, d) in &coeffs {
                    if w != 0 && w != k + 1 {
                        m[(v - 1, w - 1)] += c * d;
                    }
                }
                for axis in 0..3 {
                    rhs[(v - 1, axis)] += c * target[axis];
                }
            }
        }
        // A corner no sample projects onto keeps its place (a tiny ridge keeps M regular).
        for i in 0..k {
            m[(i, i)] += 1e-9;
            for axis in 0..3 {
                rhs[(i, axis)] += 1e-9 * corners[i][axis];
            }
        }
        let Some(solution) = m.lu().solve(&rhs) else {
            break;
        };
        let mut moved: f64 = 0.0;
        for (i, c) in corners.iter_mut().enumerate() {
            let new = Vec3::new(solution[(i, 0)], solution[(i, 1)], solution[(i, 2)]);
            moved = moved.max((new - *c).norm());
            *c = new;
        }
        if moved < 1e-5 {
            break;
        }
    }
    corners
}

const POLYLINE_ITERATIONS: usize = 50;

/// The piece of a polyline nearest to `p`, and the parameter of `p`'s projection on it.
fn nearest_piece(vertices: &[Vec3], p: Vec3) -> (usize, f64) {
    let mut best = (0, 0.0, f64::INFINITY);
    for (i, w) in vertices.windows(2).enumerate() {
        let ab = w[1] - w[0];
        let len2 = ab.norm_squared();
        let t = if len2 < 1e-18 {
            0.0
        } else {
            ((p - w[0]).dot(&ab) / len2).clamp(0.0, 1.0)
        };
        let d = (p - (w[0] + ab * t)).norm_squared();
        if d < best.2 {
            best = (i, t, d);
        }
    }
    (best.0, best.1)
}

/// Kåsa circle fit of the XY projection; `None` for a straight or too short path.
pub fn fit_rotation(path: &[Vec3]) -> Option<ObservedRotation> {
    if path.len() < 5 {
        return None;
    }
    // Minimise Σ (x² + y² + D x + E y + F)² over (D, E, F).
    let mut ata = Matrix3::zeros();
    let mut atb = Vec3::zeros();
    for p in path {
        let row = Vec3::new(p.x, p.y, 1.0);
        ata += row * row.transpose();
        atb -= row * (p.x * p.x + p.y * p.y);
    }
    let sol = ata.lu().solve(&atb)?;
    let (cx, cy) = (-sol.x / 2.0, -sol.y / 2.0);
    let r2 = cx * cx + cy * cy - sol.z;
    if !(r2.is_finite() && r2 > 0.0) {
        return None;
    }
    let radius = r2.sqrt();
    let span = path
        .iter()
        .map(|p| (p.xy() - path[0].xy()).norm())
        .fold(0.0, f64::max);
    if radius > 20.0 * span.max(1e-6) {
        return None;
    }
    let mut swept = 0.0;
    for w in path.windows(2) {
        let a = (w[0].y - cy).atan2(w[0].x - cx);
        let b = (w[1].y - cy).atan2(w[1].x - cx);
        let mut d = b - a;
        if d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        } else if d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        swept += d;
    }
    let mut zs: Vec<f64> = path.iter().map(|p| p.z).collect();
    zs.sort_by(f64::total_cmp);
    let axis = if swept >= 0.0 {
        Vec3::z_axis()
    } else {
        -Vec3::z_axis()
    };
    Some(ObservedRotation {
        axis,
        center: Vec3::new(cx, cy, zs[zs.len() / 2]),
        radius,
        angle: swept.abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rdp_keeps_a_detour_corner_and_refines_it() {
        // Up 20 cm, then across 15 cm, sampled every 5 mm with a 2 mm zig-zag.
        let mut path = Vec::new();
        for i in 0..=40 {
            let z = 0.005 * i as f64;
            path.push(Vec3::new(if i % 2 == 0 { 0.002 } else { -0.002 }, 0.0, z));
        }
        for i in 1..=30 {
            let y = 0.005 * i as f64;
            path.push(Vec3::new(
                0.0,
                y,
                0.2 + if i % 2 == 0 { 0.002 } else { -0.002 },
            ));
        }
        let via = via_points(&path, VIA_TOLERANCE);
        assert_eq!(via.len(), 2);
        assert!(
            (via[0] - Vec3::new(0.0, 0.0, 0.2)).norm() < 0.003,
            "{:?}",
            via[0]
        );
        assert!((via[1] - Vec3::new(0.0, 0.15, 0.2 + 0.002)).norm() < 1e-9);
    }

    #[test]
    fn circle_fit_finds_hinge_and_angle() {
        let c = Vec3::new(0.14, 0.1, 0.1);
        let path: Vec<Vec3> = (0..=30)
            .map(|i| {
                let a = -1.5 - i as f64 / 30.0; // turning clockwise seen from above
                c + Vec3::new(0.2 * a.cos(), 0.2 * a.sin(), 0.0)
            })
            .collect();
        let rot = fit_rotation(&path).unwrap();
        assert!((rot.center - c).norm() < 1e-9);
        assert!((rot.radius - 0.2).abs() < 1e-9);
        assert!((rot.angle - 1.0).abs() < 1e-9);
        assert_eq!(rot.axis, -Vec3::z_axis());
    }
}
