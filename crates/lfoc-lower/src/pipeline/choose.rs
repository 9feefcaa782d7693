//! The search over what the hand plan leaves to the robot: each grasp's roll about its approach
//! axis and the arm's first configuration.

use lfoc_check::checked;
use lfoc_core::diag::Diagnostic;

use super::posture_rank::{rank_grasps, GraspRank};
use super::stages::{collision_stage, refine_and_time, start_shift, Failure};
use super::start::Ends;
use super::transits::Corners;
use crate::collision::{ClearanceReport, Until};
use crate::plan::{GraspPosture, HandPlan, JointPath, TransitKind};
use crate::retarget::Retargeter;
use crate::trajectory::Trajectory;

/// What the hand plan leaves to each robot: the roll of every grasp among its equivalent ones
/// (`plan::GraspRolls`, by index) and the first configuration (`Retargeter::retarget_from`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Choice {
    /// Index into `plan.grasps[g].angles` per grasp.
    pub rolls: Vec<usize>,
    pub start: usize,
}

impl Choice {
    /// `start 0, rolls [45°, 0°]`: the choice in words, for diagnostics.
    pub fn describe(&self, plan: &HandPlan) -> String {
        let rolls: Vec<String> = self
            .angles(plan)
            .iter()
            .zip(self.lifts(plan).into_iter().zip(self.tilts(plan)))
            .map(|(a, (lift, tilt))| {
                let mut s = format!("{:.0}°", a.to_degrees());
                if lift != 0.0 {
                    s += &format!(" {:.1} cm up", lift * 100.0);
                }
                if tilt != 0.0 {
                    s += &format!(" tilted {:.0}°", tilt.to_degrees());
                }
                s
            })
            .collect();
        format!("start {}, rolls [{}]", self.start, rolls.join(", "))
    }

    /// The raise (m) this choice gives the grasps of `plan` (`GraspRolls::lifts`).
    pub fn lifts(&self, plan: &HandPlan) -> Vec<f64> {
        plan.grasps
            .iter()
            .zip(&self.rolls)
            .map(|(g, &k)| g.lifts.get(k).copied().unwrap_or(0.0))
            .collect()
    }

    /// The tilt (rad) this choice gives the grasps of `plan` (`GraspRolls::tilts`).
    pub fn tilts(&self, plan: &HandPlan) -> Vec<f64> {
        plan.grasps
            .iter()
            .zip(&self.rolls)
            .map(|(g, &k)| g.tilts.get(k).copied().unwrap_or(0.0))
            .collect()
    }

    /// The roll angles (rad) this choice gives the grasps of `plan`.
    pub fn angles(&self, plan: &HandPlan) -> Vec<f64> {
        plan.grasps
            .iter()
            .zip(&self.rolls)
            .map(|(g, &k)| g.angles[k])
            .collect()
    }
}

/// Other first configurations tried after the rule's own (`Retargeter::retarget_from`).
pub const START_VARIANTS: usize = 2;
/// Most candidates `choose` lowers before it gives up.
pub const MAX_ATTEMPTS: usize = 96;
/// Consecutive candidates failing of one cause (`tried::cause_key`: the same code, place and
/// message but for its numbers) after which `choose` stops: what no roll, raise, tilt or first
/// configuration among them changed is not a matter of the choice.
pub const SAME_CAUSE_LIMIT: usize = 12;

/// One plan lowered onto one robot.
pub struct Chosen {
    /// The plan the robot executes: the hand plan with the chosen grasp rolls.
    pub plan: HandPlan,
    pub choice: Choice,
    pub path: JointPath,
    pub trajectory: Trajectory,
    pub deviation: (f64, f64),
    pub clearance: ClearanceReport,
}

