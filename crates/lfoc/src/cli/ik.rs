//! `lfoc ik`: inverse kinematics of a target for one tool pose, or for every pose of a CSV file in
//! the format of the shared IK benchmark sets.

use super::{Format, Outcome};
use crate::geometry::{pose, Pose, Quat, Vec3};
use crate::robot::chain::Chain;
use crate::robot::ik::{poses_csv, IkError, IkRequest, IkSolution, IkSolver};
use crate::world::{DiskWorld, World};

#[derive(clap::Args, Debug)]
pub struct IkArgs {
    /// Target robot: a bundled name (see `lfoc targets`) or a directory holding manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Pose of the tool frame (or of --tip) in the robot's base frame: x,y,z (m) and a unit
    /// quaternion qw,qx,qy,qz.
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,qw,qx,qy,qz")]
    pub pose: Option<String>,
    /// Solve for this link instead of the tool frame.
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Start configuration, one value per joint (default: the middle of every joint's limits).
    #[arg(long, num_args = 1.., allow_negative_numbers = true, value_name = "q")]
    pub seed: Vec<f64>,
    /// Solve every pose of a CSV file in the format of ../shared/bench/ik/ (columns
    /// x,y,z,qw,qx,qy,qz) and write one solution row per pose to stdout.
    #[arg(long, value_name = "FILE", conflicts_with = "pose")]
    pub csv: Option<std::path::PathBuf>,
}

pub fn run(args: &IkArgs, format: Format) -> Outcome {
    let chain = match target_chain(&args.target, args.tip.as_deref()) {
        Ok(chain) => chain,
        Err(message) => return super::usage_error(message),
    };
    let csv = match &args.csv {
        Some(path) => match DiskWorld.read(path) {
            Ok(text) => Some(text),
            Err(e) => return super::usage_error(e),
        },
        None => None,
    };
    match ik_on_chain(&chain, args, csv.as_deref(), format) {
        Ok(report) => {
            print!("{}", report.stdout);
            eprintln!("{}", report.summary);
            Outcome::Ok
        }
        Err(IkFailure::Usage(message)) => super::usage_error(message),
        Err(IkFailure::Input(message)) => {
            eprintln!("error: {message}");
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
            let target = parse_pose(text).map_err(IkFailure::Usage)?;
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
            "give a target pose with --pose x,y,z,qw,qx,qy,qz or a file of poses with --csv FILE"
                .into(),
        )),
    }
}

