//! The timeline: what the collision check must know about the task at every instant, cut into
//! intervals of the timed trajectory, one per hand-plan segment. It is plain data so that the
//! lowering stage can build it from what it already has (the plan and the instant each segment
//! ends) and tests can write one by hand.
//!
//! Allowed contacts are derived here from the task semantics, never listed by hand, and each has
//! a depth it may reach ([`Allowance`]); the check measures every allowed contact and reports it:
//! - while a segment holds something (`Segment::holding`), it moves with the hand (its pose is
//!   `world_from_tool · tool_from_object`) and may touch the hand at any depth: the hand file's
//!   grasp postures close the fingers into the object, and the controller stops them at its
//!   surface under effort control ([`Allowance::GRASP`]);
//! - while a segment touches something without holding it (`Segment::touching`: the last part of
//!   a grasp approach, closing, opening, the release departure), the hand may touch it likewise;
//! - a held thing may rest on what it rests on at either end of its task (`Task::before` and
//!   `Task::after`): the support it leaves in a pick, the one it lands on in a place, the surface
//!   a wipe keeps it on, no deeper than [`REST_ALLOWANCE`]. In a carry (ptg12) it rests on
//!   nothing at either end, so no support contact is allowed.
//!
//! Nothing else is allowed: the hand is checked against every support, the one a held object
//! lands on included, and against everything it does not hold or touch. Robot self-contacts
//! (adjacent links, the manifest's disabled pairs) are the robot model's business (`robot.rs`),
//! not the timeline's.

use std::collections::BTreeMap;

use crate::plan::HandPlan;
use lfoc_check::checked::{Grasped, Program, TaskOrigin, WorldState};
use lfoc_core::geometry::Pose;

use super::element::Body;
use super::scene::CollisionWorld;

/// How deep (m) a held object may sink into what it rests on at either end of its task: the
/// resting contact the checker computed, within twice the contact tolerance.
pub const REST_ALLOWANCE: f64 = 2e-3;

/// How deep two bodies may overlap in an interval, and why the task allows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allowance {
    /// Deepest overlap (m) that is still the intended contact; `f64::INFINITY` when the depth
    /// is not bounded (the hand closing on what it grasps).
    pub depth: f64,
    /// `grasp` or `rest`, for reports.
    pub why: &'static str,
}

impl Allowance {
    /// The hand on what it grasps or touches.
    pub const GRASP: Allowance = Allowance {
        depth: f64::INFINITY,
        why: "grasp",
    };
    /// A held object on its support at either end of its task.
    pub const REST: Allowance = Allowance {
        depth: REST_ALLOWANCE,
        why: "rest",
    };
}

/// A thing the hand carries during an interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Held {
    pub what: Grasped,
    /// The held body's frame in the tool frame (for a handle: the articulated body's frame).
    pub tool_from_object: Pose,
}

/// One interval `[start, end]` of trajectory time (s) and the task semantics that hold in it.
#[derive(Clone, Debug, PartialEq)]
pub struct Interval {
    pub start: f64,
    pub end: f64,
    /// Index of the hand-plan segment, and the task it lowers.
    pub segment: usize,
    pub origin: TaskOrigin,
    /// `task_kind:step`, for reports.
    pub label: String,
    /// Where every scene object and articulated fixture is while it is not held (the task's
    /// state before it starts).
    pub state: WorldState,
    pub held: Option<Held>,
    /// Pairs of bodies that may touch during the interval (each pair sorted), and how deep.
    pub allowed: BTreeMap<(Body, Body), Allowance>,
}

impl Interval {
    /// Whether `a` and `b` may touch at all in this interval.
    pub fn allows(&self, a: &Body, b: &Body) -> bool {
        self.allowance(a, b).is_some()
    }

    /// How deep `a` and `b` may overlap in this interval, if they may touch.
    pub fn allowance(&self, a: &Body, b: &Body) -> Option<Allowance> {
        let key = if a <= b {
            (a.clone(), b.clone())
        } else {
            (b.clone(), a.clone())
        };
        self.allowed.get(&key).copied()
    }

    /// Allow `a` and `b` to touch at any depth (the hand on what it grasps).
    pub fn allow(&mut self, a: Body, b: Body) {
        self.allow_up_to(a, b, Allowance::GRASP);
    }

