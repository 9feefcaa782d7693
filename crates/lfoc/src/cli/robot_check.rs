//! `lfoc robot check DIR`: what a user's target loads as, before any program runs on it: the
//! chain with its joints and limits, the hand and its mount, what each collision mesh became,
//! and a self-collision survey (overlaps at the middle of the joint ranges, which must be none,
//! and the checked pairs that never overlapped in a sample of configurations, the candidates
//! for `[self_collision] ignore` once their distances are confirmed), and the reach of the
//! example workspace from above and from the side with the compiler's own IK.

use std::collections::BTreeMap;

use super::out::{errln, outln};
use super::Outcome;
use crate::collision::RobotModel;
use crate::rng::SplitMix64;

#[derive(clap::Args, Debug)]
pub struct RobotArgs {
    #[command(subcommand)]
    pub command: RobotCommand,
}

#[derive(clap::Subcommand, Debug)]
pub enum RobotCommand {
    /// Load a target (a bundled name or a directory holding manifest.toml) and report it.
    Check(CheckArgs),
    /// Fit primitives (boxes, capsules) to a robot's collision meshes and write them as URDF
    /// <collision> elements with each one's fit.
    CollisionModel(super::robot_model::ModelArgs),
}

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// A bundled robot name or a directory holding manifest.toml.
    pub target: String,
    /// Random in-limit configurations of the self-collision survey.
    #[arg(long, default_value_t = 2000)]
    pub samples: usize,
}