/// `x,y,z,qw,qx,qy,qz` → a pose; the quaternion is normalised if it is within 1e-3 of unit.
fn parse_pose(text: &str) -> Result<Pose, String> {
    let values: Vec<&str> = text.split(',').map(str::trim).collect();
    if values.len() != 7 {
        return Err(format!(
            "--pose {text}: {} values, expected 7 (x,y,z,qw,qx,qy,qz)",
            values.len()
        ));
    }
    let mut v = [0.0; 7];
    for (k, (slot, cell)) in v.iter_mut().zip(&values).enumerate() {
        let name = ["x", "y", "z", "qw", "qx", "qy", "qz"][k];
        *slot = match cell.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Err(format!(
                    "--pose {text}: {name} = `{cell}` is not a finite number"
                ))
            }
        };
    }
    let quaternion = nalgebra::Quaternion::new(v[3], v[4], v[5], v[6]);
    let norm = quaternion.norm();
    if (norm - 1.0).abs() > 1e-3 {
        return Err(format!(
            "--pose {text}: the quaternion qw,qx,qy,qz has norm {norm:.6}; give a unit quaternion"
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
mod tests {
    use super::*;
    use crate::geometry::{rpy, Unit};
    use crate::robot::chain::{ChainJoint, JointKind};

    /// A made-up 6-DOF arm (yaw, pitch, pitch, roll, pitch, roll) with 0.3 m links.
    fn arm() -> Chain {
        let joint = |name: &str, xyz: [f64; 3], axis: [f64; 3], kind| ChainJoint {
            name: name.to_string(),
            kind,
            parent_from_origin: pose(Vec3::from(xyz), rpy(0.0, 0.0, 0.0)),
            axis: Unit::new_normalize(Vec3::from(axis)),
            lower: if kind == JointKind::Continuous {
                f64::NEG_INFINITY
            } else {
                -2.5
            },
            upper: if kind == JointKind::Continuous {
                f64::INFINITY
            } else {
                2.5
            },
            velocity: 1.0,
        };
        Chain {
            base_link: "base".into(),
            tip_link: "tool".into(),
            joints: vec![
                joint("j0", [0.0, 0.0, 0.2], [0.0, 0.0, 1.0], JointKind::Revolute),
                joint("j1", [0.0, 0.0, 0.1], [0.0, 1.0, 0.0], JointKind::Revolute),
                joint("j2", [0.3, 0.0, 0.0], [0.0, 1.0, 0.0], JointKind::Revolute),
                joint(
                    "j3",
                    [0.3, 0.0, 0.0],
                    [1.0, 0.0, 0.0],
                    JointKind::Continuous,
                ),
                joint("j4", [0.1, 0.0, 0.0], [0.0, 1.0, 0.0], JointKind::Revolute),
                joint(
                    "j5",
                    [0.1, 0.0, 0.0],
                    [1.0, 0.0, 0.0],
                    JointKind::Continuous,
                ),
            ],
            last_from_tip: pose(Vec3::new(0.05, 0.0, 0.0), rpy(0.0, 0.0, 0.0)),
        }
    }

    fn args(pose: Option<String>, seed: Vec<f64>) -> IkArgs {
        IkArgs {
            target: "arm".into(),
            pose,
            tip: None,
            seed,
            csv: None,
        }
    }

    fn pose_text(p: &Pose) -> String {
        let t = p.translation.vector;
        let q = p.rotation.quaternion();
        format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, q.w, q.i, q.j, q.k)
    }

    const Q: [f64; 6] = [0.4, -0.3, 1.1, 0.7, -0.9, 0.2];

    #[test]
    fn a_pose_is_solved_and_printed() {
        let chain = arm();
        let target = chain.base_from_tip(&Q);
        let a = args(Some(pose_text(&target)), vec![]);
        let human = ik_on_chain(&chain, &a, None, Format::Human).unwrap();
        let q: Vec<f64> = human
            .stdout
            .lines()
            .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
            .collect();
        assert_eq!(q.len(), 6);
        let reached = chain.base_from_tip(&q);
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-5);
        assert!(reached.rotation.angle_to(&target.rotation) < 1e-4);
        assert!(human.summary.starts_with("reached within"));

        let json = ik_on_chain(&chain, &a, None, Format::Json).unwrap();
        assert!(json.stdout.starts_with(r#"{"status": "ok", "q": {"j0": "#));
    }

    #[test]
    fn a_csv_of_poses_gives_one_row_per_pose() {
        let chain = arm();
        let mut text = String::from("x,y,z,qw,qx,qy,qz\n");
        for k in 0..3 {
            let q: Vec<f64> = Q.iter().map(|v| v * (1.0 - 0.2 * k as f64)).collect();
            text.push_str(&pose_text(&chain.base_from_tip(&q)));
            text.push('\n');
        }
        let report = ik_on_chain(&chain, &args(None, vec![]), Some(&text), Format::Human).unwrap();
        let lines: Vec<&str> = report.stdout.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[1..].iter().all(|l| l.contains(",ok,")), "{lines:?}");
        assert_eq!(report.summary, "the CSV file: 3 of 3 poses reached");

        let bad = "x,y,z,qw,qx,qy,qz\n0,0,inf,1,0,0,0\n";
        let err = ik_on_chain(&chain, &args(None, vec![]), Some(bad), Format::Human);
        assert_eq!(
            err,
            Err(IkFailure::Input(
                "the CSV file: line 2: column `z` is inf; every value must be finite".into()
            ))
        );
    }

    #[test]
    fn bad_command_lines_and_unreachable_poses() {
        let chain = arm();
        let usage = |e: Result<IkReport, IkFailure>| match e {
            Err(IkFailure::Usage(m)) => m,
            other => panic!("expected a usage error, got {other:?}"),
        };
        let m = usage(ik_on_chain(
            &chain,
            &args(Some("1,2,3".into()), vec![]),
            None,
            Format::Human,
        ));
        assert!(m.contains("3 values, expected 7"), "{m}");
        let m = usage(ik_on_chain(
            &chain,
            &args(Some("0,0,nan,1,0,0,0".into()), vec![]),
            None,
            Format::Human,
        ));
        assert!(m.contains("z = `nan`"), "{m}");
        let m = usage(ik_on_chain(
            &chain,
            &args(Some("0,0,0,0,0,0,0".into()), vec![]),
            None,
            Format::Human,
        ));
        assert!(m.contains("norm 0.000000"), "{m}");
        let m = usage(ik_on_chain(
            &chain,
            &args(Some("0.3,0,0.3,1,0,0,0".into()), vec![0.0; 4]),
            None,
            Format::Human,
        ));
        assert!(
            m.contains("--seed has 4 values") && m.contains("6 joints"),
            "{m}"
        );
        let m = usage(ik_on_chain(
            &chain,
            &args(None, vec![]),
            None,
            Format::Human,
        ));
        assert!(m.contains("--pose") && m.contains("--csv"), "{m}");

        let far = args(Some("3,0,0,1,0,0,0".into()), vec![]);
        match ik_on_chain(&chain, &far, None, Format::Human) {
            Err(IkFailure::Input(m)) => assert!(m.contains("best attempt is"), "{m}"),
            other => panic!("expected an unreachable pose, got {other:?}"),
        }
    }

    #[test]
    fn json_strings_are_escaped() {
        assert_eq!(json_string("a\"b\\c\n"), r#""a\"b\\c\u000a""#);
    }
}
