//! The manifest's tables checked against the chain: planner limits, body roles, poses, the `[home]`
//! configuration, and the hand file a manifest names.

use std::collections::BTreeMap;
use std::path::Path;

use crate::chain::Chain;
use crate::hand::{self, Hand};
use crate::manifest::{Manifest, PoseSpec};
use lfoc_core::geometry::Pose;
use lfoc_core::world::World;

use super::{BodyRoles, TargetError};

pub(super) fn pose(spec: &PoseSpec, what: &str) -> Result<Pose, String> {
    hand::pose_of(&spec.xyz, &spec.rpy, what)
}

pub(super) fn load_hand(world: &dyn World, dir: &Path, name: &str) -> Result<Hand, TargetError> {
    if name.ends_with(".toml") {
        let path = dir.join(name);
        let text = world.read(&path)?;
        return Ok(Hand::parse(&text, &path)?);
    }
    match Hand::bundled(name) {
        Some(hand) => Ok(hand?),
        None => Err(TargetError::Manifest {
            file: dir.join("manifest.toml"),
            reason: format!(
                "hand = \"{name}\" is not a bundled hand ({}) nor a .toml path",
                hand::BUNDLED
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }),
    }
}

pub(super) fn limits(m: &Manifest, chain: &Chain) -> Result<(Vec<f64>, Vec<f64>), String> {
    if let Some(extra) = m
        .limits
        .keys()
        .find(|k| !chain.joints.iter().any(|j| &j.name == *k))
    {
        return Err(format!(
            "[limits.{extra}]: {extra} is not a joint of the chain ({})",
            chain.joint_names().join(", ")
        ));
    }
    let mut velocity = Vec::with_capacity(chain.dof());
    let mut acceleration = Vec::with_capacity(chain.dof());
    for joint in &chain.joints {
        let l = m.limits.get(&joint.name).ok_or_else(|| {
            format!(
                "[limits.{}] is missing: every chain joint needs velocity and acceleration limits",
                joint.name
            )
        })?;
        for (what, v) in [("velocity", l.velocity), ("acceleration", l.acceleration)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "[limits.{}] {what} = {v} must be a positive number",
                    joint.name
                ));
            }
        }
        if l.velocity > joint.velocity {
            return Err(format!(
                "[limits.{}] velocity = {} exceeds the URDF's limit {}; the manifest may only tighten it",
                joint.name, l.velocity, joint.velocity
            ));
        }
        velocity.push(l.velocity);
        acceleration.push(l.acceleration);
    }
    Ok((velocity, acceleration))
}

pub(super) fn roles(m: &Manifest, chain: &Chain) -> Result<BodyRoles, String> {
    let index = |role: &str, names: &[String]| -> Result<Vec<usize>, String> {
        names
            .iter()
            .map(|n| {
                chain
                    .joints
                    .iter()
                    .position(|j| &j.name == n)
                    .ok_or_else(|| format!("[roles] {role}: {n} is not a joint of the chain"))
            })
            .collect()
    };
    let roles = BodyRoles {
        positional: index("positional", &m.roles.positional)?,
        configurational: index("configurational", &m.roles.configurational)?,
        orientational: index("orientational", &m.roles.orientational)?,
    };
    let mut assigned: BTreeMap<usize, ()> = BTreeMap::new();
    for &j in roles
        .positional
        .iter()
        .chain(&roles.configurational)
        .chain(&roles.orientational)
    {
        assigned.insert(j, ());
    }
    if let Some(j) = (0..chain.dof()).find(|j| !assigned.contains_key(j)) {
        return Err(format!(
            "[roles]: {} has no role; every chain joint needs at least one",
            chain.joints[j].name
        ));
    }
    Ok(roles)
}

/// The `[home]` table in chain order: `None` when it is empty; an error naming the joint when it
/// names a joint outside the chain, misses a chain joint, or puts one outside its limits.
pub(super) fn home(m: &Manifest, chain: &Chain) -> Result<Option<Vec<f64>>, String> {
    if m.home.is_empty() {
        return Ok(None);
    }
    for joint in m.home.keys() {
        if !chain.joints.iter().any(|j| &j.name == joint) {
            return Err(format!(
                "[home] {joint} is not a joint of the chain {} → {}",
                chain.base_link, chain.tip_link
            ));
        }
    }
    let mut q = Vec::with_capacity(chain.dof());
    for j in &chain.joints {
        let v = *m.home.get(&j.name).ok_or_else(|| {
            format!(
                "[home] has no value for {}: give every chain joint, or no [home]",
                j.name
            )
        })?;
        if !v.is_finite() || (j.is_limited() && !(v >= j.lower && v <= j.upper)) {
            return Err(format!(
                "[home] {} = {v} is outside its limits [{}, {}]",
                j.name, j.lower, j.upper
            ));
        }
        q.push(v);
    }
    Ok(Some(q))
}
