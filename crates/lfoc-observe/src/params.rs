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
//! - **The hand** of each task is the hand that makes its motion (`hands.rs`); the program's
//!   hand is the first grasp's (lfo_theory.md §2.3). A task of the hand that holds nothing,
//!   while the other holds the object, is an error naming both.
//! - **Names** of the grasped object and of the landing place come from the words, with ties
//!   and disagreements settled by geometry (`choose.rs`).

use lfoc_check::checked::Laterality;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Unit, Vec3};

use super::recognise::Recognised;
use super::recording::JOINT_COUNT;
use super::scene::SceneIndex;
use super::segment::Stop;
use super::track::Track;
use super::{ObservedTask, TaskKind, TimeRange};

pub use super::fit::{fit_rotation, rdp, via_points, VIA_SMOOTHING};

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
    mean_skeleton(track, a, b)
}

/// Mean of every joint over the first (`early`) or the second half of a stop's middle half:
/// the arm at the end of the motion before the stop, or at the start of the motion after it.
/// The body may shift during a stop while both hands rest (a demonstrator changing hands), so
/// each task's arm is read on its own side of the stop.
pub fn half_stop_skeleton(track: &Track, stop: Stop, early: bool) -> [Vec3; JOINT_COUNT] {
    let (a, b) = stop.core();
    let mid = (a + b) / 2;
    if early {
        mean_skeleton(track, a, mid)
    } else {
        mean_skeleton(track, mid.max(a), b)
    }
}

fn mean_skeleton(track: &Track, a: usize, b: usize) -> [Vec3; JOINT_COUNT] {
    let mut sum = [Vec3::zeros(); JOINT_COUNT];
    for s in a..=b {
        for (acc, j) in sum.iter_mut().zip(track.world_joints[s].iter()) {
            *acc += j;
        }
    }
    let n = (b - a + 1) as f64;
    sum.map(|v| v / n)
}

pub use super::hands::hand_joint;

pub fn extract(
    track: &Track,
    recognised: &[Recognised],
    scene: &SceneIndex,
) -> Result<Extracted, Vec<Diagnostic>> {
    let mut tasks = Vec::new();
    let mut warnings = Vec::new();
    let mut problems = Vec::new();
    let mut held: Option<String> = None;
    let mut held_by: Option<Laterality> = None;
    let mut held_offset: Option<Vec3> = None;
    for r in recognised {
        let time = r.segment.motion;
        let side = r.segment.side;
        let hand = hand_joint(side);
        let object = if r.kind == TaskKind::Grasp {
            match super::choose::grasp_object(track, r, scene) {
                Ok((name, warning)) => {
                    warnings.extend(warning);
                    held = Some(name.clone());
                    held_by = Some(side);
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
        } else if held_by != Some(side) {
            problems.push(super::error::other_hand_holds(
                r.kind.keyword(),
                &r.text,
                time,
                super::hands::side_name(side),
                held.as_deref().unwrap_or("?"),
            ));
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
            super::laban::of_arm(&half_stop_skeleton(track, r.segment.from, false), side),
            super::laban::of_arm(&half_stop_skeleton(track, r.segment.to, true), side),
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
            let (name, warning) =
                super::choose::landing(r, scene, object.as_deref(), end, held_offset);
            warnings.extend(warning);
            Some(name)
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
            held_by = None;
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
            hand: side,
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
