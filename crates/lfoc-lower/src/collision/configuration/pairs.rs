//! Which pairs of collision elements the space checks, how fast each pair's distance can change
//! per unit joint motion, and how deep each may overlap: the collision check's pairs
//! (`check.rs` `pairs`) and limits at one moment.

use super::super::element::Body;
use super::super::timeline::{Allowance, Interval};
use super::super::CONTACT_TOLERANCE;
use super::{ConfigurationSpace, Pair, Side};

impl ConfigurationSpace<'_> {
    /// The pairs checked during `moment`: those the check looks at, minus the ones the interval
    /// allows at any depth.
    pub(super) fn checked_pairs(&self, moment: &Interval) -> Vec<Pair> {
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
        let mut push = |a: Side, b: Side, levers: Vec<f64>, allowance: Option<Allowance>| {
            let limit = allowance.map_or(CONTACT_TOLERANCE, |a| a.depth.max(CONTACT_TOLERANCE));
            if limit.is_finite() {
                pairs.push(Pair {
                    a,
                    b,
                    levers,
                    limit,
                    allowed: allowance.is_some(),
                });
            }
        };
        for (k, s) in self.scene.iter().enumerate() {
            if Some(s.body) == self.held_body {
                continue;
            }
            let scene_body = &self.world.bodies[s.body].named.body;
            for (i, e) in robot.elements.iter().enumerate() {
                let link = Body::Link(robot.bodies[e.body].clone());
                // A surface is cut at the front of the stationary body, which touches it.
                if e.frame == 0 && s.element.is_surface() {
                    continue;
                }
                push(
                    Side::Robot(i),
                    Side::Scene(k),
                    e.levers.clone(),
                    moment.allowance(&link, scene_body),
                );
            }
            if let Some(held) = &held_named {
                let allowance = moment.allowance(held, scene_body);
                for (h, levers) in held_levers.iter().enumerate() {
                    push(Side::Held(h), Side::Scene(k), levers.clone(), allowance);
                }
            }
        }
        for (i, a) in robot.elements.iter().enumerate() {
            for (j, b) in robot.elements.iter().enumerate().skip(i + 1) {
                if robot.checks_pair(a.body, b.body) {
                    let (low, high) = if a.frame <= b.frame { (a, b) } else { (b, a) };
                    let levers = relative(&high.levers, low.frame);
                    push(Side::Robot(i), Side::Robot(j), levers, None);
                }
            }
            if let Some(held) = &held_named {
                let link = Body::Link(robot.bodies[a.body].clone());
                let allowance = moment.allowance(held, &link);
                for (h, levers) in held_levers.iter().enumerate() {
                    let levers = relative(levers, a.frame);
                    push(Side::Held(h), Side::Robot(i), levers, allowance);
                }
            }
        }
        pairs
    }
}
