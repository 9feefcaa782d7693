//! The check over a timed trajectory, by conservative advancement per pair of elements.
//!
//! # Why nothing is missed between checks
//!
//! For a point `p` on a body moved by chain joints `j`, `|ṗ| ≤ Σ_j L_j |q̇_j|`, where `L_j` is
//! the lever of joint `j`: for a revolute joint the distance of `p` from the joint's axis, which
//! is at most the distance from the joint origin to the body frame's origin (bounded, whatever the
//! configuration, by the sum of the intermediate joint offsets and prismatic travel) plus the
//! point's distance from that origin (`robot.rs`); for a prismatic joint `L_j = 1`. The
//! trajectory keeps every joint within its velocity limit and acceleration limit everywhere (an
//! invariant of `trajectory::Trajectory`); within one interval of the timeline `v_j` and `a_j`
//! are the smaller of those limits and the bounds the trajectory's own polynomials give there
//! (`Trajectory::motion_bounds`, `motion::Limits`), so a joint still in the interval (the
//! fingers, outside a closing or an opening) adds nothing. Over `[t, t + Δ]` every point of an
//! element moves at most
//!
//! `D(Δ) = min( Σ L_j v_j · Δ ,  Σ L_j (|q̇_j(t)| Δ + a_j Δ²/2) )`,
//!
//! and the distance between an element and the static scene changes by at most that. Between two
//! robot elements (or a held element and a link) only the joints between their chain frames
//! change the distance, so the sums run over those joints alone, with the levers of the element
//! farther out (in the frame of the nearer one, the farther one is moved by exactly those
//! joints). If the pair is
//! `d ≥ 0` apart at `t`, it cannot overlap by more than the contact tolerance `δ` before the
//! instant `t + Δ` at which `D_a + D_b = d + δ`; that is the pair's next check. Every pair is
//! checked on its own schedule: pairs far apart are looked at rarely (their bounding-sphere
//! lower bound `|c_a − c_b| − r_a − r_b` stands in for the exact distance above `EXACT_RANGE`),
//! close pairs often. Since every step covers at least `δ` of motion, the number of checks is
//! finite (at most about `duration · max speed / δ` per pair). So any overlap deeper than `δ`
//! anywhere in time is found; shallower contact counts as touching.
//!
//! Each interval of the timeline is checked on its own, because what is held and what is allowed
//! changes between intervals; its two ends are always checked.
//!
//! # True minima
//!
//! The same bound makes the reported clearance the segment's minimum within
//! [`REPORT_TOLERANCE`], not only the smallest sampled value: with `best` the smallest exact
//! distance of the segment so far, a pair at `d` is next checked no later than the instant at
//! which it could have come within `best − REPORT_TOLERANCE`, so no pair goes below the final
//! `best` by more than the tolerance between its checks. A pair scheduled before the segment
//! had any exact distance (only its collision limit bounded its step) is scheduled again, from
//! the instant it was measured, as soon as the segment has one, and the check goes back in time
//! to it when that instant has passed. Pairs far from the closest one keep
//! their long steps; only the closest pairs are sampled densely. Allowed contacts (the
//! timeline's [`Allowance`]s) are measured the same way: their deepest overlap is found within
//! the tolerance, and an overlap deeper than the allowance is a collision.
//!
//! # Collisions
//!
//! A pair deeper than its limit is a collision; the check goes on only to find its deepest
//! overlap (the report's depth and time): a trajectory that collides has no clearance to report.
//! Between two checks at depths `p₁` and `p₂` with at most `g` of relative motion between them,
//! the pair is nowhere deeper than `(p₁ + p₂ + g) / 2 ≤ max(p₁, p₂) + g / 2`; so its next check
//! comes after [`DEPTH_STEP`] of its depth in motion (at least the contact tolerance), and the
//! reported depth is the deepest within 5% of it (or half the tolerance). A hand 8 cm in the
//! table is looked at every 8 mm of its motion, not every millimetre. Whether it leaves the
//! collision and comes back in between does not matter: a body pair's collision in a segment is
//! one finding, from its first instant, which the schedule before the overlap finds.
//!
//! # Exemptions
//!
//! None but one, by construction: an unbounded surface is cut at the front of the robot's
//! stationary body (the elements on chain frame 0), which therefore touches it; those pairs are
//! not checked and are listed in the report. Every other robot body inside a surface at any
//! time, the start included, is a collision.

