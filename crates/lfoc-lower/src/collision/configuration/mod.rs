//! The collision world seen from joint space: [`ConfigurationSpace`] is the planner's
//! `ConfigSpace` for one robot in one `CollisionWorld` at one moment of a plan (one timeline
//! [`Interval`]: where the scene is, what the hand holds and where, which contacts the task
//! allows and how deep). A configuration is valid when it is within the joint limits and no
//! checked pair of collision elements overlaps by more than its limit: [`CONTACT_TOLERANCE`], or
//! the interval's [`Allowance`](super::Allowance) for the pair when that is deeper (a held object
//! resting on its support); pairs allowed at any depth (the hand on what it grasps) are not
//! checked. The pairs are the collision check's (`check.rs`): every robot element (links and
//! hand) and every element of the held body against the scene, robot elements against each
//! other except the pairs the robot model skips, and the held body against the links; the one
//! exemption is the check's too, the robot's stationary body against the surfaces cut at its
//! front.
//!
//! # Why a valid motion is valid everywhere
//!
//! Along the segment `q(s) = a + s (b − a)`, `s ∈ [0, 1]`, a point of an element moves at most
//! `Σ_j L_j |b_j − a_j|` per unit `s`, with `L_j` the element's lever arm for joint `j` from the
//! robot model (the same bound the collision check uses over time, `check.rs`). So the distance
//! of a pair changes by at most `r = Σ_j (L_j) |b_j − a_j|` per unit `s`, where the levers are the
//! moving element's against the static scene and, between two robot elements (or a held element
//! and a link), the farther element's for the joints between their frames only. A pair found `d`
//! apart at `s` cannot overlap by more than its limit `δ` before `s + (d + δ) / r`; that is
//! when it is looked at again. Each pair keeps its own schedule, far pairs (whose bounding
//! spheres are more than `EXACT_RANGE` apart) on the sphere bound alone, so a segment costs a few
//! exact distances where the robot comes close to something and almost nothing elsewhere. A step
//! below `MIN_STEP` of the segment, or more than `MAX_PLACEMENTS` placements, is not trusted: the
//! segment is rejected, never accepted unproven.
//!
//! # The band rule
//!
//! A pair's limit `δ` is a band of tolerated overlap, not a place to go. A pair that approaches
//! it is looked at after ever shorter steps, `(d + δ) / r` with `d → −δ`, and would take hundreds
//! of placements to reach `MIN_STEP` (the planner's tree extensions toward an obstacle did, and
//! were most of a compile's time). So the check also rejects a segment as soon as a measured
//! pair is deeper in the band than it was at the segment's start (`d < min(0, d₀) −
//! BAND_NOISE`): a motion that starts clear may not enter the band, one that starts touching (a
//! held object on its support) may not press deeper. That only rejects more (the check stays
//! conservative: never true for an invalid segment), and a segment that does pass never
//! overlaps by more than `δ` anywhere, by the step bound above.

use std::collections::BinaryHeap;

use lfoc_check::checked::Program;
use lfoc_core::geometry::Pose;
use lfoc_robot::chain::JointKind;
use lfoc_robot::target::Target;

use super::element::{Body, Element, Named};
use super::parry::signed_distance;
use super::robot::RobotModel;
use super::scene::CollisionWorld;
use super::stand::cut_at_stand;
use super::timeline::{Interval, Timeline, TimelineError};
use super::EXACT_RANGE;
use crate::plan::HandPlan;
use crate::planner::{ConfigSpace, Conflict};

mod lazy;
mod pairs;

use lazy::{Due, Lazy};

/// Sampling range (rad) of a continuous joint: `[-CONTINUOUS_RANGE, CONTINUOUS_RANGE]`.
pub const CONTINUOUS_RANGE: f64 = 2.0 * std::f64::consts::PI;

/// The smallest step (fraction of a segment) the motion check trusts.
const MIN_STEP: f64 = 1e-7;

/// Most placements (forward kinematics) one motion check makes before it gives up (rejects).
const MAX_PLACEMENTS: usize = 20_000;