/// Lower `plan` with the first choice that is reachable, within the deviation bounds and
/// collision-free.
///
/// The hand plan fixes every grasp up to its target's symmetry about the approach line and
/// leaves the arm's first configuration to the robot. The search walks those choices like an
/// odometer, most significant digit first: the start variant, then grasp 0's roll, grasp 1's, …
/// A candidate that fails at segment `f` blames the grasp whose segments hold `f` (a transit
/// belongs to the grasp it leads to) and advances that grasp's roll, resetting the later ones;
/// a grasp out of rolls carries into the one before it, and grasp 0 into the start variant.
/// The first candidate is the plan's own rule with start 0, so a program that lowers as written
/// lowers exactly as before. When all candidates fail (or `MAX_ATTEMPTS` are spent, or
/// `SAME_CAUSE_LIMIT` in a row failed of one cause), the error
/// is that of the candidate that got furthest (`Failure::progress`; the first of those on a tie),
/// with a note of how many candidates were tried: an error in the grasp that no roll repairs is
/// reported on the grasp, and a joint limit three tasks later is not hidden behind it.
pub fn choose(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
) -> Result<Chosen, Vec<Diagnostic>> {
    let ends = Ends::home(retargeter.target());
    choose_within(program, retargeter, plan, &ends, MAX_ATTEMPTS)
}

/// [`choose`] from and to the given ends (`Ends::resolve`: `--start`, `--end`).
pub fn choose_with(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    ends: &Ends,
) -> Result<Chosen, Vec<Diagnostic>> {
    choose_within(program, retargeter, plan, ends, MAX_ATTEMPTS)
}

/// [`choose_with`] with at most `max_attempts` candidates (each way, with and without the
/// posture pull): the placement search lowers many placements and gives each a smaller budget.
pub fn choose_within(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    ends: &Ends,
    max_attempts: usize,
) -> Result<Chosen, Vec<Diagnostic>> {
    // With a Labanotation, each grasp's candidates best posture first (`posture_rank`).
    let ranks = rank_grasps(retargeter, plan);
    search(program, retargeter, plan, ends, max_attempts, &ranks)
}

