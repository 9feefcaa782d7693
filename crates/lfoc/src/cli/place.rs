//! `lfoc place --target NAME FILE`: where the robot base should stand for the program to
//! compile. The search is the library's (`lfoc_lower::placement`); this file parses the
//! arguments, reads the files and prints the result (a table, or one JSON document
//! `lfoc.placement/1`, docs/cli.md "Placement search").

use std::path::{Path, PathBuf};

use serde_json::json;

use super::out::{err, outln};
use super::{render, Format, Outcome};
use crate::diag::Diagnostic;
use lfoc_lower::pipeline::SceneEstimates;
use lfoc_lower::placement::{self, PlaceOptions, Placement, Search};

/// Most placements `--best` may ask for.
pub const MAX_BEST: usize = 20;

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
    /// How many placements to print, best first (1–20).
    #[arg(long, default_value_t = placement::DEFAULT_BEST, value_name = "N")]
    pub best: usize,
}

/// The search for `file` on `target`: what `lfoc place` prints and `compile --base auto`
/// takes the first of. `Err` is the outcome once the problem is printed.
pub fn search(
    target: &str,
    file: &Path,
    source: &str,
    scene: Option<SceneEstimates>,
    best: usize,
    format: Format,
) -> Result<Search, Outcome> {
    let options = PlaceOptions { best, scene };
    let target = match super::packages::load(target) {
        Ok(t) => t,
        Err(e) => return Err(report(file, source, &[e.to_diagnostic()], format)),
    };
    placement::place_with(source, &target, &options).map_err(|d| report(file, source, &d, format))
}

pub fn run(args: &Args, format: Format) -> Outcome {
    if args.best == 0 || args.best > MAX_BEST {
        return super::usage_error(format!(
            "--best {}: give how many placements to print, 1 to {MAX_BEST}",
            args.best
        ));
    }
    let source = match super::compile::read(&args.file, format) {
        Ok(text) => text,
        Err(outcome) => return outcome,
    };
    let scene = match super::compile::read_scene(&args.file, &source, args.scene.as_deref(), format)
    {
        Ok(s) => s,
        Err(outcome) => return outcome,
    };
    let found = match search(&args.target, &args.file, &source, scene, args.best, format) {
        Ok(s) => s,
        Err(outcome) => return outcome,
    };
    match format {
        Format::Json => outln!("{}", document(&args.file, &found)),
        Format::Human => outln!("{}", table(&args.file, &found)),
    }
    Outcome::Ok
}

fn report(file: &Path, source: &str, diagnostics: &[Diagnostic], format: Format) -> Outcome {
    match format {
        Format::Human => err!("{}", render::human(file, source, diagnostics)),
        Format::Json => outln!("{}", render::document(file, source, diagnostics)),
    }
    super::outcome_for(diagnostics)
}

/// A number rounded to 1e-4 (0.1 mm, 0.1 mrad), never negative zero: the JSON's fixed
/// precision.
fn fixed(v: f64) -> f64 {
    let r = (v * 1e4).round() / 1e4;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// `x,y,z,yaw` as `compile --base` takes it (4 decimals).
pub fn base_text(p: &Placement) -> String {
    let v = p.xyz_yaw.map(fixed);
    format!("{:.4},{:.4},{:.4},{:.4}", v[0], v[1], v[2], v[3])
}

fn clearance_text(p: &Placement) -> String {
    match &p.clearance {
        Some((d, a, b)) => format!("{:.4} m ({a} ~ {b})", d),
        None => "none checked".to_string(),
    }
}

/// The human form: one line per placement, best first, then what the search looked at.
pub fn table(file: &Path, s: &Search) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "placements of {} for {}, best first (score = clearance up to {} m + reach margin up to {} m):",
        s.target,
        file.display(),
        placement::CLEARANCE_CAP,
        placement::MARGIN_CAP
    );
    for (i, p) in s.placements.iter().enumerate() {
        let [dx, dy, dz, dyaw] = p.offset.map(fixed);
        let margin = if p.reach_margin >= placement::MARGIN_CAP {
            format!("≥ {:.3} m", placement::MARGIN_CAP)
        } else {
            format!("{:.3} m", p.reach_margin)
        };
        let _ = writeln!(
            out,
            "{}. --base {}  (moved {:+.2} m, {:+.2} m, {:+.2} m, {:+.0}°)  clearance {}  reach margin {}  score {:.4}",
            i + 1,
            base_text(p),
            dx,
            dy,
            dz,
            dyaw.to_degrees(),
            clearance_text(p),
            margin,
            p.score
        );
    }
    let default = match s.default_lowers {
        Some(true) => "lowers",
        Some(false) => "does not lower",
        None => "was not lowered (it misses a key pose, or is not in the box)",
    };
    let _ = write!(
        out,
        "searched {} placements: {} tried by inverse kinematics, {} reach every key pose and \
         were lowered in full, {} without error; the manifest's own placement {default}",
        s.candidates, s.tested, s.compiled, s.lowered
    );
    out
}

/// The JSON form, `lfoc.placement/1`.
pub fn document(file: &Path, s: &Search) -> String {
    let placements: Vec<serde_json::Value> = s
        .placements
        .iter()
        .map(|p| {
            let [x, y, z, yaw] = p.xyz_yaw.map(fixed);
            let [dx, dy, dz, dyaw] = p.offset.map(fixed);
            json!({
                "base": base_text(p),
                "xyz": [x, y, z],
                "yaw": yaw,
                "offset": { "xyz": [dx, dy, dz], "yaw": dyaw },
                "clearance": p.clearance.as_ref().map(|(d, a, b)| json!({
                    "distance": fixed(*d),
                    "between": [a.to_string(), b.to_string()],
                })),
                "reach_margin": fixed(p.reach_margin),
                "reach_margin_capped": p.reach_margin >= placement::MARGIN_CAP,
                "score": fixed(p.score),
                "choice": { "start": p.choice.start, "rolls": p.choice.rolls },
            })
        })
        .collect();
    json!({
        "schema": "lfoc.placement/1",
        "file": file.display().to_string(),
        "target": s.target,
        "placements": placements,
        "searched": {
            "candidates": s.candidates,
            "tested": s.tested,
            "compiled": s.compiled,
            "lowered": s.lowered,
            "default_lowers": s.default_lowers,
        },
    })
    .to_string()
}
