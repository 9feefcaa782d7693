//! `lfoc ik`: inverse kinematics of a target for one tool pose, or for every pose of a CSV file in
//! the format of the shared IK benchmark sets.

use super::input::Source;
use super::out::{errln, out};
use super::{Format, Outcome};
use crate::geometry::{pose, Pose, Quat, Vec3};
use crate::robot::chain::Chain;
use crate::robot::ik::{poses_csv, IkError, IkRequest, IkSolution, IkSolver};

#[derive(clap::Args, Debug)]
pub struct IkArgs {
    /// Target robot: a bundled name (see `lfoc targets`) or a directory holding manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Pose of the tool frame (or of --tip) in the robot's base frame: x,y,z (m) and a unit
    /// quaternion qx,qy,qz,qw, w last like every quaternion lfoc prints (`fk`'s `quat_xyzw`
    /// pastes in as it is; docs/cli.md "Quaternions").
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,qx,qy,qz,qw")]
    pub pose: Option<String>,
    /// The quaternion order of --pose: `xyzw` (the default, lfoc's one order) or `wxyz` (w
    /// first, as in the IK benchmark sets' columns), said explicitly.
    #[arg(long, value_enum, default_value_t = QuatOrder::Xyzw, requires = "pose")]
    pub quat_order: QuatOrder,
    /// Solve for this link instead of the tool frame.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Start configuration, one value per joint (default: the middle of every joint's limits).
    #[arg(long, num_args = 1.., allow_negative_numbers = true, value_name = "q")]
    pub seed: Vec<f64>,
    /// Solve every pose of a CSV file in the format of ../shared/bench/ik/ (columns named
    /// x,y,z,qx,qy,qz,qw, in any order) and write one solution row per pose to stdout.
    #[arg(long, value_name = "FILE", conflicts_with = "pose")]
    pub csv: Option<std::path::PathBuf>,
}

/// The order of a quaternion's four numbers on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum QuatOrder {
    /// w last: qx,qy,qz,qw (lfoc's order).
    Xyzw,
    /// w first: qw,qx,qy,qz.
    Wxyz,
}

pub fn run(args: &IkArgs, format: Format) -> Outcome {
    let chain = match target_chain(&args.target, args.tip.as_deref()) {
        Ok(chain) => chain,
        Err(message) => return super::usage_error(message),
    };
    let csv = match &args.csv {
        Some(path) => match super::input::read_source(path) {
            Ok(Source::Text(text)) => Some(text),
            Ok(Source::Unreadable { diagnostic, .. }) => {
                errln!("error: {}: {}", path.display(), diagnostic.message);
                return Outcome::Diagnostics;
            }
            Err(e) => return super::usage_error(e),
        },
        None => None,
    };
    match ik_on_chain(&chain, args, csv.as_deref(), format) {
        Ok(report) => {
            out!("{}", report.stdout);
            errln!("{}", report.summary);
            Outcome::Ok
        }
        Err(IkFailure::Usage(message)) => super::usage_error(message),
        Err(IkFailure::Input(message)) => {
            errln!("error: {message}");
            Outcome::Diagnostics
        }
    }
}

/// The chain of a target, to `tip` (a link name) when given, else to the hand's tool frame.
fn target_chain(target: &str, tip: Option<&str>) -> Result<Chain, String> {
    let target = super::packages::load(target).map_err(|e| e.to_diagnostic().message)?;
    match tip {
        None => {
            let mut chain = target.chain.clone();
            chain.last_from_tip *= target.tip_from_tool();
            chain.tip_link = format!("{} tool frame", target.hand.name);
            Ok(chain)
        }
        Some(link) if link == target.chain.tip_link => Ok(target.chain.clone()),
        Some(link) => Err(format!(
            "`--tip {link}`: {} can solve for its chain tip `{}` or, without --tip, for the tool frame of its hand",
            target.name, target.chain.tip_link
        )),
    }
}

/// Why `lfoc ik` failed once a chain was known: the command line was wrong (exit 2), or the
/// input (a CSV file, an unreachable pose) was (exit 1).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum IkFailure {
    Usage(String),
    Input(String),
}

/// What `lfoc ik` prints on stdout, and a summary for stderr.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct IkReport {
    pub stdout: String,
    pub summary: String,
}

