//! Placement search: where the robot base should stand for a program to compile
//! (`lfoc place`, `lfoc compile --base auto`).
//!
//! The program fixes the scene; the target's manifest fixes where the robot stands
//! (`[placement]`) and how far it may be moved (`[placement_search]`: offsets in x, y, yaw and,
//! where the manifest allows it, height; `Target::placement_search`). The program is parsed,
//! checked and expanded once; the hand plan does not depend on the base. Then:
//!
//! 1. **Coarse.** The grid of the box at twice the steps ([`XY_STEP`], [`Z_STEP`],
//!    [`YAW_STEP`]: 0.1 m, 0.1 m, 30°), nearest the manifest's placement first. A candidate at
//!    least [`SPREAD`] m or [`SPREAD_YAW`] rad from every candidate lowered before it goes
//!    through the cheap filter: inverse kinematics of the program's key poses (`reach`: the
//!    start and the end of every segment, so the grasp, lift, via points, landing and release,
//!    each grasp under the first of its rolls, raises and tilts that reaches) from that base, no
//!    timing, no collisions. One that passes is lowered in full (`pipeline::choose_within`:
//!    retarget, time, deviation and collision check, [`ATTEMPTS_PER_PLACEMENT`] candidates),
//!    until [`MAX_COMPILES`] are lowered or two more than asked for (at least
//!    [`DEFAULT_BEST`]) lower, so `compile --base auto` takes what `lfoc place` prints first.
//! 2. **Refine.** From the best so far, one fine step along each axis, while the best improves
//!    (at most [`REFINE_COMPILES`] more lowerings).
//!
//! Each placement that lowers gets its smallest clearance (the collision check's) and its
//! reach margin (how much further from the arm its key poses could be, `Reach::margin`); they
//! are ranked by [`Placement::score`], ties to the smaller move. Everything is deterministic: a
//! fixed grid, a fixed order, seeded IK, no clock.

mod reach;

pub use reach::{KeyPoses, Reach, MARGIN_CAP};

use lfoc_check as check;
use lfoc_check::checked;
use lfoc_core::diag::{self, Diagnostic};
use lfoc_core::geometry::{pose, Pose, Quat, Vec3};
use lfoc_core::world::World;
use lfoc_robot::meshes::LoadOptions;
use lfoc_robot::target::Target;
use lfoc_syntax::library::Library;

use crate::collision::Named;
use crate::pipeline::{
    arm_stage, choose_within, expand_stage, named_hands, with_target_hand, Choice, Ends,
    SceneEstimates,
};
use crate::plan::HandPlan;
use crate::retarget::Retargeter;

/// Grid steps of the search: 5 cm in x and y, 5 cm in height, 15° in yaw.
pub const XY_STEP: f64 = 0.05;
pub const Z_STEP: f64 = 0.05;
pub const YAW_STEP: f64 = std::f64::consts::PI / 12.0;
/// Most candidates lowered in full.
pub const MAX_COMPILES: usize = 12;
/// How far apart (m, or rad of yaw) two fully lowered candidates are at least.
pub const SPREAD: f64 = 0.10;
pub const SPREAD_YAW: f64 = std::f64::consts::PI / 6.0;
/// The clearance and the reach margin count toward the score up to these (m).
pub const CLEARANCE_CAP: f64 = 0.05;
/// How many placements the search returns by default.
pub const DEFAULT_BEST: usize = 3;

/// What to search for.
#[derive(Clone, Debug)]
pub struct PlaceOptions {
    /// How many placements to return, best first (≥ 1).
    pub best: usize,
    /// Execution-time object poses, as `compile --scene`.
    pub scene: Option<SceneEstimates>,
}

impl Default for PlaceOptions {
    fn default() -> Self {
        PlaceOptions {
            best: DEFAULT_BEST,
            scene: None,
        }
    }
}

/// One base placement for which the whole program lowers.
#[derive(Clone, Debug)]
pub struct Placement {
    /// The base in the world: what `compile --base` takes.
    pub world_from_base: Pose,
    /// `x, y, z` (m) and `yaw` (rad) of `world_from_base`.
    pub xyz_yaw: [f64; 4],
    /// The move from the manifest's placement: `dx, dy, dz` (m), `dyaw` (rad).
    pub offset: [f64; 4],
    /// The smallest clearance of the lowered program (m) and between which bodies; `None`
    /// when no pair was checked.
    pub clearance: Option<(f64, Named, Named)>,
    /// How much further (m) the key poses could be from the arm and still be reached, up to
    /// [`MARGIN_CAP`].
    pub reach_margin: f64,
    /// The grasp rolls and first configuration the lowering chose there.
    pub choice: Choice,
    /// `min(clearance, CLEARANCE_CAP) + min(reach_margin, MARGIN_CAP)` (m): larger is better.
    pub score: f64,
}

