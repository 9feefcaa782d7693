//! Stop-and-go segmentation from the demonstrating hand's speed (lfo_theory.md §6.2 does the
//! same on image luminance; with a skeleton the hand's own speed is the direct signal).
//!
//! 1. **Smooth** the hand position (Kinect HAND joint, world frame) with a Gaussian of
//!    σ = [`SMOOTHING_SIGMA`] = 0.1 s, truncated at 3σ and renormalised at the ends. The Kinect's
//!    hand jitter is a few millimetres per frame; differentiated raw at 30 fps that is
//!    ≈ 0.1 m/s of speed noise, as fast as a slow reach. σ = 0.1 s cuts the noise about
//!    fourfold (to ≈ 0.02 m/s for 3 mm jitter) while blurring a 0.5 s stop by only a fifth.
//! 2. **Speed** is the central difference of the smoothed position.
//! 3. **Stops** are sustained minima: maximal runs with speed below [`STOP_SPEED`] (0.05 m/s,
//!    about two and a half times the smoothed noise, a fifth of a slow reach's mean speed)
//!    lasting at least [`MIN_STOP`] (0.3 s; the LABAN keyframe detector's minimum distance
//!    between keyframes is the same 9 frames). A run that is too short is a slowdown, not a stop.
//! 4. **Motions** between two stops must be real: peak speed at least [`GO_SPEED`] (0.08 m/s,
//!    four times the smoothed noise; a careful 4 cm lift in 0.8 s peaks at 0.09 m/s after
//!    smoothing) and hand travel at least [`MIN_TRAVEL`] (2 cm); otherwise the two stops are one stop with a
//!    fidget in the middle, and they are merged. A recording that starts (ends) in motion gets a
//!    one-sample stop at its first (last) sample.
//!
//! Each motion between two stops is one segment, one task.

use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::Vec3;

use lfoc_check::checked::Laterality;

use super::track::Track;
use super::transcript::Utterance;
use super::TimeRange;

pub const SMOOTHING_SIGMA: f64 = 0.1;
pub const STOP_SPEED: f64 = 0.05;
pub const MIN_STOP: f64 = 0.3;
pub const GO_SPEED: f64 = 0.08;
pub const MIN_TRAVEL: f64 = 0.02;

/// A run of samples (inclusive) where the hand rests.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stop {
    pub first: usize,
    pub last: usize,
}

impl Stop {
    /// The middle half of the stop: its samples least touched by the motions on either side.
    pub fn core(self) -> (usize, usize) {
        let quarter = (self.last - self.first) / 4;
        (self.first + quarter, self.last - quarter)
    }
}

/// One motion between two stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub from: Stop,
    pub to: Stop,
    /// From the end of the first stop to the start of the second (s).
    pub motion: TimeRange,
    /// When the smoothed hand speed peaks (s), and the peak (m/s).
    pub peak_time: f64,
    pub peak_speed: f64,
    /// The hand that makes the motion (the hand segmented; `hands` decides per motion).
    pub side: Laterality,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Segmentation {
    /// The joint index of the hand the speed was taken from.
    pub hand_joint: usize,
    /// Smoothed hand speed per sample (m/s).
    pub speed: Vec<f64>,
    pub stops: Vec<Stop>,
    pub segments: Vec<Segment>,
}

/// Gaussian smoothing of a series of points (σ in samples), renormalised at the ends.
pub fn smooth(points: &[Vec3], sigma: f64) -> Vec<Vec3> {
    let radius = (3.0 * sigma).ceil() as isize;
    let weights: Vec<f64> = (-radius..=radius)
        .map(|k| (-0.5 * (k as f64 / sigma).powi(2)).exp())
        .collect();
    let n = points.len() as isize;
    (0..n)
        .map(|i| {
            let mut sum = Vec3::zeros();
            let mut total = 0.0;
            for (w, k) in weights.iter().zip(-radius..=radius) {
                let j = i + k;
                if (0..n).contains(&j) {
                    sum += points[j as usize] * *w;
                    total += w;
                }
            }
            sum / total
        })
        .collect()
}

