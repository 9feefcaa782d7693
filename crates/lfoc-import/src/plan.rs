//! `import::plan`: the one intermediate form every source format is read into before lfoc
//! tasks are built. A [`Plan`] is a sequence of [`PlanTask`]s in lfoc's vocabulary, each with
//! the parameters the source gave ([`Given`]) and the [`Step`] it came from, plus the object
//! states the source declared before and after. What a source lacks is simply absent here;
//! `fill` supplies it from the scene or leaves a hole.

use lfoc_core::geometry::Vec3;
use lfoc_core::laban::LabanDirection;
use lfoc_syntax::ast::Laterality;

/// Where a task came from in the plan file: the step index, its JSON path, the action as
/// written and the step's instruction text.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub index: usize,
    pub path: String,
    pub action: String,
    pub instruction: Option<String>,
}

impl Step {
    /// One line for a comment or a note: `step 3 (task_cohesion.task_sequence[3]) move_object(): "…"`.
    pub fn describe(&self) -> String {
        let mut s = format!("step {} ({}) {}", self.index, self.path, self.action);
        if let Some(text) = &self.instruction {
            s.push_str(&format!(": \"{text}\""));
        }
        s
    }
}

/// The lfoc task kinds the importers produce (the keywords of `stdlib/tasks.toml`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Grasp,
    Lift,
    Bring,
    Place,
    Release,
    Slide,
    Rotate,
    Wipe,
}

impl Kind {
    pub fn keyword(self) -> &'static str {
        match self {
            Kind::Grasp => "grasp",
            Kind::Lift => "ptg11",
            Kind::Bring => "stg12",
            Kind::Place => "ptg13",
            Kind::Release => "release",
            Kind::Slide => "ptg3",
            Kind::Rotate => "ptg5",
            Kind::Wipe => "wipe",
        }
    }
}

/// What an articulated motion means to do (`open_by_slide` / `close_by_slide` / `adjust_by_slide`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Intent {
    Open,
    Close,
    Adjust,
}

/// A parameter value a source gave. Frames: world (the AR-marker frame), metres, radians.
#[derive(Clone, Debug, PartialEq)]
pub enum Given {
    Name(String),
    Word(String),
    Direction(Vec3),
    Length(f64),
    Angle(f64),
    Position(Vec3),
    Points(Vec<Vec3>),
    Laban {
        upper: LabanDirection,
        fore: LabanDirection,
    },
    /// The source says the value exists but lfoc cannot use it (a camera-frame position): it
    /// becomes a hole with this reason.
    Unusable(String),
}

/// One lfoc task to be, in plan order.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanTask {
    pub kind: Kind,
    pub step: Step,
    /// Steps folded into this task (an empty-hand `move_hand` before a grasp is its approach).
    pub folded: Vec<Step>,
    /// The hand named by the step (dual-arm plans, ITES `hand_laterality`).
    pub hand: Option<Laterality>,
    pub intent: Option<Intent>,
    /// Slot name (as in the task's signature) → value.
    pub given: Vec<(String, Given)>,
}

impl PlanTask {
    pub fn new(kind: Kind, step: Step) -> Self {
        PlanTask {
            kind,
            step,
            folded: Vec::new(),
            hand: None,
            intent: None,
            given: Vec::new(),
        }
    }

    pub fn with(mut self, slot: &str, value: Given) -> Self {
        self.set(slot, value);
        self
    }

    pub fn set(&mut self, slot: &str, value: Given) {
        self.given.retain(|(s, _)| s != slot);
        self.given.push((slot.to_owned(), value));
    }

    pub fn get(&self, slot: &str) -> Option<&Given> {
        self.given.iter().find(|(s, _)| s == slot).map(|(_, v)| v)
    }
}

/// An object state the source declared (ChatGPT `environment_before/after`, GPT-4V
/// `spatial_relations`).
#[derive(Clone, Debug, PartialEq)]
pub enum State {
    /// `on_something(<x>)`, `on(<x>)`.
    On(String),
    /// `inside_something(<x>)`, `inside(<x>)`: modelled as resting on x's inner floor.
    Inside(String),
    /// `inside_hand()`.
    InHand,
    /// `closed()`: an articulated fixture at its closed end.
    Closed,
    /// `open()`.
    Open,
}

impl State {
    /// The support this state names, if any.
    pub fn support(&self) -> Option<&str> {
        match self {
            State::On(x) | State::Inside(x) => Some(x),
            _ => None,
        }
    }
}

/// A whole plan read from one file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    pub tasks: Vec<PlanTask>,
    /// Object name → state, before the plan runs.
    pub before: Vec<(String, State, String)>,
    /// The names the plan's initial environment lists: `assets` (fixed: tables, shelves, a
    /// fridge) and `objects` (what a hand may grasp), bare, in order.
    pub assets: Vec<String>,
    pub objects: Vec<String>,
    /// Object name → state, after the plan ran (used to find landing surfaces).
    pub after: Vec<(String, State)>,
    /// The plan's one-line summary, if it has one.
    pub summary: Option<String>,
    /// Steps that produce no task and precede none (a trailing `move_hand`), kept as comments.
    pub trailing: Vec<Step>,
    /// The hand the plan says performs it (a single-arm plan's ITES `hand_laterality`).
    pub hand: Option<Laterality>,
    /// What reading found doubtful but could decide (a step whose hand argument and
    /// instruction disagree).
    pub warnings: Vec<lfoc_core::diag::Diagnostic>,
}

/// Strip the `<…>` that ChatGPT and GPT-4V plans put around names.
pub fn bare_name(name: &str) -> String {
    let t = name.trim();
    let t = t.strip_prefix('<').unwrap_or(t);
    let t = t.strip_suffix('>').unwrap_or(t);
    t.trim().to_owned()
}

/// Parse `on_something(<x>)`-style state text.
pub fn parse_state(text: &str) -> Option<State> {
    let t = text.trim();
    let open = t.find('(')?;
    let close = t.rfind(')')?;
    let (head, arg) = (&t[..open], bare_name(&t[open + 1..close]));
    match (head.trim(), arg.is_empty()) {
        ("on_something" | "on", false) => Some(State::On(arg)),
        ("inside_something" | "inside", false) => Some(State::Inside(arg)),
        ("inside_hand", true) => Some(State::InHand),
        ("closed", true) => Some(State::Closed),
        ("open", true) => Some(State::Open),
        _ => None,
    }
}