/// How much deeper (m) than at a segment's start a pair may be measured inside the contact band
/// before the motion check calls the segment a move into contact: far below the band
/// (`CONTACT_TOLERANCE`, 1 mm), above the distance queries' noise at touching shapes.
const BAND_NOISE: f64 = 1e-5;

/// Why the space cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpaceError {
    #[error("the collision model has joints {model:?}, the target {target:?}")]
    Joints {
        model: Vec<String>,
        target: Vec<String>,
    },
    #[error("the plan has {segments} segments, there is no segment {segment}")]
    NoSegment { segment: usize, segments: usize },
    #[error(transparent)]
    Timeline(#[from] TimelineError),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    Robot(usize),
    Held(usize),
    /// Index into `ConfigurationSpace::scene`.
    Scene(usize),
}

/// A checked pair, how fast its distance can change per unit joint motion of each joint, and
/// how deep it may overlap.
#[derive(Clone, Debug)]
struct Pair {
    a: Side,
    b: Side,
    levers: Vec<f64>,
    /// The deepest overlap (m) that is not a collision: `CONTACT_TOLERANCE`, or the interval's
    /// allowance for the pair when that is deeper.
    limit: f64,
    /// True when the interval allows the pair to touch (it does not count for the clearance).
    allowed: bool,
}

/// One scene element where it is at this moment.
#[derive(Clone, Debug)]
struct SceneElement {
    /// Index into `CollisionWorld::bodies`.
    body: usize,
    world_from_shape: Pose,
    element: Element,
}

/// Every robot and held element placed at one configuration (world frame).
struct Placed {
    robot: Vec<Pose>,
    held: Vec<Pose>,
}

/// The collision world at one moment of a plan, as a configuration space of the robot's chain.
#[derive(Clone, Debug)]
pub struct ConfigurationSpace<'a> {
    world: &'a CollisionWorld,
    robot: &'a RobotModel,
    bounds: Vec<(f64, f64)>,
    scene: Vec<SceneElement>,
    /// The held body's index in the world and its elements, `frame_dof_from_shape`.
    held_body: Option<usize>,
    held: Vec<(Pose, Element)>,
    pairs: Vec<Pair>,
}

/// The timeline interval of plan segment `segment`: its world state, what it holds and the
/// contacts it allows, derived as `Timeline::from_plan` derives them (times play no part).
pub fn segment_interval(
    program: &Program,
    plan: &HandPlan,
    segment: usize,
    world: &CollisionWorld,
) -> Result<Interval, SpaceError> {
    let ends: Vec<f64> = (1..=plan.segments.len()).map(|k| k as f64).collect();
    let mut timeline = Timeline::from_plan(program, plan, &ends, world)?;
    if segment >= timeline.intervals.len() {
        return Err(SpaceError::NoSegment {
            segment,
            segments: timeline.intervals.len(),
        });
    }
    Ok(timeline.intervals.swap_remove(segment))
}

/// The joint bounds of `target`'s chain: its limits, `±CONTINUOUS_RANGE` for continuous joints.
pub fn joint_bounds(target: &Target) -> Vec<(f64, f64)> {
    target
        .chain
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Continuous => (-CONTINUOUS_RANGE, CONTINUOUS_RANGE),
            _ => (j.lower, j.upper),
        })
        .collect()
}

