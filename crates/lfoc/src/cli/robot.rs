//! `lfoc targets`, `lfoc fk`, `lfoc ik`: inspecting and debugging robot targets.

use super::out::{errln, outln};
use serde_json::{json, Value};

use super::{Format, Outcome};
use crate::diag::Diagnostic;
use crate::geometry::Pose;
use crate::robot::target::Target;
use crate::world::DiskWorld;

#[derive(clap::Args, Debug)]
pub struct TargetsArgs {}

#[derive(clap::Args, Debug)]
pub struct FkArgs {
    /// Target robot: a bundled name (see `lfoc targets`) or a directory holding manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Joint values in chain order (rad, m for prismatic joints).
    #[arg(allow_negative_numbers = true, value_name = "Q")]
    pub q: Vec<f64>,
}

pub fn targets(_args: &TargetsArgs, format: Format) -> Outcome {
    let mut rows = Vec::new();
    for name in Target::bundled_names() {
        match Target::load(&DiskWorld, name) {
            Ok(t) => rows.push(t),
            Err(e) => return report(&[e.to_diagnostic()], format),
        }
    }
    match format {
        Format::Json => {
            let list: Vec<Value> = rows
                .iter()
                .map(|t| {
                    json!({
                        "name": t.name,
                        "description": t.description,
                        "dof": t.dof(),
                        "joints": t.joint_names(),
                        "base": t.chain.base_link,
                        "tip": t.chain.tip_link,
                        "arm": t.arm_side.name(),
                        "hand": t.hand.name,
                    })
                })
                .collect();
            outln!("{}", json!({ "targets": list }));
        }
        Format::Human => {
            outln!(
                "{:<10} {:>3}  {:<7} {:<18} {:<38} description",
                "target",
                "dof",
                "arm",
                "hand",
                "chain"
            );
            for t in &rows {
                let chain = format!("{} → {}", t.chain.base_link, t.chain.tip_link);
                outln!(
                    "{:<10} {:>3}  {:<7} {:<18} {:<38} {}",
                    t.name,
                    t.dof(),
                    t.arm_side.name(),
                    t.hand.name,
                    chain,
                    t.description
                );
            }
            outln!(
                "\na user's robot: pass its directory (holding manifest.toml) wherever a target \
                 is asked, e.g. `--target ./myrobot`; `lfoc robot check ./myrobot` reports it. A \
                 bundled name wins over a directory of that name: write `./fetch` for the directory."
            );
        }
    }
    Outcome::Ok
}

pub fn fk(args: &FkArgs, format: Format) -> Outcome {
    let target = match super::packages::load(&args.target) {
        Ok(t) => t,
        Err(e) => return report(&[e.to_diagnostic()], format),
    };
    if let Some(d) = check_configuration(&target, &args.q) {
        return report(&[d], format);
    }
    let q = &args.q;
    let base_from_tool = target.base_from_tool(q);
    let world_from_tool = target.world_from_base() * base_from_tool;
    let links = target.link_poses(q);
    let laban = target
        .arm
        .as_ref()
        .and_then(|arm| arm.classify(&target.chain, q));
    match format {
        Format::Json => {
            let links: Vec<Value> = links
                .iter()
                .map(|(name, pose)| {
                    let mut v = pose_json(pose);
                    v["name"] = json!(name);
                    v
                })
                .collect();
            let out = json!({
                "target": target.name,
                "joints": target.joint_names(),
                "q": q.iter().map(|&v| fixed(v)).collect::<Vec<_>>(),
                "hand": target.hand.name,
                "tool": { "base": pose_json(&base_from_tool), "world": pose_json(&world_from_tool) },
                "tip": { "link": target.chain.tip_link, "base": pose_json(&target.base_from_tip(q)) },
                "links": links,
                "laban": laban.map(|(u, f)| json!({ "upper_arm": u.name(), "forearm": f.name() })),
            });
            outln!("{out}");
        }
        Format::Human => {
            outln!(
                "{} ({} joints, hand {})",
                target.name,
                target.dof(),
                target.hand.name
            );
            outln!("tool in base   {}", pose_text(&base_from_tool));
            outln!("tool in world  {}", pose_text(&world_from_tool));
            outln!(
                "tip {:<10} {}",
                target.chain.tip_link,
                pose_text(&target.base_from_tip(q))
            );
            if let Some((u, f)) = laban {
                outln!("laban          upper arm {u}, forearm {f}");
            }
            outln!("links in base:");
            for (name, pose) in &links {
                outln!("  {name:<22} {}", pose_text(pose));
            }
        }
    }
    Outcome::Ok
}