impl Placement {
    /// Size of the move from the manifest's placement (m; a radian of yaw counts 0.3 m, about
    /// how far it swings the hand): the tie-break between equal scores.
    pub fn moved(&self) -> f64 {
        let [dx, dy, dz, dyaw] = self.offset;
        (dx * dx + dy * dy + dz * dz).sqrt() + 0.3 * dyaw.abs()
    }
}

/// The search's result: the best placements and what it looked at.
#[derive(Clone, Debug)]
pub struct Search {
    pub target: String,
    /// Best first; at most `PlaceOptions::best`, never empty.
    pub placements: Vec<Placement>,
    /// Grid points in the box; those put through the reach filter (the ones far enough from
    /// every candidate picked before them); those that passed it, each lowered in full; those
    /// lowered without error.
    pub candidates: usize,
    pub tested: usize,
    pub compiled: usize,
    pub lowered: usize,
    /// Whether the manifest's own placement lowers (`None`: it failed the reach filter or was
    /// not among the candidates lowered).
    pub default_lowers: Option<bool>,
    /// IK solves run by the filter and the margins.
    pub solves: usize,
}

/// Load the target through `world`, then [`place_with`].
pub fn place(
    world: &dyn World,
    source: &str,
    target: &str,
    load: &LoadOptions,
    options: &PlaceOptions,
) -> Result<Search, Vec<Diagnostic>> {
    let target = Target::load_with(world, target, load).map_err(|e| vec![e.to_diagnostic()])?;
    place_with(source, &target, options)
}

/// Parse, check and expand `source` once, then search the placements of `target` around its
/// `world_from_base` within its `placement_search` box (module doc).
pub fn place_with(
    source: &str,
    target: &Target,
    options: &PlaceOptions,
) -> Result<Search, Vec<Diagnostic>> {
    let library = Library::standard();
    let (mut ast, diagnostics) = lfoc_syntax::parse(source, &library);
    if diag::has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    if let Some(scene) = &options.scene {
        scene.apply(&mut ast).map_err(|d| vec![d])?;
    }
    let checked = check::check(source, &ast, &library, check::Options::default());
    let program = match checked.program {
        Some(p) if !diag::has_errors(&checked.diagnostics) => p,
        _ => return Err(checked.diagnostics),
    };
    arm_stage(target, &named_hands(&ast))?;
    let (substituted, _) = with_target_hand(&program, target);
    let program = substituted.unwrap_or(program);
    let plan = expand_stage(&program, target)?;
    search(&program, &plan, target, options)
}

