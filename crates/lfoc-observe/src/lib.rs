//! Observation is a pure function from a recorded human demonstration to an
//! [`Observation`]: the recognised task sequence with its skill parameters, in the world frame,
//! with the time range of every segment. [`write::program_text`] renders it as a task program.
//!
//! A demonstration is four texts (docs/observe.md has the folder layout): the Azure Kinect
//! body-tracking JSON (`body.json`), the transcript (`transcript.json`), the camera-to-world
//! transform found from the marker (`camera.json`) and the scene as an lfoc scene block
//! (`scene.lfo`). The stages, each in its own module:
//!
//! ```text
//! texts ──read──▶ recording::Recording, transcript::Utterance, camera pose, scene::SceneIndex
//!       ──track──▶ track::Track      (the demonstrator's joints in the world frame on a uniform
//!                                     time grid; dropped frames bridged, long gaps rejected)
//!       ──segment──▶ segment::Segment (stop-and-go: stops are sustained minima of the smoothed
//!                                     hand speed; a segment is the motion between two stops;
//!                                     hands::working_segments keeps, motion by motion, the
//!                                     hand that works)
//!       ──recognise──▶ task kinds, objects, grasp types (first verb of the utterance through the
//!                                     verb table of lfo_theory.md §6.3)
//!       ──parameters──▶ Observation  (positions, directions, via points, rotation, Labanotation)
//! ```
//!
//! Every problem is a [`lfoc_core::diag::Diagnostic`] tagged with the file it belongs to
//! ([`FileDiagnostic`]); the pipeline collects what it can and never panics on bad input.

use std::path::{Path, PathBuf};

use lfoc_check::checked::{GraspType, Laban, Laterality};
use lfoc_core::diag::Diagnostic;
use lfoc_core::geometry::{Pose, Unit, Vec3};
use lfoc_core::world::World;

pub mod camera;
pub mod choose;
pub mod error;
mod fit;
pub mod hands;
pub mod laban;
pub mod params;
pub mod recognise;
pub mod recording;
pub mod scene;
pub mod segment;
pub mod synth;
pub mod track;
pub mod transcript;
pub mod write;

pub use error::FileDiagnostic;

/// The file names of a demonstration folder (docs/observe.md).
pub const BODY_FILE: &str = "body.json";
pub const TRANSCRIPT_FILE: &str = "transcript.json";
pub const CAMERA_FILE: &str = "camera.json";
pub const SCENE_FILE: &str = "scene.lfo";
/// The scene as `lfoc.scene/1` JSON (docs/scene.md), read when there is no `scene.lfo`.
pub const SCENE_JSON_FILE: &str = "scene.json";

/// The four texts of one demonstration, with the paths they were read from (for diagnostics).
#[derive(Clone, Debug)]
pub struct DemoTexts {
    pub dir: PathBuf,
    pub body: String,
    pub transcript: String,
    pub camera: String,
    pub scene: String,
}

impl DemoTexts {
    /// Read the four files of `dir` through `world`. A missing file is a diagnostic naming it.
    pub fn read(world: &dyn World, dir: &Path) -> Result<DemoTexts, Vec<FileDiagnostic>> {
        let mut problems = Vec::new();
        let mut get = |name: &str| match world.read(&dir.join(name)) {
            Ok(text) => text,
            Err(e) => {
                problems.push(error::missing_file(dir, name, &e));
                String::new()
            }
        };
        let texts = DemoTexts {
            dir: dir.to_owned(),
            body: get(BODY_FILE),
            transcript: get(TRANSCRIPT_FILE),
            camera: get(CAMERA_FILE),
            scene: String::new(),
        };
        let mut texts = texts;
        // scene.lfo, else scene.json; a folder with neither names scene.lfo.
        let lfo = dir.join(SCENE_FILE);
        texts.scene = match world.read(&lfo) {
            Ok(text) => text,
            Err(e) => match world.read(&dir.join(SCENE_JSON_FILE)) {
                Ok(text) => text,
                Err(_) => {
                    problems.push(error::missing_file(dir, SCENE_FILE, &e));
                    String::new()
                }
            },
        };
        if problems.is_empty() {
            Ok(texts)
        } else {
            Err(problems)
        }
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The file the scene text came from: `scene.json` when it is JSON, else `scene.lfo`.
    pub fn scene_file(&self) -> &'static str {
        if lfoc_syntax::scene_json::looks_like_json(&self.scene) {
            SCENE_JSON_FILE
        } else {
            SCENE_FILE
        }
    }
}