use std::collections::BTreeMap;

use crate::trajectory::Trajectory;
use lfoc_core::geometry::Pose;

use super::clearance::closer;
use super::element::{Body, Element, Named};
use super::motion::{safe_step, Limits, Mover};
use super::parry::signed_distance;
use super::report::AllowedContact;
use super::report::{Clearance, ClearanceReport, Collision, CollisionError};
use super::robot::RobotModel;
use super::scene::CollisionWorld;
use super::stand::scene_elements;
use super::timeline::{Allowance, Interval, Timeline};
use super::{CONTACT_TOLERANCE, DEPTH_STEP, EXACT_RANGE, REPORT_TOLERANCE};

/// A floor under every step (s), so that time always advances in floating point; far below any
/// step the bound gives for real limits (1 mm at 10 m/s is 100 µs).
const MIN_STEP: f64 = 1e-9;

/// How far a check goes (`check_model_until`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Until {
    /// The whole trajectory: every collision, each with its deepest overlap.
    End,
    /// The first collision found, where it was found: all a search among candidates needs to
    /// know of one that fails (where it first does), at a fraction of the cost when a hand
    /// goes deep into a table for seconds.
    FirstCollision,
}

/// One side of a pair: a robot element, an element of the held body, or a scene element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Side {
    Robot(usize),
    Held(usize),
    /// (index into `CollisionWorld::bodies`, element index)
    Scene(usize, usize),
}

pub(super) struct Pair {
    pub(super) a: Side,
    pub(super) b: Side,
    pub(super) next: f64,
    /// How fast the distance between the two can change.
    pub(super) motion: Mover,
    /// How deep the task lets the two overlap in this interval (`None`: not at all).
    pub(super) allowance: Option<Allowance>,
    /// The deepest overlap (m, ≥ 0) of an allowed pair found so far.
    pub(super) deepest: f64,
    /// Set when the pair's next check was scheduled while the segment had no exact clearance
    /// yet (so only against its collision limit): the instant, distance and distance-change
    /// speed of that measurement, to schedule it again once the segment has one.
    pub(super) blind: Option<(f64, f64, f64)>,
}

/// Everything placed at one instant.
pub(super) struct Placed {
    pub(super) robot: Vec<Pose>,
    pub(super) held: Vec<Pose>,
    pub(super) qd: Vec<f64>,
}

/// The part of an interval's check that does not change with time (`Checker::setup`).
pub(super) struct Setup<'a> {
    pub(super) held_elements: &'a [Element],
    /// The held body's frame on the last chain frame.
    pub(super) last_from_held: Pose,
    /// Per scene body, its elements placed in the world at the interval's state.
    pub(super) scene_poses: Vec<Vec<Pose>>,
    pub(super) pairs: Vec<Pair>,
}

pub(super) struct Checker<'a> {
    world: &'a CollisionWorld,
    robot: &'a RobotModel,
    trajectory: &'a Trajectory,
    /// The scene's elements per body, with every unbounded surface cut at the robot's stand.
    scene_elements: Vec<Vec<Element>>,
    queries: usize,
    exhaustive: bool,
    until: Until,
}

/// Check a timed trajectory of `robot` in `world` against the task semantics of `timeline`.
/// Returns the clearance summary, or every collision found.
pub fn check_model(
    world: &CollisionWorld,
    robot: &RobotModel,
    trajectory: &Trajectory,
    timeline: &Timeline,
) -> Result<ClearanceReport, CollisionError> {
    run(world, robot, trajectory, timeline, false, Until::End)
}

/// [`check_model`] that goes only as far as `until` says: with [`Until::FirstCollision`] a
/// trajectory that collides yields its first collision found (its segment is the first that
/// collides; its depth is where it was found, not the deepest), and one that does not yields
/// the same report as [`check_model`].
pub fn check_model_until(
    world: &CollisionWorld,
    robot: &RobotModel,
    trajectory: &Trajectory,
    timeline: &Timeline,
    until: Until,
) -> Result<ClearanceReport, CollisionError> {
    run(world, robot, trajectory, timeline, false, until)
}

