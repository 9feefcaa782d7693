//! The timeline: what the collision check must know about the task at every instant, cut into
//! intervals of the timed trajectory, one per hand-plan segment. It is plain data so that the
//! lowering stage can build it from what it already has (the plan and the instant each segment
//! ends) and tests can write one by hand.
//!
//! Allowed contacts are derived here from the task semantics, never listed by hand:
//! - while a segment holds something (`Segment::holding`), it moves with the hand (its pose is
//!   `world_from_tool · tool_from_object`) and may touch the hand;
//! - while a segment touches something without holding it (`Segment::touching`: the last part of
//!   a grasp approach, closing, opening, the release departure), the hand may touch it;
//! - a held thing may touch what it rests on at either end of its task (`Task::before` and
//!   `Task::after`, within the contact tolerance): the support it leaves in a pick, the one it
//!   lands on in a place, the surface a wipe keeps it on. In a carry (ptg12) it rests on nothing
//!   at either end, so no support contact is allowed;
//! - the hand may touch what a held thing lands on (`Task::after` of a holding segment: the
//!   board or plate of a place) and, in a release, what the released thing rests on: the
//!   hand's collision model (one box for palm and fingers) reaches below the base of an object
//!   held from the side, so setting it down on a board presses that box onto the board (the
//!   shelf demo's place on Fetch, 3 cm). Never the support an object is picked from, never in
//!   a carry: the hand arriving at or leaving a support is still checked against it.
//!
//! Robot self-contacts (adjacent links, the manifest's disabled pairs) are the robot model's
//! business (`robot.rs`), not the timeline's.

use std::collections::BTreeSet;

use lfoc_check::checked::{Grasped, Program, TaskOrigin, WorldState};
use lfoc_core::geometry::Pose;
use crate::plan::HandPlan;

use super::element::Body;
use super::scene::CollisionWorld;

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
    /// Pairs of bodies that may touch during the interval, each sorted.
    pub allowed: BTreeSet<(Body, Body)>,
}

impl Interval {
    pub fn allows(&self, a: &Body, b: &Body) -> bool {
        let key = if a <= b {
            (a.clone(), b.clone())
        } else {
            (b.clone(), a.clone())
        };
        self.allowed.contains(&key)
    }

    pub fn allow(&mut self, a: Body, b: Body) {
        self.allowed.insert(if a <= b { (a, b) } else { (b, a) });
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
                allowed: BTreeSet::new(),
            };
            if let Some(h) = seg.holding {
                let held = Body::of_grasped(h.what);
                interval.allow(held.clone(), Body::hand());
                for state in [&task.before, &task.after] {
                    for support in world.touching(&held, state) {
                        interval.allow(held.clone(), support);
                    }
                }
                for landing in world.touching(&held, &task.after) {
                    interval.allow(Body::hand(), landing);
                }
            }
            if let Some(t) = seg.touching {
                let touched = Body::of_grasped(t);
                interval.allow(touched.clone(), Body::hand());
                if seg.task_kind == "release" {
                    for support in world.touching(&touched, &task.before) {
                        interval.allow(Body::hand(), support);
                    }
                }
            }
            intervals.push(interval);
            start = end;
        }
        Ok(Timeline { intervals })
    }
}