    /// Allow `a` and `b` to overlap up to `allowance.depth`; a pair allowed twice keeps the
    /// deeper allowance.
    pub fn allow_up_to(&mut self, a: Body, b: Body, allowance: Allowance) {
        let key = if a <= b { (a, b) } else { (b, a) };
        let entry = self.allowed.entry(key).or_insert(allowance);
        if allowance.depth > entry.depth {
            *entry = allowance;
        }
    }
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct Timeline {
    pub intervals: Vec<Interval>,
}

/// Why a timeline cannot be built from a plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TimelineError {
    #[error("the plan has {segments} segments but {times} segment end times were given")]
    Count { segments: usize, times: usize },
    #[error("segment {segment} ends at {end} s, before the previous segment's end {previous} s (or not finite)")]
    NotIncreasing {
        segment: usize,
        end: f64,
        previous: f64,
    },
    #[error("segment {segment} names task {task}, which the program does not have")]
    NoTask { segment: usize, task: usize },
}

/// The instant each segment ends, from the segment each input waypoint belongs to
/// (`waypoint_segments[k]`, non-decreasing) and the instant the trajectory passes each waypoint
/// (`Trajectory::waypoint_times`). A segment without waypoints of its own (a posture change at a
/// rest) ends where the previous one did.
pub fn segment_end_times(
    segments: usize,
    waypoint_segments: &[usize],
    waypoint_times: &[f64],
) -> Vec<f64> {
    let mut ends = vec![0.0; segments];
    let mut last = 0.0;
    for (i, end) in ends.iter_mut().enumerate() {
        if let Some(k) = waypoint_segments.iter().rposition(|&s| s == i) {
            last = waypoint_times.get(k).copied().unwrap_or(last);
        }
        *end = last;
    }
    ends
}

impl Timeline {
    /// The interval instant `t` (s) belongs to: the last that starts at or before `t` and has a
    /// positive duration (a junction belongs to the segment that starts there), or the first
    /// for an instant before every such start. `None` for an empty timeline.
    pub fn interval_at(&self, t: f64) -> Option<&Interval> {
        self.intervals
            .iter()
            .rev()
            .find(|iv| iv.start <= t && iv.end > iv.start)
            .or(self.intervals.first())
    }

    /// Build the timeline of a lowered program: `segment_ends[i]` is the instant (s) segment `i`
    /// of `plan` ends on the timed trajectory (non-decreasing; segment 0 starts at 0).
    pub fn from_plan(
        program: &Program,
        plan: &HandPlan,
        segment_ends: &[f64],
        world: &CollisionWorld,
    ) -> Result<Timeline, TimelineError> {
        if segment_ends.len() != plan.segments.len() {
            return Err(TimelineError::Count {
                segments: plan.segments.len(),
                times: segment_ends.len(),
            });
        }
        let mut intervals = Vec::with_capacity(plan.segments.len());
        let mut start = 0.0;
        for (i, (seg, &end)) in plan.segments.iter().zip(segment_ends).enumerate() {
            if !(end.is_finite() && end >= start) {
                return Err(TimelineError::NotIncreasing {
                    segment: i,
                    end,
                    previous: start,
                });
            }
            let task = program
                .tasks
                .get(seg.origin.index)
                .ok_or(TimelineError::NoTask {
                    segment: i,
                    task: seg.origin.index,
                })?;
            let mut interval = Interval {
                start,
                end,
                segment: i,
                origin: seg.origin,
                label: format!("{}:{}", seg.task_kind, seg.step),
                state: task.before.clone(),
                held: seg.holding.map(|h| Held {
                    what: h.what,
                    tool_from_object: h.tool_from_object,
                }),
                allowed: BTreeMap::new(),
            };
            if let Some(h) = seg.holding {
                let held = Body::of_grasped(h.what);
                interval.allow(held.clone(), Body::hand());
                for state in [&task.before, &task.after] {
                    for support in world.touching(&held, state) {
                        interval.allow_up_to(held.clone(), support, Allowance::REST);
                    }
                }
            }
            if let Some(t) = seg.touching {
                interval.allow(Body::of_grasped(t), Body::hand());
            }
            intervals.push(interval);
            start = end;
        }
        Ok(Timeline { intervals })
    }
}
