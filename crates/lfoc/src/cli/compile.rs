//! `lfoc compile --target NAME FILE`: the command around [`lfoc_lower::compile`]. It parses the
//! arguments, reads the program and the scene file, writes `-o` atomically (a temporary file in
//! the same directory, renamed over the target only when everything succeeded) and renders
//! diagnostics; the pipeline itself is the library's.
//!
//! `--scene FILE` replaces object poses with execution-time estimates (docs/output.md, "Scene
//! estimates"): `{"format": "lfoc.scene/1", "objects": {"box": {"position": [x, y, z],
//! "orientation": [x, y, z, w]}}}`, applied to the parsed program before checking, so the
//! checker and every later stage see the estimated scene.

use std::path::{Path, PathBuf};

use super::{render, Format as DiagFormat, FormatArg, Outcome};
use crate::diag::Diagnostic;
use crate::emit::{Format, Joints};
use crate::geometry::{pose, Pose, Quat, Vec3};
use crate::world::{DiskWorld, World};
use lfoc_lower::pipeline::{self as lower, Options, Request, SceneEstimates};

#[derive(clap::Args, Clone, Debug)]
pub struct Args {
    /// Target robot: a bundled name (`lfoc targets`) or a directory with manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Task program.
    pub file: PathBuf,
    /// Execution-time object pose estimates (JSON, docs/output.md).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Robot base placement in the world, replacing the manifest's: x,y,z (m), yaw (rad).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,yaw")]
    pub base: Option<String>,
    /// Output form, the same as `--format json|ros|ros-yaml|csv` (default json).
    #[arg(long, value_enum)]
    pub to: Option<OutputFormat>,
    /// How to print diagnostics (the `--format human|json` of the other commands).
    #[arg(long, value_enum, default_value_t = DiagFormat::Human)]
    pub message_format: DiagFormat,
    /// What to print: the timed trajectory, or the robot-agnostic hand plan.
    #[arg(long, value_enum, default_value_t = EmitKind::Trajectory)]
    pub emit: EmitKind,
    /// Joints of the ROS and CSV forms (a ROS controller drives one group).
    #[arg(long, value_enum, default_value_t = JointGroup::All)]
    pub joints: JointGroup,
    /// Write the output here (atomically) instead of stdout.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutputFormat {
    /// lfoc.trajectory/1 (docs/output.md).
    Json,
    /// ROS 2 trajectory_msgs/JointTrajectory as JSON.
    Ros,
    /// ROS 2 trajectory_msgs/JointTrajectory as YAML.
    RosYaml,
    /// time,<joint>…,<joint>.vel…,<joint>.acc…,segment
    Csv,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EmitKind {
    HandPlan,
    Trajectory,
}

impl From<EmitKind> for lower::EmitKind {
    fn from(e: EmitKind) -> Self {
        match e {
            EmitKind::HandPlan => lower::EmitKind::HandPlan,
            EmitKind::Trajectory => lower::EmitKind::Trajectory,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum JointGroup {
    All,
    Arm,
    Hand,
}

// ---------------------------------------------------------------------------------------------
// The command.

/// `x,y,z,yaw` to `world_from_base`.
pub fn parse_base(text: &str) -> Result<Pose, String> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.len() == 4 && v.iter().all(|x| x.is_finite()) => Ok(pose(
            Vec3::new(v[0], v[1], v[2]),
            Quat::from_axis_angle(&Vec3::z_axis(), v[3]),
        )),
        _ => Err(format!(
            "--base {text}: expected four finite numbers x,y,z,yaw (m, m, m, rad)"
        )),
    }
}

// ---------------------------------------------------------------------------------------------
// The command.

/// `lfoc compile` from the command line: the global `--format` is the output form here
/// (`--to` is its alias), `--message-format` the diagnostics' form.
pub fn run_with(args: &Args, format: Option<FormatArg>) -> Outcome {
    let from_format = match format {
        None => None,
        Some(FormatArg::Json) => Some(OutputFormat::Json),
        Some(FormatArg::Ros) => Some(OutputFormat::Ros),
        Some(FormatArg::RosYaml) => Some(OutputFormat::RosYaml),
        Some(FormatArg::Csv) => Some(OutputFormat::Csv),
        Some(FormatArg::Human) => return super::usage_error(
            "--format human: compile's --format is the output form (json, ros, ros-yaml, csv); \
                 use --message-format human|json for diagnostics",
        ),
    };
    let to = match (from_format, args.to) {
        (Some(a), Some(b)) if a != b => {
            let name = |f: OutputFormat| {
                clap::ValueEnum::to_possible_value(&f)
                    .map_or(String::new(), |v| v.get_name().to_string())
            };
            return super::usage_error(format!(
                "--format {} and --to {} disagree: give the output form once",
                name(a),
                name(b)
            ));
        }
        (a, b) => a.or(b).unwrap_or(OutputFormat::Json),
    };
    run(
        &Args {
            to: Some(to),
            ..args.clone()
        },
        args.message_format,
    )
}

pub fn run(args: &Args, format: DiagFormat) -> Outcome {
    let source = match DiskWorld.read(&args.file) {
        Ok(text) => text,
        Err(e) => return super::usage_error(e),
    };
    let report = |diagnostics: &[Diagnostic]| -> Outcome {
        match format {
            DiagFormat::Human => eprint!("{}", render::human(&args.file, &source, diagnostics)),
            DiagFormat::Json => {
                use std::io::Write as _;
                // A closed pipe (`| head`) is the reader's choice, not an error of ours.
                let text = render::json(&args.file, &source, diagnostics);
                let _ = writeln!(std::io::stdout().lock(), "{text}");
            }
        }
        Outcome::Diagnostics
    };
    let base = match args.base.as_deref().map(parse_base).transpose() {
        Ok(b) => b,
        Err(m) => return super::usage_error(m),
    };
    let scene = match &args.scene {
        None => None,
        Some(path) => {
            let text = match DiskWorld.read(path) {
                Ok(t) => t,
                Err(e) => return super::usage_error(e),
            };
            match SceneEstimates::parse(&text, &path.display().to_string()) {
                Ok(s) => Some(s),
                Err(d) => return report(&[d]),
            }
        }
    };
    let options = Options {
        format: match args.to.unwrap_or(OutputFormat::Json) {
            OutputFormat::Json => Format::Json,
            OutputFormat::Ros => Format::Ros,
            OutputFormat::RosYaml => Format::RosYaml,
            OutputFormat::Csv => Format::Csv,
        },
        emit: args.emit.into(),
        joints: match args.joints {
            JointGroup::All => Joints::All,
            JointGroup::Arm => Joints::Arm,
            JointGroup::Hand => Joints::Hand,
        },
        scene,
    };
    let request = Request {
        source: &source,
        target: &args.target,
        base,
        options,
        load: &super::packages::options(),
    };
    let output = match lower::compile(&DiskWorld, &request) {
        Ok(o) => o,
        Err(d) => return report(&d),
    };
    // Warnings go to stderr whatever the format, so the output on stdout stays one document.
    if !output.notes.is_empty() {
        match format {
            DiagFormat::Human => eprint!("{}", render::human(&args.file, &source, &output.notes)),
            DiagFormat::Json => eprintln!("{}", render::json(&args.file, &source, &output.notes)),
        }
    }
    match &args.output {
        None => {
            use std::io::Write as _;
            // A closed pipe (`| head`) is the reader's choice, not an error of ours.
            let _ = std::io::stdout().lock().write_all(output.text.as_bytes());
            Outcome::Ok
        }
        Some(path) => match write_atomically(path, &output.text) {
            Ok(()) => Outcome::Ok,
            Err(message) => {
                eprintln!("error: {message}");
                Outcome::Diagnostics
            }
        },
    }
}

/// Write `text` to `path` through a temporary file in the same directory and a rename, so the
/// file is either the old one or the complete new one; the temporary is removed on failure.
#[allow(clippy::disallowed_methods)]
pub fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| format!("-o {}: not a file name", path.display()))?;
    let temp = dir.join(format!(
        ".{}.lfoc-{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = std::fs::write(&temp, text).and_then(|()| std::fs::rename(&temp, path));
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        format!("-o {}: cannot write: {e}", path.display())
    })
}