/// The grid of the box with steps `factor` × ([`XY_STEP`], [`Z_STEP`], [`YAW_STEP`]), nearest
/// the manifest's placement first (then by x, y, z, yaw), as offsets `dx, dy, dz, dyaw`.
pub fn grid(target: &Target, factor: f64) -> Vec<[f64; 4]> {
    let r = target.placement_search;
    let axis = |(lo, hi): (f64, f64), step: f64| -> Vec<f64> {
        // Whole steps from 0 that fall in the range, and the range's ends.
        let mut v: Vec<f64> = ((lo / step).ceil() as i64..=(hi / step).floor() as i64)
            .map(|k| k as f64 * step)
            .collect();
        for end in [lo, hi] {
            if !v.iter().any(|x| (x - end).abs() < 1e-9) {
                v.push(end);
            }
        }
        v.sort_by(f64::total_cmp);
        v
    };
    let mut out = Vec::new();
    for &dx in &axis(r.x, factor * XY_STEP) {
        for &dy in &axis(r.y, factor * XY_STEP) {
            for &dz in &axis(r.z, factor * Z_STEP) {
                for &dyaw in &axis(r.yaw, factor * YAW_STEP) {
                    out.push([dx, dy, dz, dyaw]);
                }
            }
        }
    }
    let size = |o: &[f64; 4]| (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt() + 0.3 * o[3].abs();
    // A stable sort: equal moves keep the x, y, z, yaw order.
    out.sort_by(|a, b| size(a).total_cmp(&size(b)));
    out
}

/// `world_from_base` moved by `offset` (`dx, dy, dz` in the world, `dyaw` about world z
/// through the base origin).
pub fn moved_base(world_from_base: &Pose, offset: &[f64; 4]) -> Pose {
    let turn = Quat::from_axis_angle(&Vec3::z_axis(), offset[3]);
    pose(
        world_from_base.translation.vector + Vec3::new(offset[0], offset[1], offset[2]),
        turn * world_from_base.rotation,
    )
}

/// The search over an expanded plan (module doc).
pub fn search(
    program: &checked::Program,
    plan: &HandPlan,
    target: &Target,
    options: &PlaceOptions,
) -> Result<Search, Vec<Diagnostic>> {
    let probe = Retargeter::new(target.clone()).map_err(|e| vec![e.to_diagnostic(None)])?;
    let reach = Reach::new(probe.tool_chain()).ok_or_else(|| {
        vec![Diagnostic::error(
            "lfoc::place::chain",
            format!(
                "the chain of target `{}` cannot be solved by IK",
                target.name
            ),
        )]
    })?;
    let mut s = Searcher {
        program,
        plan,
        target,
        key: KeyPoses::of(plan),
        reach,
        tried: Vec::new(),
        tested: 0,
        compiled: 0,
        found: Vec::new(),
        first_failure: None,
        default_lowers: None,
    };
    // Independent of `best` up to `DEFAULT_BEST`, so that `compile --base auto` takes the first
    // placement `lfoc place` prints.
    let wanted = options.best.max(DEFAULT_BEST) + EXTRA_FOUND;
    // Phase 1: the coarse grid, nearest first, spread, until enough placements lower.
    let coarse = grid(target, 2.0);
    let mut picked: Vec<[f64; 4]> = Vec::new();
    for o in &coarse {
        if s.compiled == MAX_COMPILES || s.found.len() >= wanted {
            break;
        }
        let far = picked.iter().all(|p| {
            let d = ((o[0] - p[0]).powi(2) + (o[1] - p[1]).powi(2) + (o[2] - p[2]).powi(2)).sqrt();
            d >= SPREAD - 1e-9 || (o[3] - p[3]).abs() >= SPREAD_YAW - 1e-9
        });
        if far && s.try_offset(o)? {
            picked.push(*o);
        }
    }
    // Phase 2: from the best so far, a step of the fine grid along each axis while it improves.
    let fine = grid(target, 1.0);
    let steps = [XY_STEP, XY_STEP, Z_STEP, YAW_STEP];
    let mut refined = 0;
    while let Some(best) = s.best().map(|p| (p.offset, p.score)) {
        let before = best.1;
        for axis in 0..4 {
            for sign in [-1.0, 1.0] {
                let mut o = best.0;
                o[axis] += sign * steps[axis];
                let Some(o) = fine
                    .iter()
                    .find(|g| (0..4).all(|i| (g[i] - o[i]).abs() < 1e-9))
                else {
                    continue;
                };
                if refined < REFINE_COMPILES && s.try_offset(o)? {
                    refined += 1;
                }
            }
        }
        if refined >= REFINE_COMPILES || s.best().map_or(true, |p| p.score <= before) {
            break;
        }
    }
    let mut found = s.found;
    let lowered = found.len();
    found.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then(a.moved().total_cmp(&b.moved()))
    });
    found.truncate(options.best.max(1));
    if found.is_empty() {
        return Err(vec![none_found(
            target,
            &s.key,
            fine.len(),
            s.tested,
            s.compiled,
            s.first_failure,
        )]);
    }
    Ok(Search {
        target: target.name.clone(),
        placements: found,
        candidates: fine.len(),
        tested: s.tested,
        compiled: s.compiled,
        lowered,
        default_lowers: s.default_lowers,
        solves: s.reach.solves,
    })
}

/// Placements lowered beyond the number asked for before the coarse phase stops.
const EXTRA_FOUND: usize = 2;
/// Most lowerings of the refinement phase.
pub const REFINE_COMPILES: usize = 8;
/// Candidates each lowering may try (`choose_within`): 8 rolls from two first configurations.
pub const ATTEMPTS_PER_PLACEMENT: usize = 16;

/// The state of one search.
struct Searcher<'a> {
    program: &'a checked::Program,
    plan: &'a HandPlan,
    target: &'a Target,
    key: KeyPoses,
    reach: Reach,
    /// Offsets already put through the filter.
    tried: Vec<[f64; 4]>,
    tested: usize,
    compiled: usize,
    found: Vec<Placement>,
    first_failure: Option<Vec<Diagnostic>>,
    default_lowers: Option<bool>,
}