/// `lfoc ik` on a known chain (the chain's tip is the pose's frame). `csv` is the text of
/// `args.csv` when it was given.
pub(crate) fn ik_on_chain(
    chain: &Chain,
    args: &IkArgs,
    csv: Option<&str>,
    format: Format,
) -> Result<IkReport, IkFailure> {
    let names = chain.joint_names();
    let seed = if args.seed.is_empty() {
        chain.mid_range()
    } else if args.seed.len() != chain.dof() {
        return Err(IkFailure::Usage(format!(
            "--seed has {} values but the chain {} → {} has {} joints ({})",
            args.seed.len(),
            chain.base_link,
            chain.tip_link,
            chain.dof(),
            names.join(", ")
        )));
    } else {
        args.seed.clone()
    };
    let mut solver = IkSolver::new(chain).map_err(|e| IkFailure::Usage(e.to_string()))?;
    let mut solve = |target| solver.solve(&IkRequest::new(target, &seed));
    match (csv, &args.pose) {
        (Some(text), _) => {
            let file = args
                .csv
                .as_ref()
                .map_or("the CSV file".to_string(), |p| p.display().to_string());
            let rows = poses_csv::parse_poses(text, &names)
                .map_err(|e| IkFailure::Input(format!("{file}: {e}")))?;
            let results: Vec<_> = rows.iter().map(|r| solve(r.base_from_tip)).collect();
            let reached = results.iter().filter(|r| r.is_ok()).count();
            Ok(IkReport {
                stdout: poses_csv::write_solutions(&names, &results),
                summary: format!("{file}: {reached} of {} poses reached", results.len()),
            })
        }
        (None, Some(text)) => {
            let target = parse_pose(text, args.quat_order).map_err(IkFailure::Usage)?;
            let solution = solve(target).map_err(|e| match e {
                IkError::NotFinite { .. } | IkError::WrongLength { .. } => {
                    IkFailure::Usage(format!("--pose {text}: {e}"))
                }
                _ => IkFailure::Input(format!("--pose {text}: {e}")),
            })?;
            Ok(IkReport {
                stdout: render_solution(&names, &solution, format),
                summary: format!(
                    "reached within {:.1e} m and {:.1e} rad after {} iterations and {} restarts",
                    solution.position_error,
                    solution.orientation_error,
                    solution.iterations,
                    solution.restarts
                ),
            })
        }
        (None, None) => Err(IkFailure::Usage(
            "give a target pose with --pose x,y,z,qx,qy,qz,qw or a file of poses with --csv FILE"
                .into(),
        )),
    }
}

/// `x,y,z,qx,qy,qz,qw` (or `x,y,z,qw,qx,qy,qz` with `order` wxyz) → a pose; the quaternion is
/// normalised if it is within 1e-3 of unit.
fn parse_pose(text: &str, order: QuatOrder) -> Result<Pose, String> {
    let names = match order {
        QuatOrder::Wxyz => ["x", "y", "z", "qw", "qx", "qy", "qz"],
        QuatOrder::Xyzw => ["x", "y", "z", "qx", "qy", "qz", "qw"],
    };
    let values: Vec<&str> = text.split(',').map(str::trim).collect();
    if values.len() != 7 {
        return Err(format!(
            "--pose {text}: {} values, expected 7 ({})",
            values.len(),
            names.join(",")
        ));
    }
    let mut v = [0.0; 7];
    for (k, (slot, cell)) in v.iter_mut().zip(&values).enumerate() {
        let name = names[k];
        *slot = match cell.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Err(format!(
                    "--pose {text}: {name} = `{cell}` is not a finite number"
                ))
            }
        };
    }
    let quaternion = match order {
        QuatOrder::Wxyz => nalgebra::Quaternion::new(v[3], v[4], v[5], v[6]),
        QuatOrder::Xyzw => nalgebra::Quaternion::new(v[6], v[3], v[4], v[5]),
    };
    let norm = quaternion.norm();
    if (norm - 1.0).abs() > 1e-3 {
        return Err(format!(
            "--pose {text}: the quaternion {} has norm {norm:.6}; give a unit quaternion",
            names[3..].join(",")
        ));
    }
    Ok(pose(
        Vec3::new(v[0], v[1], v[2]),
        Quat::new_normalize(quaternion),
    ))
}

fn render_solution(names: &[&str], solution: &IkSolution, format: Format) -> String {
    match format {
        Format::Human => {
            let width = names.iter().map(|n| n.len()).max().unwrap_or(0);
            names
                .iter()
                .zip(&solution.q)
                .map(|(n, q)| format!("{n:<width$}  {q:>14.10}\n"))
                .collect()
        }
        Format::Json => {
            let joints: Vec<String> = names
                .iter()
                .zip(&solution.q)
                .map(|(n, q)| format!("{}: {q:.10}", json_string(n)))
                .collect();
            format!(
                "{{\"status\": \"ok\", \"q\": {{{}}}, \"position_error\": {:.3e}, \"orientation_error\": {:.3e}, \"iterations\": {}, \"restarts\": {}}}\n",
                joints.join(", "),
                solution.position_error,
                solution.orientation_error,
                solution.iterations,
                solution.restarts
            )
        }
    }
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests;
