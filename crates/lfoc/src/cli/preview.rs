//! `lfoc preview --target NAME FILE [-o PAGE]`, and `lfoc compile … --preview PAGE`: the
//! compile's result as one self-contained HTML page (docs/preview.md). The page is made by
//! `lfoc_preview` from what `lfoc_lower::compile_with` lowered; this file only reads and writes
//! the files and reports.

use std::path::{Path, PathBuf};

use super::compile::parse_base;
use super::out::{self, err, errln, outln};
use super::{render, Format as DiagFormat, Outcome};
use crate::diag::Diagnostic;
use crate::robot::target::Target;
use crate::world::DiskWorld;
use lfoc_lower::pipeline::{compile_with, Options, Output, SceneEstimates};
use lfoc_lower::retarget::Retargeter;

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
    /// Write the page here (atomically); default `<program>-<target>.html` in the current
    /// directory.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// `lfoc preview`: compile as `lfoc compile` does, then write the page.
pub fn run(args: &Args, format: DiagFormat) -> Outcome {
    let source = match super::compile::read(&args.file, format) {
        Ok(t) => t,
        Err(outcome) => return outcome,
    };
    let report = |diagnostics: &[Diagnostic]| -> Outcome {
        match format {
            DiagFormat::Human => err!("{}", render::human(&args.file, &source, diagnostics)),
            DiagFormat::Json => outln!("{}", render::document(&args.file, &source, diagnostics)),
        }
        Outcome::Diagnostics
    };
    let target = match load_target(&args.target, args.base.as_deref()) {
        Ok(Ok(t)) => t,
        Ok(Err(d)) => return report(&[d]),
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
                Err(d) => return report(&[d]),
            }
        }
    };
    let options = Options {
        scene,
        ..Options::default()
    };
    let mut retargeter = match Retargeter::new(target) {
        Ok(r) => r,
        Err(e) => return report(&[e.to_diagnostic(None)]),
    };
    let output = match compile_with(&source, &mut retargeter, &options) {
        Ok(o) => o,
        Err(d) => return report(&d),
    };
    let page = match page(&args.file, &source, retargeter.target(), &output, &options) {
        Ok(p) => p,
        Err(d) => return report(&d),
    };
    let path = args.output.clone().unwrap_or_else(|| {
        let stem = args
            .file
            .file_stem()
            .map_or("preview".into(), |s| s.to_string_lossy());
        PathBuf::from(format!("{stem}-{}.html", retargeter.target().name))
    });
    let mut inputs = vec![args.file.as_path()];
    inputs.extend(args.scene.as_deref());
    write(&path, &inputs, &page)
}

/// The target named on the command line with `--base` applied: `Err` is a usage error (a bad
/// `--base`), `Ok(Err)` a diagnostic (the target does not load).
pub fn load_target(name: &str, base: Option<&str>) -> Result<Result<Target, Diagnostic>, String> {
    let base = base.map(parse_base).transpose()?;
    Ok(
        Target::load_with(&DiskWorld, name, &super::packages::options())
            .map(|mut t| {
                if let Some(b) = base {
                    t.world_from_base = b;
                }
                t
            })
            .map_err(|e| e.to_diagnostic()),
    )
}

/// The page of a compile's `output` (`lfoc_preview::page_of`), naming the program as the
/// command line did.
pub fn page(
    file: &Path,
    source: &str,
    target: &Target,
    output: &Output,
    options: &Options,
) -> Result<String, Vec<Diagnostic>> {
    lfoc_preview::page_of(&file.display().to_string(), source, target, output, options)
}

/// Write the page atomically and say where it went (on stderr: stdout is for data).
pub fn write(path: &Path, inputs: &[&Path], page: &str) -> Outcome {
    match out::write_file(path, inputs, page) {
        Ok(()) => {
            errln!(
                "wrote {} ({:.1} MB); open it in a browser",
                path.display(),
                page.len() as f64 / 1e6
            );
            Outcome::Ok
        }
        Err(message) => {
            errln!("error: {message}");
            Outcome::Diagnostics
        }
    }
}