/// [`check_model`] the slow way, the reference the fast check is tested against
/// (tests/collision): every joint bounded by its limit in every interval (a finger that does
/// not move still counts as moving at full speed) and every pair on its own schedule. It finds
/// the same collisions, and the same minima within [`REPORT_TOLERANCE`], at several times the
/// cost.
pub fn check_exhaustive(
    world: &CollisionWorld,
    robot: &RobotModel,
    trajectory: &Trajectory,
    timeline: &Timeline,
) -> Result<ClearanceReport, CollisionError> {
    run(world, robot, trajectory, timeline, true, Until::End)
}

fn run(
    world: &CollisionWorld,
    robot: &RobotModel,
    trajectory: &Trajectory,
    timeline: &Timeline,
    exhaustive: bool,
    until: Until,
) -> Result<ClearanceReport, CollisionError> {
    if !robot.accepts(trajectory.joint_names()) {
        return Err(CollisionError::Joints {
            expected: robot.joint_names.clone(),
            found: trajectory.joint_names().to_vec(),
        });
    }
    let mut checker = Checker::new(world, robot, trajectory);
    checker.exhaustive = exhaustive;
    checker.until = until;
    let mut collisions = Vec::new();
    let mut segments = Vec::new();
    let mut allowed = Vec::new();
    for interval in &timeline.intervals {
        let (clearance, found, touched) = checker.interval(interval);
        segments.push(clearance);
        collisions.extend(found);
        allowed.extend(touched);
        if until == Until::FirstCollision && !collisions.is_empty() {
            break;
        }
    }
    if !collisions.is_empty() {
        collisions.sort_by(|a: &Collision, b: &Collision| a.time.total_cmp(&b.time));
        return Err(CollisionError::Collisions(collisions));
    }
    Ok(ClearanceReport {
        segments,
        allowed,
        exempt: checker.stand_exemptions(),
        tolerance: REPORT_TOLERANCE,
        queries: checker.queries,
    })
}

impl<'a> Checker<'a> {
    /// The checker of `trajectory`: the scene's elements with every unbounded surface cut at
    /// the robot's stand.
    pub(super) fn new(
        world: &'a CollisionWorld,
        robot: &'a RobotModel,
        trajectory: &'a Trajectory,
    ) -> Checker<'a> {
        let scene_elements = scene_elements(world, robot);
        Checker {
            world,
            robot,
            trajectory,
            scene_elements,
            queries: 0,
            exhaustive: false,
            until: Until::End,
        }
    }

    /// What an interval's checks need besides the instant: the held body's elements and its
    /// pose on the last chain frame, every scene element placed at the interval's state, and the
    /// pairs to check.
    pub(super) fn setup(&self, iv: &Interval) -> Setup<'a> {
        let held_body = iv.held.as_ref().map(|h| Body::of_grasped(h.what));
        let held_index = held_body
            .as_ref()
            .and_then(|b| self.world.bodies.iter().position(|s| &s.named.body == b));
        let held_elements: &'a [Element] =
            held_index.map_or(&[], |i| &self.world.bodies[i].elements);
        let last_from_held = iv.held.as_ref().map_or(Pose::identity(), |h| {
            self.robot.last_from_tool * h.tool_from_object
        });
        let limits = if self.exhaustive {
            Limits::whole(self.robot)
        } else {
            Limits::over(self.robot, self.trajectory, iv.start, iv.end)
        };
        let held_movers: Vec<Mover> = held_elements
            .iter()
            .map(|e| {
                let levers = self.robot.levers(
                    self.robot.dof(),
                    &(last_from_held * e.body_from_shape),
                    e.radius,
                );
                Mover::new(levers, &limits)
            })
            .collect();
        let scene_poses: Vec<Vec<Pose>> = self
            .world
            .bodies
            .iter()
            .zip(&self.scene_elements)
            .map(|(b, elements)| {
                let p = self.world.place(&b.named.body, &iv.state);
                elements.iter().map(|e| p * e.body_from_shape).collect()
            })
            .collect();
        let pairs = self.pairs(iv, held_index, &held_movers, &limits);
        Setup {
            held_elements,
            last_from_held,
            scene_poses,
            pairs,
        }
    }
}