impl<'a> ConfigurationSpace<'a> {
    /// The space of `target` (whose collision model is `robot`) in `world` during `moment`.
    pub fn new(
        world: &'a CollisionWorld,
        target: &Target,
        robot: &'a RobotModel,
        moment: &Interval,
    ) -> Result<ConfigurationSpace<'a>, SpaceError> {
        let names: Vec<String> = target.joint_names().iter().map(|s| s.to_string()).collect();
        if names != robot.joint_names {
            return Err(SpaceError::Joints {
                model: robot.joint_names.clone(),
                target: names,
            });
        }
        let mut scene = Vec::new();
        for (s, body) in world.bodies.iter().enumerate() {
            let place = world.place(&body.named.body, &moment.state);
            for e in &body.elements {
                let element = match &body.named.body {
                    Body::Surface(id) => {
                        cut_at_stand(&world.scene().surfaces[id.0], robot).unwrap_or(e.clone())
                    }
                    _ => e.clone(),
                };
                scene.push(SceneElement {
                    body: s,
                    world_from_shape: place * element.body_from_shape,
                    element,
                });
            }
        }
        let held_body = moment.held.as_ref().and_then(|h| {
            let body = Body::of_grasped(h.what);
            world.bodies.iter().position(|b| b.named.body == body)
        });
        let held = match (&moment.held, held_body) {
            (Some(h), Some(i)) => {
                let last_from_held = robot.last_from_tool * h.tool_from_object;
                world.bodies[i]
                    .elements
                    .iter()
                    .map(|e| (last_from_held * e.body_from_shape, e.clone()))
                    .collect()
            }
            _ => Vec::new(),
        };
        let mut space = ConfigurationSpace {
            world,
            robot,
            bounds: joint_bounds(target),
            scene,
            held_body,
            held,
            pairs: Vec::new(),
        };
        space.pairs = space.checked_pairs(moment);
        Ok(space)
    }

    fn place(&self, q: &[f64]) -> Placed {
        let frames = self.robot.frames(q);
        let base = self.robot.world_from_base;
        let robot = self
            .robot
            .elements
            .iter()
            .map(|e| base * frames[e.frame] * e.frame_from_shape)
            .collect();
        let last = base * frames[self.robot.dof()];
        let held = self.held.iter().map(|(pose, _)| last * pose).collect();
        Placed { robot, held }
    }

    fn element(&self, side: Side) -> &Element {
        match side {
            Side::Robot(i) => &self.robot.elements[i].element,
            Side::Held(h) => &self.held[h].1,
            Side::Scene(k) => &self.scene[k].element,
        }
    }

    fn side<'s>(&'s self, side: Side, placed: &'s Placed) -> (&'s Pose, &'s Element) {
        match side {
            Side::Robot(i) => (&placed.robot[i], &self.robot.elements[i].element),
            Side::Held(h) => (&placed.held[h], &self.held[h].1),
            Side::Scene(k) => (&self.scene[k].world_from_shape, &self.scene[k].element),
        }
    }

    /// A lower bound on the signed distance (m) of `pair` at `placed`: exact when the bounding
    /// spheres' bound is below `exact_below`, the bound otherwise.
    fn distance(&self, pair: &Pair, placed: &Placed, exact_below: f64) -> f64 {
        let (pa, ea) = self.side(pair.a, placed);
        let (pb, eb) = self.side(pair.b, placed);
        measure(pa, ea, pb, eb, exact_below)
    }

    fn named(&self, side: Side) -> Named {
        match side {
            Side::Robot(i) => {
                let name = self.robot.bodies[self.robot.elements[i].body].clone();
                Named {
                    body: Body::Link(name.clone()),
                    name,
                }
            }
            Side::Held(_) => {
                let i = self.held_body.expect("a held side has a held body");
                self.world.bodies[i].named.clone()
            }
            Side::Scene(k) => self.world.bodies[self.scene[k].body].named.clone(),
        }
    }

    fn within_bounds(&self, q: &[f64]) -> bool {
        q.len() == self.bounds.len()
            && q.iter()
                .zip(&self.bounds)
                .all(|(x, &(lo, hi))| *x >= lo && *x <= hi)
    }

    /// The smallest distance (m) over the checked pairs the interval does not allow at `q`, exact for pairs within
    /// `EXACT_RANGE`, with the two bodies; `None` when no pair is checked.
    pub fn clearance(&self, q: &[f64]) -> Option<(f64, Named, Named)> {
        let placed = self.place(q);
        let (pair, d) = self
            .pairs
            .iter()
            .filter(|p| !p.allowed)
            .map(|p| (p, self.distance(p, &placed, EXACT_RANGE)))
            .min_by(|x, y| x.1.total_cmp(&y.1))?;
        Some((d, self.named(pair.a), self.named(pair.b)))
    }

    /// Per joint, the largest speed (m/s) of any point of the robot or of what it holds per unit
    /// joint speed: the bound `L` with which a step of `d / L` from clearance `d` is safe.
    pub fn lever_bound(&self) -> Vec<f64> {
        let mut bound = vec![0.0; self.robot.dof()];
        for p in &self.pairs {
            for (b, l) in bound.iter_mut().zip(&p.levers) {
                *b = f64::max(*b, *l);
            }
        }
        bound
    }

    /// How many pairs of elements the space checks.
    pub fn pairs(&self) -> usize {
        self.pairs.len()
    }
}