/// A time interval of the recording, in seconds from its first frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeRange {
    pub start: f64,
    pub end: f64,
}

impl TimeRange {
    pub fn overlap(self, other: TimeRange) -> f64 {
        (self.end.min(other.end) - self.start.max(other.start)).max(0.0)
    }

    pub fn mid(self) -> f64 {
        0.5 * (self.start + self.end)
    }
}

/// The task kinds observation recognises (lfo_theory.md §2.1), spelled as in the language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum TaskKind {
    Grasp,
    /// ptg11: pick up.
    PickUp,
    /// ptg12 (written `stg12`): bring through free space.
    Bring,
    /// ptg13: place onto a surface.
    Place,
    Release,
    /// ptg3: slide a prismatic fixture.
    Slide,
    /// ptg5: rotate a revolute fixture.
    Rotate,
}

impl TaskKind {
    /// The keyword written in the program.
    pub fn keyword(self) -> &'static str {
        match self {
            TaskKind::Grasp => "grasp",
            TaskKind::PickUp => "ptg11",
            TaskKind::Bring => "stg12",
            TaskKind::Place => "ptg13",
            TaskKind::Release => "release",
            TaskKind::Slide => "ptg3",
            TaskKind::Rotate => "ptg5",
        }
    }
}

/// A rotation observed in a ptg5 segment: the circle fitted to the hand path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservedRotation {
    /// World-frame unit axis; +z or −z (the sense of the turn, right-hand rule).
    pub axis: Unit<Vec3>,
    /// A point on the axis (world, m): the circle centre at the median height of the path.
    pub center: Vec3,
    pub radius: f64,
    /// Swept angle (rad, ≥ 0) about `axis`.
    pub angle: f64,
}

/// One recognised task with the parameters extracted from its segment. All positions and
/// directions are in the world frame (metres, unit vectors).
#[derive(Clone, Debug, PartialEq)]
pub struct ObservedTask {
    pub kind: TaskKind,
    /// The motion between the two stops that bound the segment.
    pub time: TimeRange,
    /// The utterance text the task was recognised from, and its verb (lemma).
    pub utterance: String,
    pub verb: String,
    /// The scene name the task acts on (grasped object or handle), when one is held or grasped.
    pub object: Option<String>,
    /// Hand (Kinect HAND joint) position at the start and the end of the segment.
    pub start: Vec3,
    pub end: Vec3,
    /// approach (grasp), detach (ptg11, ptg3), attach (ptg13), depart (release): the unit
    /// vector from `start` to `end`; for bring and rotate the same chord, for reference.
    pub direction: Unit<Vec3>,
    /// |end − start| (m).
    pub distance: f64,
    /// Bring: the corners of the simplified hand path after the start, ending with `end`.
    /// These are hand positions; the program writes them as the held object's centre
    /// (`via + held_offset`, docs/observe.md).
    pub via: Vec<Vec3>,
    /// From the hand to the held object's centre (world, m), fixed at the grasp: the object's
    /// scene position minus the hand position at the grasp's end. Set on the grasp and on every
    /// task while the object is held (through the release); `None` when the scene gives the
    /// object no position.
    pub held_offset: Option<Vec3>,
    pub grasp_type: Option<GraspType>,
    /// Place: the surface or object named as the landing place.
    pub surface: Option<String>,
    pub rotation: Option<ObservedRotation>,
    pub start_laban: Laban,
    pub end_laban: Laban,
    /// The hand that performs the task (`hands.rs` decides it per motion); written as the
    /// task's `hand` clause when it is not the program's hand.
    pub hand: Laterality,
}

