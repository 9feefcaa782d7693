//! `lfoc compile --target NAME FILE`: the command around [`lfoc_lower::compile`]. It parses the
//! arguments, reads the program and the scene file, writes `-o` atomically (a temporary file in
//! the same directory, renamed over the target only when everything succeeded) and renders
//! diagnostics; the pipeline itself is the library's.
//!
//! `--scene FILE` replaces object poses with execution-time estimates (docs/output.md, "Scene
//! estimates"): `{"format": "lfoc.scene/1", "objects": {"box": {"position": [x, y, z],
//! "orientation": [x, y, z, w]}}}`, applied to the parsed program before checking, so the
//! checker and every later stage see the estimated scene.

use super::input::{self, Source};
use super::out::{self, err, errln, outln};
use std::path::{Path, PathBuf};

use super::check::no_tasks;
use super::{render, Format as DiagFormat, FormatArg, Outcome};
use crate::diag::{Diagnostic, Severity};
use crate::emit::{Format, Joints};
use crate::geometry::{pose, Pose, Quat, Vec3};
use crate::world::DiskWorld;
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
    /// Robot base placement in the world, replacing the manifest's: x,y,z (m), yaw (rad); or
    /// `auto`, the best placement `lfoc place` finds.
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,yaw|auto")]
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
    /// Joints of the ROS and CSV forms. The ROS forms default to one JointTrajectory per
    /// controller group (`{"arm": ..., "hand": ...}`); `--joints all` puts every joint in one.
    #[arg(long, value_enum)]
    pub joints: Option<JointGroup>,
    /// Write only this controller group's JointTrajectory (ROS forms): the same as `--joints`.
    #[arg(long, value_enum, conflicts_with = "joints")]
    pub group: Option<ControllerGroup>,
    /// Write the output here (atomically) instead of stdout.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Also write the result as one self-contained HTML page (docs/preview.md).
    #[arg(long, value_name = "FILE")]
    pub preview: Option<PathBuf>,
    /// Re-check the output with `lfoc verify` (against the program) before writing it.
    #[arg(long)]
    pub verify: bool,
    /// The robot's start configuration, one value per chain joint in chain order (rad or m);
    /// default: the target's `[home]` (docs/targets.md).
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "q0,q1,…",
        conflicts_with = "start_from"
    )]
    pub start: Option<String>,
    /// The robot's start configuration as a ROS sensor_msgs/JointState in JSON (`name`,
    /// `position`; joints outside the chain are ignored).
    #[arg(long, value_name = "FILE")]
    pub start_from: Option<PathBuf>,
    /// Where the trajectory ends: `home` (a planned motion back to the target's `[home]`) or
    /// `stay` (where the last task leaves the arm).
    #[arg(long, value_enum, default_value_t = EndArg::Home)]
    pub end: EndArg,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EndArg {
    Home,
    Stay,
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

/// A controller group of `--group`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerGroup {
    Arm,
    Hand,
}

// ---------------------------------------------------------------------------------------------
// The command.

/// `q0,q1,…` to the start state's positions (any count; the pipeline checks it against the
/// chain).
pub fn parse_start(text: &str) -> Result<Vec<f64>, String> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|v| v.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if !v.is_empty() && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(format!(
            "--start {text}: expected finite numbers q0,q1,… (rad or m), one per chain joint"
        )),
    }
}

/// True when the first diagnostic says the start state does not fit the chain (its count or a
/// joint's limits), not that it collides.
fn is_bad_start_value(diagnostics: &[Diagnostic]) -> bool {
    diagnostics
        .first()
        .is_some_and(|d| matches!(d.code, "lfoc::start::count" | "lfoc::start::limits"))
}

