//! Which hand works, motion by motion.
//!
//! The path a hand travels over a whole recording says little: a hand resting in view travels
//! the tracker's jitter (a few millimetres a frame, metres over a minute) and can outrun the hand
//! that works. What tells a working hand is **task evidence**:
//!
//! - **Speed peaks above the noise floor.** Each hand's *activity* is, sample by sample, the
//!   smaller of its smoothed speed in the world and its smoothed speed relative to the pelvis: a
//!   hand resting on the table while the body leans moves relative to the pelvis but not in the
//!   world; a hand hanging at the side while the body leans moves in the world but not relative
//!   to the pelvis; only a hand that works moves in both. Its **noise floor** is the
//!   [`FLOOR_QUANTILE`] quantile (a hand rests at least that share of the time: at every stop,
//!   and the whole time if it never works). A motion of a hand counts only if the hand's world
//!   speed peaks above [`NOISE_FACTOR`] times its world-speed floor and above
//!   [`GO_SPEED`](super::segment::GO_SPEED): a resting hand's jitter, however large, is never a
//!   motion.
//! - **One hand per motion.** Each hand is segmented on its own (`segment::segment`); the
//!   motions that count from both hands are merged in time. Where motions of the two hands
//!   overlap, the task decides first: the hand that stops at an object (its **reach**, the
//!   distance from the hand at either stop of the motion to the nearest grasp point of the
//!   scene, is under [`AT_HAND`] and shorter than the other hand's by more than [`DISAGREE`])
//!   is the one that works; the other gestures, or is carried along by the body. Only when the
//!   distances do not tell (neither hand at an object, or both) does the one whose activity
//!   peak stands higher above its own activity threshold win. The stops are means over their
//!   middle (`params::half_stop_skeleton`), so a hand's reach is robust to the tracker's
//!   jitter. So a resting hand never hides the working one, a hand that waves while the other
//!   reaches for the cup does not take the grasp however fast it moves, and a demonstration
//!   that uses the left hand, then the right, gives each motion its hand.
//!
//! - **Stops between them.** A motion's stops are cut to the neighbouring motions
//!   (`clip_stops`): the hand that finished rests while the other works, and its pose is read
//!   only over the rest between the two motions.
//!
//! When no motion counts, the diagnostic names both hands with their peaks and floors.

use lfoc_check::checked::Laterality;
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;

use super::choose::{AT_HAND, DISAGREE};
use super::params::half_stop_skeleton;
use super::recording::joint;
use super::segment::{self, Segment, GO_SPEED, SMOOTHING_SIGMA};
use super::track::Track;

/// The share of samples a hand is taken to rest at least (its activity's quantile that is the
/// noise floor).
pub const FLOOR_QUANTILE: f64 = 0.25;
/// How far above its noise floor a hand's activity must peak for a motion to count.
pub const NOISE_FACTOR: f64 = 5.0;

/// The Kinect HAND joint of a side.
pub fn hand_joint(side: Laterality) -> usize {
    match side {
        Laterality::Left => joint::HAND_LEFT,
        Laterality::Right => joint::HAND_RIGHT,
    }
}

pub fn side_name(side: Laterality) -> &'static str {
    match side {
        Laterality::Left => "left",
        Laterality::Right => "right",
    }
}

/// One hand's activity signal (module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Activity {
    pub side: Laterality,
    /// min(world speed, speed relative to the pelvis), smoothed, per sample (m/s).
    pub activity: Vec<f64>,
    /// The smoothed world speed per sample (m/s).
    pub world: Vec<f64>,
    /// The noise floor (m/s) of the activity, and the threshold above it.
    pub floor: f64,
    pub threshold: f64,
    /// The same for the hand's smoothed world speed: a motion of this hand counts when its
    /// speed peaks above `world_threshold`.
    pub world_floor: f64,
    pub world_threshold: f64,
}

impl Activity {
    pub fn of(track: &Track, side: Laterality) -> Activity {
        let hand = hand_joint(side);
        let sigma = SMOOTHING_SIGMA / track.dt;
        let world: Vec<Vec3> = (0..track.len()).map(|i| track.joint(i, hand)).collect();
        let relative: Vec<Vec3> = (0..track.len())
            .map(|i| track.joint(i, hand) - track.joint(i, joint::PELVIS))
            .collect();
        let w = speeds(&segment::smooth(&world, sigma), track.dt);
        let r = speeds(&segment::smooth(&relative, sigma), track.dt);
        let activity: Vec<f64> = w.iter().zip(&r).map(|(a, b)| a.min(*b)).collect();
        let floor = quantile(&activity, FLOOR_QUANTILE);
        let world_floor = quantile(&w, FLOOR_QUANTILE);
        Activity {
            side,
            activity,
            world: w,
            floor,
            threshold: (NOISE_FACTOR * floor).max(GO_SPEED),
            world_floor,
            world_threshold: (NOISE_FACTOR * world_floor).max(GO_SPEED),
        }
    }