/// What observation produced: the recognised program before it is written as text.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// The scene block, verbatim from `scene.lfo`.
    pub scene_text: String,
    /// The hand model from `scene.lfo`'s `hand` line, or the default.
    pub hand_model: String,
    /// The program's hand: the hand of the first grasp.
    pub laterality: Laterality,
    pub tasks: Vec<ObservedTask>,
    /// `world_from_camera` as read from `camera.json`.
    pub world_from_camera: Pose,
    /// Non-fatal findings (defaulted grasp types, dropped segments).
    pub warnings: Vec<FileDiagnostic>,
}

/// Read and observe a demonstration folder.
pub fn observe_dir(world: &dyn World, dir: &Path) -> Result<Observation, Vec<FileDiagnostic>> {
    let texts = DemoTexts::read(world, dir)?;
    observe(&texts)
}

/// The whole pipeline over the four texts.
pub fn observe(texts: &DemoTexts) -> Result<Observation, Vec<FileDiagnostic>> {
    let mut problems = Vec::new();
    let recording = recording::parse(&texts.body).map_err(|d| vec![tag(texts, BODY_FILE, d)]);
    let utterances =
        transcript::parse(&texts.transcript).map_err(|d| vec![tag(texts, TRANSCRIPT_FILE, d)]);
    let world_from_camera =
        camera::parse(&texts.camera).map_err(|d| vec![tag(texts, CAMERA_FILE, d)]);
    let scene = scene::SceneIndex::parse(&texts.scene).map_err(|ds| {
        ds.into_iter()
            .map(|d| tag(texts, texts.scene_file(), d))
            .collect::<Vec<_>>()
    });
    let (recording, utterances, world_from_camera, scene) =
        match (recording, utterances, world_from_camera, scene) {
            (Ok(r), Ok(u), Ok(c), Ok(s)) => (r, u, c, s),
            (r, u, c, s) => {
                for e in [r.err(), u.err(), c.err(), s.err()].into_iter().flatten() {
                    problems.extend(e);
                }
                return Err(problems);
            }
        };
    let body = |d| vec![tag(texts, BODY_FILE, d)];
    let speech = |ds: Vec<Diagnostic>| {
        ds.into_iter()
            .map(|d| tag(texts, TRANSCRIPT_FILE, d))
            .collect::<Vec<_>>()
    };
    let scene_points: Vec<Vec3> = scene.items.iter().filter_map(|i| i.grasp_point()).collect();
    let track = track::build(&recording, &world_from_camera, &scene_points).map_err(body)?;
    // Each motion with the hand that makes it (hands.rs), then the words, then the numbers.
    let segments = hands::working_segments(&track, &scene_points).map_err(body)?;
    let assigned = segment::assign_utterances(&segments, &utterances).map_err(speech)?;
    let recognised = recognise::recognise(&assigned, &scene).map_err(speech)?;
    let extracted = params::extract(&track, &recognised, &scene).map_err(speech)?;
    // The program's hand: the one of the first grasp (lfo_theory.md §2.3), else of the first task.
    let laterality = extracted
        .tasks
        .iter()
        .find(|t| t.kind == TaskKind::Grasp)
        .or(extracted.tasks.first())
        .map_or(Laterality::Right, |t| t.hand);
    Ok(Observation {
        scene_text: scene.block_text.clone(),
        hand_model: scene.hand_model.clone(),
        laterality,
        tasks: extracted.tasks,
        world_from_camera,
        warnings: extracted
            .warnings
            .into_iter()
            .map(|d| tag(texts, TRANSCRIPT_FILE, d))
            .collect(),
    })
}

fn tag(texts: &DemoTexts, name: &str, diagnostic: Diagnostic) -> FileDiagnostic {
    FileDiagnostic {
        path: texts.path(name),
        diagnostic,
    }
}
