//! `lfoc verify TRAJ --target NAME [--program FILE]`, and `lfoc compile … --verify`: the
//! independent re-check of a trajectory file (`lfoc_verify`). This file reads the files,
//! checks the program, and reports: exit 0 when everything holds, 1 with one diagnostic per
//! violation.

use std::path::PathBuf;

use super::out::{err, errln, outln};
use super::{render, Format as DiagFormat, Outcome};
use crate::checked::Program;
use crate::diag::{self, Diagnostic};
use crate::library::Library;
use crate::robot::target::Target;
use lfoc_lower::pipeline::SceneEstimates;

#[derive(clap::Args, Clone, Debug)]
pub struct Args {
    /// The trajectory file: lfoc.trajectory/1, or the ROS JointTrajectory as JSON.
    pub file: PathBuf,
    /// Target robot: a bundled name (`lfoc targets`) or a directory with manifest.toml.
    #[arg(long)]
    pub target: String,
    /// Robot base placement in the world, replacing the manifest's: x,y,z (m), yaw (rad).
    #[arg(long, allow_hyphen_values = true, value_name = "x,y,z,yaw")]
    pub base: Option<String>,
    /// The task program the trajectory was compiled from: its scene, what the hand holds and
    /// where it puts it are checked too.
    #[arg(long, value_name = "FILE")]
    pub program: Option<PathBuf>,
    /// The scene estimates the program was compiled with (docs/output.md).
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
}

/// The program checked as `lfoc compile` checks it (scene estimates applied), for its scene and
/// states.
pub fn checked_program(
    source: &str,
    scene: Option<&SceneEstimates>,
) -> Result<Program, Vec<Diagnostic>> {
    let library = Library::standard();
    let (mut ast, diagnostics) = crate::syntax::parse(source, &library);
    if diag::has_errors(&diagnostics) {
        return Err(diagnostics);
    }
    if let Some(scene) = scene {
        scene.apply(&mut ast).map_err(|d| vec![d])?;
    }
    let checked = crate::check::check(source, &ast, &library, Default::default());
    match checked.program {
        Some(p) if !diag::has_errors(&checked.diagnostics) => Ok(p),
        _ => Err(checked.diagnostics),
    }
}

/// Verify `text` and report; `Ok` on stderr names what was checked.
pub fn report(
    name: &std::path::Path,
    text: &str,
    target: &Target,
    program: Option<&Program>,
    format: DiagFormat,
) -> Outcome {
    match lfoc_verify::verify(text, target, program) {
        Ok(v) => {
            let clearance = v.clearance.map_or(String::new(), |(d, a, b)| {
                format!("; closest {:.1} mm between {a} and {b}", d * 1e3)
            });
            errln!(
                "verified {} ({}, {} points, {:.2} s): times, rest, joints, limits at {} instants, \
                 guarded descents, collisions at {} instants{}{}",
                name.display(),
                v.format,
                v.points,
                v.duration,
                v.samples,
                v.collision_samples,
                if v.with_program {
                    " against the program's scene, held objects"
                } else {
                    " (self only: no --program)"
                },
                clearance
            );
            Outcome::Ok
        }
        Err(violations) => {
            let d: Vec<Diagnostic> = violations.iter().map(|v| v.to_diagnostic()).collect();
            match format {
                DiagFormat::Human => err!("{}", render::human(name, text, &d)),
                DiagFormat::Json => outln!("{}", render::document(name, text, &d)),
            }
            Outcome::Diagnostics
        }
    }
}

pub fn run(args: &Args, format: DiagFormat) -> Outcome {
    let text = match super::compile::read(&args.file, format) {
        Ok(t) => t,
        Err(outcome) => return outcome,
    };
    let target = match super::preview::load_target(&args.target, args.base.as_deref()) {
        Ok(Ok(t)) => t,
        Ok(Err(d)) => {
            err!("{}", render::human(&args.file, &text, &[d]));
            return Outcome::Diagnostics;
        }
        Err(usage) => return super::usage_error(usage),
    };
    let scene = match &args.scene {
        None => None,
        Some(path) => {
            let text = match super::compile::read(path, format) {
                Ok(t) => t,
                Err(outcome) => return outcome,
            };
            match SceneEstimates::parse(&text, &path.display().to_string()) {
                Ok(s) => Some(s),
                Err(d) => {
                    err!("{}", render::human(path, &text, &[d]));
                    return Outcome::Diagnostics;
                }
            }
        }
    };
    let program = match &args.program {
        None => None,
        Some(path) => {
            let source = match super::compile::read(path, format) {
                Ok(t) => t,
                Err(outcome) => return outcome,
            };
            match checked_program(&source, scene.as_ref()) {
                Ok(p) => Some(p),
                Err(d) => {
                    match format {
                        DiagFormat::Human => err!("{}", render::human(path, &source, &d)),
                        DiagFormat::Json => outln!("{}", render::document(path, &source, &d)),
                    }
                    return Outcome::Diagnostics;
                }
            }
        }
    };
    report(&args.file, &text, &target, program.as_ref(), format)
}