/// `x,y,z,yaw` to `world_from_base`.
pub fn parse_base(text: &str) -> Result<Pose, String> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.len() == 4 && v.iter().all(|x| x.is_finite()) => Ok(pose(
            Vec3::new(v[0], v[1], v[2]),
            Quat::from_axis_angle(&Vec3::z_axis(), v[3]),
        )),
        _ => Err(format!(
            "--base {text}: expected four finite numbers x,y,z,yaw (m, m, m, rad), or `auto` \
             (compile only)"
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
    if let Some(message) = inapplicable(args, to) {
        return super::usage_error(message);
    }
    run(
        &Args {
            to: Some(to),
            ..args.clone()
        },
        args.message_format,
    )
}

/// A flag that has no effect with the others given, as a usage message: the hand plan has one
/// text form, and `--joints` selects the columns of the ROS and CSV forms only.
fn inapplicable(args: &Args, to: OutputFormat) -> Option<String> {
    let name = |f: OutputFormat| {
        clap::ValueEnum::to_possible_value(&f).map_or(String::new(), |v| v.get_name().to_string())
    };
    if args.emit == EmitKind::HandPlan && to != OutputFormat::Json {
        return Some(format!(
            "--emit hand-plan --format {}: the hand plan has one text form; drop the \
             output form or emit the trajectory",
            name(to)
        ));
    }
    if args.emit == EmitKind::HandPlan && args.base.as_deref() == Some("auto") {
        return Some(
            "--base auto: the hand plan does not depend on where the robot stands; drop \
             --base auto or emit the trajectory"
                .to_string(),
        );
    }
    if args.emit == EmitKind::HandPlan && args.joints.is_some() {
        return Some("--joints: the hand plan has no joints; drop --joints".to_string());
    }
    if args.group.is_some() && !matches!(to, OutputFormat::Ros | OutputFormat::RosYaml) {
        return Some(
            "--group: controller groups are messages of --format ros and ros-yaml only".into(),
        );
    }
    if args.joints.is_some() && to == OutputFormat::Json {
        return Some(
            "--joints: the JSON form always carries every joint; --joints selects the columns \
             of --format ros, ros-yaml and csv"
                .to_string(),
        );
    }
    None
}

pub fn run(args: &Args, format: DiagFormat) -> Outcome {
    let source = match read(&args.file, format) {
        Ok(text) => text,
        Err(outcome) => return outcome,
    };
    let report = |diagnostics: &[Diagnostic]| report(&args.file, &source, diagnostics, format);
    let scene = match read_scene(&args.file, &source, args.scene.as_deref(), format) {
        Ok(s) => s,
        Err(outcome) => return outcome,
    };
    // `--base auto`: the best placement of `lfoc place`, then everything as with that `--base`.
    let mut placed = None;
    let resolved;
    let args = if args.base.as_deref() == Some("auto") {
        let search =
            super::place::search(&args.target, &args.file, &source, scene.clone(), 1, format);
        let best = match search {
            Ok(s) => s.placements[0].clone(),
            Err(outcome) => return outcome,
        };
        resolved = Args {
            base: Some(super::place::base_text(&best)),
            ..args.clone()
        };
        placed = Some(best);
        &resolved
    } else {
        args
    };
    let base = match args.base.as_deref().map(parse_base).transpose() {
        Ok(b) => b,
        Err(m) => return super::usage_error(m),
    };
    let start = match (&args.start, &args.start_from) {
        (Some(text), _) => match parse_start(text) {
            Ok(q) => Some(lower::StartState::Positions(q)),
            Err(m) => return super::usage_error(m),
        },
        (None, Some(path)) => {
            let text = match read(path, format) {
                Ok(t) => t,
                Err(outcome) => return outcome,
            };
            match lower::StartState::from_joint_state(&text, &path.display().to_string()) {
                Ok(s) => Some(s),
                Err(d) => return report(&[d]),
            }
        }
        (None, None) => None,
    };
    let options = Options {
        format: match args.to.unwrap_or(OutputFormat::Json) {
            OutputFormat::Json => Format::Json,
            OutputFormat::Ros => Format::Ros,
            OutputFormat::RosYaml => Format::RosYaml,
            OutputFormat::Csv => Format::Csv,
        },
        emit: args.emit.into(),
        joints: match (args.joints, args.group) {
            (Some(JointGroup::All), _) => Joints::All,
            (Some(JointGroup::Arm), _) | (_, Some(ControllerGroup::Arm)) => Joints::Arm,
            (Some(JointGroup::Hand), _) | (_, Some(ControllerGroup::Hand)) => Joints::Hand,
            (None, None) => match args.to {
                Some(OutputFormat::Ros | OutputFormat::RosYaml) => Joints::Groups,
                _ => Joints::All,
            },
        },
        scene,
        start,
        end: match args.end {
            EndArg::Home => lower::EndState::Home,
            EndArg::Stay => lower::EndState::Stay,
        },
    };
    let request = Request {
        source: &source,
        target: &args.target,
        base,
        options,
        load: &super::packages::options(),
    };
    let mut output = match lower::compile(&DiskWorld, &request) {
        Ok(o) => o,
        // `--start` values of the wrong count or outside the limits are a bad flag value, as
        // `fk`'s joint values are (docs/cli.md, exit codes); a start in collision is the input's.
        Err(d) if args.start.is_some() && is_bad_start_value(&d) => {
            let d = &d[0];
            let help = d
                .help
                .as_deref()
                .map_or(String::new(), |h| format!("\n  help: {h}"));
            return super::usage_error(format!("--start: {}{help}", d.message));
        }
        Err(d) => return report(&d),
    };
    if let Some(p) = &placed {
        output.notes.insert(0, placed_note(&args.target, p));
    }
    if output.plan.segments.is_empty() {
        return report(&[no_tasks(Severity::Error)]);
    }
    // Warnings go to stderr whatever the format, so the output on stdout stays one document.
    if !output.notes.is_empty() {
        match format {
            DiagFormat::Human => err!("{}", render::human(&args.file, &source, &output.notes)),
            DiagFormat::Json => errln!("{}", render::document(&args.file, &source, &output.notes)),
        }
    }
    // The output is written as it is made (`Output::write_to`); only `--verify`, which reads
    // the document whole, has its text in memory first.
    let text = args.verify.then(|| output.text());
    if let Some(text) = &text {
        let verdict = verify_output(args, &source, &request.options, text, format);
        if verdict != super::Outcome::Ok {
            return verdict;
        }
    }
    let preview = match &args.preview {
        None => None,
        Some(path) => {
            // The target loaded again (cheap: the compile's own copy is gone), with `--base`.
            let target = match super::preview::load_target(&args.target, args.base.as_deref()) {
                Ok(Ok(t)) => t,
                Ok(Err(d)) => return report(&[d]),
                Err(usage) => return super::usage_error(usage),
            };
            let page =
                super::preview::page(&args.file, &source, &target, &output, &request.options);
            match page {
                Ok(page) => Some((path, page)),
                Err(d) => return report(&d),
            }
        }
    };
    let mut inputs = vec![args.file.as_path()];
    inputs.extend(args.scene.as_deref());
    let write = |w: &mut dyn std::io::Write| match &text {
        Some(text) => w.write_all(text.as_bytes()),
        None => output.write_to(w),
    };
    let written = match &args.output {
        None => {
            out::print_with(write);
            Outcome::Ok
        }
        Some(path) => match out::write_file_with(path, &inputs, write) {
            Ok(()) => Outcome::Ok,
            Err(message) => {
                errln!("error: {message}");
                Outcome::Diagnostics
            }
        },
    };
    match preview {
        Some((path, page)) if written == Outcome::Ok => super::preview::write(path, &inputs, &page),
        _ => written,
    }
}

/// The warning of `--base auto`: the trajectory is for a robot standing elsewhere than its
/// manifest says.
fn placed_note(target: &str, p: &lfoc_lower::placement::Placement) -> Diagnostic {
    let [dx, dy, dz, dyaw] = p.offset;
    Diagnostic::warning(
        "lfoc::place::moved",
        format!(
            "--base auto: the trajectory is for {target} standing at --base {} (moved {:+.2} m, \
             {:+.2} m, {:+.2} m and {:+.0}° from the manifest's placement)",
            super::place::base_text(p),
            dx,
            dy,
            dz,
            dyaw.to_degrees()
        ),
    )
    .with_help(format!(
        "stand the robot there before running it; `lfoc place --target {target} FILE` lists \
         the best placements with their clearance and reach margin"
    ))
}

/// The `--scene` file of a command, parsed: `Ok(None)` without one, `Err` the outcome once
/// its problem is printed.
pub(super) fn read_scene(
    file: &Path,
    source: &str,
    scene: Option<&Path>,
    format: DiagFormat,
) -> Result<Option<SceneEstimates>, Outcome> {
    let Some(path) = scene else {
        return Ok(None);
    };
    let text = read(path, format)?;
    match SceneEstimates::parse(&text, &path.display().to_string()) {
        Ok(s) => Ok(Some(s)),
        Err(d) => Err(report(file, source, &[d], format)),
    }
}

/// `lfoc compile --verify`: the output re-checked against the program, as `lfoc verify`
/// would (the JSON and ROS JSON forms; the YAML and CSV forms are verified in JSON, emitted
/// again from the same lowering, since they carry the same points).
fn verify_output(
    args: &Args,
    source: &str,
    options: &Options,
    text: &str,
    format: DiagFormat,
) -> Outcome {
    let target = match super::preview::load_target(&args.target, args.base.as_deref()) {
        Ok(Ok(t)) => t,
        Ok(Err(_)) | Err(_) => return Outcome::Diagnostics, // the compile loaded it already
    };
    let program = match super::verify::checked_program(source, options.scene.as_ref()) {
        Ok(p) => p,
        Err(_) => return Outcome::Diagnostics, // the compile checked it already
    };
    let json;
    let text = match options.format {
        Format::Json | Format::Ros => text,
        _ => {
            let request = Request {
                source,
                target: &args.target,
                base: args.base.as_deref().and_then(|b| parse_base(b).ok()),
                options: Options {
                    format: Format::Json,
                    ..options.clone()
                },
                load: &super::packages::options(),
            };
            json = match lower::compile(&DiskWorld, &request) {
                Ok(o) => o.text(),
                Err(_) => return Outcome::Diagnostics,
            };
            &json
        }
    };
    let name = Path::new("<compiled output>");
    super::verify::report(name, text, &target, Some(&program), format)
}

/// A file named on the command line: its text, or the outcome once the problem is printed (a
/// file that cannot be opened is a usage error; one that is not UTF-8 or too large, a diagnostic).
pub(super) fn read(path: &std::path::Path, format: DiagFormat) -> Result<String, Outcome> {
    match input::read_source(path) {
        Ok(Source::Text(text)) => Ok(text),
        Ok(Source::Unreadable { lossy, diagnostic }) => {
            Err(report(path, &lossy, &[diagnostic], format))
        }
        Err(e) => Err(super::usage_error(e)),
    }
}

/// Print the diagnostics of one file: human on stderr, the JSON document on stdout.
fn report(
    path: &std::path::Path,
    source: &str,
    diagnostics: &[Diagnostic],
    format: DiagFormat,
) -> Outcome {
    match format {
        DiagFormat::Human => err!("{}", render::human(path, source, diagnostics)),
        DiagFormat::Json => outln!("{}", render::document(path, source, diagnostics)),
    }
    super::outcome_for(diagnostics)
}