impl ConfigSpace for ConfigurationSpace<'_> {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn valid(&self, q: &[f64]) -> bool {
        if !self.within_bounds(q) {
            return false;
        }
        let placed = self.place(q);
        self.pairs
            .iter()
            .all(|p| self.distance(p, &placed, -p.limit) >= -p.limit)
    }

    fn motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        if !self.within_bounds(a) || !self.within_bounds(b) {
            return false;
        }
        let delta: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
        // Pairs by the instant they are due, earliest first; at each instant only the due pairs
        // are measured and only their elements placed (`Lazy`).
        let mut due: BinaryHeap<Due> = (0..self.pairs.len())
            .map(|pair| Due { s: 0.0, pair })
            .collect();
        let rates: Vec<f64> = self
            .pairs
            .iter()
            .map(|p| p.levers.iter().zip(&delta).map(|(l, d)| l * d.abs()).sum())
            .collect();
        // Per pair, the floor its measured distance may not go below: its limit, and, once it
        // has been measured at the segment's start, no deeper into the contact band than it
        // started (the band rule in the module doc).
        let mut floor: Vec<Option<f64>> = vec![None; self.pairs.len()];
        let mut q = a.to_vec();
        let mut lazy = Lazy::new(self);
        for _ in 0..MAX_PLACEMENTS {
            let Some(&Due { s, .. }) = due.peek() else {
                return true;
            };
            if s > 1.0 {
                return true;
            }
            for ((x, a), d) in q.iter_mut().zip(a).zip(&delta) {
                *x = a + s * d;
            }
            lazy.at(self, &q);
            while let Some(&Due { s: at, pair }) = due.peek() {
                if at > s {
                    break;
                }
                due.pop();
                let p = &self.pairs[pair];
                let d = lazy.distance(self, p, EXACT_RANGE);
                let deepest = *floor[pair].get_or_insert(d.min(0.0) - BAND_NOISE);
                if d < -p.limit || d < deepest {
                    return false;
                }
                let rate = rates[pair];
                let step = if rate > 0.0 {
                    (d + p.limit) / rate
                } else {
                    f64::INFINITY
                };
                if step < MIN_STEP {
                    return false;
                }
                due.push(Due { s: s + step, pair });
            }
        }
        false
    }

    fn conflict(&self, q: &[f64]) -> Option<Conflict> {
        let placed = self.place(q);
        // The pair furthest past its limit.
        let (pair, d) = self
            .pairs
            .iter()
            .map(|p| (p, self.distance(p, &placed, -p.limit)))
            .min_by(|x, y| (x.1 + x.0.limit).total_cmp(&(y.1 + y.0.limit)))?;
        (d < -pair.limit).then(|| Conflict {
            a: self.named(pair.a).to_string(),
            b: self.named(pair.b).to_string(),
            depth: -d,
        })
    }
}

/// A lower bound on the signed distance (m) of two placed elements: exact when the bounding
/// spheres' bound is below `exact_below`, the bound otherwise.
fn measure(pa: &Pose, ea: &Element, pb: &Pose, eb: &Element, exact_below: f64) -> f64 {
    let bound = ea.distance_bound(pa, eb, pb);
    if bound >= exact_below {
        return bound;
    }
    signed_distance(pa, &ea.geometry, pb, &eb.geometry).unwrap_or(bound)
}