impl Checker<'_> {
    fn robot_named(&self, body: usize) -> Named {
        Named {
            body: Body::Link(self.robot.bodies[body].clone()),
            name: self.robot.bodies[body].clone(),
        }
    }

    /// The pairs not checked by construction: every robot body with an element on the
    /// stationary frame (0) against every surface, which is cut at that body's front.
    fn stand_exemptions(&self) -> Vec<(Named, Named)> {
        let mut stand: Vec<usize> = self
            .robot
            .elements
            .iter()
            .filter(|e| e.frame == 0)
            .map(|e| e.body)
            .collect();
        stand.dedup();
        let mut out = Vec::new();
        for (s, elements) in self.scene_elements.iter().enumerate() {
            if elements.iter().any(|e| e.is_surface()) {
                for &r in &stand {
                    out.push((self.robot_named(r), self.world.bodies[s].named.clone()));
                }
            }
        }
        out
    }

    fn interval(&mut self, iv: &Interval) -> (Clearance, Vec<Collision>, Vec<AllowedContact>) {
        let Setup {
            held_elements,
            last_from_held,
            scene_poses,
            mut pairs,
        } = self.setup(iv);
        let mut clearance = Clearance {
            segment: iv.segment,
            label: iv.label.clone(),
            origin: iv.origin,
            distance: None,
            exact: false,
            pair: None,
            time: iv.start,
        };
        let mut found: BTreeMap<(Body, Body), Collision> = BTreeMap::new();
        let mut touched: BTreeMap<(Body, Body), AllowedContact> = BTreeMap::new();
        let mut t = iv.start;
        // Whether some pair's schedule was set before the segment had an exact clearance.
        let mut blind = false;
        'time: loop {
            let placed = self.place(t, &last_from_held, held_elements);
            for pair in pairs.iter_mut().filter(|p| p.next <= t) {
                self.queries += 1;
                let (d, exact) = self.measure(pair, &placed, &scene_poses, held_elements);
                if let Some(allowance) = pair.allowance {
                    if d < CONTACT_TOLERANCE {
                        let depth = (-d).max(0.0);
                        let (a, b) = (self.named(pair.a, iv), self.named(pair.b, iv));
                        let entry = touched
                            .entry((a.body.clone(), b.body.clone()))
                            .or_insert_with(|| AllowedContact {
                                segment: iv.segment,
                                origin: iv.origin,
                                label: iv.label.clone(),
                                a,
                                b,
                                why: allowance.why,
                                allowance: allowance.depth,
                                depth,
                                time: t,
                            });
                        if depth > entry.depth {
                            entry.depth = depth;
                            entry.time = t;
                        }
                        pair.deepest = pair.deepest.max(depth);
                    }
                } else {
                    let better = clearance
                        .distance
                        .map_or(true, |best| closer(d, exact, best, clearance.exact));
                    if better {
                        clearance.distance = Some(d);
                        clearance.exact = exact;
                        clearance.pair = Some((self.named(pair.a, iv), self.named(pair.b, iv)));
                        clearance.time = t;
                    }
                }
                let limit = pair
                    .allowance
                    .map_or(CONTACT_TOLERANCE, |a| a.depth.max(CONTACT_TOLERANCE));
                if d < -limit {
                    let (a, b) = (self.named(pair.a, iv), self.named(pair.b, iv));
                    let entry = found
                        .entry((a.body.clone(), b.body.clone()))
                        .or_insert_with(|| Collision {
                            time: t,
                            deepest_time: t,
                            depth: -d,
                            a,
                            b,
                            segment: iv.segment,
                            label: iv.label.clone(),
                            origin: iv.origin,
                        });
                    entry.time = entry.time.min(t);
                    if -d > entry.depth {
                        entry.depth = -d;
                        entry.deepest_time = t;
                    }
                    if self.until == Until::FirstCollision {
                        break 'time;
                    }
                }
                // The gap the pair may close before its next check: it must not pass its
                // collision limit unseen, and must not pass below the segment's best clearance
                // (or above its deepest allowed overlap) by more than the reporting tolerance.
                // A pair already in collision only has its depth to find (see "Collisions").
                let gap = match pair.allowance {
                    _ if d < -limit => (-d * DEPTH_STEP).max(CONTACT_TOLERANCE),
                    None => {
                        let best = match clearance.distance {
                            Some(b) if clearance.exact => b,
                            _ => f64::INFINITY,
                        };
                        (d.max(0.0) + CONTACT_TOLERANCE)
                            .min((d - best + REPORT_TOLERANCE).max(REPORT_TOLERANCE))
                    }
                    Some(_) => {
                        let to_limit = d + limit;
                        to_limit.min((d + pair.deepest + REPORT_TOLERANCE).max(REPORT_TOLERANCE))
                    }
                };
                let m = &pair.motion;
                let speed = m.speed(&placed.qd);
                let step = safe_step(gap, speed, m.accel, m.top);
                pair.next = t + step.max(MIN_STEP);
                pair.blind =
                    (pair.allowance.is_none() && !clearance.exact).then_some((t, d, speed));
                blind |= pair.blind.is_some();
            }
            // The first exact clearance of the segment: the pairs scheduled before it (only
            // against their collision limit) could pass below it unseen, so each is due again
            // where it could first come within the reporting tolerance of it; that instant may
            // lie before `t`, and the loop goes back to it.
            if let (true, true, Some(best)) = (blind, clearance.exact, clearance.distance) {
                blind = false;
                for pair in pairs.iter_mut() {
                    if let Some((at, d, speed)) = pair.blind.take() {
                        let gap = (d.max(0.0) + CONTACT_TOLERANCE)
                            .min((d - best + REPORT_TOLERANCE).max(REPORT_TOLERANCE));
                        let m = &pair.motion;
                        let step = safe_step(gap, speed, m.accel, m.top);
                        pair.next = pair.next.min(at + step.max(MIN_STEP));
                    }
                }
            }
            let next = pairs.iter().map(|p| p.next).fold(f64::INFINITY, f64::min);
            if t >= iv.end && next >= iv.end {
                break;
            }
            t = next.min(iv.end);
        }
        (
            clearance,
            found.into_values().collect(),
            touched.into_values().collect(),
        )
    }

    /// The pairs checked in an interval, each due at the interval's start, with the bound on
    /// how fast their distance can change: a robot or held element against the static scene
    /// moves with all its levers; two robot elements (or a held one and a link) move relative to
    /// each other only by the joints between their frames.
    fn pairs(
        &self,
        iv: &Interval,
        held_index: Option<usize>,
        held: &[Mover],
        limits: &Limits,
    ) -> Vec<Pair> {
        let robot = self.robot;
        let movers: Vec<Mover> = robot
            .elements
            .iter()
            .map(|e| Mover::new(e.levers.clone(), limits))
            .collect();
        let mut pairs = Vec::new();
        let push = |pairs: &mut Vec<Pair>, a, b, motion, allowance| {
            pairs.push(Pair {
                a,
                b,
                next: iv.start,
                motion,
                allowance,
                deepest: 0.0,
                blind: None,
            })
        };
        let held_body = held_index.map(|i| self.world.bodies[i].named.body.clone());
        for (s, body) in self.world.bodies.iter().enumerate() {
            if Some(s) == held_index {
                continue;
            }
            let scene_body = &body.named.body;
            for (k, element) in self.scene_elements[s].iter().enumerate() {
                for (i, e) in robot.elements.iter().enumerate() {
                    let link = Body::Link(robot.bodies[e.body].clone());
                    // A surface is cut at the front of the stationary body (frame 0), which
                    // therefore touches it by construction.
                    if e.frame == 0 && element.is_surface() {
                        continue;
                    }
                    push(
                        &mut pairs,
                        Side::Robot(i),
                        Side::Scene(s, k),
                        movers[i].clone(),
                        iv.allowance(&link, scene_body),
                    );
                }
                if let Some(held_body) = &held_body {
                    let allowance = iv.allowance(held_body, scene_body);
                    for (h, m) in held.iter().enumerate() {
                        push(
                            &mut pairs,
                            Side::Held(h),
                            Side::Scene(s, k),
                            m.clone(),
                            allowance,
                        );
                    }
                }
            }
        }
        for (i, a) in robot.elements.iter().enumerate() {
            for (j, b) in robot.elements.iter().enumerate().skip(i + 1) {
                if robot.checks_pair(a.body, b.body) {
                    let (low, high) = if a.frame <= b.frame { (a, b) } else { (b, a) };
                    let motion = Mover::relative_to(&high.levers, low.frame, limits);
                    push(&mut pairs, Side::Robot(i), Side::Robot(j), motion, None);
                }
            }
            if let Some(held_body) = &held_body {
                let link = Body::Link(robot.bodies[a.body].clone());
                let allowance = iv.allowance(held_body, &link);
                for (h, m) in held.iter().enumerate() {
                    let motion = Mover::relative_to(&m.levers, a.frame, limits);
                    push(&mut pairs, Side::Held(h), Side::Robot(i), motion, allowance);
                }
            }
        }
        pairs
    }

    pub(super) fn place(&self, t: f64, last_from_held: &Pose, held: &[Element]) -> Placed {
        let (q, qd, _) = self.trajectory.sample(t);
        let dof = self.robot.dof();
        let frames = self.robot.frames(&q[..dof]);
        let world_from_base = self.robot.world_from_base;
        let shapes = self
            .robot
            .shapes_on_frames((q.len() > dof).then(|| &q[dof..]));
        let robot = self
            .robot
            .elements
            .iter()
            .zip(&shapes)
            .map(|(e, frame_from_shape)| world_from_base * frames[e.frame] * frame_from_shape)
            .collect();
        let world_from_held = world_from_base * frames[self.robot.dof()] * last_from_held;
        Placed {
            robot,
            held: held
                .iter()
                .map(|e| world_from_held * e.body_from_shape)
                .collect(),
            qd,
        }
    }

    /// The signed distance (m) of a pair at the placement `placed`, and whether it is exact:
    /// pairs whose bounding-sphere bound is at least `EXACT_RANGE` get the bound alone.
    pub(super) fn measure(
        &self,
        pair: &Pair,
        placed: &Placed,
        scene_poses: &[Vec<Pose>],
        held: &[Element],
    ) -> (f64, bool) {
        let (pa, ea) = self.side(pair.a, placed, scene_poses, held);
        let (pb, eb) = self.side(pair.b, placed, scene_poses, held);
        let bound = ea.distance_bound(&pa, eb, &pb);
        if bound < EXACT_RANGE {
            let d = signed_distance(&pa, &ea.geometry, &pb, &eb.geometry).unwrap_or(bound);
            (d, true)
        } else {
            (bound, false)
        }
    }

    /// Pose and element of one side of a pair.
    fn side<'s>(
        &'s self,
        side: Side,
        placed: &Placed,
        scene_poses: &[Vec<Pose>],
        held: &'s [Element],
    ) -> (Pose, &'s Element) {
        match side {
            Side::Robot(i) => (placed.robot[i], &self.robot.elements[i].element),
            Side::Held(h) => (placed.held[h], &held[h]),
            Side::Scene(s, k) => (scene_poses[s][k], &self.scene_elements[s][k]),
        }
    }

    pub(super) fn named(&self, side: Side, iv: &Interval) -> Named {
        match side {
            Side::Robot(i) => self.robot_named(self.robot.elements[i].body),
            Side::Held(_) => {
                let body = Body::of_grasped(iv.held.as_ref().expect("held side").what);
                self.world
                    .body(&body)
                    .map(|b| b.named.clone())
                    .unwrap_or(Named {
                        body,
                        name: String::new(),
                    })
            }
            Side::Scene(s, _) => self.world.bodies[s].named.clone(),
        }
    }
}
