//! `lfoc verify`: an independent re-check of a trajectory file against the robot target and,
//! when given, the program. It reads the file, not the compiler's IRs, and shares with the
//! compiler only the robot model (URDF, manifest, hand), the checked program (the scene and the
//! states between tasks) and the collision geometry (`collision::Probe`); nothing of expansion,
//! retargeting or timing. What it checks, each violation a diagnostic with its own code:
//!
//! - the timing rules a controller applies: strictly increasing times from 0 or later
//!   (`time-order`), the first and last points at rest (`not-at-rest`), every joint named once
//!   and known to the target and every arm joint present (`joint-unknown`, `joint-duplicate`,
//!   `joint-missing`), every point complete and finite (`point-shape`);
//! - every joint's position, velocity and acceleration limit (`position-limit`,
//!   `velocity-limit`, `acceleration-limit`), sampled every [`SAMPLE_DT`] on the interpolation
//!   the points define (the quintic through positions, velocities and accelerations; the cubic
//!   without accelerations); finger joints have no acceleration limit in the hand file, so only
//!   their positions and velocities are checked;
//! - the forward kinematics of the sampled motion against the Cartesian record of the file
//!   (`cartesian`): each guarded descent's goals and its straight tool line, within
//!   [`POSITION_BOUND`] and [`ORIENTATION_BOUND`];
//! - collisions of states sampled every [`COLLISION_DT`] (`collision`): the robot against
//!   itself always, and with the program against its scene, the held object riding on the tool
//!   from the end of its grasp to the start of its release, with the contacts the program means
//!   (the hand on what the task grasps or holds; what it holds on the scene within
//!   [`REST_DEPTH`]); nothing else may overlap by more than `CONTACT_TOLERANCE`;
//! - with the program: the held object, carried rigidly from where the hand closed on it, is
//!   where the program puts it when the hand releases it, within [`POSITION_BOUND`] and
//!   [`ORIENTATION_BOUND`] (`object-pose`).
//!
//! The collision sampling is a cross-check, not a proof: an overlap that lasts less than
//! `COLLISION_DT` can fall between samples; the compiler's own check (conservative advancement)
//! is the proof.

mod interp;
mod read;
mod rules;
mod space;

use lfoc_check::checked::Program;
use lfoc_core::diag::Diagnostic;
use lfoc_robot::target::Target;

use rules::{joints, limits, shape, timing};
use space::{cartesian, collisions, objects};

pub use interp::{Motion, Poly};
pub use read::{read, File, Guarded, Points, Segment};

/// Sampling step (s) of the limit and Cartesian checks.
pub const SAMPLE_DT: f64 = 1e-3;
/// Sampling step (s) of the collision check.
pub const COLLISION_DT: f64 = 5e-3;
/// The Cartesian bounds the compiler states (docs/output.md): 5 mm and 2°.
pub const POSITION_BOUND: f64 = 5e-3;
pub const ORIENTATION_BOUND: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// How far (m) a held object may sink into the scene: a resting contact (the compiler's 2 mm
/// allowance) plus the contact tolerance.
pub const REST_DEPTH: f64 = 3e-3;
/// Limits hold up to this slack: the file's 1e-9 rounding (the compiler keeps 3 % of every
/// limit for the quintic's difference from its own pieces; docs/verify.md).
pub const LIMIT_SLACK: f64 = 1e-6;
/// The rest tolerance of the first and last velocities (the file's resolution).
pub const REST_SLACK: f64 = 1e-9;

/// One violation: what, when, and by how much, with its stable code.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    pub code: &'static str,
    /// The instant (s) it is located at, when it has one.
    pub time: Option<f64>,
    pub message: String,
}

impl Violation {
    fn new(code: &'static str, time: Option<f64>, message: String) -> Violation {
        Violation {
            code,
            time,
            message,
        }
    }

    pub fn to_diagnostic(&self) -> Diagnostic {
        let message = match self.time {
            Some(t) => format!("at {t:.3} s: {}", self.message),
            None => self.message.clone(),
        };
        let d = Diagnostic::error(self.code, message);
        match self.code {
            "lfoc::verify::collision" | "lfoc::verify::object-pose" => {
                d.with_help("recompile the program; a file edited after compiling no longer holds what the compiler proved")
            }
            _ => d,
        }
    }
}

/// What was checked, for the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Verified {
    pub format: &'static str,
    pub points: usize,
    pub duration: f64,
    /// Instants sampled for limits and for collisions.
    pub samples: usize,
    pub collision_samples: usize,
    /// Whether the program's scene and held objects were checked.
    pub with_program: bool,
    /// The smallest distance (m) between pairs not meant to touch, and the pair.
    pub clearance: Option<(f64, String, String)>,
}

/// Verify the trajectory file `text` for `target`, against `program` when given.
pub fn verify(
    text: &str,
    target: &Target,
    program: Option<&Program>,
) -> Result<Verified, Vec<Violation>> {
    let file = read(text).map_err(|m| vec![Violation::new("lfoc::verify::unreadable", None, m)])?;
    let mut out = Vec::new();
    let columns = joints(&file.points, target, &mut out);
    shape(&file.points, &mut out);
    if !out.is_empty() {
        return Err(out); // the points cannot be read as motion
    }
    let Some(arm) = columns else {
        return Err(out);
    };
    let p = &file.points;
    if timing(p, &mut out) {
        return Err(out);
    }
    let motion = Motion::new(&p.times, &p.positions, &p.velocities, &p.accelerations);
    let samples = limits(p, &motion, target, &mut out);
    cartesian(&file, &motion, target, &arm, &mut out);
    let (collision_samples, clearance) =
        match collisions(&file, &motion, target, &arm, program, &mut out) {
            Ok(c) => c,
            Err(d) => {
                out.push(d);
                (0, None)
            }
        };
    if let Some(program) = program {
        objects(&file, &motion, target, &arm, program, &mut out);
    }
    if out.is_empty() {
        Ok(Verified {
            format: file.format,
            points: p.times.len(),
            duration: motion.duration(),
            samples,
            collision_samples,
            with_program: program.is_some(),
            clearance,
        })
    } else {
        Err(out)
    }
}