    /// The activity's peak over a segment's motion (m/s).
    pub fn peak(&self, s: &Segment) -> f64 {
        self.activity[s.from.last..=s.to.first]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }

    /// The peak of the hand's smoothed world speed over the recording.
    pub fn overall_peak(&self) -> f64 {
        self.world.iter().copied().fold(0.0, f64::max)
    }
}

fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted
        .get(((sorted.len() as f64 - 1.0) * q).round() as usize)
        .copied()
        .unwrap_or(0.0)
}

fn speeds(points: &[Vec3], dt: f64) -> Vec<f64> {
    let n = points.len();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            if a == b {
                0.0
            } else {
                (points[b] - points[a]).norm() / ((b - a) as f64 * dt)
            }
        })
        .collect()
}

/// How far (m) the hand of a motion comes to the nearest of `grasp_points` at the stop before
/// the motion (its end) or after it (its start); infinite without grasp points.
pub fn reach(track: &Track, s: &Segment, grasp_points: &[Vec3]) -> f64 {
    let hand = hand_joint(s.side);
    let at = [
        half_stop_skeleton(track, s.from, false)[hand],
        half_stop_skeleton(track, s.to, true)[hand],
    ];
    at.iter()
        .flat_map(|h| grasp_points.iter().map(move |p| (p - h).norm()))
        .fold(f64::INFINITY, f64::min)
}

/// Of two overlapping motions of the two hands, whether the later (`b`) is the task rather
/// than the earlier (`a`) (module doc): by reach when it tells, else by strength.
fn later_wins(a: (&Segment, f64, f64), b: (&Segment, f64, f64)) -> bool {
    let ((_, strength_a, reach_a), (_, strength_b, reach_b)) = (a, b);
    if reach_a.min(reach_b) < AT_HAND && (reach_a - reach_b).abs() > DISAGREE {
        reach_b < reach_a
    } else {
        strength_b > strength_a
    }
}

/// The motions of the demonstration, each with the hand that makes it, in time order.
/// `grasp_points` are the scene's grasp points (objects' centres, handles), for the reach.
pub fn working_segments(track: &Track, grasp_points: &[Vec3]) -> Result<Vec<Segment>, Diagnostic> {
    let sides = [Laterality::Left, Laterality::Right];
    let activity = sides.map(|s| Activity::of(track, s));
    // Each motion that counts, with its strength and its reach.
    let mut candidates: Vec<(Segment, f64, f64)> = Vec::new();
    let mut too_short = None;
    for a in &activity {
        match segment::segment(track, hand_joint(a.side)) {
            Ok(seg) => {
                for mut s in seg.segments {
                    if s.peak_speed > a.world_threshold {
                        s.side = a.side;
                        let reach = reach(track, &s, grasp_points);
                        candidates.push((s, a.peak(&s) / a.threshold, reach));
                    }
                }
            }
            Err(d) if d.code == super::error::TOO_SHORT => too_short = Some(d),
            Err(_) => {}
        }
    }
    if let Some(d) = too_short {
        return Err(d);
    }
    candidates.sort_by(|a, b| a.0.motion.start.total_cmp(&b.0.motion.start));
    // Of overlapping motions of the two hands, the one at an object, else the stronger one.
    let mut kept: Vec<(Segment, f64, f64)> = Vec::new();
    for (s, strength, reach) in candidates {
        match kept.last() {
            Some((last, last_strength, last_reach))
                if last.side != s.side && last.motion.overlap(s.motion) > 0.0 =>
            {
                if later_wins((last, *last_strength, *last_reach), (&s, strength, reach)) {
                    kept.pop();
                    kept.push((s, strength, reach));
                }
            }
            _ => kept.push((s, strength, reach)),
        }
    }
    if kept.is_empty() {
        return Err(super::error::no_motion(
            track.len() as f64 * track.dt,
            &activity
                .iter()
                .map(|a| {
                    (
                        side_name(a.side),
                        a.overall_peak(),
                        a.world_floor,
                        a.world_threshold,
                    )
                })
                .collect::<Vec<_>>(),
        ));
    }
    let mut segments: Vec<Segment> = kept.into_iter().map(|(s, _, _)| s).collect();
    clip_stops(&mut segments);
    Ok(segments)
}

/// Each hand's own segmentation bounds its motions by its own stops, and the stop of a hand
/// that has finished lasts while the other hand works (to the end of the recording, for the
/// last task of the first hand). Between two motions the stop is the time between them: each
/// segment's stops are cut to its neighbours' motions, so that a stop's pose is read while
/// the hand rests there, not while the other hand works.
fn clip_stops(segments: &mut [Segment]) {
    for i in 1..segments.len() {
        let (before, after) = segments.split_at_mut(i);
        let (a, b) = (&mut before[i - 1], &mut after[0]);
        a.to.last = a.to.last.min(b.from.last).max(a.to.first);
        b.from.first = b.from.first.max(a.to.first).min(b.from.last);
    }
}
