//! Distances at one configuration, for a check that samples on its own schedule (`lfoc
//! verify`): every pair of bodies the collision check looks at, with the same geometry (the
//! robot model, the scene with its surfaces cut at the robot's stand, a held body on the tool),
//! measured at one instant, with no timeline, no allowance and no motion bound. What the caller
//! allows is the caller's.

use lfoc_check::checked::WorldState;
use lfoc_core::geometry::Pose;

use super::element::{Body, Element, Named};
use super::parry::signed_distance;
use super::robot::RobotModel;
use super::scene::CollisionWorld;

/// The smallest signed distance (m) between two bodies at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct PairDistance {
    /// A robot body, or the held body.
    pub a: Named,
    pub b: Named,
    pub distance: f64,
}

/// One side of a measured pair, by index: a robot body (`RobotModel::bodies`) or a scene body
/// (`CollisionWorld::bodies`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Side {
    Link(usize),
    Scene(usize),
}

/// The scene and the robot as collision geometry, prepared once.
pub struct Probe<'a> {
    world: &'a CollisionWorld,
    robot: &'a RobotModel,
    /// Per scene body, its elements, unbounded surfaces cut at the robot's stand.
    scene_elements: Vec<Vec<Element>>,
}

impl<'a> Probe<'a> {
    pub fn new(world: &'a CollisionWorld, robot: &'a RobotModel) -> Probe<'a> {
        let scene_elements = super::stand::scene_elements(world, robot);
        Probe {
            world,
            robot,
            scene_elements,
        }
    }

    /// Every pair of bodies closer than `range` (m) at arm configuration `q` with the scene in
    /// `state` and `held` (a scene body and its `tool_from_object`) on the tool: robot bodies
    /// against scene bodies (but the stationary body against surfaces, which are cut at its
    /// front), robot bodies against each other where the robot model checks the pair, and the
    /// held body against the scene and the links. One entry per pair of bodies, its smallest
    /// distance over their elements; sorted by distance.
    pub fn distances(
        &self,
        q: &[f64],
        state: &WorldState,
        held: Option<(&Body, Pose)>,
        range: f64,
    ) -> Vec<PairDistance> {
        let robot = self.robot;
        let frames = robot.frames(q);
        let base = robot.world_from_base;
        let placed: Vec<Pose> = robot
            .elements
            .iter()
            .map(|e| base * frames[e.frame] * e.frame_from_shape)
            .collect();
        let held_index =
            held.and_then(|(b, _)| self.world.bodies.iter().position(|s| &s.named.body == b));
        let world_from_held = held.map_or(Pose::identity(), |(_, tool_from_object)| {
            base * frames[robot.dof()] * robot.last_from_tool * tool_from_object
        });
        // Pairs are keyed by index while measuring (a link by its body, a scene body by its
        // place in the world) and named once at the end: names are strings.
        let link = |i: usize| Side::Link(robot.elements[i].body);
        let mut best: std::collections::BTreeMap<(Side, Side), f64> = Default::default();
        let mut keep = |a: Side, b: Side, pa: &Pose, ea: &Element, pb: &Pose, eb: &Element| {
            // A pair of elements whose lower bound is no nearer than the range, or than another
            // pair of the same two bodies already measured, cannot change the bodies' smallest
            // distance: skip its exact query (most of a hand's finger shapes, once one of them or
            // the palm is measured against what the hand touches).
            let bound = ea.distance_bound(pa, eb, pb);
            let nearest = best.get(&(a, b)).copied().unwrap_or(f64::INFINITY);
            if bound >= range.min(nearest) {
                return;
            }
            let d = signed_distance(pa, &ea.geometry, pb, &eb.geometry).unwrap_or(bound);
            if d < range {
                let entry = best.entry((a, b)).or_insert(f64::INFINITY);
                *entry = entry.min(d);
            }
        };
        for (s, body) in self.world.bodies.iter().enumerate() {
            let at = if Some(s) == held_index {
                world_from_held
            } else {
                self.world.place(&body.named.body, state)
            };
            for element in &self.scene_elements[s] {
                let pose = at * element.body_from_shape;
                if Some(s) == held_index {
                    continue;
                }
                for (i, e) in robot.elements.iter().enumerate() {
                    if e.frame == 0 && element.is_surface() {
                        continue;
                    }
                    keep(
                        link(i),
                        Side::Scene(s),
                        &placed[i],
                        &e.element,
                        &pose,
                        element,
                    );
                }
                if let Some(h) = held_index {
                    for he in &self.scene_elements[h] {
                        keep(
                            Side::Scene(h),
                            Side::Scene(s),
                            &(world_from_held * he.body_from_shape),
                            he,
                            &pose,
                            element,
                        );
                    }
                }
            }
        }
        for (i, a) in robot.elements.iter().enumerate() {
            for (j, b) in robot.elements.iter().enumerate().skip(i + 1) {
                if robot.checks_pair(a.body, b.body) {
                    keep(
                        link(i),
                        link(j),
                        &placed[i],
                        &a.element,
                        &placed[j],
                        &b.element,
                    );
                }
            }
            if let Some(h) = held_index {
                for he in &self.scene_elements[h] {
                    keep(
                        Side::Scene(h),
                        link(i),
                        &(world_from_held * he.body_from_shape),
                        he,
                        &placed[i],
                        &a.element,
                    );
                }
            }
        }
        let name = |side: Side| match side {
            Side::Link(body) => {
                let name = robot.bodies[body].clone();
                Named {
                    body: Body::Link(name.clone()),
                    name,
                }
            }
            Side::Scene(s) => self.world.bodies[s].named.clone(),
        };
        let best: std::collections::BTreeMap<(Named, Named), f64> = best
            .into_iter()
            .map(|((a, b), d)| ((name(a), name(b)), d))
            .collect();
        let mut out: Vec<PairDistance> = best
            .into_iter()
            .map(|((a, b), distance)| PairDistance { a, b, distance })
            .collect();
        out.sort_by(|x, y| x.distance.total_cmp(&y.distance));
        out
    }
}