impl Searcher<'_> {
    fn best(&self) -> Option<&Placement> {
        self.found.iter().reduce(|best, p| {
            if p.score > best.score || (p.score == best.score && p.moved() < best.moved()) {
                p
            } else {
                best
            }
        })
    }

    /// Filter the placement at `offset` and lower it in full when it passes; whether it was
    /// lowered (successfully or not). An offset already tried is not tried again.
    fn try_offset(&mut self, offset: &[f64; 4]) -> Result<bool, Vec<Diagnostic>> {
        if self.tried.contains(offset) {
            return Ok(false);
        }
        self.tried.push(*offset);
        self.tested += 1;
        let world_from_base = moved_base(&self.target.world_from_base, offset);
        if self.reach.reaches(&self.key, &world_from_base).is_none() {
            return Ok(false);
        }
        self.compiled += 1;
        let mut t = self.target.clone();
        t.world_from_base = world_from_base;
        let mut retargeter = Retargeter::new(t).map_err(|e| vec![e.to_diagnostic(None)])?;
        // From and to the target's home configuration, as `lfoc compile` without `--start`.
        let ends = Ends::home(retargeter.target());
        let lowered = choose_within(
            self.program,
            &mut retargeter,
            self.plan,
            &ends,
            ATTEMPTS_PER_PLACEMENT,
        );
        if offset.iter().all(|v| *v == 0.0) {
            self.default_lowers = Some(lowered.is_ok());
        }
        let chosen = match lowered {
            Ok(c) => c,
            Err(d) => {
                self.first_failure.get_or_insert(d);
                return Ok(true);
            }
        };
        let dof = chosen.path.arm_dof;
        let mut poses = vec![(
            chosen.plan.initial_pose,
            chosen.path.points[0].q[..dof].to_vec(),
        )];
        for (seg, js) in chosen.plan.segments.iter().zip(&chosen.path.segments) {
            poses.push((
                seg.motion.end(),
                chosen.path.points[js.last].q[..dof].to_vec(),
            ));
        }
        let margin = self.reach.margin(&poses, &world_from_base);
        let clearance = chosen.clearance.minimum().and_then(|c| {
            let (a, b) = c.pair.clone()?;
            Some((c.distance?, a, b))
        });
        let c = clearance.as_ref().map_or(CLEARANCE_CAP, |c| c.0);
        let yaw = world_from_base.rotation.euler_angles().2;
        let p = world_from_base.translation.vector;
        self.found.push(Placement {
            world_from_base,
            xyz_yaw: [p.x, p.y, p.z, yaw],
            offset: *offset,
            clearance,
            reach_margin: margin,
            choice: chosen.choice,
            score: c.min(CLEARANCE_CAP) + margin.min(MARGIN_CAP),
        });
        Ok(true)
    }
}

/// No placement in the box lowers the program: what was searched, and the first lowering's
/// failure when some passed the reach filter.
fn none_found(
    target: &Target,
    key: &KeyPoses,
    candidates: usize,
    tested: usize,
    compiled: usize,
    first_failure: Option<Vec<Diagnostic>>,
) -> Diagnostic {
    let r = target.placement_search;
    let mut d = Diagnostic::error(
        "lfoc::place::none",
        format!(
            "no placement of {} lowers this program: {candidates} placements searched \
             (x {:+.2}..{:+.2} m, y {:+.2}..{:+.2} m, z {:+.2}..{:+.2} m, yaw {:+.0}..{:+.0}° \
             around the manifest's placement), {tested} of them at least {SPREAD} m or {:.0}° \
             apart tried by inverse kinematics, {compiled} reach all {} key poses and were \
             lowered in full, none without error",
            target.name,
            r.x.0,
            r.x.1,
            r.y.0,
            r.y.1,
            r.z.0,
            r.z.1,
            r.yaw.0.to_degrees(),
            r.yaw.1.to_degrees(),
            SPREAD_YAW.to_degrees(),
            key.count(),
        ),
    );
    match first_failure.as_ref().and_then(|f| f.first()) {
        Some(first) => {
            d = d.with_note(format!(
                "the nearest placement that reaches every key pose fails with: {}",
                first.message
            ));
            for label in &first.labels {
                d = d.with_label(label.span, label.message.clone());
            }
        }
        None => {
            d = d.with_note(
                "no placement in the box reaches every key pose (the start, the end of every \
                 segment, each grasp under one of its rolls) by inverse kinematics",
            );
        }
    }
    d.with_help(format!(
        "widen the manifest's [placement_search] box (docs/targets.md), or compile at a \
         placement of your own with --base; `lfoc compile --target {} --base x,y,z,yaw` prints \
         the failure at that placement",
        target.name
    ))
}