pub fn segment(track: &Track, hand_joint: usize) -> Result<Segmentation, Diagnostic> {
    let n = track.len();
    let dt = track.dt;
    let min_stop = (MIN_STOP / dt).round() as usize;
    if n < 2 * min_stop + 2 {
        return Err(super::error::too_short(n, n as f64 * dt));
    }
    let raw: Vec<Vec3> = (0..n).map(|i| track.joint(i, hand_joint)).collect();
    let smoothed = smooth(&raw, SMOOTHING_SIGMA / dt);
    let speed: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (smoothed[b] - smoothed[a]).norm() / ((b - a) as f64 * dt)
        })
        .collect();

    let mut stops = Vec::new();
    let mut run_start = None;
    for (i, &v) in speed.iter().enumerate() {
        match (v < STOP_SPEED, run_start) {
            (true, None) => run_start = Some(i),
            (false, Some(s)) => {
                if i - s >= min_stop {
                    stops.push(Stop {
                        first: s,
                        last: i - 1,
                    });
                }
                run_start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = run_start {
        if n - s >= min_stop {
            stops.push(Stop {
                first: s,
                last: n - 1,
            });
        }
    }
    if stops.first().map_or(true, |s| s.first > 0) {
        stops.insert(0, Stop { first: 0, last: 0 });
    }
    if stops.last().is_some_and(|s| s.last < n - 1) {
        stops.push(Stop {
            first: n - 1,
            last: n - 1,
        });
    }

    // Merge stops separated by a fidget rather than a motion.
    let mut merged: Vec<Stop> = vec![stops[0]];
    for &stop in &stops[1..] {
        let prev = *merged.last().expect("merged starts non-empty");
        let between = &speed[prev.last..=stop.first];
        let peak = between.iter().copied().fold(0.0, f64::max);
        let travel = (smoothed[stop.first] - smoothed[prev.last]).norm();
        let path: f64 = (prev.last..stop.first)
            .map(|i| (smoothed[i + 1] - smoothed[i]).norm())
            .sum();
        if peak < GO_SPEED || (travel < MIN_TRAVEL && path < MIN_TRAVEL) {
            merged.last_mut().expect("non-empty").last = stop.last;
        } else {
            merged.push(stop);
        }
    }
    let segments: Vec<Segment> =
        merged
            .windows(2)
            .map(|w| {
                let (from, to) = (w[0], w[1]);
                let (peak_index, peak_speed) = (from.last..=to.first).map(|i| (i, speed[i])).fold(
                    (from.last, 0.0),
                    |best, x| if x.1 > best.1 { x } else { best },
                );
                Segment {
                    from,
                    to,
                    motion: TimeRange {
                        start: track.time(from.last),
                        end: track.time(to.first),
                    },
                    peak_time: track.time(peak_index),
                    peak_speed,
                    side: if hand_joint == super::recording::joint::HAND_LEFT {
                        Laterality::Left
                    } else {
                        Laterality::Right
                    },
                }
            })
            .collect();
    Ok(Segmentation {
        hand_joint,
        speed,
        stops: merged,
        segments,
    })
}

/// The utterances of each segment. An utterance belongs to the segment whose *speech window*
/// holds its midpoint; segment k's window runs from the speed peak of motion k−1 (the
/// recording's start for k = 0) to the speed peak of motion k. This is the LfO speech daemon's
/// cut (lfo_theory.md §6.2): words said while the hand rests, or while it slows into the stop,
/// announce the next motion. A segment may collect several utterances (their texts are joined in
/// order); a segment with none, or an utterance after the last peak, means the transcript does
/// not line up with the motion.
pub fn assign_utterances(
    segments: &[Segment],
    utterances: &[Utterance],
) -> Result<Vec<(Segment, Vec<Utterance>)>, Vec<Diagnostic>> {
    let mut out: Vec<(Segment, Vec<Utterance>)> =
        segments.iter().map(|s| (*s, Vec::new())).collect();
    let mut problems = Vec::new();
    let last_peak = segments.last().map_or(0.0, |s| s.peak_time);
    for u in utterances {
        let mid = u.time.mid();
        match out.iter_mut().find(|(s, _)| mid <= s.peak_time) {
            Some((_, list)) => list.push(u.clone()),
            None => problems.push(super::error::utterance_without_segment(
                &u.text, u.time, last_peak,
            )),
        }
    }
    for (index, (segment, list)) in out.iter().enumerate() {
        if list.is_empty() {
            problems.push(super::error::segment_without_utterance(
                index,
                segment.motion,
            ));
        }
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(problems)
    }
}