/// One finite value per joint, within its limits; otherwise the diagnostic that says which.
fn check_configuration(target: &Target, q: &[f64]) -> Option<Diagnostic> {
    if q.len() != target.dof() {
        return Some(
            Diagnostic::error(
                "lfoc::fk::arity",
                format!(
                    "{} has {} joints but {} values were given",
                    target.name,
                    target.dof(),
                    q.len()
                ),
            )
            .with_note(format!(
                "joints in order: {}",
                target.joint_names().join(", ")
            )),
        );
    }
    for (i, (joint, &v)) in target.chain.joints.iter().zip(q).enumerate() {
        if !v.is_finite() {
            return Some(Diagnostic::error(
                "lfoc::fk::not-finite",
                format!(
                    "value {} for {} is {v}, not a finite number",
                    i + 1,
                    joint.name
                ),
            ));
        }
        if v < joint.lower || v > joint.upper {
            return Some(
                Diagnostic::error(
                    "lfoc::fk::out-of-range",
                    format!(
                        "value {} ({v}) for {} is outside its limits {} … {}",
                        i + 1,
                        joint.name,
                        joint.lower,
                        joint.upper
                    ),
                )
                .with_help("give a finite value within the joint's limits"),
            );
        }
    }
    None
}

/// Print diagnostics (human: one block each on stderr; JSON: one document on stdout).
fn report(diagnostics: &[Diagnostic], format: Format) -> Outcome {
    match format {
        Format::Json => {
            let list: Vec<Value> = diagnostics
                .iter()
                .map(|d| {
                    json!({
                        "severity": d.severity.as_str(),
                        "code": d.code,
                        "message": d.message,
                        "notes": d.notes,
                        "help": d.help,
                    })
                })
                .collect();
            outln!(
                "{}",
                json!({ "schema": super::render::JSON_SCHEMA, "diagnostics": list })
            );
        }
        Format::Human => {
            for d in diagnostics {
                errln!("{}[{}]: {}", d.severity.as_str(), d.code, d.message);
                for n in &d.notes {
                    errln!("  note: {n}");
                }
                if let Some(h) = &d.help {
                    errln!("  help: {h}");
                }
            }
        }
    }
    super::outcome_for(diagnostics)
}

/// Round to 9 decimals (nanometres, nanoradians) so output is stable across platforms.
fn fixed(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// Quaternion as x, y, z, w with w ≥ 0.
fn quat_xyzw(pose: &Pose) -> [f64; 4] {
    let q = pose.rotation.quaternion();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.i, s * q.j, s * q.k, s * q.w]
}

fn pose_json(pose: &Pose) -> Value {
    let t = pose.translation.vector;
    json!({
        "xyz": [fixed(t.x), fixed(t.y), fixed(t.z)],
        "quat_xyzw": quat_xyzw(pose).map(fixed),
    })
}

fn pose_text(pose: &Pose) -> String {
    let t = pose.translation.vector;
    let [x, y, z, w] = quat_xyzw(pose).map(fixed);
    format!(
        "xyz {:>10.6} {:>10.6} {:>10.6}   quat_xyzw {:>9.6} {:>9.6} {:>9.6} {:>9.6}",
        fixed(t.x),
        fixed(t.y),
        fixed(t.z),
        x,
        y,
        z,
        w
    )
}