/// The search of [`choose_within`] over each grasp's candidates in the order `ranks` gives
/// (the expansion's order where it gives none: `&[]` is the search without the ranking, which
/// the agreement benchmark compares against).
pub fn search(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    ends: &Ends,
    max_attempts: usize,
    ranks: &[GraspRank],
) -> Result<Chosen, Vec<Diagnostic>> {
    let counts: Vec<usize> = plan.grasps.iter().map(|g| g.angles.len().max(1)).collect();
    // The odometer runs over positions in each grasp's order; `choice` is what they select.
    let mut at = Choice {
        rolls: vec![0; counts.len()],
        start: 0,
    };
    let mut furthest: Option<(Failure, Option<Box<Motion>>)> = None;
    let mut attempts = 0;
    // Per failed candidate, the choice in words and its first diagnostic, for the final error.
    let mut tried: Vec<(String, Option<Diagnostic>)> = Vec::new();
    // The cause of the latest failures and how many in a row had it.
    let mut same: (Option<super::tried::CauseKey>, usize) = (None, 0);
    loop {
        attempts += 1;
        let choice = Choice {
            rolls: (at.rolls.iter().enumerate())
                .map(|(g, &p)| ranks.get(g).map_or(p, |r| r.order[p]))
                .collect(),
            start: at.start,
        };
        let (angles, lifts, tilts) = (choice.angles(plan), choice.lifts(plan), choice.tilts(plan));
        let rolled = plan.adjusted(&angles, &lifts, &tilts);
        // The open hand on the surface of what it grasps, not in it (issue 20, item 2).
        let standoffs = super::closing::standoffs(program, retargeter.target(), &rolled);
        let rolled = if standoffs.iter().any(|s| *s > 0.0) {
            plan.adjusted_standing_off(&angles, &lifts, &tilts, &standoffs)
        } else {
            rolled
        };
        match attempt(program, retargeter, &rolled, choice.start, ends) {
            Ok((executed, mut path, trajectory, deviation, clearance)) => {
                path.grasp_postures = grasp_postures(ranks, &choice);
                return Ok(Chosen {
                    plan: executed,
                    choice,
                    path,
                    trajectory,
                    deviation,
                    clearance,
                });
            }
            Err((failure, motion)) => {
                let blamed = blamed_grasp(plan, failure.segment);
                tried.push((choice.describe(plan), failure.diagnostics.first().cloned()));
                let key = failure.diagnostics.first().map(super::tried::cause_key);
                same = if key.is_some() && key == same.0 {
                    (key, same.1 + 1)
                } else {
                    (key, 1)
                };
                if furthest
                    .as_ref()
                    .map_or(true, |(f, _)| failure.progress() > f.progress())
                {
                    furthest = Some((failure, motion));
                }
                if attempts >= max_attempts
                    || same.1 >= SAME_CAUSE_LIMIT
                    || !advance(&mut at, &counts, blamed)
                {
                    break;
                }
            }
        }
    }
    // The pull toward the demonstrated posture along the path is a preference: when no candidate
    // lowers with it, the same search runs without it (the first configuration still follows
    // the posture, and the output's `laban` report says how close the arm came).
    if !plan.demonstrated.is_empty() && retargeter.set_posture_pull(false) {
        let without = search(program, retargeter, plan, ends, max_attempts, ranks);
        retargeter.set_posture_pull(true);
        if without.is_ok() {
            return without;
        }
    }
    // The failure reported, in full: a collision the search found by its first instant is
    // checked again to the end (every segment and cause, each at its deepest).
    let mut diagnostics = match furthest {
        None => Vec::new(),
        Some((f, None)) => f.diagnostics,
        Some((f, Some(m))) => {
            let (target, until) = (retargeter.target(), Until::End);
            match collision_stage(program, target, &m.plan, &m.path, &m.trajectory, until) {
                Err((full, _)) => full,
                // The same motion collided when checked to its first collision.
                Ok(_) => f.diagnostics,
            }
        }
    };
    if attempts > 1 {
        if let Some(d) = diagnostics.first_mut() {
            d.notes.push(format!(
                "lfoc tried {attempts} choices of grasp roll about the approach axis (with the \
                 raise along the object and the tilt of the approach each roll needs) and of \
                 the arm's first configuration on {}; none was reachable and collision-free, \
                 and this is the one that got furthest; the notes below group every candidate by what \
                 stopped it",
                retargeter.target().name
            ));
            // What stopped them, one note per cause (`tried`).
            d.notes.extend(super::tried::notes(&tried));
        }
    }
    Err(diagnostics)
}

/// Per grasp, where the chosen candidate stood in the posture ranking and its score (empty
/// without a Labanotation).
fn grasp_postures(ranks: &[GraspRank], choice: &Choice) -> Vec<GraspPosture> {
    ranks
        .iter()
        .zip(&choice.rolls)
        .map(|(r, &k)| GraspPosture {
            rank: r.rank_of(k),
            of: r.order.len(),
            score: r.scores.get(k).copied().flatten(),
        })
        .collect()
}

/// The grasp whose segments hold segment `f` (a transit counts for the grasp it leads to), or
/// `None` before the first grasp.
fn blamed_grasp(plan: &HandPlan, f: usize) -> Option<usize> {
    plan.grasps
        .iter()
        .rposition(|g| g.transit.unwrap_or(g.first) <= f)
}

/// Advance the odometer at digit `blamed` (see [`choose`]); false when every choice is spent.
fn advance(choice: &mut Choice, counts: &[usize], blamed: Option<usize>) -> bool {
    let mut digit = blamed;
    while let Some(g) = digit {
        for later in &mut choice.rolls[g + 1..] {
            *later = 0;
        }
        if choice.rolls[g] + 1 < counts[g] {
            choice.rolls[g] += 1;
            return true;
        }
        choice.rolls[g] = 0;
        digit = g.checked_sub(1);
    }
    for roll in &mut choice.rolls {
        *roll = 0;
    }
    if choice.start < START_VARIANTS {
        choice.start += 1;
        return true;
    }
    false
}

