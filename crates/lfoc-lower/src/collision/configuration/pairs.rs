//! Which pairs of collision elements the space checks, and how fast each pair's distance can
//! change per unit joint motion: the collision check's pairs (`check.rs` `pairs`) at one moment.

use lfoc_core::geometry::Pose;

use super::super::element::Body;
use super::super::parry::signed_distance;
use super::super::timeline::Interval;
use super::super::CONTACT_TOLERANCE;
use super::{ConfigurationSpace, Pair, Side};

impl ConfigurationSpace<'_> {
    /// The robot bodies that overlap a (cut) surface at `reference`: they stand beside it, as
    /// `check.rs` exempts them from the trajectory's first configuration on.
    pub(super) fn exemptions(&self, reference: &[f64]) -> Vec<(usize, usize)> {
        let placed = self.place(reference);
        let mut exempt = Vec::new();
        for s in self.scene.iter().filter(|s| s.element.is_surface()) {
            for (i, e) in self.robot.elements.iter().enumerate() {
                let d = signed_distance(
                    &placed.robot[i],
                    &e.element.geometry,
                    &s.world_from_shape,
                    &s.element.geometry,
                )
                .unwrap_or(f64::INFINITY);
                if d < -CONTACT_TOLERANCE && !exempt.contains(&(e.body, s.body)) {
                    exempt.push((e.body, s.body));
                }
            }
        }
        exempt
    }

    pub(super) fn checked_pairs(&self, moment: &Interval, exempt: &[(usize, usize)]) -> Vec<Pair> {
        let robot = self.robot;
        let relative = |levers: &[f64], frame: usize| -> Vec<f64> {
            let mut l = levers.to_vec();
            l.iter_mut().take(frame).for_each(|x| *x = 0.0);
            l
        };
        let held_levers: Vec<Vec<f64>> = self
            .held
            .iter()
            .map(|(pose, e)| robot.levers(robot.dof(), pose, e.radius))
            .collect();
        let held_named = self
            .held_body
            .map(|i| self.world.bodies[i].named.body.clone());
        let mut pairs = Vec::new();
        for (k, s) in self.scene.iter().enumerate() {
            if Some(s.body) == self.held_body {
                continue;
            }
            let scene_body = &self.world.bodies[s.body].named.body;
            for (i, e) in robot.elements.iter().enumerate() {
                let link = Body::Link(robot.bodies[e.body].clone());
                let stand = e.frame == 0 && s.element.is_surface();
                if stand || exempt.contains(&(e.body, s.body)) || moment.allows(&link, scene_body) {
                    continue;
                }
                pairs.push(Pair {
                    a: Side::Robot(i),
                    b: Side::Scene(k),
                    levers: e.levers.clone(),
                });
            }
            if let Some(held) = &held_named {
                if !moment.allows(held, scene_body) {
                    for (h, levers) in held_levers.iter().enumerate() {
                        pairs.push(Pair {
                            a: Side::Held(h),
                            b: Side::Scene(k),
                            levers: levers.clone(),
                        });
                    }
                }
            }
        }
        for (i, a) in robot.elements.iter().enumerate() {
            for (j, b) in robot.elements.iter().enumerate().skip(i + 1) {
                if robot.checks_pair(a.body, b.body) {
                    let (low, high) = if a.frame <= b.frame { (a, b) } else { (b, a) };
                    pairs.push(Pair {
                        a: Side::Robot(i),
                        b: Side::Robot(j),
                        levers: relative(&high.levers, low.frame),
                    });
                }
            }
            if let Some(held) = &held_named {
                let link = Body::Link(robot.bodies[a.body].clone());
                if !moment.allows(held, &link) {
                    for (h, levers) in held_levers.iter().enumerate() {
                        pairs.push(Pair {
                            a: Side::Held(h),
                            b: Side::Robot(i),
                            levers: relative(levers, a.frame),
                        });
                    }
                }
            }
        }
        pairs
    }
}
