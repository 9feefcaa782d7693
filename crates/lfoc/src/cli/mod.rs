//! The command line. The CLI is the only module that reads or writes files, renders diagnostics
//! and chooses exit codes: 0 ok, 1 diagnostics (the input is wrong), 2 usage (the command is).
//! Each subcommand lives in its own file with its `Args` and a `run` returning an `Outcome`.

use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

pub mod check;
pub mod compile;
mod explain;
mod fmt;
mod ik;
mod import;
pub(crate) mod input;
mod observe;
pub(crate) mod out;
mod packages;
pub mod place;
pub mod preview;
pub mod render;

use out::errln;
mod robot;
mod robot_check;
mod robot_model;
mod scene;
pub mod verify;

const EXAMPLES: &str = "\
Examples:
  lfoc check examples/place_on_plate.lfo
  lfoc check --explain examples/shelf.lfo
  lfoc fmt --check examples/*.lfo
  lfoc compile --target fetch examples/place_on_plate.lfo
  lfoc place --target nextage examples/place_on_plate.lfo
  lfoc preview --target fetch examples/place_on_plate.lfo -o place_on_plate.html
  lfoc verify --target fetch place_on_plate.json --program examples/place_on_plate.lfo
  lfoc observe demos/place_on_plate -o place_on_plate.lfo
  lfoc scene --to json scene.lfo
  lfoc targets
  lfoc fk --target nextage 0 -0.7 -1.4 -0.5 0 0";

#[derive(Parser, Debug)]
#[command(name = "lfoc", version, about = "Compile Learning-from-Observation task programs into robot joint trajectories", after_help = EXAMPLES)]
pub struct Cli {
    /// How to print diagnostics and reports (human, json). For `compile` it is the output form
    /// (json, ros, ros-yaml, csv) and `--message-format` chooses how diagnostics are printed.
    #[arg(long, global = true, value_enum, value_name = "FORMAT")]
    pub format: Option<FormatArg>,
    /// Refuse input files larger than this many bytes (suffixes k, M, G; default 8M).
    #[arg(long, global = true, value_name = "BYTES", value_parser = input::parse_size)]
    pub max_input_size: Option<u64>,
    #[command(flatten)]
    pub packages: packages::PackageArgs,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Readable text with labelled source snippets.
    Human,
    /// One JSON document on stdout, for editors and tools.
    Json,
}

/// Every value of the global `--format`: the diagnostic forms of every command, and the output
/// forms that only `compile` accepts (the spelling, `lfoc compile --format ros`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    Human,
    Json,
    Ros,
    RosYaml,
    Csv,
}

impl FormatArg {
    /// The diagnostic form for commands other than `compile`: `ros`, `ros-yaml` and `csv` are
    /// output forms of `compile` only, a usage error elsewhere.
    pub fn diagnostics(format: Option<FormatArg>) -> Result<Format, Outcome> {
        match format {
            None | Some(FormatArg::Human) => Ok(Format::Human),
            Some(FormatArg::Json) => Ok(Format::Json),
            Some(other) => Err(usage_error(format!(
                "--format {}: an output form of `lfoc compile` only; this command prints human or json",
                other.to_possible_value().map_or(String::new(), |v| v.get_name().to_string())
            ))),
        }
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parse and type-check task programs.
    Check(check::Args),
    /// Print task programs in canonical form.
    Fmt(fmt::Args),
    /// Lower a task program to a timed joint trajectory for one robot.
    Compile(compile::Args),
    /// Search where the robot base should stand for the program to compile.
    Place(place::Args),
    /// Compile, then write the result as one self-contained HTML page to look at.
    Preview(preview::Args),
    /// Re-check a trajectory file against the robot and the program, independently of the compiler.
    Verify(verify::Args),
    /// List the robot targets lfoc knows.
    Targets(robot::TargetsArgs),
    /// Check a user's robot target: chain, limits, hand mount, meshes, self-collision survey.
    Robot(robot_check::RobotArgs),
    /// Forward kinematics of a target at a joint configuration.
    Fk(robot::FkArgs),
    /// Inverse kinematics of a target for a tool pose (or a CSV of poses).
    Ik(ik::IkArgs),
    /// Observe a recorded demonstration and write its task program.
    Observe(observe::Args),
    /// Turn a task plan from another LfO system (ChatGPT, GPT-4V, ITES) into a program.
    Import(import::Args),
    /// Convert a scene between the scene block and lfoc.scene/1 JSON.
    Scene(scene::Args),
}

/// How a subcommand ended; `main` turns it into the process exit code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Ok,
    /// The input had errors; they have been printed.
    Diagnostics,
    /// The command line was wrong; the message has been printed.
    Usage,
}

impl From<Outcome> for ExitCode {
    fn from(outcome: Outcome) -> ExitCode {
        match outcome {
            Outcome::Ok => ExitCode::SUCCESS,
            Outcome::Diagnostics => ExitCode::from(1),
            Outcome::Usage => ExitCode::from(2),
        }
    }
}

pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help and version through the error path with exit code 0.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    if let Some(limit) = cli.max_input_size {
        input::set_limit(limit);
    }
    if let Err(message) = packages::configure(&cli.packages) {
        return usage_error(message).into();
    }
    out::finish(run(&cli)).into()
}

/// The subcommand, before standard output is flushed.
fn run(cli: &Cli) -> Outcome {
    if let Command::Compile(args) = &cli.command {
        return compile::run_with(args, cli.format);
    }
    let format = match FormatArg::diagnostics(cli.format) {
        Ok(f) => f,
        Err(outcome) => return outcome,
    };
    match &cli.command {
        Command::Check(args) => check::run(args, format),
        Command::Fmt(args) => fmt::run(args, format),
        Command::Compile(args) => compile::run(args, format),
        Command::Place(args) => place::run(args, format),
        Command::Preview(args) => preview::run(args, format),
        Command::Verify(args) => verify::run(args, format),
        Command::Targets(args) => robot::targets(args, format),
        Command::Fk(args) => robot::fk(args, format),
        Command::Robot(args) => robot_check::run(args),
        Command::Ik(args) => ik::run(args, format),
        Command::Observe(args) => observe::run(args, format),
        Command::Import(args) => import::run(args, format),
        Command::Scene(args) => scene::run(args, format),
    }
}

/// The exit of a command that printed `diagnostics` with at least one error: 1, the input is
/// wrong, unless an error is about the command line itself, like any bad flag value: a
/// `--target` that names no robot, `fk` joint values of the wrong count or outside the limits.
/// Then 2. docs/cli.md, "Exit codes".
pub(crate) fn outcome_for(diagnostics: &[crate::diag::Diagnostic]) -> Outcome {
    const ABOUT_THE_COMMAND_LINE: [&str; 4] = [
        "lfoc::target::unknown",
        "lfoc::fk::arity",
        "lfoc::fk::not-finite",
        "lfoc::fk::out-of-range",
    ];
    if diagnostics
        .iter()
        .any(|d| ABOUT_THE_COMMAND_LINE.contains(&d.code))
    {
        Outcome::Usage
    } else {
        Outcome::Diagnostics
    }
}

/// Print a usage problem (a bad flag value, a missing file named on the command line).
pub(crate) fn usage_error(message: impl std::fmt::Display) -> Outcome {
    errln!("error: {message}");
    Outcome::Usage
}