/// The lowering of one candidate: the plan the robot executes (with its start segment), its
/// joint path, trajectory, largest deviation and clearance.
type Attempt = (HandPlan, JointPath, Trajectory, (f64, f64), ClearanceReport);

/// A candidate's timed motion: the plan it executes, its joint path and trajectory.
struct Motion {
    plan: HandPlan,
    path: JointPath,
    trajectory: Trajectory,
}

/// Lower one candidate: retarget from start variant `start`, lower the transits, time, refine,
/// check collisions. When the collision check finds the first collision in a planned transit
/// timed as one smooth motion, the candidate is lowered again resting at the planned
/// waypoints, so that it executes the planner's polyline (`transits` module doc, step 3). A
/// failure's segment is one of `plan`.
///
/// The check stops at the first collision (all the search needs of a candidate that fails);
/// such a failure comes with its motion, so that the whole check can report it in full should
/// it be the one reported.
fn attempt(
    program: &checked::Program,
    retargeter: &mut Retargeter,
    plan: &HandPlan,
    start: usize,
    ends: &Ends,
) -> Result<Attempt, (Failure, Option<Box<Motion>>)> {
    // At rest at every waypoint of a planned transit: the executed motion is then the
    // planner's polyline, which its conservative motion check proved collision-free
    // (a spline through the waypoints leaves it, and the check over time samples it).
    let mut corners = Corners::Stop;
    loop {
        let (executed, path, trajectory, deviation) =
            refine_and_time(program, retargeter, plan, start, (ends, corners))
                .map_err(|f| (f, None))?;
        let shift = start_shift(&executed);
        let target = retargeter.target();
        let until = Until::FirstCollision;
        match collision_stage(program, target, &executed, &path, &trajectory, until) {
            Ok(clearance) => return Ok((executed, path, trajectory, deviation, clearance)),
            Err((_, segment))
                if corners == Corners::Pass
                    && path
                        .transit(segment)
                        .is_some_and(|t| t.how == TransitKind::Planned) =>
            {
                corners = Corners::Stop;
            }
            Err((diagnostics, segment)) => {
                let failure = Failure {
                    diagnostics,
                    segment: segment.saturating_sub(shift),
                    timed: true,
                };
                let motion = Motion {
                    plan: executed,
                    path,
                    trajectory,
                };
                return Err((failure, Some(Box::new(motion))));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{advance, Choice, START_VARIANTS};

    fn choice(rolls: &[usize], start: usize) -> Choice {
        Choice {
            rolls: rolls.to_vec(),
            start,
        }
    }

    #[test]
    fn the_blamed_grasp_advances_and_later_ones_reset() {
        let counts = [2, 3, 2];
        let mut c = choice(&[0, 0, 1], 0);
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[0, 1, 0], 0));
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[0, 2, 0], 0));
        // Grasp 1 is out of rolls: it carries into grasp 0.
        assert!(advance(&mut c, &counts, Some(1)));
        assert_eq!(c, choice(&[1, 0, 0], 0));
    }

    #[test]
    fn grasp_zero_out_of_rolls_carries_into_the_start_variant() {
        let counts = [2];
        let mut c = choice(&[1], 0);
        assert!(advance(&mut c, &counts, Some(0)));
        assert_eq!(c, choice(&[0], 1));
        // A failure before the first grasp blames no grasp: the next start variant.
        assert!(advance(&mut c, &counts, None));
        assert_eq!(c, choice(&[0], 2));
    }

    #[test]
    fn the_search_ends_when_every_choice_is_spent() {
        let counts = [2];
        let mut c = choice(&[1], START_VARIANTS);
        assert!(!advance(&mut c, &counts, Some(0)));
        let mut none = choice(&[], START_VARIANTS);
        assert!(!advance(&mut none, &[], None));
    }
}