pub fn run(args: &RobotArgs) -> Outcome {
    let args = match &args.command {
        RobotCommand::Check(args) => args,
        RobotCommand::CollisionModel(args) => return super::robot_model::run(args),
    };
    let target = match super::packages::load(&args.target) {
        Ok(t) => t,
        Err(e) => {
            let d = e.to_diagnostic();
            errln!("error[{}]: {}", d.code, d.message);
            if let Some(h) = &d.help {
                errln!("  help: {h}");
            }
            return Outcome::Diagnostics;
        }
    };
    let model = match RobotModel::new(&target) {
        Ok(m) => m,
        Err(e) => {
            errln!("error[lfoc::collision::robot-shape]: {e}");
            return Outcome::Diagnostics;
        }
    };
    outln!("target {}: {}", target.name, target.description);
    outln!(
        "chain {} → {}, {} joints",
        target.chain.base_link,
        target.chain.tip_link,
        target.dof()
    );
    for (k, j) in target.chain.joints.iter().enumerate() {
        outln!(
            "  {:<24} {:<10?} [{:>9.4}, {:>9.4}]  velocity {:.3} (URDF {:.3})  acceleration {:.3}",
            j.name,
            j.kind,
            j.lower,
            j.upper,
            target.velocity[k],
            j.velocity,
            target.acceleration[k]
        );
    }
    let t = target.tip_from_mount.translation.vector;
    outln!(
        "hand {} on {}: mount at ({:.4}, {:.4}, {:.4}) m in the tip link",
        target.hand.name,
        target.chain.tip_link,
        t.x,
        t.y,
        t.z
    );
    if target.meshes.is_empty() {
        outln!("collision meshes: none (primitives only)");
    } else {
        outln!("collision meshes: {}", target.meshes.len());
        for m in &target.meshes {
            outln!(
                "  {:<24} {:>6} triangles → {:>2} piece(s), {:>4} points; outside by {:.4} m \
                 (hull {:.4} m); open edges {}, non-manifold {}{}",
                m.link,
                m.triangles,
                m.pieces,
                m.points,
                m.excess,
                m.hull_excess,
                m.open_edges,
                m.non_manifold_edges,
                if m.cached { " (cached)" } else { "" }
            );
        }
    }
    let middle: Vec<f64> = target
        .chain
        .joints
        .iter()
        .map(|j| {
            if j.lower.is_finite() {
                (j.lower + j.upper) / 2.0
            } else {
                0.0
            }
        })
        .collect();
    let at_middle = model.overlapping_pairs(&middle);
    outln!(
        "self-overlap at the middle of the joint ranges: {}",
        at_middle.len()
    );
    for (a, b, depth) in &at_middle {
        outln!("  {a} – {b}: {depth:.4} m deep (a model defect, or a pair to ignore)");
    }
    let mut overlaps: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut rng = SplitMix64::new(0x5eed_1f0c);
    for _ in 0..args.samples {
        let q: Vec<f64> = target
            .chain
            .joints
            .iter()
            .map(|j| {
                let (lo, hi) = if j.lower.is_finite() {
                    (j.lower, j.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                rng.uniform(lo, hi)
            })
            .collect();
        for (a, b, _) in model.overlapping_pairs(&q) {
            *overlaps.entry((a, b)).or_default() += 1;
        }
    }
    outln!(
        "self-collision survey, {} configurations: pairs that overlapped",
        args.samples
    );
    for ((a, b), n) in &overlaps {
        outln!("  {a} – {b}: in {n}");
    }
    let mut never = Vec::new();
    for a in 0..model.bodies.len() {
        for b in (a + 1)..model.bodies.len() {
            let key = (model.bodies[a].clone(), model.bodies[b].clone());
            if model.checks_pair(a, b) && !overlaps.contains_key(&key) {
                never.push(key);
            }
        }
    }
    outln!(
        "proposed [self_collision] ignore (checked pairs that never overlapped; confirm each \
         stays 0.01 m apart before adding it, docs/targets.md \"Self-collision pairs\"):"
    );
    outln!("ignore = [");
    for (a, b) in &never {
        outln!("  [\"{a}\", \"{b}\"],");
    }
    outln!("]");
    report_reach(&target);
    if at_middle.is_empty() {
        Outcome::Ok
    } else {
        Outcome::Diagnostics
    }
}

/// The example workspace of the bundled robots' reach test (`crates/lfoc/tests/robot.rs`,
/// `placement_reaches_the_workspace`): x, y and z ranges (m, world frame: z above the table
/// top), three values each (ends and middle).
const WORKSPACE: [[f64; 2]; 3] = [[-0.10, 0.15], [-0.25, 0.20], [0.0, 0.35]];

/// Rolls about the approach tried per point: a grasp's roll is the lowering's to choose.
const REACH_ROLLS: usize = 12;

/// Which of the workspace's 27 points the tool reaches with each approach (top-down: tool +z =
/// world −z; from the side: tool +z = world +x, away from the robot), by the compiler's IK
/// within the joint limits from the middle of the ranges, any roll about the approach. Printed
/// as a count and the first points missed; a user's robot whose workspace is elsewhere (or an
/// arm of fewer than six joints, which reaches few full poses) may miss them and still be
/// right, so this is information, not a failure.
fn report_reach(target: &lfoc_robot::target::Target) {
    use crate::geometry::{Pose, Quat, Vec3};
    use lfoc_robot::ik::{solve, IkRequest};
    let axis = |[lo, hi]: [f64; 2]| [lo, 0.5 * (lo + hi), hi];
    let base_from_world = target.world_from_base().inverse();
    let tool_from_tip = target.tip_from_tool().inverse();
    let seed = target.chain.mid_range();
    let approaches = [
        (
            "top-down",
            Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI),
        ),
        (
            "from the side",
            Quat::from_axis_angle(&Vec3::y_axis(), std::f64::consts::FRAC_PI_2),
        ),
    ];
    let [xr, yr, zr] = WORKSPACE;
    outln!(
        "reach of the example workspace (x {:.2}..{:.2}, y {:.2}..{:.2}, z {:.2}..{:.2} m in the \
         world frame, 27 points; the compiler's IK, any roll about the approach):",
        xr[0],
        xr[1],
        yr[0],
        yr[1],
        zr[0],
        zr[1]
    );
    for (label, facing) in approaches {
        let mut missed = Vec::new();
        for x in axis(xr) {
            for y in axis(yr) {
                for z in axis(zr) {
                    let reached = (0..REACH_ROLLS).any(|k| {
                        let roll = Quat::from_axis_angle(
                            &Vec3::z_axis(),
                            k as f64 * std::f64::consts::TAU / REACH_ROLLS as f64,
                        );
                        let world_from_tool =
                            Pose::from_parts(Vec3::new(x, y, z).into(), facing * roll);
                        let goal = base_from_world * world_from_tool * tool_from_tip;
                        solve(&target.chain, &IkRequest::new(goal, &seed))
                            .is_ok_and(|s| target.chain.within_limits(&s.q, 1e-9))
                    });
                    if !reached {
                        missed.push(format!("({x:.3}, {y:.3}, {z:.3})"));
                    }
                }
            }
        }
        let shown = missed.len().min(6);
        let more = match missed.len() - shown {
            0 => String::new(),
            k => format!(" and {k} more"),
        };
        outln!(
            "  {label}: {} of 27{}{}{more}",
            27 - missed.len(),
            if missed.is_empty() { "" } else { "; missed " },
            missed[..shown].join(", ")
        );
    }
}
