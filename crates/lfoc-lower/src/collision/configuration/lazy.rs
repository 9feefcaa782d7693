//! What the motion check needs besides the space: the pairs by the instant they are due, and
//! the robot placed at one configuration on demand.

use std::cmp::Ordering;

use lfoc_core::geometry::Pose;

use super::{measure, ConfigurationSpace, Pair, Side};

/// A pair due for its next look at path parameter `s`; ordered so that a `BinaryHeap` pops the
/// earliest first (ties by pair index, so the order is deterministic).
#[derive(Clone, Copy, Debug)]
pub(super) struct Due {
    pub(super) s: f64,
    pub(super) pair: usize,
}

impl PartialEq for Due {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Due {}

impl PartialOrd for Due {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Due {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .s
            .total_cmp(&self.s)
            .then_with(|| other.pair.cmp(&self.pair))
    }
}

/// The robot and held elements placed at one configuration on demand: the chain's frames once
/// per configuration, each element's pose the first time a pair asks for it.
pub(super) struct Lazy {
    frames: Vec<Pose>,
    robot: Vec<Option<Pose>>,
    held: Vec<Option<Pose>>,
}

impl Lazy {
    pub(super) fn new(space: &ConfigurationSpace<'_>) -> Lazy {
        Lazy {
            frames: Vec::new(),
            robot: vec![None; space.robot.elements.len()],
            held: vec![None; space.held.len()],
        }
    }

    /// Forget the placements and take the chain's frames at `q`.
    pub(super) fn at(&mut self, space: &ConfigurationSpace<'_>, q: &[f64]) {
        self.frames = space.robot.frames(q);
        self.robot.iter_mut().for_each(|p| *p = None);
        self.held.iter_mut().for_each(|p| *p = None);
    }

    fn pose(&mut self, space: &ConfigurationSpace<'_>, side: Side) -> Pose {
        let base = space.robot.world_from_base;
        match side {
            Side::Robot(i) => *self.robot[i].get_or_insert_with(|| {
                let e = &space.robot.elements[i];
                base * self.frames[e.frame] * e.frame_from_shape
            }),
            Side::Held(h) => *self.held[h]
                .get_or_insert_with(|| base * self.frames[space.robot.dof()] * space.held[h].0),
            Side::Scene(k) => space.scene[k].world_from_shape,
        }
    }

    /// [`ConfigurationSpace::distance`] at the configuration of the last [`Lazy::at`].
    pub(super) fn distance(
        &mut self,
        space: &ConfigurationSpace<'_>,
        pair: &Pair,
        exact_below: f64,
    ) -> f64 {
        let pa = self.pose(space, pair.a);
        let pb = self.pose(space, pair.b);
        measure(
            &pa,
            space.element(pair.a),
            &pb,
            space.element(pair.b),
            exact_below,
        )
    }
}
