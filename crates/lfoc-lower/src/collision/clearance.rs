//! The clearance at given instants (`clearance_at`), measured as the check measures a
//! segment's clearance, for plots (`lfoc-preview`).

use std::collections::BTreeMap;

use super::check::{Checker, Pair, Setup, Side};
use super::element::Named;
use super::report::CollisionError;
use super::robot::RobotModel;
use super::scene::CollisionWorld;
use super::timeline::Timeline;
use crate::trajectory::Trajectory;

/// The smallest signed distance (m) over a set of pairs at one instant, and between which
/// bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct ClearanceSample {
    pub distance: f64,
    /// False when every pair was at least `EXACT_RANGE` apart by the bounding-sphere bound, so
    /// that `distance` is only a lower bound.
    pub exact: bool,
    pub pair: (Named, Named),
}

/// The clearance at one instant, split by what the robot is kept from: the scene (robot and
/// held elements against scene bodies), and itself (robot elements against each other, and the
/// held body against the links). `None` where no pair of that kind is checked. Allowed contacts
/// are not clearance (the check reports them apart, as `AllowedContact`s), so they are left out
/// here as there.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ClearanceAt {
    pub scene: Option<ClearanceSample>,
    pub robot: Option<ClearanceSample>,
}

impl ClearanceAt {
    /// The closest of the two, chosen as the check chooses (an exact distance over a bound).
    pub fn closest(&self) -> Option<&ClearanceSample> {
        match (&self.scene, &self.robot) {
            (Some(a), Some(b)) => Some(if closer(b.distance, b.exact, a.distance, a.exact) {
                b
            } else {
                a
            }),
            (a, b) => a.as_ref().or(b.as_ref()),
        }
    }
}

/// True when `d` (exact or a bound) replaces the current best `best`, as the check keeps its
/// segment minimum: an exact distance beats a bound, then the smaller one.
pub(super) fn closer(d: f64, exact: bool, best: f64, best_exact: bool) -> bool {
    (exact && !best_exact) || (exact == best_exact && d < best)
}

/// The clearance at each instant of `times` (s): what [`check_model`] measures for a segment's
/// clearance, at given instants instead of on its own schedule, for plots. The instant belongs
/// to the interval `Timeline::interval_at` gives, and the pairs, the held body and the allowed
/// contacts are that interval's: every pair the check counts toward the interval's clearance
/// (not the allowed ones, not the stand's exemptions) is measured at every instant. So at any
/// instant of an interval the curve is at least the check's reported minimum less
/// `REPORT_TOLERANCE`, and at the instant of that minimum it is at most the reported value.
/// Errors as [`check_model`].
pub fn clearance_at(
    world: &CollisionWorld,
    robot: &RobotModel,
    trajectory: &Trajectory,
    timeline: &Timeline,
    times: &[f64],
) -> Result<Vec<ClearanceAt>, CollisionError> {
    if !robot.accepts(trajectory.joint_names()) {
        return Err(CollisionError::Joints {
            expected: robot.joint_names.clone(),
            found: trajectory.joint_names().to_vec(),
        });
    }
    let checker = Checker::new(world, robot, trajectory);
    let mut setups: BTreeMap<usize, Setup> = BTreeMap::new();
    let mut samples = Vec::with_capacity(times.len());
    for &t in times {
        let Some(iv) = timeline.interval_at(t) else {
            samples.push(ClearanceAt::default());
            continue;
        };
        let setup = setups
            .entry(iv.segment)
            .or_insert_with(|| checker.setup(iv));
        let placed = checker.place(t, &setup.last_from_held, setup.held_elements);
        // [against the scene, within the robot]
        let mut best: [Option<(f64, bool, &Pair)>; 2] = [None, None];
        for pair in setup.pairs.iter().filter(|p| p.allowance.is_none()) {
            let (d, exact) =
                checker.measure(pair, &placed, &setup.scene_poses, setup.held_elements);
            let kind = usize::from(!matches!(pair.b, Side::Scene(..)));
            if best[kind].map_or(true, |(b, e, _)| closer(d, exact, b, e)) {
                best[kind] = Some((d, exact, pair));
            }
        }
        let sample = |b: Option<(f64, bool, &Pair)>| {
            b.map(|(distance, exact, pair)| ClearanceSample {
                distance,
                exact,
                pair: (checker.named(pair.a, iv), checker.named(pair.b, iv)),
            })
        };
        samples.push(ClearanceAt {
            scene: sample(best[0]),
            robot: sample(best[1]),
        });
    }
    Ok(samples)
}
